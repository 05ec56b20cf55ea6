// How well a steering session (steering.h) answered its inputs, measured on
// its output: for the tests, the benchmark and the Steer summary.
//
// Times are motion time (frame index / frame rate, seconds), never wall time,
// so the numbers do not depend on the machine's load. An input's time is the
// motion time it was stamped with (the displayed frame when it arrived), so
// every response includes the lead the session ran ahead of the display.
//
//  - Turn response: for an input whose desired direction (facing if given,
//    else velocity) differs from the previous input's by at least
//    min_change_rad, the motion time from the input until the output root's
//    heading (YawOf of the root rotation) has turned `threshold_rad` towards
//    the new direction, measured from its heading at the input.
//  - Speed response: for an input whose speed differs from the previous one,
//    the motion time until the root's floor speed (centred over
//    kSpeedWindowS) covers 90% of the way from its speed at the input to the
//    speed it settles at (the mean over 1–2 s after the input, or up to the
//    next input).
//  - Continuity: at every output frame, the frame-to-frame motion of every
//    joint's global position (metres; joint 0 is the root) and of the root's
//    rotation (radians), minus the step the source motion itself makes there
//    (its own step in its clip or blend, turned onto the output's placement):
//    what the session added, the jump. Where the source changes (a jump or a
//    transition) either the old motion carried on or the new one counts,
//    whichever is closer, since inertialization and blends keep the old
//    motion's velocity at the switch. Compared with the source clips' own
//    99th percentile frame-to-frame motion per joint (database frames of the
//    session's labels).
#ifndef MOTIONGRAPH_COMMON_SYNTHESIS_STEERING_METRICS_H_
#define MOTIONGRAPH_COMMON_SYNTHESIS_STEERING_METRICS_H_

#include <vector>

#include "common/motion/clip.h"
#include "common/synthesis/steering.h"

namespace motiongraph {

inline constexpr double kSpeedWindowS = 0.25;

struct TurnResponse {
  double time_s = 0;      // input time
  double change_rad = 0;  // signed change of desired direction
  // Motion time to the threshold; -1 when it was not reached before the next
  // input or within the window.
  double latency_s = -1;
};

struct SpeedResponse {
  double time_s = 0;
  double desired_m_s = 0;  // the input's speed
  double from_m_s = 0;     // root speed at the input
  double settled_m_s = 0;  // root speed it settled at
  double latency_s = -1;   // to 90% of the change; -1: not reached
};

std::vector<TurnResponse> TurnResponses(const SteeringSession& session,
                                        double threshold_rad,
                                        double min_change_rad,
                                        double window_s = 2.0);
std::vector<SpeedResponse> SpeedResponses(const SteeringSession& session,
                                          double min_change_m_s = 0.3);

// Root floor speed at every output frame (m/s), centred over kSpeedWindowS.
std::vector<double> RootSpeeds(const SteeringSession& session);

struct SteerContinuity {
  // Per joint (then the root rotation last): the source's 99th percentile
  // frame-to-frame motion, metres (radians for the rotation).
  std::vector<double> source_p99;
  // Largest jump over its joint's source p99, and where.
  double max_jump_ratio = 0;
  int worst_joint = -1;  // num_joints for the root rotation
  int worst_frame = -1;
  double worst_jump = 0;
  // Raw output motion (not minus the source's): largest over its joint's
  // p99, and the share of joint-frames above their p99 (the source itself
  // has 1% by definition).
  double max_motion_ratio = 0;
  double share_above_p99 = 0;
  // Foot sliding as metrics.h defines it (contacts of the source frame):
  // mean slide per contact joint-frame (metres) and the share sliding faster
  // than kSkateSpeedMps (metrics.h).
  double mean_slide_per_contact_m = 0;
  double skate_ratio = 0;
};

// `motion` holds the session's frames [0, session.num_frames()).
SteerContinuity MeasureContinuity(const SteeringSession& session,
                                  const Clip& motion);

}  // namespace motiongraph

#endif  // MOTIONGRAPH_COMMON_SYNTHESIS_STEERING_METRICS_H_
