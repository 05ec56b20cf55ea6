// C++ client helpers for the integration tests: channels (plaintext or TLS),
// health checks, reading a whole synthesis stream with arrival times, stats.
#ifndef MOTIONGRAPH_TESTS_SERVER_TEST_CLIENT_H_
#define MOTIONGRAPH_TESTS_SERVER_TEST_CLIENT_H_

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "health/v1/health.grpc.pb.h"
#include "motiongraph/v1/motiongraph.grpc.pb.h"

namespace motiongraph::testing {

namespace v1 = ::motiongraph::v1;
using Stub = v1::MotionGraphService::Stub;

// `ca_pem` non-empty: TLS trusting that certificate, for host "localhost".
std::shared_ptr<grpc::Channel> MakeChannel(const std::string& address,
                                           const std::string& ca_pem = "");
std::unique_ptr<Stub> MakeStub(const std::shared_ptr<grpc::Channel>& channel);

// A context with an optional deadline and bearer token.
std::unique_ptr<grpc::ClientContext> MakeContext(
    std::chrono::milliseconds deadline = std::chrono::seconds(60),
    const std::string& token = "");

// Health Check of `service` ("" = the whole server): its status, or the RPC
// error code as a negative number.
int HealthStatus(const std::shared_ptr<grpc::Channel>& channel,
                 const std::string& service = "");
constexpr int kServing = grpc::health::v1::HealthCheckResponse::SERVING;
constexpr int kNotServing = grpc::health::v1::HealthCheckResponse::NOT_SERVING;

struct StreamResult {
  grpc::Status status;
  std::optional<v1::StreamHeader> header;
  std::vector<v1::FrameChunk> chunks;
  std::optional<v1::StreamSummary> summary;
  std::vector<double> chunk_arrival_s;  // Since the call started.
  double summary_arrival_s = -1;
  int frames = 0;
  // Protocol problems seen while reading (message order, frame gaps).
  std::vector<std::string> errors;
};

// Reads the stream to its end. `on_chunk` (optional) is called after each
// chunk with the context, e.g. to cancel; returning false stops reading
// (the call is then cancelled).
using ChunkHook =
    std::function<bool(grpc::ClientContext&, const StreamResult&)>;
StreamResult ReadStream(
    std::unique_ptr<grpc::ClientReader<v1::SynthesizeResponse>> reader,
    grpc::ClientContext& context, const ChunkHook& on_chunk = {});

StreamResult Synthesize(
    Stub& stub, const v1::SynthesizeRequest& request,
    std::chrono::milliseconds deadline = std::chrono::seconds(60),
    const ChunkHook& on_chunk = {});
StreamResult RandomWalk(
    Stub& stub, const v1::RandomWalkRequest& request,
    std::chrono::milliseconds deadline = std::chrono::seconds(60));

// A request for `points` (x, z metres) on graph `graph`.
v1::SynthesizeRequest PathRequest(
    const std::vector<std::pair<double, double>>& points,
    const std::string& graph = "test");
v1::SynthesizeRequest LineRequest(double length_m,
                                  const std::string& graph = "test");
v1::SynthesizeRequest CircleRequest(double radius_m,
                                    const std::string& graph = "test");
v1::SynthesizeRequest ZigzagRequest(double leg_m, int legs, double angle_rad,
                                    const std::string& graph = "test");
// A search that runs for seconds, for tests and benchmarks that stop one
// midway: a 100 m zigzag of 2 m legs at the largest horizon the server allows
// by default (4 s), whose steps after the first (2 s, first_horizon_s) are
// hard enough to run into the search's CPU guard on the test graph, so it
// stays slow on a faster machine or search (3.8 s of CPU per 30 s of motion
// here). A 100 m line with a 3 s horizon took 4.5 s before the search's
// tighter bound and 0.1 s after, too short for a 0.6 s deadline.
v1::SynthesizeRequest SlowSearchRequest(const std::string& graph = "test");

v1::GetServerStatsResponse Stats(Stub& stub, const std::string& token = "");
std::int64_t CountOf(const v1::GetServerStatsResponse& stats,
                     const std::string& method, const std::string& code);

// Polls GetServerStats until active_streams == 0; the time it took, or -1
// after `timeout`.
double WaitForNoActiveStreams(Stub& stub, std::chrono::milliseconds timeout);

// A stub whose channel keeps HTTP/2's 64 KiB window (no BDP probing) and
// takes messages up to 64 MiB: a client that stops reading fills its window
// soon (the stall tests).
std::unique_ptr<Stub> MakeSmallWindowStub(const std::string& address);

double SecondsSince(std::chrono::steady_clock::time_point t0);

// A call made with raw bytes (gRPC's generic stub): any method, any payload,
// so tests can send what a generated client never would.
struct RawCallResult {
  grpc::Status status;
  std::vector<std::string> responses;  // Each message's bytes.
};
RawCallResult RawCall(
    const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
    const std::string& request,
    std::chrono::milliseconds deadline = std::chrono::seconds(10),
    const std::string& token = "");

// Reflection's ListServices (grpc.reflection.v1alpha), over RawCall.
RawCallResult ReflectionListServices(
    const std::shared_ptr<grpc::Channel>& channel,
    const std::string& token = "");

}  // namespace motiongraph::testing

#endif  // MOTIONGRAPH_TESTS_SERVER_TEST_CLIENT_H_
