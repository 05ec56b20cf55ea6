// The walkable version of a drawn path (see path_condition.h).
#include "common/synthesis/path_condition.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <vector>

namespace motiongraph {
namespace {

// Window over which the heading change is measured (metres of arc).
constexpr double kWindowM = 0.2;
// A stretch is too tight when it turns this much faster than 1 / radius (so
// a circle of exactly the radius, drawn as a polygon, is left alone).
constexpr double kTolerance = 1.05;
// The smoothing stops before any drawn point is farther than this many radii
// from the walkable path (a 150-degree corner rounded on the full radius
// leaves its tip 2.86 radii away; a spike drawn out and back would vanish).
constexpr double kMaxMissRadii = 1.5;
// Laplacian step size (0.5: each point moves half way to its neighbours'
// midpoint).
constexpr double kStep = 0.5;

// Resamples a polyline at spacing h by arc length, keeping both end points.
std::vector<glm::dvec2> Resample(const std::vector<glm::dvec2>& in, double h) {
  std::vector<glm::dvec2> out = {in.front()};
  double carried = 0;  // arc since the last output point
  for (std::size_t i = 1; i < in.size(); ++i) {
    const glm::dvec2 a = in[i - 1], b = in[i];
    const double len = glm::distance(a, b);
    double at = h - carried;  // arc along this segment of the next sample
    while (at <= len) {
      out.push_back(a + (b - a) * (at / len));
      at += h;
    }
    carried = len - (at - h);
  }
  if (glm::distance(out.back(), in.back()) > 1e-9 * h) {
    if (out.size() > 1 && glm::distance(out.back(), in.back()) < 0.5 * h)
      out.back() = in.back();  // no sliver step at the end
    else
      out.push_back(in.back());
  }
  return out;
}

// Signed turning angle at each interior vertex (0 at the ends).
std::vector<double> Turning(const std::vector<glm::dvec2>& p) {
  std::vector<double> t(p.size(), 0.0);
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const glm::dvec2 a = p[i] - p[i - 1], b = p[i + 1] - p[i];
    t[i] = std::atan2(a.x * b.y - a.y * b.x, glm::dot(a, b));
  }
  return t;
}

// Per point: whether it lies within `reach` points of a window of `w` points
// whose net turning exceeds what the radius allows.
std::vector<char> TightPoints(const std::vector<glm::dvec2>& p, double h,
                              double radius, int w, int reach, bool* any) {
  const std::vector<double> t = Turning(p);
  const int n = static_cast<int>(p.size());
  std::vector<double> prefix(n + 1, 0.0);
  for (int i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + t[i];
  std::vector<int> hit;
  for (int i = 0; i < n; ++i) {
    // Vertices [a, b) turn the heading over (b - a) steps of arc.
    const int a = std::max(0, i - w / 2), b = std::min(n, i + w / 2 + 1);
    const double limit = kTolerance * (b - a) * h / radius;
    if (std::fabs(prefix[b] - prefix[a]) > limit) hit.push_back(i);
  }
  *any = !hit.empty();
  std::vector<char> mark(n, 0);
  for (int i : hit) {
    for (int j = std::max(1, i - reach); j <= std::min(n - 2, i + reach); ++j)
      mark[j] = 1;
  }
  return mark;
}

double DistanceToPolyline(const std::vector<glm::dvec2>& line, glm::dvec2 q) {
  double best = glm::distance(line.front(), q);
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const glm::dvec2 a = line[i], ab = line[i + 1] - a;
    const double len2 = glm::dot(ab, ab);
    const double u =
        len2 > 0 ? std::clamp(glm::dot(q - a, ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, glm::distance(q, a + u * ab));
  }
  return best;
}

// Whether every point of `drawn` lies within `bound` of the polyline `p`.
// Both run the same way, so the segment that covers a point is near the one
// that covered the point before it: each search starts there and widens up
// to kCoverWindow segments either way, and only past that scans the whole
// polyline (a point left out ends the check at once). Linear in the points
// where the two match.
bool Covers(const std::vector<glm::dvec2>& p,
            const std::vector<glm::dvec2>& drawn, double bound) {
  constexpr int kCoverWindow = 64;
  const double bound2 = bound * bound;
  const int segments = static_cast<int>(p.size()) - 1;
  const auto near = [&](int j, glm::dvec2 q) {
    const glm::dvec2 a = p[j], ab = p[j + 1] - a;
    const double len2 = glm::dot(ab, ab);
    const double u =
        len2 > 0 ? std::clamp(glm::dot(q - a, ab) / len2, 0.0, 1.0) : 0.0;
    const glm::dvec2 d = q - (a + u * ab);
    return glm::dot(d, d) <= bound2;
  };
  int cursor = 0;
  for (const glm::dvec2& q : drawn) {
    int found = -1;
    for (int k = 0; found < 0 && k <= kCoverWindow; ++k) {
      if (cursor + k < segments && near(cursor + k, q)) {
        found = cursor + k;
      } else if (k > 0 && cursor - k >= 0 && near(cursor - k, q)) {
        found = cursor - k;
      }
    }
    for (int j = 0; found < 0 && j < segments; ++j) {
      if (near(j, q)) found = j;
    }
    if (found < 0) return false;
    cursor = found;
  }
  return true;
}

}  // namespace

Path WalkablePath(const Path& drawn, double min_radius_m,
                  WalkablePathReport* report) {
  WalkablePathReport local;
  WalkablePathReport& rep = report != nullptr ? *report : local;
  rep = WalkablePathReport{};
  if (!(min_radius_m > 0) || drawn.points().size() < 3) return drawn;
  const double h = std::clamp(min_radius_m / 10, 0.01, 0.05);
  const std::vector<glm::dvec2> original =
      Resample({drawn.points().begin(), drawn.points().end()}, h);
  if (original.size() < 3) return drawn;
  const int w = std::max(2, static_cast<int>(std::lround(kWindowM / h)));
  const int reach =
      std::max(1, static_cast<int>(std::lround(min_radius_m / h)));
  const double r = min_radius_m / h;
  const int max_steps = static_cast<int>(std::ceil(4 * r * r));
  std::vector<glm::dvec2> p = original, next;
  bool tight = false;
  std::vector<char> mark = TightPoints(p, h, min_radius_m, w, reach, &tight);
  if (!tight) return drawn;
  const double max_miss = kMaxMissRadii * min_radius_m;
  while (tight && rep.steps < max_steps) {
    next = p;
    for (std::size_t i = 1; i + 1 < p.size(); ++i) {
      if (mark[i])
        next[i] = p[i] + kStep * (0.5 * (p[i - 1] + p[i + 1]) - p[i]);
    }
    next = Resample(next, h);
    // A turn back on itself would shrink away (a spike drawn out and back
    // vanishes from its tip): stop before any drawn point is left out.
    if (next.size() < 2 || !Covers(next, original, max_miss)) break;
    p = std::move(next);
    ++rep.steps;
    mark = TightPoints(p, h, min_radius_m, w, reach, &tight);
  }
  rep.walkable = !tight;
  if (report != nullptr) {
    for (const glm::dvec2& q : p)
      rep.max_shift_m =
          std::max(rep.max_shift_m, DistanceToPolyline(original, q));
  }
  // The smoothed path is no longer than the drawn one, which was accepted;
  // its resampled points may be more than a drawn file's limit allows.
  PathLimits limits;
  limits.max_points = std::numeric_limits<int>::max();
  limits.max_length_m = std::numeric_limits<double>::infinity();
  auto out = Path::FromPolyline(p, drawn.spacing_m(), limits);
  return out.ok() ? *std::move(out) : drawn;
}

}  // namespace motiongraph
