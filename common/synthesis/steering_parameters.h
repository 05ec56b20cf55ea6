// The user-facing numbers of a steering session (steering.h), each defined
// once: default, accepted range and unit. The server checks SteerRequest
// options against these ranges, the desktop client and the Python example read
// their defaults from here (through the proto's documented defaults), and the
// benchmarks sweep them, so none can drift apart. Same NumericParameter as the
// path search's (search_parameters.h).
//
// Values are in the parameter's unit (seconds or metres per second); the proto
// field of each is its `name` (SteerOptions in motiongraph.proto).
#ifndef MOTIONGRAPH_COMMON_SYNTHESIS_STEERING_PARAMETERS_H_
#define MOTIONGRAPH_COMMON_SYNTHESIS_STEERING_PARAMETERS_H_

#include "common/synthesis/search_parameters.h"

namespace motiongraph::steering_parameters {

// Motion generated ahead of the displayed frame. An input can only change
// frames not yet generated, so this is a floor on the response time; below
// one frame at 30 Hz nothing could be generated in advance. The issue caps it
// at 0.2 s.
inline constexpr NumericParameter kLead{
    "lead_s", "--lead", "s",  0.1,
    0.0,      0.2,      true, "Motion generated ahead of the displayed frame"};

// Halflife of the critically damped spring that predicts the desired
// trajectory from the current motion towards the input velocity and facing.
// Holden's Motion-Matching demo uses 0.27 s. Measured with steer_bench on
// four graphs (walk-run mirrored and not, all of subject 16, eight BVH
// takes), 0.15 s turns the root 10° towards a new direction one to four frames
// sooner at the 95th percentile than 0.27 s and up to two sooner than 0.2 s,
// with the same largest jump; 0.1 s is no faster on most and makes the raw
// motion jerkier (README, "Driving the character live").
inline constexpr NumericParameter kTrajectoryHalflife{
    "trajectory_halflife_s",
    "--trajectory-halflife",
    "s",
    0.15,
    0.02,
    2.0,
    false,
    "Halflife of the spring predicting the desired trajectory"};

// Halflife of the spring that hides a motion-matching jump (inertialization):
// the pose offset at a jump halves in this time.
inline constexpr NumericParameter kInertializationHalflife{
    "inertialization_halflife_s",
    "--inertialization-halflife",
    "s",
    0.1,
    0.01,
    1.0,
    false,
    "Halflife of the inertialization hiding a jump"};

// Motion between two searches while the input is unchanged (an input change
// searches at once).
inline constexpr NumericParameter kSearchInterval{
    "search_interval_s",
    "--search-interval",
    "s",
    0.1,
    0.0,
    2.0,
    true,
    "Motion between two searches while the input is unchanged"};

// Look-ahead of the re-rooted branch and bound (planner BRANCH_AND_BOUND).
inline constexpr NumericParameter kPlanHorizon{
    "plan_horizon_s",
    "--plan-horizon",
    "s",
    1.0,
    0.2,
    2.0,
    false,
    "Look-ahead of the re-rooted branch and bound"};

// Largest desired floor speed an input may ask for. Faster than any human
// runs (the record is about 12.4 m/s); beyond it the input is a client bug.
inline constexpr NumericParameter kMaxSpeed{
    "speed_m_s", "--speed", "m/s", 0.0,
    0.0,         15.0,      false, "Desired floor speed"};

}  // namespace motiongraph::steering_parameters

#endif  // MOTIONGRAPH_COMMON_SYNTHESIS_STEERING_PARAMETERS_H_
