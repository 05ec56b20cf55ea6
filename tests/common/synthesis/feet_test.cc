// Feet: the footskate cleaner puts a pulled-away planted foot back and leaves a
// real walk almost unchanged; its speed limits keep fading locks and a foot
// held by one lock from turning joints faster than the limit; the synthesis
// pipeline streams cleaned motion whose planted feet stay put (metrics, IK
// reach, path change, exported BVH re-read), adds no pops on a figure-eight
// and keeps swinging feet out of the floor; foot-slide metrics are exact on
// motion with a known slide, and the path's cross-track and left-out numbers
// on a known track; and inertialized transitions play.
#include <cmath>
#include <limits>

#include "common/io/bvh_reader.h"
#include "common/io/motion_io.h"
#include "common/motion/foot_contacts.h"
#include "common/motion/kinematics.h"
#include "common/synthesis/footskate.h"
#include "common/synthesis/joint_speeds.h"
#include "common/synthesis/path_io.h"
#include "common/synthesis/path_suite.h"
#include "common/synthesis/synthesis.h"
#include "tests/util/mocap_fixtures.h"
#include "tests/util/synthesis_fixtures.h"
#include "tests/util/test_util.h"

namespace motiongraph {
namespace {

// One prepared 30 Hz graph of subject 16's walks for every test here.
const PreparedGraph& Walks() { return testing::Walks30(); }

// World positions of every joint of every frame (frame-major).
std::vector<glm::vec3> Positions(const Skeleton& s, const Clip& clip) {
  std::vector<glm::vec3> pos(static_cast<std::size_t>(clip.num_frames()) *
                             s.num_joints());
  ForwardKinematicsClip(s, clip, pos);
  return pos;
}

// Runs a cleaner over `raw` fed `chunk` frames at a time.
Clip CleanInChunks(FootskateCleaner& cleaner, const Clip& raw,
                   std::span<const std::uint32_t> masks, int chunk) {
  Clip partial, out;
  partial.name = out.name = raw.name;
  partial.frame_rate_hz = out.frame_rate_hz = raw.frame_rate_hz;
  partial.num_joints = out.num_joints = raw.num_joints;
  for (int f = 0; f < raw.num_frames(); f += chunk) {
    const int end = std::min(raw.num_frames(), f + chunk);
    for (int g = f; g < end; ++g) {
      partial.root_positions.push_back(raw.root_positions[g]);
      const auto r = raw.rotations(g);
      partial.local_rotations.insert(partial.local_rotations.end(), r.begin(),
                                     r.end());
    }
    cleaner.Update(partial, masks.subspan(0, end), /*end=*/false, out);
    // Never more than the delay behind.
    EXPECT_GE(out.num_frames(), end - cleaner.delay_frames());
  }
  cleaner.Update(partial, masks, /*end=*/true, out);
  return out;
}

// root -> lfemur -> ltibia -> lfoot -> ltoes: one leg.
absl::StatusOr<BuiltSkeleton> OneLegSkeleton() {
  SkeletonBuilder b("leg");
  b.AddJoint(JointSpec{.name = "root"});
  b.AddJoint(JointSpec{.name = "lfemur",
                       .parent = "root",
                       .offset_m = glm::vec3(0.1f, -0.1f, 0)});
  b.AddJoint(JointSpec{.name = "ltibia",
                       .parent = "lfemur",
                       .offset_m = glm::vec3(0, -0.45f, 0)});
  b.AddJoint(JointSpec{.name = "lfoot",
                       .parent = "ltibia",
                       .offset_m = glm::vec3(0, -0.42f, 0)});
  b.AddJoint(JointSpec{
      .name = "ltoes", .parent = "lfoot", .offset_m = glm::vec3(0, 0, 0.15f)});
  return b.Build();
}

// An empty 30 Hz clip of OneLegSkeleton.
Clip OneLegClip(const char* name) {
  Clip clip;
  clip.name = name;
  clip.frame_rate_hz = 30;
  clip.num_joints = 5;
  return clip;
}

// Appends a frame of OneLegSkeleton: the root at `root`, the hip bent 0.3
// rad, the knee and the ankle by these angles, all about x.
void AppendLegFrame(Clip& clip, const glm::vec3& root, float knee_rad,
                    float ankle_rad) {
  const glm::vec3 x(1, 0, 0);
  clip.root_positions.push_back(root);
  clip.local_rotations.push_back(glm::quat(1, 0, 0, 0));
  clip.local_rotations.push_back(glm::angleAxis(0.3f, x));
  clip.local_rotations.push_back(glm::angleAxis(knee_rad, x));
  clip.local_rotations.push_back(glm::angleAxis(ankle_rad, x));
  clip.local_rotations.push_back(glm::quat(1, 0, 0, 0));
}

// How far `joint` of `clip` moves from its frame-0 position over frames
// [1, end) at most (metres): a planted point's drift off its lock.
float Drift(const Skeleton& s, const Clip& clip, int joint, int end) {
  const auto pos = Positions(s, clip);
  const int nj = s.num_joints();
  float worst = 0;
  for (int f = 1; f < end; ++f)
    worst = std::max(worst, glm::length(pos[f * nj + joint] - pos[joint]));
  return worst;
}

TEST(FootskateCleanerTest, PulledAwayPlantedFootIsPutBack) {
  // One leg, the knee bent; the shin swings ±0.15 rad while the ankle is
  // said to be planted.
  auto built = OneLegSkeleton();
  ASSERT_OK(testing::ToStatus(built));
  const Skeleton& s = built->skeleton;
  const auto legs = FindLegs(s);
  ASSERT_EQ(legs.size(), 1u);
  const auto points = ContactPointsOf(legs);
  ASSERT_EQ(points.size(), 2u);  // Ankle, toe.
  Clip raw = OneLegClip("pulled");
  const int n = 60;
  std::vector<std::uint32_t> masks(n, 1u);  // The ankle is planted throughout.
  for (int f = 0; f < n; ++f) {
    const float swing = 0.15f * std::sin(2 * 3.14159265f * f / 20);
    AppendLegFrame(raw, glm::vec3(0.0f, 0.95f, 0.0f), -0.6f + swing, 0.3f);
  }
  FootskateCleaner cleaner(s, points, legs, raw.frame_rate_hz);
  const Clip out = CleanInChunks(cleaner, raw, masks, 7);
  ASSERT_EQ(out.num_frames(), n);
  const auto before = Positions(s, raw), after = Positions(s, out);
  const int ankle = legs[0].ankle;
  float moved_before = 0, moved_after = 0;
  for (int f = 1; f < n; ++f) {
    moved_before = std::max(moved_before,
                            glm::length(before[f * 5 + ankle] - before[ankle]));
    moved_after =
        std::max(moved_after, glm::length(after[f * 5 + ankle] - after[ankle]));
  }
  std::printf(
      "[footskate] pulled ankle: moved up to %.1f cm, after cleanup "
      "%.3f mm\n",
      100 * moved_before, 1000 * moved_after);
  EXPECT_GT(moved_before, 0.05f);
  EXPECT_LT(moved_after, 1e-3f);  // Back within 1 mm, every frame.
  EXPECT_LT(cleaner.stats().max_ankle_error_m, 1e-3);
  EXPECT_EQ(cleaner.stats().frames, n);
}

TEST(FootskateCleanerTest, AFadingLockTurnsNoJointFasterThanItsLimit) {
  // The leg stands still while the root walks on at 0.6 m/s; the ankle is
  // planted for the first half second, so the lock swings the leg back, and
  // lets go of it over the fade-out. Without a limit the leg swings forward
  // again within the fade; with one (1 rad/s for every joint: the leg's raw
  // joints never turn) it catches up more slowly, and a full lock still holds.
  auto built = OneLegSkeleton();
  ASSERT_OK(testing::ToStatus(built));
  const Skeleton& s = built->skeleton;
  const auto legs = FindLegs(s);
  ASSERT_EQ(legs.size(), 1u);
  const auto points = ContactPointsOf(legs);
  Clip raw = OneLegClip("walking-on");
  const int n = 60, plant_end = 15;
  std::vector<std::uint32_t> masks(n, 0u);
  for (int f = 0; f < n; ++f) {
    if (f < plant_end) masks[f] = 1u;  // The ankle.
    AppendLegFrame(raw, glm::vec3(0.0f, 0.95f, 0.6f * f / 30.0f), -0.6f, 0.3f);
  }
  constexpr float kLimit = 1.0f;
  const int leg_joints[] = {legs[0].hip, legs[0].knee, legs[0].ankle};
  auto fastest_after_plant = [&](const Clip& out) {
    float fastest = 0;
    for (int f = plant_end; f < n; ++f)
      for (int j : leg_joints)
        fastest = std::max(
            fastest, glm::length(AngularVelocity(out.rotations(f - 1)[j],
                                                 out.rotations(f)[j], 30.0)));
    return fastest;
  };
  auto held_lock = [&](const Clip& out) {
    const auto pos = Positions(s, out);
    float worst = 0;
    for (int f = 1; f < plant_end; ++f)
      worst = std::max(
          worst, glm::length(pos[f * 5 + legs[0].ankle] - pos[legs[0].ankle]));
    return worst;
  };
  FootskateCleaner free_cleaner(s, points, legs, raw.frame_rate_hz);
  const Clip unlimited = CleanInChunks(free_cleaner, raw, masks, 7);
  FootskateCleaner limited_cleaner(s, points, legs, raw.frame_rate_hz, {},
                                   std::vector<float>(5, kLimit));
  const Clip limited = CleanInChunks(limited_cleaner, raw, masks, 7);
  std::printf(
      "[footskate] fading lock: fastest leg joint %.2f rad/s unlimited, "
      "%.2f limited (limit %.1f); %d leg-frames slowed, ankle up to %.1f cm "
      "behind its fading target\n",
      fastest_after_plant(unlimited), fastest_after_plant(limited), kLimit,
      limited_cleaner.stats().speed_limited_leg_frames,
      100 * limited_cleaner.stats().max_speed_limited_lag_m);
  EXPECT_GT(fastest_after_plant(unlimited), 2 * kLimit);  // It would pop.
  EXPECT_LE(fastest_after_plant(limited), kLimit * 1.001f);
  EXPECT_GT(limited_cleaner.stats().speed_limited_leg_frames, 0);
  EXPECT_EQ(free_cleaner.stats().speed_limited_leg_frames, 0);
  // The full lock holds either way.
  EXPECT_LT(held_lock(unlimited), 1e-3f);
  EXPECT_LT(held_lock(limited), 1e-3f);
  // And the leg has caught up with the raw pose by the end.
  for (int j : leg_joints) {
    EXPECT_LT(testing::RotationAngle(glm::dquat(limited.rotations(n - 1)[j]),
                                     glm::dquat(raw.rotations(n - 1)[j])),
              1e-3)
        << j;
  }
}

TEST(FootskateCleanerTest, AHeelLettingGoUnderAHeldToeTurnsTheFootNoFaster) {
  // Heel and toe are planted for half a second while the raw foot pitches
  // its heel up by 0.5 rad over frames 8-14 (the locks hold it flat); then
  // the heel lets go and only the toe stays planted until frame 30. Without
  // a limit the foot turns to its raw pitch within the heel's fade; with one
  // (1 rad/s) it turns no faster, and the toe stays on its lock either way.
  auto built = OneLegSkeleton();
  ASSERT_OK(testing::ToStatus(built));
  const Skeleton& s = built->skeleton;
  const auto legs = FindLegs(s);
  ASSERT_EQ(legs.size(), 1u);
  const auto points = ContactPointsOf(legs);
  ASSERT_EQ(points.size(), 2u);  // Ankle (bit 0), toe (bit 1).
  Clip raw = OneLegClip("heel-off");
  const int n = 50, heel_end = 15, toe_end = 30;
  std::vector<std::uint32_t> masks(n, 0u);
  for (int f = 0; f < n; ++f) {
    masks[f] = (f < heel_end ? 1u : 0u) | (f < toe_end ? 2u : 0u);
    const float pitch = 0.5f * std::clamp((f - 8) / 6.0f, 0.0f, 1.0f);
    AppendLegFrame(raw, glm::vec3(0.0f, 0.95f, 0.0f), -0.6f, 0.3f + pitch);
  }
  constexpr float kLimit = 1.0f;
  const int ankle = legs[0].ankle, toe = legs[0].toe;
  // The foot's world turn after the heel let go (rad/s), and how far the toe
  // left its lock while planted (metres).
  auto fastest_foot = [&](const Clip& out) {
    std::vector<glm::vec3> pos(5);
    std::vector<glm::quat> previous(5), global(5);
    float fastest = 0;
    for (int f = 0; f < n; ++f) {
      ForwardKinematics(s.parents(), s.offsets(), out.root_positions[f],
                        out.rotations(f), pos, global);
      if (f > heel_end)
        fastest = std::max(fastest, glm::length(AngularVelocity(
                                        previous[ankle], global[ankle], 30.0)));
      previous = global;
    }
    return fastest;
  };
  auto toe_drift = [&](const Clip& out) { return Drift(s, out, toe, toe_end); };
  FootskateCleaner free_cleaner(s, points, legs, raw.frame_rate_hz);
  const Clip unlimited = CleanInChunks(free_cleaner, raw, masks, 7);
  FootskateCleaner limited_cleaner(s, points, legs, raw.frame_rate_hz, {},
                                   std::vector<float>(5, kLimit));
  const Clip limited = CleanInChunks(limited_cleaner, raw, masks, 7);
  std::printf(
      "[footskate] heel off under a held toe: the foot turns at up to %.2f "
      "rad/s unlimited, %.2f limited (limit %.1f); toe off its lock %.3f / "
      "%.3f mm\n",
      fastest_foot(unlimited), fastest_foot(limited), kLimit,
      1000 * toe_drift(unlimited), 1000 * toe_drift(limited));
  EXPECT_GT(fastest_foot(unlimited), 2 * kLimit);  // It would pop.
  EXPECT_LE(fastest_foot(limited), kLimit * 1.01f);
  EXPECT_LT(toe_drift(unlimited), 1e-3f);
  EXPECT_LT(toe_drift(limited), 1e-3f);
}

TEST(FootskateCleanerTest, AToeHeldWhileItsFootPitchesBendsTheKneeNoFaster) {
  // Only the toe is planted (frames 0-39, the heel free) while the raw
  // ankle pitches the foot by 0.3 rad for frame 20 alone, as subject 16's
  // source legs do for a frame under a planted toe: keeping the foot's
  // orientation with the toe held moves the ankle target, and the IK would
  // bend the knee in that one frame far faster than it ever turns. With a
  // limit (1 rad/s) the foot turns about the held toe instead: the knee turns
  // no faster, and the toe stays on its lock either way.
  auto built = OneLegSkeleton();
  ASSERT_OK(testing::ToStatus(built));
  const Skeleton& s = built->skeleton;
  const auto legs = FindLegs(s);
  ASSERT_EQ(legs.size(), 1u);
  const auto points = ContactPointsOf(legs);
  ASSERT_EQ(points.size(), 2u);  // Ankle (bit 0), toe (bit 1).
  Clip raw = OneLegClip("toe-held");
  const int n = 60, toe_end = 40, glitch = 20;
  std::vector<std::uint32_t> masks(n, 0u);
  for (int f = 0; f < n; ++f) {
    masks[f] = f < toe_end ? 2u : 0u;
    AppendLegFrame(raw, glm::vec3(0.0f, 0.95f, 0.0f), -0.6f,
                   f == glitch ? 0.6f : 0.3f);
  }
  constexpr float kLimit = 1.0f;
  const int knee = legs[0].knee, toe = legs[0].toe;
  // The knee's fastest local turn while the toe is held (rad/s), and how far
  // the toe left its lock (metres).
  auto fastest_knee = [&](const Clip& out) {
    float fastest = 0;
    for (int f = 1; f < toe_end; ++f)
      fastest = std::max(
          fastest, glm::length(AngularVelocity(out.rotations(f - 1)[knee],
                                               out.rotations(f)[knee], 30.0)));
    return fastest;
  };
  auto toe_drift = [&](const Clip& out) { return Drift(s, out, toe, toe_end); };
  FootskateCleaner free_cleaner(s, points, legs, raw.frame_rate_hz);
  const Clip unlimited = CleanInChunks(free_cleaner, raw, masks, 7);
  FootskateCleaner limited_cleaner(s, points, legs, raw.frame_rate_hz, {},
                                   std::vector<float>(5, kLimit));
  const Clip limited = CleanInChunks(limited_cleaner, raw, masks, 7);
  std::printf(
      "[footskate] foot pitching for a frame under a held toe: the knee "
      "turns at up to %.2f rad/s unlimited, %.2f limited (limit %.1f); toe "
      "off its lock %.3f / %.3f mm; %d leg-frames slowed, ankle %.1f mm "
      "from its target\n",
      fastest_knee(unlimited), fastest_knee(limited), kLimit,
      1000 * toe_drift(unlimited), 1000 * toe_drift(limited),
      limited_cleaner.stats().speed_limited_leg_frames,
      1000 * limited_cleaner.stats().max_speed_limited_lag_m);
  EXPECT_GT(fastest_knee(unlimited), 2 * kLimit);  // It would pop.
  EXPECT_LE(fastest_knee(limited), kLimit * 1.01f);
  EXPECT_LT(toe_drift(unlimited), 1e-3f);
  EXPECT_LT(toe_drift(limited), 1e-3f);
}

TEST(FootskateCleanerTest, RealWalkIsLeftAlmostUnchanged) {
  // 16_15 with its own contacts: its feet do not skate, so the cleanup has
  // little to do.
  auto src = testing::Subject16("16_15", 30.0);
  ASSERT_OK(testing::ToStatus(src));
  const Skeleton& s = src->db->skeleton();
  const Clip& raw = src->db->clip(0);
  const FootContactTable t = DetectClipContacts(s, raw);
  std::vector<std::uint32_t> masks(raw.num_frames(), 0);
  for (int f = 0; f < raw.num_frames(); ++f)
    for (std::size_t i = 0; i < t.points.size(); ++i)
      if (t.contact(f, static_cast<int>(i))) masks[f] |= 1u << i;
  FootskateCleaner cleaner(s, t.points, LegsOf(t, s), raw.frame_rate_hz);
  const Clip out = CleanInChunks(cleaner, raw, masks, 30);
  ASSERT_EQ(out.num_frames(), raw.num_frames());
  const auto before = Positions(s, raw), after = Positions(s, out);
  const int nj = s.num_joints();
  double sum = 0, worst = 0, root = 0;
  int count = 0;
  for (int f = 0; f < raw.num_frames(); ++f) {
    root = std::max<double>(
        root, glm::length(out.root_positions[f] - raw.root_positions[f]));
    for (const ContactPoint& p : t.points) {
      const double d =
          glm::length(after[f * nj + p.joint] - before[f * nj + p.joint]);
      sum += d;
      worst = std::max(worst, d);
      ++count;
    }
  }
  std::printf(
      "[footskate] 16_15 cleaned: feet move %.2f mm on average, at "
      "most %.1f mm; root at most %.1f mm\n",
      1000 * sum / count, 1000 * worst, 1000 * root);
  // Measured: 13.3 mm on average, 56 mm at most, the root 31 mm (10.3, 52
  // and 29 mm before the root's move relaxed over 0.15 s: a free foot rides
  // with it a little longer). Subject 16's
  // planted points still roll at about 0.06 m/s (heel to toe), some 2 cm over
  // a plant, and a lock holds where the plant began: that roll is what the
  // cleanup takes out of a walk without skating.
  EXPECT_LT(sum / count, 0.015);
  EXPECT_LT(worst, 0.08);
  EXPECT_LT(root, 0.05);
}

// Synthesis of a 1.41 m circle with and without cleanup.
struct CircleRuns {
  SynthesisResult raw, clean;
};
const CircleRuns& Circle() {
  static const CircleRuns* runs = [] {
    auto* r = new CircleRuns;
    auto path = Path::FromPolyline(CirclePath(1.41), 0.01);
    EXPECT_TRUE(path.ok());
    SynthesisOptions off, on;
    off.motion.cleanup = false;
    auto a = SynthesizePath(Walks(), *path, SearchOptions{}, off);
    auto b = SynthesizePath(Walks(), *path, SearchOptions{}, on);
    EXPECT_TRUE(a.ok() && b.ok());
    if (a.ok()) r->raw = std::move(*a);
    if (b.ok()) r->clean = std::move(*b);
    return r;
  }();
  return *runs;
}

TEST(FootskateSynthesisTest, CleanupKeepsPlantedFeetStill) {
  const SynthesisMetrics& before = Circle().raw.metrics;
  const SynthesisMetrics& after = Circle().clean.metrics;
  std::printf(
      "[feet] circle: drift %.3f -> %.3f cm per contact frame, skate ratio "
      "%.3f -> %.3f, IK error %.3f mm, root moved on %d frames (max %.1f cm), "
      "path RMS %.2f -> %.2f cm, cleanup %.3f ms CPU per motion second\n",
      100 * before.mean_slide_per_contact_m,
      100 * after.mean_slide_per_contact_m, before.skate_ratio,
      after.skate_ratio, 1000 * after.ik_max_ankle_error_m,
      after.root_adjusted_frames, 100 * after.max_root_shift_m,
      100 * before.rms_deviation_m, 100 * after.rms_deviation_m,
      after.cleanup_cpu_ms_per_motion_s);
  EXPECT_FALSE(before.cleanup);
  EXPECT_TRUE(after.cleanup);
  // The same walk, only the frames differ.
  EXPECT_EQ(before.frames, after.frames);
  EXPECT_GT(before.mean_slide_per_contact_m, 0.003);
  EXPECT_GT(before.skate_ratio, 0.0);
  EXPECT_LE(after.mean_slide_per_contact_m, 0.001);
  EXPECT_EQ(after.skate_ratio, 0.0);
  EXPECT_LT(after.ik_max_ankle_error_m, 1e-3);
  EXPECT_GT(after.contact_joint_frames, after.frames / 2);
  EXPECT_LT(std::fabs(after.rms_deviation_m - before.rms_deviation_m), 0.005);
  EXPECT_EQ(after.cleanup_delay_frames,
            FootskateDelayFrames(FootskateOptions{}, 30.0));
  EXPECT_LE(after.cleanup_delay_s, 0.2);
}

TEST(FootskateSynthesisTest, CleanupMovesTheRootSmoothlyAndAddsNoPops) {
  const SynthesisResult& raw = Circle().raw;
  const SynthesisResult& clean = Circle().clean;
  ASSERT_EQ(raw.motion.num_frames(), clean.motion.num_frames());
  // How fast the cleanup's root move changes from frame to frame (m/s): a
  // move that appears or vanishes at once snaps the hips and knees.
  const double fps = clean.motion.frame_rate_hz;
  double fastest_move_m_s = 0;
  for (int f = 1; f < clean.motion.num_frames(); ++f) {
    const glm::vec3 d0 =
        clean.motion.root_positions[f - 1] - raw.motion.root_positions[f - 1];
    const glm::vec3 d1 =
        clean.motion.root_positions[f] - raw.motion.root_positions[f];
    fastest_move_m_s =
        std::max<double>(fastest_move_m_s, glm::length(d1 - d0) * fps);
  }
  const SynthesisMetrics& before = raw.metrics;
  const SynthesisMetrics& after = clean.metrics;
  std::printf(
      "[feet] circle: root move changes at up to %.3f m/s; fastest joint "
      "%.2f -> %.2f x its fastest in the source (joint %d); joint-frames "
      "above p99 %.2f%% -> %.2f%% (source %.2f%%)\n",
      fastest_move_m_s, before.max_rotation_speed_over_source_max,
      after.max_rotation_speed_over_source_max, after.fastest_joint,
      100 * before.rotation_spike_share, 100 * after.rotation_spike_share,
      100 * after.source_rotation_spike_share);
  // Measured 0.42 m/s, and the fastest joint 0.96 x (0.86 m/s and 1.23 x,
  // a knee, when each frame's move started from none: a move that vanished
  // in a frame). Walking is about 1.3 m/s.
  EXPECT_LT(fastest_move_m_s, 0.8);
  // No joint turns faster than the walks themselves ever turn it (the
  // cleaned motion with a little headroom: 0.96 measured).
  EXPECT_LE(before.max_rotation_speed_over_source_max, 1.0);
  EXPECT_LE(after.max_rotation_speed_over_source_max, 1.1);
  EXPECT_GE(after.fastest_joint, 0);
  EXPECT_NEAR(after.source_rotation_spike_share, 0.01, 0.002);
  EXPECT_LT(after.rotation_spike_share, after.source_rotation_spike_share);
}

TEST(FootskateSynthesisTest, AFigureEightOnTheWalksAddsNoPops) {
  // On this graph its walk lets locks fade out with the leg far from its own
  // pose: without the cleanup's speed limit a hip then turns at 1.10 x its
  // source fastest.
  auto path = Path::FromPolyline(FigureEightPath(1.5), 0.01);
  ASSERT_OK(testing::ToStatus(path));
  const auto clean = SynthesizePath(Walks(), *path, SearchOptions{});
  ASSERT_OK(testing::ToStatus(clean));
  const SynthesisMetrics& m = clean->metrics;
  std::printf(
      "[feet] figure-eight: fastest joint %.2f x its source fastest (joint "
      "%d); %d leg-frames slowed, a fading foot up to %.1f cm behind; IK "
      "error %.3f mm, drift %.4f cm per contact frame\n",
      m.max_rotation_speed_over_source_max, m.fastest_joint,
      m.speed_limited_leg_frames, 100 * m.max_speed_limited_lag_m,
      1000 * m.ik_max_ankle_error_m, 100 * m.mean_slide_per_contact_m);
  // At most as fast as the source ever turns it: where the limit acts it
  // slows a joint to exactly that (up to float rounding); full locks, which
  // it does not slow, stayed below it on this walk.
  EXPECT_LE(m.max_rotation_speed_over_source_max, 1.001);
  EXPECT_LT(m.ik_max_ankle_error_m, 1e-3);
  EXPECT_LE(m.mean_slide_per_contact_m, 0.001);
}

TEST(FootskateSynthesisTest, ALoweredRootKeepsTheSwingingFootOutOfTheFloor) {
  // The cleanup lowers the root by centimetres to keep a planted foot within
  // reach; the other foot, in the air, used to go down with it, into the
  // floor (on a 24-walk graph: 2.3 cm below it on the 14.1 m line). Whatever
  // the path, no ankle or toe may end up lower than the uncleaned motion's
  // lowest, but for a few millimetres where a foot fading into its plant is
  // drawn towards it (measured: at most 2 mm lower; 12 mm on the spiral
  // before, when the swinging foot went down with the root).
  const Skeleton& s = Walks().graph.skeleton();
  auto lowest = [&](const Clip& clip) {
    const auto pos = Positions(s, clip);
    float low = std::numeric_limits<float>::infinity();
    for (int f = 0; f < clip.num_frames(); ++f)
      for (const ContactPoint& p : Walks().contacts.points())
        low = std::min(low, pos[f * s.num_joints() + p.joint].y);
    return low;
  };
  const std::vector<std::pair<const char*, std::vector<glm::dvec2>>> paths = {
      {"line", LinePath(14.1)},
      {"zigzag", ZigzagPath(2, 6, 3.14159265 / 3)},
      {"figure-eight", FigureEightPath(1.5)},
      {"spiral", SpiralPath(1.5, 4, 2)}};
  for (const auto& [name, points] : paths) {
    auto path = Path::FromPolyline(points, 0.01);
    ASSERT_OK(testing::ToStatus(path));
    SynthesisOptions off;
    off.motion.cleanup = false;
    const auto raw = SynthesizePath(Walks(), *path, SearchOptions{}, off);
    const auto clean = SynthesizePath(Walks(), *path, SearchOptions{});
    ASSERT_OK(testing::ToStatus(raw));
    ASSERT_OK(testing::ToStatus(clean));
    const float low_raw = lowest(raw->motion);
    const float low_clean = lowest(clean->motion);
    std::printf(
        "[feet] %s: lowest ankle or toe %.1f cm uncleaned, %.1f cm cleaned; "
        "root moved up to %.1f cm\n",
        name, 100 * low_raw, 100 * low_clean,
        100 * clean->metrics.max_root_shift_m);
    EXPECT_GE(low_clean, low_raw - 0.005f) << name;
  }
}

TEST(FootskateSynthesisTest, ExportedMotionHoldsTheCleanedFeet) {
  const SynthesisResult& r = Circle().clean;
  const PreparedGraph& g = Walks();
  const std::string file = testing::MakeTempDir("feet") + "/circle.bvh";
  ASSERT_OK(WriteMotionFile(file, g.graph.skeleton(), r.motion));
  ASSERT_OK_AND_ASSIGN(BvhData in, ReadBvhFile(file));
  ASSERT_EQ(in.clip.num_frames(), r.motion.num_frames());
  // The re-read skeleton's ankles and toes (by name) stay put wherever the
  // source says they are planted.
  const auto& points = g.contacts.points();
  const auto pos = Positions(in.skeleton, in.clip);
  const int nj = in.skeleton.num_joints();
  double slide = 0;
  int frames = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string& name = g.graph.skeleton().names()[points[i].joint];
    int j = -1;
    for (int k = 0; k < nj; ++k)
      if (in.skeleton.names()[k] == name) j = k;
    ASSERT_GE(j, 0) << name;
    for (int f = 1; f < in.clip.num_frames(); ++f) {
      if (!((r.contacts[f] >> i) & r.contacts[f - 1] >> i & 1u)) continue;
      const glm::vec3 d = pos[f * nj + j] - pos[(f - 1) * nj + j];
      slide += std::hypot(d.x, d.z);
      ++frames;
    }
  }
  ASSERT_GT(frames, 0);
  std::printf("[feet] circle.bvh re-read: %.3f cm per contact frame\n",
              100 * slide / frames);
  EXPECT_LE(slide / frames, 0.001);
}

TEST(FootMetricsTest, SlideAndSkateRatioOfAKnownSlide) {
  // A walk's contacts with one pose dragged along x at a known speed: every
  // planted point slides exactly that much per frame.
  const PreparedGraph& g = Walks();
  const SynthesisResult& r = Circle().raw;
  const double fps = g.graph.frame_rate_hz();
  for (double speed : {0.15, 0.3}) {  // Below / above kSkateSpeedMps.
    Clip m = r.motion;
    const auto pose0 = r.motion.rotations(0);
    for (int f = 0; f < m.num_frames(); ++f) {
      m.root_positions[f] =
          r.motion.root_positions[0] +
          glm::vec3(static_cast<float>(speed * f / fps), 0, 0);
      std::copy(pose0.begin(), pose0.end(),
                m.local_rotations.begin() +
                    static_cast<std::ptrdiff_t>(f) * m.num_joints);
    }
    const SynthesisMetrics k =
        ComputeMetrics(g.graph, g.contacts, r.walk, m, {});
    EXPECT_GT(k.contact_joint_frames, 0);
    EXPECT_NEAR(k.mean_slide_per_contact_m, speed / fps, 1e-5) << speed;
    EXPECT_NEAR(k.planted_drift_m_s, speed, 1e-3) << speed;
    EXPECT_NEAR(k.max_planted_speed_m_s, speed, 1e-3) << speed;
    EXPECT_EQ(k.skate_ratio, speed > kSkateSpeedMps ? 1.0 : 0.0) << speed;
  }
}

TEST(PathMetricsTest, CrossTrackAndThePathLeftOutOfAKnownTrack) {
  // A root that walks 2 m along +x: against a 4 m line along x it never
  // strays (cross-track 0) but leaves the line's last 2 m out (1.7 m of them
  // beyond a 0.3 m halt radius); against an L (2 m along x, then 1 m along z)
  // it leaves the L's end 1 m away (0.7 m short of the halt radius).
  const PreparedGraph& g = Walks();
  const SynthesisResult& r = Circle().raw;
  Clip m = r.motion;
  const int n = m.num_frames();
  for (int f = 0; f < n; ++f) {
    m.root_positions[f] = glm::vec3(2.0f * f / (n - 1), 0.9f, 0.0f);
  }
  ASSERT_OK_AND_ASSIGN(
      Path line,
      Path::FromPolyline(std::vector<glm::dvec2>{{0, 0}, {4, 0}}, 0.01));
  const SynthesisMetrics k =
      ComputeMetrics(g.graph, g.contacts, r.walk, m, {}, &line);
  EXPECT_NEAR(k.max_cross_track_m, 0.0, 1e-6);
  EXPECT_NEAR(MaxPathMissM(m, line, 0.0), 2.0, 1e-6);
  EXPECT_NEAR(MaxPathMissM(m, line, 0.3), 1.7, 1e-6);
  ASSERT_OK_AND_ASSIGN(
      Path ell, Path::FromPolyline(
                    std::vector<glm::dvec2>{{0, 0}, {2, 0}, {2, 1}}, 0.01));
  EXPECT_NEAR(MaxPathMissM(m, ell, 0.0), 1.0, 1e-3);
  EXPECT_NEAR(MaxPathMissM(m, ell, 0.3), 0.7, 1e-3);
  // A walk that halted within the halt radius has left nothing out.
  EXPECT_NEAR(MaxPathMissM(m, ell, 1.0), 0.0, 1e-3);
  // A drawing that doubles back (2 m out along x, then back beside itself):
  // every drawn point is near the track, but traced in order the way back
  // comes after the walk's end. The best the walk can be matched is to wait
  // half way: the drawing's tip and its end (0.3 m short of the start, the
  // halt radius) are both 0.85 m from that point.
  ASSERT_OK_AND_ASSIGN(
      Path back, Path::FromPolyline(
                     std::vector<glm::dvec2>{{0, 0}, {2, 0}, {0, 0.01}}, 0.01));
  EXPECT_NEAR(MaxPathMissM(m, back, 0.3), 0.85, 0.005);
  // Traced out and back, it is followed.
  Clip there_and_back = m;
  for (int f = 0; f < n; ++f) {
    const float x = f < n / 2 ? 4.0f * f / n : 4.0f - 4.0f * f / n;
    there_and_back.root_positions[f] = glm::vec3(x, 0.9f, 0.0f);
  }
  EXPECT_LT(MaxPathMissM(there_and_back, back, 0.3), 0.02);
}

TEST(PathMetricsTest, CrossTrackIsExactAgainstEverySegment) {
  // The cross-track numbers come from a grid over the path's segments:
  // against a brute-force scan of every segment, on the circle walk and on
  // the same walk against a random smooth curve it strays far from.
  const PreparedGraph& g = Walks();
  const SynthesisResult& r = Circle().raw;
  ASSERT_OK_AND_ASSIGN(Path circle, Path::FromPolyline(CirclePath(1.41), 0.01));
  ASSERT_OK_AND_ASSIGN(
      Path wiggle,
      Path::FromPolyline(RandomSmoothSuitePath(2, 0.6).points, 0.01));
  for (const Path* p : {&circle, &wiggle}) {
    const SynthesisMetrics k =
        ComputeMetrics(g.graph, g.contacts, r.walk, r.motion, {}, p);
    double worst = 0, sum = 0;
    for (const glm::vec3& root : r.motion.root_positions) {
      const double d = DistanceToPath(*p, glm::dvec2(root.x, root.z));
      worst = std::max(worst, d);
      sum += d * d;
    }
    EXPECT_DOUBLE_EQ(k.max_cross_track_m, worst);
    EXPECT_NEAR(k.rms_cross_track_m, std::sqrt(sum / r.motion.num_frames()),
                1e-12);
  }
}

TEST(InertializedTransitionTest, PlaysTheSameWalkOnlyTransitionsDiffer) {
  auto path = Path::FromPolyline(CirclePath(1.41), 0.01);
  ASSERT_OK(testing::ToStatus(path));
  SynthesisOptions o;
  o.motion.cleanup = false;
  o.motion.transition_blend = TransitionBlend::kInertialized;
  ASSERT_OK_AND_ASSIGN(SynthesisResult r,
                       SynthesizePath(Walks(), *path, SearchOptions{}, o));
  const SynthesisMetrics& lin = Circle().raw.metrics;
  const SynthesisMetrics& ine = r.metrics;
  std::printf(
      "[feet] circle transitions: velocity jump max %.2f / p99 %.2f "
      "rad/s linear, %.2f / %.2f inertialized (source p99 %.2f)\n",
      lin.max_transition_jump_rad_s, lin.transition_jump_p99_rad_s,
      ine.max_transition_jump_rad_s, ine.transition_jump_p99_rad_s,
      ine.source_jump_p99_rad_s);
  EXPECT_EQ(ine.transition_blend, "inertialized");
  // Same search, same walk: only the frames inside transitions differ.
  ASSERT_EQ(r.walk.edges.size(), Circle().raw.walk.edges.size());
  EXPECT_EQ(ine.frames, lin.frames);
  int differing = 0;
  for (int f = 0; f < r.motion.num_frames(); ++f) {
    const auto a = r.motion.rotations(f);
    const auto b = Circle().raw.motion.rotations(f);
    differing += !std::equal(a.begin(), a.end(), b.begin());
  }
  EXPECT_GT(differing, 0);
  EXPECT_LE(differing, ine.transition_frames);
  ASSERT_OK_AND_ASSIGN(
      TransitionBlend parsed,
      ParseTransitionBlend("inertialized", "transition_blend"));
  EXPECT_EQ(parsed, TransitionBlend::kInertialized);
  EXPECT_STATUS(ParseTransitionBlend("cubic", "transition_blend"),
                absl::StatusCode::kInvalidArgument, "transition_blend");
}

}  // namespace
}  // namespace motiongraph
