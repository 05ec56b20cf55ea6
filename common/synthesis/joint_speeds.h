// Joint rotation speeds and velocity jumps of motion, and their distribution
// over a graph's source clips (the yardstick for "no pop").
//
// The angular velocity of joint j between frames f−1 and f is ω = log(q_f ·
// q_{f−1}⁻¹) · fps (rad/s, the joint's parent frame; q its local rotation);
// its rotation speed is |ω|. The velocity jump at frame f is |ω_f − ω_{f−1}|
// (rad/s, one frame apart: it grows with the frame rate, so compare numbers at
// one rate). Joints that never rotate in the source (end sites, joints
// without degrees of freedom) have a 99th percentile of 0 and are left out of
// ratios.
#ifndef MOTIONGRAPH_COMMON_SYNTHESIS_JOINT_SPEEDS_H_
#define MOTIONGRAPH_COMMON_SYNTHESIS_JOINT_SPEEDS_H_

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "common/graph/motion_graph.h"

namespace motiongraph {

// log(q1 · q0⁻¹) · fps, shortest arc (rad/s).
glm::vec3 AngularVelocity(const glm::quat& q0, const glm::quat& q1, double fps);

struct SourceMotionStats {
  // Per joint: the 99th percentile of its rotation speed over consecutive
  // frames of the source clips, rad/s (0 for joints that never rotate).
  std::vector<float> rotation_speed_p99_rad_s;
  // Per joint: the fastest it ever rotates in the source clips, rad/s. A
  // pop is a joint rotating faster than its own source ever does (the p99
  // alone is exceeded by the source itself on 1% of frames, by up to 1.6x at
  // the knees and 16x at the thumbs of subject 16).
  std::vector<float> rotation_speed_max_rad_s;
  // Share of rotating joint-frames of the source above their joint's p99
  // (about 1% by definition): the yardstick for the same share of
  // synthesized motion (SynthesisMetrics::rotation_spike_share).
  double rotation_spike_share = 0;
  // The 99th percentile of the velocity jump over every rotating joint and
  // frame of the source clips, rad/s.
  double velocity_jump_p99_rad_s = 0;
};

// Over the graph's database frames, clip by clip. O(frames × joints).
SourceMotionStats ComputeSourceMotionStats(const MotionGraph& graph);

}  // namespace motiongraph

#endif  // MOTIONGRAPH_COMMON_SYNTHESIS_JOINT_SPEEDS_H_
