// Automatic labels by root speed on real data: they match CMU's own
// descriptions of subject 16, and per-label pruning then keeps walks and runs.
#include "common/graph/auto_labels.h"

#include <map>

#include "common/graph/graph_build.h"
#include "tests/util/mocap_fixtures.h"

namespace motiongraph {
namespace {

// The automatic threshold (the CLI's default).
GraphBuildOptions AutoThreshold() {
  GraphBuildOptions o;
  o.accept = AcceptRule::kAuto;
  return o;
}

// CMU's descriptions of subject 16's trials (shared/mocap/README.md).
std::string CmuKind(int trial) {
  if (trial <= 7 || trial == 9 || trial == 10) return "jump";
  if ((trial >= 11 && trial <= 34) || trial == 47 || trial == 58) return "walk";
  return "run";  // 08, 35-46, 48-57: runs, jogs, runs to a stop.
}

TEST(AutoLabelsTest, SubjectSixteenIsLabelledAsCmuDescribesIt) {
  ASSERT_OK_AND_ASSIGN(GraphSources src, testing::Subject16("", 30.0));
  ASSERT_EQ(src.db->num_clips(), 58);
  ASSERT_EQ(src.clip_labels.size(), 58u);
  for (int c = 0; c < src.db->num_clips(); ++c) {
    const std::string& name = src.db->clip(c).name;
    EXPECT_EQ(src.clip_labels[c], CmuKind(std::stoi(name.substr(3)))) << name;
  }
  bool reported = false;
  for (const std::string& line : src.report)
    reported |= line ==
                "labels: automatic by root speed (clips: jump 9, run 23, "
                "walk 26)";
  EXPECT_TRUE(reported);
}

TEST(AutoLabelsTest, SummariesMeasureSpeedAndTurning) {
  ASSERT_OK_AND_ASSIGN(GraphSources src,
                       testing::Subject16("16_15,16_17,16_45", 120.0));
  const std::vector<ClipMotionSummary> s = SummarizeClips(*src.db, 0.94);
  // A straight walk, a walk with a 90-degree turn, a fast run.
  EXPECT_NEAR(s[0].median_speed_mps, 1.1, 0.2);
  EXPECT_LT(s[0].turn_deg_per_s, 15);
  EXPECT_GT(s[1].turn_deg_per_s, 25);
  EXPECT_GT(s[2].median_speed_mps, 3.5);
  EXPECT_EQ(s[2].label, "run");
  // Froude scaling: the same run on a figure with legs four times as long
  // (2 m/s-ish is a walk for a giant) is no longer a run.
  EXPECT_NE(SummarizeClipMotion(src.db->clip(2), 4 * 0.94).label, "run");
}

TEST(AutoLabelsTest, DefaultPruningKeepsWalksAndRunsBoth) {
  ASSERT_OK_AND_ASSIGN(
      GraphSources src,
      testing::Subject16(
          "16_1[5-6],16_2[1-2],16_3[1-2],16_3[5-6],16_4[5-6],16_5[5-6]", 30.0));
  ASSERT_OK_AND_ASSIGN(BuiltGraph b, BuildMotionGraph(*src.db, src.clip_labels,
                                                      AutoThreshold()));
  std::map<std::string, int> frames;
  for (const GraphEdge& e : b.graph.edges()) {
    if (e.kind == EdgeKind::kSegment)
      frames[b.graph.labels()[b.graph.clips()[e.clip].label]] += e.num_frames;
  }
  EXPECT_GT(frames["walk"], 200);
  EXPECT_GT(frames["run"], 50);
  for (std::size_t n = 0; n < b.graph.nodes().size(); ++n)
    EXPECT_FALSE(b.graph.out_edges(n).empty()) << n;
}

TEST(AutoLabelsTest, SubjectFourteenSitsAndClimbsSlowly) {
  GraphSourceOptions o;
  o.data_dir = testing::DataPath("14");
  o.fps = 30;
  ASSERT_OK_AND_ASSIGN(GraphSources src, LoadGraphSources(o));
  for (const std::string& l : src.clip_labels) EXPECT_EQ(l, "idle");
  // A labels file wins over automatic labels; --labels none means none.
  o.labels_text = "14_2* stairs\n* sit\n";
  ASSERT_OK_AND_ASSIGN(GraphSources file, LoadGraphSources(o));
  EXPECT_EQ(file.clip_labels[0], "stairs");
  o.labels_text.clear();
  o.auto_labels = false;
  ASSERT_OK_AND_ASSIGN(GraphSources none, LoadGraphSources(o));
  EXPECT_TRUE(none.clip_labels.empty());
}

}  // namespace
}  // namespace motiongraph
