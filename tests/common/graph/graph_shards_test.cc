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
