// Arc-length resampling of polylines (seed Algorithms 2 and 3) and incremental
// drawing (seed Algorithm 1).
#include "common/synthesis/path.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace motiongraph {
namespace {

constexpr double kMinSpacing = 1e-4;
constexpr double kMaxSpacing = 10.0;
// A remainder below this fraction of the spacing counts as zero: the length is
// a multiple of the spacing and the last regular sample is replaced by the
// exact end point.
constexpr double kRemainderEpsilon = 1e-9;
// Bound on the points a single cursor position may add (a jump across the world
// at a tiny spacing must not allocate without limit).
constexpr int kMaxPointsPerCursor = 100000;

// A vertex is a sample of a smooth curve when the polyline turns there by at
// most this much, between segments of at most kSmoothStepM whose lengths differ
// by at most kSmoothRatio: a sampled circle down to about 7 points per metre of
// a 0.5 m radius, or a path drawn at the client's 5 cm spacing. Corners and
// long legs are kept as drawn.
constexpr double kSmoothTurnRad = 0.35;  // 20 degrees
constexpr double kSmoothStepM = 0.25;
constexpr double kSmoothRatio = 2.0;

// The polyline with every segment between two smooth vertices (or a smooth
// vertex and an end) replaced by a cubic Hermite curve through its ends, with
// tangents from the three-point (Bessel) estimate, densely sampled. Resampling
// then follows the curve the points were taken from, not their polygon, so the
// same shape gives the same path however densely it was sampled.
std::vector<glm::dvec2> InterpolateSmoothParts(
    const std::vector<glm::dvec2>& poly, double spacing) {
  const std::size_t n = poly.size();
  if (n < 3) return poly;
  std::vector<double> len(n - 1);
  std::vector<glm::dvec2> dir(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    len[i] = glm::distance(poly[i], poly[i + 1]);
    dir[i] = (poly[i + 1] - poly[i]) / len[i];
  }
  std::vector<char> smooth(n, 0);
  std::vector<glm::dvec2> tangent(n);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double a = len[i - 1], b = len[i];
    const double turn =
        std::acos(std::clamp(glm::dot(dir[i - 1], dir[i]), -1.0, 1.0));
    smooth[i] = turn <= kSmoothTurnRad && std::max(a, b) <= kSmoothStepM &&
                std::max(a, b) <= kSmoothRatio * std::min(a, b);
    // Bessel: the tangent of the parabola through the three points.
    tangent[i] =
        glm::normalize(dir[i - 1] * (b / (a + b)) + dir[i] * (a / (a + b)));
  }
  // Ends: the parabola's end tangent (the first chord mirrored about the
  // tangent at the next vertex), when that vertex is smooth.
  smooth[0] = smooth[1];
  smooth[n - 1] = smooth[n - 2];
  if (smooth[0]) tangent[0] = glm::normalize(2.0 * dir[0] - tangent[1]);
  if (smooth[n - 1])
    tangent[n - 1] = glm::normalize(2.0 * dir[n - 2] - tangent[n - 2]);
  std::vector<glm::dvec2> out = {poly[0]};
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (smooth[i] && smooth[i + 1]) {
      const int m = std::clamp(
          static_cast<int>(std::ceil(len[i] / (0.5 * spacing))), 1, 64);
      const glm::dvec2 p0 = poly[i], p1 = poly[i + 1];
      const glm::dvec2 m0 = len[i] * tangent[i], m1 = len[i] * tangent[i + 1];
      for (int k = 1; k < m; ++k) {
        const double u = static_cast<double>(k) / m, u2 = u * u, u3 = u2 * u;
        out.push_back((2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 +
                      (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * m1);
      }
    }
    out.push_back(poly[i + 1]);
  }
  return out;
}

}  // namespace

absl::StatusOr<Path> Path::FromPolyline(std::span<const glm::dvec2> points,
                                        double spacing_m,
                                        const PathLimits& limits) {
  if (!(spacing_m >= kMinSpacing && spacing_m <= kMaxSpacing)) {
    return absl::InvalidArgumentError(
        absl::StrCat("path spacing ", spacing_m, " m is outside [", kMinSpacing,
                     ", ", kMaxSpacing, "] m"));
  }
  if (points.size() >
      static_cast<std::size_t>(std::max(limits.max_points, 0))) {
    return absl::InvalidArgumentError(
        absl::StrCat("path has ", points.size(), " points, over the limit of ",
                     limits.max_points));
  }
  // Distinct polyline vertices (consecutive duplicates dropped) and the total
  // length.
  std::vector<glm::dvec2> poly;
  poly.reserve(points.size());
  double length = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const glm::dvec2 p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "path point ", i, " (", p.x, ", ", p.y, ") is not finite"));
    }
    if (std::fabs(p.x) > kMaxPathCoordinateM ||
        std::fabs(p.y) > kMaxPathCoordinateM) {
      return absl::InvalidArgumentError(absl::StrCat(
          "path point ", i, " (", p.x, ", ", p.y, ") is more than ",
          kMaxPathCoordinateM,
          " m from the origin on an axis (coordinates are metres: in "
          "centimetres or millimetres, divide by 100 or 1000; far offsets lose "
          "precision in the frames: move the path near the origin)"));
    }
    if (!poly.empty()) {
      const double d = glm::distance(poly.back(), p);
      if (d == 0.0) continue;
      length += d;
    }
    poly.push_back(p);
  }
  if (points.size() < 2) {
    return absl::InvalidArgumentError(absl::StrCat(
        "path has ", points.size(), " point", points.size() == 1 ? "" : "s",
        ", expected at least 2 distinct points"));
  }
  if (poly.size() < 2) {
    return absl::InvalidArgumentError(
        absl::StrCat("path has fewer than 2 distinct points: all ",
                     points.size(), " points equal point 0"));
  }
  if (!(length <= limits.max_length_m)) {
    return absl::InvalidArgumentError(absl::StrCat("path length ", length,
                                                   " m is over the limit of ",
                                                   limits.max_length_m, " m"));
  }
  if (length < limits.min_length_m) {
    return absl::InvalidArgumentError(
        absl::StrCat("path length ", length, " m is below the minimum of ",
                     limits.min_length_m, " m"));
  }

  poly = InterpolateSmoothParts(poly, spacing_m);
  length = 0.0;
  for (std::size_t i = 1; i < poly.size(); ++i)
    length += glm::distance(poly[i - 1], poly[i]);

  // Regular samples at arc lengths k * spacing, k = 1..full, then the exact end
  // point. When the length is (within rounding) a multiple of the spacing, the
  // sample at full * spacing is the end point itself, so the last step is never
  // (almost) zero.
  std::size_t full = static_cast<std::size_t>(std::floor(length / spacing_m));
  if (length - static_cast<double>(full) * spacing_m <=
      kRemainderEpsilon * spacing_m) {
    full = full > 0 ? full - 1 : 0;
  }
  Path path;
  path.spacing_ = spacing_m;
  path.inv_spacing_ = 1.0 / spacing_m;
  path.length_ = length;
  path.points_.reserve(full + 2);
  path.points_.push_back(poly.front());
  // Walk the polyline: segment `seg` runs from poly[seg] to poly[seg + 1] and
  // starts at arc length `seg_start`. Each sample is placed by its own target
  // arc length (no accumulated step drift), corners included.
  std::size_t seg = 0;
  double seg_start = 0.0;
  double seg_len = glm::distance(poly[0], poly[1]);
  for (std::size_t k = 1; k <= full; ++k) {
    const double target = static_cast<double>(k) * spacing_m;
    while (target > seg_start + seg_len && seg + 2 < poly.size()) {
      seg_start += seg_len;
      ++seg;
      seg_len = glm::distance(poly[seg], poly[seg + 1]);
    }
    const double t = std::clamp((target - seg_start) / seg_len, 0.0, 1.0);
    path.points_.push_back(poly[seg] + (poly[seg + 1] - poly[seg]) * t);
  }
  path.points_.push_back(poly.back());
  // In (0, spacing]: rounding may push it a hair over the spacing in the
  // multiple case.
  path.last_step_ = std::clamp(
      length - static_cast<double>(path.points_.size() - 2) * spacing_m,
      std::min(spacing_m, length) * 1e-12, spacing_m);
  return path;
}

glm::dvec2 Path::TangentAt(double s) const {
  if (points_.size() < 2)
    return glm::dvec2(0.0, 1.0);  // Empty path: +Z by convention.
  // The step containing s (the first step for s <= 0, the last one for s >=
  // length).
  const double f = s > 0.0 ? s * inv_spacing_ : 0.0;
  const std::size_t last = points_.size() - 2;
  const std::size_t i =
      f >= static_cast<double>(last) ? last : static_cast<std::size_t>(f);
  const glm::dvec2 d = points_[i + 1] - points_[i];
  const double len = glm::length(d);
  // Resampled points are at least spacing * 1e-12 apart, so len > 0 except for
  // rounding in absurd coordinates; fall back to +Z rather than divide by zero.
  return len > 0.0 ? d / len : glm::dvec2(0.0, 1.0);
}

glm::dvec2 Path::StartDirection(double fit_m) const {
  // Fit p(s) - p(0) = u s + v s^2 over the resampled points with s <= fit_m:
  // the normal equations [S2 S3; S3 S4] [u; v] = [Sp1; Sp2] per coordinate,
  // with Sk = sum s^k and Spk = sum s^k (p - p0).
  double s2 = 0, s3 = 0, s4 = 0;
  glm::dvec2 p1(0.0), p2(0.0);
  const glm::dvec2 p0 = points_.front();
  std::size_t used = 0;
  for (std::size_t i = 1; i < points_.size(); ++i) {
    const double s = i + 1 == points_.size() ? length_ : i * spacing_;
    if (s > fit_m && used >= 3) break;
    const glm::dvec2 d = points_[i] - p0;
    s2 += s * s;
    s3 += s * s * s;
    s4 += s * s * s * s;
    p1 += s * d;
    p2 += s * s * d;
    ++used;
  }
  const double det = s2 * s4 - s3 * s3;
  if (used < 3 || !(det > 1e-30 * s4 * s4)) return TangentAt(0.0);
  const glm::dvec2 u = (s4 * p1 - s3 * p2) / det;
  const double len = glm::length(u);
  return len > 0 ? u / len : TangentAt(0.0);
}

void PathDrawer::Begin(glm::dvec2 start) {
  points_.clear();
  points_.push_back(start);
}

int PathDrawer::AddCursor(glm::dvec2 cursor) {
  if (!std::isfinite(cursor.x) || !std::isfinite(cursor.y)) return 0;
  if (points_.empty()) {
    // Not begun: the first cursor position starts the path.
    points_.push_back(cursor);
    return 1;
  }
  if (!(spacing_ > 0.0) || !std::isfinite(spacing_)) return 0;
  // Algorithm 1, repeated while the cursor is still more than one spacing away:
  // each new point is exactly `spacing_` from the previous one, towards the
  // cursor, so the path lags it.
  int added = 0;
  while (added < kMaxPointsPerCursor) {
    const glm::dvec2 e = points_.back();
    const glm::dvec2 v = cursor - e;
    const double d = glm::length(v);
    if (!(d > spacing_)) break;
    points_.push_back(e + v * (spacing_ / d));
    ++added;
  }
  return added;
}

}  // namespace motiongraph
