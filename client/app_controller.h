// The client's behaviour without GL: what network events and user actions do to
// the AppState. The render loop calls these once per frame; panels only queue
// Actions (AppState::pending_actions), so every state transition goes through
// here and is unit-tested with a recording NetworkPort.
//
// Connection life cycle: Connect() -> kConnecting -> kConnected (graphs listed;
// also when the server answers UNAVAILABLE itself while loading its graphs:
// then with no graphs, polled every second) or kUnreachable (retried with
// exponential backoff, 0.5 s to 8 s) or kRejected (wrong token, TLS or address:
// no retry until the user connects again). While connected and idle a liveness
// ListGraphs runs every few seconds; a stream that fails with UNAVAILABLE also
// marks the connection lost. Results of abandoned attempts and streams are
// ignored by id.
#ifndef MOTIONGRAPH_CLIENT_APP_CONTROLLER_H_
#define MOTIONGRAPH_CLIENT_APP_CONTROLLER_H_

#include <string>

#include "absl/status/status.h"
#include "client/app_state.h"
#include "client/network.h"

namespace motiongraph::client {

// Seconds between liveness checks while connected (more often while the server
// lists no graphs, i.e. is still building them).
inline constexpr double kLivenessPeriodS = 5.0;
inline constexpr double kNoGraphsPollS = 1.0;
// Retry delay after `failures` consecutive failed attempts (>= 1).
double RetryDelayS(int failures);

// Applies state.connection.edit and starts a new attempt.
void Connect(AppState& state, NetworkPort& net);
// Starts retries and liveness checks that are due at state.now_s.
void TickConnection(AppState& state, NetworkPort& net);
// Drains and applies everything the network reported.
void DrainNetwork(AppState& state, NetworkPort& net);
void HandleNetEvent(AppState& state, NetworkPort& net, const NetEvent& event);

// Why Generate/Random walk cannot run now ("" when they can).
std::string GenerateBlockedReason(const AppState& state);
std::string RandomWalkBlockedReason(const AppState& state);
// Start a stream (FailedPrecondition with the blocked reason, also posted as a
// notice).
absl::Status Generate(AppState& state, NetworkPort& net);
absl::Status StartRandomWalk(AppState& state, NetworkPort& net);
void CancelStream(AppState& state, NetworkPort& net);

// Path and motion files (errors are also posted as notices).
absl::Status LoadPath(AppState& state, const std::string& file);
absl::Status SavePath(AppState& state, const std::string& file);
absl::Status ExportMotion(AppState& state, const std::string& file);

void ApplyAction(AppState& state, NetworkPort& net, Action action);
void ApplyPendingActions(AppState& state, NetworkPort& net);

// Advances playback by `dt_s` wall seconds and moves the follow camera.
void AdvancePlayback(AppState& state, double dt_s);

// The graph a request will use: the selected one if listed, else the first (""
// if none).
std::string EffectiveGraph(const AppState& state);
// The graph asked for by name (AppState::Synthesis::graph) when the connected
// server lists graphs but not that one; "" otherwise.
std::string MissingGraph(const AppState& state);
// "it serves walk-run, b16": the connected server's graphs, for messages.
std::string ListedGraphs(const AppState& state);
// The motion kinds a request asks for along the path (PathEditor::
// ResolvedKinds with the Motion choice): a kind the selected graph does not
// have asks for none (it would be refused; e.g. a path file's labels on an
// unlabelled graph), and is added to *dropped (if given, once each).
std::vector<std::string> PathKinds(const AppState& state,
                                   std::vector<std::string>* dropped = nullptr);

}  // namespace motiongraph::client

#endif  // MOTIONGRAPH_CLIENT_APP_CONTROLLER_H_
