// Paths on the floor: the user's polyline, resampled so that the point at any
// arc length is an O(1) lookup (seed Algorithms 2 and 3), and drawn
// incrementally at fixed spacing (Algorithm 1).
//
// Points are (x, z) in metres on the floor (the XZ plane, Y up). A Path's
// points are spaced exactly spacing_m() apart along the polyline, except that
// the last point is the polyline's own end (the final step may be shorter), so
// both endpoints are kept.
#ifndef MOTIONGRAPH_COMMON_SYNTHESIS_PATH_H_
#define MOTIONGRAPH_COMMON_SYNTHESIS_PATH_H_

#include <cmath>
#include <glm/vec2.hpp>
#include <span>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace motiongraph {

// A stretch of a drawn path that asks for one kind of motion ("walk here, run
// there"): arc lengths [from_m, to_m) along the drawn polyline (metres) and a
// clip label of the graph, e.g. "run".
struct PathLabel {
  double from_m = 0, to_m = 0;
  std::string label;
};

// Path coordinates beyond this many metres from the origin are refused: the
// motion's root is stored in float, whose step there is already about a
// millimetre (at 1e6 m the cleanup's IK missed by 14 cm), and such numbers
// are usually another unit or a client bug.
inline constexpr double kMaxPathCoordinateM = 1e4;

struct PathLimits {
  int max_points = 100000;        // input polyline points
  double max_length_m = 10000.0;  // total polyline length
  double min_length_m = 0.01;
};

class Path {
 public:
  // Resamples `points` (a polyline in metres) at `spacing_m` (seed Algorithm 2,
  // but exact: points are placed along the polyline by arc length, corners
  // included). Consecutive duplicate points are dropped. InvalidArgument naming
  // the point index for NaN/inf coordinates or ones beyond
  // kMaxPathCoordinateM, fewer than 2 distinct points,
  // length outside the limits, or a bad spacing.
  static absl::StatusOr<Path> FromPolyline(std::span<const glm::dvec2> points,
                                           double spacing_m = 0.01,
                                           const PathLimits& limits = {});

  Path() = default;

  double length_m() const { return length_; }
  double spacing_m() const { return spacing_; }
  std::span<const glm::dvec2> points() const { return points_; }
  glm::dvec2 start() const { return points_.front(); }
  glm::dvec2 end() const { return points_.back(); }

  // The point at arc length `s` (clamped to [0, length]): seed Algorithm 3,
  // O(1).
  glm::dvec2 At(double s) const {
    if (!(s > 0.0)) return points_.front();
    if (!(s < length_)) return points_.back();
    const double f = s * inv_spacing_;
    const std::size_t i = static_cast<std::size_t>(f);
    if (i + 1 >= points_.size()) return points_.back();
    // Within a full step the fraction is f - i (no division: this is the
    // search's innermost lookup); the final step may be shorter.
    const double t = i + 2 == points_.size()
                         ? std::fmin(1.0, (s - i * spacing_) / last_step_)
                         : f - static_cast<double>(i);
    return points_[i] + (points_[i + 1] - points_[i]) * t;
  }

  // Unit tangent at arc length s (direction of travel): the direction of the
  // resampled step containing s.
  glm::dvec2 TangentAt(double s) const;

  // Unit direction of travel at the start, independent of how densely the
  // path was drawn or sampled: the linear term of a least-squares quadratic
  // fitted to the points of the first `fit_m` metres (a polygon's first chord
  // is off the curve's tangent by half the polygon's angle). Paths shorter
  // than 3 spacings use their first step.
  glm::dvec2 StartDirection(double fit_m = 0.3) const;

 private:
  std::vector<glm::dvec2> points_;
  double spacing_ = 0.01;
  double inv_spacing_ = 100.0;
  double length_ = 0.0;
  double last_step_ = 0.01;  // Length of the final (possibly short) step.
};

// Seed Algorithm 1: a path drawn with the mouse gains a point each time the
// cursor is more than `spacing_m` from the last point, placed exactly spacing_m
// along the direction to the cursor (so the drawn path lags and smooths the
// cursor).
class PathDrawer {
 public:
  explicit PathDrawer(double spacing_m = 0.05) : spacing_(spacing_m) {}
  void Begin(glm::dvec2 start);
  // Returns the number of points added for this cursor position (0 or more).
  int AddCursor(glm::dvec2 cursor);
  void Clear() { points_.clear(); }
  const std::vector<glm::dvec2>& points() const { return points_; }
  double spacing_m() const { return spacing_; }

 private:
  double spacing_;
  std::vector<glm::dvec2> points_;
};

}  // namespace motiongraph

#endif  // MOTIONGRAPH_COMMON_SYNTHESIS_PATH_H_
