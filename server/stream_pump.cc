// Handler side of streaming calls.
#include "server/stream_pump.h"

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
grpc::Status GoneStatus(grpc::ServerContext* context) {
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
                       std::function<void(StreamQueue&)> job) {
  StreamSlot slot(*env.stats, env.limits.max_streams);
  if (!slot.held()) {
    return grpc::Status(
        grpc::StatusCode::RESOURCE_EXHAUSTED,
        absl::StrCat("the server already runs ", env.limits.max_streams,
                     " streams (--max-streams); retry later"));
  }
  auto queue = std::make_shared<StreamQueue>(env.limits.stream_buffer_messages);
  const bool accepted = env.pool->TrySubmit(
      [queue, job = std::move(job)]() mutable { job(*queue); });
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
      return stop(GoneStatus(context));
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
      return stop(Gone(context)
                      ? GoneStatus(context)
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
