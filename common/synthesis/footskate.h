// Footskate cleanup of synthesised motion (after Kovar, Schreiner & Gleicher,
// "Footskate Cleanup for Motion Capture Editing", SCA 2002), streaming: frames
// go in as the synthesis produces them and come out, cleaned, a bounded
// number of frames later.
//
// Constraints come from the source: an output frame's contact flags are those
// of the graph frame it was played from (FootContacts), so a plant is a run of
// output frames in which one contact point (an ankle or a toe) is planted.
// For every frame:
//  1. Targets. Each plant gets one world position: the mean of the point over
//     its first target_s seconds (plus, for a toe, the correction its ankle's
//     lock already applies there, and the other way round; two locks of one
//     foot are kept a foot apart, so a rigid foot holds both). The lock is
//     faded in over fade_in_s before the plant and out over fade_out_s after
//     it (smoothstep weights; between two plants their fades share), so it
//     never pops. Inside a plant its lock alone counts. A point's wanted
//     position is the raw position moved by the weighted target offsets.
//  2. The ankle's wanted position follows the ankle lock, or the toe lock
//     (with the foot's orientation kept) where the ankle is free; with both,
//     the foot turns by the smallest rotation that also puts the toe on its
//     lock.
//  3. Root: if a wanted ankle is further from its hip than the leg reaches
//     with the knee min_knee_bend_rad from straight (or than the original
//     pose reaches, if that is straighter), the root moves towards it by the
//     excess (both legs, a few alternating projections): the limb never
//     stretches and the knee never locks straight. Free feet ride with the
//     move except downwards (a lowered root would push a swinging foot into
//     the floor): they keep their height, the knee bending more.
//  4. Analytic two-bone IK (two_bone_ik.h) on hip-knee-ankle; the foot keeps
//     its world orientation (times the toe correction of step 2), except
//     that with speed limits a foot held by its toe alone turns about the toe
//     where keeping it would bend the knee faster than its limit.
// A frame is final once the plants that can reach it — starting up to
// fade_in_s later — have their targets: FootskateDelayFrames() frames after it
// arrives. Units: metres, seconds, radians; world frame of the motion.
#ifndef MOTIONGRAPH_COMMON_SYNTHESIS_FOOTSKATE_H_
#define MOTIONGRAPH_COMMON_SYNTHESIS_FOOTSKATE_H_

#include <cstdint>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "common/motion/clip.h"
#include "common/motion/foot_contacts.h"
#include "common/motion/skeleton.h"

namespace motiongraph {

struct FootskateOptions {
  // Locks fade in over fade_in_s before a plant (this needs look-ahead, so it
  // sets the delay) and out over fade_out_s after it (free), seconds, at
  // least one frame each.
  double fade_in_s = 0.1;
  double fade_out_s = 0.2;
  // A plant's world position: the mean over its first target_s seconds (at
  // least one frame).
  double target_s = 0.05;
  // The knee stays at least this far from straight, radians (5 degrees).
  double min_knee_bend_rad = 0.0872665;
  // The root, once moved to bring a lock within reach, relaxes back towards
  // the uncleaned root with this halflife, seconds (while every lock stays
  // within reach): a move that vanished from one frame to the next would
  // snap the hips and knees.
  double root_shift_halflife_s = 0.15;
  // A fading lock's target is softened near full extension (soft IK): past
  // reach − w, with w = this share of the leg's reach × (1 − lock weight),
  // the hip-to-ankle distance approaches reach exponentially instead of
  // linearly, so the knee does not snap straight at toe-off. A full lock is
  // never softened (its foot stays exact); the softening moves a fading
  // foot's target within reach at most w / e (1.5 cm on subject 16 as the
  // weight goes to 0).
  double soft_reach_share = 0.05;
};

// Frames a frame waits before it is final: round(fade_in_s · fps) +
// round(target_s · fps) − 1 (each at least 1).
int FootskateDelayFrames(const FootskateOptions& options, double fps);

struct FootskateStats {
  int frames = 0;
  // Leg-frames with a lock weight above 0.
  int constrained_leg_frames = 0;
  // Largest distance from a constrained ankle to its IK target after the
  // solve, metres (a leg whose joints the speed limit slowed counts in
  // max_speed_limited_lag_m instead; a slowed foot turn moves the target).
  double max_ankle_error_m = 0;
  // Largest distance from a point inside one of its plants (not fading) to
  // its lock, metres.
  double max_lock_error_m = 0;
  // Frames whose root was moved by 1 mm or more (to bring a target within
  // reach, or relaxing back from such a move), and the largest move
  // (metres).
  int root_adjusted_frames = 0;
  double max_root_shift_m = 0;
  // Leg-frames the speed limits slowed (see FootskateCleaner: the hip, knee
  // or ankle of a leg without a full lock, the turn of a foot one lock holds,
  // or the knee of a leg whose toe a full lock holds, the foot turning about
  // the toe instead), and the largest distance they left an ankle from where
  // it would have been, metres.
  int speed_limited_leg_frames = 0;
  double max_speed_limited_lag_m = 0;
  // Per joint: the largest rotation speed of the correction (cleaned local
  // rotation times the uncleaned one's inverse), rad/s.
  std::vector<float> max_correction_speed_rad_s;
  // Thread CPU time spent cleaning, seconds.
  double cpu_s = 0;
};

class FootskateCleaner {
 public:
  // `points` and `legs` as in a FootContactTable and LegsOf (at most 32
  // points); `fps` > 0. `skeleton` must outlive the cleaner.
  // `speed_limits_rad_s` (one per joint, or empty for none): where a leg is
  // not held by a full lock — a lock fading in or out, or a free leg whose
  // correction is unwinding — its hip, knee and ankle turn at most
  // max(limit, their uncleaned speed at that frame) from the previous
  // cleaned frame, and catch up in later frames; and a foot not held by both
  // its locks (a heel lock fading under a toe lock, say) turns in the world
  // at most max(its ankle's limit, its uncleaned world turn) — the ankle's
  // local limit used for the foot's world turn, a proxy — its ankle target
  // following so that the fuller lock still holds exactly; and the knee of a
  // leg whose toe a full lock holds (its heel not) bends at most at its limit,
  // the foot turning about the held toe instead (PivotOnHeldToe). A full lock
  // is otherwise never slowed, so a lag built up while a lock fades in is
  // closed in the lock's first full frame (no faster than without the limit). A
  // fading lock is a soft target, so its foot may lag it there
  // (FootskateStats); without the limit a knee the lock held far from its own
  // bend snaps back within the fade faster than the source ever turns it. The
  // synthesis passes the fastest each joint turns in the source clips
  // (SourceMotionStats): on five paths on five graphs, when it was chosen, the
  // p99 instead left fading feet up to 12 cm behind, the fastest up to 4 cm
  // (2.8 cm with today's cleanup).
  FootskateCleaner(const Skeleton& skeleton, std::vector<ContactPoint> points,
                   std::vector<FootLeg> legs, double fps,
                   const FootskateOptions& options = {},
                   std::vector<float> speed_limits_rad_s = {});

  // `raw` holds every uncleaned frame so far (world frame) and `contacts` one
  // mask per frame of it (bit i: points[i] planted). Appends to `out` — which
  // holds exactly the frames cleaned so far — every frame that is now final,
  // or every remaining frame when `end` (no more frames will come).
  void Update(const Clip& raw, std::span<const std::uint32_t> contacts,
              bool end, Clip& out);

  int delay_frames() const { return delay_; }
  const FootskateStats& stats() const { return stats_; }

 private:
  struct Plant {
    int begin = 0;
    int end = -1;  // -1 while open.
    bool has_target = false;
    glm::vec3 target{0.0f};
  };
  // What one leg wants at one frame (world, metres).
  struct LegGoal {
    bool constrained = false;
    // The IK target of the ankle, and the turn of the foot's orientation.
    glm::vec3 ankle{0.0f};
    glm::quat foot_turn{1.0f, 0.0f, 0.0f, 0.0f};
    // Hip-to-ankle reach allowed (knee margin, or the original pose's), and
    // the fuller of the two lock weights.
    float reach = 0;
    float weight = 0;
    // Each point's wanted position, and whether f is inside one of its
    // plants (not fading).
    glm::vec3 ankle_lock{0.0f}, toe_lock{0.0f};
    bool ankle_locked = false, toe_locked = false;
    // With a toe lock: the raw ankle-to-toe vector, the foot anchored at the
    // ankle's wanted position, and the share mu of that anchor in `ankle`
    // (the rest anchored at the toe's).
    bool has_toe_goal = false;
    glm::vec3 toe_offset{0.0f}, at_ankle{0.0f};
    float mu = 1.0f;
  };
  static constexpr int kMaxLegs = 32;
  LegGoal GoalOf(int leg, int f) const;
  // Slows the turn of a foot that is not held by both its locks so that its
  // world orientation turns at most max(the ankle's speed limit, its
  // uncleaned turn) from the previous cleaned frame, the ankle target
  // following so that the fuller lock still holds. Returns how far the
  // ankle target moved for it (metres), or -1 when the turn was not slowed.
  float LimitFootTurn(int leg, int f, LegGoal& goal) const;
  // A foot whose toe a full lock holds (its ankle's lock not full) turns
  // about the toe so that the knee bends no faster than its speed limit
  // (max of the source's fastest and its uncleaned speed) from the previous
  // cleaned frame: the ankle target moves instead of the knee popping (the
  // source knee of subject 16 can straighten to 0 for one frame under a
  // planted toe). Returns how far the ankle target moved (metres), or -1 when
  // it did not (or could not: the foot cannot reach a distance allowed).
  float PivotOnHeldToe(const Clip& raw, int leg, int f, LegGoal& goal) const;
  // Moves a fading lock's ankle target inside the soft zone of its reach
  // (FootskateOptions::soft_reach_share).
  void SoftenReach(int leg, LegGoal& goal) const;
  // The root's move this frame: from `start` (the previous frame's move,
  // relaxed), the least change that brings each lock within reach.
  glm::vec3 RootShift(const LegGoal* goals, int num_legs,
                      const glm::vec3& start) const;
  // The leg's ankle target once the root moves by `shift`: a full lock's
  // stays, a free ankle's would move with the root, a fading one's in
  // between by (1 − weight).
  static glm::vec3 ShiftedAnkle(const LegGoal& g, const glm::vec3& shift);
  // What of the root's move a foot goes along with: all of it but a move
  // down.
  static glm::vec3 Riding(const glm::vec3& shift);
  struct Offset {
    glm::vec3 d{0.0f};  // Σ w (target − raw), metres.
    float w = 0;        // Σ w, at most 1.
    // f lies inside a plant (its lock alone counts).
    bool inside = false;
  };
  void Observe(const Clip& raw, std::span<const std::uint32_t> contacts, int f);
  void ComputeTargets(int known_frames, bool end);
  // The latest plant of `point` with a target that holds (fades included)
  // when `p` begins, or null.
  const Plant* OverlappingLock(int point, const Plant& p) const;
  Offset OffsetAt(int point, int f) const;
  float Weight(const Plant& p, int f) const;
  // Slows the legs that no full lock holds to the speed limits (see the
  // constructor), against the previous cleaned frame of `out`; sets
  // `slowed[l]` per leg.
  void LimitFadingSpeeds(const Clip& raw, int f, const LegGoal* goals,
                         int num_legs, const Clip& out, bool* slowed);
  void CleanFrame(const Clip& raw, int f, Clip& out);

  const Skeleton& skeleton_;
  std::vector<ContactPoint> points_;
  std::vector<FootLeg> legs_;
  // Per leg: its ankle and toe point (-1 if none), reach with the knee margin,
  // and the last bend normal in the knee's frame.
  std::vector<int> ankle_point_, toe_point_;
  std::vector<float> max_reach_m_, foot_length_m_;
  std::vector<glm::vec3> bend_local_;
  double fps_;
  FootskateOptions options_;
  std::vector<float> speed_limits_rad_s_;
  int fade_in_ = 1, fade_out_ = 1, target_frames_ = 1, delay_ = 1,
      merge_gap_ = 1;
  int known_ = 0;
  // Raw world position of every point at every observed frame (frame-major).
  std::vector<glm::vec3> point_positions_;
  std::vector<std::vector<Plant>> plants_;
  // Per point: the first plant without a target (targets come in order).
  std::vector<std::size_t> first_pending_;
  // Per leg: the foot's world orientation at the previous cleaned frame and
  // uncleaned (LimitFootTurn).
  std::vector<glm::quat> previous_foot_, previous_raw_foot_;
  // Per leg: the knee's bend from straight at the previous cleaned frame
  // (radians; -1 before the first).
  std::vector<float> previous_bend_;
  // Previous frame's correction per joint (speed statistics).
  std::vector<glm::quat> previous_correction_;
  // The root's move at the previous cleaned frame (metres), and its decay
  // per frame.
  glm::vec3 previous_shift_{0.0f};
  float shift_decay_ = 0;
  // FK scratch.
  std::vector<glm::vec3> pos_;
  std::vector<glm::quat> local_, global_;
  FootskateStats stats_;
};

}  // namespace motiongraph

#endif  // MOTIONGRAPH_COMMON_SYNTHESIS_FOOTSKATE_H_
