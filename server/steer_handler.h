// The Steer handler: a bidirectional stream (gRPC's sync ServerReaderWriter).
// Three threads serve a call: this handler thread writes the stream (the
// StreamQueue pump, as for Synthesize), a reader thread it starts does every
// Read (SteerInbox), and the session runs paced to real time on a steering
// worker (steer_stream.h). No algorithm lives here.
//
// Steering workers are a WorkerPool of their own (SteerResources), one thread
// per running session: a session sleeps between frames, so it costs a thread,
// not a core, and path searches on the search pool can never hold up its
// frames (nor sessions take the search pool's threads). Its size is
// --max-steer-sessions, with no queue: a session either starts at once or is
// RESOURCE_EXHAUSTED. Every session also holds one of the --max-streams slots.
// Steering databases (steering_database.h) are built on a graph's first
// session and kept.
#ifndef MOTIONGRAPH_SERVER_STEER_HANDLER_H_
#define MOTIONGRAPH_SERVER_STEER_HANDLER_H_

#include <grpcpp/server_context.h>
#include <grpcpp/support/sync_stream.h>

#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "absl/status/statusor.h"
#include "common/synthesis/steering_database.h"
#include "motiongraph/v1/motiongraph.grpc.pb.h"
#include "server/graph_registry.h"
#include "server/server_stats.h"
#include "server/service_env.h"
#include "server/steer_inbox.h"
#include "server/worker_pool.h"

namespace motiongraph::server {

// Requests arrive undecoded: the reader decodes each (request_decode.h), so
// bytes that are not a SteerRequest are INVALID_ARGUMENT naming the message.
using SteerStream =
    grpc::ServerReaderWriter<motiongraph::v1::SynthesizeResponse,
                             grpc::ByteBuffer>;

// What every Steer call shares; owned by the service.
class SteerResources {
 public:
  // `sessions` steering workers (0: Steer is turned off).
  explicit SteerResources(int sessions);
  ~SteerResources();  // Joins the workers.

  WorkerPool* pool() { return pool_.get(); }
  // The graph's steering database, built on first use (FailedPrecondition for
  // a graph without motion to steer with).
  absl::StatusOr<std::shared_ptr<const SteeringDatabase>> DatabaseFor(
      const std::shared_ptr<const LoadedGraph>& graph);

 private:
  std::unique_ptr<WorkerPool> pool_;
  std::mutex mu_;
  std::map<const LoadedGraph*, std::shared_ptr<const SteeringDatabase>> dbs_;
  // Keeps the keys' graphs alive as long as their databases.
  std::vector<std::shared_ptr<const LoadedGraph>> graphs_;
};

class SteerHandler {
 public:
  SteerHandler(const ServiceEnv& env, SteerResources& resources,
               grpc::ServerContext* context, SteerStream* stream,
               CallScope& call)
      : env_(env),
        resources_(resources),
        context_(context),
        stream_(stream),
        call_(call) {}
  // Cancels the call and joins the reader if a path left it running.
  ~SteerHandler();
  SteerHandler(const SteerHandler&) = delete;
  SteerHandler& operator=(const SteerHandler&) = delete;

  // Codes: INVALID_ARGUMENT (bad or missing start, bad input), NOT_FOUND
  // (graph), RESOURCE_EXHAUSTED (stream slots, steering workers, input
  // rate), UNIMPLEMENTED (--max-steer-sessions 0), DEADLINE_EXCEEDED (no
  // start within --steer-idle-timeout-s, or the client's deadline),
  // CANCELLED, UNAVAILABLE (drain); OK after the summary.
  grpc::Status Run();

 private:
  void ReadLoop(SteerInbox& inbox);
  // Lets the reader finish (the client closes its side) for up to `grace`,
  // then cancels the call so its Read returns, and joins it. True if it had
  // to cancel (the client did not close its side in time).
  bool FinishReader(SteerInbox& inbox, std::chrono::milliseconds grace);
  grpc::Status Refuse(SteerInbox& inbox, grpc::Status status);

  const ServiceEnv& env_;
  SteerResources& resources_;
  grpc::ServerContext* const context_;
  SteerStream* const stream_;
  CallScope& call_;
  std::thread reader_;
  // Set before the reader proceeds past the first message.
  std::shared_ptr<const LoadedGraph> graph_;
  std::vector<int> labels_;
  // Why the first message did not decode (OK when it did); written by the
  // reader before it hands the message over (SteerInbox::PutFirst).
  absl::Status first_decode_error_;
};

}  // namespace motiongraph::server

#endif  // MOTIONGRAPH_SERVER_STEER_HANDLER_H_
