// Handler side of streaming calls.
#include "server/stream_pump.h"

#include <exception>
#include <utility>

#include "absl/strings/str_cat.h"
#include "server/stall_timer.h"
#include "server/status_convert.h"

namespace motiongraph::server {
namespace {

using Clock = std::chrono::steady_clock;
using motiongraph::v1::SynthesizeResponse;

double SecondsBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Why the stream is gone, for the status and the log.
grpc::Status GoneStatus(const ServiceEnv& env, grpc::ServerContext* context,
                        const StreamQueue& queue, const StreamKind& kind) {
  if (queue.stalled()) {
    return GrpcError(absl::StatusCode::kCancelled, StallMessage(env, kind));
  }
  if (env.drain_expired != nullptr && env.drain_expired->load()) {
    return GrpcError(absl::StatusCode::kUnavailable,
                     absl::StrCat("the server is shutting down and its drain "
                                  "time ran out; ",
                                  kind.stopped, " was stopped"));
  }
  if (kind.unavailable_while_stopping && env.stopping != nullptr &&
      env.stopping->load()) {
    return GrpcError(absl::StatusCode::kUnavailable,
                     absl::StrCat("the server is shutting down; ", kind.stopped,
                                  " was stopped"));
  }
  if (AtDeadline(*context)) {
    return GrpcError(
        absl::StatusCode::kDeadlineExceeded,
        absl::StrCat("deadline exceeded; ", kind.stopped, " was stopped"));
  }
  return GrpcError(absl::StatusCode::kCancelled,
                   absl::StrCat("the client cancelled the stream; ",
                                kind.stopped, " was stopped"));
}

// A write with a timer: a write still blocked after the stall timeout (the
// client's flow-control window stays full because it reads nothing) is ended
// by cancelling the call with our reason, which makes it return false; the
// queue is marked stalled, so the producer stops.
bool TimedWrite(const ServiceEnv& env, grpc::ServerContext* context,
                const std::shared_ptr<StreamQueue>& queue,
                const StreamKind& kind,
                const std::function<bool(const SynthesizeResponse&)>& write,
                const SynthesizeResponse& message) {
  const auto timeout = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(env.limits.stream_stall_timeout_s));
  const StallTimer::Id id = env.stall_timer->Arm(
      Clock::now() + timeout, [&env, context, queue, &kind] {
        queue->MarkStalled();
        CancelCall(context, absl::CancelledError(StallMessage(env, kind)));
      });
  const bool written = write(message);
  env.stall_timer->Disarm(id);
  return written;
}

// Records the stream's duration when the call ends (streams that sent their
// header only).
class StreamDurationRecorder {
 public:
  StreamDurationRecorder(ServerStats& stats, const CallScope& call)
      : stats_(stats), call_(call) {}
  ~StreamDurationRecorder() {
    stats_.ObserveStreamDuration(call_.method(),
                                 SecondsBetween(call_.start(), Clock::now()));
  }

 private:
  ServerStats& stats_;
  const CallScope& call_;
};

}  // namespace

bool AtDeadline(const grpc::ServerContext& context) {
  return std::chrono::system_clock::now() + std::chrono::milliseconds(250) >=
         context.deadline();
}

bool CallGone(grpc::ServerContext* context) {
  return context->IsCancelled() ||
         std::chrono::system_clock::now() >= context->deadline();
}

std::string StallMessage(const ServiceEnv& env, const StreamKind& kind) {
  return absl::StrCat(
      "the client read nothing for ", env.limits.stream_stall_timeout_s,
      " s (--stream-stall-timeout-s); ", kind.stopped, " was stopped");
}

PumpOutcome PumpStream(
    const ServiceEnv& env, grpc::ServerContext* context, CallScope& call,
    const std::shared_ptr<StreamQueue>& queue, const StreamKind& kind,
    const SynthesizeResponse& header,
    const std::function<bool(const SynthesizeResponse&)>& write) {
  int frames = 0;
  auto stop = [&](grpc::Status status) {
    call.set_frames(frames);
    queue->Close();
    call.set_stop_latency_s(queue->WaitForProducer());
    return PumpOutcome{std::move(status), false};
  };
  StreamDurationRecorder duration(*env.stats, call);
  if (!TimedWrite(env, context, queue, kind, write, header)) {
    return stop(queue->stalled() || CallGone(context)
                    ? GoneStatus(env, context, *queue, kind)
                    : GrpcError(absl::StatusCode::kCancelled,
                                "the stream closed before the header was "
                                "sent"));
  }
  bool first_chunk = true;
  double first_chunk_wall_s = 0;
  SynthesizeResponse message;
  while (true) {
    if (CallGone(context)) return stop(GoneStatus(env, context, *queue, kind));
    const StreamQueue::PopResult r = queue->Pop(&message, kind.poll);
    if (r == StreamQueue::PopResult::kTimeout) continue;
    if (r == StreamQueue::PopResult::kFinished) break;
    if (message.has_chunk()) {
      frames += message.chunk().frames_size();
    } else if (message.has_summary()) {
      // The wall-clock numbers are the handler's: they include the queueing
      // and the writes the worker cannot see.
      auto* summary = message.mutable_summary();
      summary->mutable_metrics()->set_first_chunk_wall_s(first_chunk_wall_s);
      summary->set_server_wall_s(SecondsBetween(call.start(), Clock::now()));
      if (kind.count_search_cpu) {
        env.stats->AddSearchCpu(call.method(),
                                summary->metrics().search_cpu_s());
      }
    }
    if (!TimedWrite(env, context, queue, kind, write, message)) {
      return stop(CallGone(context) || queue->stalled()
                      ? GoneStatus(env, context, *queue, kind)
                      : GrpcError(absl::StatusCode::kCancelled,
                                  "the stream was closed by the client"));
    }
    if (message.has_chunk() && first_chunk) {
      first_chunk = false;
      first_chunk_wall_s = SecondsBetween(call.start(), Clock::now());
      env.stats->ObserveFirstFrame(call.method(), first_chunk_wall_s);
    }
  }
  call.set_frames(frames);
  return PumpOutcome{ToGrpcStatus(queue->status()), true};
}

grpc::Status RunStream(const ServiceEnv& env, grpc::ServerContext* context,
                       SynthesizeWriter* writer, CallScope& call,
                       SynthesizeResponse header,
                       std::function<absl::Status(StreamQueue&)> produce) {
  if (env.stopping != nullptr && env.stopping->load()) {
    return GrpcError(absl::StatusCode::kUnavailable,
                     "the server is draining (it received SIGTERM) and "
                     "starts no new streams; retry on another replica");
  }
  if (!call.AcquireStreamSlot(env.limits.max_streams)) {
    return GrpcError(
        absl::StatusCode::kResourceExhausted,
        absl::StrCat("the server already runs ", env.limits.max_streams,
                     " streams (--max-streams); retry later"));
  }
  // The producer's stall (the queue stayed full) ends the call with our
  // reason too; CancelCall is thread-safe and makes a blocked Write return.
  auto queue = std::make_shared<StreamQueue>(
      env.limits.stream_buffer_messages,
      std::chrono::milliseconds(
          static_cast<long long>(env.limits.stream_stall_timeout_s * 1000)),
      [&env, context] {
        CancelCall(context,
                   absl::CancelledError(StallMessage(env, kSearchStream)));
      });
  const bool accepted = env.pool->TrySubmit(
      [queue, produce = std::move(produce)] {
        if (!queue->BeginProducing()) return;
        absl::Status status;
        try {
          status = produce(*queue);
        } catch (const std::exception& e) {
          status = absl::InternalError(
              absl::StrCat("the search failed: ", e.what()));
        }
        queue->Finish(std::move(status));
      },
      [queue] { return queue->closed(); });
  if (!accepted) {
    return GrpcError(
        absl::StatusCode::kResourceExhausted,
        absl::StrCat("all ", env.pool->threads(),
                     " search workers are busy and ", env.pool->queue_bound(),
                     " searches are queued (--worker-threads, --queue-bound); "
                     "retry later"));
  }
  return PumpStream(
             env, context, call, queue, kSearchStream, header,
             [writer](const SynthesizeResponse& m) { return writer->Write(m); })
      .status;
}

}  // namespace motiongraph::server
