// Mouse gestures on the 3D view.
#include "client/view_input.h"

namespace motiongraph::client {
namespace {

constexpr int kLeft = 0, kRight = 1, kMiddle = 2;

void StartGesture(AppState& state, ViewInputState& input,
                  const MouseInput& mouse) {
  const Viewport& viewport = state.view.viewport;
  if (mouse.ui_wants_mouse || !viewport.Contains(mouse.position)) return;
  if (mouse.pressed[kLeft] && !mouse.alt) {
    const auto floor =
        FloorUnderCursor(state.view.camera, viewport, mouse.position);
    if (!floor) return;
    // Shift+drag continues the current path from its end; the stroke asks
    // for the kind chosen under "Strokes as" ("" leaves it to Motion).
    state.path.editor.BeginStroke(*floor, mouse.shift, state.path.stroke_kind);
    state.view.drawing = true;
    input = {ViewGesture::kDraw, kLeft};
  } else if (mouse.pressed[kLeft] && mouse.alt) {
    input = {ViewGesture::kOrbit, kLeft};
  } else if (mouse.pressed[kRight]) {
    input = {mouse.shift ? ViewGesture::kPan : ViewGesture::kOrbit, kRight};
  } else if (mouse.pressed[kMiddle]) {
    input = {ViewGesture::kPan, kMiddle};
  }
}

}  // namespace

void HandleViewMouse(AppState& state, ViewInputState& input,
                     const MouseInput& mouse) {
  const Viewport& viewport = state.view.viewport;
  auto floor = FloorUnderCursor(state.view.camera, viewport, mouse.position);
  state.view.has_cursor_floor =
      floor.has_value() && viewport.Contains(mouse.position);
  if (floor) state.view.cursor_floor = *floor;

  if (input.gesture != ViewGesture::kNone && !mouse.down[input.button]) {
    if (input.gesture == ViewGesture::kDraw && state.view.drawing) {
      state.path.editor.EndStroke();
      state.view.drawing = false;
    }
    input = {};
  }
  // Escape (ApplyAction kCancel) may have abandoned the stroke.
  if (input.gesture == ViewGesture::kDraw && !state.view.drawing) input = {};
  if (input.gesture == ViewGesture::kNone) StartGesture(state, input, mouse);

  switch (input.gesture) {
    case ViewGesture::kDraw:
      if (floor) state.path.editor.StrokeTo(*floor);
      break;
    case ViewGesture::kOrbit:
      state.view.camera.Orbit(mouse.delta);
      break;
    case ViewGesture::kPan:
      state.view.follow = false;
      state.view.camera.Pan(mouse.delta, viewport);
      break;
    case ViewGesture::kNone:
      break;
  }
  if (!mouse.ui_wants_mouse && viewport.Contains(mouse.position) &&
      mouse.wheel != 0.0f) {
    state.view.camera.Zoom(mouse.wheel);
  }
}

}  // namespace motiongraph::client
