// Path following on the graph a new user gets: all 58 clips of subject 16,
// the default build, no labels file (issue 12's first case, at 30 Hz, where
// it reproduces). One graph is built for the whole suite.
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/graph/graph_build.h"
#include "common/graph/graph_sources.h"
#include "common/synthesis/metrics.h"
#include "common/synthesis/path_io.h"
#include "common/synthesis/path_search.h"
#include "common/synthesis/path_suite.h"
#include "tests/util/mocap_fixtures.h"

namespace motiongraph {
namespace {

class UnlabelledGraphTest : public ::testing::Test {
 protected:
  struct Shared {
    MotionGraph graph;
    EdgeTracks tracks;
  };
  static void SetUpTestSuite() {
    auto src = testing::Subject16("16_*", 30.0);
    ASSERT_TRUE(src.ok()) << src.status();
    ASSERT_EQ(src->db->clips().size(), 58u);
    auto built = BuildMotionGraph(*src->db, {}, GraphBuildOptions{});
    ASSERT_TRUE(built.ok()) << built.status();
    shared_ = new Shared{std::move(built->graph), {}};
    shared_->tracks = EdgeTracks::Build(shared_->graph);
  }
  static void TearDownTestSuite() {
    delete shared_;
    shared_ = nullptr;
  }
  void SetUp() override { ASSERT_NE(shared_, nullptr); }

  struct Followed {
    SearchResult result;
    double rms_m = 0, max_m = 0, max_cross_track_m = 0, seconds = 0;
  };
  static Followed Follow(const std::vector<glm::dvec2>& points,
                         const SearchOptions& o) {
    Followed f;
    auto path = Path::FromPolyline(points, 0.01);
    EXPECT_TRUE(path.ok());
    auto r = SearchPath(shared_->graph, shared_->tracks, *path, o);
    EXPECT_TRUE(r.ok()) << r.status();
    f.result = *std::move(r);
    const std::vector<double> dev =
        WalkDeviations(shared_->graph, shared_->tracks, *path, f.result.walk);
    double sum = 0;
    for (double d : dev) {
      sum += d;
      f.max_m = std::max(f.max_m, std::sqrt(d));
    }
    f.rms_m = std::sqrt(sum / std::max<std::size_t>(1, dev.size()));
    const Clip motion = WalkToClip(shared_->graph, f.result.walk);
    for (const glm::vec3& root : motion.root_positions) {
      f.max_cross_track_m =
          std::max(f.max_cross_track_m,
                   DistanceToPath(*path, glm::dvec2(root.x, root.z)));
    }
    f.seconds = f.result.num_frames / shared_->graph.frame_rate_hz();
    std::printf(
        "[following] %.1f s, RMS %.3f m, max %.3f m, cross-track max %.3f m, "
        "%s, %d re-anchors\n",
        f.seconds, f.rms_m, f.max_m, f.max_cross_track_m,
        f.result.halted ? "halted"
                        : (f.result.diverged ? "diverged" : "did not halt"),
        f.result.reanchors);
    return f;
  }

  static Shared* shared_;
};

UnlabelledGraphTest::Shared* UnlabelledGraphTest::shared_ = nullptr;

// Paths of the issue and of the hard-path suite that the unlabelled graph
// failed: the 1.41 m circle walked off in a near-straight line (12.9 m RMS at
// 30 Hz, 56 s of motion, 22 m from the end), and so did most of the suite.
std::vector<std::pair<std::string, std::vector<glm::dvec2>>> FailedPaths() {
  return {{"circle 1.41 m", CirclePath(1.41)},
          {"corner 90", CornerSuitePath(90).points},
          {"hairpin 1.5 m", HairpinSuitePath(1.5).points},
          {"s-curve 1 m", SCurveSuitePath(1.0).points}};
}

// With the locomotion core (the default) the unlabelled graph follows them
// like the labelled one.
TEST_F(UnlabelledGraphTest, FollowsWithoutALabelsFile) {
  for (const auto& [name, points] : FailedPaths()) {
    SCOPED_TRACE(name);
    const Followed f = Follow(points, SearchOptions{});
    EXPECT_TRUE(f.result.halted);
    EXPECT_FALSE(f.result.diverged);
    EXPECT_EQ(f.result.reanchors, 0);
    EXPECT_LT(f.rms_m, 0.20);
    EXPECT_LT(f.max_m, 0.5);
  }
}

// Without the core the search walks into stops and forward jumps again (the
// original failure). Without divergence handling too, walks stroll away until
// the motion cap; with it (the default) the search notices, re-anchors, and a
// walk that still cannot follow ends and says so instead of walking off.
TEST_F(UnlabelledGraphTest, AWalkThatCannotFollowSaysSoAndStops) {
  SearchOptions no_core;
  no_core.min_locomotion_speed_m_s = 0;
  SearchOptions neither = no_core;
  neither.divergence_m = 0;
  int strolled = 0;
  for (const auto& [name, points] : FailedPaths()) {
    SCOPED_TRACE(name);
    const Followed stroll = Follow(points, neither);
    if (stroll.result.motion_cap && stroll.max_cross_track_m > 5.0) ++strolled;
    const Followed caught = Follow(points, no_core);
    EXPECT_FALSE(caught.result.motion_cap);
    EXPECT_TRUE(caught.result.halted || caught.result.diverged);
    EXPECT_LT(caught.max_cross_track_m, 5.0);
    if (caught.result.diverged) {
      EXPECT_GE(caught.result.reanchors, 1);
    }
  }
  EXPECT_GE(strolled, 2);
}

// The graph `motiongraph build --data .../16` makes with its defaults: 30 Hz,
// mirrored clips, automatic labels and threshold, takes split at jumps.
class DefaultBuildGraphTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    GraphSourceOptions o;
    o.data_dir = testing::DataPath("16");
    o.fps = 30;
    o.mirror = true;
    auto src = LoadGraphSources(o);
    ASSERT_TRUE(src.ok()) << src.status();
    GraphBuildOptions build;
    build.accept = AcceptRule::kAuto;
    auto built = BuildMotionGraph(*src->db, src->clip_labels, build);
    ASSERT_TRUE(built.ok()) << built.status();
    graph_ = new MotionGraph(std::move(built->graph));
    tracks_ = new EdgeTracks(EdgeTracks::Build(*graph_));
  }
  static void TearDownTestSuite() {
    delete tracks_;
    delete graph_;
  }
  void SetUp() override { ASSERT_NE(graph_, nullptr); }

  static double Rms(const std::vector<glm::dvec2>& points,
                    const SearchOptions& o, SearchResult* out) {
    auto path = Path::FromPolyline(points, 0.01);
    EXPECT_TRUE(path.ok());
    auto r = SearchPath(*graph_, *tracks_, *path, o);
    EXPECT_TRUE(r.ok()) << r.status();
    if (!r.ok()) return 1e9;
    const std::vector<double> dev =
        WalkDeviations(*graph_, *tracks_, *path, r->walk);
    double sum = 0;
    for (double d : dev) sum += d;
    *out = *std::move(r);
    return std::sqrt(sum / std::max<std::size_t>(1, dev.size()));
  }

  static MotionGraph* graph_;
  static EdgeTracks* tracks_;
};
MotionGraph* DefaultBuildGraphTest::graph_ = nullptr;
EdgeTracks* DefaultBuildGraphTest::tracks_ = nullptr;

// A search whose guard cuts its horizons short keeps following: each step
// deepens from half a second and, when cut, commits the deepest horizon it
// finished. The expansion guard (deterministic, unlike the CPU one) stands
// for a slow CPU: with a 3 s horizon and 100,000 expansions per step, the
// single-depth search walked 41 cm (circle) and 51 cm (figure-eight) RMS off;
// deepening kept them at 1.5 and 2.0 cm, as uncut (1.5 and 1.5 cm with the
// tighter lower bound and the first step's two levels).
TEST_F(DefaultBuildGraphTest, ASearchCutShortByItsGuardStillFollows) {
  SearchOptions o;
  o.horizon_s = 3;
  o.first_horizon_s = 3;  // every step at 3 s, the first too
  o.max_expansions_per_horizon = 100000;
  o.max_cpu_s_per_horizon = 1000;
  for (const auto& [name, points] :
       {std::pair{"circle 1.41 m", CirclePath(1.41)},
        std::pair{"figure-eight 1.5 m", FigureEightPath(1.5)}}) {
    SCOPED_TRACE(name);
    SearchResult r;
    const double rms = Rms(points, o, &r);
    std::printf("[guard] %s: RMS %.3f m, %d horizons, guard %s\n", name, rms,
                r.horizons, r.expansion_guard ? "fired" : "never fired");
    EXPECT_TRUE(r.expansion_guard);
    EXPECT_TRUE(r.halted);
    EXPECT_LT(rms, 0.05);
  }
}

// The default search (its CPU guard lifted) on the default build meets issue
// 12's bar on the issue's three paths: at most 2.5 cm RMS.
TEST_F(DefaultBuildGraphTest, FollowsTheIssuePathsWithinTwoAndAHalfCm) {
  for (const auto& [name, points] :
       {std::pair{"circle 1.41 m", CirclePath(1.41)},
        std::pair{"line 14.1 m", LinePath(14.1)},
        std::pair{"figure-eight 1.5 m", FigureEightPath(1.5)}}) {
    SCOPED_TRACE(name);
    SearchResult r;
    // Without the CPU guard (the expansion guard stays), so a busy machine
    // does not change the walk.
    SearchOptions o;
    o.max_cpu_s_per_horizon = 1000;
    const double rms = Rms(points, o, &r);
    std::printf("[defaults] %s: RMS %.3f m\n", name, rms);
    EXPECT_TRUE(r.halted);
    EXPECT_LT(rms, 0.025);
  }
}

// A short path is walked, not sprinted. Kovar's error sums over frames, so
// among walks that finish within the first horizon the quickest cost least:
// this graph (any clip may start the walk) ran 2 m in 0.5 s (4 m/s) and 3 m
// in 0.73 s. The first horizon charges a walk that halts its mean per frame;
// these lines now take 1.6 and 2.7 s.
TEST_F(DefaultBuildGraphTest, AShortLineIsWalkedNotSprinted) {
  for (const double length_m : {2.0, 3.0}) {
    SCOPED_TRACE(length_m);
    SearchOptions o;
    o.max_cpu_s_per_horizon = 1000;
    SearchResult r;
    const double rms = Rms(LinePath(length_m), o, &r);
    const double seconds = r.num_frames / graph_->frame_rate_hz();
    std::printf("[short line] %.1f m: %.2f s (%.2f m/s), RMS %.3f m\n",
                length_m, seconds, length_m / seconds, rms);
    EXPECT_TRUE(r.halted);
    EXPECT_LT(rms, 0.025);
    // Subject 16 walks at 1.0-1.6 m/s and runs at 3-4 m/s.
    EXPECT_LT(length_m / seconds, 2.0);
  }
}

}  // namespace
}  // namespace motiongraph
