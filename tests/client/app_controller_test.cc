// The controller's state transitions on connection results, stream events,
// errors and disconnects, driven through a RecordingNetwork.
#include "client/app_controller.h"

#include "absl/strings/str_join.h"
#include "common/base/file_io.h"
#include "tests/client/recording_network.h"
#include "tests/client/stream_fixtures.h"
#include "tests/util/test_util.h"

namespace motiongraph::client {
namespace {

using testing::Chunk;
using testing::Header;
using testing::RecordingNetwork;
using testing::Summary;
using Call = RecordingNetwork::Call;

v1::GraphSummary Graph(const std::string& name) {
  v1::GraphSummary g;
  g.set_name(name);
  return g;
}

std::string NoticeTexts(const AppState& state) {
  std::vector<std::string> texts;
  for (const Notice& n : state.notices) texts.push_back(n.text);
  return absl::StrJoin(texts, " | ");
}

class AppControllerTest : public ::testing::Test {
 protected:
  void ConnectOk(std::vector<v1::GraphSummary> graphs = {Graph("walk-run")}) {
    Connect(state_, net_);
    net_.events.push_back(ConnectResult{net_.LastId(Call::kConnect),
                                        absl::OkStatus(), graphs, 2.0});
    DrainNetwork(state_, net_);
  }
  void Deliver(std::uint64_t stream, const v1::SynthesizeResponse& m) {
    net_.events.push_back(StreamMessage{stream, m, state_.now_s});
    DrainNetwork(state_, net_);
  }
  void End(std::uint64_t stream, absl::Status status) {
    net_.events.push_back(StreamEnd{stream, std::move(status)});
    DrainNetwork(state_, net_);
  }
  std::uint64_t GenerateCircle() {
    ApplyAction(state_, net_, Action::kPresetCircle);
    EXPECT_OK(Generate(state_, net_));
    return net_.LastId(Call::kSynthesize);
  }

  AppState state_;
  RecordingNetwork net_;
};

TEST_F(AppControllerTest, ConnectListsGraphs) {
  state_.connection.edit.address = "example:1234";
  Connect(state_, net_);
  EXPECT_EQ(state_.connection.status, ConnectionStatus::kConnecting);
  EXPECT_EQ(net_.last_settings.address, "example:1234");
  net_.events.push_back(ConnectResult{net_.LastId(Call::kConnect),
                                      absl::OkStatus(),
                                      {Graph("a"), Graph("b")},
                                      3});
  DrainNetwork(state_, net_);
  EXPECT_EQ(state_.connection.status, ConnectionStatus::kConnected);
  EXPECT_EQ(state_.connection.graphs.size(), 2u);
  EXPECT_EQ(EffectiveGraph(state_), "a");
  EXPECT_THAT(NoticeTexts(state_),
              ::testing::HasSubstr("Connected to example:1234 (2 graphs)"));
}

TEST_F(AppControllerTest, RefusedConnectionShowsTheErrorAndRetriesWithBackoff) {
  Connect(state_, net_);
  const absl::Status refused =
      absl::UnavailableError("failed to connect to all addresses");
  net_.events.push_back(
      ConnectResult{net_.LastId(Call::kConnect), refused, {}, 0});
  DrainNetwork(state_, net_);
  EXPECT_EQ(state_.connection.status, ConnectionStatus::kUnreachable);
  EXPECT_STATUS(state_.connection.last_error, absl::StatusCode::kUnavailable,
                "failed to connect");
  EXPECT_NE(GenerateBlockedReason(state_), "");
  // Nothing happens before the retry is due...
  state_.now_s += RetryDelayS(1) * 0.5;
  TickConnection(state_, net_);
  EXPECT_EQ(net_.Count(Call::kConnect), 1);
  // ... then it retries, and the next delay is longer.
  state_.now_s += RetryDelayS(1);
  TickConnection(state_, net_);
  ASSERT_EQ(net_.Count(Call::kConnect), 2);
  net_.events.push_back(
      ConnectResult{net_.LastId(Call::kConnect), refused, {}, 0});
  DrainNetwork(state_, net_);
  EXPECT_EQ(state_.connection.failures, 2);
  EXPECT_NEAR(state_.connection.next_check_s - state_.now_s, RetryDelayS(2),
              1e-9);
  EXPECT_GT(RetryDelayS(2), RetryDelayS(1));
  EXPECT_EQ(RetryDelayS(100), 8.0);
  // The server comes back.
  state_.now_s += 10.0;
  TickConnection(state_, net_);
  net_.events.push_back(ConnectResult{
      net_.LastId(Call::kConnect), absl::OkStatus(), {Graph("g")}, 1});
  DrainNetwork(state_, net_);
  EXPECT_EQ(state_.connection.status, ConnectionStatus::kConnected);
  EXPECT_EQ(state_.connection.failures, 0);
  EXPECT_TRUE(state_.connection.last_error.ok());
}

TEST_F(AppControllerTest, WrongTokenIsARejectionWithoutRetries) {
  Connect(state_, net_);
  net_.events.push_back(
      ConnectResult{net_.LastId(Call::kConnect),
                    absl::UnauthenticatedError("missing token"),
                    {},
                    0});
  DrainNetwork(state_, net_);
  EXPECT_EQ(state_.connection.status, ConnectionStatus::kRejected);
  state_.now_s += 100.0;
  TickConnection(state_, net_);
  EXPECT_EQ(net_.Count(Call::kConnect), 1);
  EXPECT_THAT(NoticeTexts(state_),
              ::testing::HasSubstr("UNAUTHENTICATED: missing token"));
}

TEST_F(AppControllerTest, AnswersToAbandonedAttemptsAreIgnored) {
  Connect(state_, net_);
  const std::uint64_t first = net_.LastId(Call::kConnect);
  Connect(state_, net_);  // The user pressed Connect again.
  net_.events.push_back(
      ConnectResult{first, absl::UnavailableError("old"), {}, 0});
  DrainNetwork(state_, net_);
  EXPECT_EQ(state_.connection.status, ConnectionStatus::kConnecting);
}

TEST_F(AppControllerTest, LivenessCheckNoticesAServerThatWentAway) {
  ConnectOk();
  state_.now_s += kLivenessPeriodS + 0.1;
  TickConnection(state_, net_);
  ASSERT_EQ(net_.Count(Call::kRefresh), 1);
  net_.events.push_back(ConnectResult{net_.LastId(Call::kRefresh),
                                      absl::UnavailableError("Socket closed"),
                                      {},
                                      0});
  DrainNetwork(state_, net_);
  EXPECT_EQ(state_.connection.status, ConnectionStatus::kUnreachable);
  EXPECT_THAT(NoticeTexts(state_), ::testing::HasSubstr("Lost connection"));
}

TEST_F(AppControllerTest, ServerStillLoadingIsReachableAndPolled) {
  Connect(state_, net_);
  ConnectResult loading{
      net_.LastId(Call::kConnect),
      absl::UnavailableError("the server is still loading its graphs"),
      {},
      1};
  loading.server_answered = true;
  net_.events.push_back(loading);
  DrainNetwork(state_, net_);
  EXPECT_EQ(state_.connection.status, ConnectionStatus::kConnected);
  EXPECT_TRUE(state_.connection.graphs.empty());
  EXPECT_EQ(state_.connection.failures, 0);
  state_.now_s += kNoGraphsPollS + 0.01;
  TickConnection(state_, net_);
  ASSERT_EQ(net_.Count(Call::kRefresh), 1);
  net_.events.push_back(ConnectResult{
      net_.LastId(Call::kRefresh), absl::OkStatus(), {Graph("walk-run")}, 1});
  DrainNetwork(state_, net_);
  EXPECT_EQ(EffectiveGraph(state_), "walk-run");
  EXPECT_TRUE(state_.connection.last_error.ok());
}

TEST_F(AppControllerTest, ServerWithoutGraphsYetIsPolledQuickly) {
  ConnectOk({});
  EXPECT_EQ(state_.connection.status, ConnectionStatus::kConnected);
  EXPECT_THAT(RandomWalkBlockedReason(state_),
              ::testing::HasSubstr("no graphs"));
  EXPECT_NEAR(state_.connection.next_check_s - state_.now_s, kNoGraphsPollS,
              1e-9);
}

TEST_F(AppControllerTest, GenerateNeedsAConnectionAndAPath) {
  EXPECT_STATUS(Generate(state_, net_), absl::StatusCode::kFailedPrecondition,
                "Not connected");
  ConnectOk();
  EXPECT_STATUS(Generate(state_, net_), absl::StatusCode::kFailedPrecondition,
                "Draw a path");
  EXPECT_EQ(net_.Count(Call::kSynthesize), 0);
}

TEST_F(AppControllerTest, GenerateSendsThePathAndParameters) {
  ConnectOk();
  state_.synthesis.horizon_s = 1.5f;
  state_.synthesis.first_horizon_s = 1.25f;
  state_.synthesis.keep_ratio = 0.25f;
  const std::uint64_t id = GenerateCircle();
  ASSERT_NE(id, 0u);
  const v1::SynthesizeRequest& r = net_.last_synthesize;
  EXPECT_EQ(r.graph(), "walk-run");
  EXPECT_EQ(r.path_size(),
            static_cast<int>(state_.path.editor.points().size()));
  EXPECT_FLOAT_EQ(r.search().horizon_s(), 1.5f);
  EXPECT_FLOAT_EQ(r.search().first_horizon_s(), 1.25f);
  EXPECT_FLOAT_EQ(r.search().keep_ratio(), 0.25f);
  EXPECT_TRUE(r.has_cleanup() && r.cleanup());
  EXPECT_EQ(r.transition_blend(), v1::TRANSITION_BLEND_LINEAR);
  EXPECT_EQ(state_.synthesis.stream.phase(), StreamPhase::kWaitingHeader);
}

TEST_F(AppControllerTest, PlaybackStartsWithTheFirstChunk) {
  ConnectOk();
  const std::uint64_t id = GenerateCircle();
  Deliver(id, Header(30.0));
  EXPECT_EQ(state_.synthesis.body.num_joints(), testing::kJoints);
  Deliver(id, Chunk(0, 30, false, 0.3));
  EXPECT_TRUE(state_.playback.clock.playing());
  EXPECT_EQ(state_.playback.clock.available_frames(), 30);
  EXPECT_FALSE(state_.playback.clock.complete());
  AdvancePlayback(state_, 0.5);
  EXPECT_NEAR(state_.playback.clock.time_s(), 0.5, 1e-9);
  Deliver(id, Chunk(30, 30, true, 1.0));
  Deliver(id, Summary(60));
  End(id, absl::OkStatus());
  EXPECT_EQ(state_.synthesis.stream.phase(), StreamPhase::kComplete);
  EXPECT_TRUE(state_.playback.clock.complete());
  EXPECT_THAT(NoticeTexts(state_),
              ::testing::HasSubstr("Motion complete: 60 frames"));
}

TEST_F(AppControllerTest, DisconnectDuringAStreamKeepsTheMotionAndReconnects) {
  ConnectOk();
  const std::uint64_t id = GenerateCircle();
  Deliver(id, Header());
  Deliver(id, Chunk(0, 20));
  End(id, absl::UnavailableError("Socket closed"));
  EXPECT_EQ(state_.synthesis.stream.phase(), StreamPhase::kIncomplete);
  EXPECT_EQ(state_.synthesis.stream.frames(), 20);
  EXPECT_TRUE(state_.playback.clock.complete()) << "no more frames are coming";
  EXPECT_EQ(state_.connection.status, ConnectionStatus::kUnreachable);
  EXPECT_THAT(NoticeTexts(state_),
              ::testing::HasSubstr("Lost the server during synthesis"));
  EXPECT_THAT(NoticeTexts(state_), ::testing::HasSubstr("kept 20 frames"));
  state_.now_s += RetryDelayS(1) + 0.01;
  TickConnection(state_, net_);
  EXPECT_EQ(net_.Count(Call::kConnect), 2);
}

TEST_F(AppControllerTest, ServerErrorsAreShownAndTheConnectionStays) {
  ConnectOk();
  const std::uint64_t busy = GenerateCircle();
  End(busy, absl::ResourceExhaustedError("64 streams already"));
  EXPECT_EQ(state_.synthesis.stream.phase(), StreamPhase::kFailed);
  EXPECT_EQ(state_.connection.status, ConnectionStatus::kConnected);
  EXPECT_THAT(NoticeTexts(state_),
              ::testing::HasSubstr("Server busy or over a limit"));
  const std::uint64_t bad = GenerateCircle();
  End(bad, absl::InvalidArgumentError("path: too long"));
  EXPECT_THAT(NoticeTexts(state_),
              ::testing::HasSubstr("INVALID_ARGUMENT: path: too long"));
  const std::uint64_t gone = GenerateCircle();
  End(gone, absl::NotFoundError("no graph 'x'"));
  EXPECT_EQ(state_.connection.next_check_s, state_.now_s)
      << "re-lists the graphs";
}

TEST_F(AppControllerTest, BadDataCancelsTheStream) {
  ConnectOk();
  const std::uint64_t id = GenerateCircle();
  Deliver(id, Chunk(0, 5));  // Before the header.
  EXPECT_EQ(net_.LastId(Call::kCancel), id);
  EXPECT_EQ(state_.synthesis.stream.phase(), StreamPhase::kFailed);
  EXPECT_THAT(NoticeTexts(state_),
              ::testing::HasSubstr("Bad data from the server"));
}

TEST_F(AppControllerTest, EventsOfAReplacedStreamAreIgnored) {
  ConnectOk();
  const std::uint64_t first = GenerateCircle();
  Deliver(first, Header());
  const std::uint64_t second = GenerateCircle();
  EXPECT_EQ(net_.LastId(Call::kCancel), first) << "the old stream is cancelled";
  Deliver(first, Chunk(0, 10));
  End(first, absl::CancelledError("cancelled"));
  EXPECT_EQ(state_.synthesis.stream.phase(), StreamPhase::kWaitingHeader);
  EXPECT_EQ(state_.synthesis.stream.frames(), 0);
  Deliver(second, Header());
  Deliver(second, Chunk(0, 3));
  EXPECT_EQ(state_.synthesis.stream.frames(), 3);
}

TEST_F(AppControllerTest, UserCancelKeepsWhatArrived) {
  ConnectOk();
  const std::uint64_t id = GenerateCircle();
  Deliver(id, Header());
  Deliver(id, Chunk(0, 12));
  ApplyAction(state_, net_, Action::kCancel);
  EXPECT_EQ(net_.LastId(Call::kCancel), id);
  End(id, absl::CancelledError("Cancelled"));
  EXPECT_EQ(state_.synthesis.stream.frames(), 12);
  EXPECT_THAT(NoticeTexts(state_),
              ::testing::HasSubstr("Cancelled; kept 12 frames"));
  EXPECT_EQ(state_.connection.status, ConnectionStatus::kConnected);
}

TEST_F(AppControllerTest, ReconnectingAbandonsTheRunningStream) {
  ConnectOk();
  const std::uint64_t id = GenerateCircle();
  Deliver(id, Header());
  Deliver(id, Chunk(0, 5));
  state_.connection.edit.address = "other:1";
  ApplyAction(state_, net_, Action::kReconnect);
  EXPECT_EQ(state_.connection.status, ConnectionStatus::kConnecting);
  EXPECT_FALSE(state_.synthesis.stream.active());
  EXPECT_EQ(state_.synthesis.stream.frames(), 5);
  Deliver(id, Chunk(5, 5));  // Late frames of the old stream.
  EXPECT_EQ(state_.synthesis.stream.frames(), 5);
}

TEST_F(AppControllerTest, RandomWalkSendsSecondsAndSeed) {
  ConnectOk();
  state_.synthesis.walk_seconds = 7.0f;
  state_.synthesis.seed = 42;
  state_.synthesis.cleanup = false;
  state_.synthesis.inertialized = true;
  ApplyAction(state_, net_, Action::kRandomWalk);
  ASSERT_EQ(net_.Count(Call::kRandomWalk), 1);
  EXPECT_TRUE(net_.last_random_walk.has_cleanup());
  EXPECT_FALSE(net_.last_random_walk.cleanup());
  EXPECT_EQ(net_.last_random_walk.transition_blend(),
            v1::TRANSITION_BLEND_INERTIALIZED);
  EXPECT_EQ(net_.last_random_walk.seed(), 42u);
  EXPECT_DOUBLE_EQ(net_.last_random_walk.seconds(), 7.0);
  EXPECT_TRUE(state_.synthesis.random_walk);
}

TEST_F(AppControllerTest, EscapeClosesOverlaysBeforeCancelling) {
  ConnectOk();
  const std::uint64_t id = GenerateCircle();
  state_.view.show_help = true;
  ApplyAction(state_, net_, Action::kCancel);
  EXPECT_FALSE(state_.view.show_help);
  EXPECT_EQ(net_.Count(Call::kCancel), 0);
  ApplyAction(state_, net_, Action::kCancel);
  EXPECT_EQ(net_.LastId(Call::kCancel), id);
}

TEST_F(AppControllerTest, ExportWritesTheReceivedMotion) {
  EXPECT_STATUS(ExportMotion(state_, "/tmp/x.bvh"),
                absl::StatusCode::kFailedPrecondition, "no motion");
  ConnectOk();
  const std::uint64_t id = GenerateCircle();
  Deliver(id, Header());
  Deliver(id, Chunk(0, 8, true));
  const std::string dir = ::motiongraph::testing::MakeTempDir("client_export");
  ASSERT_OK(ExportMotion(state_, dir + "/m.bvh"));
  ASSERT_OK_AND_ASSIGN(std::string bvh, ReadFile(dir + "/m.bvh"));
  EXPECT_THAT(bvh, ::testing::HasSubstr("Frames: 8"));
  EXPECT_STATUS(ExportMotion(state_, dir + "/m.xyz"),
                absl::StatusCode::kInvalidArgument, "");
}

TEST_F(AppControllerTest, PresetKeysReplaceThePathUndoably) {
  ApplyAction(state_, net_, Action::kPresetLine);
  EXPECT_NEAR(state_.path.editor.length_m(),
              DefaultPresetSize(PathPreset::kLine), 1e-9);
  ApplyAction(state_, net_, Action::kPresetCircle);
  ApplyAction(state_, net_, Action::kUndo);
  EXPECT_NEAR(state_.path.editor.length_m(),
              DefaultPresetSize(PathPreset::kLine), 1e-9);
  ApplyAction(state_, net_, Action::kClearPath);
  EXPECT_TRUE(state_.path.editor.points().empty());
}

TEST_F(AppControllerTest, MotionKindGoesIntoTheSearchLabels) {
  ConnectOk();
  GenerateCircle();
  EXPECT_EQ(net_.last_synthesize.search().labels_size(), 0) << "any kind";
  state_.synthesis.motion_kind = "walk";
  GenerateCircle();
  ASSERT_EQ(net_.last_synthesize.search().labels_size(), 1);
  EXPECT_EQ(net_.last_synthesize.search().labels(0), "walk");
}

// A path drawn as walk and then run asks for each where it was drawn
// (path_labels, one per segment), not for one kind throughout; a segment
// drawn with Motion's choice takes that choice.
TEST_F(AppControllerTest, APathOfSeveralKindsSendsPathLabels) {
  v1::GraphSummary walk_run = Graph("walk-run");
  walk_run.add_labels("walk");
  walk_run.add_labels("run");
  ConnectOk({walk_run});
  PathEditor& editor = state_.path.editor;
  editor.SetPoints({{0, 0}, {0, 5}, {0, 10}, {0, 15}}, "walk");
  editor.BeginStroke({0, 20}, /*append=*/true, "run");
  editor.StrokeTo({0, 20});
  ASSERT_TRUE(editor.EndStroke());
  ASSERT_OK(Generate(state_, net_));
  const v1::SynthesizeRequest& r = net_.last_synthesize;
  EXPECT_EQ(r.search().labels_size(), 0);
  ASSERT_EQ(r.path_labels_size(), r.path_size() - 1);
  EXPECT_EQ(r.path_labels(0), "walk");
  EXPECT_EQ(r.path_labels(2), "walk");
  EXPECT_EQ(r.path_labels(r.path_labels_size() - 1), "run");
  // One kind throughout keeps the walk to it, as the Motion choice does.
  editor.SetAllKinds("");
  state_.synthesis.motion_kind = "run";
  ASSERT_OK(Generate(state_, net_));
  EXPECT_EQ(net_.last_synthesize.path_labels_size(), 0);
  ASSERT_EQ(net_.last_synthesize.search().labels_size(), 1);
  EXPECT_EQ(net_.last_synthesize.search().labels(0), "run");
}

// A path file's kinds on a graph without them (they were sent, and the server
// refused the request: path_labels[0] "walk" is not a label of graph ...):
// the parts asking for a kind the graph lacks ask for none, and a notice
// says so.
TEST_F(AppControllerTest, KindsTheGraphLacksAskForNone) {
  v1::GraphSummary walks = Graph("walks");
  walks.add_labels("walk");
  ConnectOk({walks});
  PathEditor& editor = state_.path.editor;
  editor.SetPoints({{0, 0}, {0, 5}, {0, 10}}, "walk");
  editor.BeginStroke({0, 15}, /*append=*/true, "run");
  editor.StrokeTo({0, 15});
  ASSERT_TRUE(editor.EndStroke());
  ASSERT_OK(Generate(state_, net_));
  const v1::SynthesizeRequest& r = net_.last_synthesize;
  EXPECT_EQ(r.path_labels_size(), 0);
  ASSERT_EQ(r.search().labels_size(), 1) << "walk throughout";
  EXPECT_EQ(r.search().labels(0), "walk");
  EXPECT_THAT(NoticeTexts(state_),
              ::testing::HasSubstr("Graph 'walks' has no run: those parts of "
                                   "the path ask for no kind"));
}

TEST_F(AppControllerTest, SpeedKeysKeepTheDirectionAndLeaveZero) {
  PlaybackClock& clock = state_.playback.clock;
  clock.SetSpeed(-1.0);
  ApplyAction(state_, net_, Action::kSlower);
  EXPECT_DOUBLE_EQ(clock.speed(), -0.5);
  for (int i = 0; i < 5; ++i) ApplyAction(state_, net_, Action::kSlower);
  EXPECT_DOUBLE_EQ(clock.speed(), -0.125);  // Never 0, never forwards.
  clock.SetSpeed(0.0);
  ApplyAction(state_, net_, Action::kFaster);
  EXPECT_GT(clock.speed(), 0.0);
  ApplyAction(state_, net_, Action::kFaster);
  EXPECT_DOUBLE_EQ(clock.speed(), 0.25);
}

TEST_F(AppControllerTest, FollowCameraMovesTowardsTheCharacter) {
  ConnectOk();
  const std::uint64_t id = GenerateCircle();
  Deliver(id, Header());
  Deliver(id, Chunk(0, 100));
  state_.view.follow = true;
  state_.view.camera.target = glm::vec3(-10.0f, 0.8f, 0.0f);
  state_.playback.clock.Scrub(50.0 / 30.0);  // Root x = 50.
  state_.playback.clock.Pause();
  for (int i = 0; i < 120; ++i) AdvancePlayback(state_, 1.0 / 60.0);
  EXPECT_NEAR(state_.view.camera.target.x, 50.0f, 0.1f);
}

TEST_F(AppControllerTest, FollowCameraKeepsUpWithARunningCharacter) {
  ConnectOk();
  const std::uint64_t id = GenerateCircle();
  Deliver(id, Header(30.0));
  // 0.1 m per frame at 30 Hz: a 3 m/s run along x.
  Deliver(id, Chunk(0, 300, false, 0.0, 0.1f));
  state_.view.follow = true;
  state_.view.camera.target = glm::vec3(0.0f, 0.9f, 0.0f);
  state_.playback.clock.Play();
  for (int i = 0; i < 120; ++i) AdvancePlayback(state_, 1.0 / 60.0);
  const double root_x = 0.1 * 30.0 * state_.playback.clock.time_s();
  ASSERT_GT(root_x, 5.0);
  // A plain exponential follow at rate 6/s would trail by 3 / 6 = 0.5 m.
  EXPECT_NEAR(state_.view.camera.target.x, root_x, 0.05);
}

}  // namespace
}  // namespace motiongraph::client
