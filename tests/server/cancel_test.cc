// Integration: a cancelled or expired stream stops its search promptly, and
// a busy server refuses work at once instead of hanging.
#include <atomic>
#include <regex>
#include <thread>

#include "tests/server/server_fixture.h"

namespace motiongraph::testing {
namespace {

// The stop_ms values of the server's log lines for `code`.
std::vector<double> StopMillis(const std::string& log,
                               const std::string& code) {
  std::vector<double> out;
  const std::regex re("code=" + code + " [^\n]* stop_ms=([0-9.]+)");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), re);
       it != std::sregex_iterator(); ++it) {
    out.push_back(std::stod((*it)[1]));
  }
  return out;
}

class CancelTest : public ServerTest {};

TEST_F(CancelTest, ClientCancelMidStreamStopsTheSearchPromptly) {
  StartServer();
  std::chrono::steady_clock::time_point cancelled_at;
  const StreamResult r =
      Synthesize(*stub_, SlowSearchRequest(), std::chrono::seconds(60),
                 [&](grpc::ClientContext&, const StreamResult& so_far) {
                   if (so_far.chunks.size() < 2) return true;
                   cancelled_at = std::chrono::steady_clock::now();
                   return false;  // ReadStream calls TryCancel.
                 });
  EXPECT_EQ(r.status.error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_FALSE(r.summary.has_value());
  // The stream's slot is released only after its search has stopped.
  const double wait_s = WaitForNoActiveStreams(*stub_, std::chrono::seconds(2));
  const double since_cancel_s = SecondsSince(cancelled_at);
  ASSERT_GE(wait_s, 0) << "the search did not stop within 2 s";
  const auto stats = Stats(*stub_);
  EXPECT_EQ(CountOf(stats, "Synthesize", "CANCELLED"), 1);
  EXPECT_EQ(CountOf(stats, "Synthesize", "OK"), 0);
  const std::vector<double> stop = StopMillis(server_->Log(), "CANCELLED");
  ASSERT_EQ(stop.size(), 1u) << server_->Log();
  std::cout << "[server] cancel: TryCancel -> no active stream observed after "
            << 1000 * since_cancel_s << " ms (upper bound incl. polling); "
            << "server close -> search stopped " << stop[0] << " ms\n";
  EXPECT_LT(since_cancel_s, 1.0);
  EXPECT_LT(stop[0], 250.0);
}

TEST_F(CancelTest, DeadlineExceededStopsTheSearch) {
  StartServer();
  const auto t0 = std::chrono::steady_clock::now();
  const StreamResult r =
      Synthesize(*stub_, SlowSearchRequest(), std::chrono::milliseconds(600));
  EXPECT_EQ(r.status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_LT(SecondsSince(t0), 2.0);
  EXPECT_TRUE(r.header.has_value());
  EXPECT_FALSE(r.summary.has_value());
  ASSERT_GE(WaitForNoActiveStreams(*stub_, std::chrono::seconds(2)), 0);
  EXPECT_EQ(CountOf(Stats(*stub_), "Synthesize", "DEADLINE_EXCEEDED"), 1);
}

// A client that opens a stream and stops reading: once the transport and the
// stream's buffer are full, the server gives up after --stream-stall-timeout-s
// and frees the worker instead of holding it for as long as the connection
// lives.
TEST_F(CancelTest, ReaderThatStopsReadingIsCancelledAndFreesItsWorker) {
  StartServer({"--stream-stall-timeout-s", "1"});
  auto stub = MakeSmallWindowStub(server_->address());
  v1::RandomWalkRequest walk;
  walk.set_graph(kTestGraph);
  walk.set_seconds(100);  // About 2.6 MB of frames with positions.
  walk.set_include_global_positions(true);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() +
                       std::chrono::seconds(60));
  auto reader = stub->RandomWalk(&context, walk);
  v1::SynthesizeResponse message;
  ASSERT_TRUE(reader->Read(&message) && message.has_header());
  // No more reads: the stream must end on the server within the stall
  // timeout plus the time to fill the buffers.
  const double freed_s =
      WaitForNoActiveStreams(*stub_, std::chrono::seconds(10));
  EXPECT_GE(freed_s, 0) << server_->Log();
  EXPECT_THAT(server_->Log(),
              ::testing::HasSubstr("read nothing for 1 s "
                                   "(--stream-stall-timeout-s)"));
  while (reader->Read(&message)) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
  std::cout << "[server] stalled reader: stream freed " << freed_s
            << " s after the client stopped reading (timeout 1 s)\n";
}

// One worker, one queue slot: a running search, a queued one, then an
// immediate RESOURCE_EXHAUSTED; the queued one completes once the first is
// cancelled.
TEST_F(CancelTest, FullPoolAnswersResourceExhaustedImmediately) {
  StartServer({"--worker-threads", "1", "--queue-bound", "1"});
  grpc::ClientContext running;
  running.set_deadline(std::chrono::system_clock::now() +
                       std::chrono::seconds(60));
  auto reader = stub_->Synthesize(&running, SlowSearchRequest());
  v1::SynthesizeResponse message;
  ASSERT_TRUE(reader->Read(&message) && message.has_header());
  ASSERT_TRUE(reader->Read(&message) && message.has_chunk());

  StreamResult queued;
  std::thread queued_thread([&] {
    auto stub = MakeStub(MakeChannel(server_->address()));
    queued = Synthesize(*stub, CircleRequest(1.41));
  });
  // Wait until the queued stream holds its slot.
  const auto t_wait = std::chrono::steady_clock::now();
  while (Stats(*stub_).active_streams() < 2 && SecondsSince(t_wait) < 5) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const auto t0 = std::chrono::steady_clock::now();
  const StreamResult refused = Synthesize(*stub_, CircleRequest(1.41));
  const double refused_s = SecondsSince(t0);
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(refused.status.error_message(),
              ::testing::HasSubstr("all 1 search workers are busy and 1 "
                                   "searches are queued"));
  EXPECT_LT(refused_s, 0.5);
  EXPECT_FALSE(refused.header.has_value());

  running.TryCancel();
  while (reader->Read(&message)) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
  queued_thread.join();
  EXPECT_TRUE(queued.status.ok()) << queued.status.error_message();
  EXPECT_TRUE(queued.summary && queued.summary->halted());
}

TEST_F(CancelTest, StreamLimitAnswersResourceExhausted) {
  StartServer({"--max-streams", "1"});
  grpc::ClientContext running;
  auto reader = stub_->Synthesize(&running, SlowSearchRequest());
  v1::SynthesizeResponse message;
  ASSERT_TRUE(reader->Read(&message) && message.has_header());
  v1::RandomWalkRequest walk;
  walk.set_graph(kTestGraph);
  walk.set_seconds(1);
  const StreamResult refused = RandomWalk(*stub_, walk);
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(refused.status.error_message(),
              ::testing::HasSubstr("already runs 1 streams (--max-streams)"));
  // Unary calls are not streams: still served.
  auto context = MakeContext();
  v1::ListGraphsResponse list;
  EXPECT_TRUE(stub_->ListGraphs(context.get(), {}, &list).ok());
  running.TryCancel();
  while (reader->Read(&message)) {
  }
  (void)reader->Finish();
  ASSERT_GE(WaitForNoActiveStreams(*stub_, std::chrono::seconds(2)), 0);
  EXPECT_TRUE(RandomWalk(*stub_, walk).status.ok());
}

}  // namespace
}  // namespace motiongraph::testing
