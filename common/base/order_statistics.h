// Order statistics: the value at a rank in ascending order, and the quantile
// most of our reports use, in one place so that every number ranks the same
// way. Each caller states its rank rule where it differs (a p99 over joint
// speeds, a nearest-rank percentile in the steering report).
#ifndef MOTIONGRAPH_COMMON_BASE_ORDER_STATISTICS_H_
#define MOTIONGRAPH_COMMON_BASE_ORDER_STATISTICS_H_

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace motiongraph {

// The value of 0-based rank `rank` (clamped to the last) in ascending order,
// reordering `v` (std::nth_element: linear time). T() when `v` is empty.
template <typename T>
T ValueAtRank(std::vector<T>& v, std::size_t rank) {
  if (v.empty()) return T();
  rank = std::min(rank, v.size() - 1);
  std::nth_element(v.begin(), v.begin() + rank, v.end());
  return v[rank];
}

// The p-quantile (p in [0, 1]) of `v`: the value of rank round(p (n - 1)), no
// interpolation (0 is the smallest, 1 the largest). T() when `v` is empty.
template <typename T>
T Quantile(std::vector<T> v, double p) {
  if (v.empty()) return T();
  const long rank =
      std::lround(std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1));
  return ValueAtRank(v, static_cast<std::size_t>(rank));
}

// The p-th percentile (p in [0, 100]) by nearest rank: the ceil(p n / 100)-th
// smallest value, at least the smallest (the reports' p50 / p95 / max). 0 when
// `v` is empty.
inline double Percentile(std::vector<double> v, double p) {
  const std::size_t rank = static_cast<std::size_t>(
      std::ceil(p / 100.0 * static_cast<double>(v.size())));
  return ValueAtRank(v, std::max<std::size_t>(rank, 1) - 1);
}

}  // namespace motiongraph

#endif  // MOTIONGRAPH_COMMON_BASE_ORDER_STATISTICS_H_
