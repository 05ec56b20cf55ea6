// Drive mode: Steer sessions, inputs and the live edge (see app_drive.h).
#include "client/app_drive.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "client/app_controller.h"

namespace motiongraph::client {
namespace {

// The motion kinds `graph` lists (none for an unlabelled graph).
std::vector<std::string> GraphLabels(const AppState& state,
                                     const std::string& graph) {
  std::vector<std::string> labels;
  for (const v1::GraphSummary& g : state.connection.graphs) {
    if (g.name() != graph) continue;
    for (const std::string& l : g.labels()) {
      if (!l.empty()) labels.push_back(l);
    }
  }
  return labels;
}

bool GraphHasLabel(const AppState& state, const std::string& graph,
                   const char* label) {
  for (const std::string& l : GraphLabels(state, graph)) {
    if (l == label) return true;
  }
  return false;
}

}  // namespace

double CameraForwardAngle(const OrbitCamera& camera) {
  const glm::vec3 d = camera.target - camera.Eye();
  if (std::hypot(d.x, d.z) < 1e-6) return 0.0;
  return std::atan2(d.x, d.z);
}

bool Driving(const AppState& state) {
  return state.drive.active &&
         state.synthesis.stream_id == state.drive.stream_id &&
         !state.synthesis.stream.ended();
}

std::string DriveBlockedReason(const AppState& state) {
  return RandomWalkBlockedReason(state);
}

absl::Status StartDrive(AppState& state, NetworkPort& net) {
  const std::string blocked = DriveBlockedReason(state);
  if (!blocked.empty()) {
    PostNotice(state, NoticeLevel::kWarning, blocked);
    return absl::FailedPreconditionError(blocked);
  }
  AppState::Drive& d = state.drive;
  const std::string graph = EffectiveGraph(state);
  d.controller.set_labels(GraphHasLabel(state, graph, "walk") ? "walk" : "",
                          GraphHasLabel(state, graph, "run") ? "run" : "");
  DriveSettings& settings = d.controller.mutable_settings();
  settings.walk_speed_m_s = d.walk_speed_m_s;
  settings.run_speed_m_s = d.run_speed_m_s;
  v1::SteerStart start;
  start.set_graph(graph);
  start.set_client_tag("motiongraph-client");
  start.mutable_options()->set_lead_s(d.lead_s);
  start.mutable_options()->set_planner(
      d.branch_and_bound ? v1::SteerOptions::PLANNER_BRANCH_AND_BOUND
                         : v1::SteerOptions::PLANNER_MOTION_MATCHING);
  // The character starts at the origin facing the way the camera looks.
  start.mutable_options()->set_start_facing_rad(
      CameraForwardAngle(state.view.camera));
  *start.mutable_input() = d.controller.FirstInput(
      state.now_s, DesireFrom(d.keys, d.pad,
                              CameraForwardAngle(state.view.camera), settings));
  // The stream, as for a synthesis (the previous one is cancelled).
  AppState::Synthesis& s = state.synthesis;
  if (s.stream_id != 0 && s.stream.active()) net.Cancel(s.stream_id);
  s.stream_id = s.next_stream_id++;
  s.random_walk = true;  // No path to report on.
  s.cancelling = false;
  s.stream.Begin(state.now_s);
  s.body = BodyModel();
  state.playback.clock.Reset(120.0);
  d.active = true;
  d.ending = false;
  d.stream_id = s.stream_id;
  state.view.follow = true;
  net.StartSteer(s.stream_id, std::move(start));
  PostNotice(state, NoticeLevel::kInfo,
             "Driving: WASD or arrows (Shift runs, Space stops), or a gamepad");
  // A labelled graph without standing motion (the server's walk-run) cannot
  // stop: Space settles at its slowest walk, which looked like a bug.
  const std::vector<std::string> labels = GraphLabels(state, graph);
  if (!labels.empty() && !GraphHasLabel(state, graph, "idle") &&
      !GraphHasLabel(state, graph, "stand") &&
      !GraphHasLabel(state, graph, "stop")) {
    PostNotice(state, NoticeLevel::kInfo,
               absl::StrCat("Graph ", graph, " has no standing motion (",
                            absl::StrJoin(labels, ", "),
                            "): Space slows to its slowest walk"));
  }
  return absl::OkStatus();
}

void StopDrive(AppState& state, NetworkPort& net) {
  AppState::Drive& d = state.drive;
  if (!Driving(state) || d.ending) return;
  v1::SteerRequest end;
  end.mutable_end();
  net.SendSteer(d.stream_id, std::move(end));
  d.ending = true;
}

void ToggleDrive(AppState& state, NetworkPort& net) {
  if (Driving(state)) {
    StopDrive(state, net);
  } else {
    (void)StartDrive(state, net);
  }
}

void TickDrive(AppState& state, NetworkPort& net) {
  AppState::Drive& d = state.drive;
  if (!d.active) return;
  if (!Driving(state)) {
    d.active = false;
    return;
  }
  PlaybackClock& clock = state.playback.clock;
  if (!d.script.empty()) {
    d.keys = ScriptKeysAt(d.script, clock.time_s());
    if (clock.time_s() >= d.script.back().until_s) StopDrive(state, net);
  }
  if (d.ending) return;
  DriveSettings& settings = d.controller.mutable_settings();
  settings.walk_speed_m_s = d.walk_speed_m_s;
  settings.run_speed_m_s = d.run_speed_m_s;
  const DriveDesire desire = DesireFrom(
      d.keys, d.pad, CameraForwardAngle(state.view.camera), settings);
  if (std::optional<v1::SteerInput> in =
          d.controller.Update(state.now_s, desire)) {
    v1::SteerRequest r;
    *r.mutable_input() = *std::move(in);
    net.SendSteer(d.stream_id, std::move(r));
  }
  // Live: never show the past much later than it happened.
  if (clock.playing() &&
      clock.available_duration_s() - clock.time_s() > kDriveMaxLagS) {
    clock.Scrub(clock.available_duration_s() - d.lead_s);
  }
}

void OnDriveMessage(AppState& state, const StreamMessage& message) {
  AppState::Drive& d = state.drive;
  if (!d.active || message.stream_id != d.stream_id ||
      !message.message.has_chunk()) {
    return;
  }
  const v1::FrameChunk& chunk = message.message.chunk();
  d.controller.OnChunk(chunk.steer(), chunk.first_frame(),
                       state.synthesis.stream.motion(), message.received_s);
  d.last_lead_s = chunk.steer().lead_s();
}

}  // namespace motiongraph::client
