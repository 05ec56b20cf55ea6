// Synthesize: request -> SynthesizePath on a worker -> streamed frames.
#include "server/synthesize_handler.h"

#include <memory>
#include <utility>

#include "common/synthesis/synthesis.h"
#include "server/graph_lookup.h"
#include "server/proto_convert.h"
#include "server/status_convert.h"
#include "server/synthesis_stream.h"

namespace motiongraph::server {

using motiongraph::v1::SynthesizeResponse;

grpc::Status SynthesizeHandler::Run() {
  call_.set_tag(request_.client_tag());
  absl::StatusOr<std::shared_ptr<const LoadedGraph>> graph =
      LookUpGraph(env_, request_.graph(), call_);
  if (!graph.ok()) return ToGrpcStatus(graph.status());
  absl::StatusOr<SynthesisPlan> plan =
      PlanSynthesis(request_, **graph, env_.limits);
  if (!plan.ok()) return ToGrpcStatus(plan.status());

  SynthesizeResponse header;
  motiongraph::v1::StreamHeader* h = header.mutable_header();
  StreamHeaderToProto(call_.request_id(), **graph, h);
  ThinnedPathToProto(plan->path, h->mutable_resampled_path());
  h->set_path_length_m(plan->path.length_m());

  return RunStream(env_, context_, writer_, call_, std::move(header),
                   [g = *std::move(graph),
                    p = std::make_shared<SynthesisPlan>(*std::move(plan))](
                       StreamQueue& queue) { return Produce(*g, *p, queue); });
}

absl::Status SynthesizeHandler::Produce(const LoadedGraph& g,
                                        const SynthesisPlan& plan,
                                        StreamQueue& queue) {
  SearchOptions search = plan.search;
  search.cancel = queue.cancel_flag();
  // A stopped stream's motion and metrics are never sent.
  SynthesisOptions synthesis = plan.synthesis;
  synthesis.motion.finish_when_stopped = false;
  return ProduceSynthesisStream(
      g, plan.global_positions,
      [&](const MotionChunkCallback& on_chunk) {
        return SynthesizePath(g, plan.path, search, synthesis, on_chunk);
      },
      queue);
}

}  // namespace motiongraph::server
