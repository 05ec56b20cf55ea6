// "Your own motion capture" (issue 13) end to end up to the graph, with
// defaults only, on corpora derived from the real data at run time: BVH
// writer output in centimetres and in inches, a Vicon-named folder with two
// subjects, and a take with an injected teleport.
#include <cmath>

#include "absl/strings/match.h"
#include "common/graph/graph_build.h"
#include "common/graph/graph_sources.h"
#include "tests/common/io/mocap_corpus.h"
#include "tests/util/test_util.h"

namespace motiongraph {
namespace {

// The automatic threshold (the CLI's default).
GraphBuildOptions AutoThreshold() {
  GraphBuildOptions o;
  o.accept = AcceptRule::kAuto;
  return o;
}

// Walks and runs of subject 16, straight and turning.
constexpr const char* kTakes =
    "16_15,16_16,16_17,16_19,16_21,16_35,16_36,16_45";

bool Reports(const GraphSources& s, const std::string& fragment) {
  for (const std::string& line : s.report) {
    if (line.find(fragment) != std::string::npos) return true;
  }
  return false;
}

TEST(OwnMocapTest, BvhFoldersInAnyUnitMakeOneGraphWithDefaults) {
  const std::string base = testing::MakeTempDir("own_bvh");
  double kept[2] = {0, 0};
  int i = 0;
  for (double unit : {0.01, 0.0254}) {
    const std::string dir = base + (unit == 0.01 ? "/cm" : "/inch");
    ASSERT_EQ(testing::WriteBvhCorpus(dir, kTakes, unit), 8);
    GraphSourceOptions o;
    o.data_dir = dir;
    o.fps = 30;
    ASSERT_OK_AND_ASSIGN(GraphSources src, LoadGraphSources(o));
    EXPECT_EQ(src.db->num_clips(), 8);
    EXPECT_TRUE(Reports(
        src, unit == 0.01 ? "centimetres (guessed" : "inches (guessed"));
    EXPECT_TRUE(Reports(src, "and 7 more files with the same hierarchy"));
    EXPECT_TRUE(Reports(src, "the figure is 1.7")) << src.report[1];
    // No unit or height warning; the only ones are real jumps in the data
    // (16_15 flips its left arm in its first frame, in the AMC as well).
    for (const std::string& w : src.warnings)
      EXPECT_TRUE(absl::StrContains(w, "in one frame")) << w;
    ASSERT_OK_AND_ASSIGN(
        BuiltGraph b,
        BuildMotionGraph(*src.db, src.clip_labels, AutoThreshold()));
    kept[i++] = b.report.frames_kept_fraction;
    EXPECT_GT(b.report.frames_kept_fraction, 0.5);
  }
  // The same motion in two units: the same graph, up to text rounding.
  EXPECT_NEAR(kept[0], kept[1], 0.02);
  // Both in one folder: one skeleton, its files counted per unit (the
  // report named the first file's unit only).
  const std::string mixed = base + "/mixed";
  ASSERT_EQ(testing::WriteBvhCorpus(mixed, "16_15,16_16", 0.01), 2);
  ASSERT_EQ(testing::WriteBvhCorpus(mixed, "16_17,16_19,16_21", 0.0254), 3);
  GraphSourceOptions o;
  o.data_dir = mixed;
  o.fps = 30;
  ASSERT_OK_AND_ASSIGN(GraphSources src, LoadGraphSources(o));
  EXPECT_EQ(src.db->num_clips(), 5);
  EXPECT_TRUE(Reports(src,
                      "units: centimetres (2 files), inches (3 files), "
                      "guessed per file: they differ; the figure is 1.7"));
}

// Takes at two frame rates: resampled to --fps, or with --fps 0 (keep the
// source rate) refused naming both files and the flag (it said "clip '16_16'
// is at 60 Hz but the database is at 120 Hz: resample first").
TEST(OwnMocapTest, TakesAtTwoRatesAreResampledOrNamed) {
  const std::string dir = testing::MakeTempDir("own_rates");
  ASSERT_EQ(testing::WriteBvhCorpus(dir, "16_15,16_16", 0.01), 2);
  const std::string slow = dir + "/16_16.bvh";
  ASSERT_OK_AND_ASSIGN(std::string text, ReadFile(slow));
  const std::size_t at = text.find("Frame Time:");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find('\n', at) - at, "Frame Time: 0.0166667");
  testing::WriteText(slow, text);
  GraphSourceOptions o;
  o.data_dir = dir;
  o.fps = 30;
  ASSERT_OK_AND_ASSIGN(GraphSources src, LoadGraphSources(o));
  EXPECT_EQ(src.db->frame_rate_hz(), 30);
  o.fps = 0;
  const absl::StatusOr<GraphSources> kept = LoadGraphSources(o);
  ASSERT_FALSE(kept.ok());
  EXPECT_EQ(kept.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(kept.status().message(), ::testing::HasSubstr(slow + ": at 60"));
  EXPECT_THAT(kept.status().message(), ::testing::HasSubstr("--fps 30"));
}

// AMC files carry no frame rate: walks recorded at 60 Hz read at the default
// 120 Hz stride twice as often as people walk, and runs fall at about 4 g;
// the warning names --amc-fps. Read at 60 Hz, and the real 120 Hz takes of
// both kinds, get none.
TEST(OwnMocapTest, AmcTakesAtHalfTheRateReadAsCmuSayWhichRateToGive) {
  const auto half_rate = [](const std::string& name,
                            std::vector<std::string> takes) {
    const std::string dir = testing::MakeTempDir(name);
    testing::CopyAs(testing::DataPath("16/16.asf"), dir + "/16.asf");
    for (const std::string& t : takes) {
      absl::StatusOr<std::string> text =
          ReadFile(testing::DataPath("16/" + t + ".amc"));
      EXPECT_TRUE(text.ok()) << text.status();
      testing::WriteText(dir + "/" + t + ".amc",
                         testing::AmcAtHalfRate(text.value_or("")));
    }
    return std::vector<std::string>{dir};
  };
  const auto warning = [](const MocapCollection& m) -> std::string {
    for (const std::string& w : m.warnings) {
      if (absl::StrContains(w, "--amc-fps")) return w;
    }
    return "";
  };
  const std::vector<std::string> walks =
      half_rate("own_amc60_walks", {"16_15", "16_16", "16_21", "16_22"});
  const std::vector<std::string> runs =
      half_rate("own_amc60_runs", {"16_35", "16_36", "16_37", "16_38"});
  MocapLoadOptions o;
  ASSERT_OK_AND_ASSIGN(MocapCollection fast_walks, LoadMocap(walks, o));
  EXPECT_THAT(warning(fast_walks), ::testing::HasSubstr("4 of 4 clips"));
  EXPECT_THAT(warning(fast_walks), ::testing::HasSubstr("walks stride"));
  ASSERT_OK_AND_ASSIGN(MocapCollection fast_runs, LoadMocap(runs, o));
  EXPECT_THAT(warning(fast_runs), ::testing::HasSubstr("runs fall at"));
  o.amc_frame_rate_hz = 60;
  ASSERT_OK_AND_ASSIGN(MocapCollection right_walks, LoadMocap(walks, o));
  EXPECT_EQ(warning(right_walks), "");
  ASSERT_OK_AND_ASSIGN(MocapCollection right_runs, LoadMocap(runs, o));
  EXPECT_EQ(warning(right_runs), "");
  const std::vector<std::string> full = {testing::DataPath("16")};
  ASSERT_OK_AND_ASSIGN(MocapCollection real,
                       LoadMocap(full, MocapLoadOptions{}));
  EXPECT_EQ(warning(real), "");
}

// The rate check judges only clips that move for at least half a second:
// shorter ones say too little about a gait. Three fast walks cut to 40 frames
// (a third of a second read at 120 Hz) get no warning, and beside one whole
// fast walk they are not counted ("1 of 1 clips", not "1 of 4").
TEST(OwnMocapTest, TheRateCheckJudgesOnlyClipsThatMoveLongEnough) {
  const std::string dir = testing::MakeTempDir("own_amc60_short");
  testing::CopyAs(testing::DataPath("16/16.asf"), dir + "/16.asf");
  const std::vector<std::string> takes = {"16_15", "16_17", "16_21", "16_22"};
  for (std::size_t i = 0; i < takes.size(); ++i) {
    absl::StatusOr<std::string> text =
        ReadFile(testing::DataPath("16/" + takes[i] + ".amc"));
    ASSERT_TRUE(text.ok()) << text.status();
    std::string half = testing::AmcAtHalfRate(*text);
    if (i > 0) half = testing::AmcFirstFrames(half, 40);
    testing::WriteText(dir + "/" + takes[i] + ".amc", half);
  }
  const auto rate_warning = [](const MocapCollection& m) -> std::string {
    for (const std::string& w : m.warnings) {
      if (absl::StrContains(w, "--amc-fps")) return w;
    }
    return "";
  };
  MocapLoadOptions o;
  o.clip_glob = "16_17,16_21,16_22";
  ASSERT_OK_AND_ASSIGN(MocapCollection short_only,
                       LoadMocap(std::vector<std::string>{dir}, o));
  ASSERT_EQ(short_only.clips.size(), 3u);
  EXPECT_EQ(short_only.clips[0].clip.num_frames(), 40);
  EXPECT_EQ(rate_warning(short_only), "");
  o.clip_glob.clear();
  ASSERT_OK_AND_ASSIGN(MocapCollection mixed,
                       LoadMocap(std::vector<std::string>{dir}, o));
  ASSERT_EQ(mixed.clips.size(), 4u);
  EXPECT_THAT(rate_warning(mixed), ::testing::HasSubstr("1 of 1 clips"));
}

TEST(OwnMocapTest, AViconFolderWithTwoSubjectsNamesThemAndBuildsEither) {
  const std::string dir = testing::MakeViconCorpus(
      testing::MakeTempDir("own_vicon"), {"15", "16", "17", "21"});
  GraphSourceOptions o;
  o.data_dir = dir;
  o.fps = 30;
  EXPECT_STATUS(LoadGraphSources(o), absl::StatusCode::kInvalidArgument,
                "holds 2 skeletons and a graph needs one: 'Justin' (4 clips "
                "from Justin.ASF");
  EXPECT_STATUS(LoadGraphSources(o), absl::StatusCode::kInvalidArgument,
                "--skeleton Justin");
  o.skeleton = "Justin";
  ASSERT_OK_AND_ASSIGN(GraphSources justin, LoadGraphSources(o));
  EXPECT_EQ(justin.db->num_clips(), 4);
  EXPECT_EQ(justin.db->clip(0).name, "Justin.Walk15");
  bool other = false;
  for (const std::string& w : justin.warnings)
    other |= w.find("'rory' (1 clips") != std::string::npos;
  EXPECT_TRUE(other);
  EXPECT_OK(BuildMotionGraph(*justin.db, justin.clip_labels, AutoThreshold())
                .status());
  o.skeleton = "rory";
  ASSERT_OK_AND_ASSIGN(GraphSources rory, LoadGraphSources(o));
  EXPECT_EQ(rory.db->num_clips(), 1);
  EXPECT_OK(
      BuildMotionGraph(*rory.db, rory.clip_labels, AutoThreshold()).status());
  o.skeleton = "nobody";
  EXPECT_STATUS(LoadGraphSources(o), absl::StatusCode::kNotFound,
                "no skeleton 'nobody'");
}

TEST(OwnMocapTest, ATeleportIsSplitAndNeverBlendedAcross) {
  const std::string dir = testing::MakeTempDir("own_teleport");
  testing::CopyAs(testing::DataPath("16/16.asf"), dir + "/16.asf");
  for (const char* t : {"16_15", "16_16", "16_21", "16_22"})
    testing::CopyAs(testing::DataPath(std::string("16/") + t + ".amc"),
                    dir + "/" + t + ".amc");
  ASSERT_OK_AND_ASSIGN(std::string text,
                       ReadFile(testing::DataPath("16/16_58.amc")));
  testing::WriteText(dir + "/16_58.amc",
                     testing::AmcWithTeleport(text, 151, 30.0));
  GraphSourceOptions o;
  o.data_dir = dir;
  o.fps = 30;
  o.labels_text = "16_58 glued\n* walk\n";  // Labels match the take's name.
  ASSERT_OK_AND_ASSIGN(GraphSources src, LoadGraphSources(o));
  ASSERT_EQ(src.db->num_clips(), 6);
  EXPECT_EQ(src.db->clip(4).name, "16_58@0");
  EXPECT_EQ(src.db->clip(5).name, "16_58@150");
  EXPECT_EQ(src.clip_labels[5], "glued");
  EXPECT_TRUE(Reports(src, "16_58: split at 1 jump"));
  ASSERT_OK_AND_ASSIGN(BuiltGraph b, BuildMotionGraph(*src.db, src.clip_labels,
                                                      AutoThreshold()));
  // Every edge plays frames whose root moves at walking speed: the 1.7 m
  // jump is on no edge, segment or blend.
  const MotionGraph& g = b.graph;
  for (const GraphEdge& e : g.edges()) {
    for (int f = e.pool_begin + 1; f < e.pool_begin + e.num_frames; ++f) {
      const glm::vec3 d = g.root_positions()[f] - g.root_positions()[f - 1];
      ASSERT_LT(glm::length(d) * 30.0, 5.0) << "edge from node " << e.from;
    }
  }
}

TEST(OwnMocapTest, ALabelsFileWithAnUnclosedSetNamesTheLine) {
  const std::vector<std::string> names = {"16_15", "16_35"};
  ASSERT_OK_AND_ASSIGN(
      std::vector<std::string> labels,
      ParseClipLabels("kinds.labels", "16_1[5] walk\n16_3* run\n", names));
  EXPECT_EQ(labels, (std::vector<std::string>{"walk", "run"}));
  const auto bad =
      ParseClipLabels("kinds.labels", "16_3* run\n16_1[5 walk\n", names);
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(bad.status().message()),
              ::testing::HasSubstr("kinds.labels:2:"));
  EXPECT_THAT(std::string(bad.status().message()),
              ::testing::HasSubstr("has no closing ']'"));
}

}  // namespace
}  // namespace motiongraph
