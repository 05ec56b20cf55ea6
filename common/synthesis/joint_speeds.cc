// Joint rotation speeds and their source percentiles (see joint_speeds.h).
#include "common/synthesis/joint_speeds.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "common/base/order_statistics.h"

namespace motiongraph {
namespace {

// The p-th percentile (p in [0, 1]) of `v`, reordering it: rank floor(p n).
float Percentile(std::vector<float>& v, double p) {
  return ValueAtRank(
      v, static_cast<std::size_t>(p * static_cast<double>(v.size())));
}

}  // namespace

glm::vec3 AngularVelocity(const glm::quat& q0, const glm::quat& q1,
                          double fps) {
  glm::quat d = q1 * glm::inverse(q0);
  if (d.w < 0) d = -d;
  const glm::vec3 v(d.x, d.y, d.z);
  const float s = glm::length(v);
  if (s < 1e-9f) return 2.0f * v * static_cast<float>(fps);
  return v * static_cast<float>(2.0 * std::atan2(s, d.w) / s * fps);
}

SourceMotionStats ComputeSourceMotionStats(const MotionGraph& g) {
  SourceMotionStats st;
  const int nj = g.num_joints();
  const double fps = g.frame_rate_hz();
  std::vector<std::vector<float>> speeds(nj);
  std::vector<float> jumps;
  std::vector<glm::vec3> previous(nj);
  for (const GraphClip& c : g.clips()) {
    for (int f = c.begin + 1; f < c.end; ++f) {
      const auto q0 = g.rotations(f - 1), q1 = g.rotations(f);
      for (int j = 0; j < nj; ++j) {
        const glm::vec3 w = AngularVelocity(q0[j], q1[j], fps);
        speeds[j].push_back(glm::length(w));
        if (f > c.begin + 1) jumps.push_back(glm::length(w - previous[j]));
        previous[j] = w;
      }
    }
  }
  st.rotation_speed_p99_rad_s.resize(nj);
  // Jumps of joints that never rotate are zeros: leave them out.
  std::vector<char> rotates(nj, 0);
  st.rotation_speed_max_rad_s.assign(nj, 0.0f);
  long long spikes = 0, counted = 0;
  for (int j = 0; j < nj; ++j) {
    const float p99 = Percentile(speeds[j], 0.99);
    st.rotation_speed_p99_rad_s[j] = p99;
    rotates[j] = p99 > 1e-3f;
    for (float v : speeds[j]) {
      st.rotation_speed_max_rad_s[j] =
          std::max(st.rotation_speed_max_rad_s[j], v);
      spikes += rotates[j] && v > p99;
    }
    if (rotates[j]) counted += static_cast<long long>(speeds[j].size());
  }
  if (counted > 0) st.rotation_spike_share = double(spikes) / counted;
  std::vector<float> moving;
  moving.reserve(jumps.size());
  for (std::size_t i = 0; i < jumps.size(); ++i) {
    if (rotates[i % nj]) moving.push_back(jumps[i]);
  }
  st.velocity_jump_p99_rad_s = Percentile(moving, 0.99);
  return st;
}

}  // namespace motiongraph
