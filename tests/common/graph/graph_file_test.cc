// Graph files: round trip, and rejection of corrupt, truncated, wrong-version
// and foreign files.
#include "common/graph/graph_file.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <random>

#include "common/base/file_io.h"
#include "tests/util/mocap_fixtures.h"

// The largest single allocation made while `g_track_allocations` is set: the
// corrupt-count test below checks that the loader never allocates more than
// the file could describe. (Replacing the global operator new is legal in a
// test program; it only forwards to malloc.)
namespace {
std::atomic<bool> g_track_allocations{false};
std::atomic<std::size_t> g_largest_allocation{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_track_allocations.load(std::memory_order_relaxed)) {
    std::size_t seen = g_largest_allocation.load();
    while (n > seen && !g_largest_allocation.compare_exchange_weak(seen, n)) {
    }
  }
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
// GCC cannot see that the replaced new above allocates with malloc.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace motiongraph {
namespace {

class GraphFileTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto src = testing::Subject16("16_15,16_16,16_21,16_22,16_31", 30.0);
    if (!src.ok()) return;
    auto built =
        BuildMotionGraph(*src->db, {}, GraphBuildOptions{}, "clips: test\n");
    if (built.ok()) bytes_ = new std::string(SerializeGraph(built->graph));
  }
  static void TearDownTestSuite() { delete bytes_; }
  void SetUp() override { ASSERT_NE(bytes_, nullptr); }
  static std::string* bytes_;
};
std::string* GraphFileTest::bytes_ = nullptr;

TEST_F(GraphFileTest, RoundTripsExactly) {
  ASSERT_OK_AND_ASSIGN(MotionGraph g, ParseGraph(*bytes_));
  const std::string again = SerializeGraph(g);
  ASSERT_EQ(again.size(), bytes_->size());
  const auto diff = std::mismatch(again.begin(), again.end(), bytes_->begin());
  EXPECT_TRUE(diff.first == again.end())
      << "first difference at byte " << (diff.first - again.begin());
  EXPECT_EQ(g.build_info(), "clips: test\n");
  const std::string dir = testing::MakeTempDir("graph_file");
  ASSERT_OK(WriteGraphFile(dir + "/g.mgraph", g));
  ASSERT_OK_AND_ASSIGN(MotionGraph h, ReadGraphFile(dir + "/g.mgraph"));
  EXPECT_EQ(h.edges().size(), g.edges().size());
  for (std::size_t e = 0; e < g.edges().size(); ++e) {
    EXPECT_EQ(h.edges()[e].dx_m, g.edges()[e].dx_m);
    EXPECT_EQ(h.edges()[e].dheading_rad, g.edges()[e].dheading_rad);
  }
}

TEST_F(GraphFileTest, RejectsCorruptTruncatedWrongVersionAndForeignFiles) {
  std::string corrupt = *bytes_;
  corrupt[corrupt.size() / 2] ^= 0x40;
  EXPECT_STATUS(ParseGraph(corrupt, "g.mgraph"), absl::StatusCode::kDataLoss,
                "checksum mismatch");
  EXPECT_STATUS(ParseGraph(bytes_->substr(0, bytes_->size() - 100), "g.mgraph"),
                absl::StatusCode::kDataLoss, "truncated");
  EXPECT_STATUS(ParseGraph(bytes_->substr(0, 10), "g.mgraph"),
                absl::StatusCode::kDataLoss, "");
  EXPECT_STATUS(ParseGraph(*bytes_ + "x", "g.mgraph"),
                absl::StatusCode::kDataLoss, "trailing");
  std::string version = *bytes_;
  version[8] = 9;
  EXPECT_STATUS(ParseGraph(version, "g.mgraph"),
                absl::StatusCode::kInvalidArgument, "version 9");
  EXPECT_STATUS(ParseGraph("HIERARCHY\nROOT hips\n", "x.bvh"),
                absl::StatusCode::kInvalidArgument,
                "not a motiongraph graph file");
  EXPECT_STATUS(ParseGraph("", "empty"), absl::StatusCode::kInvalidArgument,
                "bad magic");
}

TEST_F(GraphFileTest, FootContactsAreBuiltAndStored) {
  ASSERT_OK_AND_ASSIGN(MotionGraph g, ParseGraph(*bytes_));
  const FootContactTable& t = g.foot_contacts();
  // Subject 16: both legs, ankle and toe each, one flag per database frame.
  ASSERT_EQ(t.points.size(), 4u);
  EXPECT_EQ(t.num_frames, g.parts().num_database_frames);
  ASSERT_EQ(t.flags.size(), t.points.size() * t.num_frames);
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    int planted = 0;
    for (int f = 0; f < t.num_frames; ++f)
      planted += t.contact(f, static_cast<int>(i));
    // Walks: every point is planted for part of the time.
    EXPECT_GT(planted, t.num_frames / 5) << "point " << i;
    EXPECT_LT(planted, t.num_frames * 4 / 5) << "point " << i;
  }
}

TEST_F(GraphFileTest, OlderVersionAsksForARebuild) {
  // Version 1 files have no foot contacts.
  std::string old = *bytes_;
  old[8] = 1;
  EXPECT_STATUS(ParseGraph(old, "old.mgraph"),
                absl::StatusCode::kInvalidArgument,
                "old.mgraph: graph file format version 1; this build reads "
                "versions 2 to 3 (the file has no foot contacts): rebuild it "
                "with `motiongraph build`");
  std::string newer = *bytes_;
  newer[8] = 4;
  EXPECT_STATUS(ParseGraph(newer, "new.mgraph"),
                absl::StatusCode::kInvalidArgument,
                "new.mgraph: graph file format version 4; this build reads "
                "versions 2 to 3: rebuild the graph with this build's");
}

// The file's bytes with its payload's last `drop` bytes cut and `append`
// added, version `version`, payload size and checksum made to match.
std::string Repacked(std::string b, std::size_t drop, const std::string& append,
                     std::uint32_t version) {
  const std::size_t header = 8 + 4 + 8;
  std::string payload = b.substr(header, b.size() - header - 8);
  payload.resize(payload.size() - drop);
  payload += append;
  const std::uint64_t size = payload.size();
  const std::uint64_t sum = Fnv1a64(payload);
  std::string out = b.substr(0, header) + payload;
  std::memcpy(out.data() + 8, &version, 4);
  std::memcpy(out.data() + 12, &size, 8);
  out.append(reinterpret_cast<const char*>(&sum), 8);
  return out;
}

// Version 2 files (before bridges) are still read, as graphs without bridges:
// the same graph as the version 3 file of it.
TEST_F(GraphFileTest, VersionTwoIsReadWithoutBridges) {
  ASSERT_OK_AND_ASSIGN(MotionGraph now, ParseGraph(*bytes_));
  // Version 3 ends with the bridge list: here an empty one (a count of 0).
  ASSERT_OK_AND_ASSIGN(MotionGraph v2,
                       ParseGraph(Repacked(*bytes_, 4, "", 2), "v2.mgraph"));
  EXPECT_EQ(SerializeGraph(v2), *bytes_);
  for (const GraphTransition& t : v2.transitions()) EXPECT_FALSE(t.bridge);
  EXPECT_EQ(v2.edges().size(), now.edges().size());
}

// Bridge transitions survive the file; a bridge list out of order or naming
// no transition is corruption.
TEST_F(GraphFileTest, BridgesRoundTripAndBadBridgeListsAreCorruption) {
  ASSERT_OK_AND_ASSIGN(MotionGraph g, ParseGraph(*bytes_));
  ASSERT_GE(g.transitions().size(), 3u);
  MotionGraph::Parts parts = g.parts();
  parts.transitions[0].bridge = true;
  parts.transitions[2].bridge = true;
  ASSERT_OK_AND_ASSIGN(MotionGraph bridged,
                       MotionGraph::FromParts(std::move(parts)));
  ASSERT_OK_AND_ASSIGN(MotionGraph back,
                       ParseGraph(SerializeGraph(bridged), "b.mgraph"));
  for (std::size_t t = 0; t < back.transitions().size(); ++t)
    EXPECT_EQ(back.transitions()[t].bridge, t == 0 || t == 2) << t;
  int bridge_edges = 0;
  for (const GraphEdge& e : back.edges()) bridge_edges += back.IsBridge(e);
  EXPECT_GE(bridge_edges, 2);
  auto list = [](std::vector<std::int32_t> ids) {
    const std::uint32_t n = static_cast<std::uint32_t>(ids.size());
    std::string out(reinterpret_cast<const char*>(&n), 4);
    out.append(reinterpret_cast<const char*>(ids.data()), 4 * ids.size());
    return out;
  };
  const std::int32_t past = static_cast<std::int32_t>(g.transitions().size());
  for (const std::vector<std::int32_t>& bad :
       {std::vector<std::int32_t>{2, 0}, {1, 1}, {-1}, {past}}) {
    EXPECT_STATUS(ParseGraph(Repacked(*bytes_, 4, list(bad), 3), "b.mgraph"),
                  absl::StatusCode::kDataLoss,
                  "is out of order or not among the");
  }
}

TEST_F(GraphFileTest, ConsistentChecksumButInconsistentContentIsDataLoss) {
  // Flip bytes in the payload and re-seal the checksum: the loader's own
  // validation must catch whatever it breaks, and never crash.
  std::mt19937 rng(9);
  const std::size_t header = 8 + 4 + 8;
  const std::size_t payload = bytes_->size() - header - 8;
  std::uniform_int_distribution<std::size_t> pos(header, header + payload - 1);
  int rejected = 0;
  for (int i = 0; i < 300; ++i) {
    std::string b = *bytes_;
    for (int j = 0; j < 4; ++j) b[pos(rng)] = static_cast<char>(rng());
    const std::uint64_t sum =
        Fnv1a64(absl::string_view(b).substr(header, payload));
    std::memcpy(b.data() + header + payload, &sum, 8);
    auto g = ParseGraph(b, "g.mgraph");
    if (!g.ok()) {
      ++rejected;
      EXPECT_EQ(g.status().code(), absl::StatusCode::kDataLoss) << g.status();
    }
  }
  std::printf(
      "[graph-file] %d of 300 re-sealed random corruptions rejected (the rest "
      "hit "
      "float payload bytes and still describe a valid graph)\n",
      rejected);
  EXPECT_GT(rejected, 0);
}

// A file whose checksum is valid but whose transition count is 2^24 (the
// limit): the loader must refuse the count against the bytes left before it
// allocates 2^24 transitions (1 GiB), not run out of records afterwards.
TEST_F(GraphFileTest, HugeCountWithAValidChecksumIsRefusedBeforeAllocating) {
  ASSERT_OK_AND_ASSIGN(MotionGraph g, ParseGraph(*bytes_));
  ASSERT_FALSE(g.transitions().empty());
  // The transition section starts with its u32 count followed by the first
  // record's from_frame, to_frame and distance.
  const GraphTransition& t0 = g.transitions()[0];
  std::string pattern(4 + 4 + 4 + 8, '\0');
  const std::uint32_t count =
      static_cast<std::uint32_t>(g.transitions().size());
  std::memcpy(pattern.data(), &count, 4);
  std::memcpy(pattern.data() + 4, &t0.from_frame, 4);
  std::memcpy(pattern.data() + 8, &t0.to_frame, 4);
  std::memcpy(pattern.data() + 12, &t0.distance, 8);
  const std::size_t at = bytes_->find(pattern);
  ASSERT_NE(at, std::string::npos);
  ASSERT_EQ(bytes_->find(pattern, at + 1), std::string::npos);
  std::string b = *bytes_;
  const std::uint32_t huge = 1u << 24;
  std::memcpy(b.data() + at, &huge, 4);
  const std::size_t header = 8 + 4 + 8;
  const std::size_t payload = b.size() - header - 8;
  const std::uint64_t sum =
      Fnv1a64(absl::string_view(b).substr(header, payload));
  std::memcpy(b.data() + header + payload, &sum, 8);

  g_largest_allocation = 0;
  g_track_allocations = true;
  const absl::StatusOr<MotionGraph> parsed = ParseGraph(b, "g.mgraph");
  g_track_allocations = false;
  EXPECT_STATUS(parsed, absl::StatusCode::kDataLoss,
                "g.mgraph: corrupt graph file: 16777216 transitions at byte ");
  EXPECT_THAT(parsed.status().message(), ::testing::HasSubstr("remain"));
  EXPECT_LE(g_largest_allocation.load(), b.size())
      << "the loader allocated more than the whole file";
}

// Found by graph_fuzzer (timeout): an edge whose end heading is 1e30 rad
// made MotionGraph::FromParts wrap the angle by 2π steps forever. The last
// edge's end_yaw_rad is the 4 bytes before the foot contacts section (10
// doubles, a point count, 9 bytes per point, the frame count, a flag count and
// one byte per flag) and the bridge list.
TEST_F(GraphFileTest, HugeEdgeHeadingIsCorruptionNotAHang) {
  ASSERT_OK_AND_ASSIGN(MotionGraph g, ParseGraph(*bytes_));
  const FootContactTable& t = g.foot_contacts();
  // And the bridge list after them: a count of 0 here.
  const std::size_t contacts =
      10 * 8 + 4 + 9 * t.points.size() + 4 + 4 + t.flags.size() + 4;
  for (const float yaw : {1e30f, std::numeric_limits<float>::infinity(),
                          std::numeric_limits<float>::quiet_NaN()}) {
    std::string b = *bytes_;
    const std::size_t header = 8 + 4 + 8;
    const std::size_t payload = b.size() - header - 8;
    std::memcpy(b.data() + header + payload - contacts - 4, &yaw, 4);
    const std::uint64_t sum =
        Fnv1a64(absl::string_view(b).substr(header, payload));
    std::memcpy(b.data() + header + payload, &sum, 8);
    EXPECT_STATUS(ParseGraph(b, "g.mgraph"), absl::StatusCode::kDataLoss,
                  "is not a finite floor pose");
  }
}

// Found by graph_fuzzer (invariant trap, after 1.2 M runs): a joint marked as
// an end site but carrying channels was accepted. Here the first joint with
// channels (the root) gets its end-site flag set (the skeleton is the payload's
// second record, after the build record; the checksum is recomputed).
TEST_F(GraphFileTest, EndSiteWithChannelsIsCorruption) {
  ASSERT_OK_AND_ASSIGN(MotionGraph g, ParseGraph(*bytes_));
  const Skeleton& s = g.skeleton();
  const std::size_t header = 8 + 4 + 8;
  std::size_t at = header + 4 + g.build_info().size();
  at += 4 + s.name().size() + 1 + 8 + 1 + 4 + s.source().path.size() + 4;
  std::size_t flag = 0;
  for (int j = 0; j < s.num_joints() && flag == 0; ++j) {
    at += 4 + s.names()[j].size() + 4 + sizeof(glm::vec3) + sizeof(glm::quat);
    if (!s.channels(j).empty()) flag = at;
    at += 1 + 4 + s.channels(j).size() * sizeof(Channel);
  }
  ASSERT_GT(flag, 0u) << "no joint with channels";
  // With the flag set, and with a flag byte no writer produces.
  for (const auto& [value, message] :
       {std::pair{'\x01', "is an end site with channels"},
        std::pair{'\x02', "has end-site flag 2"}}) {
    std::string b = *bytes_;
    ASSERT_EQ(b[flag], 0);
    b[flag] = value;
    const std::size_t payload = b.size() - header - 8;
    const std::uint64_t sum =
        Fnv1a64(absl::string_view(b).substr(header, payload));
    std::memcpy(b.data() + header + payload, &sum, 8);
    EXPECT_STATUS(ParseGraph(b, "g.mgraph"), absl::StatusCode::kDataLoss,
                  message);
  }
}

TEST(GraphFileReadTest, MissingFileAndDirectory) {
  EXPECT_STATUS(ReadGraphFile("/nonexistent/g.mgraph"),
                absl::StatusCode::kNotFound, "g.mgraph");
  EXPECT_STATUS(ReadGraphFile("/tmp"), absl::StatusCode::kFailedPrecondition,
                "directory");
}

}  // namespace
}  // namespace motiongraph
