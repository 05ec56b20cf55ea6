// Sharded builds in process: shards merged into byte-identical graphs, part
// files that round-trip and refuse corruption, and sets of parts that are
// incomplete, mixed or built from other inputs.
#include "common/graph/graph_shards.h"

#include "common/base/status_macros.h"
#include "common/graph/graph_file.h"
#include "common/graph/shard_file.h"
#include "tests/util/mocap_fixtures.h"

namespace motiongraph {
namespace {

class GraphShardsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto src = testing::Subject16(testing::kWalkClips, 30.0);
    if (src.ok()) sources_ = new GraphSources(*std::move(src));
  }
  static void TearDownTestSuite() { delete sources_; }
  void SetUp() override {
    ASSERT_NE(sources_, nullptr) << "cannot load subject 16 walks";
  }
  // Every shard of `shards`, each through its file bytes as a merge reads it.
  static absl::StatusOr<std::vector<ShardPart>> Shards(
      const GraphBuildOptions& o, int shards, const std::string& info) {
    std::vector<ShardPart> parts;
    for (int i = 0; i < shards; ++i) {
      MG_ASSIGN_OR_RETURN(ShardPart p, BuildShard(*sources_->db, {}, o, info, i,
                                                  shards, {"--fps", "30"}));
      MG_ASSIGN_OR_RETURN(ShardPart read,
                          ParseShardPart(SerializeShardPart(p), "part"));
      parts.push_back(std::move(read));
    }
    return parts;
  }
  static std::vector<std::string> Names(int n) {
    std::vector<std::string> names;
    for (int i = 0; i < n; ++i)
      names.push_back("part-" + std::to_string(i) + ".mgpart");
    return names;
  }
  static GraphSources* sources_;
};
GraphSources* GraphShardsTest::sources_ = nullptr;

TEST_F(GraphShardsTest, MergedShardsAreByteIdenticalToOneProcessBuilds) {
  GraphBuildOptions best;
  best.accept = AcceptRule::kBestFraction;
  best.keep_fraction = 0.3;
  for (const auto& [o, shards] :
       {std::pair{GraphBuildOptions{}, 1}, std::pair{GraphBuildOptions{}, 4},
        std::pair{best, 3}}) {
    ASSERT_OK_AND_ASSIGN(BuiltGraph one,
                         BuildMotionGraph(*sources_->db, {}, o, "info"));
    ASSERT_OK_AND_ASSIGN(std::vector<ShardPart> parts,
                         Shards(o, shards, "info"));
    std::size_t kept = 0;
    for (const ShardPart& p : parts) kept += p.minima.size();
    // A fixed RMS threshold lets shards drop what it rejects; best X% not.
    if (o.accept == AcceptRule::kMaxRms) {
      EXPECT_LT(kept, static_cast<std::size_t>(one.report.local_minima));
    } else {
      EXPECT_EQ(kept, static_cast<std::size_t>(one.report.local_minima));
    }
    ASSERT_OK_AND_ASSIGN(
        BuiltGraph merged,
        MergeShards(*sources_->db, {}, o, "info", parts, Names(shards)));
    EXPECT_TRUE(SerializeGraph(merged.graph) == SerializeGraph(one.graph))
        << shards << " shards";
    EXPECT_EQ(merged.report.local_minima, one.report.local_minima);
    EXPECT_EQ(merged.report.pairs_evaluated, one.report.pairs_evaluated);
    EXPECT_EQ(merged.report.stages.front().name, "headings");
  }
}

TEST_F(GraphShardsTest, PartFilesRoundTripAndRefuseCorruption) {
  ASSERT_OK_AND_ASSIGN(
      ShardPart p, BuildShard(*sources_->db, {}, GraphBuildOptions{}, "info", 1,
                              2, {"--fps", "30"}));
  const std::string bytes = SerializeShardPart(p);
  ASSERT_OK_AND_ASSIGN(ShardPart q, ParseShardPart(bytes, "p.mgpart"));
  EXPECT_EQ(SerializeShardPart(q), bytes);
  EXPECT_EQ(q.shard, 1);
  EXPECT_EQ(q.shards, 2);
  EXPECT_EQ(q.arguments, (std::vector<std::string>{"--fps", "30"}));
  ASSERT_FALSE(q.minima.empty());
  EXPECT_EQ(q.minima.back().minimum, p.minima.back().minimum);

  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;
  EXPECT_STATUS(ParseShardPart(flipped, "p.mgpart"),
                absl::StatusCode::kDataLoss, "p.mgpart: part file checksum");
  EXPECT_STATUS(ParseShardPart(bytes.substr(0, bytes.size() - 9), "p.mgpart"),
                absl::StatusCode::kDataLoss, "p.mgpart: truncated part file");
  std::string graph_magic = bytes;
  graph_magic.replace(0, 6, "MGRAPH");
  EXPECT_STATUS(ParseShardPart(graph_magic, "g.mgraph"),
                absl::StatusCode::kInvalidArgument,
                "g.mgraph: not a motiongraph part file");
  std::string version = bytes;
  version[8] = 9;
  EXPECT_STATUS(ParseShardPart(version, "p.mgpart"),
                absl::StatusCode::kInvalidArgument, "part file version 9");
}

TEST_F(GraphShardsTest, IncompleteMixedOrForeignSetsAreRefused) {
  const GraphBuildOptions o;
  ASSERT_OK_AND_ASSIGN(std::vector<ShardPart> parts, Shards(o, 3, "info"));
  const std::vector<std::string> names = Names(3);
  auto check = [&](std::vector<ShardPart> set) {
    return CheckShardSet(set, names);
  };
  EXPECT_OK(check(parts));
  EXPECT_STATUS(check({parts[0], parts[2]}), absl::StatusCode::kNotFound,
                "shard 1 of 3 missing (have 0, 2)");
  EXPECT_STATUS(check({parts[1]}), absl::StatusCode::kNotFound,
                "shards 0, 2 of 3 missing (have 1)");
  EXPECT_STATUS(check({parts[0], parts[0], parts[2]}),
                absl::StatusCode::kFailedPrecondition,
                "part-0.mgpart and part-1.mgpart are both shard 0 of 3");
  EXPECT_STATUS(check({}), absl::StatusCode::kInvalidArgument, "no part");
  ShardPart other = parts[1];
  other.build_info = "threshold: rms 0.05 m";
  EXPECT_STATUS(check({parts[0], other, parts[2]}),
                absl::StatusCode::kFailedPrecondition,
                "part-1.mgpart was built with other options or inputs than "
                "part-0.mgpart: 'threshold: rms 0.05 m' in part-1.mgpart vs "
                "'info' in part-0.mgpart");
  other = parts[1];
  other.arguments = {"--fps", "60"};
  EXPECT_STATUS(check({parts[0], other, parts[2]}),
                absl::StatusCode::kFailedPrecondition, "other arguments");
  ASSERT_OK_AND_ASSIGN(std::vector<ShardPart> halves, Shards(o, 2, "info"));
  EXPECT_STATUS(check({parts[0], halves[1], parts[2]}),
                absl::StatusCode::kFailedPrecondition,
                "part-1.mgpart is shard 1 of 2 but part-0.mgpart is of 3");
  // The merge's own inputs must be the shards' ones.
  EXPECT_STATUS(MergeShards(*sources_->db, {}, o, "other info", parts, names),
                absl::StatusCode::kFailedPrecondition,
                "differ from those the parts were built with: 'other info' in "
                "these inputs vs 'info' in the parts");
  ASSERT_OK_AND_ASSIGN(GraphSources fewer,
                       testing::Subject16("16_1[1-5]", 30.0));
  EXPECT_STATUS(MergeShards(*fewer.db, {}, o, "info", parts, names),
                absl::StatusCode::kFailedPrecondition, "these inputs make");
  EXPECT_STATUS(BuildShard(*sources_->db, {}, o, "info", 2, 2, {}),
                absl::StatusCode::kInvalidArgument, "shard 2/2");
}

// Bridges between kinds use minima above a fixed threshold, so shards align
// those too: a labelled build with bridges merges to the same bytes (walks
// and runs of subject 16, which no transition under 0.145 m joins).
TEST_F(GraphShardsTest, MergedBridgesAreByteIdenticalToOneProcessBuilds) {
  ASSERT_OK_AND_ASSIGN(
      GraphSources src,
      testing::Subject16("16_1[1-9],16_2[0-9],16_3[5-9],16_4[0-6]", 30.0));
  std::vector<std::string> labels;
  for (const Clip& c : src.db->clips())
    labels.push_back(c.name >= "16_35" ? "run" : "walk");
  GraphBuildOptions o;
  o.max_rms_m = 0.145;
  ASSERT_OK_AND_ASSIGN(BuiltGraph one,
                       BuildMotionGraph(*src.db, labels, o, "info"));
  ASSERT_GT(one.report.bridges, 0);
  std::vector<ShardPart> parts;
  for (int i = 0; i < 3; ++i) {
    ASSERT_OK_AND_ASSIGN(ShardPart p, BuildShard(*src.db, labels, o, "info", i,
                                                 3, {"--fps", "30"}));
    ASSERT_OK_AND_ASSIGN(ShardPart read,
                         ParseShardPart(SerializeShardPart(p), "part"));
    parts.push_back(std::move(read));
  }
  ASSERT_OK_AND_ASSIGN(BuiltGraph merged, MergeShards(*src.db, labels, o,
                                                      "info", parts, Names(3)));
  EXPECT_EQ(merged.report.bridges, one.report.bridges);
  EXPECT_TRUE(SerializeGraph(merged.graph) == SerializeGraph(one.graph));
}

}  // namespace
}  // namespace motiongraph
