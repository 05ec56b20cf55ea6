// HeadlessDirector: when the headless run captures, and with which exit code.
#include "client/headless.h"

#include "client/app_controller.h"
#include "client/options.h"
#include "tests/client/recording_network.h"
#include "tests/client/stream_fixtures.h"
#include "tests/util/test_util.h"

namespace motiongraph::client {
namespace {

using testing::Chunk;
using testing::Header;
using testing::RecordingNetwork;
using Call = RecordingNetwork::Call;

class HeadlessTest : public ::testing::Test {
 protected:
  // Runs frames until the director captures (or `limit` frames), as RunFrame
  // does.
  int FramesUntilCapture(HeadlessDirector& director, int limit = 1000) {
    for (int i = 0; i < limit; ++i) {
      DrainNetwork(state_, net_);
      if (director.BeforeFrame(state_, net_)) return i;
      AdvancePlayback(state_, HeadlessDirector::kFrameStepS);
      state_.now_s += HeadlessDirector::kFrameStepS;
    }
    return -1;
  }
  void Answer(absl::Status status) {
    std::vector<v1::GraphSummary> graphs(1);
    graphs[0].set_name("g");
    net_.events.push_back(ConnectResult{
        net_.LastId(Call::kConnect), status,
        status.ok() ? graphs : std::vector<v1::GraphSummary>{}, 1});
  }
  AppState state_;
  RecordingNetwork net_;
};

TEST_F(HeadlessTest, UnreachableServerIsCapturedWithItsExitCode) {
  HeadlessDirector director({.frames = 60}, 0.0);
  Connect(state_, net_);
  Answer(absl::UnavailableError("Connection refused"));
  const int frame = FramesUntilCapture(director);
  EXPECT_EQ(director.exit_code(), kExitUnreachable);
  EXPECT_GE(frame, HeadlessDirector::kErrorFrames)
      << "the banner gets frames to appear";
  EXPECT_FALSE(state_.connection.auto_reconnect) << "the error stays on screen";
  EXPECT_TRUE(director.done());
}

// --graph naming a graph the server does not serve: a usage error with a
// warning on screen, never a walk on the server's first graph.
TEST_F(HeadlessTest, AGraphTheServerDoesNotServeIsAUsageError) {
  HeadlessDirector director({.frames = 60}, 0.0);
  state_.synthesis.graph = "nope";
  ApplyAction(state_, net_, Action::kPresetCircle);
  Connect(state_, net_);
  Answer(absl::OkStatus());
  FramesUntilCapture(director);
  EXPECT_EQ(director.exit_code(), kExitUsage);
  EXPECT_EQ(net_.Count(Call::kSynthesize), 0) << "nothing was sent";
  bool warned = false;
  for (const auto& n : state_.notices)
    warned |= n.text.find("'nope' is not on this server") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST_F(HeadlessTest, GeneratesThenCapturesAfterThePlayedFrames) {
  HeadlessDirector director({.frames = 60}, 0.0);
  ApplyAction(state_, net_, Action::kPresetCircle);
  Connect(state_, net_);
  Answer(absl::OkStatus());
  EXPECT_EQ(FramesUntilCapture(director, 5), -1) << "waits for the motion";
  const std::uint64_t id = net_.LastId(Call::kSynthesize);
  ASSERT_NE(id, 0u);
  net_.events.push_back(StreamMessage{id, Header(30.0), 0.0});
  net_.events.push_back(StreamMessage{id, Chunk(0, 20), 0.0});
  // 20 frames at 30 Hz are 0.63 s; at 60 rendered frames per second playback
  // then waits.
  EXPECT_EQ(FramesUntilCapture(director, 100), -1)
      << "held frames do not count";
  net_.events.push_back(StreamMessage{id, Chunk(20, 100, true), 0.0});
  net_.events.push_back(StreamEnd{id, absl::OkStatus()});
  EXPECT_GE(FramesUntilCapture(director), 0);
  EXPECT_EQ(director.exit_code(), kExitOk);
  EXPECT_GE(state_.playback.clock.current_frame(), 25);
}

TEST_F(HeadlessTest, FailedSynthesisIsCapturedWithItsExitCode) {
  HeadlessDirector director({.frames = 30}, 0.0);
  ApplyAction(state_, net_, Action::kPresetLine);
  Connect(state_, net_);
  Answer(absl::OkStatus());
  FramesUntilCapture(director, 2);
  net_.events.push_back(StreamEnd{net_.LastId(Call::kSynthesize),
                                  absl::InvalidArgumentError("bad path")});
  EXPECT_GE(FramesUntilCapture(director), 0);
  EXPECT_EQ(director.exit_code(), kExitStreamFailed);
}

TEST_F(HeadlessTest, TimesOut) {
  HeadlessDirector director({.frames = 30, .timeout_s = 1.0}, 0.0);
  Connect(state_, net_);  // Never answered.
  EXPECT_GE(FramesUntilCapture(director), 60);
  EXPECT_EQ(director.exit_code(), kExitTimeout);
}

TEST_F(HeadlessTest, RandomWalkNeedsNoPath) {
  HeadlessDirector director({.frames = 10, .random_walk = true}, 0.0);
  Connect(state_, net_);
  Answer(absl::OkStatus());
  FramesUntilCapture(director, 2);
  EXPECT_EQ(net_.Count(Call::kRandomWalk), 1);
}

}  // namespace
}  // namespace motiongraph::client
