// Handler side of streaming calls.
#include "server/stream_pump.h"

#include <exception>
#include <utility>

#include "absl/strings/str_cat.h"
#include "server/status_convert.h"

namespace motiongraph::server {
namespace {

using Clock = std::chrono::steady_clock;
using motiongraph::v1::SynthesizeResponse;

double SecondsBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

class StreamSlot {
 public:
  StreamSlot(ServerStats& stats, int max)
      : stats_(stats), held_(stats.TryAcquireStream(max)) {}
  ~StreamSlot() {
    if (held_) stats_.ReleaseStream();
  }
  bool held() const { return held_; }

 private:
  ServerStats& stats_;
  const bool held_;
};

// Why the stream is gone, for the status and the log.
grpc::Status GoneStatus(const ServiceEnv& env, grpc::ServerContext* context,
                        const StreamQueue& queue) {
  if (queue.stalled()) {
    return grpc::Status(
        grpc::StatusCode::CANCELLED,
        absl::StrCat("the client read nothing for ",
                     env.limits.stream_stall_timeout_s,
                     " s (--stream-stall-timeout-s); the search was stopped"));
  }
  if (env.stopping != nullptr && env.stopping->load()) {
    return grpc::Status(grpc::StatusCode::UNAVAILABLE,
                        "the server is shutting down and its drain time "
                        "ran out; the search was stopped");
  }
  if (std::chrono::system_clock::now() >= context->deadline()) {
    return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                        "deadline exceeded; the search was stopped");
  }
  return grpc::Status(grpc::StatusCode::CANCELLED,
                      "the client cancelled the stream; the search was "
                      "stopped");
}

bool Gone(grpc::ServerContext* context) {
  return context->IsCancelled() ||
         std::chrono::system_clock::now() >= context->deadline();
}

}  // namespace

grpc::Status RunStream(const ServiceEnv& env, grpc::ServerContext* context,
                       SynthesizeWriter* writer, CallScope& call,
                       SynthesizeResponse header,
                       std::function<absl::Status(StreamQueue&)> produce) {
  StreamSlot slot(*env.stats, env.limits.max_streams);
  if (!slot.held()) {
    return grpc::Status(
        grpc::StatusCode::RESOURCE_EXHAUSTED,
        absl::StrCat("the server already runs ", env.limits.max_streams,
                     " streams (--max-streams); retry later"));
  }
  // TryCancel is thread-safe and makes the handler's blocked Write return.
  auto queue = std::make_shared<StreamQueue>(
      env.limits.stream_buffer_messages,
      std::chrono::milliseconds(
          static_cast<long long>(env.limits.stream_stall_timeout_s * 1000)),
      [context] { context->TryCancel(); });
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
    return grpc::Status(
        grpc::StatusCode::RESOURCE_EXHAUSTED,
        absl::StrCat("all ", env.pool->threads(),
                     " search workers are busy "
                     "and ",
                     env.pool->queue_bound(),
                     " searches are queued (--worker-threads, --queue-bound); "
                     "retry later"));
  }
  auto stop = [&](grpc::Status status) {
    queue->Close();
    call.set_stop_latency_s(queue->WaitForProducer());
    return status;
  };
  if (!writer->Write(header)) {
    return stop(grpc::Status(grpc::StatusCode::CANCELLED,
                             "the stream closed before the header was sent"));
  }
  int frames = 0;
  bool first_chunk = true;
  double first_chunk_wall_s = 0;
  SynthesizeResponse message;
  while (true) {
    if (Gone(context)) {
      call.set_frames(frames);
      return stop(GoneStatus(env, context, *queue));
    }
    const StreamQueue::PopResult r = queue->Pop(&message, kCancelPollInterval);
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
    }
    if (!writer->Write(message)) {
      call.set_frames(frames);
      return stop(Gone(context) || queue->stalled()
                      ? GoneStatus(env, context, *queue)
                      : grpc::Status(grpc::StatusCode::CANCELLED,
                                     "the stream was closed by the client"));
    }
    if (message.has_chunk() && first_chunk) {
      first_chunk = false;
      first_chunk_wall_s = SecondsBetween(call.start(), Clock::now());
    }
  }
  call.set_frames(frames);
  return ToGrpcStatus(queue->status());
}

}  // namespace motiongraph::server
