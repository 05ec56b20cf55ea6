// RandomWalk: request -> SynthesizeRandomWalk on a worker -> streamed frames.
#include "server/random_walk_handler.h"

#include <utility>

#include "common/synthesis/synthesis.h"
#include "server/graph_lookup.h"
#include "server/proto_convert.h"
#include "server/status_convert.h"
#include "server/synthesis_stream.h"

namespace motiongraph::server {

using motiongraph::v1::SynthesizeResponse;

grpc::Status RandomWalkHandler::Run() {
  call_.set_tag(request_.client_tag());
  absl::StatusOr<std::shared_ptr<const LoadedGraph>> graph =
      LookUpGraph(env_, request_.graph(), call_);
  if (!graph.ok()) return ToGrpcStatus(graph.status());
  absl::StatusOr<RandomWalkPlan> plan =
      PlanRandomWalk(request_, **graph, env_.limits);
  if (!plan.ok()) return ToGrpcStatus(plan.status());

  SynthesizeResponse header;
  motiongraph::v1::StreamHeader* h = header.mutable_header();
  StreamHeaderToProto(call_.request_id(), **graph, h);

  return RunStream(env_, context_, writer_, call_, std::move(header),
                   [g = *std::move(graph), p = *plan](StreamQueue& queue) {
                     return Produce(*g, p, queue);
                   });
}

absl::Status RandomWalkHandler::Produce(const LoadedGraph& g,
                                        const RandomWalkPlan& plan,
                                        StreamQueue& queue) {
  RandomWalkOptions options;
  options.seconds = plan.seconds;
  options.seed = plan.seed;
  options.max_frames = plan.frames;
  options.cancel = queue.cancel_flag();
  options.motion = plan.motion;
  // A stopped stream's motion and metrics are never sent.
  options.motion.finish_when_stopped = false;
  return ProduceSynthesisStream(
      g, plan.global_positions,
      [&](const MotionChunkCallback& on_chunk) {
        return SynthesizeRandomWalk(g, options, on_chunk);
      },
      queue);
}

}  // namespace motiongraph::server
