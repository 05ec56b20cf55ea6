// User actions (keys, menus, buttons), files and playback: AppState
// transitions.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>

#include "absl/strings/str_cat.h"
#include "client/app_controller.h"
#include "client/app_drive.h"
#include "common/io/motion_io.h"

namespace motiongraph::client {
namespace {

void ApplyPreset(AppState& state, PathPreset preset) {
  state.path.preset = preset;
  float& size = state.path.preset_size_m[static_cast<int>(preset)];
  if (!(size > 0.0f)) size = static_cast<float>(DefaultPresetSize(preset));
  state.path.editor.SetPoints(MakePresetPath(preset, size));
}

void OpenFileDialog(AppState& state, FileDialogMode mode) {
  AppState::Files& f = state.files;
  f.mode = mode;
  f.error.clear();
  std::error_code ec;
  if (f.directory.empty())
    f.directory = std::filesystem::current_path(ec).string();
  const std::string& last = mode == FileDialogMode::kExportMotion
                                ? state.synthesis.export_file
                                : state.path.file;
  if (!last.empty()) {
    const std::filesystem::path p(last);
    f.directory =
        p.parent_path().empty() ? f.directory : p.parent_path().string();
    f.name = p.filename().string();
  } else {
    f.name = mode == FileDialogMode::kExportMotion ? "motion.bvh"
             : mode == FileDialogMode::kSavePath   ? "path.json"
                                                   : "";
  }
}

// Frame-accurate jump by whole seconds.
void JumpSeconds(PlaybackClock& clock, double seconds) {
  clock.Scrub(clock.time_s() + seconds);
}

void FramePath(AppState& state) {
  const auto& points = state.path.editor.points();
  glm::vec2 lo(-1.0f), hi(1.0f);
  if (!points.empty()) {
    lo = hi = glm::vec2(points[0]);
    for (const glm::dvec2& p : points) {
      lo = glm::min(lo, glm::vec2(p));
      hi = glm::max(hi, glm::vec2(p));
    }
  }
  // Include the motion's trail, which may leave the path.
  for (const glm::vec3& r : state.synthesis.stream.motion().root_positions) {
    lo = glm::min(lo, glm::vec2(r.x, r.z));
    hi = glm::max(hi, glm::vec2(r.x, r.z));
  }
  state.view.follow = false;
  // Fit the part of the view the metrics overlay leaves free (the lens shift
  // centres the target there).
  const Viewport& vp = state.view.viewport;
  const float covered = state.view.covered_right_px;
  state.view.camera.Frame(lo, hi,
                          (vp.width - covered) / std::max(vp.height, 1.0f));
}

}  // namespace

absl::Status LoadPath(AppState& state, const std::string& file) {
  const absl::Status status = state.path.editor.Load(file);
  if (!status.ok()) {
    PostNotice(state, NoticeLevel::kError,
               absl::StrCat("Cannot load path: ", status.message()));
    return status;
  }
  state.path.file = file;
  PostNotice(state, NoticeLevel::kInfo,
             absl::StrCat("Loaded ", state.path.editor.points().size(),
                          " points from ", file));
  return status;
}

absl::Status SavePath(AppState& state, const std::string& file) {
  const absl::Status status =
      state.path.editor.Save(file, state.synthesis.motion_kind);
  if (!status.ok()) {
    PostNotice(state, NoticeLevel::kError,
               absl::StrCat("Cannot save path: ", status.message()));
    return status;
  }
  state.path.file = file;
  PostNotice(state, NoticeLevel::kInfo,
             absl::StrCat("Saved the path to ", file));
  return status;
}

absl::Status ExportMotion(AppState& state, const std::string& file) {
  const StreamAssembler& stream = state.synthesis.stream;
  absl::Status status;
  if (!stream.has_header() || stream.frames() == 0) {
    status =
        absl::FailedPreconditionError("no motion received yet: Generate first");
  } else {
    status = WriteMotionFile(file, stream.skeleton(), stream.motion());
  }
  if (!status.ok()) {
    PostNotice(state, NoticeLevel::kError,
               absl::StrCat("Cannot export: ", status.message()));
    return status;
  }
  state.synthesis.export_file = file;
  PostNotice(state, NoticeLevel::kInfo,
             absl::StrCat("Exported ", stream.frames(), " frames to ", file));
  return status;
}

void ApplyAction(AppState& state, NetworkPort& net, Action action) {
  PlaybackClock& clock = state.playback.clock;
  switch (action) {
    case Action::kGenerate:
      (void)Generate(state, net);
      break;
    case Action::kRandomWalk:
      (void)StartRandomWalk(state, net);
      break;
    case Action::kDrive:
      ToggleDrive(state, net);
      break;
    case Action::kCancel:
      // Escape closes what is open first, then ends a drive (as Stop
      // driving does, so the motion so far is kept) or cancels the search;
      // a second Escape cancels a drive whose end never came.
      if (state.view.show_help) {
        state.view.show_help = false;
      } else if (state.view.drawing) {
        state.path.editor.CancelStroke();
        state.view.drawing = false;
      } else if (Driving(state) && !state.drive.ending) {
        StopDrive(state, net);
      } else {
        // A search, or a drive already asked to end that has not (a second
        // Escape cancels it).
        CancelStream(state, net);
      }
      break;
    case Action::kPlayPause:
      clock.TogglePlay();
      break;
    case Action::kStepBack:
      clock.StepFrames(-1);
      break;
    case Action::kStepForward:
      clock.StepFrames(1);
      break;
    case Action::kJumpBack:
      JumpSeconds(clock, -1.0);
      break;
    case Action::kJumpForward:
      JumpSeconds(clock, 1.0);
      break;
    case Action::kRestart:
      clock.Scrub(0.0);
      break;
    case Action::kGoToEnd:
      clock.Scrub(clock.available_duration_s());
      break;
    case Action::kToggleLoop:
      clock.SetLoop(!clock.loop());
      break;
    case Action::kSlower: {
      // Halve the magnitude, keep the direction, never reach 0.
      const double s = clock.speed() * 0.5;
      clock.SetSpeed(std::abs(s) < 0.125 ? std::copysign(0.125, clock.speed())
                                         : s);
      break;
    }
    case Action::kFaster:
      clock.SetSpeed(clock.speed() == 0.0 ? 0.125 : clock.speed() * 2.0);
      break;
    case Action::kToggleFollow:
      state.view.follow = !state.view.follow;
      break;
    case Action::kFramePath:
      FramePath(state);
      break;
    case Action::kUndo:
      state.path.editor.Undo();
      break;
    case Action::kRedo:
      state.path.editor.Redo();
      break;
    case Action::kClearPath:
      state.path.editor.Clear();
      break;
    case Action::kPresetCircle:
      ApplyPreset(state, PathPreset::kCircle);
      break;
    case Action::kPresetLine:
      ApplyPreset(state, PathPreset::kLine);
      break;
    case Action::kPresetFigureEight:
      ApplyPreset(state, PathPreset::kFigureEight);
      break;
    case Action::kPresetZigzag:
      ApplyPreset(state, PathPreset::kZigzag);
      break;
    case Action::kPresetSpiral:
      ApplyPreset(state, PathPreset::kSpiral);
      break;
    case Action::kPresetHexagon:
      ApplyPreset(state, PathPreset::kHexagon);
      break;
    case Action::kOpenPath:
      OpenFileDialog(state, FileDialogMode::kOpenPath);
      break;
    case Action::kSavePath:
      OpenFileDialog(state, FileDialogMode::kSavePath);
      break;
    case Action::kExportMotion:
      OpenFileDialog(state, FileDialogMode::kExportMotion);
      break;
    case Action::kReconnect:
      Connect(state, net);
      break;
    case Action::kToggleUi:
      state.view.show_ui = !state.view.show_ui;
      break;
    case Action::kToggleHelp:
      state.view.show_help = !state.view.show_help;
      break;
    case Action::kToggleMetrics:
      state.view.show_metrics = !state.view.show_metrics;
      break;
    case Action::kReloadShaders:
      state.render.reload_requested = true;
      break;
    case Action::kQuit:
      state.quit_requested = true;
      break;
  }
}

void ApplyPendingActions(AppState& state, NetworkPort& net) {
  std::vector<Action> actions;
  actions.swap(state.pending_actions);
  for (Action a : actions) ApplyAction(state, net, a);
}

void AdvancePlayback(AppState& state, double dt_s) {
  PlaybackClock& clock = state.playback.clock;
  clock.Advance(dt_s);
  const Clip& motion = state.synthesis.stream.motion();
  std::optional<glm::vec3>& last_root = state.view.follow_last_root;
  if (!state.view.follow || motion.num_frames() == 0) {
    last_root.reset();
    return;
  }
  const FrameBlend blend = clock.Blend();
  const glm::vec3 root =
      glm::mix(motion.root_positions[blend.frame0],
               motion.root_positions[blend.frame1], blend.alpha);
  glm::vec3& target = state.view.camera.target;
  // The target moves with the character (so a run is not trailed by
  // speed / rate, 0.6 m at 3.5 m/s), unless playback jumped: a loop, a seek
  // or a new stream moves the root further than anyone runs (10 m/s of
  // playback) in this frame, and more than 0.5 m.
  const double largest_step_m =
      0.5 + 10.0 * std::max(dt_s, 0.0) * std::fabs(clock.speed());
  if (last_root.has_value()) {
    const glm::vec3 step = root - *last_root;
    if (std::hypot(step.x, step.z) < largest_step_m) {
      target.x += step.x;
      target.z += step.z;
    }
  }
  last_root = root;
  // Then close 1 - e^{-6 dt} of the remaining gap per frame (the offset left
  // when follow is switched on, or after a jump).
  const float k =
      1.0f - static_cast<float>(std::exp(-6.0 * std::max(dt_s, 0.0)));
  target.x += (root.x - target.x) * k;
  target.z += (root.z - target.z) * k;
  target.y += (0.9f - target.y) * k;
}

}  // namespace motiongraph::client
