// Command-line options of motiongraph-client (parsed with CLI11). Everything
// the UI can edit can also be set here, so scripts and the headless mode need
// no clicks.
#ifndef MOTIONGRAPH_CLIENT_OPTIONS_H_
#define MOTIONGRAPH_CLIENT_OPTIONS_H_

#include <optional>
#include <string>

#include "client/app_state.h"

namespace motiongraph::client {

// Exit codes of the client (the headless mode documents its outcome with them).
inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 1;  // Bad flags or unreadable input files.
inline constexpr int kExitGraphics =
    2;  // No window/GL 3.3, or shaders failed to build.
inline constexpr int kExitUnreachable =
    3;  // The server could not be reached (or refused us).
inline constexpr int kExitStreamFailed =
    4;  // The server answered, but synthesis failed.
inline constexpr int kExitTimeout =
    5;  // Headless: the motion did not arrive in time.
inline constexpr int kExitScreenshot =
    6;  // Headless: the PNG or sidecar could not be written.
// Headless, with the summary waited for: the motion arrived, but the walk did
// not follow the path (its outcome is not reached-the-end).
inline constexpr int kExitNotFollowed = 7;

struct ClientOptions {
  ConnectionSettings connection;
  std::string token_file;
  std::string graph;
  std::string path_file;
  std::string preset;  // circle, line, figure-eight, zigzag, spiral, hexagon
  double preset_size_m = 0.0;  // 0: DefaultPresetSize().
  // Search numbers: defaults and ranges from search_parameters.h.
  double horizon_s = search_parameters::kHorizon.default_value;
  double first_horizon_s = search_parameters::kFirstHorizon.default_value;
  double keep_ratio = search_parameters::kKeepRatio.default_value;
  double cost_to_go_s = search_parameters::kCostToGo.default_value;
  double halt_radius_m = search_parameters::kHaltRadius.default_value;
  double halt_min_fraction = search_parameters::kHaltMinFraction.default_value;
  double random_walk_s =
      0.0;  // > 0: headless runs a random walk of this length.
  int seed = 1;
  // Non-empty: headless drives with these keys (ParseDriveScript's syntax,
  // e.g. "w:2,a:2") instead of synthesizing.
  std::string drive_script;

  // Window and rendering.
  int width = 1280;
  int height = 800;
  float ui_scale = 0.0f;  // 0: the monitor's content scale.
  int msaa = -1;          // -1: 4 on GPUs, 0 on software renderers (llvmpipe).
  std::string shader_dir;
  bool vsync = true;

  // View.
  bool follow = false;
  bool hide_ui = false;
  bool show_help = false;
  bool hide_metrics = false;
  std::optional<float> camera_yaw, camera_pitch, camera_distance;

  // Headless.
  std::string screenshot;  // Non-empty: render, capture to this PNG, exit.
  std::string sidecar;     // JSON with projected positions ("" = none).
  int frames = 180;  // Playback frames (at 60 per second) before the capture.
  bool wait_summary = false;
  double timeout_s = 60.0;
  double speed = 1.0;
  bool loop = false;
  // > 0: after the capture (or from the start without --screenshot), time this
  // many frames of rendering alone (scene + UI, glFinish each) and print the
  // statistics.
  int measure_frames = 0;
};

// Parses argv. Returns the options, or the exit code to leave with (0 after
// --help).
std::optional<ClientOptions> ParseClientOptions(int argc, char** argv,
                                                int& exit_code);

// Puts the options into a fresh AppState (connection, path, parameters, view).
// Reading the path or token file can fail: the status names the file.
absl::Status ApplyOptions(const ClientOptions& options, AppState& state);

}  // namespace motiongraph::client

#endif  // MOTIONGRAPH_CLIENT_OPTIONS_H_
