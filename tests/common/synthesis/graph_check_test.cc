// The build-time following check on real graphs: a graph of walks that turn
// both ways passes; one take, or walks that turn one way only, are reported
// with the side that fails and what to do.
#include "common/synthesis/graph_check.h"

#include <string>
#include <utility>

#include "absl/strings/str_join.h"
#include "common/graph/graph_build.h"
#include "common/graph/graph_sources.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/util/mocap_fixtures.h"
#include "tests/util/test_util.h"

namespace motiongraph {
namespace {

using ::testing::HasSubstr;

// Subject 16's clips matching `glob` at 30 Hz, built with the automatic
// threshold and `bridges` per pair of kinds, ready for synthesis.
PreparedGraph Graph(const std::string& glob, bool mirror,
                    int bridges = GraphBuildOptions{}.bridges_per_kind_pair) {
  GraphSourceOptions o;
  o.data_dir = testing::DataPath("16");
  o.clip_glob = glob;
  o.fps = 30;
  o.mirror = mirror;
  auto src = LoadGraphSources(o);
  EXPECT_TRUE(src.ok()) << src.status();
  GraphBuildOptions build;
  build.accept = AcceptRule::kAuto;
  build.bridges_per_kind_pair = bridges;
  auto built = BuildMotionGraph(*src->db, src->clip_labels, build);
  EXPECT_TRUE(built.ok()) << built.status();
  return PrepareGraph(std::move(built->graph));
}

// The default search without its CPU guard (the expansion guard stays): the
// check's result then does not depend on how busy the machine is.
GraphCheck Check(const PreparedGraph& g) {
  SearchOptions search;
  search.max_cpu_s_per_horizon = 1000;
  return CheckGraphFollowing(g, search);
}

TEST(GraphCheckTest, WalksMirroredFollowEveryPath) {
  const GraphCheck check = Check(Graph("16_1[1-9]", true));
  std::printf("[check] %s\n", DescribeGraphCheck(check).c_str());
  ASSERT_EQ(check.rows.size(), 3u);
  for (const GraphCheckRow& r : check.rows) {
    EXPECT_TRUE(r.ok) << r.path;
    EXPECT_LT(r.rms_m, kGraphCheckRmsM) << r.path;
  }
  EXPECT_TRUE(check.warnings.empty()) << absl::StrJoin(check.warnings, "\n");
}

// Four walks with 90-degree left turns: as recorded they cannot follow the
// right-hand circle (nor, at 1.5 m, the left one well), and the advice
// includes mirroring; mirrored they follow both.
TEST(GraphCheckTest, LeftTurnsOnlyAreToldToMirrorAndFollowMirrored) {
  constexpr const char* kLeftTurns = "16_17,16_18,16_27,16_28";
  const GraphCheck as_recorded = Check(Graph(kLeftTurns, false));
  std::printf("[check] %s\n", DescribeGraphCheck(as_recorded).c_str());
  EXPECT_FALSE(as_recorded.rows[2].ok);
  ASSERT_FALSE(as_recorded.warnings.empty());
  EXPECT_THAT(as_recorded.warnings.back(), HasSubstr("circle"));
  EXPECT_THAT(as_recorded.warnings.back(), HasSubstr("mirrored"));
  const GraphCheck mirrored = Check(Graph(kLeftTurns, true));
  std::printf("[check] %s\n", DescribeGraphCheck(mirrored).c_str());
  for (const GraphCheckRow& r : mirrored.rows) EXPECT_TRUE(r.ok) << r.path;
  EXPECT_TRUE(mirrored.warnings.empty())
      << absl::StrJoin(mirrored.warnings, "\n");
}

// Walks and runs that never blend under the threshold (as in the server's
// `walk-run`): without bridges each is followed, and the check says a path
// cannot ask for one after the other; with the default bridges it can.
TEST(GraphCheckTest, KindsThatNeverMeetAreNamedUnlessBridged) {
  constexpr const char* kWalksAndRuns = "16_1[5-9],16_3[5-9]";
  const GraphCheck check = Check(Graph(kWalksAndRuns, true, /*bridges=*/0));
  std::printf("[check] %s\n", DescribeGraphCheck(check).c_str());
  for (const GraphCheckRow& r : check.rows) EXPECT_TRUE(r.ok) << r.path;
  ASSERT_EQ(check.warnings.size(), 1u) << absl::StrJoin(check.warnings, "\n");
  EXPECT_THAT(check.warnings[0],
              HasSubstr("no walk on this graph leads from walk to run, nor "
                        "from run to walk"));
  EXPECT_THAT(check.warnings[0], HasSubstr("loosen --threshold"));
  EXPECT_THAT(check.warnings[0], HasSubstr("--bridge-max-rms"));
  // With the default bridges: their closest pairs above the threshold lie
  // beyond the bridges' 0.2 m cap: still no bridge, still the warning.
  const GraphCheck rough = Check(Graph(kWalksAndRuns, true));
  ASSERT_EQ(rough.warnings.size(), 1u);
  // The server's `walk-run` clips have bridges that blend smoothly.
  const GraphCheck bridged = Check(Graph(testing::kWalkRunClips, true));
  for (const GraphCheckRow& r : bridged.rows) EXPECT_TRUE(r.ok) << r.path;
  EXPECT_TRUE(bridged.warnings.empty())
      << absl::StrJoin(bridged.warnings, "\n");
}

// One straight walking take cannot turn at all: both circles fail and say so.
TEST(GraphCheckTest, OneTakeCannotTurnEitherWay) {
  const GraphCheck check = Check(Graph("16_15", false));
  std::printf("[check] %s\n", DescribeGraphCheck(check).c_str());
  ASSERT_EQ(check.rows.size(), 3u);
  EXPECT_FALSE(check.rows[1].ok);
  EXPECT_FALSE(check.rows[2].ok);
  ASSERT_FALSE(check.warnings.empty());
  EXPECT_THAT(check.warnings.back(), HasSubstr("either way"));
}

}  // namespace
}  // namespace motiongraph
