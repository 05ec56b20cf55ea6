// Connection life cycle and streams: network events -> AppState.
#include "client/app_controller.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "client/app_drive.h"

namespace motiongraph::client {
namespace {

// Codes that mean "this server will not talk to us as configured": retrying
// cannot help.
bool IsRejection(absl::StatusCode code) {
  switch (code) {
    case absl::StatusCode::kUnauthenticated:
    case absl::StatusCode::kPermissionDenied:
    case absl::StatusCode::kInvalidArgument:
    case absl::StatusCode::kNotFound:
    case absl::StatusCode::kFailedPrecondition:
    case absl::StatusCode::kUnimplemented:
      return true;
    default:
      return false;
  }
}

std::string Describe(const absl::Status& status) {
  return absl::StrCat(absl::StatusCodeToString(status.code()), ": ",
                      status.message());
}

void OnConnectResult(AppState& state, NetworkPort& net,
                     const ConnectResult& result) {
  AppState::Connection& c = state.connection;
  if (result.attempt_id != c.attempt_id) return;  // An abandoned attempt.
  c.attempt_id = 0;
  if (result.status.ok()) {
    const bool was_connected = c.status == ConnectionStatus::kConnected;
    c.status = ConnectionStatus::kConnected;
    c.graphs = result.graphs;
    c.failures = 0;
    c.last_error = absl::OkStatus();
    c.round_trip_ms = result.round_trip_ms;
    c.next_check_s =
        state.now_s + (c.graphs.empty() ? kNoGraphsPollS : kLivenessPeriodS);
    if (!was_connected) {
      PostNotice(state, NoticeLevel::kInfo,
                 absl::StrCat("Connected to ", c.settings.address, " (",
                              c.graphs.size(),
                              c.graphs.size() == 1 ? " graph)" : " graphs)"));
      // A graph asked for by name (--graph) that the server does not list
      // would otherwise be replaced by its first graph without a word.
      if (const std::string missing = MissingGraph(state); !missing.empty()) {
        PostNotice(state, NoticeLevel::kWarning,
                   absl::StrCat("Graph '", missing, "' is not on this server (",
                                ListedGraphs(state), "); using ",
                                EffectiveGraph(state)));
      }
    }
    return;
  }
  const bool was_connected = c.status == ConnectionStatus::kConnected;
  c.last_error = result.status;
  if (result.server_answered &&
      result.status.code() == absl::StatusCode::kUnavailable) {
    // Reachable but not serving yet (loading graphs) or any more (draining):
    // keep asking.
    c.status = ConnectionStatus::kConnected;
    c.graphs.clear();
    c.failures = 0;
    c.round_trip_ms = result.round_trip_ms;
    c.next_check_s = state.now_s + kNoGraphsPollS;
    return;
  }
  ++c.failures;
  if (IsRejection(result.status.code())) {
    c.status = ConnectionStatus::kRejected;
    PostNotice(state, NoticeLevel::kError,
               absl::StrCat("Server ", c.settings.address,
                            " refused: ", Describe(result.status)));
  } else {
    c.status = ConnectionStatus::kUnreachable;
    c.next_check_s = state.now_s + RetryDelayS(c.failures);
    if (was_connected) {
      PostNotice(state, NoticeLevel::kError,
                 absl::StrCat("Lost connection to ", c.settings.address, ": ",
                              Describe(result.status)));
    }
  }
  // A stream of a connection that is gone will fail by itself; do not wait for
  // it.
  (void)net;
}

void OnStreamMessage(AppState& state, NetworkPort& net,
                     const StreamMessage& message) {
  AppState::Synthesis& s = state.synthesis;
  if (message.stream_id != s.stream_id || s.stream_id == 0) return;
  const bool had_header = s.stream.has_header();
  const absl::Status status =
      s.stream.OnMessage(message.message, message.received_s);
  if (!had_header && s.stream.has_header()) {
    s.body = BodyModel::FromSkeleton(s.stream.skeleton());
    state.playback.clock.Reset(s.stream.header().frame_rate_hz());
  }
  state.playback.clock.SetAvailable(s.stream.frames(), s.stream.ended());
  OnDriveMessage(state, message);
  if (!status.ok()) {
    net.Cancel(s.stream_id);
    PostNotice(state, NoticeLevel::kError,
               absl::StrCat("Bad data from the server, stream stopped: ",
                            status.message()));
  }
}

void OnStreamEnd(AppState& state, NetworkPort& net, const StreamEnd& end) {
  AppState::Synthesis& s = state.synthesis;
  if (end.stream_id != s.stream_id || s.stream_id == 0) return;
  const bool was_active = s.stream.active();
  s.stream.OnEnd(end.status);
  state.playback.clock.SetAvailable(s.stream.frames(), true);
  if (!was_active) return;  // Already ended by a protocol error.
  const std::string kept =
      s.stream.frames() > 0
          ? absl::StrCat("; kept ", s.stream.frames(), " frames")
          : "";
  if (s.cancelling || end.status.code() == absl::StatusCode::kCancelled) {
    PostNotice(state, NoticeLevel::kInfo, absl::StrCat("Cancelled", kept));
  } else if (!end.status.ok()) {
    const absl::StatusCode code = end.status.code();
    AppState::Connection& c = state.connection;
    if (code == absl::StatusCode::kUnavailable) {
      c.status = ConnectionStatus::kUnreachable;
      c.last_error = end.status;
      c.failures = std::max(c.failures, 1);
      c.next_check_s = state.now_s + RetryDelayS(1);
      PostNotice(state, NoticeLevel::kError,
                 absl::StrCat("Lost the server during synthesis: ",
                              end.status.message(), kept));
    } else if (code == absl::StatusCode::kUnauthenticated ||
               code == absl::StatusCode::kPermissionDenied) {
      c.status = ConnectionStatus::kRejected;
      c.last_error = end.status;
      PostNotice(state, NoticeLevel::kError,
                 absl::StrCat("Refused: ", Describe(end.status)));
    } else if (code == absl::StatusCode::kResourceExhausted) {
      PostNotice(state, NoticeLevel::kError,
                 absl::StrCat("Server busy or over a limit: ",
                              end.status.message(), kept));
    } else if (code == absl::StatusCode::kNotFound) {
      PostNotice(state, NoticeLevel::kError,
                 absl::StrCat("Not found: ", end.status.message()));
      if (c.status == ConnectionStatus::kConnected)
        c.next_check_s = state.now_s;  // Re-list.
    } else {
      PostNotice(
          state, NoticeLevel::kError,
          absl::StrCat("Synthesis failed: ", Describe(end.status), kept));
    }
  } else if (s.stream.phase() == StreamPhase::kIncomplete ||
             s.stream.phase() == StreamPhase::kFailed) {
    PostNotice(
        state, NoticeLevel::kWarning,
        absl::StrCat("Incomplete motion: ", s.stream.status().message()));
  } else {
    std::string text =
        absl::StrCat("Motion complete: ", s.stream.frames(), " frames");
    if (s.stream.summary() && s.stream.summary()->has_metrics() &&
        !s.random_walk) {
      absl::StrAppend(
          &text,
          absl::StrFormat(", RMS deviation %.3f m",
                          s.stream.summary()->metrics().rms_deviation_m()));
    }
    PostNotice(state, NoticeLevel::kInfo, std::move(text));
  }
  s.cancelling = false;
  (void)net;
}

// Common start of both kinds of stream.
std::uint64_t BeginStream(AppState& state, NetworkPort& net, bool random_walk) {
  AppState::Synthesis& s = state.synthesis;
  if (s.stream_id != 0 && s.stream.active()) net.Cancel(s.stream_id);
  s.stream_id = s.next_stream_id++;
  s.random_walk = random_walk;
  s.cancelling = false;
  s.stream.Begin(state.now_s);
  s.body = BodyModel();
  state.playback.clock.Reset(120.0);
  return s.stream_id;
}

}  // namespace

double RetryDelayS(int failures) {
  return std::min(8.0, 0.5 * std::pow(2.0, std::max(failures - 1, 0)));
}

void Connect(AppState& state, NetworkPort& net) {
  AppState::Connection& c = state.connection;
  c.settings = c.edit;
  c.status = ConnectionStatus::kConnecting;
  c.attempt_id = c.next_attempt_id++;
  c.failures = 0;
  c.last_error = absl::OkStatus();
  c.graphs.clear();
  // The old connection's stream goes with it.
  AppState::Synthesis& s = state.synthesis;
  if (s.stream_id != 0 && s.stream.active()) {
    s.stream.OnEnd(absl::CancelledError("reconnected to another server"));
    state.playback.clock.SetAvailable(s.stream.frames(), true);
    s.stream_id = 0;
  }
  net.Connect(c.attempt_id, c.settings);
}

void TickConnection(AppState& state, NetworkPort& net) {
  AppState::Connection& c = state.connection;
  if (c.attempt_id != 0 || state.now_s < c.next_check_s) return;
  if (c.status == ConnectionStatus::kUnreachable && c.auto_reconnect) {
    // Reuse the settings in use, not the ones being edited.
    c.attempt_id = c.next_attempt_id++;
    net.Connect(c.attempt_id, c.settings);
  } else if (c.status == ConnectionStatus::kConnected &&
             !state.synthesis.stream.active()) {
    c.attempt_id = c.next_attempt_id++;
    net.Refresh(c.attempt_id);
  }
}

void HandleNetEvent(AppState& state, NetworkPort& net, const NetEvent& event) {
  if (const auto* r = std::get_if<ConnectResult>(&event)) {
    OnConnectResult(state, net, *r);
  } else if (const auto* m = std::get_if<StreamMessage>(&event)) {
    OnStreamMessage(state, net, *m);
  } else if (const auto* e = std::get_if<StreamEnd>(&event)) {
    OnStreamEnd(state, net, *e);
  }
}

void DrainNetwork(AppState& state, NetworkPort& net) {
  for (const NetEvent& event : net.PollEvents())
    HandleNetEvent(state, net, event);
}

std::string EffectiveGraph(const AppState& state) {
  const auto& graphs = state.connection.graphs;
  for (const auto& g : graphs) {
    if (g.name() == state.synthesis.graph) return g.name();
  }
  return graphs.empty() ? "" : graphs.front().name();
}

std::vector<std::string> PathKinds(const AppState& state,
                                   std::vector<std::string>* dropped) {
  std::vector<std::string> kinds = state.path.editor.kinds();
  const std::string graph = EffectiveGraph(state);
  for (const auto& g : state.connection.graphs) {
    if (g.name() != graph) continue;
    for (std::string& k : kinds) {
      if (k.empty() || std::find(g.labels().begin(), g.labels().end(), k) !=
                           g.labels().end())
        continue;
      if (dropped != nullptr &&
          std::find(dropped->begin(), dropped->end(), k) == dropped->end())
        dropped->push_back(k);
      k.clear();
    }
  }
  return PathEditor::Resolve(std::move(kinds), state.synthesis.motion_kind);
}

std::string MissingGraph(const AppState& state) {
  const std::string& wanted = state.synthesis.graph;
  if (wanted.empty() || state.connection.graphs.empty()) return "";
  return EffectiveGraph(state) == wanted ? "" : wanted;
}

std::string ListedGraphs(const AppState& state) {
  std::vector<std::string> names;
  for (const auto& g : state.connection.graphs) names.push_back(g.name());
  return absl::StrCat("it serves ", absl::StrJoin(names, ", "));
}

std::string RandomWalkBlockedReason(const AppState& state) {
  if (state.connection.status != ConnectionStatus::kConnected) {
    return "Not connected to a server";
  }
  if (state.connection.graphs.empty()) return "The server lists no graphs yet";
  return "";
}

std::string GenerateBlockedReason(const AppState& state) {
  std::string reason = RandomWalkBlockedReason(state);
  if (reason.empty() && !state.path.editor.IsValid()) {
    reason = "Draw a path first (drag on the floor, or pick a preset)";
  }
  return reason;
}

absl::Status Generate(AppState& state, NetworkPort& net) {
  const std::string blocked = GenerateBlockedReason(state);
  if (!blocked.empty()) {
    PostNotice(state, NoticeLevel::kWarning, blocked);
    return absl::FailedPreconditionError(blocked);
  }
  const AppState::Synthesis& s = state.synthesis;
  v1::SynthesizeRequest request;
  request.set_graph(EffectiveGraph(state));
  for (const glm::dvec2& p : state.path.editor.points()) {
    v1::FloorPoint* point = request.add_path();
    point->set_x_m(p.x);
    point->set_z_m(p.y);
  }
  request.set_path_spacing_m(s.path_spacing_m);
  v1::SearchParameters* search = request.mutable_search();
  search->set_horizon_s(s.horizon_s);
  search->set_first_horizon_s(s.first_horizon_s);
  search->set_keep_ratio(s.keep_ratio);
  search->set_halt_radius_m(s.halt_radius_m);
  search->set_halt_min_fraction(s.halt_min_fraction);
  search->set_cost_to_go_s(s.cost_to_go_s);
  // The path's kinds, the Motion choice where a segment asks for none: one
  // kind throughout keeps the walk to its clips (as the Motion choice always
  // did); several are asked for where they are drawn (path_labels, one per
  // segment).
  std::vector<std::string> dropped;
  const std::vector<std::string> kinds = PathKinds(state, &dropped);
  if (!dropped.empty()) {
    PostNotice(state, NoticeLevel::kWarning,
               absl::StrCat("Graph '", EffectiveGraph(state), "' has no ",
                            absl::StrJoin(dropped, ", "),
                            ": those parts of the path ask for no kind"));
  }
  const bool one_kind =
      std::all_of(kinds.begin(), kinds.end(),
                  [&](const std::string& k) { return k == kinds.front(); });
  if (!kinds.empty() && one_kind) {
    search->add_labels(kinds.front());
  } else {
    for (const std::string& k : kinds) request.add_path_labels(k);
  }
  request.set_cleanup(s.cleanup);
  request.set_transition_blend(s.inertialized
                                   ? v1::TRANSITION_BLEND_INERTIALIZED
                                   : v1::TRANSITION_BLEND_LINEAR);
  request.set_client_tag("motiongraph-client");
  const std::uint64_t id = BeginStream(state, net, /*random_walk=*/false);
  net.StartSynthesize(id, std::move(request));
  return absl::OkStatus();
}

absl::Status StartRandomWalk(AppState& state, NetworkPort& net) {
  const std::string blocked = RandomWalkBlockedReason(state);
  if (!blocked.empty()) {
    PostNotice(state, NoticeLevel::kWarning, blocked);
    return absl::FailedPreconditionError(blocked);
  }
  v1::RandomWalkRequest request;
  request.set_graph(EffectiveGraph(state));
  request.set_seconds(state.synthesis.walk_seconds);
  request.set_seed(static_cast<std::uint64_t>(state.synthesis.seed));
  request.set_cleanup(state.synthesis.cleanup);
  request.set_transition_blend(state.synthesis.inertialized
                                   ? v1::TRANSITION_BLEND_INERTIALIZED
                                   : v1::TRANSITION_BLEND_LINEAR);
  request.set_client_tag("motiongraph-client");
  const std::uint64_t id = BeginStream(state, net, /*random_walk=*/true);
  net.StartRandomWalk(id, std::move(request));
  return absl::OkStatus();
}

void CancelStream(AppState& state, NetworkPort& net) {
  AppState::Synthesis& s = state.synthesis;
  if (s.stream_id == 0 || !s.stream.active()) return;
  s.cancelling = true;
  net.Cancel(s.stream_id);
}

}  // namespace motiongraph::client
