// Synthesis metrics: path deviation, feet, smoothness (see metrics.h).
#include "common/synthesis/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "common/base/json.h"
#include "common/base/order_statistics.h"
#include "common/graph/transition.h"
#include "common/motion/clip_stats.h"
#include "common/motion/kinematics.h"

namespace motiongraph {

FootContacts FootContacts::FromGraph(const MotionGraph& g) {
  FootContacts fc;
  const FootContactTable& table = g.foot_contacts();
  fc.points_ = table.points;
  fc.legs_ = LegsOf(table, g.skeleton());
  fc.masks_.assign(g.num_pool_frames(), 0);
  if (fc.points_.empty()) return fc;
  const int np = static_cast<int>(fc.points_.size());
  for (int f = 0; f < table.num_frames; ++f) {
    std::uint32_t m = 0;
    for (int i = 0; i < np; ++i) m |= std::uint32_t{table.contact(f, i)} << i;
    fc.masks_[f] = m;
  }
  const int k = g.window_frames();
  for (const GraphTransition& t : g.transitions()) {
    for (int p = 0; p < k; ++p) {
      const int source =
          TransitionAlpha(p, k) >= 0.5 ? t.from_frame + p : t.to_frame + p;
      fc.masks_[t.pool_begin + p] = fc.masks_[source];
    }
  }
  return fc;
}

namespace {

// Distance from q to segment [a, b].
double SegmentDistance(glm::dvec2 q, glm::dvec2 a, glm::dvec2 b) {
  const glm::dvec2 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t =
      len2 > 0 ? std::clamp(glm::dot(q - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(q - (a + t * ab));
}

}  // namespace

double DistanceToPath(const Path& path, glm::dvec2 p) {
  const auto pts = path.points();
  double best = glm::length(p - pts[0]);
  for (std::size_t i = 0; i + 1 < pts.size(); ++i)
    best = std::min(best, SegmentDistance(p, pts[i], pts[i + 1]));
  return best;
}

namespace {

// Exact nearest-point distances to a polyline for many queries: its segments
// binned in a uniform grid (at most 512 cells a side) over their bounding
// boxes; a query scans rings of cells around its own (or the nearest, from
// outside: projecting onto the grid only brings points closer) until the
// next ring cannot hold anything nearer. A 10 km path's cross-track over an
// hour of motion took minutes segment by segment.
class PolylineDistance {
 public:
  explicit PolylineDistance(std::span<const glm::dvec2> pts) : pts_(pts) {
    lo_ = hi_ = pts[0];
    for (const glm::dvec2& p : pts) {
      lo_ = glm::min(lo_, p);
      hi_ = glm::max(hi_, p);
    }
    const glm::dvec2 extent = hi_ - lo_;
    const double side = std::max(extent.x, extent.y);
    cell_ = std::max({side / 512, 1e-3,
                      4 * std::sqrt(extent.x * extent.y + side * 1e-3) /
                          std::sqrt(static_cast<double>(pts.size()))});
    nx_ = std::max(1, static_cast<int>(std::ceil(extent.x / cell_)) + 1);
    ny_ = std::max(1, static_cast<int>(std::ceil(extent.y / cell_)) + 1);
    std::vector<std::vector<int>> cells(static_cast<std::size_t>(nx_) * ny_);
    for (int i = 0; i + 1 < static_cast<int>(pts.size()); ++i) {
      const glm::dvec2 a = glm::min(pts[i], pts[i + 1]);
      const glm::dvec2 b = glm::max(pts[i], pts[i + 1]);
      for (int y = CellY(a.y); y <= CellY(b.y); ++y)
        for (int x = CellX(a.x); x <= CellX(b.x); ++x)
          cells[static_cast<std::size_t>(y) * nx_ + x].push_back(i);
    }
    start_.reserve(cells.size() + 1);
    for (const auto& c : cells) {
      start_.push_back(static_cast<int>(items_.size()));
      items_.insert(items_.end(), c.begin(), c.end());
    }
    start_.push_back(static_cast<int>(items_.size()));
  }

  double Distance(glm::dvec2 q) const {
    if (pts_.size() == 1) return glm::length(q - pts_[0]);
    const int cx = CellX(q.x), cy = CellY(q.y);
    double best = std::numeric_limits<double>::infinity();
    for (int r = 0; r <= std::max(nx_, ny_); ++r) {
      // Everything in ring r is at least (r - 1) cells away.
      if (best <= (r - 1) * cell_) break;
      for (int y = cy - r; y <= cy + r; ++y) {
        if (y < 0 || y >= ny_) continue;
        const bool edge_row = y == cy - r || y == cy + r;
        for (int x = cx - r; x <= cx + r; x += edge_row || r == 0 ? 1 : 2 * r) {
          if (x < 0 || x >= nx_) continue;
          const std::size_t c = static_cast<std::size_t>(y) * nx_ + x;
          for (int k = start_[c]; k < start_[c + 1]; ++k) {
            const int i = items_[k];
            best = std::min(best, SegmentDistance(q, pts_[i], pts_[i + 1]));
          }
        }
      }
    }
    return best;
  }

 private:
  int CellX(double x) const {
    return std::clamp(static_cast<int>(std::floor((x - lo_.x) / cell_)), 0,
                      nx_ - 1);
  }
  int CellY(double y) const {
    return std::clamp(static_cast<int>(std::floor((y - lo_.y) / cell_)), 0,
                      ny_ - 1);
  }

  std::span<const glm::dvec2> pts_;
  glm::dvec2 lo_{0.0}, hi_{0.0};
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  // Segments per cell, row-major (offsets into items_).
  std::vector<int> start_, items_;
};

}  // namespace

double MaxPathMissM(const Clip& motion, const Path& path, double end_m) {
  if (motion.num_frames() == 0) return 0;
  constexpr double kMaxSamples = 2000;
  const int frames = motion.num_frames();
  std::vector<glm::dvec2> track;
  track.reserve(frames);
  for (const glm::vec3& r : motion.root_positions) track.emplace_back(r.x, r.z);
  // The last end_m of the path is left to the halting rule.
  const double last = std::max(0.0, path.length_m() - std::max(0.0, end_m));
  const double spacing = std::max(0.05, last / kMaxSamples);
  // In order: the smallest e such that the samples, taken in order, can be
  // given steps of the track (the segments between consecutive frames) that
  // never go back in time, each within e of its sample. best[j]: the smallest
  // worst squared distance over such assignments of the samples so far whose
  // last step is at most j (a running minimum over j, so the steps never go
  // back); per sample, linear in the frames.
  if (track.size() == 1) track.push_back(track.front());
  const int steps = static_cast<int>(track.size()) - 1;
  std::vector<double> best(steps, 0.0);
  for (double arc = 0;; arc += spacing) {
    const bool end = arc >= last;
    const glm::dvec2 q = path.At(end ? last : arc);
    double running = std::numeric_limits<double>::infinity();
    for (int j = 0; j < steps; ++j) {
      const double d = SegmentDistance(q, track[j], track[j + 1]);
      running = std::min(running, std::max(best[j], d * d));
      best[j] = running;
    }
    if (end) break;
  }
  return std::sqrt(best.back());
}

namespace {

// Path error from the per-frame deviations, cross-track from the motion.
void AddPathNumbers(const Clip& motion, const std::vector<double>& dev,
                    const Path* path, SynthesisMetrics& m) {
  if (path != nullptr && motion.num_frames() > 0) {
    const PolylineDistance to_path(path->points());
    double sum = 0;
    for (const glm::vec3& r : motion.root_positions) {
      const double d = to_path.Distance(glm::dvec2(r.x, r.z));
      sum += d * d;
      m.max_cross_track_m = std::max(m.max_cross_track_m, d);
    }
    m.rms_cross_track_m = std::sqrt(sum / motion.num_frames());
  }
  for (double d : dev) {
    m.total_path_error_m2 += d;
    m.max_deviation_m = std::max(m.max_deviation_m, std::sqrt(d));
  }
  if (!dev.empty()) {
    m.mean_path_error_m2 = m.total_path_error_m2 / dev.size();
    m.rms_deviation_m = std::sqrt(m.mean_path_error_m2);
  }
}

// Planted-foot drift, skating and the seed's footslide per transition frame.
void AddFootNumbers(const MotionGraph& g, const FootContacts& fc,
                    const Clip& motion, const std::vector<int>& source,
                    SynthesisMetrics& m) {
  const Skeleton& s = g.skeleton();
  const int nj = s.num_joints();
  const auto points = fc.points();
  const int np = static_cast<int>(points.size());
  const int frames = std::min<int>(m.frames, source.size());
  const double fps = g.frame_rate_hz();
  std::vector<glm::vec3> pos(nj), prev(nj);
  std::vector<glm::quat> rot(nj);
  double transition_slide = 0, contact_slide = 0;
  int skating = 0;
  for (int f = 0; f < frames; ++f) {
    ForwardKinematics(s.parents(), s.offsets(), motion.root_positions[f],
                      motion.rotations(f), pos, rot);
    const bool in_transition = source[f] >= g.num_database_frames();
    m.transition_frames += in_transition;
    for (int i = 0; f > 0 && i < np; ++i) {
      if (!fc.contact(source[f], i)) continue;
      const int j = points[i].joint;
      const double slide =
          std::hypot(pos[j].x - prev[j].x, pos[j].z - prev[j].z);
      if (in_transition) transition_slide += slide;
      if (!fc.contact(source[f - 1], i)) continue;
      ++m.contact_joint_frames;
      contact_slide += slide;
      skating += slide * fps > kSkateSpeedMps;
      m.max_planted_speed_m_s = std::max(m.max_planted_speed_m_s, slide * fps);
    }
    std::swap(pos, prev);
  }
  if (m.transition_frames > 0)
    m.avg_footslide_per_transition_frame_m =
        transition_slide / m.transition_frames;
  if (m.contact_joint_frames > 0) {
    m.mean_slide_per_contact_m = contact_slide / m.contact_joint_frames;
    m.planted_drift_m_s = m.mean_slide_per_contact_m * fps;
    m.skate_ratio = static_cast<double>(skating) / m.contact_joint_frames;
  }
}

double Percentile99(std::vector<float>& v) {
  return ValueAtRank(v, v.size() * 99 / 100);
}

// Rotation speeds against the source, and velocity jumps at transitions.
void AddSmoothnessNumbers(const MotionGraph& g, const Clip& motion,
                          const std::vector<int>& source,
                          const SourceMotionStats* st, SynthesisMetrics& m) {
  const int nj = g.num_joints();
  const double fps = g.frame_rate_hz();
  const int frames = std::min<int>(m.frames, source.size());
  const int db = g.num_database_frames();
  auto rotates = [&](int j) {
    return st == nullptr || st->rotation_speed_p99_rad_s[j] > 1e-3f;
  };
  auto near_transition = [&](int f) {
    for (int d = -1; d <= 1; ++d) {
      if (f + d >= 0 && f + d < frames && source[f + d] >= db) return true;
    }
    return false;
  };
  std::vector<glm::vec3> previous(nj);
  std::vector<float> jumps;
  long long spikes = 0, counted = 0;
  for (int f = 1; f < frames; ++f) {
    const auto q0 = motion.rotations(f - 1), q1 = motion.rotations(f);
    const bool at_transition = f >= 2 && near_transition(f);
    for (int j = 0; j < nj; ++j) {
      if (!rotates(j)) continue;
      const glm::vec3 w = AngularVelocity(q0[j], q1[j], fps);
      if (at_transition) jumps.push_back(glm::length(w - previous[j]));
      previous[j] = w;
      if (st == nullptr) continue;
      const double ratio = glm::length(w) / st->rotation_speed_p99_rad_s[j];
      m.max_rotation_speed_ratio = std::max(m.max_rotation_speed_ratio, ratio);
      const double over_max = glm::length(w) / st->rotation_speed_max_rad_s[j];
      if (over_max > m.max_rotation_speed_over_source_max) {
        m.max_rotation_speed_over_source_max = over_max;
        m.fastest_joint = j;
      }
      spikes += ratio > 1.0;
      ++counted;
    }
  }
  if (counted > 0) m.rotation_spike_share = double(spikes) / counted;
  if (m.fastest_joint >= 0)
    m.fastest_joint_name = std::string(g.skeleton().names()[m.fastest_joint]);
  for (float v : jumps)
    m.max_transition_jump_rad_s =
        std::max<double>(m.max_transition_jump_rad_s, v);
  m.transition_jump_p99_rad_s = Percentile99(jumps);
  if (st != nullptr) {
    m.source_jump_p99_rad_s = st->velocity_jump_p99_rad_s;
    m.source_rotation_spike_share = st->rotation_spike_share;
  }
}

}  // namespace

SynthesisMetrics ComputeMetrics(const MotionGraph& g, const FootContacts& fc,
                                const Walk& walk, const Clip& motion,
                                const std::vector<double>& dev,
                                const Path* path,
                                const SourceMotionStats* source_stats) {
  SynthesisMetrics m;
  m.frames = motion.num_frames();
  m.frame_rate_hz = g.frame_rate_hz();
  m.duration_s = motion.duration_s();
  AddPathNumbers(motion, dev, path, m);
  // Pool frame of every output frame.
  std::vector<int> source;
  source.reserve(m.frames);
  for (const PlacedEdge& pe : walk.edges) {
    const GraphEdge& e = g.edges()[pe.edge];
    if (e.kind == EdgeKind::kTransition) ++m.transitions_used;
    for (int i = 0; i < pe.num_frames; ++i) source.push_back(e.pool_begin + i);
  }
  AddFootNumbers(g, fc, motion, source, m);
  AddSmoothnessNumbers(g, motion, source, source_stats, m);
  return m;
}

std::string MetricsToJson(const SynthesisMetrics& m, bool pretty) {
  JsonWriter w(pretty);
  w.BeginObject();
  w.Key("frames").Int(m.frames);
  w.Key("frame_rate_hz").Number(m.frame_rate_hz);
  w.Key("duration_s").Number(m.duration_s);
  w.Key("total_path_error_m2").Number(m.total_path_error_m2);
  w.Key("mean_path_error_per_frame_m2").Number(m.mean_path_error_m2);
  w.Key("rms_deviation_m").Number(m.rms_deviation_m);
  w.Key("max_deviation_m").Number(m.max_deviation_m);
  w.Key("rms_cross_track_m").Number(m.rms_cross_track_m);
  w.Key("max_cross_track_m").Number(m.max_cross_track_m);
  w.Key("max_path_miss_m").Number(m.max_path_miss_m);
  w.Key("follow_tolerance_m").Number(m.follow_tolerance_m);
  w.Key("transitions_used").Int(m.transitions_used);
  w.Key("transition_frames").Int(m.transition_frames);
  w.Key("avg_footslide_per_transition_frame_m")
      .Number(m.avg_footslide_per_transition_frame_m);
  w.Key("mean_slide_per_contact_m").Number(m.mean_slide_per_contact_m);
  w.Key("planted_drift_m_s").Number(m.planted_drift_m_s);
  w.Key("max_planted_speed_m_s").Number(m.max_planted_speed_m_s);
  w.Key("contact_joint_frames").Int(m.contact_joint_frames);
  w.Key("skate_ratio").Number(m.skate_ratio);
  w.Key("skate_speed_m_s").Number(kSkateSpeedMps);
  w.Key("max_rotation_speed_ratio").Number(m.max_rotation_speed_ratio);
  w.Key("rotation_spike_share").Number(m.rotation_spike_share);
  w.Key("source_rotation_spike_share").Number(m.source_rotation_spike_share);
  w.Key("max_rotation_speed_over_source_max")
      .Number(m.max_rotation_speed_over_source_max);
  w.Key("fastest_joint").Int(m.fastest_joint);
  w.Key("fastest_joint_name").String(m.fastest_joint_name);
  w.Key("transition_blend").String(m.transition_blend);
  w.Key("max_transition_jump_rad_s").Number(m.max_transition_jump_rad_s);
  w.Key("transition_jump_p99_rad_s").Number(m.transition_jump_p99_rad_s);
  w.Key("source_jump_p99_rad_s").Number(m.source_jump_p99_rad_s);
  w.Key("cleanup").Bool(m.cleanup);
  w.Key("ik_constrained_leg_frames").Int(m.ik_constrained_leg_frames);
  w.Key("ik_max_ankle_error_m").Number(m.ik_max_ankle_error_m);
  w.Key("ik_max_lock_error_m").Number(m.ik_max_lock_error_m);
  w.Key("speed_limited_leg_frames").Int(m.speed_limited_leg_frames);
  w.Key("max_speed_limited_lag_m").Number(m.max_speed_limited_lag_m);
  w.Key("root_adjusted_frames").Int(m.root_adjusted_frames);
  w.Key("max_root_shift_m").Number(m.max_root_shift_m);
  w.Key("max_correction_speed_ratio").Number(m.max_correction_speed_ratio);
  w.Key("cleanup_cpu_s").Number(m.cleanup_cpu_s);
  w.Key("cleanup_cpu_ms_per_motion_s").Number(m.cleanup_cpu_ms_per_motion_s);
  w.Key("cleanup_delay_frames").Int(m.cleanup_delay_frames);
  w.Key("cleanup_delay_s").Number(m.cleanup_delay_s);
  w.Key("cpu_s").Number(m.cpu_s);
  w.Key("cpu_s_per_motion_s").Number(m.cpu_s_per_motion_s);
  w.Key("first_chunk_cpu_s").Number(m.first_chunk_cpu_s);
  w.Key("first_chunk_wall_s").Number(m.first_chunk_wall_s);
  w.Key("expansions").Int(m.expansions);
  w.Key("outcome").String(std::string(OutcomeName(m.outcome)));
  w.Key("followed").Bool(Followed(m.outcome));
  w.Key("halted").Bool(m.halted);
  w.Key("guard_fired").Bool(m.guard_fired);
  w.Key("motion_cap").Bool(m.motion_cap);
  w.Key("overshoot").Bool(m.overshoot);
  w.Key("end_distance_m").Number(m.end_distance_m);
  w.Key("diverged").Bool(m.diverged);
  w.Key("reanchors").Int(m.reanchors);
  w.Key("label_mismatch_frames").Int(m.label_mismatch_frames);
  // A path as [[x_m, z_m], ...] on the floor.
  auto points = [&w](const std::vector<glm::dvec2>& path) {
    w.BeginArray();
    for (const glm::dvec2& q : path) {
      w.BeginArray();
      w.Number(q.x);
      w.Number(q.y);
      w.EndArray();
    }
    w.EndArray();
  };
  if (!m.path_points.empty()) {
    // The drawn path, which the path numbers are measured against.
    w.Key("path_length_m").Number(m.path_length_m);
    w.Key("path_xz_m");
    points(m.path_points);
  }
  if (!m.followed_path_points.empty()) {
    // The walkable path the search followed.
    w.Key("followed_path_length_m").Number(m.followed_path_length_m);
    w.Key("followed_path_xz_m");
    points(m.followed_path_points);
  }
  w.EndObject();
  return w.str();
}

}  // namespace motiongraph
