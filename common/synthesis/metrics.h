// Quality and cost metrics of a synthesis (seed §4.1 plus ours),
// machine-readable.
//
// Path error: the search's error Σ_f ‖r_f − P(s_f)‖² (m²) — the seed's Total
// Path Error — its mean per frame (Average Path Error per Frame, m²), and the
// RMS and largest deviation (m).
//
// Feet. Contacts are decided on the *source* motion, where the feet are known
// to be planted, at build time (foot_contacts.h: ankle and toe of each leg,
// stored in the graph); a transition frame takes the contacts of its dominant
// source (α ≥ 0.5: the clip it leaves, else the one it enters), and every
// output frame those of the graph frame it was played from. A contact frame of
// a point is an output frame f ≥ 1 where it is planted at f − 1 and at f; its
// slide is the point's horizontal displacement in the *synthesised* motion
// from f − 1 to f (metres per frame at the graph's frame rate). Reported: the
// mean slide per contact frame (planted-foot drift), the same as a speed
// (m/s, frame-rate independent) and its largest value; the skate ratio =
// share of contact frames sliding faster than kSkateSpeedMps (the speed above
// which the detector lets a foot go: a foot that fast is not planted); and the
// seed's Average Footslide per Transition Frame = Σ slides over frames played
// from transitions (contact at f) / number of those frames, metres.
//
// Smoothness. Joint rotation speeds and velocity jumps (joint_speeds.h)
// against the source clips' 99th percentiles: the largest rotation speed of any
// joint over its own source 99th percentile, the share of joint-frames above
// it (the source itself has 1%), and the largest and 99th-percentile velocity
// jump over frames in and next to transitions (rad/s).
//
// Cleanup (footskate.h), when it ran: IK target errors, root moves, the
// correction's own rotation speed over the source 99th percentile, its CPU
// time and delay.
#ifndef MOTIONGRAPH_COMMON_SYNTHESIS_METRICS_H_
#define MOTIONGRAPH_COMMON_SYNTHESIS_METRICS_H_

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/graph/motion_graph.h"
#include "common/motion/clip.h"
#include "common/motion/foot_contacts.h"
#include "common/synthesis/joint_speeds.h"
#include "common/synthesis/outcome.h"
#include "common/synthesis/path.h"
#include "common/synthesis/walk.h"

namespace motiongraph {

// A contact point sliding faster than this is skating, m/s: the contact
// detector's exit speed (FootContactParams).
inline constexpr double kSkateSpeedMps = FootContactParams{}.exit_speed_m_s;

// Contact flags of every pool frame and contact point, from the contacts the
// graph stores for its database frames (transition frames from their dominant
// source). Bit i of mask(f) is points()[i].
class FootContacts {
 public:
  static FootContacts FromGraph(const MotionGraph& graph);
  std::span<const ContactPoint> points() const { return points_; }
  // Legs of the points, indexed by ContactPoint::leg.
  std::span<const FootLeg> legs() const { return legs_; }
  std::uint32_t mask(int pool_frame) const { return masks_[pool_frame]; }
  bool contact(int pool_frame, int point) const {
    return ((masks_[pool_frame] >> point) & 1u) != 0;
  }

 private:
  std::vector<ContactPoint> points_;
  std::vector<FootLeg> legs_;
  std::vector<std::uint32_t> masks_;
};

struct SynthesisMetrics {
  int frames = 0;
  double frame_rate_hz = 0;
  double duration_s = 0;
  double total_path_error_m2 = 0;
  double mean_path_error_m2 = 0;  // per frame
  double rms_deviation_m =
      0;  // sqrt of the mean path error per frame (arc-length matched)
  double max_deviation_m = 0;
  // Cross-track: distance from the root to the nearest point of the path,
  // whatever the timing (how far the character strays from the drawn line). RMS
  // and largest, metres.
  double rms_cross_track_m = 0;
  double max_cross_track_m = 0;
  // The other way round (path synthesis): how far the path gets from the
  // root's track when both are traced in order, metres (MaxPathMissM, the
  // path's last halt radius left out: a walk may halt anywhere within it of
  // the end): how much of the path the walk left out (a corner cut, a loop,
  // an out-and-back spike or a retraced stretch skipped, an unfinished end).
  double max_path_miss_m = 0;
  // The follow tolerance the outcome was judged with (path synthesis;
  // FollowToleranceFor: the request's, or a third of a small drawing's size
  // but no less than its walkable version may leave out, nor more than half
  // its size), metres.
  double follow_tolerance_m = 0;
  int transitions_used = 0;
  int transition_frames = 0;
  double avg_footslide_per_transition_frame_m = 0;
  // Planted-foot drift: mean slide per contact frame (m per frame), as a
  // speed (m/s) and the largest slide speed (m/s).
  double mean_slide_per_contact_m = 0;
  double planted_drift_m_s = 0;
  double max_planted_speed_m_s = 0;
  int contact_joint_frames = 0;
  // Share of contact frames sliding faster than kSkateSpeedMps, [0, 1].
  double skate_ratio = 0;
  // Rotation speeds against the source's per-joint 99th percentile (0 when
  // the caller gave no source statistics).
  double max_rotation_speed_ratio = 0;
  double rotation_spike_share = 0;
  // The share of the source clips' own joint-frames above their p99 (about
  // 1%), and the largest rotation speed over that joint's fastest in the
  // source (above 1: a joint turns faster than the database ever does, a
  // pop) with the joint: its index in the skeleton (end sites counted; -1
  // without source statistics) and its name.
  double source_rotation_spike_share = 0;
  double max_rotation_speed_over_source_max = 0;
  int fastest_joint = -1;
  std::string fastest_joint_name;
  // Velocity jumps in and next to transitions, and the source's 99th
  // percentile (rad/s).
  double max_transition_jump_rad_s = 0;
  double transition_jump_p99_rad_s = 0;
  double source_jump_p99_rad_s = 0;
  // How transitions were played ("linear" / "inertialized").
  std::string transition_blend = "linear";
  // Footskate cleanup (zeros when it did not run).
  bool cleanup = false;
  int ik_constrained_leg_frames = 0;
  double ik_max_ankle_error_m = 0;
  double ik_max_lock_error_m = 0;
  // Leg-frames the cleanup's speed limits slowed (a hip, knee or ankle of a
  // leg without a full lock held to its source fastest, or the turn of a
  // foot one lock holds), and the largest distance they left an ankle from
  // where it would have been (metres).
  int speed_limited_leg_frames = 0;
  double max_speed_limited_lag_m = 0;
  int root_adjusted_frames = 0;
  double max_root_shift_m = 0;
  double max_correction_speed_ratio = 0;
  double cleanup_cpu_s = 0;
  double cleanup_cpu_ms_per_motion_s = 0;
  // Frames (and seconds) a frame waited for cleanup before it was final.
  int cleanup_delay_frames = 0;
  double cleanup_delay_s = 0;
  // Search cost (filled by the caller from the SearchResult; zero for random
  // walks).
  double cpu_s = 0;
  double cpu_s_per_motion_s = 0;
  double first_chunk_cpu_s = 0;
  double first_chunk_wall_s = 0;
  long long expansions = 0;
  bool halted = false;
  bool guard_fired = false;
  bool motion_cap = false;
  // Ended past the path's length, off its end.
  bool overshoot = false;
  // Last tracked root to the path's end (m).
  double end_distance_m = 0;
  // The search ended the walk because it stayed off the path
  // (SearchResult::diverged), and how often it re-anchored its arc reference.
  bool diverged = false;
  int reanchors = 0;
  // Frames of another kind than the path asked for (SearchOptions::
  // path_labels; 0 without labels).
  int label_mismatch_frames = 0;
  // How the synthesis ended (outcome.h); one word in the JSON.
  Outcome outcome = Outcome::kCompleted;
  // The path the user drew, which every path number above is measured
  // against (resampled, then thinned to about 5 cm; empty for random walks),
  // and its length, metres.
  std::vector<glm::dvec2> path_points;
  double path_length_m = 0;
  // The walkable path the search followed (SearchResult::followed_path: the
  // drawn path with turns tighter than SearchOptions::min_turn_radius_m
  // smoothed; the same as the drawn path where it is walkable), thinned the
  // same way, and its length, metres.
  std::vector<glm::dvec2> followed_path_points;
  double followed_path_length_m = 0;
};

// `motion` is WalkToClip(graph, walk) and `deviations` the squared deviation
// per frame (empty for walks that follow no path); `path` (may be null) gives
// the cross-track numbers.
// `source` (may be null) gives the rotation-speed ratios.
SynthesisMetrics ComputeMetrics(const MotionGraph& graph,
                                const FootContacts& contacts, const Walk& walk,
                                const Clip& motion,
                                const std::vector<double>& deviations,
                                const Path* path = nullptr,
                                const SourceMotionStats* source = nullptr);

// How far `path`, up to `end_m` before its end, gets from the root's track
// when both are traced in order, metres: the smallest e such that every
// sample of the path can be given a step of the root's track (the segment
// between two consecutive frames of `motion`), the steps never going back in
// time, each within e of its sample (a one-sided discrete Fréchet distance).
// Nearest-point distance alone called a walk that skipped half of a drawing
// that doubles back on itself "followed": every drawn point was near some
// part of it. The path is sampled every 5 cm (coarser beyond 2,000 samples:
// every 10 cm on a 200 m path); time samples × frames.
double MaxPathMissM(const Clip& motion, const Path& path, double end_m);

// Distance from p to the nearest point of the path's polyline (metres).
double DistanceToPath(const Path& path, glm::dvec2 p);

std::string MetricsToJson(const SynthesisMetrics& m, bool pretty = true);

}  // namespace motiongraph

#endif  // MOTIONGRAPH_COMMON_SYNTHESIS_METRICS_H_
