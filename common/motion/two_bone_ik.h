// Analytic two-bone inverse kinematics for a hip -> knee -> ankle chain.
//
// World space, metres; quaternions are glm::quat (w, x, y, z), unit, acting on
// column vectors. The solve is two rotations:
//  1. the knee bends (or straightens) in the plane of thigh and shin — about
//     the knee's hinge axis for a leg whose thigh and shin lie in the plane
//     of the hinge, as in CMU's skeletons — until |ankle − hip| equals the
//     wanted reach (law of cosines);
//  2. the hip swings the whole leg by the smallest rotation taking the new
//     hip->ankle direction onto hip->target.
// The reach is clamped to [|l1 − l2| + ε, max_reach_m]: a target further away
// than max_reach_m is not reached (the caller moves the root instead of
// stretching the leg), and MaxLegReach gives a reach that keeps the knee bent.
#ifndef MOTIONGRAPH_COMMON_MOTION_TWO_BONE_IK_H_
#define MOTIONGRAPH_COMMON_MOTION_TWO_BONE_IK_H_

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <span>

namespace motiongraph {

// Hip-to-ankle distance of a chain with thigh l1 and shin l2 (metres) whose
// knee is bent by `min_bend_rad` from straight (interior angle π −
// min_bend_rad).
float MaxLegReach(float l1_m, float l2_m, float min_bend_rad);

// How far the chain hip -> knee -> ankle bends at the knee from straight,
// radians in [0, π] (0: straight).
float KneeBendRad(const glm::vec3& hip, const glm::vec3& knee,
                  const glm::vec3& ankle);

// Below this bend from straight (radians, 5 degrees) SolveTwoBoneIk bends the
// knee towards the hint's side rather than the chain's own: on subject 16 the
// source knee rests at exactly 0 in some stance frames, where the chain's own
// side is rounding noise that flips from frame to frame (a knee bent forwards
// in one frame and backwards in the next).
inline constexpr float kHintBendRad = 0.0872665f;

// World rotations that move the ankle of (hip, knee, ankle) onto `target`: the
// knee's world rotation becomes hip_delta · knee_delta · (old), the hip's
// hip_delta · (old). The knee bends in the plane of thigh and shin, to the
// side the shin leaves the thigh's line; `bend_hint` is a bend normal
// ((ankle − hip) × (knee − hip) of the chain bent the usual way; e.g. from a
// frame where it was clearly bent) whose side takes over linearly as the
// chain straightens below kHintBendRad, and entirely when it is straight or
// bent the other way by less than that. A hint along the thigh is ignored.
struct TwoBoneIkSolution {
  glm::quat hip_delta{1.0f, 0.0f, 0.0f, 0.0f};
  glm::quat knee_delta{1.0f, 0.0f, 0.0f, 0.0f};
  // Where the ankle ends up (equal to target when it was within reach).
  glm::vec3 ankle{0.0f};
};
TwoBoneIkSolution SolveTwoBoneIk(const glm::vec3& hip, const glm::vec3& knee,
                                 const glm::vec3& ankle,
                                 const glm::vec3& target, float max_reach_m,
                                 const glm::vec3& bend_hint);

// Joints of one chain and the foot below it, as skeleton indices.
struct LegJoints {
  int hip = 0;
  int knee = 0;
  int ankle = 0;
};

// Applies a solution to one frame's local rotations (`local`, one per joint)
// given that frame's global rotations before the change (`global`, from
// forward kinematics), and sets the ankle's local rotation so that the foot's
// world orientation becomes `foot_world` (e.g. the original one: the foot
// keeps its orientation). `parents` from the skeleton. Updates `global` for
// hip, knee and ankle (not their descendants). Does not allocate.
void ApplyTwoBoneIk(std::span<const int> parents, const LegJoints& leg,
                    const TwoBoneIkSolution& solution,
                    const glm::quat& foot_world, std::span<glm::quat> local,
                    std::span<glm::quat> global);

// The smallest rotation taking direction `from` onto direction `to` (neither
// needs to be unit; identity for a zero vector).
glm::quat RotationBetween(const glm::vec3& from, const glm::vec3& to);

}  // namespace motiongraph

#endif  // MOTIONGRAPH_COMMON_MOTION_TWO_BONE_IK_H_
