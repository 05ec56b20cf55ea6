// motiongraph-client: the desktop client. Linear as house style §5 asks: flags
// -> GLFW -> window
// -> GL loader -> ImGui -> app state -> loop -> cleanup in reverse order.
#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdio>
#include <memory>

#include "backends/imgui_impl_glfw.h"
#include "backends/imgui_impl_opengl3.h"
#include "client/app_frame.h"
#include "client/grpc_network.h"
#include "client/options.h"
#include "imgui.h"

namespace {

void OnGlfwError(int code, const char* description) {
  std::fprintf(stderr, "motiongraph-client: GLFW error %d: %s\n", code,
               description);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace motiongraph::client;
  int exit_code = kExitOk;
  auto options = ParseClientOptions(argc, argv, exit_code);
  if (!options) return exit_code;
  const bool headless = !options->screenshot.empty();

  // GLFW and the window: OpenGL 3.3 core, forward compatible (what macOS and
  // Mesa both give).
  glfwSetErrorCallback(OnGlfwError);
  if (!glfwInit()) return kExitGraphics;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  // High-DPI: the size is in screen units, scaled to the monitor.
  glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE);
  glfwWindowHint(GLFW_RESIZABLE, headless ? GLFW_FALSE : GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(options->width, options->height,
                                        "motiongraph", nullptr, nullptr);
  if (window == nullptr) {
    glfwTerminate();
    return kExitGraphics;
  }
  // Below this the panels cannot be laid out usefully.
  if (!headless) {
    glfwSetWindowSizeLimits(window, 640, 400, GLFW_DONT_CARE, GLFW_DONT_CARE);
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(options->vsync && !headless ? 1 : 0);

  // GL loader: libepoxy resolves entry points lazily; it only needs a current
  // context.
  if (epoxy_gl_version() < 33) {
    std::fprintf(
        stderr,
        "motiongraph-client: OpenGL 3.3 needed, the context has %d.%d\n",
        epoxy_gl_version() / 10, epoxy_gl_version() % 10);
    glfwDestroyWindow(window);
    glfwTerminate();
    return kExitGraphics;
  }

  // Dear ImGui with its GLFW and OpenGL 3 backends.
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  // No imgui.ini beside wherever we were started.
  ImGui::GetIO().IniFilename = nullptr;
  ImGui_ImplGlfw_InitForOpenGL(window, /*install_callbacks=*/true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  // App state, network and renderer.
  int result = kExitOk;
  {
    auto app = std::make_unique<ClientApp>();
    app->window = window;
    app->options = *options;
    result = StartApp(*app, std::make_unique<GrpcNetwork>());

    // The loop.
    bool running = result == kExitOk;
    while (running) running = RunFrame(*app);
    if (result == kExitOk) result = app->exit_code;
    // A headless run whose shaders failed drew an incomplete scene.
    if (result == kExitOk && headless &&
        !app->state.render.shader_error.empty()) {
      result = kExitGraphics;
    }
    // Cleanup in reverse: the app (network threads, GL objects) before ImGui
    // and the context.
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return result;
}
