// GrpcNetwork's threads against what needs no server: a closed port, no
// connection, a missing CA file. (The end-to-end tests drive it against the
// real server.)
#include "client/grpc_network.h"

#include <chrono>
#include <thread>

#include "tests/util/test_util.h"

namespace motiongraph::client {
namespace {

// The first event within `timeout` (polling as the render loop does).
std::optional<NetEvent> NextEvent(NetworkPort& net, double timeout_s = 10.0) {
  const double end = MonotonicSeconds() + timeout_s;
  while (MonotonicSeconds() < end) {
    auto events = net.PollEvents();
    if (!events.empty()) return events.front();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return std::nullopt;
}

TEST(GrpcNetworkTest, ClosedPortIsUnavailable) {
  GrpcNetwork net;
  ConnectionSettings settings;
  settings.address = "127.0.0.1:1";  // Nothing listens on port 1.
  net.Connect(7, settings);
  const auto event = NextEvent(net);
  ASSERT_TRUE(event.has_value());
  const auto* result = std::get_if<ConnectResult>(&*event);
  ASSERT_NE(result, nullptr);
  EXPECT_EQ(result->attempt_id, 7u);
  EXPECT_EQ(result->status.code(), absl::StatusCode::kUnavailable)
      << result->status;
  EXPECT_FALSE(result->server_answered);
}

TEST(GrpcNetworkTest, StreamWithoutConnectionEnds) {
  GrpcNetwork net;
  net.StartRandomWalk(3, v1::RandomWalkRequest());
  const auto event = NextEvent(net);
  ASSERT_TRUE(event.has_value());
  const auto* end = std::get_if<StreamEnd>(&*event);
  ASSERT_NE(end, nullptr);
  EXPECT_EQ(end->stream_id, 3u);
  EXPECT_STATUS(end->status, absl::StatusCode::kFailedPrecondition,
                "not connected");
}

TEST(GrpcNetworkTest, MissingCaFileIsReported) {
  GrpcNetwork net;
  ConnectionSettings settings;
  settings.use_tls = true;
  settings.tls_ca_file = "/nonexistent/ca.pem";
  net.Connect(1, settings);
  const auto event = NextEvent(net);
  ASSERT_TRUE(event.has_value());
  EXPECT_STATUS(std::get<ConnectResult>(*event).status,
                absl::StatusCode::kNotFound, "TLS CA file");
}

TEST(GrpcNetworkTest, EmptyAddressIsAnInvalidArgument) {
  GrpcNetwork net;
  ConnectionSettings settings;
  settings.address = "";
  net.Connect(1, settings);
  const auto event = NextEvent(net);
  ASSERT_TRUE(event.has_value());
  EXPECT_STATUS(std::get<ConnectResult>(*event).status,
                absl::StatusCode::kInvalidArgument, "host:port");
}

}  // namespace
}  // namespace motiongraph::client
