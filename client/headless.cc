// Headless sequencing and the sidecar JSON.
#include "client/headless.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <span>

#include "client/app_controller.h"
#include "client/app_drive.h"
#include "client/options.h"
#include "common/base/json.h"
#include "common/graph/window_distance.h"

namespace motiongraph::client {

bool HeadlessDirector::Finish(int exit_code, int settle_frames) {
  if (settle_ < 0) {
    exit_code_ = exit_code;
    settle_ = settle_frames;
  }
  return false;
}

bool HeadlessDirector::BeforeFrame(AppState& state, NetworkPort& net) {
  if (done_) return false;
  if (settle_ >= 0) {
    if (settle_-- > 0) return false;
    done_ = true;
    return true;
  }
  if (state.now_s - start_s_ > plan_.timeout_s) return Finish(kExitTimeout, 1);
  const ConnectionStatus status = state.connection.status;
  if (!started_) {
    if (status == ConnectionStatus::kUnreachable ||
        status == ConnectionStatus::kRejected) {
      state.connection.auto_reconnect =
          false;  // Show the error as it is; do not retry.
      return Finish(kExitUnreachable, kErrorFrames);
    }
    if (status != ConnectionStatus::kConnected ||
        state.connection.graphs.empty())
      return false;
    // --graph names a graph the server does not serve: a usage error, as
    // the Python example's NOT_FOUND, not a walk on another graph.
    if (const std::string missing = MissingGraph(state); !missing.empty()) {
      std::fprintf(stderr,
                   "motiongraph-client: --graph %s: not on this server (%s)\n",
                   missing.c_str(), ListedGraphs(state).c_str());
      return Finish(kExitUsage, kErrorFrames);
    }
    const absl::Status s = plan_.drive         ? StartDrive(state, net)
                           : plan_.random_walk ? StartRandomWalk(state, net)
                                               : Generate(state, net);
    if (!s.ok()) {
      std::fprintf(stderr, "motiongraph-client: %s\n",
                   std::string(s.message()).c_str());
      return Finish(kExitUsage, kErrorFrames);
    }
    started_ = true;
    return false;
  }
  const StreamAssembler& stream = state.synthesis.stream;
  if (stream.phase() == StreamPhase::kFailed)
    return Finish(kExitStreamFailed, kErrorFrames);
  const PlaybackClock& clock = state.playback.clock;
  // A frame counts when the clock moved (or cannot move any more because the
  // motion ended).
  if (stream.frames() > 0 && (!clock.buffering() || stream.ended())) ++played_;
  // A drive's clock follows the server's real-time stream (it skips ahead
  // when rendering falls behind), so there the frames are counted in motion
  // time: --frames 250 captures at 4.17 s however slowly frames render.
  const bool played = plan_.drive ? clock.time_s() >= plan_.frames * kFrameStepS
                                  : played_ >= plan_.frames;
  const bool enough = played || (stream.ended() && !clock.playing());
  if (!enough || (plan_.wait_summary && !stream.ended())) return false;
  if (stream.phase() == StreamPhase::kIncomplete) {
    // Keep what arrived on screen, but say it was not the whole motion.
    const bool lost = stream.status().code() == absl::StatusCode::kUnavailable;
    return Finish(lost ? kExitUnreachable : kExitStreamFailed, 1);
  }
  if (stream.summary() && !state.synthesis.random_walk &&
      !OutcomeFollowed(*stream.summary())) {
    return Finish(kExitNotFollowed, 1);
  }
  return Finish(kExitOk, 1);
}

namespace {

void Points(JsonWriter& json, const char* key, std::span<const glm::vec3> world,
            const SceneFrame& frame, const std::vector<ScreenRect>& windows) {
  json.Key(key).BeginArray();
  for (const glm::vec3& w : world) {
    const auto p = ProjectToScreen(frame.view_projection, frame.viewport, w);
    if (!p) continue;
    bool visible = frame.viewport.Contains(*p);
    for (const ScreenRect& r : windows) {
      if (p->x >= r.x && p->y >= r.y && p->x < r.x + r.width &&
          p->y < r.y + r.height) {
        visible = false;
      }
    }
    json.BeginArray().Number(p->x).Number(p->y).Bool(visible).EndArray();
  }
  json.EndArray();
}

// Where the drive went: the root at the first and the shown frame (world
// floor x, z metres), the unwrapped change of root heading between them
// (radians, AngleOf's sense: positive turns from +Z towards +X, i.e. left),
// and the controller's measurements.
void DriveJson(JsonWriter& json, const AppState& state) {
  const AppState::Drive& d = state.drive;
  const Clip& motion = state.synthesis.stream.motion();
  if (d.stream_id == 0 || motion.num_frames() == 0) return;
  const int shown = std::clamp(state.playback.clock.current_frame(), 0,
                               motion.num_frames() - 1);
  double turned = 0, previous = YawOf(glm::dquat(motion.rotations(0)[0]));
  for (int f = 1; f <= shown; ++f) {
    const double yaw = YawOf(glm::dquat(motion.rotations(f)[0]));
    turned += std::remainder(yaw - previous, 2 * M_PI);
    previous = yaw;
  }
  const glm::vec3 a = motion.root_positions[0];
  const glm::vec3 b = motion.root_positions[shown];
  const DriveController& c = d.controller;
  json.Key("drive").BeginObject();
  json.Key("inputs_sent").Int(static_cast<int>(c.sent()));
  json.Key("root_first").BeginArray().Number(a.x).Number(a.z).EndArray();
  json.Key("root_shown").BeginArray().Number(b.x).Number(b.z).EndArray();
  json.Key("heading_first_rad")
      .Number(YawOf(glm::dquat(motion.rotations(0)[0])));
  json.Key("heading_turned_rad").Number(turned);
  json.Key("round_trip_median_s").Number(c.median_round_trip_s().value_or(-1));
  json.Key("turn_response_median_s")
      .Number(c.median_turn_response_s().value_or(-1));
  json.EndObject();
}

}  // namespace

int PlantedAt(const StreamAssembler& stream, const FrameBlend& blend) {
  const int joints = stream.header().contact_joints_size();
  const std::uint32_t used = joints >= 32 ? ~0u : ((1u << joints) - 1u);
  return std::popcount(ContactMaskAt(stream, blend) & used);
}

std::string SidecarJson(const AppState& state, const SceneFrame& frame,
                        int fb_width, int fb_height,
                        const std::vector<ScreenRect>& windows, int exit_code) {
  const StreamAssembler& stream = state.synthesis.stream;
  JsonWriter json(/*pretty=*/true);
  json.BeginObject();
  json.Key("framebuffer").BeginArray().Int(fb_width).Int(fb_height).EndArray();
  json.Key("viewport")
      .BeginArray()
      .Number(frame.viewport.x)
      .Number(frame.viewport.y)
      .Number(frame.viewport.width)
      .Number(frame.viewport.height)
      .EndArray();
  json.Key("exit_code").Int(exit_code);
  json.Key("connection").String(ConnectionStatusName(state.connection.status));
  json.Key("connection_error").String(state.connection.last_error.ToString());
  json.Key("stream").String(StreamPhaseName(stream.phase()));
  json.Key("stream_error")
      .String(stream.status().ok() ? "" : stream.status().ToString());
  json.Key("frames_received").Int(stream.frames());
  json.Key("current_frame").Int(state.playback.clock.current_frame());
  // Foot contacts in the received motion: frames with a planted joint, and
  // the joints planted at the frame the scene shows (what the rings draw).
  int contact_frames = 0;
  for (std::uint32_t mask : stream.contacts()) contact_frames += mask != 0;
  json.Key("contact_frames").Int(contact_frames);
  json.Key("planted_now").Int(PlantedAt(stream, state.playback.clock.Blend()));
  json.Key("time_s").Number(state.playback.clock.time_s());
  // The motion kinds the path asks for, in order (one entry per stretch), and
  // the summary's frames of another kind (-1 before a summary).
  json.Key("path_kinds").BeginArray();
  const std::vector<std::string> kinds = PathKinds(state);
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    if (i == 0 || kinds[i] != kinds[i - 1]) json.String(kinds[i]);
  }
  json.EndArray();
  json.Key("label_mismatch_frames")
      .Int(stream.summary()
               ? stream.summary()->metrics().label_mismatch_frames()
               : -1);
  json.Key("shader_error").String(state.render.shader_error);
  json.Key("windows").BeginArray();
  for (const ScreenRect& r : windows) {
    json.BeginObject().Key("name").String(r.name);
    json.Key("rect")
        .BeginArray()
        .Number(r.x)
        .Number(r.y)
        .Number(r.width)
        .Number(r.height);
    json.EndArray().EndObject();
  }
  json.EndArray();
  DriveJson(json, state);
  Points(json, "path", frame.path_samples, frame, windows);
  Points(json, "trail", frame.trail_samples, frame, windows);
  Points(json, "skeleton", frame.skeleton_samples, frame, windows);
  Points(json, "contacts", frame.contact_samples, frame, windows);
  json.EndObject();
  return json.str() + "\n";
}

}  // namespace motiongraph::client
