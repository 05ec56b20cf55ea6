// Two-bone IK (see two_bone_ik.h).
#include "common/motion/two_bone_ik.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace motiongraph {
namespace {

glm::quat AngleAxis(float angle_rad, const glm::vec3& unit_axis) {
  const float h = 0.5f * angle_rad;
  const float s = std::sin(h);
  return glm::quat(std::cos(h), s * unit_axis.x, s * unit_axis.y,
                   s * unit_axis.z);
}

}  // namespace

float MaxLegReach(float l1, float l2, float min_bend_rad) {
  // Interior knee angle π − bend: reach² = l1² + l2² + 2 l1 l2 cos(bend).
  const float r2 = l1 * l1 + l2 * l2 + 2.0f * l1 * l2 * std::cos(min_bend_rad);
  return std::sqrt(std::max(0.0f, r2));
}

glm::quat RotationBetween(const glm::vec3& from, const glm::vec3& to) {
  const float lf = glm::length(from), lt = glm::length(to);
  if (lf <= 0 || lt <= 0) return glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  const glm::vec3 f = from / lf, t = to / lt;
  const float d = glm::dot(f, t);
  if (d < -1.0f + 1e-6f) {
    // Opposite: half a turn about any axis perpendicular to `from`.
    glm::vec3 axis = glm::cross(f, glm::vec3(1.0f, 0.0f, 0.0f));
    if (glm::length(axis) < 1e-3f)
      axis = glm::cross(f, glm::vec3(0.0f, 1.0f, 0.0f));
    return AngleAxis(3.14159265f, glm::normalize(axis));
  }
  const glm::vec3 c = glm::cross(f, t);
  return glm::normalize(glm::quat(1.0f + d, c.x, c.y, c.z));
}

float KneeBendRad(const glm::vec3& hip, const glm::vec3& knee,
                  const glm::vec3& ankle) {
  const glm::vec3 thigh = knee - hip, shin = ankle - knee;
  return std::atan2(glm::length(glm::cross(thigh, shin)),
                    glm::dot(thigh, shin));
}

TwoBoneIkSolution SolveTwoBoneIk(const glm::vec3& hip, const glm::vec3& knee,
                                 const glm::vec3& ankle,
                                 const glm::vec3& target, float max_reach_m,
                                 const glm::vec3& bend_hint) {
  TwoBoneIkSolution s;
  const float l1 = glm::length(knee - hip), l2 = glm::length(ankle - knee);
  const glm::vec3 to_target = target - hip;
  const float wanted = glm::length(to_target);
  const float lo = std::fabs(l1 - l2) + 1e-4f;
  const float hi = std::max(lo, std::min(max_reach_m, l1 + l2 - 1e-5f));
  const float reach = std::clamp(wanted, lo, hi);
  // 1. Bend the knee to the wanted reach (law of cosines), in the chain's own
  // plane, towards the side it bends to; near straight that side is noise (a
  // CMU knee at its 0° limit has none), so the hint's side takes over.
  glm::vec3 ankle_bent = ankle;
  const glm::vec3 thigh = knee - hip, shin = ankle - knee;
  if (l1 > 0 && l2 > 0) {
    const glm::vec3 t = thigh / l1;
    // Where the shin leaves the thigh's line, and how far it bends from
    // straight (radians).
    const glm::vec3 off_line = shin - glm::dot(shin, t) * t;
    const float bend = KneeBendRad(hip, knee, ankle);
    // The hint's side: the bend normal n gives the side t × n.
    glm::vec3 hint_side = glm::cross(t, bend_hint);
    const bool has_hint = glm::length(hint_side) > 1e-6f;
    glm::vec3 side = glm::length(off_line) > 1e-9f
                         ? off_line / glm::length(off_line)
                         : glm::vec3(0.0f);
    if (has_hint && bend < kHintBendRad) {
      hint_side = glm::normalize(hint_side);
      // The chain's own side blends into the hint's as it straightens (all
      // hint when straight); bent the other way by less than kHintBendRad,
      // it is taken for noise.
      if (glm::dot(side, hint_side) > 0) {
        const float w = bend / kHintBendRad;
        side = glm::normalize(w * side + (1.0f - w) * hint_side);
      } else {
        side = hint_side;
      }
    }
    if (glm::length(side) > 0.5f) {
      // The interior angle β at the knee for the wanted reach; the shin then
      // points along −cos β · t + sin β · side.
      const float cos_beta =
          (l1 * l1 + l2 * l2 - reach * reach) / (2.0f * l1 * l2);
      const float beta = std::acos(std::clamp(cos_beta, -1.0f, 1.0f));
      const glm::vec3 dir = -std::cos(beta) * t + std::sin(beta) * side;
      s.knee_delta = RotationBetween(shin, dir);
      ankle_bent = knee + l2 * dir;
    }
  }
  // 2. Swing the leg about the hip onto the target's direction.
  if (wanted > 1e-6f)
    s.hip_delta = RotationBetween(ankle_bent - hip, to_target);
  s.ankle = hip + s.hip_delta * (ankle_bent - hip);
  return s;
}

void ApplyTwoBoneIk(std::span<const int> parents, const LegJoints& leg,
                    const TwoBoneIkSolution& s, const glm::quat& foot_world,
                    std::span<glm::quat> local, std::span<glm::quat> global) {
  const glm::quat parent = global[parents[leg.hip]];
  const glm::quat hip = glm::normalize(s.hip_delta * global[leg.hip]);
  const glm::quat knee =
      glm::normalize(s.hip_delta * s.knee_delta * global[leg.knee]);
  local[leg.hip] = glm::normalize(glm::inverse(parent) * hip);
  local[leg.knee] = glm::normalize(glm::inverse(hip) * knee);
  local[leg.ankle] = glm::normalize(glm::inverse(knee) * foot_world);
  global[leg.hip] = hip;
  global[leg.knee] = knee;
  global[leg.ankle] = foot_world;
}

}  // namespace motiongraph
