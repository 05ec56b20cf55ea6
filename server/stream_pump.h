// The handler side of a streaming call: RunStream (the Synthesize and
// RandomWalk handlers) reserves a stream slot and hands the job to the worker
// pool; PumpStream (theirs, and Steer's) moves ready messages from the
// StreamQueue to the wire until the job finishes, the client goes away or the
// deadline passes.
//
// While waiting the handler wakes every kCancelPollInterval to poll
// ServerContext::IsCancelled() and the deadline; on either it closes the
// queue (which sets the search's cancel flag) and waits for the worker to
// stop, so a stream's slot is released only when its search has stopped.
// Every Write runs under the StallTimer: one still blocked after
// --stream-stall-timeout-s (a client that reads nothing) cancels the call
// with that reason, which the client receives as its status.
#ifndef MOTIONGRAPH_SERVER_STREAM_PUMP_H_
#define MOTIONGRAPH_SERVER_STREAM_PUMP_H_

#include <grpcpp/server_context.h>
#include <grpcpp/support/sync_stream.h>

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "motiongraph/v1/motiongraph.pb.h"
#include "server/server_stats.h"
#include "server/service_env.h"
#include "server/stream_queue.h"

namespace motiongraph::server {

inline constexpr std::chrono::milliseconds kCancelPollInterval{5};
// Frames per FrameChunk message: keeps messages near 100 KB.
inline constexpr int kMaxFramesPerMessage = 120;

using SynthesizeWriter =
    grpc::ServerWriter<motiongraph::v1::SynthesizeResponse>;

// Whether a cancel seen now is the call's deadline: the client cancels at its
// deadline, which can reach us just before our copy of it (the grpc-timeout
// it sent, counted from when we received it), so a cancel within 250 ms of
// the deadline is the deadline. Used by every stream's status.
bool AtDeadline(const grpc::ServerContext& context);

// The client cancelled the call or its deadline passed.
bool CallGone(grpc::ServerContext* context);

// What the streams' handlers differ in, for PumpStream's statuses.
struct StreamKind {
  // What stops when the stream goes: ends the messages ("...; the search was
  // stopped").
  const char* stopped = "";
  // A call that goes while the server stops (it received SIGTERM) is
  // UNAVAILABLE (steering sessions end at shutdown); for every stream it is
  // once the drain time ran out.
  bool unavailable_while_stopping = false;
  // The summary's search CPU counts towards the method's metric.
  bool count_search_cpu = false;
  // How often the pump looks for a cancelled call or a passed deadline while
  // no message is ready (a steering session's frames come at real time, so
  // 32 of them polling at 5 ms cost half as much again as at 10 ms).
  std::chrono::milliseconds poll = kCancelPollInterval;
};
inline constexpr StreamKind kSearchStream{.stopped = "the search",
                                          .count_search_cpu = true};

// The message of a stall: the client read nothing for the stall timeout.
std::string StallMessage(const ServiceEnv& env, const StreamKind& kind);

struct PumpOutcome {
  grpc::Status status;
  // The producer finished and every message was written (status is then
  // the producer's); else the call went or a write failed, and the queue was
  // closed and its producer waited for.
  bool finished = false;
};

// The handler's half of a stream whose producer already runs: writes
// `header`, then every message `queue` gives, each through `write` under the
// stall timer (a write still blocked after --stream-stall-timeout-s cancels
// the call with StallMessage), until the producer finishes or the call goes
// (cancel or deadline, polled every kCancelPollInterval). Fills the frames
// and stop latency of `call`, the summary's wall-clock numbers and the
// stream metrics of env.stats.
PumpOutcome PumpStream(
    const ServiceEnv& env, grpc::ServerContext* context, CallScope& call,
    const std::shared_ptr<StreamQueue>& queue, const StreamKind& kind,
    const motiongraph::v1::SynthesizeResponse& header,
    const std::function<bool(const motiongraph::v1::SynthesizeResponse&)>&
        write);

// Runs `produce(queue)` on the pool, writing `header` first; produce pushes
// the messages and returns the status that ends the call (it does not run at
// all if the stream is gone before a worker takes it; an exception escaping
// it, such as std::bad_alloc, becomes INTERNAL). Returns the call's status:
// RESOURCE_EXHAUSTED at the stream limit or with a full pool, UNAVAILABLE
// while the server drains (no new streams) or when the drain time ran out,
// CANCELLED / DEADLINE_EXCEEDED when the client went away or stopped
// reading, else produce's status. Fills the frames and stop latency of
// `call` and the stream metrics of env.stats.
grpc::Status RunStream(const ServiceEnv& env, grpc::ServerContext* context,
                       SynthesizeWriter* writer, CallScope& call,
                       motiongraph::v1::SynthesizeResponse header,
                       std::function<absl::Status(StreamQueue&)> produce);

}  // namespace motiongraph::server

#endif  // MOTIONGRAPH_SERVER_STREAM_PUMP_H_
