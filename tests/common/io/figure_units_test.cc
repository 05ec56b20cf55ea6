// Figure size, unit guesses and the up axis on real data and BVH files
// rewritten in other units.
#include "common/io/figure_units.h"

#include "absl/strings/match.h"
#include "absl/strings/str_join.h"
#include "common/io/bvh_reader.h"
#include "common/io/mocap_loader.h"
#include "tests/common/io/mocap_corpus.h"
#include "tests/util/test_util.h"

namespace motiongraph {
namespace {

TEST(GuessLengthUnitTest, PicksTheUnitThatMakesAPerson) {
  EXPECT_EQ(GuessLengthUnit(177).metres_per_unit, 0.01);     // centimetres
  EXPECT_EQ(GuessLengthUnit(1.77).metres_per_unit, 1.0);     // metres
  EXPECT_EQ(GuessLengthUnit(1770).metres_per_unit, 0.001);   // millimetres
  EXPECT_EQ(GuessLengthUnit(69.7).metres_per_unit, 0.0254);  // inches
  EXPECT_NEAR(GuessLengthUnit(31.4).metres_per_unit, 0.0254 / 0.45, 1e-12);
  EXPECT_TRUE(GuessLengthUnit(177).plausible);
  EXPECT_NEAR(GuessLengthUnit(177).stature_m, 1.77, 1e-9);
  // Nothing makes 0.2 units or 50,000 units a person: centimetres, flagged.
  EXPECT_FALSE(GuessLengthUnit(0.2).plausible);
  EXPECT_FALSE(GuessLengthUnit(5e4).plausible);
  EXPECT_EQ(GuessLengthUnit(0.2).metres_per_unit, 0.01);
}

TEST(MeasureFigureTest, SubjectSixteenStandsAboutOneSeventySeven) {
  MocapLoadOptions o;
  o.clip_glob = "16_58,16_35";  // Takes without glitches (clip_jumps.h).
  std::vector<std::string> paths{testing::DataPath("16")};
  ASSERT_OK_AND_ASSIGN(MocapCollection m, LoadMocap(paths, o));
  ASSERT_EQ(m.clips.size(), 2u);
  for (const LoadedClip& c : m.clips) {
    EXPECT_NEAR(c.figure.stature, 1.77, 0.08) << c.clip.name;
    EXPECT_NEAR(c.figure.floor, 0.0, 0.03) << c.clip.name;
    EXPECT_GT(c.figure.extent_y, c.figure.extent_horizontal) << c.clip.name;
  }
  ASSERT_EQ(m.groups.size(), 1u);
  EXPECT_NEAR(m.groups[0].stature_m, 1.77, 0.05);
  EXPECT_TRUE(m.warnings.empty()) << m.warnings[0];
}

TEST(MeasureFigureTest, LegsOnlySkeletonIsMeasuredFromItsPelvis) {
  // walk.bvh keeps only the root and legs: its vertical extent is a leg, but
  // the pelvis height still gives the stature, so the unit guess holds.
  BvhReadOptions raw;
  raw.metres_per_unit = 1.0;
  ASSERT_OK_AND_ASSIGN(BvhData legs,
                       ReadBvhFile(testing::DataPath("bvh/walk.bvh"), raw));
  const FigureSize size = MeasureFigure(legs.skeleton, legs.clip);
  EXPECT_LT(size.extent_y, 110);  // Centimetres: hips to toes.
  EXPECT_NEAR(GuessLengthUnit(size.stature).metres_per_unit, 0.01, 1e-12);
  EXPECT_NEAR(GuessLengthUnit(size.stature).stature_m, 1.77, 0.1);
}

TEST(BvhUnitsTest, EveryCommonUnitIsGuessedAndAWrongScaleIsNamed) {
  const std::string base = testing::MakeTempDir("bvh_units");
  for (double unit : {0.01, 0.0254, 1.0, 0.001}) {
    const std::string dir = base + "/" + std::to_string(unit);
    ASSERT_EQ(testing::WriteBvhCorpus(dir, "16_58", unit), 1);
    std::vector<std::string> paths{dir};
    ASSERT_OK_AND_ASSIGN(MocapCollection m, LoadMocap(paths));
    ASSERT_EQ(m.skeletons.size(), 1u);
    EXPECT_NEAR(m.skeletons[0].skeleton->source().metres_per_unit, unit, 1e-12)
        << m.skeletons[0].units;
    EXPECT_THAT(m.skeletons[0].units, ::testing::HasSubstr("guessed"));
    EXPECT_NEAR(m.groups[0].stature_m, 1.77, 0.08) << unit;
    EXPECT_TRUE(m.warnings.empty()) << m.warnings[0];
  }
  // The centimetre files read as metres: a 177 m figure, and the warning says
  // which --bvh-scale gives a person.
  MocapLoadOptions forced;
  forced.bvh_metres_per_unit = 1.0;
  std::vector<std::string> cm{base + "/" + std::to_string(0.01)};
  ASSERT_OK_AND_ASSIGN(MocapCollection wrong, LoadMocap(cm, forced));
  ASSERT_EQ(wrong.warnings.size(), 1u);
  EXPECT_THAT(wrong.warnings[0], ::testing::HasSubstr("m tall in metres"));
  EXPECT_THAT(wrong.warnings[0], ::testing::HasSubstr("--bvh-scale 0.01"));
}

TEST(UpAxisTest, ZUpFilesAreTurnedYUpAndFlaggedWhenNotSaid) {
  // A Z-up copy of 16_15: every root position and root rotation turned +90°
  // about X (Y-up -> Z-up), written as BVH.
  std::vector<std::string> paths{testing::DataPath("16/16.asf"),
                                 testing::DataPath("16/16_58.amc")};
  ASSERT_OK_AND_ASSIGN(MocapCollection m, LoadMocap(paths));
  Clip zup = m.clips[0].clip;
  const glm::quat q =
      glm::angleAxis(static_cast<float>(M_PI / 2), glm::vec3(1, 0, 0));
  for (int f = 0; f < zup.num_frames(); ++f) {
    zup.root_positions[f] = q * zup.root_positions[f];
    zup.mutable_rotations(f)[0] = q * zup.rotations(f)[0];
  }
  const std::string dir = testing::MakeTempDir("zup");
  ASSERT_OK(WriteBvhFile(dir + "/zup.bvh", *m.group_skeleton(0), zup));
  std::vector<std::string> zpaths{dir};
  ASSERT_OK_AND_ASSIGN(MocapCollection as_y, LoadMocap(zpaths));
  // Flagged with what the figure would measure upright, and no unit advice
  // from a height measured along the wrong axis.
  bool flagged = false;
  for (const std::string& w : as_y.warnings) {
    flagged |= absl::StrContains(w, "with --up-axis z it stands 1.7") ||
               absl::StrContains(w, "with --up-axis z it stands 1.8");
    EXPECT_THAT(w, ::testing::Not(::testing::HasSubstr("--bvh-scale")));
  }
  EXPECT_TRUE(flagged) << absl::StrJoin(as_y.warnings, "\n");
  MocapLoadOptions z;
  z.up_axis = UpAxis::kZ;
  ASSERT_OK_AND_ASSIGN(MocapCollection as_z, LoadMocap(zpaths, z));
  EXPECT_TRUE(as_z.warnings.empty()) << as_z.warnings[0];
  EXPECT_NEAR(as_z.groups[0].stature_m, 1.77, 0.08);
  for (int f = 0; f < zup.num_frames(); f += 50) {
    EXPECT_VEC3_NEAR(as_z.clips[0].clip.root_positions[f],
                     m.clips[0].clip.root_positions[f], 1e-3);
  }
  UpAxis axis;
  EXPECT_TRUE(ParseUpAxis("Z", &axis));
  EXPECT_EQ(axis, UpAxis::kZ);
  EXPECT_FALSE(ParseUpAxis("x", &axis));
}

}  // namespace
}  // namespace motiongraph
