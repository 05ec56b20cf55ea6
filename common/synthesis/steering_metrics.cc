// Response and continuity of steering output (see steering_metrics.h).
#include "common/synthesis/steering_metrics.h"

#include <algorithm>
#include <cmath>

#include "common/base/order_statistics.h"
#include "common/motion/kinematics.h"
#include "common/motion/rotation.h"

namespace motiongraph {
namespace {

double Wrap(double a) { return std::remainder(a, 2.0 * kPi); }

// The direction an input asks for (facing, else velocity), or false when it
// asks for none (a stop without a facing).
bool DesiredDirection(const SteerInput& in, double* angle) {
  if (in.has_facing) {
    *angle = AngleOf(in.facing);
    return true;
  }
  if (glm::length(in.velocity_m_s) < 0.2) return false;
  *angle = AngleOf(in.velocity_m_s);
  return true;
}

int FrameAt(double time_s, double fps, int frames) {
  return std::clamp(static_cast<int>(std::lround(time_s * fps)), 0,
                    std::max(0, frames - 1));
}

// Group of a pool frame: its clip for database frames, clips + transition
// index for blend frames (consecutive frames of a group follow each other).
std::vector<int> PoolGroups(const MotionGraph& g) {
  std::vector<int> group(g.num_pool_frames(), -1);
  for (int c = 0; c < static_cast<int>(g.clips().size()); ++c) {
    for (int f = g.clips()[c].begin; f < g.clips()[c].end; ++f) group[f] = c;
  }
  const int base = static_cast<int>(g.clips().size());
  for (int t = 0; t < static_cast<int>(g.transitions().size()); ++t) {
    const int b = g.transitions()[t].pool_begin;
    for (int p = 0; p < g.window_frames(); ++p) group[b + p] = base + t;
  }
  return group;
}

double RotationAngle(const glm::dquat& q) {
  const double w = std::min(1.0, std::fabs(q.w));
  return 2.0 * std::acos(w);
}

}  // namespace

std::vector<TurnResponse> TurnResponses(const SteeringSession& s,
                                        double threshold_rad,
                                        double min_change_rad,
                                        double window_s) {
  std::vector<TurnResponse> out;
  const auto hist = s.history();
  const auto events = s.inputs();
  const double fps = s.frame_rate_hz();
  const int n = static_cast<int>(hist.size());
  const double forward = s.database().forward_angle();
  for (std::size_t i = 1; i < events.size(); ++i) {
    double before = 0, after = 0;
    if (!DesiredDirection(events[i - 1].input, &before) ||
        !DesiredDirection(events[i].input, &after)) {
      continue;
    }
    TurnResponse r;
    r.time_s = events[i].time_s;
    r.change_rad = Wrap(after - before);
    if (std::fabs(r.change_rad) < min_change_rad) continue;
    const int f0 = FrameAt(r.time_s, fps, n);
    const double h0 = hist[f0].root_heading_rad;
    // Towards the new direction; a reversal may turn either way.
    const double need = Wrap(after - (h0 + forward));
    const double sign = need >= 0 ? 1.0 : -1.0;
    const bool either = std::fabs(need) > 170 * kDegToRad;
    double end_s = r.time_s + window_s;
    if (i + 1 < events.size()) end_s = std::min(end_s, events[i + 1].time_s);
    const int end = std::min(n, FrameAt(end_s, fps, n) + 1);
    // Frames generated before the input (the lead) were planned without it.
    for (int f = std::max(f0 + 1, events[i].first_frame); f < end; ++f) {
      const double turned = hist[f].root_heading_rad - h0;
      if ((either ? std::fabs(turned) : sign * turned) >= threshold_rad) {
        r.latency_s = f / fps - r.time_s;
        break;
      }
    }
    out.push_back(r);
  }
  return out;
}

std::vector<double> RootSpeeds(const SteeringSession& s) {
  const auto hist = s.history();
  const int n = static_cast<int>(hist.size());
  const double fps = s.frame_rate_hz();
  const int h =
      std::max(1, static_cast<int>(std::lround(0.5 * kSpeedWindowS * fps)));
  std::vector<double> speed(n, 0.0);
  for (int f = 0; f < n; ++f) {
    const int a = std::max(0, f - h), b = std::min(n - 1, f + h);
    if (b > a) {
      speed[f] = glm::length(hist[b].root_xz - hist[a].root_xz) * fps / (b - a);
    }
  }
  return speed;
}

std::vector<SpeedResponse> SpeedResponses(const SteeringSession& s,
                                          double min_change_m_s) {
  std::vector<SpeedResponse> out;
  const auto events = s.inputs();
  const double fps = s.frame_rate_hz();
  const std::vector<double> speed = RootSpeeds(s);
  const int n = static_cast<int>(speed.size());
  for (std::size_t i = 1; i < events.size(); ++i) {
    const double v_prev = glm::length(events[i - 1].input.velocity_m_s);
    SpeedResponse r;
    r.time_s = events[i].time_s;
    r.desired_m_s = glm::length(events[i].input.velocity_m_s);
    if (std::fabs(r.desired_m_s - v_prev) < min_change_m_s) continue;
    const int f0 = FrameAt(r.time_s, fps, n);
    double next_s = i + 1 < events.size() ? events[i + 1].time_s : n / fps;
    const int a = FrameAt(std::min(r.time_s + 1.0, next_s - 0.5), fps, n);
    const int b = FrameAt(std::min(r.time_s + 2.0, next_s), fps, n);
    if (b <= a || a <= f0) continue;  // Not enough motion to settle.
    double sum = 0;
    for (int f = a; f < b; ++f) sum += speed[f];
    r.from_m_s = speed[f0];
    r.settled_m_s = sum / (b - a);
    const double change = r.settled_m_s - r.from_m_s;
    for (int f = f0; f < b; ++f) {
      if ((speed[f] - r.from_m_s) * (change >= 0 ? 1 : -1) >=
          0.9 * std::fabs(change)) {
        r.latency_s = f / fps - r.time_s;
        break;
      }
    }
    out.push_back(r);
  }
  return out;
}

SteerContinuity MeasureContinuity(const SteeringSession& s,
                                  const Clip& motion) {
  const SteeringDatabase& db = s.database();
  const MotionGraph& g = db.graph();
  const Skeleton& sk = g.skeleton();
  const int nj = g.num_joints();
  std::vector<glm::vec3> a(nj), b(nj);
  std::vector<glm::quat> ra(nj), rb(nj);
  auto fk = [&](int f, std::vector<glm::vec3>& p, std::vector<glm::quat>& r) {
    ForwardKinematics(sk.parents(), sk.offsets(), g.root_positions()[f],
                      g.rotations(f), p, r);
  };
  SteerContinuity c;
  // The source's own frame-to-frame motion.
  std::vector<std::vector<double>> steps(nj + 1);
  const auto labels = s.labels();
  for (int f = 0; f + 1 < db.num_frames(); ++f) {
    if (!db.HasNext(f) || std::find(labels.begin(), labels.end(),
                                    db.label_of(f)) == labels.end()) {
      continue;
    }
    fk(f, a, ra);
    fk(f + 1, b, rb);
    for (int j = 0; j < nj; ++j) steps[j].push_back(glm::length(b[j] - a[j]));
    steps[nj].push_back(
        RotationAngle(glm::dquat(rb[0]) * glm::inverse(glm::dquat(ra[0]))));
  }
  c.source_p99.resize(nj + 1);
  for (int j = 0; j <= nj; ++j) {
    c.source_p99[j] = std::max(1e-6, Percentile(steps[j], 99));
  }
  // The output's.
  const int n = std::min(motion.num_frames(), s.num_frames());
  std::vector<glm::vec3> out(static_cast<std::size_t>(n) * nj);
  ForwardKinematicsClip(sk, motion, out);
  const std::vector<int> group = PoolGroups(g);
  const FootContacts& contacts = db.prepared().contacts;
  const auto hist = s.history();
  long long above = 0, total = 0, contact_frames = 0, skates = 0;
  double slide_sum = 0;
  // The step a source makes at pool frame `src` (into it from its
  // predecessor in the same clip or blend, else out of it), turned onto the
  // output's placement: per joint position steps and the root rotation step.
  std::vector<glm::dvec3> step_old(nj), step_new(nj);
  glm::dquat rot_old, rot_new;
  auto source_step = [&](int src, double turn, bool into,
                         std::vector<glm::dvec3>& step, glm::dquat& rot) {
    int from = -1, to = -1;
    const bool has_prev = src > 0 && group[src - 1] == group[src];
    const bool has_next =
        src + 1 < g.num_pool_frames() && group[src + 1] == group[src];
    if (into && has_prev) {
      from = src - 1, to = src;
    } else if (has_next) {
      from = src, to = src + 1;
    } else if (has_prev) {
      from = src - 1, to = src;
    }
    if (from < 0) {
      std::fill(step.begin(), step.end(), glm::dvec3(0.0));
      rot = glm::dquat(1, 0, 0, 0);
      return;
    }
    fk(from, a, ra);
    fk(to, b, rb);
    for (int j = 0; j < nj; ++j) {
      const glm::dvec3 d(b[j] - a[j]);
      const glm::dvec2 xz = Rotate(turn, glm::dvec2(d.x, d.z));
      step[j] = glm::dvec3(xz.x, d.y, xz.y);
    }
    const glm::dquat q_turn = AxisAngleQuat(Axis::kY, turn);
    rot = q_turn * glm::dquat(rb[0]) * glm::inverse(glm::dquat(ra[0])) *
          glm::inverse(q_turn);
  };
  for (int f = 1; f < n; ++f) {
    const int src = hist[f].pool_frame;
    // The motion played at f - 1 carried on, and the motion played at f.
    source_step(hist[f - 1].pool_frame, hist[f - 1].turn_rad, false, step_old,
                rot_old);
    source_step(src, hist[f].turn_rad, true, step_new, rot_new);
    for (int j = 0; j <= nj; ++j) {
      double jump = 0, raw = 0;
      if (j < nj) {
        const glm::dvec3 d_out(out[std::size_t(f) * nj + j] -
                               out[std::size_t(f - 1) * nj + j]);
        jump = std::min(glm::length(d_out - step_old[j]),
                        glm::length(d_out - step_new[j]));
        raw = glm::length(d_out);
      } else {
        const glm::dquat d_out =
            glm::dquat(motion.rotations(f)[0]) *
            glm::inverse(glm::dquat(motion.rotations(f - 1)[0]));
        jump = std::min(RotationAngle(d_out * glm::inverse(rot_old)),
                        RotationAngle(d_out * glm::inverse(rot_new)));
        raw = RotationAngle(d_out);
      }
      const double ratio = jump / c.source_p99[j];
      if (ratio > c.max_jump_ratio) {
        c.max_jump_ratio = ratio;
        c.worst_joint = j;
        c.worst_frame = f;
        c.worst_jump = jump;
      }
      c.max_motion_ratio = std::max(c.max_motion_ratio, raw / c.source_p99[j]);
      above += raw > c.source_p99[j];
      ++total;
    }
    for (std::size_t k = 0; k < contacts.points().size(); ++k) {
      if (!contacts.contact(src, static_cast<int>(k))) continue;
      const int j = contacts.points()[k].joint;
      const glm::vec3 d =
          out[std::size_t(f) * nj + j] - out[std::size_t(f - 1) * nj + j];
      const double slide = std::hypot(d.x, d.z);
      slide_sum += slide;
      ++contact_frames;
      skates += slide * g.frame_rate_hz() > kSkateSpeedMps;
    }
  }
  c.share_above_p99 = total > 0 ? double(above) / total : 0;
  c.mean_slide_per_contact_m =
      contact_frames > 0 ? slide_sum / contact_frames : 0;
  c.skate_ratio = contact_frames > 0 ? double(skates) / contact_frames : 0;
  return c;
}

}  // namespace motiongraph
