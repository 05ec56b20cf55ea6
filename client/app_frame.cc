// The per-frame sequence: events -> network -> UI -> actions -> scene ->
// present (or capture).
#include "client/app_frame.h"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numeric>

#include "absl/strings/str_cat.h"
#include "backends/imgui_impl_glfw.h"
#include "backends/imgui_impl_opengl3.h"
#include "client/app_controller.h"
#include "client/app_drive.h"
#include "client/drive_ui.h"
#include "client/panels.h"
#include "client/screenshot.h"
#include "client/shader_program.h"
#include "client/ui_style.h"
#include "common/base/file_io.h"
#include "common/base/order_statistics.h"
#include "imgui.h"

namespace motiongraph::client {
namespace {

double NowMs() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Keys: every binding whose key went down this frame with exactly its
// modifiers.
void HandleShortcuts(ClientApp& app) {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantCaptureKeyboard) return;
  const int mods = (io.KeyShift ? kModShift : 0) | (io.KeyCtrl ? kModCtrl : 0) |
                   (io.KeyAlt ? kModAlt : 0);
  const bool driving = Driving(app.state);
  for (const Shortcut& s : Shortcuts()) {
    // While driving, the movement keys steer instead.
    if (driving && IsDriveKey(s.key, s.mods)) continue;
    // Stepping and speed keys repeat when held; the rest fire once per press.
    const bool repeat =
        s.action == Action::kStepBack || s.action == Action::kStepForward ||
        s.action == Action::kJumpBack || s.action == Action::kJumpForward;
    if (s.mods == mods && ImGui::IsKeyPressed(s.key, repeat)) {
      ApplyAction(app.state, *app.net, s.action);
    }
  }
}

void HandleMouse(ClientApp& app) {
  const ImGuiIO& io = ImGui::GetIO();
  const ImVec2 scale = io.DisplayFramebufferScale;
  MouseInput mouse;
  if (ImGui::IsMousePosValid()) {
    mouse.position =
        glm::vec2(io.MousePos.x * scale.x, io.MousePos.y * scale.y);
    mouse.delta =
        glm::vec2(io.MouseDelta.x * scale.x, io.MouseDelta.y * scale.y);
  } else {
    mouse.position = glm::vec2(-1.0f);
  }
  for (int b = 0; b < 3; ++b) {
    mouse.down[b] = io.MouseDown[b];
    mouse.pressed[b] = io.MouseClicked[b];
  }
  mouse.wheel = io.MouseWheel;
  mouse.shift = io.KeyShift;
  mouse.ctrl = io.KeyCtrl;
  mouse.alt = io.KeyAlt;
  mouse.ui_wants_mouse = io.WantCaptureMouse;
  HandleViewMouse(app.state, app.input, mouse);
}

void DrawUi(ClientApp& app) {
  AppState& state = app.state;
  const ImGuiIO& io = ImGui::GetIO();
  const float menu = DrawMainMenu(state);
  const UiLayout layout = ComputeLayout(state, menu, io.DisplaySize);
  // The scene's rectangle in framebuffer pixels (high-DPI: framebuffer !=
  // window size).
  const ImVec2 s = io.DisplayFramebufferScale;
  state.view.viewport = {
      layout.view_min.x * s.x, layout.view_min.y * s.y,
      std::max(1.0f, (layout.view_max.x - layout.view_min.x) * s.x),
      std::max(1.0f, (layout.view_max.y - layout.view_min.y) * s.y)};
  state.view.covered_right_px =
      layout.metrics_width > 0.0f
          ? std::min((layout.metrics_width + 2.0f * layout.margin) * s.x,
                     0.5f * state.view.viewport.width)
          : 0.0f;
  // The camera's target sits in the middle of what the overlay leaves free.
  state.view.camera.lens_shift_x =
      -state.view.covered_right_px / state.view.viewport.width;
  DrawSidebar(state, layout);
  DrawTimeline(state, layout);
  DrawMetricsPanel(state, layout);
  DrawViewOverlays(state, layout);
  DrawHelpOverlay(state, layout);
  DrawFileDialog(state);
}

// Median CPU time of the last frames and the frame rate, for the HUD and the
// metrics. The first frames (shader compilation, font upload) are left out.
void RecordFrameTime(AppState::Render& render, double frame_ms, double dt) {
  constexpr std::size_t kWindow = 60;
  constexpr int kWarmUpFrames = 3;
  if (++render.frames_drawn <= kWarmUpFrames) return;
  auto& history = render.frame_ms_history;
  history.push_back(static_cast<float>(frame_ms));
  if (history.size() > kWindow) history.erase(history.begin());
  std::vector<float> sorted = history;
  render.frame_ms = ValueAtRank(sorted, sorted.size() / 2);
  if (dt > 0.0) {
    const float fps = static_cast<float>(1.0 / dt);
    render.fps = render.fps == 0.0f ? fps : 0.9f * render.fps + 0.1f * fps;
  }
}

void FinishMeasurement(ClientApp& app) {
  std::vector<double> ms = app.measured_ms;
  std::sort(ms.begin(), ms.end());
  const double mean = std::accumulate(ms.begin(), ms.end(), 0.0) / ms.size();
  int fb_width = 0, fb_height = 0;
  glfwGetFramebufferSize(app.window, &fb_width, &fb_height);
  std::printf(
      "render-only frame time over %zu frames at %dx%d, msaa %d: mean %.2f ms, "
      "median %.2f ms, "
      "p95 %.2f ms, min %.2f ms (%s)\n",
      ms.size(), fb_width, fb_height, app.renderer.samples(), mean,
      ms[ms.size() / 2], ms[std::min(ms.size() - 1, ms.size() * 95 / 100)],
      ms.front(), reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
}

}  // namespace

float UiScaleFor(const ClientOptions& options, GLFWwindow* window) {
  if (options.ui_scale > 0.0f) return options.ui_scale;
  float x = 1.0f, y = 1.0f;
  glfwGetWindowContentScale(window, &x, &y);
  // Where window coordinates are already logical points (macOS, Wayland:
  // the framebuffer is larger than the window), that ratio carries part of
  // the content scale and the UI, laid out in window coordinates, must not
  // be scaled by it again. On X11 and Windows the ratio is 1.
  int window_w = 0, window_h = 0, fb_w = 0, fb_h = 0;
  glfwGetWindowSize(window, &window_w, &window_h);
  glfwGetFramebufferSize(window, &fb_w, &fb_h);
  const float fb_ratio =
      window_w > 0 && fb_w > 0 ? static_cast<float>(fb_w) / window_w : 1.0f;
  return std::clamp(std::max(x, y) / std::max(1.0f, fb_ratio), 0.5f, 4.0f);
}

int StartApp(ClientApp& app, std::unique_ptr<NetworkPort> net) {
  const ClientOptions& options = app.options;
  AppState& state = app.state;
  state.render.ui_scale = UiScaleFor(options, app.window);
  ApplyUiStyle(state.render.ui_scale);
  if (const absl::Status s = ApplyOptions(options, state); !s.ok()) {
    std::fprintf(stderr, "motiongraph-client: %s\n", s.ToString().c_str());
    return kExitUsage;
  }
  auto shader_dir = FindShaderDir(options.shader_dir);
  if (shader_dir.ok()) {
    state.render.shader_dir = *shader_dir;
    if (!app.renderer.Init(*shader_dir, options.msaa).ok()) {
      state.render.shader_error = app.renderer.shader_error();
    }
  } else {
    state.render.shader_error = std::string(shader_dir.status().message());
  }
  if (!state.render.shader_error.empty()) {
    std::fprintf(stderr, "motiongraph-client: %s\n",
                 state.render.shader_error.c_str());
  }
  app.net = std::move(net);
  state.now_s = MonotonicSeconds();
  app.last_frame_s = state.now_s;
  if (!options.screenshot.empty()) {
    app.headless.emplace(
        HeadlessPlan{options.frames, options.random_walk_s > 0.0,
                     !options.drive_script.empty(), options.wait_summary,
                     options.timeout_s},
        state.now_s);
  } else {
    app.measure_left = options.measure_frames;
  }
  app.frame_path_pending = !options.camera_distance.has_value() &&
                           !state.path.editor.points().empty();
  Connect(state, *app.net);
  return kExitOk;
}

bool RunFrame(ClientApp& app) {
  AppState& state = app.state;
  // Minimised, swaps return at once: wait for events (up to 50 ms, so the
  // network keeps being drained) instead of spinning a core.
  if (glfwGetWindowAttrib(app.window, GLFW_ICONIFIED)) {
    glfwWaitEventsTimeout(0.05);
  } else {
    glfwPollEvents();
  }
  const double now = MonotonicSeconds();
  const double dt = std::clamp(now - app.last_frame_s, 0.0, 0.25);
  app.last_frame_s = now;
  state.now_s = now;

  // High-DPI: the window moved to a monitor with another scale; re-rasterise
  // the fonts.
  // (Not while minimised: a 0x0 framebuffer says nothing about the scale.)
  if (const float scale = UiScaleFor(app.options, app.window);
      scale != state.render.ui_scale &&
      !glfwGetWindowAttrib(app.window, GLFW_ICONIFIED)) {
    state.render.ui_scale = scale;
    ApplyUiStyle(scale);
    ImGui_ImplOpenGL3_DestroyFontsTexture();
    ImGui_ImplOpenGL3_CreateFontsTexture();
  }

  DrainNetwork(state, *app.net);
  TickConnection(state, *app.net);
  const bool capture =
      app.headless && app.headless->BeforeFrame(state, *app.net);

  const double ui_start = NowMs();
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  ReadDriveInput(app.window, state);
  HandleShortcuts(app);
  HandleMouse(app);
  TickDrive(state, *app.net);
  AdvancePlayback(state, app.headless ? HeadlessDirector::kFrameStepS : dt);
  DrawUi(app);
  if (app.frame_path_pending) {
    app.frame_path_pending = false;
    const bool follow = state.view.follow;
    ApplyAction(state, *app.net, Action::kFramePath);
    state.view.follow = follow;
  }
  ApplyPendingActions(state, *app.net);
  if (state.render.reload_requested) {
    state.render.reload_requested = false;
    const absl::Status status = app.renderer.ReloadShaders();
    state.render.shader_error = app.renderer.shader_error();
    PostNotice(
        state, status.ok() ? NoticeLevel::kInfo : NoticeLevel::kError,
        status.ok() ? "Shaders reloaded" : "Shader errors: see the window");
  }

  const bool measuring = app.measure_left > 0 && !app.headless;
  const double render_start = NowMs();
  const SceneFrame frame = BuildSceneFrame(state);
  int fb_width = 0, fb_height = 0;
  glfwGetFramebufferSize(app.window, &fb_width, &fb_height);
  glViewport(0, 0, fb_width, fb_height);
  glClearColor(0.08f, 0.09f, 0.10f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  if (fb_width > 0 && fb_height > 0)
    app.renderer.Render(frame, fb_width, fb_height);
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  if (measuring) {
    glFinish();
    app.measured_ms.push_back(NowMs() - render_start);
    if (--app.measure_left == 0) {
      FinishMeasurement(app);
      return false;
    }
  }
  // Smoothed CPU cost of the frame (UI + scene submission), for the HUD and
  // metrics.
  RecordFrameTime(state.render, NowMs() - ui_start, dt);

  if (capture) {
    const ImVec2 s = ImGui::GetIO().DisplayFramebufferScale;
    app.exit_code = app.headless->exit_code();
    const absl::Status png =
        CaptureFramebuffer(app.options.screenshot, fb_width, fb_height);
    absl::Status sidecar = absl::OkStatus();
    if (png.ok() && !app.options.sidecar.empty()) {
      sidecar = WriteFileAtomically(
          app.options.sidecar,
          SidecarJson(state, frame, fb_width, fb_height,
                      DrawnImGuiWindows(s.x, s.y), app.exit_code));
    }
    if (!png.ok() || !sidecar.ok()) {
      std::fprintf(stderr, "motiongraph-client: %s\n",
                   (png.ok() ? sidecar : png).ToString().c_str());
      app.exit_code = kExitScreenshot;
    }
    std::fprintf(stderr,
                 "motiongraph-client: wrote %s (connection %s, stream %s, "
                 "frame %d of %d)\n",
                 app.options.screenshot.c_str(),
                 ConnectionStatusName(state.connection.status),
                 StreamPhaseName(state.synthesis.stream.phase()),
                 state.playback.clock.current_frame(),
                 state.synthesis.stream.frames());
    if (app.options.measure_frames > 0) {
      app.headless.reset();  // Now time rendering alone.
      app.measure_left = app.options.measure_frames;
    } else {
      return false;
    }
  }
  glfwSwapBuffers(app.window);
  return !glfwWindowShouldClose(app.window) && !state.quit_requested;
}

}  // namespace motiongraph::client
