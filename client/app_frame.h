// One frame of the client (input, network events, UI, scene, capture), called
// by main.cc's loop. Owns nothing GL-global: main.cc creates the window, the GL
// context and ImGui in order and destroys them in reverse; ClientApp only
// bundles what a frame needs.
#ifndef MOTIONGRAPH_CLIENT_APP_FRAME_H_
#define MOTIONGRAPH_CLIENT_APP_FRAME_H_

#include <memory>
#include <optional>
#include <vector>

#include "client/app_state.h"
#include "client/headless.h"
#include "client/network.h"
#include "client/options.h"
#include "client/scene_renderer.h"
#include "client/view_input.h"

struct GLFWwindow;

namespace motiongraph::client {

struct ClientApp {
  GLFWwindow* window = nullptr;
  ClientOptions options;
  AppState state;
  std::unique_ptr<NetworkPort> net;
  SceneRenderer renderer;
  ViewInputState input;
  std::optional<HeadlessDirector> headless;
  double last_frame_s = 0.0;
  int exit_code = 0;
  bool frame_path_pending =
      false;  // Centre on the path once the view has a size.
  // --measure-frames: timings in milliseconds of frames rendered with glFinish.
  int measure_left = 0;
  std::vector<double> measured_ms;
};

// The UI scale: --ui-scale, else the window's content scale (high-DPI
// monitors).
float UiScaleFor(const ClientOptions& options, GLFWwindow* window);

// Fills the app from app.options once window, GL context and ImGui exist:
// style, state, shaders (errors are kept for the UI, not fatal), the network,
// the headless plan, and the first connection attempt. Returns kExitOk, or
// kExitUsage when a file named by the options cannot be read.
int StartApp(ClientApp& app, std::unique_ptr<NetworkPort> net);

// Runs one frame. Returns false when the loop should end (quit, window closed,
// headless done); app.exit_code then holds the process exit code.
bool RunFrame(ClientApp& app);

}  // namespace motiongraph::client

#endif  // MOTIONGRAPH_CLIENT_APP_FRAME_H_
