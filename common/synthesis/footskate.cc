// Streaming footskate cleanup (see footskate.h).
#include "common/synthesis/footskate.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <ctime>
#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>

#include "common/motion/kinematics.h"
#include "common/motion/two_bone_ik.h"
#include "common/synthesis/joint_speeds.h"

namespace motiongraph {
namespace {

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int AtLeastOneFrame(double seconds, double fps) {
  return std::max(1, static_cast<int>(std::lround(seconds * fps)));
}

float Smoothstep(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}

}  // namespace

int FootskateDelayFrames(const FootskateOptions& o, double fps) {
  return AtLeastOneFrame(o.fade_in_s, fps) + AtLeastOneFrame(o.target_s, fps) -
         1;
}

FootskateCleaner::FootskateCleaner(const Skeleton& skeleton,
                                   std::vector<ContactPoint> points,
                                   std::vector<FootLeg> legs, double fps,
                                   const FootskateOptions& options,
                                   std::vector<float> speed_limits_rad_s)
    : skeleton_(skeleton),
      points_(std::move(points)),
      legs_(std::move(legs)),
      fps_(fps),
      options_(options),
      speed_limits_rad_s_(std::move(speed_limits_rad_s)) {
  assert(points_.size() <= 32 && fps > 0);
  assert(speed_limits_rad_s_.empty() ||
         speed_limits_rad_s_.size() ==
             static_cast<std::size_t>(skeleton.num_joints()));
  fade_in_ = AtLeastOneFrame(options.fade_in_s, fps);
  fade_out_ = AtLeastOneFrame(options.fade_out_s, fps);
  target_frames_ = AtLeastOneFrame(options.target_s, fps);
  shift_decay_ = static_cast<float>(
      options.root_shift_halflife_s > 0
          ? std::exp2(-1.0 / (options.root_shift_halflife_s * fps))
          : 0.0);
  delay_ = FootskateDelayFrames(options, fps);
  merge_gap_ =
      std::min(AtLeastOneFrame(FootContactParams{}.min_gap_s, fps), delay_ + 1);
  const int nl = static_cast<int>(legs_.size());
  ankle_point_.assign(nl, -1);
  toe_point_.assign(nl, -1);
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const ContactPoint& p = points_[i];
    (p.kind == ContactKind::kAnkle ? ankle_point_ : toe_point_)[p.leg] =
        static_cast<int>(i);
  }
  const auto offsets = skeleton.offsets();
  for (const FootLeg& leg : legs_) {
    max_reach_m_.push_back(MaxLegReach(glm::length(offsets[leg.knee]),
                                       glm::length(offsets[leg.ankle]),
                                       options.min_knee_bend_rad));
    foot_length_m_.push_back(leg.toe >= 0 ? glm::length(offsets[leg.toe])
                                          : 0.0f);
    // No hint until a clearly bent frame is seen: the chain's own side.
    bend_local_.push_back(glm::vec3(0.0f));
  }
  previous_foot_.assign(legs_.size(), glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  previous_raw_foot_ = previous_foot_;
  previous_bend_.assign(legs_.size(), -1.0f);
  plants_.resize(points_.size());
  first_pending_.assign(points_.size(), 0);
  const int nj = skeleton.num_joints();
  previous_correction_.assign(nj, glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  pos_.resize(nj);
  local_.resize(nj);
  global_.resize(nj);
  stats_.max_correction_speed_rad_s.assign(nj, 0.0f);
}

void FootskateCleaner::Observe(const Clip& raw,
                               std::span<const std::uint32_t> contacts, int f) {
  ForwardKinematics(skeleton_.parents(), skeleton_.offsets(),
                    raw.root_positions[f], raw.rotations(f), pos_, global_);
  for (std::size_t i = 0; i < points_.size(); ++i) {
    point_positions_.push_back(pos_[points_[i].joint]);
    const bool on = (contacts[f] >> i) & 1u;
    std::vector<Plant>& plants = plants_[i];
    const bool open = !plants.empty() && plants.back().end < 0;
    if (on && !open) {
      // A gap shorter than the detector's (where a transition switches
      // sources) does not end the plant.
      // (The gap's frames are not final yet: merge_gap_ <= delay_ + 1.)
      Plant* last = plants.empty() ? nullptr : &plants.back();
      if (last != nullptr && f - last->end < merge_gap_) {
        last->end = -1;
      } else {
        plants.push_back(Plant{f, -1, false, glm::vec3(0.0f)});
      }
    }
    if (!on && open) plants.back().end = f;
  }
}

float FootskateCleaner::Weight(const Plant& p, int f) const {
  if (f < p.begin) {
    return Smoothstep((f - (p.begin - fade_in_ - 1)) /
                      static_cast<float>(fade_in_ + 1));
  }
  if (p.end < 0 || f < p.end) return 1.0f;
  return Smoothstep((p.end + fade_out_ - f) /
                    static_cast<float>(fade_out_ + 1));
}

FootskateCleaner::Offset FootskateCleaner::OffsetAt(int point, int f) const {
  Offset o;
  if (point < 0) return o;
  const glm::vec3 raw =
      point_positions_[static_cast<std::size_t>(f) * points_.size() + point];
  // Plants are in frame order; only those within a fade of f matter. Inside
  // a plant, only that plant counts; between plants, their fades share.
  const std::vector<Plant>& plants = plants_[point];
  for (auto it = plants.rbegin(); it != plants.rend(); ++it) {
    if (it->end >= 0 && it->end + fade_out_ <= f) break;
    if (!it->has_target || it->begin - fade_in_ > f) continue;
    if (it->begin <= f && (it->end < 0 || f < it->end)) {
      o.d = it->target - raw;
      o.w = 1.0f;
      o.inside = true;
      return o;
    }
    const float w = Weight(*it, f);
    if (w <= 0) continue;
    o.d += w * (it->target - raw);
    o.w += w;
  }
  if (o.w > 1.0f) {
    o.d /= o.w;
    o.w = 1.0f;
  }
  return o;
}

const FootskateCleaner::Plant* FootskateCleaner::OverlappingLock(
    int point, const Plant& p) const {
  if (point < 0) return nullptr;
  const std::vector<Plant>& plants = plants_[point];
  for (auto it = plants.rbegin(); it != plants.rend(); ++it) {
    if (!it->has_target || it->begin > p.begin + fade_in_) continue;
    if (it->end >= 0 && it->end + fade_out_ <= p.begin) break;
    return &*it;
  }
  return nullptr;
}

void FootskateCleaner::ComputeTargets(int known, bool end) {
  const std::size_t np = points_.size();
  for (std::size_t i = 0; i < np; ++i) {
    const ContactPoint& cp = points_[i];
    // The other point of the same foot: its earlier lock shapes this one.
    const int other = cp.kind == ContactKind::kAnkle ? toe_point_[cp.leg]
                                                     : ankle_point_[cp.leg];
    std::vector<Plant>& plants = plants_[i];
    for (; first_pending_[i] < plants.size(); ++first_pending_[i]) {
      Plant& p = plants[first_pending_[i]];
      const int stop =
          std::min(p.end < 0 ? known : p.end, p.begin + target_frames_);
      const bool ready = end || p.end >= 0 || stop >= p.begin + target_frames_;
      if (!ready) break;
      glm::vec3 sum(0.0f);
      for (int f = p.begin; f < stop; ++f) {
        sum += point_positions_[static_cast<std::size_t>(f) * np + i] +
               OffsetAt(other, f).d;
      }
      p.target = sum / static_cast<float>(std::max(1, stop - p.begin));
      // Where the other point holds a lock at the same time, keep the two a
      // foot apart, so a rigid foot can hold both.
      if (const Plant* q = OverlappingLock(other, p); q != nullptr) {
        const glm::vec3 v = p.target - q->target;
        if (glm::length(v) > 1e-6f)
          p.target = q->target + foot_length_m_[cp.leg] * glm::normalize(v);
      }
      p.has_target = true;
    }
  }
}

void FootskateCleaner::Update(const Clip& raw,
                              std::span<const std::uint32_t> contacts, bool end,
                              Clip& out) {
  const double cpu0 = ThreadCpuSeconds();
  const int n = raw.num_frames();
  assert(contacts.size() >= static_cast<std::size_t>(n));
  for (; known_ < n; ++known_) {
    Observe(raw, contacts, known_);
    ComputeTargets(known_ + 1, false);
  }
  if (end) {
    for (std::vector<Plant>& plants : plants_) {
      if (!plants.empty() && plants.back().end < 0) plants.back().end = n;
    }
    ComputeTargets(n, true);
  }
  const int final_frames = end ? n : std::max(0, n - delay_);
  out.name = raw.name;
  out.frame_rate_hz = raw.frame_rate_hz;
  out.num_joints = raw.num_joints;
  for (int f = out.num_frames(); f < final_frames; ++f) CleanFrame(raw, f, out);
  stats_.frames = out.num_frames();
  stats_.cpu_s += ThreadCpuSeconds() - cpu0;
}

FootskateCleaner::LegGoal FootskateCleaner::GoalOf(int l, int f) const {
  LegGoal g;
  const FootLeg& leg = legs_[l];
  const Offset a = OffsetAt(ankle_point_[l], f);
  const Offset t = OffsetAt(toe_point_[l], f);
  g.constrained = a.w > 0 || t.w > 0;
  if (!g.constrained) return g;
  g.weight = std::max(a.w, t.w);
  const glm::vec3 raw_a = pos_[leg.ankle];
  g.reach = std::max(max_reach_m_[l], glm::length(raw_a - pos_[leg.hip]));
  g.ankle_lock = raw_a + a.d;
  g.ankle_locked = a.inside;
  if (leg.toe < 0 || t.w <= 0) {
    g.ankle = g.ankle_lock;
    return g;
  }
  const glm::vec3 raw_t = pos_[leg.toe];
  const glm::vec3 v0 = raw_t - raw_a;
  g.toe_lock = raw_t + t.d;
  g.toe_locked = t.inside;
  // Both locks: the foot turns towards the toe's full lock as the product of
  // the weights grows (its orientation is kept while only one holds).
  if (a.w > 0) {
    const glm::vec3 ta = raw_a + a.d / a.w, tt = raw_t + t.d / t.w;
    const glm::quat both = RotationBetween(v0, tt - ta);
    g.foot_turn = glm::normalize(
        glm::slerp(glm::quat(1.0f, 0.0f, 0.0f, 0.0f), both, a.w * t.w));
  }
  // The rigid foot anchored at the ankle's wanted position or at the toe's,
  // whichever lock is fuller (equal when both are full: the locks are a foot
  // apart).
  const glm::vec3 at_ankle = g.ankle_lock;
  const glm::vec3 at_toe = g.toe_lock - g.foot_turn * v0;
  const float x = a.w * (1.0f - t.w), y = t.w * (1.0f - a.w);
  float mu = x + y > 1e-6f ? x / (x + y) : 0.5f;
  // A point inside its plant wins over one between plants (whose shared
  // fades can also sum to a full weight).
  if (a.inside != t.inside) mu = a.inside ? 1.0f : 0.0f;
  g.ankle = mu * at_ankle + (1.0f - mu) * at_toe;
  g.has_toe_goal = true;
  g.toe_offset = v0;
  g.at_ankle = at_ankle;
  g.mu = mu;
  return g;
}

float FootskateCleaner::LimitFootTurn(int l, int f, LegGoal& g) const {
  const FootLeg& leg = legs_[l];
  if (f == 0 || speed_limits_rad_s_.empty() || !g.has_toe_goal ||
      (g.ankle_locked && g.toe_locked))
    return -1;
  const glm::quat raw_foot = global_[leg.ankle];
  const glm::quat wanted = glm::normalize(g.foot_turn * raw_foot);
  const float limit = std::max(
      speed_limits_rad_s_[leg.ankle],
      glm::length(AngularVelocity(previous_raw_foot_[l], raw_foot, fps_)));
  const float speed =
      glm::length(AngularVelocity(previous_foot_[l], wanted, fps_));
  if (!(limit > 0) || speed <= limit) return -1;
  glm::quat to = wanted;
  if (glm::dot(previous_foot_[l], to) < 0) to = -to;
  const glm::quat foot =
      glm::normalize(glm::slerp(previous_foot_[l], to, limit / speed));
  g.foot_turn = glm::normalize(foot * glm::inverse(raw_foot));
  const glm::vec3 unlimited = g.ankle;
  g.ankle = g.mu * g.at_ankle +
            (1.0f - g.mu) * (g.toe_lock - g.foot_turn * g.toe_offset);
  // The ankle's move for the slower turn (the fuller lock's point stays).
  return glm::length(g.ankle - unlimited);
}

void FootskateCleaner::SoftenReach(int l, LegGoal& g) const {
  const float soft = static_cast<float>(options_.soft_reach_share) *
                     max_reach_m_[l] * (1.0f - g.weight);
  if (soft <= 1e-6f) return;
  const glm::vec3 d = g.ankle - pos_[legs_[l].hip];
  const float len = glm::length(d);
  const float start = g.reach - soft;
  if (len <= start) return;
  const float softened =
      start + soft * (1.0f - std::exp(-(len - start) / soft));
  g.ankle = pos_[legs_[l].hip] + d * (softened / len);
}

float FootskateCleaner::PivotOnHeldToe(const Clip& raw, int l, int f,
                                       LegGoal& g) const {
  const FootLeg& leg = legs_[l];
  if (f == 0 || speed_limits_rad_s_.empty() || !g.has_toe_goal ||
      !g.toe_locked || g.ankle_locked || previous_bend_[l] < 0)
    return -1;
  // The bends the knee can reach this frame at its speed limit, and the
  // hip-to-ankle distances they give (d² = a² + b² + 2ab cos bend).
  const float limit =
      std::max(speed_limits_rad_s_[leg.knee],
               glm::length(AngularVelocity(raw.rotations(f - 1)[leg.knee],
                                           raw.rotations(f)[leg.knee], fps_)));
  if (!(limit > 0)) return -1;
  const float step = limit / static_cast<float>(fps_);
  const auto offsets = skeleton_.offsets();
  const float a = glm::length(offsets[leg.knee]);
  const float b = glm::length(offsets[leg.ankle]);
  const auto reach_at = [&](float bend) {
    return std::sqrt(
        std::max(0.0f, a * a + b * b + 2 * a * b * std::cos(bend)));
  };
  const float pi = glm::pi<float>();
  const float d_max =
      std::min(g.reach, reach_at(std::max(0.0f, previous_bend_[l] - step)));
  // (Never above d_max, which the reach can lower.)
  const float d_min =
      std::min(d_max, reach_at(std::min(pi, previous_bend_[l] + step)));
  const glm::vec3 hip = pos_[leg.hip];
  const float d = glm::length(g.ankle - hip);
  if (d <= d_max && d >= d_min) return -1;
  const float wanted = std::clamp(d, d_min, d_max);
  // Turn the foot about the held toe, in the plane of hip, toe and ankle,
  // until the ankle is `wanted` from the hip (law of cosines at the toe).
  const glm::vec3 h = hip - g.toe_lock;
  const glm::vec3 u = g.ankle - g.toe_lock;
  const float hl = glm::length(h), r = glm::length(u);
  if (hl < 1e-6f || r < 1e-6f) return -1;
  const float c = (hl * hl + r * r - wanted * wanted) / (2 * r * hl);
  if (c < -1.0f || c > 1.0f) return -1;
  const glm::vec3 hn = h / hl;
  const glm::vec3 e = u - glm::dot(u, hn) * hn;
  const float el = glm::length(e);
  if (el < 1e-6f) return -1;
  const glm::vec3 turned =
      r * (c * hn + std::sqrt(std::max(0.0f, 1 - c * c)) * (e / el));
  g.foot_turn = glm::normalize(RotationBetween(-u, -turned) * g.foot_turn);
  const glm::vec3 before = g.ankle;
  g.ankle = g.toe_lock + turned;
  return glm::length(g.ankle - before);
}

glm::vec3 FootskateCleaner::Riding(const glm::vec3& shift) {
  return glm::vec3(shift.x, std::max(shift.y, 0.0f), shift.z);
}

glm::vec3 FootskateCleaner::ShiftedAnkle(const LegGoal& g,
                                         const glm::vec3& shift) {
  return g.ankle + (1.0f - g.weight) * Riding(shift);
}

glm::vec3 FootskateCleaner::RootShift(const LegGoal* goals, int n,
                                      const glm::vec3& start) const {
  // Alternating projections from `start`: each leg whose wanted ankle is out
  // of reach pulls the root towards it until it is within reach. A fading
  // lock's ankle goes part of the way with the root (ShiftedAnkle), so as it
  // lets go of the foot its pull on the root fades too (the excess it sees
  // shrinks with its weight).
  glm::vec3 shift = start;
  for (int iter = 0; iter < 8; ++iter) {
    bool moved = false;
    for (int l = 0; l < n; ++l) {
      if (!goals[l].constrained) continue;
      const glm::vec3 d =
          ShiftedAnkle(goals[l], shift) - (pos_[legs_[l].hip] + shift);
      const float len = glm::length(d);
      if (len > goals[l].reach + 1e-6f) {
        // The target rides with the root by 1 − weight (Riding: not down),
        // so closing the excess takes a move of excess / weight, or of the
        // excess itself downwards.
        const glm::vec3 excess = d * (1.0f - goals[l].reach / len);
        const float w = goals[l].weight;
        const bool down = shift.y < 0 || (shift.y == 0 && excess.y < 0);
        shift += glm::vec3(excess.x / w, down ? excess.y : excess.y / w,
                           excess.z / w);
        moved = true;
      }
    }
    if (!moved) break;
  }
  return shift;
}

void FootskateCleaner::LimitFadingSpeeds(const Clip& raw, int f,
                                         const LegGoal* goals, int num_legs,
                                         const Clip& out, bool* slowed) {
  std::fill(slowed, slowed + num_legs, false);
  if (f == 0 || speed_limits_rad_s_.empty()) return;
  const auto previous = out.rotations(f - 1);
  const auto raw_previous = raw.rotations(f - 1);
  const auto raw_now = raw.rotations(f);
  for (int l = 0; l < num_legs; ++l) {
    const LegGoal& g = goals[l];
    // A full lock holds its foot exactly (the root moves instead). So a lag
    // built up while a lock fades in is closed in its first full frame, no
    // faster than without the limit (leaving such legs alone instead undid
    // most of the gain on subject 14: mean fastest joint 1.05 -> 1.09x).
    if (g.ankle_locked || g.toe_locked) continue;
    bool held = false;
    for (int j : {legs_[l].hip, legs_[l].knee, legs_[l].ankle}) {
      const float limit = std::max(
          speed_limits_rad_s_[j],
          glm::length(AngularVelocity(raw_previous[j], raw_now[j], fps_)));
      const float speed =
          glm::length(AngularVelocity(previous[j], local_[j], fps_));
      if (!(limit > 0) || speed <= limit) continue;
      const glm::quat from = previous[j];
      glm::quat to = local_[j];
      if (glm::dot(from, to) < 0) to = -to;
      local_[j] = glm::normalize(glm::slerp(from, to, limit / speed));
      held = true;
    }
    slowed[l] = held;
    stats_.speed_limited_leg_frames += held;
  }
}

void FootskateCleaner::CleanFrame(const Clip& raw, int f, Clip& out) {
  const int nj = skeleton_.num_joints();
  const auto parents = skeleton_.parents();
  const auto in = raw.rotations(f);
  std::copy(in.begin(), in.end(), local_.begin());
  glm::vec3 root = raw.root_positions[f];
  ForwardKinematics(parents, skeleton_.offsets(), root, local_, pos_, global_);

  const int nl = std::min<int>(legs_.size(), kMaxLegs);
  LegGoal goals[kMaxLegs];
  float foot_lag[kMaxLegs];
  float pivot_lag[kMaxLegs];
  std::fill(pivot_lag, pivot_lag + nl, -1.0f);
  for (int l = 0; l < nl; ++l) {
    goals[l] = GoalOf(l, f);
    foot_lag[l] = LimitFootTurn(l, f, goals[l]);
    previous_raw_foot_[l] = global_[legs_[l].ankle];
    stats_.constrained_leg_frames += goals[l].constrained;
  }
  // The previous move relaxed; below a tenth of a millimetre it is gone.
  glm::vec3 start = shift_decay_ * previous_shift_;
  if (glm::length(start) < 1e-4f) start = glm::vec3(0.0f);
  const glm::vec3 shift = RootShift(goals, nl, start);
  previous_shift_ = shift;
  if (glm::length(shift) > 0.0f) {
    root += shift;
    for (glm::vec3& p : pos_) p += shift;
    // A free foot rides with the moved root, a locked one stays; between,
    // in proportion to the lock's weight, so a lock fading in while the root
    // is moved for the other leg does not snap the foot back by the shift.
    // Riding never takes a foot down: a root lowered to bring one lock
    // within reach would push the other, swinging foot into the floor (2 cm
    // below it on the 14.1 m line, the root 7.6 cm down), so a free foot
    // keeps its height by IK, the knee bending more.
    for (int l = 0; l < nl; ++l) {
      LegGoal& g = goals[l];
      if (g.constrained) {
        g.ankle = ShiftedAnkle(g, shift);
      } else if (shift.y < 0) {
        const FootLeg& leg = legs_[l];
        g.constrained = true;
        g.weight = 0;
        g.ankle = pos_[leg.ankle] - glm::vec3(0.0f, shift.y, 0.0f);
        g.reach = std::max(max_reach_m_[l],
                           glm::length(pos_[leg.ankle] - pos_[leg.hip]));
      }
    }
    // Counted from a millimetre (the relaxing tail of a move is smaller).
    stats_.root_adjusted_frames += glm::length(shift) >= 1e-3f;
    stats_.max_root_shift_m =
        std::max<double>(stats_.max_root_shift_m, glm::length(shift));
  }
  // Two-bone IK per constrained leg; the foot keeps its orientation (turned
  // by the goal's rotation).
  for (int l = 0; l < nl; ++l) {
    const FootLeg& leg = legs_[l];
    // The knee's bend normal, in its own frame, from the last frame where
    // the source leg was clearly bent (SolveTwoBoneIk's hint).
    if (KneeBendRad(pos_[leg.hip], pos_[leg.knee], pos_[leg.ankle]) >=
        kHintBendRad) {
      const glm::vec3 n = glm::cross(pos_[leg.ankle] - pos_[leg.hip],
                                     pos_[leg.knee] - pos_[leg.hip]);
      bend_local_[l] = glm::inverse(global_[leg.knee]) * glm::normalize(n);
    }
    LegGoal& g = goals[l];
    if (!g.constrained) {
      // Where the free ankle is (the speed limit's lag is measured to it).
      g.ankle = pos_[leg.ankle];
      continue;
    }
    SoftenReach(l, g);
    pivot_lag[l] = PivotOnHeldToe(raw, l, f, g);
    const TwoBoneIkSolution s =
        SolveTwoBoneIk(pos_[leg.hip], pos_[leg.knee], pos_[leg.ankle], g.ankle,
                       g.reach, global_[leg.knee] * bend_local_[l]);
    ApplyTwoBoneIk(parents, LegJoints{leg.hip, leg.knee, leg.ankle}, s,
                   glm::normalize(g.foot_turn * global_[leg.ankle]), local_,
                   global_);
  }
  bool slowed[kMaxLegs];
  LimitFadingSpeeds(raw, f, goals, nl, out, slowed);
  for (int l = 0; l < nl; ++l) {
    foot_lag[l] = std::max(foot_lag[l], pivot_lag[l]);
    if (foot_lag[l] < 0) continue;
    stats_.speed_limited_leg_frames += !slowed[l];
    stats_.max_speed_limited_lag_m =
        std::max<double>(stats_.max_speed_limited_lag_m, foot_lag[l]);
  }
  out.root_positions.push_back(root);
  out.local_rotations.insert(out.local_rotations.end(), local_.begin(),
                             local_.end());

  // How well the targets were met, and how fast the correction turns.
  ForwardKinematics(parents, skeleton_.offsets(), root, local_, pos_, global_);
  for (int l = 0; l < nl; ++l) {
    const FootLeg& leg = legs_[l];
    previous_foot_[l] = global_[leg.ankle];
    previous_bend_[l] =
        KneeBendRad(pos_[leg.hip], pos_[leg.knee], pos_[leg.ankle]);
  }
  for (int l = 0; l < nl; ++l) {
    const LegGoal& g = goals[l];
    if (!g.constrained && !slowed[l]) continue;
    const FootLeg& leg = legs_[l];
    double& worst =
        slowed[l] ? stats_.max_speed_limited_lag_m : stats_.max_ankle_error_m;
    worst = std::max<double>(worst, glm::length(pos_[leg.ankle] - g.ankle));
    if (g.ankle_locked) {
      stats_.max_lock_error_m = std::max<double>(
          stats_.max_lock_error_m, glm::length(pos_[leg.ankle] - g.ankle_lock));
    }
    if (g.toe_locked) {
      stats_.max_lock_error_m = std::max<double>(
          stats_.max_lock_error_m, glm::length(pos_[leg.toe] - g.toe_lock));
    }
  }
  for (int j = 0; j < nj; ++j) {
    const glm::quat c = glm::normalize(local_[j] * glm::inverse(in[j]));
    const float speed =
        glm::length(AngularVelocity(previous_correction_[j], c, fps_));
    if (f > 0) {
      stats_.max_correction_speed_rad_s[j] =
          std::max(stats_.max_correction_speed_rad_s[j], speed);
    }
    previous_correction_[j] = c;
  }
}

}  // namespace motiongraph
