// Flag parsing and applying the options to the app state.
#include "client/options.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "common/base/file_io.h"
#include "common/base/status_macros.h"

namespace motiongraph::client {
namespace {

std::optional<PathPreset> PresetByName(const std::string& name) {
  if (name == "circle") return PathPreset::kCircle;
  if (name == "line") return PathPreset::kLine;
  if (name == "figure-eight" || name == "eight")
    return PathPreset::kFigureEight;
  if (name == "zigzag") return PathPreset::kZigzag;
  if (name == "spiral") return PathPreset::kSpiral;
  if (name == "hexagon") return PathPreset::kHexagon;
  return std::nullopt;
}

}  // namespace

std::optional<ClientOptions> ParseClientOptions(int argc, char** argv,
                                                int& exit_code) {
  ClientOptions o;
  CLI::App app{
      "motiongraph-client: draw a path on the floor, send it to a motiongraph "
      "server and watch "
      "the character walk it. With --screenshot it runs headless: renders, "
      "saves a PNG and "
      "exits (codes: 0 ok, 1 usage, 2 graphics, 3 server unreachable, 4 "
      "synthesis failed, 5 timeout, 6 cannot write the PNG, 7 with "
      "--wait-summary: the walk did not follow the path)."};
  app.add_option("--server", o.connection.address, "Server address host:port")
      ->capture_default_str();
  app.add_flag("--tls", o.connection.use_tls, "Connect with TLS");
  app.add_option("--tls-ca", o.connection.tls_ca_file,
                 "PEM file of trusted roots (TLS)")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-server-name", o.connection.tls_server_name,
                 "Name expected in the server certificate");
  app.add_option("--token-file", o.token_file,
                 "File holding the bearer token (else $MOTIONGRAPH_TOKEN)")
      ->check(CLI::ExistingFile);
  app.add_option("--graph", o.graph,
                 "Graph to use (default: the first listed)");
  app.add_option("--path", o.path_file, "Path file to load (.json or .csv)")
      ->check(CLI::ExistingFile);
  app.add_option("--preset", o.preset, "Preset path instead of --path")
      ->check(CLI::IsMember({"circle", "line", "figure-eight", "eight",
                             "zigzag", "spiral", "hexagon"}));
  app.add_option("--preset-size", o.preset_size_m,
                 "Preset size in metres (default: one the walks follow well)")
      ->check(CLI::Range(0.1, 50.0));
  namespace sp = search_parameters;
  auto search_option = [&app](const char* flag, const NumericParameter& p,
                              double& value) {
    app.add_option(flag, value, std::string(p.help))
        ->check(CLI::Range(p.min, p.max))
        ->capture_default_str();
  };
  search_option("--horizon", sp::kHorizon, o.horizon_s);
  search_option("--first-horizon", sp::kFirstHorizon, o.first_horizon_s);
  search_option("--keep-ratio", sp::kKeepRatio, o.keep_ratio);
  search_option("--cost-to-go", sp::kCostToGo, o.cost_to_go_s);
  search_option("--halt-radius", sp::kHaltRadius, o.halt_radius_m);
  search_option("--halt-min-fraction", sp::kHaltMinFraction,
                o.halt_min_fraction);
  app.add_option("--random-walk", o.random_walk_s,
                 "Headless: generate a random walk of this many seconds "
                 "instead of a path");
  app.add_option("--seed", o.seed, "Random walk seed")->capture_default_str();
  CLI::Option* drive = app.add_option(
      "--drive", o.drive_script,
      "Headless: drive instead of synthesizing, holding keys over "
      "playback time, e.g. \"w:2,a:2,shift+a:1,space:1\" (keys w a "
      "s d up down left right shift space none, joined by +)");
  std::string size;
  app.add_option(
      "--size", size,
      "Window size WIDTHxHEIGHT in screen pixels (default 1280x800)");
  app.add_option("--ui-scale", o.ui_scale, "UI scale (0: from the monitor)")
      ->check(CLI::Range(0.0f, 4.0f));
  app.add_option(
         "--msaa", o.msaa,
         "Multisampling of the 3D view: 0, 2, 4, 8 (default: 4, or 0 on a "
         "software "
         "renderer such as llvmpipe, where 4x costs about 3x the frame time)")
      ->check(CLI::IsMember({-1, 0, 2, 4, 8}));
  app.add_option("--shaders", o.shader_dir,
                 "Shader directory (default: beside the executable)");
  app.add_flag("!--no-vsync", o.vsync, "Do not wait for vertical sync");
  app.add_flag("--follow", o.follow, "Camera follows the character");
  app.add_flag("--hide-ui", o.hide_ui, "Start with the panels hidden (Tab)");
  app.add_flag("--help-overlay", o.show_help,
               "Start with the shortcut overlay shown (F1)");
  app.add_flag("--hide-metrics", o.hide_metrics,
               "Start with the metrics hidden (M)");
  app.add_option("--camera-yaw", o.camera_yaw, "Camera yaw in radians");
  app.add_option("--camera-pitch", o.camera_pitch, "Camera pitch in radians");
  app.add_option("--camera-distance", o.camera_distance,
                 "Camera distance in metres");
  app.add_option("--screenshot", o.screenshot,
                 "Headless: write the frame to this PNG and exit");
  app.add_option(
      "--sidecar", o.sidecar,
      "Headless: also write projected path/trail/skeleton positions as JSON");
  app.add_option("--frames", o.frames,
                 "Headless: playback frames (60 per second) before capture; a "
                 "drive counts them in motion time")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  app.add_flag("--wait-summary", o.wait_summary,
               "Headless: also wait for the metrics summary");
  app.add_option("--timeout", o.timeout_s,
                 "Headless: give up after this many seconds")
      ->capture_default_str();
  app.add_option("--speed", o.speed, "Playback speed")
      ->check(CLI::Range(-4.0, 4.0));
  app.add_flag("--loop", o.loop, "Loop playback");
  app.add_option("--measure-frames", o.measure_frames,
                 "Time N frames of rendering alone (glFinish each), print the "
                 "statistics, exit")
      ->check(CLI::Range(0, 100000));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    exit_code = app.exit(e) == 0 ? kExitOk : kExitUsage;
    return std::nullopt;
  }
  if (!size.empty()) {
    char rest = 0;
    if (std::sscanf(size.c_str(), "%dx%d%c", &o.width, &o.height, &rest) != 2 ||
        o.width < 320 || o.height < 240 || o.width > 8192 || o.height > 8192) {
      std::cerr << "motiongraph-client: --size expects WIDTHxHEIGHT between "
                   "320x240 and "
                   "8192x8192, got '"
                << size << "'\n";
      exit_code = kExitUsage;
      return std::nullopt;
    }
  }
  if (drive->count() > 0 && o.drive_script.empty()) {
    std::cerr << "motiongraph-client: --drive needs keys and seconds, e.g. "
                 "\"w:2,a:2\"\n";
    exit_code = kExitUsage;
    return std::nullopt;
  }
  if (!o.path_file.empty() && !o.preset.empty()) {
    std::cerr << "motiongraph-client: --path and --preset are exclusive\n";
    exit_code = kExitUsage;
    return std::nullopt;
  }
  return o;
}

absl::Status ApplyOptions(const ClientOptions& options, AppState& state) {
  ConnectionSettings connection = options.connection;
  if (!options.token_file.empty()) {
    MG_ASSIGN_OR_RETURN(std::string token,
                        ReadFile(options.token_file, 64 << 10));
    connection.token = std::string(absl::StripAsciiWhitespace(token));
  } else if (const char* env = std::getenv("MOTIONGRAPH_TOKEN");
             env != nullptr) {
    connection.token = env;
  }
  state.connection.edit = connection;
  state.connection.settings = connection;

  if (!options.path_file.empty()) {
    MG_RETURN_IF_ERROR(state.path.editor.Load(options.path_file));
    state.path.file = options.path_file;
  } else if (!options.preset.empty()) {
    const auto preset = PresetByName(options.preset);
    if (!preset)
      return absl::InvalidArgumentError(
          absl::StrCat("no preset '", options.preset, "'"));
    const double size = options.preset_size_m > 0.0
                            ? options.preset_size_m
                            : DefaultPresetSize(*preset);
    state.path.preset = *preset;
    state.path.preset_size_m[static_cast<int>(*preset)] =
        static_cast<float>(size);
    state.path.editor.SetPoints(MakePresetPath(*preset, size));
  }
  AppState::Synthesis& s = state.synthesis;
  s.graph = options.graph;
  s.horizon_s = static_cast<float>(options.horizon_s);
  s.first_horizon_s = static_cast<float>(options.first_horizon_s);
  s.keep_ratio = static_cast<float>(options.keep_ratio);
  s.cost_to_go_s = static_cast<float>(options.cost_to_go_s);
  s.halt_radius_m = static_cast<float>(options.halt_radius_m);
  s.halt_min_fraction = static_cast<float>(options.halt_min_fraction);
  s.seed = options.seed;
  if (options.random_walk_s > 0.0)
    s.walk_seconds = static_cast<float>(options.random_walk_s);

  if (!options.drive_script.empty()) {
    MG_ASSIGN_OR_RETURN(state.drive.script,
                        ParseDriveScript(options.drive_script));
  }

  state.playback.clock.SetSpeed(options.speed);
  state.playback.clock.SetLoop(options.loop);
  state.view.follow = options.follow;
  state.view.show_ui = !options.hide_ui;
  state.view.show_help = options.show_help;
  state.view.show_metrics = !options.hide_metrics;
  if (options.camera_yaw) state.view.camera.yaw = *options.camera_yaw;
  if (options.camera_pitch) state.view.camera.pitch = *options.camera_pitch;
  if (options.camera_distance)
    state.view.camera.distance = *options.camera_distance;
  return absl::OkStatus();
}

}  // namespace motiongraph::client
