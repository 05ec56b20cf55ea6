// Clip summaries from root motion and their speed labels.
#include "common/graph/auto_labels.h"

#include <algorithm>
#include <cmath>

#include "common/base/order_statistics.h"

namespace motiongraph {
namespace {

constexpr double kGravity = 9.81;  // m/s²

int Frames(double seconds, double fps) {
  return std::max(1, static_cast<int>(std::lround(seconds * fps)));
}

}  // namespace

ClipMotionSummary SummarizeClipMotion(const Clip& clip, double leg_length_m,
                                      const AutoLabelOptions& o) {
  ClipMotionSummary s;
  const int n = clip.num_frames();
  const double fps = clip.frame_rate_hz;
  const int step = Frames(0.1, fps);
  std::vector<double> speed, rise;
  for (int f = 0; f + step < n; ++f) {
    const glm::vec3 d = clip.root_positions[f + step] - clip.root_positions[f];
    const double dt = step / fps;
    speed.push_back(std::hypot(d.x, d.z) / dt);
    rise.push_back(d.y / dt);
  }
  s.median_speed_mps = Quantile(speed, 0.5);
  s.fast_speed_mps = Quantile(speed, 0.9);
  s.rise_mps = Quantile(rise, 1.0);
  // Travel direction over half-second steps (shorter ones see the sway of
  // each stride), its change between consecutive steps.
  const int half = Frames(0.5, fps);
  double turned = 0, moving_s = 0;
  double last_dir = 0;
  bool have_last = false;
  for (int f = 0; f + half < n; f += half) {
    const glm::vec3 d = clip.root_positions[f + half] - clip.root_positions[f];
    const double dt = half / fps;
    if (std::hypot(d.x, d.z) / dt < 0.3) {
      have_last = false;
      continue;
    }
    const double dir = std::atan2(d.x, d.z);
    if (have_last) {
      turned += std::fabs(std::remainder(dir - last_dir, 2 * M_PI));
      moving_s += dt;
    }
    last_dir = dir;
    have_last = true;
  }
  s.turn_deg_per_s = moving_s > 0 ? turned / moving_s * 180 / M_PI : 0;
  const double leg = leg_length_m > 0 ? leg_length_m : 0.9;
  auto froude = [&](double v) { return v * v / (kGravity * leg); };
  if (froude(s.rise_mps) > o.jump_above_froude) {
    s.label = "jump";
  } else if (froude(s.fast_speed_mps) > o.run_above_froude) {
    s.label = "run";
  } else if (froude(s.median_speed_mps) < o.idle_below_froude) {
    s.label = "idle";
  } else {
    s.label = "walk";
  }
  return s;
}

std::vector<ClipMotionSummary> SummarizeClips(const ClipDatabase& db,
                                              double leg_length_m,
                                              const AutoLabelOptions& o) {
  std::vector<ClipMotionSummary> out;
  out.reserve(db.num_clips());
  for (const Clip& c : db.clips())
    out.push_back(SummarizeClipMotion(c, leg_length_m, o));
  return out;
}

}  // namespace motiongraph
