// The Synthesize streaming handler: checks the request, then streams the
// incremental path search's committed chunks as they come (header, chunks,
// summary). The search runs on the worker pool (Produce); this object lives
// on the gRPC thread and only converts the request and pumps the stream.
#ifndef MOTIONGRAPH_SERVER_SYNTHESIZE_HANDLER_H_
#define MOTIONGRAPH_SERVER_SYNTHESIZE_HANDLER_H_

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

class SynthesizeHandler {
 public:
  SynthesizeHandler(const ServiceEnv& env, grpc::ServerContext* context,
                    const motiongraph::v1::SynthesizeRequest& request,
                    SynthesizeWriter* writer, CallScope& call)
      : env_(env),
        context_(context),
        request_(request),
        writer_(writer),
        call_(call) {}

  // Status codes: INVALID_ARGUMENT, NOT_FOUND, RESOURCE_EXHAUSTED before any
  // message; CANCELLED / DEADLINE_EXCEEDED when the client goes away; OK
  // after the summary.
  grpc::Status Run();

  // Worker side: the search, frame conversion and metrics, pushing messages
  // into `queue` (chunks, then the summary). Returns Cancelled if the stream
  // was closed, or the search's error.
  static absl::Status Produce(const LoadedGraph& graph,
                              const SynthesisPlan& plan, StreamQueue& queue);

 private:
  const ServiceEnv& env_;
  grpc::ServerContext* const context_;
  const motiongraph::v1::SynthesizeRequest& request_;
  SynthesizeWriter* const writer_;
  CallScope& call_;
};

}  // namespace motiongraph::server

#endif  // MOTIONGRAPH_SERVER_SYNTHESIZE_HANDLER_H_
