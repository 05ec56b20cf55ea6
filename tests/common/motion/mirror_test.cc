// Mirroring: the joint pairing, exactness on a symmetric skeleton, closeness on
// subject 16's nearly symmetric one, and mirrored graph sources.
#include "common/motion/mirror.h"

#include <array>
#include <cmath>
#include <vector>

#include "common/graph/graph_sources.h"
#include "common/motion/kinematics.h"
#include "tests/util/mocap_fixtures.h"
#include "tests/util/test_util.h"

namespace motiongraph {
namespace {

// Largest distance between joint j of `a` reflected (x -> -x) and its partner
// in `b`, over all frames.
double WorstMirrorError(const Skeleton& sk, const Clip& a, const Clip& b,
                        const std::vector<int>& map) {
  const int n = sk.num_joints();
  std::vector<glm::vec3> pa(static_cast<std::size_t>(a.num_frames()) * n);
  std::vector<glm::vec3> pb(pa.size());
  ForwardKinematicsClip(sk, a, pa);
  ForwardKinematicsClip(sk, b, pb);
  double worst = 0;
  for (int f = 0; f < a.num_frames(); ++f) {
    for (int j = 0; j < n; ++j) {
      glm::vec3 r = pa[f * n + j];
      r.x = -r.x;
      worst = std::max<double>(worst, glm::length(r - pb[f * n + map[j]]));
    }
  }
  return worst;
}

TEST(MirrorTest, PairsSubject16JointsBySide) {
  ASSERT_OK_AND_ASSIGN(GraphSources src, testing::Subject16("16_15", 30.0));
  const Skeleton& sk = src.db->skeleton();
  ASSERT_OK_AND_ASSIGN(std::vector<int> map, MirrorJointMap(sk));
  auto partner = [&](const char* name) {
    return std::string(sk.names()[map[sk.FindJoint(name)]]);
  };
  EXPECT_EQ(partner("lfemur"), "rfemur");
  EXPECT_EQ(partner("rhumerus"), "lhumerus");
  EXPECT_EQ(partner("ltoes_end"), "rtoes_end");
  EXPECT_EQ(partner("root"), "root");
  EXPECT_EQ(partner("lowerback"), "lowerback");  // not a side: no "rowerback"
  EXPECT_EQ(partner("head"), "head");
  for (int j = 0; j < sk.num_joints(); ++j) EXPECT_EQ(map[map[j]], j);
}

TEST(MirrorTest, MirroringTwiceGivesTheClipBack) {
  ASSERT_OK_AND_ASSIGN(GraphSources src, testing::Subject16("16_15", 30.0));
  ASSERT_OK_AND_ASSIGN(std::vector<int> map,
                       MirrorJointMap(src.db->skeleton()));
  const Clip& c = src.db->clip(0);
  const Clip twice = MirrorClip(MirrorClip(c, map, "m"), map, "mm");
  ASSERT_EQ(twice.num_frames(), c.num_frames());
  EXPECT_EQ(twice.root_positions, c.root_positions);
  EXPECT_EQ(twice.local_rotations, c.local_rotations);
  EXPECT_EQ(twice.name, "mm");
}

// On subject 16 every joint of the mirrored walk is within 5 cm (3.8 cm seen)
// of the exact mirror image (the two sides' bones differ slightly), and the
// walk's sideways drift changes sign.
TEST(MirrorTest, MirroredWalkIsTheMirrorImageOnARealSkeleton) {
  ASSERT_OK_AND_ASSIGN(GraphSources src, testing::Subject16("16_11", 30.0));
  const Skeleton& sk = src.db->skeleton();
  ASSERT_OK_AND_ASSIGN(std::vector<int> map, MirrorJointMap(sk));
  const Clip& veer = src.db->clip(0);  // "walk, veer left"
  const Clip m = MirrorClip(veer, map, "16_11_mirror");
  const double worst = WorstMirrorError(sk, veer, m, map);
  std::printf("[mirror] 16_11: worst joint %.4f m from the exact mirror\n",
              worst);
  EXPECT_LT(worst, 0.05);
  const glm::vec3 d0 = veer.root_positions.back() - veer.root_positions[0];
  const glm::vec3 d1 = m.root_positions.back() - m.root_positions[0];
  EXPECT_NEAR(d1.x, -d0.x, 1e-5);
  EXPECT_NEAR(d1.z, d0.z, 1e-5);
}

// With a skeleton whose right side is the reflection of its left, the
// mirrored pose is exact.
TEST(MirrorTest, ExactOnASymmetricSkeleton) {
  SkeletonBuilder b("legs");
  b.AddJoint({.name = "root"});
  b.AddJoint({.name = "lleg",
              .parent = "root",
              .offset_m = glm::vec3(0.1f, -0.4f, 0.02f)});
  b.AddJoint({.name = "lfoot",
              .parent = "lleg",
              .offset_m = glm::vec3(0.03f, -0.4f, 0.1f)});
  b.AddJoint({.name = "rleg",
              .parent = "root",
              .offset_m = glm::vec3(-0.1f, -0.4f, 0.02f)});
  b.AddJoint({.name = "rfoot",
              .parent = "rleg",
              .offset_m = glm::vec3(-0.03f, -0.4f, 0.1f)});
  // An unpaired joint (x = 0) between paired ones, with mirrored ASF axes.
  b.AddJoint({.name = "spine",
              .parent = "root",
              .offset_m = glm::vec3(0.0f, 0.3f, -0.02f)});
  const glm::quat axis = glm::normalize(glm::quat(0.9f, 0.1f, 0.3f, -0.2f));
  b.AddJoint({.name = "larm",
              .parent = "spine",
              .offset_m = glm::vec3(0.2f, 0.1f, 0.0f),
              .axis = axis});
  b.AddJoint({.name = "rarm",
              .parent = "spine",
              .offset_m = glm::vec3(-0.2f, 0.1f, 0.0f),
              .axis = glm::quat(axis.w, axis.x, -axis.y, -axis.z)});
  ASSERT_OK_AND_ASSIGN(BuiltSkeleton built, b.Build());
  const Skeleton& sk = built.skeleton;
  ASSERT_OK_AND_ASSIGN(std::vector<int> map, MirrorJointMap(sk));
  Clip c;
  c.name = "c";
  c.frame_rate_hz = 30;
  c.num_joints = sk.num_joints();
  for (int f = 0; f < 5; ++f) {
    c.root_positions.emplace_back(0.3f * f, 1.0f, 0.1f * f);
    for (int j = 0; j < sk.num_joints(); ++j) {
      c.local_rotations.push_back(glm::normalize(
          glm::quat(1.0f, 0.1f * j, 0.2f * f - 0.3f, 0.05f * (j - f))));
    }
  }
  EXPECT_LT(WorstMirrorError(sk, c, MirrorClip(c, map, "m"), map), 1e-5);
}

// Other tools' side names pair up too: Mixamo's namespace ("mixamo:LeftUpLeg"
// turned mirroring off), a character prefix, Unreal's "_l", Blender's ".L",
// 3ds Max's " L " word.
TEST(MirrorTest, PairsSidesNamedTheWayOtherToolsNameThem) {
  const std::vector<std::array<const char*, 4>> kNames = {
      {"mixamo:LeftUpLeg", "mixamo:LeftFoot", "mixamo:RightUpLeg",
       "mixamo:RightFoot"},
      {"Character1_LeftUpLeg", "Character1_LeftFoot", "Character1_RightUpLeg",
       "Character1_RightFoot"},
      {"thigh_l", "foot_l", "thigh_r", "foot_r"},
      {"thigh.L", "foot.L", "thigh.R", "foot.R"},
      {"Bip01 L Thigh", "Bip01 L Foot", "Bip01 R Thigh", "Bip01 R Foot"}};
  for (const auto& names : kNames) {
    SkeletonBuilder b("legs");
    b.AddJoint({.name = "root"});
    b.AddJoint({.name = names[0],
                .parent = "root",
                .offset_m = glm::vec3(0.1f, -0.4f, 0.0f)});
    b.AddJoint({.name = names[1],
                .parent = names[0],
                .offset_m = glm::vec3(0.0f, -0.4f, 0.1f)});
    b.AddJoint({.name = names[2],
                .parent = "root",
                .offset_m = glm::vec3(-0.1f, -0.4f, 0.0f)});
    b.AddJoint({.name = names[3],
                .parent = names[2],
                .offset_m = glm::vec3(0.0f, -0.4f, 0.1f)});
    ASSERT_OK_AND_ASSIGN(BuiltSkeleton built, b.Build());
    SCOPED_TRACE(names[0]);
    ASSERT_OK_AND_ASSIGN(std::vector<int> map, MirrorJointMap(built.skeleton));
    EXPECT_EQ(map, (std::vector<int>{0, 3, 4, 1, 2}));
  }
}

// Partners must name each other: leg_l's partner is leg_r, and reg_l (whose
// "r" could be a side letter) must not take leg_l.
TEST(MirrorTest, RefusesPartnersThatDoNotNameEachOther) {
  SkeletonBuilder b("legs");
  b.AddJoint({.name = "root"});
  for (const char* name : {"leg_l", "leg_r", "reg_l"}) {
    b.AddJoint({.name = name,
                .parent = "root",
                .offset_m = glm::vec3(0.1f, -0.4f, 0.0f)});
  }
  ASSERT_OK_AND_ASSIGN(BuiltSkeleton built, b.Build());
  EXPECT_STATUS(MirrorJointMap(built.skeleton),
                absl::StatusCode::kInvalidArgument,
                "joint 'reg_l' pairs with 'leg_l', which pairs with 'leg_r'");
}

TEST(MirrorTest, RefusesSkeletonsWithoutSides) {
  SkeletonBuilder b("spine");
  b.AddJoint({.name = "root"});
  b.AddJoint(
      {.name = "spine", .parent = "root", .offset_m = glm::vec3(0, 0.3f, 0)});
  ASSERT_OK_AND_ASSIGN(BuiltSkeleton built, b.Build());
  EXPECT_STATUS(MirrorJointMap(built.skeleton),
                absl::StatusCode::kInvalidArgument, "no joint names a side");
}

// Two sides built differently cannot be mirrored, and say why.
TEST(MirrorTest, RefusesSidesThatAreNotBuiltAlike) {
  {
    SkeletonBuilder b("hands");
    b.AddJoint({.name = "root"});
    b.AddJoint(
        {.name = "larm", .parent = "root", .offset_m = glm::vec3(0.2f, 0, 0)});
    b.AddJoint(
        {.name = "lhand", .parent = "larm", .offset_m = glm::vec3(0.3f, 0, 0)});
    b.AddJoint(
        {.name = "rarm", .parent = "root", .offset_m = glm::vec3(-0.2f, 0, 0)});
    b.AddJoint({.name = "rhand",
                .parent = "root",
                .offset_m = glm::vec3(-0.5f, 0, 0)});
    ASSERT_OK_AND_ASSIGN(BuiltSkeleton built, b.Build());
    EXPECT_STATUS(MirrorJointMap(built.skeleton),
                  absl::StatusCode::kInvalidArgument,
                  "joint 'lhand' pairs with 'rhand' but their parents do not "
                  "pair");
  }
  {
    SkeletonBuilder b("axes");
    b.AddJoint({.name = "root"});
    const glm::quat axis = glm::normalize(glm::quat(0.9f, 0.1f, 0.3f, -0.2f));
    b.AddJoint({.name = "larm",
                .parent = "root",
                .offset_m = glm::vec3(0.2f, 0, 0),
                .axis = axis});
    b.AddJoint({.name = "rarm",
                .parent = "root",
                .offset_m = glm::vec3(-0.2f, 0, 0),
                .axis = axis});
    ASSERT_OK_AND_ASSIGN(BuiltSkeleton built, b.Build());
    EXPECT_STATUS(MirrorJointMap(built.skeleton),
                  absl::StatusCode::kInvalidArgument,
                  "axes that are not mirror images");
  }
}

TEST(MirrorTest, GraphSourcesAddMirroredClipsWithTheirLabels) {
  GraphSourceOptions o;
  o.data_dir = testing::DataPath("16");
  o.clip_glob = "16_1[12],16_35";
  o.fps = 30;
  o.labels_text = "16_1[1-9] walk\n16_35 run\n";
  o.mirror = true;
  ASSERT_OK_AND_ASSIGN(GraphSources src, LoadGraphSources(o));
  ASSERT_EQ(src.db->num_clips(), 6);
  EXPECT_EQ(src.db->clip(3).name, src.db->clip(0).name + "_mirror");
  ASSERT_EQ(src.clip_labels.size(), 6u);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(src.clip_labels[c + 3], src.clip_labels[c]);
    EXPECT_EQ(src.db->clip(c + 3).num_frames(), src.db->clip(c).num_frames());
  }
  EXPECT_NE(src.info.find("mirror:"), std::string::npos);
}

}  // namespace
}  // namespace motiongraph
