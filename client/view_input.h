// Mouse input on the 3D view: draw the path with the left button (seed
// Algorithm 1 through PathEditor), orbit with the right button (or Alt+left),
// pan with the middle button (or Shift+right), zoom with the wheel. GL-free:
// the caller fills a MouseInput from GLFW/ImGui.
//
// Respecting ImGui (house style §5): a gesture starts only when ImGui does not
// want the mouse (io.WantCaptureMouse false) and the cursor is inside the scene
// viewport; once started it continues until its button is released, even across
// panels.
#ifndef MOTIONGRAPH_CLIENT_VIEW_INPUT_H_
#define MOTIONGRAPH_CLIENT_VIEW_INPUT_H_

#include <glm/vec2.hpp>

#include "client/app_state.h"

namespace motiongraph::client {

struct MouseInput {
  glm::vec2 position{0.0f};  // Framebuffer pixels, origin top-left.
  glm::vec2 delta{0.0f};     // Since the last frame, framebuffer pixels.
  bool down[3] = {false, false, false};     // Left, right, middle.
  bool pressed[3] = {false, false, false};  // Went down this frame.
  float wheel = 0.0f;  // Scroll steps, positive away from the user.
  bool shift = false, ctrl = false, alt = false;
  bool ui_wants_mouse = false;  // io.WantCaptureMouse.
};

enum class ViewGesture { kNone, kDraw, kOrbit, kPan };

// Per-frame input state of the view (which gesture the held button does).
struct ViewInputState {
  ViewGesture gesture = ViewGesture::kNone;
  int button = -1;
};

void HandleViewMouse(AppState& state, ViewInputState& input,
                     const MouseInput& mouse);

}  // namespace motiongraph::client

#endif  // MOTIONGRAPH_CLIENT_VIEW_INPUT_H_
