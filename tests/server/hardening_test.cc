// Integration: the defects a probe of the running server found (issue 15),
// each reproduced against the real motiongraph-server process over loopback.
// Test names carry the defect number.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "tests/server/server_fixture.h"
#include "tests/util/test_util.h"

namespace motiongraph::testing {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr char kToken[] = "s3cret-token-for-tests-0123456789";

int CountLines(const std::string& log, const std::string& fragment) {
  int n = 0;
  std::size_t at = 0;
  while ((at = log.find(fragment, at)) != std::string::npos) {
    ++n;
    at += fragment.size();
  }
  return n;
}

// A channel of its own connection (no subchannel sharing between channels
// with the same arguments) whose client never grants more than the initial
// 64 KiB HTTP/2 window: it reads nothing unless the test calls Read.
std::shared_ptr<grpc::Channel> NonReadingChannel(const std::string& address) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(64 << 20);
  args.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
  args.SetInt(GRPC_ARG_HTTP2_STREAM_LOOKAHEAD_BYTES, 1024);
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  return grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(),
                                   args);
}

class HardeningTest : public ServerTest {};

// Defect 1: a RandomWalk short enough to be produced entirely into the
// stream's queue (5 s with global positions: ~140 KB, more than the client's
// window) used to wait in Write() with no timer for as long as the client
// stayed. 64 such clients filled --max-streams. Now every one is cancelled
// within the stall timeout + 1 s, and a normal synthesis succeeds meanwhile.
// Defect 7 too: each of them is told why.
TEST_F(HardeningTest, Defect1NeverReadShortStreamsAreCancelledInTime) {
  constexpr int kClients = 64;
  constexpr double kStallS = 2;
  ASSERT_NO_FATAL_FAILURE(
      StartServer({"--stream-stall-timeout-s", "2", "--max-streams", "65"}));
  struct Stuck {
    std::shared_ptr<grpc::Channel> channel;
    std::unique_ptr<Stub> stub;
    grpc::ClientContext context;
    std::unique_ptr<grpc::ClientReader<v1::SynthesizeResponse>> reader;
  };
  std::vector<std::unique_ptr<Stuck>> stuck;
  v1::RandomWalkRequest walk;
  walk.set_graph(kTestGraph);
  walk.set_seconds(5);
  walk.set_include_global_positions(true);
  for (int i = 0; i < kClients; ++i) {
    auto s = std::make_unique<Stuck>();
    s->channel = NonReadingChannel(server_->address());
    s->stub = MakeStub(s->channel);
    s->context.set_deadline(std::chrono::system_clock::now() +
                            std::chrono::seconds(60));
    s->reader = s->stub->RandomWalk(&s->context, walk);
    stuck.push_back(std::move(s));
  }
  const auto t_wait = std::chrono::steady_clock::now();
  while (Stats(*stub_).active_streams() < kClients &&
         SecondsSince(t_wait) < 10) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(Stats(*stub_).active_streams(), kClients) << server_->Log();
  const auto t0 = std::chrono::steady_clock::now();

  // Meanwhile a normal synthesis (its own connection) is served.
  const StreamResult normal = Synthesize(*stub_, CircleRequest(1.41));
  EXPECT_TRUE(normal.status.ok()) << normal.status.error_message();
  EXPECT_TRUE(normal.summary.has_value());

  double freed_s = -1;
  while (SecondsSince(t0) < kStallS + 5) {
    if (Stats(*stub_).active_streams() == 0) {
      freed_s = SecondsSince(t0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::cout << "[server] " << kClients << " never-read short streams freed "
            << freed_s << " s after all were running (stall timeout " << kStallS
            << " s)\n";
  ASSERT_GE(freed_s, 0) << "streams still held " << kStallS + 5 << " s later";
  EXPECT_LE(freed_s, kStallS + 1);
  // Each client, reading now, gets what was buffered and then the reason.
  for (auto& s : stuck) {
    v1::SynthesizeResponse message;
    while (s->reader->Read(&message)) {
    }
    const grpc::Status status = s->reader->Finish();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED);
    EXPECT_THAT(status.error_message(),
                HasSubstr("the client read nothing for 2 s "
                          "(--stream-stall-timeout-s)"));
  }
  EXPECT_EQ(CountOf(Stats(*stub_), "RandomWalk", "CANCELLED"), kClients);
}

// Defect 7: a long stream whose reader stops (the producer's side of the
// stall) ends with the reason, not "Cancelled on the server side".
TEST_F(HardeningTest, Defect7StalledStreamCallerIsToldWhy) {
  ASSERT_NO_FATAL_FAILURE(StartServer({"--stream-stall-timeout-s", "1"}));
  auto stub = MakeStub(NonReadingChannel(server_->address()));
  v1::RandomWalkRequest walk;
  walk.set_graph(kTestGraph);
  walk.set_seconds(100);
  walk.set_include_global_positions(true);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() +
                       std::chrono::seconds(30));
  auto reader = stub->RandomWalk(&context, walk);
  ASSERT_GE(WaitForNoActiveStreams(*stub_, std::chrono::seconds(15)), 0)
      << server_->Log();
  v1::SynthesizeResponse message;
  while (reader->Read(&message)) {
  }
  const grpc::Status status = reader->Finish();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_THAT(status.error_message(),
              HasSubstr("the client read nothing for 1 s "
                        "(--stream-stall-timeout-s); the search was stopped"));
}

// Defect 2: a 100 KB unknown label used to be echoed whole, so the client
// got RESOURCE_EXHAUSTED (metadata over its limit) and a dropped connection.
TEST_F(HardeningTest, Defect2HugeUnknownLabelIsInvalidArgumentAndBounded) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  v1::SynthesizeRequest request = LineRequest(5);
  request.mutable_search()->add_labels(std::string(100000, 'x'));
  const StreamResult r = Synthesize(*stub_, request);
  EXPECT_EQ(r.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT)
      << r.status.error_message().substr(0, 300);
  EXPECT_THAT(r.status.error_message(), HasSubstr("search.labels[0] \"xxx"));
  EXPECT_THAT(r.status.error_message(),
              HasSubstr("is not a label of graph 'test' (its labels: walk)"));
  EXPECT_LE(r.status.error_message().size(), 1024u);
  // The same through the request id (metadata) and client tag paths: a huge
  // graph name is cut too, and the connection still works.
  v1::SynthesizeRequest named = LineRequest(5, std::string(100000, 'g'));
  const StreamResult n = Synthesize(*stub_, named);
  EXPECT_EQ(n.status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_LE(n.status.error_message().size(), 1024u);
  EXPECT_TRUE(Synthesize(*stub_, CircleRequest(1.41)).status.ok());
}

// Defect 3: with --auth-token-file, reflection used to list every service to
// anyone. Decision: with a token required, reflection is not served at all
// (every call except health needs the token; clients use the .proto).
TEST_F(HardeningTest, Defect3ReflectionIsNotServedWhenATokenIsRequired) {
  ScratchDir dir("token");
  { std::ofstream(dir.File("token")) << kToken << "\n"; }
  ASSERT_NO_FATAL_FAILURE(
      StartServer({"--auth-token-file", dir.File("token")}));
  for (const std::string& token : {std::string(), std::string(kToken)}) {
    const RawCallResult r = ReflectionListServices(channel_, token);
    EXPECT_EQ(r.status.error_code(), grpc::StatusCode::UNIMPLEMENTED)
        << r.status.error_message();
    EXPECT_TRUE(r.responses.empty());
  }
  EXPECT_EQ(HealthStatus(channel_), kServing);  // Health stays open.
  EXPECT_THAT(server_->Log(),
              HasSubstr("bearer token required, no reflection"));
}

TEST_F(HardeningTest, Defect3ReflectionListsServicesWithoutAToken) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  const RawCallResult r = ReflectionListServices(channel_);
  ASSERT_TRUE(r.status.ok()) << r.status.error_message();
  ASSERT_EQ(r.responses.size(), 1u);
  EXPECT_THAT(r.responses[0], HasSubstr("motiongraph.v1.MotionGraphService"));
}

// Defect 5: a SIGKILL during a cache write left NAME-<hash>.mgraph.tmp.<pid>.
// <rand> forever. A start now removes those whose writer is gone and keeps a
// running writer's.
TEST_F(HardeningTest, Defect5AbandonedCacheTemporariesAreRemoved) {
  ScratchDir cache("tmp-cache");
  // A pid that certainly ran and is gone: a child we reaped.
  const pid_t dead = fork();
  if (dead == 0) _exit(0);
  ASSERT_GT(dead, 0);
  int status = 0;
  ASSERT_EQ(waitpid(dead, &status, 0), dead);
  const std::string stale = cache.File(
      absl::StrCat("test-0123456789abcdef.mgraph.tmp.", dead, ".12345"));
  const std::string live = cache.File(
      absl::StrCat("test-0123456789abcdef.mgraph.tmp.", ::getpid(), ".678"));
  const std::string other = cache.File(
      absl::StrCat("other-0123456789abcdef.mgraph.tmp.", dead, ".9"));
  for (const std::string& f : {stale, live, other}) {
    std::ofstream(f) << std::string(4096, 'x');
  }
  auto started = ServerProcess::Start({"--data", DataDir(), "--build",
                                       "test=16:16_1[1-6]@30", "--cache-dir",
                                       cache.path()});
  ASSERT_TRUE(started.ok()) << started.status();
  server_ = *std::move(started);
  EXPECT_FALSE(fs::exists(stale)) << server_->Log();
  EXPECT_TRUE(fs::exists(live)) << "a running writer's file was removed";
  EXPECT_TRUE(fs::exists(other)) << "another graph's file was touched";
  EXPECT_THAT(server_->Log(),
              HasSubstr(absl::StrCat("(left by a cache write of process ", dead,
                                     ", which is gone)")));
}

// Defect 6: requests that do not decode used to get INTERNAL with an empty
// message and a libprotobuf ERROR line in the log, and none of ours.
TEST_F(HardeningTest, Defect6UndecodableRequestsAreInvalidArgument) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  struct Case {
    const char* name;
    std::string method;
    std::string bytes;
    const char* fragment;
  };
  const std::string svc = "/motiongraph.v1.MotionGraphService/";
  const Case cases[] = {
      // Field 1 (graph, string) holding the byte 0xff.
      {"invalid UTF-8", svc + "Synthesize", std::string("\x0a\x01\xff", 3),
       "String field 'motiongraph.v1.SynthesizeRequest.graph' contains "
       "invalid UTF-8"},
      // Field 3 (seed, varint) cut in the middle of its varint.
      {"truncated varint", svc + "RandomWalk", std::string("\x18\xff\xff", 3),
       "its 3 bytes are not the protobuf wire format"},
      {"random bytes", svc + "GetSkeleton",
       std::string("\xff\xfe\xfd\xfc\x01\x02\x03", 7),
       "the request is not a valid motiongraph.v1.GetSkeletonRequest"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const RawCallResult r = RawCall(channel_, c.method, c.bytes);
    EXPECT_EQ(r.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT)
        << r.status.error_message();
    EXPECT_THAT(r.status.error_message(), HasSubstr(c.fragment));
    EXPECT_TRUE(r.responses.empty());
  }
  const std::string log = server_->Log();
  EXPECT_THAT(log, ::testing::Not(HasSubstr("[libprotobuf")));
  EXPECT_EQ(CountLines(log, "code=INVALID_ARGUMENT"), 3) << log;
  EXPECT_THAT(log,
              HasSubstr("method=Synthesize graph=- code=INVALID_ARGUMENT"));
  const auto stats = Stats(*stub_);
  EXPECT_EQ(CountOf(stats, "Synthesize", "INVALID_ARGUMENT"), 1);
  EXPECT_EQ(CountOf(stats, "RandomWalk", "INVALID_ARGUMENT"), 1);
  EXPECT_EQ(CountOf(stats, "GetSkeleton", "INVALID_ARGUMENT"), 1);
}

// Defect 8: health NOT_SERVING during a drain was documented but not
// observable: the listener closed at once, so probes saw a refused
// connection. Now a probe on a new connection is answered NOT_SERVING while
// a stream still runs, new streams are refused with UNAVAILABLE, and the
// server exits as soon as the stream is done (not at the drain deadline).
TEST_F(HardeningTest, Defect8HealthAnswersNotServingDuringTheDrain) {
  ASSERT_NO_FATAL_FAILURE(StartServer({"--drain-timeout-s", "60"}));
  const v1::SynthesizeRequest slow = SlowSearchRequest();
  grpc::ClientContext running;
  running.set_deadline(std::chrono::system_clock::now() +
                       std::chrono::seconds(60));
  auto reader = stub_->Synthesize(&running, slow);
  v1::SynthesizeResponse message;
  ASSERT_TRUE(reader->Read(&message) && message.has_header());
  server_->Signal(SIGTERM);
  const auto t_wait = std::chrono::steady_clock::now();
  while (!absl::StrContains(server_->Log(), "draining") &&
         SecondsSince(t_wait) < 5) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  // A fresh connection, as a kubelet probe makes.
  EXPECT_EQ(HealthStatus(MakeChannel(server_->address())), kNotServing);
  EXPECT_EQ(HealthStatus(MakeChannel(server_->address()),
                         "motiongraph.v1.MotionGraphService"),
            kNotServing);
  const StreamResult refused = Synthesize(*stub_, CircleRequest(1.41));
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_THAT(refused.status.error_message(), HasSubstr("draining"));
  const auto t_cancel = std::chrono::steady_clock::now();
  running.TryCancel();
  while (reader->Read(&message)) {
  }
  (void)reader->Finish();
  EXPECT_EQ(server_->WaitExit(std::chrono::seconds(10)).value_or(-1), 0);
  EXPECT_LT(SecondsSince(t_cancel), 2.0) << "waited for the drain deadline";
}

// Defect 9: RSS stepped up after each round of large bad requests and never
// came back (glibc keeps freed memory in per-thread arenas: gRPC's threads
// each grew one). After each of 6 rounds of 32 concurrent 3.4 MB requests
// (220,000 path points, over --max-path-points) the RSS must settle back near
// idle.
TEST_F(HardeningTest, Defect9RssIsBoundedAfterRoundsOfLargeBadRequests) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  std::vector<std::pair<double, double>> many;
  for (int i = 0; i < 220000; ++i) many.emplace_back(0.001 * i, 0.5 * (i % 2));
  const v1::SynthesizeRequest request = PathRequest(many);
  ASSERT_GT(request.ByteSizeLong(), 3u << 20);
  const double mib = 1.0 / (1 << 20);
  std::vector<double> rss = {Stats(*stub_).resident_memory_bytes() * mib};
  constexpr int kRounds = 6, kConcurrent = 32;
  // Where the last round settles, and where any round may stand for a while
  // (a busy machine's allocator returns memory late: once 71 MiB for 10 s
  // after one round, 2 MiB after the next).
  constexpr double kBoundMiB = 64.0, kRoundBoundMiB = 128.0;
  for (int round = 0; round < kRounds; ++round) {
    std::vector<std::thread> threads;
    std::atomic<int> invalid{0};
    for (int t = 0; t < kConcurrent; ++t) {
      threads.emplace_back([&] {
        const StreamResult r = Synthesize(*stub_, request);
        invalid += r.status.error_code() == grpc::StatusCode::INVALID_ARGUMENT;
      });
    }
    for (std::thread& t : threads) t.join();
    EXPECT_EQ(invalid.load(), kConcurrent);
    // Where the RSS settles: the least of the samples taken until it is back
    // within the bound, for at most 10 s after the last round and 3 s after
    // the others (the server trims once a second after requests; gRPC frees
    // its buffers when it can, which on a loaded CI machine took more than
    // 3 s). Memory that is never returned still fails: the old server stayed
    // 140-210 MiB up for good.
    double settled = 1e30;
    const double wait_s = round + 1 == kRounds ? 10.0 : 3.0;
    const auto t0 = std::chrono::steady_clock::now();
    while (SecondsSince(t0) < wait_s && settled - rss[0] >= kBoundMiB) {
      settled = std::min(settled, Stats(*stub_).resident_memory_bytes() * mib);
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
    rss.push_back(settled);
  }
  std::cout << "[server] RSS (MiB) idle then after each round of "
            << kConcurrent << " x " << request.ByteSizeLong() * mib
            << " MiB bad requests:";
  for (double r : rss) std::cout << " " << r;
  std::cout << "\n";
  // The RSS comes back: no round leaves it 128 MiB above idle, and after the
  // last it settles within 64 MiB (it used to stay 140-210 MiB above it for
  // good; now 2-50 MiB after most rounds, depending on how the rounds'
  // allocations fell).
  for (double r : rss) EXPECT_LT(r - rss[0], kRoundBoundMiB);
  EXPECT_LT(rss.back() - rss[0], kBoundMiB);
}

}  // namespace
}  // namespace motiongraph::testing
