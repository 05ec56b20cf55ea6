// Graph construction on real data: structure invariants, pruning, thresholds,
// determinism.
#include "common/graph/graph_build.h"

#include <atomic>
#include <limits>
#include <map>

#include "common/graph/graph_file.h"
#include "common/graph/kernel_dispatch.h"
#include "common/graph/scc.h"
#include "tests/util/mocap_fixtures.h"

namespace motiongraph {
namespace {

class GraphBuildTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto src = testing::Subject16(testing::kWalkClips, 30.0);
    if (src.ok()) sources_ = new GraphSources(*std::move(src));
  }
  static void TearDownTestSuite() { delete sources_; }
  void SetUp() override {
    ASSERT_NE(sources_, nullptr) << "cannot load subject 16 walks";
  }
  static GraphSources* sources_;
};
GraphSources* GraphBuildTest::sources_ = nullptr;

TEST_F(GraphBuildTest, StructureIsKovarsAndFullyStronglyConnected) {
  ASSERT_OK_AND_ASSIGN(
      BuiltGraph b, BuildMotionGraph(*sources_->db, {}, GraphBuildOptions{}));
  const MotionGraph& g = b.graph;
  const GraphBuildReport& r = b.report;
  EXPECT_EQ(r.window_frames, 10);
  EXPECT_GT(r.local_minima, r.accepted);
  EXPECT_EQ(r.transitions, 2 * r.accepted);
  EXPECT_LT(r.nodes_after, r.nodes_before);
  EXPECT_EQ(static_cast<int>(g.nodes().size()), r.nodes_after);
  // Every edge ends where the next can start: segments end at the next node of
  // their clip, transitions arrive k frames past their destination window
  // start.
  for (const GraphEdge& e : g.edges()) {
    const GraphNode& to = g.nodes()[e.to];
    if (e.kind == EdgeKind::kSegment) {
      EXPECT_EQ(to.clip, e.clip);
      EXPECT_EQ(to.frame, e.pool_begin + e.num_frames);
    } else {
      const GraphTransition& t = g.transitions()[e.transition];
      EXPECT_EQ(to.frame, t.to_frame + g.window_frames());
      EXPECT_EQ(g.nodes()[e.from].frame, t.from_frame);
      EXPECT_LE(t.rms_m, GraphBuildOptions{}.max_rms_m + 1e-9);
    }
  }
  // After pruning: one strongly connected component, every node has a way out.
  std::vector<std::pair<int, int>> pairs;
  for (const GraphEdge& e : g.edges()) pairs.emplace_back(e.from, e.to);
  SccResult scc =
      StronglyConnectedComponents(static_cast<int>(g.nodes().size()), pairs);
  EXPECT_EQ(scc.num_components, 1);
  for (std::size_t n = 0; n < g.nodes().size(); ++n)
    EXPECT_FALSE(g.out_edges(n).empty());
  EXPECT_GT(r.frames_kept_fraction, 0.5);
}

TEST_F(GraphBuildTest, ThresholdRulesAcceptWhatTheySay) {
  GraphBuildOptions o;
  o.min_transition_spacing_s =
      0;  // Exact counts: no suppression of nearby minima.
  o.accept = AcceptRule::kBestFraction;
  o.keep_fraction = 0.2;
  ASSERT_OK_AND_ASSIGN(BuiltGraph best, BuildMotionGraph(*sources_->db, {}, o));
  EXPECT_EQ(best.report.accepted,
            static_cast<int>(std::ceil(0.2 * best.report.local_minima)));
  o.accept = AcceptRule::kMaxRms;
  o.max_rms_m = 0.03;
  ASSERT_OK_AND_ASSIGN(BuiltGraph tight,
                       BuildMotionGraph(*sources_->db, {}, o));
  o.max_rms_m = 0.06;
  ASSERT_OK_AND_ASSIGN(BuiltGraph loose,
                       BuildMotionGraph(*sources_->db, {}, o));
  EXPECT_LT(tight.report.accepted, loose.report.accepted);
  for (const GraphTransition& t : tight.graph.transitions())
    EXPECT_LE(t.rms_m, 0.03 + 1e-9);
  o.max_rms_m = 1e-6;
  EXPECT_STATUS(BuildMotionGraph(*sources_->db, {}, o),
                absl::StatusCode::kFailedPrecondition,
                "no transition accepted");
}

TEST_F(GraphBuildTest, StopFlagCancelsTheBuild) {
  std::atomic<bool> stop{true};
  GraphBuildOptions o;
  o.stop = &stop;
  EXPECT_STATUS(BuildMotionGraph(*sources_->db, {}, o),
                absl::StatusCode::kCancelled, "stopped");
  stop = false;
  EXPECT_OK(BuildMotionGraph(*sources_->db, {}, o).status());
}

TEST_F(GraphBuildTest, TransitionSpacingKeepsTheBestOfNearbyMinima) {
  GraphBuildOptions dense;
  dense.min_transition_spacing_s = 0;
  ASSERT_OK_AND_ASSIGN(BuiltGraph all,
                       BuildMotionGraph(*sources_->db, {}, dense));
  GraphBuildOptions sparse;
  sparse.min_transition_spacing_s = 0.3;  // 9 frames at 30 Hz
  ASSERT_OK_AND_ASSIGN(BuiltGraph kept,
                       BuildMotionGraph(*sources_->db, {}, sparse));
  EXPECT_LT(kept.report.accepted, all.report.accepted);
  EXPECT_GT(kept.report.accepted, 0);
  // No two kept transitions leave the same clip for the same clip within 9
  // frames of each other at both ends.
  const auto& t = kept.graph.transitions();
  const ClipDatabase& db = *sources_->db;
  for (std::size_t i = 0; i < t.size(); ++i) {
    for (std::size_t j = i + 1; j < t.size(); ++j) {
      if (db.ClipOf(t[i].from_frame) != db.ClipOf(t[j].from_frame) ||
          db.ClipOf(t[i].to_frame) != db.ClipOf(t[j].to_frame)) {
        continue;
      }
      EXPECT_FALSE(std::abs(t[i].from_frame - t[j].from_frame) < 9 &&
                   std::abs(t[i].to_frame - t[j].to_frame) < 9)
          << t[i].from_frame << "->" << t[i].to_frame << " vs "
          << t[j].from_frame << "->" << t[j].to_frame;
    }
  }
}

TEST_F(GraphBuildTest, BuildingTwiceGivesByteIdenticalFiles) {
  GraphBuildOptions o;
  o.threads = 2;
  ASSERT_OK_AND_ASSIGN(BuiltGraph a,
                       BuildMotionGraph(*sources_->db, {}, o, "info"));
  o.threads = 1;
  ASSERT_OK_AND_ASSIGN(BuiltGraph b,
                       BuildMotionGraph(*sources_->db, {}, o, "info"));
  EXPECT_EQ(SerializeGraph(a.graph), SerializeGraph(b.graph));
}

TEST_F(GraphBuildTest, ReportTimesEveryStageUnderItsName) {
  ASSERT_OK_AND_ASSIGN(
      BuiltGraph b, BuildMotionGraph(*sources_->db, {}, GraphBuildOptions{}));
  std::vector<std::string> names;
  double sum = 0;
  for (const StageTime& t : b.report.stages) {
    names.push_back(t.name);
    EXPECT_GE(t.seconds, 0) << t.name;
    sum += t.seconds;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"clouds", "distance map", "accept",
                                             "align", "nodes", "edges", "prune",
                                             "bridge", "blend", "assemble"}));
  EXPECT_LE(sum, b.report.total_s + 1e-9);
  EXPECT_GT(b.report.StageSeconds("distance map"), 0);
  EXPECT_EQ(b.report.StageSeconds("no such stage"), 0);
  EXPECT_EQ(b.report.kernel_target, SupportedKernelTargets().front());
}

// Native, portable and every forced instruction set build the same file.
TEST_F(GraphBuildTest, EveryKernelBuildsByteIdenticalFiles) {
  GraphBuildOptions o;
  o.kernel_target = "scalar";
  ASSERT_OK_AND_ASSIGN(BuiltGraph want,
                       BuildMotionGraph(*sources_->db, {}, o, "info"));
  const std::string bytes = SerializeGraph(want.graph);
  for (const std::string& kernel : SupportedKernelTargets()) {
    o.kernel_target = kernel;
    ASSERT_OK_AND_ASSIGN(BuiltGraph got,
                         BuildMotionGraph(*sources_->db, {}, o, "info"));
    EXPECT_EQ(got.report.kernel_target, kernel);
    EXPECT_TRUE(SerializeGraph(got.graph) == bytes) << kernel;
  }
}

TEST_F(GraphBuildTest, LabelsTravelWithClips) {
  std::vector<std::string> labels(sources_->db->num_clips(), "walk");
  labels[0] = "veer";
  ASSERT_OK_AND_ASSIGN(BuiltGraph b, BuildMotionGraph(*sources_->db, labels,
                                                      GraphBuildOptions{}));
  ASSERT_EQ(b.graph.labels().size(), 3u);  // "", "veer", "walk"
  EXPECT_EQ(b.graph.labels()[b.graph.clips()[0].label], "veer");
  EXPECT_EQ(b.graph.labels()[b.graph.clips()[1].label], "walk");
}

TEST_F(GraphBuildTest, BadOptions) {
  GraphBuildOptions o;
  o.window_s = 0.01;  // Under two frames at 30 Hz.
  EXPECT_STATUS(BuildMotionGraph(*sources_->db, {}, o),
                absl::StatusCode::kInvalidArgument, "need at least 2");
  o = {};
  o.max_rms_m = -1;
  EXPECT_STATUS(BuildMotionGraph(*sources_->db, {}, o),
                absl::StatusCode::kInvalidArgument, "positive");
  o = {};
  o.joint_weights = {1, 2};
  EXPECT_STATUS(BuildMotionGraph(*sources_->db, {}, o),
                absl::StatusCode::kInvalidArgument, "joint weights");
  o = {};
  o.bridges_per_kind_pair = -1;
  EXPECT_STATUS(BuildMotionGraph(*sources_->db, {}, o),
                absl::StatusCode::kInvalidArgument, "--bridges");
  o = {};
  o.bridge_max_rms_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_STATUS(BuildMotionGraph(*sources_->db, {}, o),
                absl::StatusCode::kInvalidArgument, "--bridge-max-rms");
}

TEST(GraphBuildLabelsTest, PerLabelPruningKeepsEveryKindWithoutDeadEnds) {
  // Walks and runs rarely blend into each other: a single largest component
  // would drop one kind entirely; per-label pruning keeps both.
  ASSERT_OK_AND_ASSIGN(
      GraphSources src,
      testing::Subject16(
          "16_1[5-6],16_2[1-2],16_3[1-2],16_3[5-6],16_4[5-6],16_5[5-6]", 30.0));
  std::vector<std::string> labels;
  for (const Clip& c : src.db->clips()) {
    const int trial = std::stoi(c.name.substr(3));
    labels.push_back(trial >= 35 ? "run" : "walk");
  }
  ASSERT_OK_AND_ASSIGN(BuiltGraph b,
                       BuildMotionGraph(*src.db, labels, GraphBuildOptions{}));
  const MotionGraph& g = b.graph;
  std::map<std::string, int> frames_by_label;
  for (const GraphEdge& e : g.edges()) {
    if (e.kind == EdgeKind::kSegment)
      frames_by_label[g.labels()[g.clips()[e.clip].label]] += e.num_frames;
  }
  EXPECT_GT(frames_by_label["walk"], 100);
  EXPECT_GT(frames_by_label["run"], 20);
  // One largest component for everything keeps fewer run frames, if any.
  ASSERT_OK_AND_ASSIGN(BuiltGraph single,
                       BuildMotionGraph(*src.db, {}, GraphBuildOptions{}));
  int run_frames_single = 0;
  for (const GraphEdge& e : single.graph.edges()) {
    const int trial = std::stoi(single.graph.clips()[e.clip].name.substr(3));
    if (e.kind == EdgeKind::kSegment && trial >= 35)
      run_frames_single += e.num_frames;
  }
  EXPECT_LT(run_frames_single, frames_by_label["run"]);
  for (std::size_t n = 0; n < g.nodes().size(); ++n)
    EXPECT_FALSE(g.out_edges(n).empty()) << n;
}

TEST(JointWeightsTest, ParsesNamesAndDefault) {
  ASSERT_OK_AND_ASSIGN(GraphSources s, testing::Subject16("16_15", 30.0));
  const Skeleton& sk = s.db->skeleton();
  ASSERT_OK_AND_ASSIGN(std::vector<double> w,
                       ParseJointWeights("*=0.5,head=2", sk));
  EXPECT_EQ(w[sk.FindJoint("head")], 2.0);
  EXPECT_EQ(w[sk.FindJoint("lfemur")], 0.5);
  EXPECT_STATUS(ParseJointWeights("nose=1", sk), absl::StatusCode::kNotFound,
                "nose");
  EXPECT_STATUS(ParseJointWeights("head=-1", sk),
                absl::StatusCode::kInvalidArgument, "head=-1");
}

}  // namespace
}  // namespace motiongraph
