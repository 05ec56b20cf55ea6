// The RandomWalk streaming handler: the same stream shape as Synthesize
// (header without a path, chunks of about one second of motion, summary).
// The walk is generated and converted on the worker pool (Produce); this
// object lives on the gRPC thread and only converts the request and pumps the
// stream.
#ifndef MOTIONGRAPH_SERVER_RANDOM_WALK_HANDLER_H_
#define MOTIONGRAPH_SERVER_RANDOM_WALK_HANDLER_H_

#include <grpcpp/server_context.h>

#include "absl/status/status.h"
#include "motiongraph/v1/motiongraph.pb.h"
#include "server/graph_registry.h"
#include "server/request_validation.h"
#include "server/server_stats.h"
#include "server/service_env.h"
#include "server/stream_pump.h"
#include "server/stream_queue.h"

namespace motiongraph::server {

class RandomWalkHandler {
 public:
  RandomWalkHandler(const ServiceEnv& env, grpc::ServerContext* context,
                    const motiongraph::v1::RandomWalkRequest& request,
                    SynthesizeWriter* writer, CallScope& call)
      : env_(env),
        context_(context),
        request_(request),
        writer_(writer),
        call_(call) {}

  // Status codes as for Synthesize.
  grpc::Status Run();

  // Worker side: RandomWalk (seeded), cut to exactly plan.frames frames,
  // streamed in pieces of about one second; then the summary (metrics
  // without path error). Cancelled if the stream was closed.
  static absl::Status Produce(const LoadedGraph& graph,
                              const RandomWalkPlan& plan, StreamQueue& queue);

 private:
  const ServiceEnv& env_;
  grpc::ServerContext* const context_;
  const motiongraph::v1::RandomWalkRequest& request_;
  SynthesizeWriter* const writer_;
  CallScope& call_;
};

}  // namespace motiongraph::server

#endif  // MOTIONGRAPH_SERVER_RANDOM_WALK_HANDLER_H_
