// Unit tests of motiongraph_server pieces in process: worker pool, stream
// queue, status conversion, build specs, names, tokens, frame encoding.
#include <atomic>
#include <cmath>
#include <thread>

#include "common/graph/graph_build.h"
#include "common/synthesis/walk.h"
#include "server/auth.h"
#include "server/frame_encoder.h"
#include "server/graph_loader.h"
#include "server/graph_registry.h"
#include "server/proto_convert.h"
#include "server/server.h"
#include "server/status_convert.h"
#include "server/stream_queue.h"
#include "server/worker_pool.h"
#include "tests/util/synthetic_graph.h"
#include "tests/util/test_util.h"

namespace motiongraph::server {
namespace {

using std::chrono::milliseconds;

// Sets `flag` when it goes out of scope, so blocked pool tasks are released
// even when an assertion returns early.
struct SetOnExit {
  std::atomic<bool>& flag;
  ~SetOnExit() { flag = true; }
};

TEST(WorkerPoolTest, RefusesAtOnceWhenWorkersAndQueueAreFull) {
  std::atomic<bool> release{false};
  std::atomic<int> ran{0};
  WorkerPool pool(2, 1);
  SetOnExit release_on_exit{release};
  auto blocker = [&] {
    while (!release.load()) std::this_thread::sleep_for(milliseconds(1));
    ++ran;
  };
  ASSERT_TRUE(pool.TrySubmit(blocker));
  ASSERT_TRUE(pool.TrySubmit(blocker));
  while (pool.busy() < 2) std::this_thread::sleep_for(milliseconds(1));
  EXPECT_TRUE(pool.TrySubmit(blocker));  // The one queue slot.
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(pool.TrySubmit(blocker));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, milliseconds(50));
  EXPECT_EQ(pool.queued(), 1);
  release = true;
  pool.Stop();  // Runs everything accepted.
  EXPECT_EQ(ran.load(), 3);
  EXPECT_FALSE(pool.TrySubmit([] {}));
}

// A task that releases its worker before it ends (its result handed over)
// lets the next task in at once, on a pool with no queue; that task runs
// when the worker is back. Without the release it is refused.
TEST(WorkerPoolTest, AReleasedWorkerTakesTheNextTaskWhenItIsBack) {
  std::atomic<bool> released{false}, finish{false};
  std::atomic<int> ran{0};
  WorkerPool pool(1, 0);
  SetOnExit finish_on_exit{finish};
  ASSERT_TRUE(pool.TrySubmit([&] {
    WorkerPool::ReleaseCurrentTask();
    WorkerPool::ReleaseCurrentTask();  // Once per task: the second is a no-op.
    released = true;
    while (!finish.load()) std::this_thread::sleep_for(milliseconds(1));
    ++ran;
  }));
  while (!released.load()) std::this_thread::sleep_for(milliseconds(1));
  EXPECT_EQ(pool.busy(), 0);
  EXPECT_TRUE(pool.TrySubmit([&] { ++ran; }));
  EXPECT_FALSE(
      pool.TrySubmit([&] { ++ran; }));  // Its one worker is spoken for.
  finish = true;
  pool.Stop();
  EXPECT_EQ(ran.load(), 2);
  EXPECT_EQ(pool.busy(), 0);

  // Without the release a running task keeps its worker.
  std::atomic<bool> go{false};
  WorkerPool plain(1, 0);
  ASSERT_TRUE(plain.TrySubmit([&] {
    while (!go.load()) std::this_thread::sleep_for(milliseconds(1));
  }));
  while (plain.busy() < 1) std::this_thread::sleep_for(milliseconds(1));
  EXPECT_FALSE(plain.TrySubmit([] {}));
  go = true;
  WorkerPool::ReleaseCurrentTask();  // Outside a pool's task: a no-op.
  plain.Stop();
}

TEST(StreamQueueTest, PushBlocksWhenFullAndCloseReleasesTheProducer) {
  StreamQueue q(2);
  ASSERT_TRUE(q.BeginProducing());
  std::atomic<int> pushed{0};
  std::atomic<bool> last_push_failed{false};
  std::thread producer([&] {
    for (int i = 0; i < 5; ++i) {
      if (!q.Push({})) {
        last_push_failed = true;
        break;
      }
      ++pushed;
    }
    q.Finish(absl::CancelledError("closed"));
  });
  while (pushed.load() < 2) std::this_thread::sleep_for(milliseconds(1));
  std::this_thread::sleep_for(milliseconds(20));
  EXPECT_EQ(pushed.load(), 2);  // Backpressure: the third Push waits.
  EXPECT_FALSE(q.cancel_flag()->load());
  q.Close();
  EXPECT_TRUE(q.cancel_flag()->load());
  EXPECT_GE(q.WaitForProducer(), 0.0);
  producer.join();
  EXPECT_TRUE(last_push_failed.load());
  EXPECT_EQ(q.status().code(), absl::StatusCode::kCancelled);
}

TEST(StreamQueueTest, DeliversInOrderThenFinished) {
  StreamQueue q(1);
  ASSERT_TRUE(q.BeginProducing());
  std::thread producer([&] {
    for (int i = 0; i < 3; ++i) {
      motiongraph::v1::SynthesizeResponse m;
      m.mutable_chunk()->set_first_frame(i);
      ASSERT_TRUE(q.Push(std::move(m)));
    }
    q.Finish(absl::OkStatus());
  });
  motiongraph::v1::SynthesizeResponse m;
  std::vector<int> got;
  while (true) {
    const auto r = q.Pop(&m, milliseconds(100));
    if (r == StreamQueue::PopResult::kFinished) break;
    if (r == StreamQueue::PopResult::kMessage)
      got.push_back(m.chunk().first_frame());
  }
  producer.join();
  EXPECT_EQ(got, (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(q.status().ok());
  EXPECT_EQ(q.Pop(&m, milliseconds(1)), StreamQueue::PopResult::kFinished);
}

TEST(WorkerPoolTest, AbandonedQueuedTasksGiveWayToLiveOnes) {
  std::atomic<bool> release{false};
  SetOnExit release_on_exit{release};
  WorkerPool pool(1, 1);
  std::atomic<int> ran{0};
  ASSERT_TRUE(pool.TrySubmit([&] {
    while (!release.load()) std::this_thread::sleep_for(milliseconds(1));
  }));
  while (pool.busy() < 1) std::this_thread::sleep_for(milliseconds(1));
  std::atomic<bool> gone{false};
  ASSERT_TRUE(pool.TrySubmit([&] { ++ran; }, [&] { return gone.load(); }));
  EXPECT_FALSE(pool.TrySubmit([&] { ran += 10; }));  // Full.
  gone = true;  // Its client left: the queued task no longer holds room.
  EXPECT_TRUE(pool.TrySubmit([&] { ran += 100; }));
  EXPECT_EQ(pool.queued(), 1);
  release = true;
  pool.Stop();
  EXPECT_EQ(ran.load(), 100);
}

TEST(StreamQueueTest, ReaderThatStopsReadingIsGivenUpOn) {
  std::atomic<int> stalls{0};
  StreamQueue q(1, milliseconds(50), [&] { ++stalls; });
  ASSERT_TRUE(q.BeginProducing());
  ASSERT_TRUE(q.Push({}));  // Fills the queue; nobody pops.
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(q.Push({}));
  EXPECT_GE(std::chrono::steady_clock::now() - t0, milliseconds(50));
  EXPECT_EQ(stalls.load(), 1);
  EXPECT_TRUE(q.stalled());
  EXPECT_TRUE(q.closed());
  EXPECT_TRUE(q.cancel_flag()->load());
  q.Finish(absl::CancelledError("stalled"));
  q.Close();  // What the handler does next: idempotent.
  EXPECT_GE(q.WaitForProducer(), 0.0);
}

TEST(StreamQueueTest, ClosedBeforeStartNeverStarts) {
  StreamQueue q(1);
  q.Close();
  EXPECT_FALSE(q.BeginProducing());
  EXPECT_EQ(q.WaitForProducer(), 0.0);  // Returns at once.
}

TEST(StatusConvertTest, KeepsCodeAndMessage) {
  EXPECT_TRUE(ToGrpcStatus(absl::OkStatus()).ok());
  const grpc::Status s = ToGrpcStatus(absl::NotFoundError("graph 'x'"));
  EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(s.error_message(), "graph 'x'");
  EXPECT_EQ(ToGrpcStatus(absl::ResourceExhaustedError("")).error_code(),
            grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(ToGrpcStatus(absl::UnauthenticatedError("")).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(StatusCodeName(grpc::StatusCode::DEADLINE_EXCEEDED),
            "DEADLINE_EXCEEDED");
}

TEST(GraphBuildSpecTest, ParsesAndFormats) {
  ASSERT_OK_AND_ASSIGN(
      GraphBuildSpec s,
      ParseGraphBuildSpec("walk-run=16:16_1[1-9],16_2[0-9],16_3[0-2],16_3[5-9],"
                          "16_4[0-9],16_5[0-6],16_58@30"));
  EXPECT_EQ(s.name, "walk-run");
  EXPECT_EQ(s.subdir, "16");
  EXPECT_EQ(
      s.clip_glob,
      "16_1[1-9],16_2[0-9],16_3[0-2],16_3[5-9],16_4[0-9],16_5[0-6],16_58");
  EXPECT_EQ(s.fps, 30);
  EXPECT_EQ(FormatGraphBuildSpec(s),
            "walk-run=16:16_1[1-9],16_2[0-9],16_3[0-2],16_3[5-9],16_4[0-9],16_"
            "5[0-6],16_58@30");
  EXPECT_EQ(FormatGraphBuildSpec(DefaultGraphBuildSpec()),
            FormatGraphBuildSpec(s));
  ASSERT_OK_AND_ASSIGN(GraphBuildSpec bare, ParseGraphBuildSpec("all=*"));
  EXPECT_EQ(bare.subdir, "");
  EXPECT_EQ(bare.fps, 30);
  EXPECT_STATUS(ParseGraphBuildSpec("noequals"),
                absl::StatusCode::kInvalidArgument,
                "expected NAME=SUBDIR:GLOB@FPS");
  EXPECT_STATUS(ParseGraphBuildSpec("bad name=*"),
                absl::StatusCode::kInvalidArgument, "graph name 'bad name'");
  EXPECT_STATUS(ParseGraphBuildSpec("a=16:*@fast"),
                absl::StatusCode::kInvalidArgument, "frame rate 'fast'");
}

TEST(GraphNameTest, AcceptsPlainNamesOnly) {
  EXPECT_TRUE(IsValidGraphName("walk-run"));
  EXPECT_TRUE(IsValidGraphName("a.b_C-9"));
  EXPECT_FALSE(IsValidGraphName(""));
  EXPECT_FALSE(IsValidGraphName("a b"));
  EXPECT_FALSE(IsValidGraphName("../x"));
  EXPECT_FALSE(IsValidGraphName(std::string(65, 'a')));
}

TEST(BearerTokenAuthTest, RejectsShortOrSpacedTokens) {
  EXPECT_TRUE(BearerTokenAuth::FromToken("0123456789abcdef").ok());
  EXPECT_STATUS(BearerTokenAuth::FromToken("short"),
                absl::StatusCode::kInvalidArgument, "expected 16 to 4096");
  EXPECT_STATUS(BearerTokenAuth::FromToken("0123456789 abcdef"),
                absl::StatusCode::kInvalidArgument, "without spaces");
}

absl::StatusOr<BuiltGraph> SmallGraph() {
  auto db = testing::RandomDatabase(3, 4, 40);
  if (db == nullptr) return absl::InternalError("synthetic database");
  GraphBuildOptions o;
  o.window_s = 0.3;
  o.accept = AcceptRule::kBestFraction;
  o.keep_fraction = 0.35;
  return BuildMotionGraph(*db, {}, o);
}

// The streamed frames are exactly WalkToClip's.
TEST(FrameEncoderTest, EncodesTheWalkAsWalkToClipDoes) {
  ASSERT_OK_AND_ASSIGN(BuiltGraph built, SmallGraph());
  ASSERT_OK_AND_ASSIGN(Walk walk, RandomWalk(built.graph, 6.0, 5));
  const Clip reference = WalkToClip(built.graph, walk);
  FrameEncoder encoder(built.graph.skeleton(), /*global_positions=*/true);
  motiongraph::v1::FrameChunk chunk;
  encoder.Encode(reference, 3, reference.num_frames(), &chunk);
  EXPECT_EQ(chunk.first_frame(), 3);
  ASSERT_EQ(chunk.frames_size(), reference.num_frames() - 3);
  for (int i = 0; i < chunk.frames_size(); ++i) {
    const auto& f = chunk.frames(i);
    const int frame = 3 + i;
    EXPECT_VEC3_NEAR(glm::vec3(f.root_position_m(0), f.root_position_m(1),
                               f.root_position_m(2)),
                     reference.root_positions[frame], 0.0f);
    const glm::quat q = reference.rotations(frame)[1];
    EXPECT_EQ(f.local_rotations_wxyz(4), q.w);
    EXPECT_EQ(f.local_rotations_wxyz(7), q.z);
    EXPECT_EQ(f.global_positions_m_size(), 6);
  }
}

// A chunk split into messages: frames in order, progress rising to the
// chunk's, arc lengths the root's floor travel, `final` on the last only.
TEST(FrameEncoderTest, SplitsChunksIntoMessages) {
  ASSERT_OK_AND_ASSIGN(BuiltGraph built, SmallGraph());
  ASSERT_OK_AND_ASSIGN(Walk walk, RandomWalk(built.graph, 6.0, 5));
  const Clip motion = WalkToClip(built.graph, walk);
  std::vector<double> arc(motion.num_frames(), 0.0);
  for (int f = 1; f < motion.num_frames(); ++f) {
    const glm::vec3 a = motion.root_positions[f - 1];
    const glm::vec3 b = motion.root_positions[f];
    arc[f] = arc[f - 1] + std::hypot(b.x - a.x, b.z - a.z);
  }
  const int begin = 10, end = motion.num_frames();
  const MotionChunk chunk{.motion = motion,
                          .first_frame = begin,
                          .num_frames = end - begin,
                          .progress = 0.8,
                          .arc_m = arc[end - 1],
                          .final = true};
  FrameEncoder encoder(built.graph.skeleton(), false);
  StreamQueue queue(1000);
  ASSERT_TRUE(queue.BeginProducing());
  ASSERT_TRUE(PushFrameChunks(encoder, chunk, 0.2, 50, queue));
  queue.Finish(absl::OkStatus());
  int next = begin;
  double last_progress = 0.2;
  motiongraph::v1::SynthesizeResponse m;
  int messages = 0;
  while (queue.Pop(&m, std::chrono::seconds(1)) ==
         StreamQueue::PopResult::kMessage) {
    ++messages;
    ASSERT_TRUE(m.has_chunk());
    const auto& c = m.chunk();
    EXPECT_EQ(c.first_frame(), next);
    next += c.frames_size();
    EXPECT_LE(c.frames_size(), 50);
    EXPECT_GT(c.progress(), last_progress);
    last_progress = c.progress();
    EXPECT_NEAR(c.arc_length_m(), arc[next - 1], 1e-6);
    EXPECT_EQ(c.final(), next == end);
  }
  EXPECT_EQ(next, end);
  EXPECT_EQ(messages, (end - begin + 49) / 50);
  EXPECT_NEAR(last_progress, 0.8, 1e-12);
}

TEST(ProtoConvertTest, CarriesTheCleanupAndPathNumbers) {
  SynthesisMetrics m;
  m.cleanup = true;
  m.ik_max_ankle_error_m = 0.0004;
  m.root_adjusted_frames = 12;
  m.max_root_shift_m = 0.05;
  m.speed_limited_leg_frames = 7;
  m.max_speed_limited_lag_m = 0.012;
  m.max_rotation_speed_over_source_max = 0.93;
  m.max_path_miss_m = 0.42;
  m.follow_tolerance_m = 0.21;
  motiongraph::v1::Metrics out;
  MetricsToProto(m, &out);
  EXPECT_TRUE(out.cleanup());
  EXPECT_DOUBLE_EQ(out.ik_max_error_m(), 0.0004);
  EXPECT_EQ(out.root_adjusted_frames(), 12);
  EXPECT_DOUBLE_EQ(out.max_root_shift_m(), 0.05);
  EXPECT_EQ(out.speed_limited_leg_frames(), 7);
  EXPECT_DOUBLE_EQ(out.max_speed_limited_lag_m(), 0.012);
  EXPECT_DOUBLE_EQ(out.max_rotation_speed_over_source_max(), 0.93);
  EXPECT_DOUBLE_EQ(out.max_path_miss_m(), 0.42);
  EXPECT_DOUBLE_EQ(out.follow_tolerance_m(), 0.21);
}

TEST(ProtoConvertTest, ThinsHeaderPathsToTenCentimetres) {
  ASSERT_OK_AND_ASSIGN(
      Path path,
      Path::FromPolyline(std::vector<glm::dvec2>{{0, 0}, {0, 1.05}}, 0.01));
  google::protobuf::RepeatedPtrField<motiongraph::v1::FloorPoint> out;
  ThinnedPathToProto(path, &out);
  ASSERT_EQ(out.size(), 12);  // 0, 0.1, ..., 1.0, and the end 1.05.
  EXPECT_NEAR(out.Get(1).z_m(), 0.1, 1e-12);
  EXPECT_NEAR(out.Get(11).z_m(), 1.05, 1e-12);
}

TEST(ServerOptionsTest, APortOutsideItsRangeIsRefusedNamingTheFlag) {
  // gRPC took port 99999 modulo 65536 and listened on 34463 without a word.
  for (const char* listen :
       {"127.0.0.1:99999", "127.0.0.1:", "localhost", "127.0.0.1:5x"}) {
    Server server;
    Server::Options o;
    o.listen = listen;
    EXPECT_STATUS(server.Start(o), absl::StatusCode::kInvalidArgument,
                  absl::StrCat("--listen '", listen, "'"));
  }
  Server server;
  Server::Options o;
  o.listen = "127.0.0.1:0";
  o.metrics_listen = "127.0.0.1:70000";
  EXPECT_STATUS(server.Start(o), absl::StatusCode::kInvalidArgument,
                "--metrics-listen '127.0.0.1:70000'");
}

}  // namespace
}  // namespace motiongraph::server
