// The hard-path suite's generators (start, geometry, turning radius,
// determinism) and the walkable version of a path (path_condition).
#include "common/synthesis/path_suite.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>
#include <set>

#include "common/synthesis/metrics.h"
#include "common/synthesis/path.h"
#include "common/synthesis/path_condition.h"
#include "common/synthesis/path_io.h"
#include "tests/util/test_util.h"

namespace motiongraph {
namespace {

using V = glm::dvec2;

TEST(PathSuiteTest, EveryPathStartsAtTheOriginHeadingPlusZ) {
  const std::vector<SuitePath> suite = HardPathSuite();
  ASSERT_GE(suite.size(), 20u);
  std::set<std::string> names;
  for (const SuitePath& sp : suite) {
    SCOPED_TRACE(sp.name);
    EXPECT_TRUE(names.insert(sp.name).second);  // unique
    EXPECT_FALSE(sp.family.empty());
    EXPECT_FALSE(sp.parameters.empty());
    EXPECT_EQ(sp.points.front(), V(0, 0));
    ASSERT_OK_AND_ASSIGN(Path p, Path::FromPolyline(sp.points, 0.01));
    EXPECT_GT(p.length_m(), 5.0);
    // The curve leaves the origin along +Z: its first chord is off by at most
    // half the angle it turns over that chord (handwriting may curl tightly
    // right away).
    const V chord = sp.points[1] - sp.points[0];
    const double allowed =
        0.5 * glm::length(chord) / std::min(sp.min_radius_m, 1e3) + 1e-6;
    EXPECT_LE(std::fabs(std::atan2(chord.x, chord.y)), allowed);
  }
  for (const char* family : {"s-curve", "loop", "corner", "zigzag", "hairpin",
                             "spiral", "handwriting", "random"}) {
    bool found = false;
    for (const SuitePath& sp : suite) found |= sp.family == family;
    EXPECT_TRUE(found) << family;
  }
}

TEST(PathSuiteTest, TurnsAreWhatTheParametersSay) {
  // Arcs of the given radius: the measured radius agrees within 3%.
  for (double r : {0.5, 1.0, 2.0}) {
    const PolylineTurns s = MeasureTurns(SCurveSuitePath(r).points);
    EXPECT_NEAR(s.min_radius_m, r, 0.03 * r) << r;
    EXPECT_EQ(s.max_corner_deg, 0.0);
    EXPECT_NEAR(MeasureTurns(LoopSuitePath(r).points).min_radius_m, r,
                0.03 * r);
    EXPECT_NEAR(MeasureTurns(HairpinSuitePath(2 * r).points).min_radius_m, r,
                0.03 * r);
  }
  // A loop turns a full circle and crosses itself: it ends 2 + 2 m ahead.
  const SuitePath loop = LoopSuitePath(1.0);
  EXPECT_NEAR(glm::distance(loop.points.back(), V(0, 4)), 0.0, 1e-9);
  // Corners: the heading changes at one vertex by the angle.
  for (double a : {45.0, 90.0, 150.0}) {
    const SuitePath c = CornerSuitePath(a);
    EXPECT_TRUE(c.walkable());
    EXPECT_NEAR(MeasureTurns(c.points).max_corner_deg, a, 1e-6);
    const V leg = c.points[2] - c.points[1];
    EXPECT_NEAR(std::atan2(leg.x, leg.y) * 180 / std::numbers::pi, a, 1e-9);
  }
  // Random curves: the tightest turn is the requested radius.
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const SuitePath sp = RandomSmoothSuitePath(seed, 0.8);
    EXPECT_NEAR(MeasureTurns(sp.points).min_radius_m, 0.8, 0.05) << seed;
  }
  // Walkable: no smooth turn under 0.5 m (corners do not count).
  EXPECT_TRUE(SCurveSuitePath(0.5).walkable());
  EXPECT_FALSE(HairpinSuitePath(0.8).walkable());
  EXPECT_TRUE(ZigzagSuitePath(90).walkable());
}

TEST(PathSuiteTest, SeededCurvesAreReproducibleAndDiffer) {
  const SuitePath a = HandwritingSuitePath(2), b = HandwritingSuitePath(2),
                  c = HandwritingSuitePath(3);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i)
    EXPECT_EQ(a.points[i], b.points[i]);
  EXPECT_GT(glm::distance(a.points.back(), c.points.back()), 0.1);
  // Handwriting with loopiness above 1 turns tighter than a walker can.
  EXPECT_FALSE(a.walkable());
  EXPECT_LT(a.min_radius_m, 0.2);
  const SuitePath r1 = RandomSmoothSuitePath(1), r1b = RandomSmoothSuitePath(1);
  EXPECT_EQ(r1.points.back(), r1b.points.back());
  EXPECT_NE(r1.points.back(), RandomSmoothSuitePath(2).points.back());
}

TEST(PathSuiteTest, NonsenseSizesGiveRejectedPaths) {
  for (const SuitePath& sp :
       {SCurveSuitePath(std::nan("")), CornerSuitePath(90, -1),
        HairpinSuitePath(1, 3, 0), RandomSmoothSuitePath(1, 1, -5)}) {
    SCOPED_TRACE(sp.name);
    for (const V& q : sp.points) {
      EXPECT_TRUE(std::isfinite(q.x) && std::isfinite(q.y));
    }
  }
  EXPECT_FALSE(Path::FromPolyline(CornerSuitePath(90, -1).points).ok());
  EXPECT_FALSE(Path::FromPolyline(RandomSmoothSuitePath(1, 1, -5).points).ok());
}

// The walkable version leaves a walkable path exactly as it is, rounds a
// corner on about the radius, removes handwriting's small loops, keeps both
// ends, and says when it cannot (a hairpin narrower than two radii).
TEST(WalkablePathTest, OnlyTooTightStretchesChange) {
  for (const SuitePath& sp : {SCurveSuitePath(0.5), LoopSuitePath(1.0),
                              RandomSmoothSuitePath(3, 0.6)}) {
    SCOPED_TRACE(sp.name);
    ASSERT_OK_AND_ASSIGN(Path p, Path::FromPolyline(sp.points, 0.01));
    WalkablePathReport rep;
    const Path w = WalkablePath(p, 0.5, &rep);
    EXPECT_EQ(rep.steps, 0);
    ASSERT_EQ(w.points().size(), p.points().size());
    for (std::size_t i = 0; i < w.points().size(); ++i)
      EXPECT_EQ(w.points()[i], p.points()[i]);
  }
  ASSERT_OK_AND_ASSIGN(Path corner,
                       Path::FromPolyline(CornerSuitePath(90).points, 0.01));
  WalkablePathReport rep;
  const Path rounded = WalkablePath(corner, 0.5, &rep);
  EXPECT_TRUE(rep.walkable);
  EXPECT_GT(rep.steps, 0);
  // A 0.5 m fillet passes 0.5 (sqrt 2 - 1) = 0.21 m from the vertex.
  EXPECT_GT(rep.max_shift_m, 0.05);
  EXPECT_LT(rep.max_shift_m, 0.25);
  EXPECT_EQ(rounded.start(), corner.start());
  EXPECT_EQ(rounded.end(), corner.end());
  EXPECT_LT(rounded.length_m(), corner.length_m());
  std::vector<V> pts(rounded.points().begin(), rounded.points().end());
  EXPECT_EQ(MeasureTurns(pts, 0.2, 20).max_corner_deg, 0.0);
  EXPECT_GT(MeasureTurns(pts, 0.2, 20).min_radius_m, 0.45);

  ASSERT_OK_AND_ASSIGN(
      Path writing, Path::FromPolyline(HandwritingSuitePath(1).points, 0.01));
  const Path smooth = WalkablePath(writing, 0.5, &rep);
  EXPECT_TRUE(rep.walkable);
  EXPECT_LT(rep.max_shift_m, 0.5);
  EXPECT_LT(smooth.length_m(), writing.length_m());
  // Every point of the walkable version stays near the drawn path.
  for (const V& q : smooth.points()) EXPECT_LT(DistanceToPath(writing, q), 0.5);

  ASSERT_OK_AND_ASSIGN(Path hairpin,
                       Path::FromPolyline(HairpinSuitePath(0.8).points, 0.01));
  WalkablePath(hairpin, 0.5, &rep);
  EXPECT_FALSE(rep.walkable);
  // 0 turns it off.
  EXPECT_EQ(WalkablePath(corner, 0.0).points().size(), corner.points().size());
}

// The distance from the farthest point of `drawn` to the polyline `walkable`.
double FarthestLeftOut(const Path& drawn, const Path& walkable) {
  double worst = 0;
  for (const V& q : drawn.points())
    worst = std::max(worst, DistanceToPath(walkable, q));
  return worst;
}

TEST(WalkablePathTest, NothingDrawnIsLeftOut) {
  // Out 5 m and back 4.5 m: the smoothing used to shrink the spike from its
  // tip until 0.5 m of path were left (a 4.5 m spike gone); a 150-degree
  // corner rounded on the whole radius left its vertex 2.86 radii away. Now
  // no drawn point ends more than 1.5 radii from the walkable version.
  ASSERT_OK_AND_ASSIGN(
      Path spike, Path::FromPolyline(
                      std::vector<glm::dvec2>{{0, 0}, {0, 5}, {0, 0.5}}, 0.01));
  WalkablePathReport rep;
  const Path kept = WalkablePath(spike, 0.5, &rep);
  EXPECT_GT(rep.steps, 0);
  EXPECT_LE(FarthestLeftOut(spike, kept), 0.75 + 0.01);
  EXPECT_GT(kept.length_m(), 7.0);
  ASSERT_OK_AND_ASSIGN(Path corner,
                       Path::FromPolyline(CornerSuitePath(150).points, 0.01));
  const Path rounded = WalkablePath(corner, 0.5, &rep);
  EXPECT_GT(rep.steps, 0);
  EXPECT_LE(FarthestLeftOut(corner, rounded), 0.75 + 0.01);
  EXPECT_GT(FarthestLeftOut(corner, rounded), 0.5);  // It is still rounded.
}

// A spike drawn out and back turns round on a keyhole: a loop of the radius
// through the tip, back onto the return leg, never more than a radius from
// the drawn line, and walkable. A 150-degree corner is rounded, not looped.
TEST(WalkablePathTest, AnOutAndBackSpikeTurnsRoundOnAKeyhole) {
  for (const double back_x : {0.0, 0.3, -0.3}) {
    SCOPED_TRACE(back_x);
    ASSERT_OK_AND_ASSIGN(
        Path spike,
        Path::FromPolyline(
            std::vector<glm::dvec2>{{0, 0}, {0, 5}, {back_x, 0.5}}, 0.01));
    WalkablePathReport rep;
    const Path kept = WalkablePath(spike, 0.5, &rep);
    EXPECT_EQ(rep.keyholes, 1);
    EXPECT_TRUE(rep.walkable);
    EXPECT_LE(FarthestLeftOut(spike, kept), 0.5 + 0.02);
    EXPECT_LT(DistanceToPath(kept, V(0, 5)), 0.05) << "it reaches the tip";
    double strays = 0;
    for (const V& q : kept.points())
      strays = std::max(strays, DistanceToPath(spike, q));
    EXPECT_LE(strays, 0.5 + 0.02);
    // Longer than the drawing by the loop, less its cut-off legs.
    EXPECT_GT(kept.length_m(), spike.length_m());
  }
  ASSERT_OK_AND_ASSIGN(Path corner,
                       Path::FromPolyline(CornerSuitePath(150).points, 0.01));
  WalkablePathReport rep;
  WalkablePath(corner, 0.5, &rep);
  EXPECT_EQ(rep.keyholes, 0);
  // A 2 m line drawn 20 times over, back and forth: every drawn point stays
  // near whatever is left of it, so the smoothing once shrank 40 m of it to
  // 2.7 m. Traced in order nothing may be left out, so it keeps its length
  // (every other reversal gets a keyhole: the ones between are too close).
  ASSERT_OK_AND_ASSIGN(
      Path shuttle,
      Path::FromPolyline(ZigzagPath(2.0, 20, std::numbers::pi / 2), 0.01));
  const Path walked = WalkablePath(shuttle, 0.5, &rep);
  std::printf("[walkable] shuttle: %.2f of %.2f m, %d keyholes\n",
              walked.length_m(), shuttle.length_m(), rep.keyholes);
  EXPECT_GT(walked.length_m(), 0.8 * shuttle.length_m());
  EXPECT_GE(rep.keyholes, 9);
}

}  // namespace
}  // namespace motiongraph
