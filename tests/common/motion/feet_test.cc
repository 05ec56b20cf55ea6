// Foot contacts (synthetic tracks with known plants, and subject 16's real
// walks at two frame rates) and the analytic two-bone IK (targets reached, the
// knee never straight, the foot's orientation kept).
#include <cmath>
#include <random>

#include "common/motion/foot_contacts.h"
#include "common/motion/kinematics.h"
#include "common/motion/two_bone_ik.h"
#include "tests/util/mocap_fixtures.h"
#include "tests/util/test_util.h"

namespace motiongraph {
namespace {

// A point still on the floor for 1 s, walking away at 1 m/s for 1 s, then
// still again for 1 s, sampled at `fps`.
std::vector<glm::vec3> StillMoveStill(double fps) {
  std::vector<glm::vec3> p;
  const int n = static_cast<int>(std::lround(3 * fps));
  for (int f = 0; f < n; ++f) {
    const double t = f / fps;
    p.emplace_back(static_cast<float>(std::clamp(t - 1.0, 0.0, 1.0)), 0.0f,
                   0.0f);
  }
  return p;
}

// Seconds of contact inside [from_s, to_s).
double ContactSeconds(std::span<const std::uint8_t> flags, double fps,
                      double from_s, double to_s) {
  int n = 0;
  for (std::size_t f = 0; f < flags.size(); ++f) {
    const double t = f / fps;
    if (t >= from_s && t < to_s && flags[f]) ++n;
  }
  return n / fps;
}

TEST(DetectPointContactsTest, StillPartsArePlantedAtEveryFrameRate) {
  for (double fps : {30.0, 120.0}) {
    const auto p = StillMoveStill(fps);
    std::vector<std::uint8_t> flags(p.size());
    DetectPointContacts(p, fps, ContactKind::kToe, {}, flags);
    // Planted while still (up to one speed window from the start of the
    // motion), free while moving.
    EXPECT_GE(ContactSeconds(flags, fps, 0.0, 1.0), 0.9) << fps << " Hz";
    EXPECT_EQ(ContactSeconds(flags, fps, 1.05, 1.95), 0.0) << fps << " Hz";
    EXPECT_GE(ContactSeconds(flags, fps, 2.0, 3.0), 0.9) << fps << " Hz";
    // Lifted 10 cm (above the toe's exit height) while still: free.
    auto lifted = p;
    for (auto& q : lifted) q.y = q.x > 0.99f ? 0.1f : 0.0f;
    DetectPointContacts(lifted, fps, ContactKind::kToe, {}, flags);
    EXPECT_EQ(ContactSeconds(flags, fps, 2.05, 3.0), 0.0) << fps << " Hz";
  }
}

TEST(DetectPointContactsTest, ShortStopsAreNoPlants) {
  // Moving at 1 m/s with one still frame in the middle: shorter than
  // min_plant_s, so no plant.
  const double fps = 120;
  std::vector<glm::vec3> p;
  float x = 0;
  for (int f = 0; f < 240; ++f) {
    if (f != 120) x += 1.0f / 120;
    p.emplace_back(x, 0.0f, 0.0f);
  }
  std::vector<std::uint8_t> flags(p.size());
  DetectPointContacts(p, fps, ContactKind::kAnkle, {}, flags);
  EXPECT_EQ(ContactSeconds(flags, fps, 0.0, 2.0), 0.0);
}

// Share of frames in which each contact point of 16_15 (a straight walk) is
// planted, at `fps`, and the share with no point planted at all.
struct WalkContacts {
  std::vector<double> share;
  double none = 0;
  // Mean horizontal speed of a planted point, m/s.
  double planted_speed_m_s = 0;
};

WalkContacts DetectWalk(double fps) {
  auto src = testing::Subject16("16_15", fps);
  EXPECT_TRUE(src.ok()) << src.status();
  WalkContacts w;
  if (!src.ok()) return w;
  const Skeleton& s = src->db->skeleton();
  const Clip& clip = src->db->clip(0);
  const FootContactTable t = DetectClipContacts(s, clip);
  EXPECT_EQ(t.num_frames, clip.num_frames());
  EXPECT_OK(ValidateContactTable(t, s, clip.num_frames()));
  const int nj = s.num_joints(), n = clip.num_frames();
  std::vector<glm::vec3> pos(static_cast<std::size_t>(n) * nj);
  ForwardKinematicsClip(s, clip, pos);
  w.share.assign(t.points.size(), 0.0);
  double speed = 0;
  int planted = 0, none = 0;
  for (int f = 0; f < n; ++f) {
    bool any = false;
    for (std::size_t i = 0; i < t.points.size(); ++i) {
      if (!t.contact(f, static_cast<int>(i))) continue;
      any = true;
      w.share[i] += 1.0 / n;
      if (f > 0 && t.contact(f - 1, static_cast<int>(i))) {
        const glm::vec3 d =
            pos[static_cast<std::size_t>(f) * nj + t.points[i].joint] -
            pos[static_cast<std::size_t>(f - 1) * nj + t.points[i].joint];
        speed += std::hypot(d.x, d.z) * fps;
        ++planted;
      }
    }
    if (!any) ++none;
  }
  w.none = static_cast<double>(none) / n;
  w.planted_speed_m_s = planted ? speed / planted : 0;
  return w;
}

TEST(FootContactsTest, SubjectSixteenWalkPlantsEachFootAtBothRates) {
  auto src = testing::Subject16("16_15", 30.0);
  ASSERT_OK(testing::ToStatus(src));
  const Skeleton& s = src->db->skeleton();
  const auto legs = FindLegs(s);
  ASSERT_EQ(legs.size(), 2u);
  for (const FootLeg& leg : legs) {
    const std::string& ankle = s.names()[leg.ankle];
    EXPECT_TRUE(ankle == "lfoot" || ankle == "rfoot") << ankle;
    EXPECT_EQ(s.names()[leg.knee], ankle.substr(0, 1) + "tibia");
    EXPECT_EQ(s.names()[leg.hip], ankle.substr(0, 1) + "femur");
    ASSERT_GE(leg.toe, 0);
    EXPECT_EQ(s.names()[leg.toe], ankle.substr(0, 1) + "toes");
  }
  const WalkContacts at30 = DetectWalk(30), at120 = DetectWalk(120);
  ASSERT_EQ(at30.share.size(), 4u);
  ASSERT_EQ(at120.share.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    std::printf(
        "[contacts] 16_15 point %zu planted %.0f%% (30 Hz), %.0f%% "
        "(120 Hz)\n",
        i, 100 * at30.share[i], 100 * at120.share[i]);
    // A walking foot is planted for a good part of its stride, but not all.
    EXPECT_GT(at30.share[i], 0.2) << i;
    EXPECT_LT(at30.share[i], 0.8) << i;
    // Thresholds are in seconds and m/s: both rates agree.
    EXPECT_NEAR(at30.share[i], at120.share[i], 0.06) << i;
  }
  std::printf(
      "[contacts] 16_15 no point planted %.0f%% / %.0f%% of frames; "
      "planted points move %.3f / %.3f m/s\n",
      100 * at30.none, 100 * at120.none, at30.planted_speed_m_s,
      at120.planted_speed_m_s);
  // Walking has no flight phase, but the foot rolls faster than the entry
  // speed at heel strike and toe-off, where no point counts as planted
  // (measured: 16-17% of the frames; a missed plant is left alone by the
  // cleanup, a false one would pin a moving foot).
  EXPECT_LT(at30.none, 0.25);
  EXPECT_LT(at120.none, 0.25);
  // Planted points are (nearly) still.
  EXPECT_LT(at30.planted_speed_m_s, 0.1);
  EXPECT_LT(at120.planted_speed_m_s, 0.1);
}

TEST(FootContactsTest, ValidationNamesTheProblem) {
  auto src = testing::Subject16("16_15", 30.0);
  ASSERT_OK(testing::ToStatus(src));
  const Skeleton& s = src->db->skeleton();
  FootContactTable t = DetectClipContacts(s, src->db->clip(0));
  const int n = t.num_frames;
  ASSERT_OK(ValidateContactTable(t, s, n));
  EXPECT_OK(ValidateContactTable(FootContactTable{}, s, n));
  EXPECT_FALSE(ValidateContactTable(t, s, n + 1).ok());
  FootContactTable bad_flag = t;
  bad_flag.flags[3] = 2;
  EXPECT_FALSE(ValidateContactTable(bad_flag, s, n).ok());
  FootContactTable bad_joint = t;
  bad_joint.points[0].joint = 0;
  EXPECT_FALSE(ValidateContactTable(bad_joint, s, n).ok());
}

// hip -> knee -> ankle with a 0.45 m thigh and a 0.42 m shin, knee bent
// forward (+Z).
struct Leg {
  glm::vec3 hip{0.1f, 1.0f, 0.0f};
  glm::vec3 knee{0.1f, 0.56f, 0.08f};
  glm::vec3 ankle{0.1f, 0.14f, 0.02f};
};

TEST(TwoBoneIkTest, ReachesTargetsWithinReachAndKeepsBoneLengths) {
  const Leg leg;
  const float l1 = glm::length(leg.knee - leg.hip);
  const float l2 = glm::length(leg.ankle - leg.knee);
  const float max_reach = MaxLegReach(l1, l2, 0.0872665f);
  std::mt19937 rng(16);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  for (int i = 0; i < 200; ++i) {
    const glm::vec3 target = leg.ankle + glm::vec3(u(rng), u(rng), u(rng));
    const float d = glm::length(target - leg.hip);
    if (d > max_reach || d < std::fabs(l1 - l2) + 0.01f) continue;
    const TwoBoneIkSolution s = SolveTwoBoneIk(
        leg.hip, leg.knee, leg.ankle, target, max_reach, glm::vec3(1, 0, 0));
    // The rotations themselves put the ankle on the target (not only the
    // reported position).
    const glm::vec3 knee = leg.hip + s.hip_delta * (leg.knee - leg.hip);
    const glm::vec3 ankle =
        knee + s.hip_delta * s.knee_delta * (leg.ankle - leg.knee);
    EXPECT_LT(glm::length(ankle - target), 1e-4f) << i;
    EXPECT_LT(glm::length(s.ankle - target), 1e-4f) << i;
    EXPECT_NEAR(glm::length(knee - leg.hip), l1, 1e-5f);
    EXPECT_NEAR(glm::length(ankle - knee), l2, 1e-5f);
  }
}

TEST(TwoBoneIkTest, OutOfReachStopsShortWithTheKneeBent) {
  const Leg leg;
  const float l1 = glm::length(leg.knee - leg.hip);
  const float l2 = glm::length(leg.ankle - leg.knee);
  const float margin = 0.0872665f;  // 5 degrees.
  const float max_reach = MaxLegReach(l1, l2, margin);
  EXPECT_LT(max_reach, l1 + l2);
  const glm::vec3 target = leg.hip + glm::vec3(0, -1.5f, 0.2f);
  const TwoBoneIkSolution s = SolveTwoBoneIk(
      leg.hip, leg.knee, leg.ankle, target, max_reach, glm::vec3(1, 0, 0));
  EXPECT_NEAR(glm::length(s.ankle - leg.hip), max_reach, 1e-4f);
  // Towards the target, not stretched past it.
  EXPECT_GT(glm::dot(glm::normalize(s.ankle - leg.hip),
                     glm::normalize(target - leg.hip)),
            0.9999f);
  const glm::vec3 knee = leg.hip + s.hip_delta * (leg.knee - leg.hip);
  const float interior = std::acos(
      glm::dot(glm::normalize(leg.hip - knee), glm::normalize(s.ankle - knee)));
  EXPECT_LE(interior, 3.14159265f - margin + 1e-3f);
}

TEST(TwoBoneIkTest, AStraightLegBendsToTheHintsSideWhateverItsNoise) {
  // A knee at its 0° limit lies on the hip-ankle line up to rounding, a
  // micrometre to either side; the knee must bend forward (+Z) every time, as
  // the hint says, not to the side of the noise. The hint is the bend normal
  // (ankle − hip) × (knee − hip) of this leg with its knee forward: −X.
  for (const float noise : {1e-6f, -1e-6f, 0.0f}) {
    const glm::vec3 hip(0, 1, 0), knee(0, 0.55f, noise), ankle(0, 0.1f, 0);
    const glm::vec3 target(0, 0.25f, 0.05f);
    const TwoBoneIkSolution s =
        SolveTwoBoneIk(hip, knee, ankle, target, MaxLegReach(0.45f, 0.45f, 0),
                       glm::vec3(-1, 0, 0));
    const glm::vec3 new_knee = hip + s.hip_delta * (knee - hip);
    const glm::vec3 new_ankle =
        new_knee + s.hip_delta * s.knee_delta * (ankle - knee);
    EXPECT_LT(glm::length(new_ankle - target), 1e-4f) << noise;
    // Forward of the hip-target line, by a clearly bent knee.
    const glm::vec3 u = glm::normalize(target - hip);
    const glm::vec3 off = (new_knee - hip) - glm::dot(new_knee - hip, u) * u;
    EXPECT_GT(off.z, 0.1f) << noise;
  }
}

TEST(TwoBoneIkTest, AppliedToASkeletonTheFootKeepsItsOrientation) {
  // root -> hip -> knee -> ankle -> toe as local rotations, solved and
  // checked by forward kinematics.
  SkeletonBuilder b("leg");
  b.AddJoint(JointSpec{.name = "root"});
  b.AddJoint(JointSpec{.name = "femur",
                       .parent = "root",
                       .offset_m = glm::vec3(0.1f, -0.1f, 0)});
  b.AddJoint(JointSpec{
      .name = "tibia", .parent = "femur", .offset_m = glm::vec3(0, -0.45f, 0)});
  b.AddJoint(JointSpec{
      .name = "foot", .parent = "tibia", .offset_m = glm::vec3(0, -0.42f, 0)});
  b.AddJoint(JointSpec{
      .name = "toes", .parent = "foot", .offset_m = glm::vec3(0, 0, 0.15f)});
  auto built = b.Build();
  ASSERT_OK(testing::ToStatus(built));
  const Skeleton& s = built->skeleton;
  std::vector<glm::quat> local(5, glm::quat(1, 0, 0, 0));
  local[2] = glm::angleAxis(0.4f, glm::vec3(1, 0, 0));
  local[3] = glm::angleAxis(-0.5f, glm::vec3(1, 0, 0));
  std::vector<glm::vec3> pos(5);
  std::vector<glm::quat> global(5);
  const glm::vec3 root(0, 1, 0);
  ForwardKinematics(s.parents(), s.offsets(), root, local, pos, global);
  const glm::quat foot_world = global[3];
  const glm::vec3 target = pos[3] + glm::vec3(0.05f, 0.08f, -0.06f);
  const TwoBoneIkSolution sol =
      SolveTwoBoneIk(pos[1], pos[2], pos[3], target,
                     MaxLegReach(0.45f, 0.42f, 0.0872665f), glm::vec3(1, 0, 0));
  ApplyTwoBoneIk(s.parents(), LegJoints{1, 2, 3}, sol, foot_world, local,
                 global);
  ForwardKinematics(s.parents(), s.offsets(), root, local, pos, global);
  EXPECT_LT(glm::length(pos[3] - target), 1e-3f);  // Within 1 mm.
  EXPECT_LT(
      testing::RotationAngle(glm::dquat(global[3]), glm::dquat(foot_world)),
      1e-4);
  // The toe moved with the ankle, rigidly.
  EXPECT_VEC3_NEAR(pos[4] - pos[3], foot_world * glm::vec3(0, 0, 0.15f), 1e-4f);
}

}  // namespace
}  // namespace motiongraph
