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
// (The smoothing stops before any drawn point is farther than
// kWalkableMaxMissRadii from the walkable path: a 150-degree corner rounded on
// the full radius leaves its tip 2.86 radii away; a spike drawn out and back
// would vanish.)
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

// Whether `drawn`, traced in order, stays within `bound` of the polyline `p`:
// each drawn point can be given a segment of `p` within `bound` of it, the
// segments never going back along `p`. Nearest-point coverage alone let the
// smoothing shrink a stretch drawn back and forth over itself (every drawn
// point stays near what is left of it): a 2 m line drawn 50 times over became
// 2.7 m. Greedy, each point taking the first segment from the previous one's
// that is near enough (the earliest choice leaves the most for the points
// after it), so linear in the points: a point left out ends the check.
bool Covers(const std::vector<glm::dvec2>& p,
            const std::vector<glm::dvec2>& drawn, double bound) {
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
    while (cursor < segments && !near(cursor, q)) ++cursor;
    if (cursor == segments) return false;
  }
  return true;
}

// A spike drawn out and back (the heading reverses within a turning radius)
// has no walkable turn in place, and the curve-shortening smoothing can only
// shrink it from its tip. Each such tip becomes a keyhole: out along the
// outbound leg to a junction J, a veer of kKeyholeVeerRad to one side, a
// circle of the walking radius whose far point is the tip, the other way
// round (180° + 2 veers), and back to the return leg: the way a walker turns
// round on a path that goes out and back, never more than one radius from the
// drawn line. The tip must reverse by more than kSpikeTurnRad over a radius
// of arc either side (a 150° corner is rounded, not looped), with legs that
// run straight within a quarter radius for the keyhole's length and a radius
// more. Measured on out-and-back spikes of 5 m: from 164.5° on the keyhole
// stays (12 smoothing steps, walkable; 164° measures as less over the
// window and is not looped); at 160–163° the return leg's offset
// at the junction left a corner whose smoothing ate the loop (300 steps, not
// walkable), and so did a corner of the drawing within a radius of the
// junction (a spike of 1.2–2 m off a straight line). Elsewhere the spike is
// left to the smoothing, which the in-order coverage guard keeps from
// shrinking it more than 1.5 radii.
constexpr double kSpikeTurnRad = 164.5 * M_PI / 180.0;
constexpr double kKeyholeVeerRad = M_PI / 4;

// Whether p[a..b] lies within `tolerance` of the line through p[a] and p[b].
bool Straight(const std::vector<glm::dvec2>& p, int a, int b,
              double tolerance) {
  const glm::dvec2 ab = p[b] - p[a];
  const double len = glm::length(ab);
  if (len <= 0) return false;
  const glm::dvec2 n(-ab.y / len, ab.x / len);
  for (int i = a; i <= b; ++i) {
    if (std::fabs(glm::dot(p[i] - p[a], n)) > tolerance) return false;
  }
  return true;
}

// `p` (resampled at h) with each out-and-back spike turned into a keyhole of
// radius `radius` (see above), counted in `keyholes`; `p` itself when it has
// none.
std::vector<glm::dvec2> KeyholeSpikes(const std::vector<glm::dvec2>& p,
                                      double h, double radius, int* keyholes) {
  *keyholes = 0;
  const int n = static_cast<int>(p.size());
  const int k = std::max(2, static_cast<int>(std::lround(radius / h)));
  // From the junction to the tip: the veer's straight run plus the radius.
  const double reach_m = radius * (1.0 + 1.0 / std::sin(kKeyholeVeerRad));
  const int d = static_cast<int>(std::ceil(reach_m / h));
  std::vector<glm::dvec2> out;
  int copied = 0;  // p[0, copied) is in out
  for (int i = d; i + d < n; ++i) {
    const glm::dvec2 in = p[i] - p[i - k], on = p[i + k] - p[i];
    const double li = glm::length(in), lo = glm::length(on);
    if (li < 0.8 * k * h || lo < 0.8 * k * h) continue;
    if (std::acos(std::clamp(glm::dot(in, on) / (li * lo), -1.0, 1.0)) <=
        kSpikeTurnRad)
      continue;
    // The tip: the point farthest from the junction within this reversal.
    int tip = i;
    for (int j = i; j < std::min(n - d, i + k); ++j) {
      if (glm::distance(p[j], p[i - d]) > glm::distance(p[tip], p[i - d]))
        tip = j;
    }
    const int a = tip - d, b = tip + d;
    // Straight a radius beyond the junctions too: a corner there would be
    // smoothed into the loop.
    const int room_a = a - k, room_b = b + k;
    if (a < copied || room_a < 0 || room_b >= n ||
        !Straight(p, room_a, tip, 0.25 * radius) ||
        !Straight(p, tip, room_b, 0.25 * radius)) {
      i = tip + k;
      continue;
    }
    const glm::dvec2 junction = p[a];
    const glm::dvec2 u = glm::normalize(p[tip] - junction);
    const glm::dvec2 left(-u.y, u.x);
    // Round the way that ends on the return leg's side (the circle is
    // entered from the other side).
    const double side = glm::dot(p[b] - junction, left) > 0 ? -1.0 : 1.0;
    const glm::dvec2 centre =
        junction + u * (glm::length(p[tip] - junction) - radius);
    out.insert(out.end(), p.begin() + copied, p.begin() + a + 1);
    const double from = M_PI / 2 + kKeyholeVeerRad;
    const int steps =
        std::max(8, static_cast<int>(std::ceil(2 * from * radius / h)));
    for (int s = 0; s <= steps; ++s) {
      const double phi = from - 2 * from * s / steps;
      out.push_back(centre +
                    radius * (std::cos(phi) * u + side * std::sin(phi) * left));
    }
    copied = b;
    ++*keyholes;
    i = b + k;
  }
  if (copied == 0) return p;
  out.insert(out.end(), p.begin() + copied, p.end());
  return out;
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
  std::vector<glm::dvec2> p =
      KeyholeSpikes(original, h, min_radius_m, &rep.keyholes);
  if (rep.keyholes > 0) p = Resample(p, h);
  std::vector<glm::dvec2> next;
  bool tight = false;
  std::vector<char> mark = TightPoints(p, h, min_radius_m, w, reach, &tight);
  if (!tight && rep.keyholes == 0) return drawn;
  const double max_miss = kWalkableMaxMissRadii * min_radius_m;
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
  // The drawn path was accepted; the walkable one may be longer by its
  // keyholes, and its resampled points may be more than a drawn file's limit
  // allows.
  PathLimits limits;
  limits.max_points = std::numeric_limits<int>::max();
  limits.max_length_m = std::numeric_limits<double>::infinity();
  auto out = Path::FromPolyline(p, drawn.spacing_m(), limits);
  return out.ok() ? *std::move(out) : drawn;
}

}  // namespace motiongraph
