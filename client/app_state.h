// Everything the client knows, in one struct with a nested struct per panel
// (house style §5). Panels read and edit it; the controller (app_controller.h)
// applies network events and actions to it; the renderer draws from it. No GL,
// no gRPC objects: it is unit-testable.
//
// Times are MonotonicSeconds(); lengths metres; screen positions framebuffer
// pixels.
#ifndef MOTIONGRAPH_CLIENT_APP_STATE_H_
#define MOTIONGRAPH_CLIENT_APP_STATE_H_

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "client/body_model.h"
#include "client/camera.h"
#include "client/drive_controller.h"
#include "client/network.h"
#include "client/path_editor.h"
#include "client/playback_clock.h"
#include "client/shortcuts.h"
#include "client/stream_assembler.h"
#include "common/synthesis/search_parameters.h"

namespace motiongraph::client {

enum class ConnectionStatus {
  kDisconnected,  // Never connected, or the user disconnected.
  kConnecting,    // An attempt is in flight.
  kConnected,     // The last ListGraphs succeeded.
  kUnreachable,   // The last attempt failed (down, refused, timed out); a retry
                  // is scheduled.
  kRejected,  // The server refused us (token, TLS, bad address): no retry until
              // edited.
};
const char* ConnectionStatusName(ConnectionStatus status);

enum class NoticeLevel { kInfo, kWarning, kError };
struct Notice {
  NoticeLevel level = NoticeLevel::kInfo;
  std::string text;
  double time_s = 0.0;  // When it was posted.
  // Its overlay's height when last drawn (pixels; 0 before), to place it
  // before it is drawn again.
  float height_px = 0.0f;
};

enum class FileDialogMode { kNone, kOpenPath, kSavePath, kExportMotion };

struct AppState {
  struct Connection {
    ConnectionSettings settings;  // In use.
    ConnectionSettings
        edit;  // Being edited in the panel; applied by "Connect".
    ConnectionStatus status = ConnectionStatus::kDisconnected;
    absl::Status last_error;
    std::vector<v1::GraphSummary> graphs;
    std::uint64_t attempt_id =
        0;  // The attempt whose answer we wait for (0: none).
    std::uint64_t next_attempt_id = 1;
    int failures = 0;  // Consecutive failed attempts.
    double next_check_s =
        0.0;  // Next retry (unreachable) or liveness check (connected).
    double round_trip_ms = 0.0;
    bool auto_reconnect = true;
  } connection;

  struct PathPanel {
    PathEditor editor;
    PathPreset preset = PathPreset::kCircle;
    float preset_size_m[kNumPathPresets] =
        {};            // Per preset; 0 = DefaultPresetSize().
    std::string file;  // Last loaded or saved path file.
    // The motion kind strokes drawn from now on ask for (a graph label, e.g.
    // "run": Shift+drag appends one, so a path can walk here and run there);
    // "" leaves their segments to Synthesis::motion_kind.
    std::string stroke_kind;
  } path;

  struct Synthesis {
    std::string graph;  // Selected graph name ("" = first listed).
    // Search numbers (common/synthesis/search_parameters.h: defaults and
    // ranges defined once).
    float horizon_s = search_parameters::kHorizon.default_value;
    float first_horizon_s = search_parameters::kFirstHorizon.default_value;
    float keep_ratio = search_parameters::kKeepRatio.default_value;
    float halt_radius_m = search_parameters::kHaltRadius.default_value;
    float halt_min_fraction = search_parameters::kHaltMinFraction.default_value;
    // 0: Kovar's objective
    float cost_to_go_s = search_parameters::kCostToGo.default_value;
    // Footskate cleanup on the server (planted feet kept still) and how
    // transitions are played (false: Kovar's linear blend).
    bool cleanup = true;
    bool inertialized = false;
    // A graph label the walk keeps to ("walk", "run"...); "" = any.
    std::string motion_kind;
    float path_spacing_m = search_parameters::kPathSpacing.default_value;
    float walk_seconds = 12.0f;
    int seed = 1;
    bool random_walk = false;     // What the current/last stream is.
    std::uint64_t stream_id = 0;  // The stream we listen to (0: none).
    std::uint64_t next_stream_id = 1;
    bool cancelling = false;
    StreamAssembler stream;
    BodyModel body;           // Rebuilt when a header arrives.
    std::string export_file;  // Last export target.
  } synthesis;

  struct Playback {
    PlaybackClock clock;
  } playback;

  // Drive mode (app_drive.h): a Steer session as the app's stream.
  struct Drive {
    bool active = false;  // The synthesis stream is this drive's.
    bool ending = false;  // `end` sent; waiting for the summary.
    std::uint64_t stream_id = 0;
    DriveController controller;
    // What the user holds this frame (read by the frame loop, or scripted).
    DriveKeys keys;
    GamepadInput pad;
    std::string gamepad_name;  // "" = none connected
    float walk_speed_m_s = 1.3f;
    float run_speed_m_s = 3.5f;
    float lead_s = 0.1f;
    bool branch_and_bound = false;
    double last_lead_s = 0.0;  // SteerStatus.lead_s of the newest chunk
    // Headless: keys over playback time (--drive).
    std::vector<DriveScriptStep> script;
  } drive;

  struct View {
    OrbitCamera camera;
    Viewport viewport;  // Where the scene is drawn this frame.
    // Width at the viewport's right under the metrics overlay.
    float covered_right_px = 0.0f;
    bool follow = false;  // Camera target tracks the character.
    // The root where the follow camera last saw it, to carry the target
    // along with the character's motion (AdvancePlayback); unset after a
    // jump in playback.
    std::optional<glm::vec3> follow_last_root;
    bool show_ui = true;
    bool show_help = false;
    bool show_metrics = true;
    // Where the Metrics overlay was drawn this frame (window coordinates;
    // bottom 0 when hidden), so notices below it can move out of its way.
    float metrics_panel_left_x = 0.0f;
    float metrics_panel_bottom_y = 0.0f;
    bool show_path = true;
    bool show_trail = true;
    bool show_shadows = true;
    // Discs under the feet where a foot is planted
    // (StreamHeader.contact_joints).
    bool show_contacts = true;
    bool drawing = false;  // A left-button stroke is in progress.
    bool has_cursor_floor = false;
    glm::dvec2 cursor_floor{
        0.0};  // Floor point under the mouse (when has_cursor_floor).
  } view;

  struct Render {
    std::string shader_dir;
    std::string
        shader_error;  // Compile/link log of the last (re)load, "" if fine.
    bool reload_requested = false;
    float frame_ms = 0.0f;  // Median CPU time of recent frames (UI + scene).
    float fps = 0.0f;
    int frames_drawn = 0;
    float ui_scale = 1.0f;
    std::vector<float>
        frame_ms_history;  // The last frames' times, oldest first.
  } render;

  struct Files {
    FileDialogMode mode = FileDialogMode::kNone;
    std::string directory;  // Shown in the dialog.
    std::string name;       // File name being typed.
    std::string error;
  } files;

  std::deque<Notice> notices;           // Newest last; old ones expire.
  std::vector<Action> pending_actions;  // Requested by panels this frame.
  bool quit_requested = false;
  double now_s = 0.0;
};

// Posts a notice (kept for a few seconds, at most a handful at a time).
void PostNotice(AppState& state, NoticeLevel level, std::string text);

}  // namespace motiongraph::client

#endif  // MOTIONGRAPH_CLIENT_APP_STATE_H_
