// Tests of arc-length resampling (seed Algorithms 2 and 3) and path drawing
// (seed Algorithm 1).
#include "common/synthesis/path.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "common/synthesis/metrics.h"
#include "common/synthesis/path_io.h"
#include "tests/util/test_util.h"

namespace motiongraph {
namespace {

using ::absl::StatusCode;
using V = glm::dvec2;

#define EXPECT_VEC2_NEAR(a, b, tol)                                         \
  do {                                                                      \
    const V mg_a_ = (a), mg_b_ = (b);                                       \
    EXPECT_LE(glm::distance(mg_a_, mg_b_), (tol))                           \
        << "(" << mg_a_.x << ", " << mg_a_.y << ") vs (" << mg_b_.x << ", " \
        << mg_b_.y << ")";                                                  \
  } while (false)

// The naive reference (seed "Naive Implementation"): walks the polyline to arc
// length s. `segment` receives the index of the segment holding s.
V ReferenceAt(const std::vector<V>& poly, double s, int* segment = nullptr) {
  double acc = 0.0;
  for (std::size_t i = 0; i + 1 < poly.size(); ++i) {
    const double len = glm::distance(poly[i], poly[i + 1]);
    if (s <= acc + len || i + 2 == poly.size()) {
      if (segment) *segment = static_cast<int>(i);
      const double t = len > 0 ? std::clamp((s - acc) / len, 0.0, 1.0) : 0.0;
      return poly[i] + (poly[i + 1] - poly[i]) * t;
    }
    acc += len;
  }
  return poly.back();
}

TEST(PathTest, ResamplesStraightLineKeepingEndpoints) {
  const std::vector<V> line = {{1, 2}, {1, 3}};
  ASSERT_OK_AND_ASSIGN(Path p, Path::FromPolyline(line, 0.3));
  EXPECT_DOUBLE_EQ(p.length_m(), 1.0);
  EXPECT_EQ(p.spacing_m(), 0.3);
  ASSERT_EQ(p.points().size(), 5u);  // 0, 0.3, 0.6, 0.9 and the end at 1.
  EXPECT_EQ(p.start(), line.front());
  EXPECT_EQ(p.end(), line.back());  // Exactly, not interpolated.
  for (int k = 0; k < 4; ++k) {
    EXPECT_VEC2_NEAR(p.points()[k], V(1, 2 + 0.3 * k), 1e-12);
  }
  EXPECT_NEAR(glm::distance(p.points()[3], p.points()[4]), 0.1, 1e-12);
}

TEST(PathTest, LengthMultipleOfSpacingHasNoZeroStep) {
  const std::vector<V> line = {{0, 0}, {0, 1}};
  for (double spacing : {0.25, 0.1, 0.01, 1.0 / 3.0, 0.2}) {
    ASSERT_OK_AND_ASSIGN(Path p, Path::FromPolyline(line, spacing));
    const auto pts = p.points();
    const std::size_t expected = std::llround(1.0 / spacing) + 1;
    ASSERT_EQ(pts.size(), expected) << spacing;
    EXPECT_EQ(pts.back(), V(0, 1));
    for (std::size_t i = 1; i < pts.size(); ++i) {
      EXPECT_NEAR(glm::distance(pts[i - 1], pts[i]), spacing, 1e-9) << i;
    }
    EXPECT_EQ(p.At(1.0), V(0, 1));
    EXPECT_VEC2_NEAR(p.At(1.0 - spacing / 2), V(0, 1 - spacing / 2), 1e-12);
  }
}

TEST(PathTest, SpacingIsExactAlongThePolylineThroughCorners) {
  // An L with a corner that falls between samples, then a short leg.
  const std::vector<V> poly = {{0, 0}, {0, 1}, {1.05, 1}, {1.05, 0.93}};
  const double spacing = 0.3;
  ASSERT_OK_AND_ASSIGN(Path p, Path::FromPolyline(poly, spacing));
  EXPECT_NEAR(p.length_m(), 1 + 1.05 + 0.07, 1e-12);
  const auto pts = p.points();
  ASSERT_EQ(pts.size(), 9u);  // floor(2.12 / 0.3) = 7 regular + both ends.
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
    int seg_a, seg_b;
    EXPECT_VEC2_NEAR(pts[k], ReferenceAt(poly, k * spacing, &seg_a), 1e-12);
    ReferenceAt(poly, (k + 1) * spacing, &seg_b);
    if (seg_a == seg_b && k + 2 < pts.size()) {  // Straight step: chord too.
      EXPECT_NEAR(glm::distance(pts[k], pts[k + 1]), spacing, 1e-12) << k;
    }
  }
  EXPECT_EQ(pts.back(), poly.back());
  // The corner step cuts the corner: the chord is shorter than the arc.
  EXPECT_LT(glm::distance(pts[3], pts[4]), spacing - 1e-3);
}

TEST(PathTest, AtMatchesReferenceOnStraightParts) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(-0.4, 0.4);
  std::vector<V> poly = {{0, 0}};
  for (int i = 0; i < 60; ++i) {
    poly.push_back(poly.back() + V(step(rng), step(rng)));
  }
  const double spacing = 0.05;
  ASSERT_OK_AND_ASSIGN(Path p, Path::FromPolyline(poly, spacing));
  const auto pts = p.points();
  EXPECT_EQ(p.At(0.0), poly.front());
  EXPECT_EQ(p.At(-3.0), poly.front());
  EXPECT_EQ(p.At(std::nan("")), poly.front());
  EXPECT_EQ(p.At(p.length_m()), poly.back());
  EXPECT_EQ(p.At(p.length_m() + 10.0), poly.back());
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const double s = std::min(k * spacing, p.length_m());
    EXPECT_VEC2_NEAR(p.At(s), pts[k], 1e-9);
    EXPECT_VEC2_NEAR(pts[k], ReferenceAt(poly, s), 1e-9);
  }
  int straight = 0;
  std::uniform_real_distribution<double> u(0.0, p.length_m());
  for (int i = 0; i < 2000; ++i) {
    const double s = u(rng);
    const double a = std::floor(s / spacing) * spacing;
    int seg_a, seg_b, seg_s;
    ReferenceAt(poly, a, &seg_a);
    ReferenceAt(poly, std::min(a + spacing, p.length_m()), &seg_b);
    const V ref = ReferenceAt(poly, s, &seg_s);
    if (seg_a != seg_b) continue;  // A corner inside this step.
    ++straight;
    EXPECT_VEC2_NEAR(p.At(s), ref, 1e-9);
  }
  EXPECT_GT(straight, 1000);
}

TEST(PathTest, DropsConsecutiveDuplicates) {
  const std::vector<V> poly = {{0, 0}, {0, 0}, {0, 1}, {0, 1}, {1, 1}, {1, 1}};
  ASSERT_OK_AND_ASSIGN(Path p, Path::FromPolyline(poly, 0.5));
  EXPECT_DOUBLE_EQ(p.length_m(), 2.0);
  ASSERT_EQ(p.points().size(), 5u);
  EXPECT_VEC2_NEAR(p.points()[2], V(0, 1), 1e-12);
  EXPECT_VEC2_NEAR(p.points()[3], V(0.5, 1), 1e-12);
}

TEST(PathTest, CircleArcLengthIsTwoPiR) {
  for (double r : {0.5, 2.0, 7.5}) {
    ASSERT_OK_AND_ASSIGN(Path p, Path::FromPolyline(CirclePath(r), 0.01));
    // An inscribed polygon of >= 20 points per metre: within 0.1%.
    EXPECT_NEAR(p.length_m(), 2 * std::numbers::pi * r,
                1e-3 * 2 * std::numbers::pi * r)
        << r;
    EXPECT_VEC2_NEAR(p.end(), V(0, 0), 1e-12);
    // Every sample is on the circle (inscribed polygon: within the sagitta).
    for (V q : p.points()) EXPECT_NEAR(glm::distance(q, V(r, 0)), r, 2e-3 * r);
  }
}

TEST(PathTest, TangentAt) {
  const std::vector<V> poly = {{0, 0}, {0, 1}, {2, 1}};
  ASSERT_OK_AND_ASSIGN(Path p, Path::FromPolyline(poly, 0.1));
  EXPECT_VEC2_NEAR(p.TangentAt(0.0), V(0, 1), 1e-12);
  EXPECT_VEC2_NEAR(p.TangentAt(-5.0), V(0, 1), 1e-12);
  EXPECT_VEC2_NEAR(p.TangentAt(0.55), V(0, 1), 1e-12);
  EXPECT_VEC2_NEAR(p.TangentAt(1.55), V(1, 0), 1e-12);
  EXPECT_VEC2_NEAR(p.TangentAt(3.0), V(1, 0), 1e-12);
  EXPECT_VEC2_NEAR(p.TangentAt(99.0), V(1, 0), 1e-12);
  ASSERT_OK_AND_ASSIGN(Path c, Path::FromPolyline(CirclePath(1.0), 0.01));
  for (double s = 0; s < c.length_m(); s += 0.137) {
    const V t = c.TangentAt(s);
    EXPECT_NEAR(glm::length(t), 1.0, 1e-12);
    // Perpendicular to the radius (centre at (1, 0)).
    EXPECT_NEAR(glm::dot(t, glm::normalize(c.At(s) - V(1, 0))), 0.0, 0.05);
  }
  EXPECT_EQ(Path().TangentAt(1.0), V(0, 1));  // Empty path: +Z.
}

TEST(PathTest, RejectsBadPolylines) {
  const StatusCode kBad = StatusCode::kInvalidArgument;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  using P = std::vector<V>;
  EXPECT_STATUS(Path::FromPolyline(P{{0, 0}, {0, 1}, {nan, 2}}), kBad,
                "path point 2 (nan, 2) is not finite");
  EXPECT_STATUS(Path::FromPolyline(P{{0, inf}, {0, 1}}), kBad,
                "path point 0 (0, inf) is not finite");
  EXPECT_STATUS(Path::FromPolyline(P{}), kBad,
                "path has 0 points, expected at least 2");
  EXPECT_STATUS(Path::FromPolyline(P{{1, 1}}), kBad,
                "path has 1 point, expected at least 2 distinct points");
  EXPECT_STATUS(Path::FromPolyline(P{{1, 1}, {1, 1}, {1, 1}}), kBad,
                "fewer than 2 distinct points: all 3 points equal point 0");
  EXPECT_STATUS(Path::FromPolyline(P{{0, 0}, {0, 0.005}}), kBad,
                "path length 0.005 m is below the minimum of 0.01 m");
  EXPECT_STATUS(
      Path::FromPolyline(P{{0, 0}, {0, 9000}, {9000, 9000}, {9000, 0}}), kBad,
      "path length 27000 m is over the limit of 10000 m");
  // Beyond 10 km from the origin on an axis: another unit, or so far out
  // that the float frames lose millimetres.
  EXPECT_STATUS(Path::FromPolyline(P{{0, 0}, {0, 20000}}), kBad,
                "path point 1 (0, 20000) is more than 10000 m from the origin");
  EXPECT_STATUS(Path::FromPolyline(P{{-1e308, 0}, {1e308, 0}}), kBad,
                "path point 0 (-1e+308, 0) is more than 10000 m");
  EXPECT_STATUS(Path::FromPolyline(P{{1e6, 1e6}, {1e6, 1e6 + 5}}), kBad,
                "path point 0 (1e+06, 1e+06) is more than 10000 m");
  PathLimits few;
  few.max_points = 3;
  EXPECT_STATUS(
      Path::FromPolyline(P{{0, 0}, {0, 1}, {0, 2}, {0, 3}}, 0.01, few), kBad,
      "path has 4 points, over the limit of 3");
  const P ok = {{0, 0}, {0, 1}};
  EXPECT_STATUS(Path::FromPolyline(ok, 0.0), kBad,
                "path spacing 0 m is outside [0.0001, 10] m");
  EXPECT_STATUS(Path::FromPolyline(ok, 5e-5), kBad, "path spacing 5e-05 m");
  EXPECT_STATUS(Path::FromPolyline(ok, 11.0), kBad, "path spacing 11 m");
  EXPECT_STATUS(Path::FromPolyline(ok, -0.1), kBad, "path spacing -0.1 m");
  EXPECT_STATUS(Path::FromPolyline(ok, nan), kBad, "path spacing nan m");
  EXPECT_OK(Path::FromPolyline(ok, 1e-4));
  EXPECT_OK(Path::FromPolyline(ok, 10.0));  // Spacing above the length.
}

TEST(PathDrawerTest, AddsPointsExactlySpacingApartAndLags) {
  PathDrawer d(0.05);
  d.Begin(V(0, 0));
  EXPECT_EQ(d.AddCursor(V(0, 0.03)), 0);  // Within one spacing: nothing.
  EXPECT_EQ(d.AddCursor(V(0, 0.07)), 1);
  ASSERT_EQ(d.points().size(), 2u);
  EXPECT_VEC2_NEAR(d.points()[1], V(0, 0.05), 1e-15);  // Lags the cursor.
  EXPECT_EQ(d.AddCursor(V(0, 1.02)), 19);  // A far jump: several points.
  EXPECT_VEC2_NEAR(d.points().back(), V(0, 1.0), 1e-12);
  // Diagonal: |(3, 4.02)| = 5.016 -> 100 more, ending 0.016 short.
  EXPECT_EQ(d.AddCursor(V(3, 5.02)), 100);
  const auto& pts = d.points();
  for (std::size_t i = 1; i < pts.size(); ++i) {
    EXPECT_NEAR(glm::distance(pts[i - 1], pts[i]), 0.05, 1e-12) << i;
  }
  EXPECT_NEAR(glm::distance(pts.back(), V(3, 5.02)), std::hypot(3, 4.02) - 5,
              1e-9);
  d.Clear();
  EXPECT_TRUE(d.points().empty());
}

TEST(PathDrawerTest, StartsAtFirstCursorAndIgnoresNonFinite) {
  PathDrawer d(0.1);
  EXPECT_EQ(d.AddCursor(V(2, 3)), 1);  // Not begun: the cursor starts it.
  EXPECT_EQ(d.points().front(), V(2, 3));
  EXPECT_EQ(d.AddCursor(V(std::nan(""), 3)), 0);
  EXPECT_EQ(d.AddCursor(V(2, INFINITY)), 0);
  EXPECT_EQ(d.points().size(), 1u);
  d.Begin(V(5, 5));
  EXPECT_EQ(d.points().size(), 1u);
  EXPECT_EQ(d.points().front(), V(5, 5));
  PathDrawer bad(0.0);
  bad.Begin(V(0, 0));
  EXPECT_EQ(bad.AddCursor(V(1, 1)), 0);  // No spacing: never loops.
}

TEST(PathDrawerTest, DrawnPathSurvivesResamplingAtItsSpacing) {
  // A cursor sweeping a circle; the drawn path smooths and lags it.
  PathDrawer d(0.05);
  d.Begin(V(0, 0));
  for (int f = 1; f <= 400; ++f) {
    const double a = 2 * std::numbers::pi * f / 400;
    d.AddCursor(V(1 - std::cos(a), std::sin(a)));
  }
  ASSERT_GT(d.points().size(), 100u);
  // The drawn points sample a smooth curve, which resampling follows: the path
  // passes through every drawn point (within the chord's sagitta between
  // samples, 0.3 mm here) and is a little longer than the drawn polygon.
  ASSERT_OK_AND_ASSIGN(Path p, Path::FromPolyline(d.points(), 0.05));
  EXPECT_NEAR(static_cast<double>(p.points().size()),
              static_cast<double>(d.points().size()), 2.0);
  for (std::size_t i = 0; i < d.points().size(); ++i) {
    EXPECT_LT(DistanceToPath(p, d.points()[i]), 5e-4) << i;
  }
  EXPECT_EQ(p.start(), d.points().front());
  EXPECT_EQ(p.end(), d.points().back());
}

// Paths are paths: one shape sampled at 7 to 300 points per metre (and moved)
// resamples to the same path within 0.1 mm, and starts in the same direction
// within 0.05 degrees (a polygon's first chord is off by half its angle: 0.7
// degrees at 20 points per metre on a 2 m circle).
TEST(PathTest, TheSameShapeGivesTheSamePathHoweverDenselySampled) {
  ASSERT_OK_AND_ASSIGN(Path reference,
                       Path::FromPolyline(CirclePath(2.0, 1000), 0.01));
  for (double density : {7.0, 20.0, 50.0, 300.0}) {
    ASSERT_OK_AND_ASSIGN(Path p,
                         Path::FromPolyline(CirclePath(2.0, density), 0.01));
    EXPECT_NEAR(p.length_m(), reference.length_m(), 2e-4) << density;
    double worst = 0;
    for (double s = 0; s < p.length_m(); s += 0.05)
      worst = std::max(worst, glm::distance(p.At(s), reference.At(s)));
    EXPECT_LT(worst, 1e-4) << density;
    const double angle =
        std::acos(std::min(1.0, glm::dot(p.StartDirection(), V(0, 1))));
    EXPECT_LT(angle, 0.05 * std::numbers::pi / 180) << density;
  }
  // Corners stay corners: a square's sides are not bent.
  const std::vector<V> drawn = PolygonPath(4, 1.0);
  ASSERT_OK_AND_ASSIGN(Path square, Path::FromPolyline(drawn, 0.01));
  for (double s = 0; s < square.length_m(); s += 0.01) {
    const V q = square.At(s);
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < drawn.size(); ++i) {
      const V ab = drawn[i + 1] - drawn[i];
      const double u =
          std::clamp(glm::dot(q - drawn[i], ab) / glm::dot(ab, ab), 0.0, 1.0);
      nearest = std::min(nearest, glm::distance(q, drawn[i] + u * ab));
    }
    EXPECT_LT(nearest, 1e-12) << s;
  }
  EXPECT_NEAR(square.length_m(), 4 * std::sqrt(2.0), 1e-9);
}

}  // namespace
}  // namespace motiongraph
