// Path search: branch and bound equals exhaustive search, continuity of
// synthesised motion, halting, guards, chunks delivered in order, and real-data
// path following.
#include "common/synthesis/path_search.h"

#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "common/io/bvh_reader.h"
#include "common/io/bvh_writer.h"
#include "common/motion/kinematics.h"
#include "common/synthesis/path_io.h"
#include "common/synthesis/usable_edges.h"
#include "tests/util/mocap_fixtures.h"
#include "tests/util/synthetic_graph.h"

namespace motiongraph {
namespace {

absl::StatusOr<BuiltGraph> SyntheticGraph(std::uint32_t seed) {
  auto db = testing::RandomDatabase(seed, 4, 40);
  if (db == nullptr) return absl::InternalError("synthetic database");
  GraphBuildOptions o;
  o.window_s = 0.3;
  o.accept = AcceptRule::kBestFraction;
  o.keep_fraction = 0.35;
  return BuildMotionGraph(*db, {}, o);
}

std::vector<glm::dvec2> RandomPath(std::mt19937& rng) {
  std::uniform_int_distribution<int> kind(0, 2);
  std::uniform_real_distribution<double> size(1.0, 3.0);
  switch (kind(rng)) {
    case 0:
      return CirclePath(size(rng));
    case 1:
      return LinePath(2 * size(rng));
    default:
      return ZigzagPath(size(rng), 3, 0.6);
  }
}

// One random path on one synthetic graph.
struct RandomCase {
  std::uint32_t seed;  // the graph's
  const MotionGraph& graph;
  const EdgeTracks& tracks;
  const Path& path;
};

// Calls `check` for `trials` random paths on each of the synthetic graphs of
// seeds 1..12 (some random databases have no accepted transition and are
// skipped); the paths come from an rng seeded with `path_seed`.
void ForEachRandomCase(std::uint32_t path_seed, int trials,
                       const std::function<void(const RandomCase&)>& check) {
  std::mt19937 rng(path_seed);
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    auto built = SyntheticGraph(seed);
    if (!built.ok()) continue;
    const EdgeTracks tracks = EdgeTracks::Build(built->graph);
    for (int trial = 0; trial < trials; ++trial) {
      ASSERT_OK_AND_ASSIGN(Path path,
                           Path::FromPolyline(RandomPath(rng), 0.01));
      check(RandomCase{seed, built->graph, tracks, path});
    }
  }
}

bool SameEdges(const Walk& a, const Walk& b) {
  if (a.edges.size() != b.edges.size()) return false;
  for (std::size_t i = 0; i < a.edges.size(); ++i) {
    if (a.edges[i].edge != b.edges[i].edge) return false;
  }
  return true;
}

// The branch and bound with `o` on case `c`, expected to find the walk and
// error exhaustive search does, with no guard firing and no more expansions.
SearchResult ExpectEqualsExhaustive(const RandomCase& c, SearchOptions o) {
  absl::StatusOr<SearchResult> bb = SearchPath(c.graph, c.tracks, c.path, o);
  o.exhaustive = true;
  absl::StatusOr<SearchResult> ex = SearchPath(c.graph, c.tracks, c.path, o);
  EXPECT_TRUE(bb.ok() && ex.ok()) << "seed " << c.seed;
  if (!bb.ok() || !ex.ok()) return SearchResult{};
  EXPECT_FALSE(bb->expansion_guard || bb->time_guard || ex->expansion_guard ||
               ex->time_guard);
  EXPECT_TRUE(SameEdges(bb->walk, ex->walk)) << "seed " << c.seed;
  EXPECT_DOUBLE_EQ(bb->total_error_m2, ex->total_error_m2) << "seed " << c.seed;
  EXPECT_LE(bb->expansions, ex->expansions) << "seed " << c.seed;
  return *bb;
}

// Exact on random graphs, for Kovar's objective and with a cost-to-go, with
// and without the lower bound on the error still to come.
class BranchAndBoundTest
    : public ::testing::TestWithParam<std::tuple<double, bool>> {};

TEST_P(BranchAndBoundTest, EqualsExhaustiveSearch) {
  int compared = 0;
  ForEachRandomCase(17, 2, [&](const RandomCase& c) {
    SearchOptions o;
    o.horizon_s = 1.2;  // 12 frames: exhaustive search stays small.
    o.keep_ratio = 0.5;
    o.max_motion_s = 8;
    o.cost_to_go_s = std::get<0>(GetParam());
    o.lower_bound = std::get<1>(GetParam());
    const SearchResult bb = ExpectEqualsExhaustive(c, o);
    ++compared;
  });
  EXPECT_GE(compared, 10);
}

INSTANTIATE_TEST_SUITE_P(
    Objectives, BranchAndBoundTest,
    ::testing::Combine(::testing::Values(0.0, 0.5), ::testing::Bool()),
    [](const auto& param_info) {
      return std::string(std::get<0>(param_info.param) > 0 ? "CostToGo"
                                                           : "Kovar") +
             (std::get<1>(param_info.param) ? "WithLowerBound" : "");
    });

// Exact with the beam's incumbent too: horizons of 1.5 s, from which every
// horizon is beam-primed (the cases above are shorter), against exhaustive
// search; and the beam ran (fewer expansions with it over the cases).
TEST(PathSearchTest, BeamPrimedSearchEqualsExhaustiveSearch) {
  int compared = 0;
  std::int64_t with_beam = 0, without = 0;
  ForEachRandomCase(53, 1, [&](const RandomCase& c) {
    SearchOptions o;
    o.horizon_s = 1.5;
    o.first_horizon_s = 1.5;
    o.max_motion_s = 4;
    o.cost_to_go_s = 0.5;
    o.max_expansions_per_horizon = 100'000'000;
    o.max_cpu_s_per_horizon = 600;
    const SearchResult bb = ExpectEqualsExhaustive(c, o);
    o.beam_prime = false;
    ASSERT_OK_AND_ASSIGN(SearchResult plain,
                         SearchPath(c.graph, c.tracks, c.path, o));
    with_beam += bb.expansions;
    without += plain.expansions;
    ++compared;
  });
  EXPECT_GE(compared, 10);
  EXPECT_LT(with_beam, without) << "the beam must have run";
}

// Exact where a walk halts in the first horizon, whose objective charges a
// halting walk its mean per frame (the random paths above are too long for
// it to ever apply): short lines in random directions on the same graphs.
TEST(PathSearchTest, EqualsExhaustiveSearchWhereTheFirstHorizonHalts) {
  int compared = 0, halted_first = 0;
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> angle(0.0, 2 * std::numbers::pi);
  std::uniform_real_distribution<double> length(0.5, 1.2);
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    auto built = SyntheticGraph(seed);
    if (!built.ok() || built->graph.edges().empty()) continue;
    const EdgeTracks tracks = EdgeTracks::Build(built->graph);
    for (int trial = 0; trial < 3; ++trial) {
      const double a = angle(rng), l = length(rng);
      ASSERT_OK_AND_ASSIGN(Path path,
                           Path::FromPolyline(
                               std::vector<glm::dvec2>{
                                   {0, 0}, {l * std::sin(a), l * std::cos(a)}},
                               0.01));
      SearchOptions o;
      o.horizon_s = 1.2;
      o.first_horizon_s = 1.2;
      o.max_motion_s = 8;
      ASSERT_OK_AND_ASSIGN(SearchResult bb,
                           SearchPath(built->graph, tracks, path, o));
      o.exhaustive = true;
      ASSERT_OK_AND_ASSIGN(SearchResult ex,
                           SearchPath(built->graph, tracks, path, o));
      EXPECT_TRUE(SameEdges(bb.walk, ex.walk)) << "seed " << seed;
      EXPECT_DOUBLE_EQ(bb.total_error_m2, ex.total_error_m2);
      // Halted within the first step's horizon (its levels count as
      // horizons, so frames tell).
      halted_first +=
          ex.halted &&
          ex.num_frames <=
              std::lround(o.first_horizon_s * built->graph.frame_rate_hz());
      ++compared;
    }
  }
  EXPECT_GE(compared, 10);
  EXPECT_GE(halted_first, 5) << "the first horizon's halting objective must "
                                "be exercised";
}

// Expansions over the random cases of `seed` with the search `o` and with
// `off` applied to it (an exact pruning aid turned off), expecting the same
// walk and error in every case and, with `each_fewer`, no more expansions
// with the aid in any. Counts the cases in `compared`.
struct Expansions {
  std::int64_t with = 0, without = 0;
  int compared = 0;
};
Expansions SameWalksWithAndWithout(const char* aid, std::uint32_t seed,
                                   const SearchOptions& o,
                                   void (*off)(SearchOptions&),
                                   bool each_fewer) {
  Expansions out;
  ForEachRandomCase(seed, 2, [&](const RandomCase& c) {
    ASSERT_OK_AND_ASSIGN(SearchResult a,
                         SearchPath(c.graph, c.tracks, c.path, o));
    SearchOptions without = o;
    off(without);
    ASSERT_OK_AND_ASSIGN(SearchResult b,
                         SearchPath(c.graph, c.tracks, c.path, without));
    EXPECT_TRUE(SameEdges(a.walk, b.walk)) << "seed " << c.seed;
    EXPECT_DOUBLE_EQ(a.total_error_m2, b.total_error_m2) << "seed " << c.seed;
    if (each_fewer) EXPECT_LE(a.expansions, b.expansions) << "seed " << c.seed;
    out.with += a.expansions;
    out.without += b.expansions;
    ++out.compared;
  });
  std::printf("[search] %s: %lld expansions against %lld without\n", aid,
              static_cast<long long>(out.with),
              static_cast<long long>(out.without));
  return out;
}

// The lower bound prunes (fewer expansions over the random cases) and never
// changes the walk found. It must prune more than half: the bound from the
// path's shape does (0.37 of the expansions without a bound); the weaker
// d − 2·M_k alone left 0.77.
TEST(PathSearchTest, LowerBoundPrunesWithoutChangingTheWalk) {
  SearchOptions o;
  o.horizon_s = 1.5;
  o.max_motion_s = 8;
  o.cost_to_go_s = 0.5;
  const Expansions e = SameWalksWithAndWithout(
      "lower bound", 23, o, [](SearchOptions& x) { x.lower_bound = false; },
      true);
  EXPECT_LT(e.with, e.without / 2);
}

// The beam's incumbent never changes the walk found (it is only an upper
// bound), and over these random cases the depth-first search expands less
// with it.
TEST(PathSearchTest, BeamPrimingKeepsTheWalk) {
  SearchOptions o;
  o.horizon_s = 1.5;
  o.first_horizon_s = 1.5;
  o.max_motion_s = 8;
  o.cost_to_go_s = 0.5;
  const Expansions e = SameWalksWithAndWithout(
      "beam priming", 41, o, [](SearchOptions& x) { x.beam_prime = false; },
      false);
  EXPECT_GE(e.compared, 10);
  EXPECT_LT(e.with, e.without);
}

// first_horizon_s bounds only the first step: with the same first horizon the
// first chunk is the same walk found with the same expansions whatever the
// horizon; a deeper first step costs more and the later steps differ.
TEST(PathSearchTest, FirstHorizonBoundsOnlyTheFirstStep) {
  int compared = 0, later_differ = 0;
  ForEachRandomCase(31, 2, [&](const RandomCase& c) {
    auto run = [&](double horizon_s, double first_s, SearchChunk* first) {
      SearchOptions o;
      o.horizon_s = horizon_s;
      o.first_horizon_s = first_s;
      o.max_motion_s = 6;
      bool seen = false;
      auto r = SearchPath(c.graph, c.tracks, c.path, o,
                          [&](const SearchChunk& chunk) {
                            if (!seen) *first = chunk;
                            seen = true;
                            return true;
                          });
      EXPECT_TRUE(r.ok()) << r.status();
      return *r;
    };
    SearchChunk short_first, deep_first, same;
    const SearchResult a = run(1.2, 0.8, &short_first);
    const SearchResult b = run(0.8, 0.8, &same);
    const SearchResult d = run(1.2, 1.2, &deep_first);
    EXPECT_EQ(a.first_chunk_expansions, b.first_chunk_expansions)
        << "seed " << c.seed;
    ASSERT_EQ(short_first.edges.size(), same.edges.size()) << "seed " << c.seed;
    for (std::size_t i = 0; i < same.edges.size(); ++i)
      EXPECT_EQ(short_first.edges[i].edge, same.edges[i].edge);
    EXPECT_GE(d.first_chunk_expansions, a.first_chunk_expansions)
        << "seed " << c.seed;
    later_differ += !SameEdges(a.walk, b.walk);
    ++compared;
  });
  EXPECT_GE(compared, 10);
  EXPECT_GT(later_differ, 0);  // the later steps did use the longer horizon
}

// The cost-to-go changes which walk is best: over one horizon, the walk found
// with it has the lower augmented objective (error plus the last deviation
// counted cost_to_go_s · fps more times), the walk found without it the lower
// plain error, and on some paths the two differ.
TEST(PathSearchTest, CostToGoChargesTheLastDeviation) {
  int compared = 0, differ = 0;
  ForEachRandomCase(5, 3, [&](const RandomCase& c) {
    SearchOptions o;
    o.horizon_s = 1.2;
    o.keep_ratio = 1;
    o.max_motion_s = o.horizon_s;  // One horizon, all of it committed.
    ASSERT_OK_AND_ASSIGN(SearchResult plain,
                         SearchPath(c.graph, c.tracks, c.path, o));
    o.cost_to_go_s = 0.5;
    ASSERT_OK_AND_ASSIGN(SearchResult with,
                         SearchPath(c.graph, c.tracks, c.path, o));
    if (plain.halted || with.halted) return;
    const double frames = o.cost_to_go_s * c.graph.frame_rate_hz();
    auto objectives = [&](const SearchResult& r) {
      const std::vector<double> dev =
          WalkDeviations(c.graph, c.tracks, r.followed_path, r.walk);
      double sum = 0;
      for (double d : dev) sum += d;
      return std::pair{sum, sum + frames * dev.back()};
    };
    const auto [plain_error, plain_total] = objectives(plain);
    const auto [with_error, with_total] = objectives(with);
    EXPECT_LE(plain_error, with_error + 1e-9) << "seed " << c.seed;
    EXPECT_LE(with_total, plain_total + 1e-9) << "seed " << c.seed;
    differ += SameEdges(plain.walk, with.walk) ? 0 : 1;
    ++compared;
  });
  EXPECT_GE(compared, 10);
  EXPECT_GE(differ, 1);
}

TEST(PathSearchTest, ChunksArriveInOrderAndAddUpToTheResult) {
  ASSERT_OK_AND_ASSIGN(BuiltGraph built, SyntheticGraph(3));
  const EdgeTracks tracks = EdgeTracks::Build(built.graph);
  ASSERT_OK_AND_ASSIGN(Path path, Path::FromPolyline(LinePath(6.0), 0.01));
  int next_frame = 0, chunks = 0;
  double error = 0;
  bool saw_final = false;
  SearchOptions o;
  ASSERT_OK_AND_ASSIGN(
      SearchResult r,
      SearchPath(built.graph, tracks, path, o, [&](const SearchChunk& c) {
        EXPECT_FALSE(saw_final);
        EXPECT_EQ(c.first_frame, next_frame);
        next_frame += c.num_frames;
        error += c.error_m2;
        saw_final = c.final;
        ++chunks;
        return true;
      }));
  EXPECT_TRUE(saw_final);
  EXPECT_EQ(next_frame, r.num_frames);
  EXPECT_EQ(chunks, r.horizons);
  EXPECT_NEAR(error, r.total_error_m2, 1e-9 * std::max(1.0, error));
  const std::vector<double> dev =
      WalkDeviations(built.graph, tracks, path, r.walk);
  double sum = 0;
  for (double d : dev) sum += d;
  EXPECT_NEAR(sum, r.total_error_m2, 1e-6 * std::max(1.0, sum));
}

TEST(PathSearchTest, StoppingFromTheCallbackCancels) {
  ASSERT_OK_AND_ASSIGN(BuiltGraph built, SyntheticGraph(3));
  const EdgeTracks tracks = EdgeTracks::Build(built.graph);
  ASSERT_OK_AND_ASSIGN(Path path, Path::FromPolyline(LinePath(20.0), 0.01));
  int chunks = 0;
  ASSERT_OK_AND_ASSIGN(
      SearchResult r,
      SearchPath(built.graph, tracks, path, SearchOptions{},
                 [&](const SearchChunk&) { return ++chunks < 2; }));
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(chunks, 2);
  std::atomic<bool> cancel{true};
  SearchOptions o;
  o.cancel = &cancel;
  o.exhaustive = true;  // Enough expansions to reach a cancellation check.
  ASSERT_OK_AND_ASSIGN(SearchResult c,
                       SearchPath(built.graph, tracks, path, o));
  EXPECT_TRUE(c.cancelled);
}

TEST(PathSearchTest, GuardsFireAndAreReported) {
  ASSERT_OK_AND_ASSIGN(BuiltGraph built, SyntheticGraph(5));
  const EdgeTracks tracks = EdgeTracks::Build(built.graph);
  ASSERT_OK_AND_ASSIGN(Path path, Path::FromPolyline(CirclePath(2.0), 0.01));
  SearchOptions o;
  o.horizon_s = 3.0;
  o.max_expansions_per_horizon = 3;
  ASSERT_OK_AND_ASSIGN(SearchResult r,
                       SearchPath(built.graph, tracks, path, o));
  EXPECT_TRUE(r.expansion_guard);
  EXPECT_GT(r.num_frames, 0);
  o = {};
  o.max_motion_s = 1.0;
  ASSERT_OK_AND_ASSIGN(SearchResult capped,
                       SearchPath(built.graph, tracks, path, o));
  EXPECT_TRUE(capped.motion_cap);
  EXPECT_FALSE(capped.halted);
  // Exactly the cap: the edge that crosses it is cut.
  const int cap_frames =
      static_cast<int>(std::ceil(1.0 * built.graph.frame_rate_hz()));
  EXPECT_EQ(capped.num_frames, cap_frames);
  EXPECT_EQ(capped.walk.num_frames(), cap_frames);
}

TEST(PathSearchTest, RejectsBadOptions) {
  ASSERT_OK_AND_ASSIGN(BuiltGraph built, SyntheticGraph(3));
  const EdgeTracks tracks = EdgeTracks::Build(built.graph);
  ASSERT_OK_AND_ASSIGN(Path path, Path::FromPolyline(LinePath(2.0), 0.01));
  SearchOptions o;
  o.horizon_s = 0;
  EXPECT_STATUS(SearchPath(built.graph, tracks, path, o),
                absl::StatusCode::kInvalidArgument, "horizon_s");
  o = {};
  o.keep_ratio = 1.5;
  EXPECT_STATUS(SearchPath(built.graph, tracks, path, o),
                absl::StatusCode::kInvalidArgument, "keep_ratio");
  o = {};
  o.halt_radius_m = -1;
  EXPECT_STATUS(SearchPath(built.graph, tracks, path, o),
                absl::StatusCode::kInvalidArgument, "halt_radius_m");
  // A path shorter than the halt radius would be "reached" where it starts
  // (a path in kilometres); as long as the radius it is walked.
  o = {};
  ASSERT_OK_AND_ASSIGN(Path tiny, Path::FromPolyline(LinePath(0.05), 0.01));
  EXPECT_STATUS(SearchPath(built.graph, tracks, tiny, o),
                absl::StatusCode::kInvalidArgument,
                "path is 0.05 m long, shorter than halt_radius_m (0.3 m)");
  o.halt_radius_m = 0.05;
  EXPECT_OK(SearchPath(built.graph, tracks, tiny, o).status());
  o = {};
  o.cost_to_go_s = -0.5;
  EXPECT_STATUS(SearchPath(built.graph, tracks, path, o),
                absl::StatusCode::kInvalidArgument, "cost_to_go_s -0.5");
  o.cost_to_go_s = std::nan("");
  EXPECT_STATUS(SearchPath(built.graph, tracks, path, o),
                absl::StatusCode::kInvalidArgument, "cost_to_go_s");
  o = {};
  o.overshoot_m = -1;
  EXPECT_STATUS(SearchPath(built.graph, tracks, path, o),
                absl::StatusCode::kInvalidArgument, "overshoot_m -1");
  o.overshoot_m = 1001;
  EXPECT_STATUS(SearchPath(built.graph, tracks, path, o),
                absl::StatusCode::kInvalidArgument, "overshoot_m 1001");
  o = {};
  o.cost_to_go_s = 61;
  EXPECT_STATUS(SearchPath(built.graph, tracks, path, o),
                absl::StatusCode::kInvalidArgument, "cost_to_go_s 61");
  o = {};
  o.min_locomotion_speed_m_s = -1;
  EXPECT_STATUS(SearchPath(built.graph, tracks, path, o),
                absl::StatusCode::kInvalidArgument,
                "min_locomotion_speed_m_s -1");
  o = {};
  o.divergence_m = std::nan("");
  EXPECT_STATUS(SearchPath(built.graph, tracks, path, o),
                absl::StatusCode::kInvalidArgument, "divergence_m");
  o = {};
  o.max_off_path_s = 0;
  EXPECT_STATUS(SearchPath(built.graph, tracks, path, o),
                absl::StatusCode::kInvalidArgument, "max_off_path_s 0");
}

// Root position and heading never jump between consecutive frames, across edge
// boundaries.
void ExpectContinuous(const MotionGraph& g, const Clip& motion,
                      double max_step_m, double max_turn_rad) {
  double worst_step = 0, worst_turn = 0;
  for (int f = 1; f < motion.num_frames(); ++f) {
    const glm::vec3 d = motion.root_positions[f] - motion.root_positions[f - 1];
    worst_step = std::max<double>(worst_step, std::hypot(d.x, d.z));
    double turn = YawOf(glm::dquat(motion.rotations(f)[0])) -
                  YawOf(glm::dquat(motion.rotations(f - 1)[0]));
    while (turn > kPi) turn -= 2 * kPi;
    while (turn < -kPi) turn += 2 * kPi;
    worst_turn = std::max(worst_turn, std::fabs(turn));
  }
  EXPECT_LT(worst_step, max_step_m);
  EXPECT_LT(worst_turn, max_turn_rad);
  (void)g;
}

TEST(PathSearchTest, RandomWalksAreContinuousAndReproducible) {
  ASSERT_OK_AND_ASSIGN(GraphSources src,
                       testing::Subject16(testing::kWalkClips, 30.0));
  ASSERT_OK_AND_ASSIGN(BuiltGraph built,
                       BuildMotionGraph(*src.db, {}, GraphBuildOptions{}));
  ASSERT_OK_AND_ASSIGN(Walk a, RandomWalk(built.graph, 20.0, 42));
  ASSERT_OK_AND_ASSIGN(Walk b, RandomWalk(built.graph, 20.0, 42));
  ASSERT_OK_AND_ASSIGN(Walk c, RandomWalk(built.graph, 20.0, 43));
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (std::size_t i = 0; i < a.edges.size(); ++i)
    EXPECT_EQ(a.edges[i].edge, b.edges[i].edge);
  EXPECT_GE(a.num_frames(), 600);
  bool differs = a.edges.size() != c.edges.size();
  for (std::size_t i = 0; !differs && i < a.edges.size(); ++i)
    differs = a.edges[i].edge != c.edges[i].edge;
  EXPECT_TRUE(differs);
  // Walking at most ~2 m/s: under 0.1 m per frame at 30 Hz; heading under 0.3
  // rad per frame.
  ExpectContinuous(built.graph, WalkToClip(built.graph, a), 0.1, 0.3);
  EXPECT_STATUS(RandomWalk(built.graph, 0, 1),
                absl::StatusCode::kInvalidArgument, "seconds");
}

TEST(PathSearchTest, FollowsACircleOnRealWalksContinuouslyAndHalts) {
  ASSERT_OK_AND_ASSIGN(GraphSources src,
                       testing::Subject16(testing::kWalkClips, 30.0));
  ASSERT_OK_AND_ASSIGN(BuiltGraph built,
                       BuildMotionGraph(*src.db, {}, GraphBuildOptions{}));
  const EdgeTracks tracks = EdgeTracks::Build(built.graph);
  ASSERT_OK_AND_ASSIGN(Path path, Path::FromPolyline(CirclePath(1.41), 0.01));
  ASSERT_OK_AND_ASSIGN(SearchResult r,
                       SearchPath(built.graph, tracks, path, SearchOptions{}));
  EXPECT_TRUE(r.halted);
  const std::vector<double> dev =
      WalkDeviations(built.graph, tracks, path, r.walk);
  double sum = 0;
  for (double d : dev) sum += d;
  const double rms = std::sqrt(sum / dev.size());
  std::printf(
      "[search] circle r=1.41 m on walks at 30 Hz: %d frames, RMS deviation "
      "%.4f m, "
      "%lld expansions, %.1f ms CPU\n",
      r.num_frames, rms, static_cast<long long>(r.expansions), 1000 * r.cpu_s);
  EXPECT_LT(rms, 0.05);
  ExpectContinuous(built.graph, WalkToClip(built.graph, r.walk), 0.1, 0.3);
  // It ends near the path's end after covering most of it.
  const Clip motion = WalkToClip(built.graph, r.walk);
  const glm::vec3 last = motion.root_positions.back();
  EXPECT_LT(glm::length(glm::dvec2(last.x, last.z) - path.end()), 0.3 + 1e-6);
  // The exported BVH loads back through our reader with the same joint
  // positions.
  ASSERT_OK_AND_ASSIGN(std::string bvh,
                       WriteBvh(built.graph.skeleton(), motion));
  ASSERT_OK_AND_ASSIGN(BvhData back, ParseBvh("synth.bvh", bvh));
  const Skeleton& sk = built.graph.skeleton();
  std::vector<glm::vec3> pa(static_cast<std::size_t>(motion.num_frames()) *
                            sk.num_joints());
  std::vector<glm::vec3> pb(static_cast<std::size_t>(back.clip.num_frames()) *
                            back.skeleton.num_joints());
  ForwardKinematicsClip(sk, motion, pa);
  ForwardKinematicsClip(back.skeleton, back.clip, pb);
  ASSERT_EQ(back.clip.num_frames(), motion.num_frames());
  double worst = 0;
  for (int j = 0; j < sk.num_joints(); ++j) {
    const int jb = back.skeleton.FindJoint(sk.names()[j]);
    ASSERT_GE(jb, 0) << sk.names()[j];
    for (int f = 0; f < motion.num_frames(); ++f) {
      worst = std::max<double>(
          worst, glm::length(pa[f * sk.num_joints() + j] -
                             pb[f * back.skeleton.num_joints() + jb]));
    }
  }
  EXPECT_LT(worst, 1e-4);
}

// Past the path's length every path point is its end, and a walk that cannot
// get within the halting radius of it used to circle it until the motion cap.
// The smallest halting radius accepted (1 cm) on the drawn corners of six 2 m
// legs at ±60° (not smoothed to a walkable path) makes that happen: the walk
// now ends after a circle that comes no closer, and says so.
TEST(PathSearchTest, AWalkCirclingTheEndIsEnded) {
  ASSERT_OK_AND_ASSIGN(GraphSources src,
                       testing::Subject16(testing::kWalkClips, 30.0));
  ASSERT_OK_AND_ASSIGN(BuiltGraph built,
                       BuildMotionGraph(*src.db, {}, GraphBuildOptions{}));
  const EdgeTracks tracks = EdgeTracks::Build(built.graph);
  ASSERT_OK_AND_ASSIGN(Path path,
                       Path::FromPolyline(ZigzagPath(2.0, 6, kPi / 3), 0.01));
  SearchOptions o;
  o.halt_radius_m = search_parameters::kHaltRadius.min;
  o.min_turn_radius_m = 0;
  ASSERT_OK_AND_ASSIGN(SearchResult r,
                       SearchPath(built.graph, tracks, path, o));
  const double seconds = r.num_frames / built.graph.frame_rate_hz();
  std::printf(
      "[search] zigzag 2 m x 6 at 60 deg, halting radius 1 cm: %.1f s, %s, "
      "%.2f m from the end\n",
      seconds, r.halted ? "halted" : (r.overshoot ? "circled the end" : "cap"),
      r.end_distance_m);
  EXPECT_FALSE(r.motion_cap);
  EXPECT_FALSE(r.halted);
  EXPECT_TRUE(r.overshoot);
  EXPECT_GT(r.end_distance_m, o.halt_radius_m);
  EXPECT_LT(r.end_distance_m, 2.0);
  // Without the rule the same search runs into the cap.
  o.overshoot_m = 0;
  o.max_motion_s = 30;
  ASSERT_OK_AND_ASSIGN(SearchResult old,
                       SearchPath(built.graph, tracks, path, o));
  EXPECT_TRUE(old.motion_cap);
  EXPECT_GT(old.num_frames, r.num_frames);
}

}  // namespace
}  // namespace motiongraph

namespace motiongraph {
namespace {

// A random database of four clips labelled "a", "a", "b", "b", built keeping
// the best `keep_fraction` of local minima, with `bridges` per pair of kinds
// (of any RMS distance: random clips are far apart).
absl::StatusOr<BuiltGraph> LabelledRandomGraph(std::uint32_t seed,
                                               double keep_fraction,
                                               int bridges) {
  auto db = testing::RandomDatabase(seed, 4, 40);
  if (db == nullptr) return absl::InternalError("no random database");
  GraphBuildOptions b;
  b.window_s = 0.3;
  b.accept = AcceptRule::kBestFraction;
  b.keep_fraction = keep_fraction;
  b.bridges_per_kind_pair = bridges;
  b.bridge_max_rms_m = 10;
  return BuildMotionGraph(*db, {"a", "a", "b", "b"}, b);
}

// Random graphs whose first two clips are "a" and last two "b": a path that
// asks for "a" then "b" gets more frames of the kind it asks for than one that
// asks for nothing, and branch and bound stays exact with the label costs.
// (These labelled graphs have no node fast enough for the locomotion-core
// progress table, which once made the progress pruning cut feasible walks.)
TEST(PathSearchLabelsTest, PathLabelsAreServedAndTheSearchStaysExact) {
  int without = 0, with = 0, frames = 0, compared = 0;
  std::int64_t expansions_with = 0, expansions_without = 0;
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    // Without bridges, which a path-labelled search may use and a plain one
    // not (so the recount below would not be the plain walk's): with them,
    // BridgesKeepTheSearchExact.
    auto built = LabelledRandomGraph(seed, 0.35, /*bridges=*/0);
    if (!built.ok()) continue;
    const EdgeTracks tracks = EdgeTracks::Build(built->graph);
    ASSERT_OK_AND_ASSIGN(Path path, Path::FromPolyline(LinePath(6.0), 0.01));
    SearchOptions o;
    o.horizon_s = 1.2;
    o.max_motion_s = 8;
    ASSERT_OK_AND_ASSIGN(SearchResult plain,
                         SearchPath(built->graph, tracks, path, o));
    o.path_labels = {{0.0, 3.0, "a"}, {3.0, 6.0, "b"}};
    o.label_mismatch_m2 = 1.0;
    ASSERT_OK_AND_ASSIGN(SearchResult labelled,
                         SearchPath(built->graph, tracks, path, o));
    // Count the plain walk's mismatches the same way.
    o.label_mismatch_m2 = 0;
    ASSERT_OK_AND_ASSIGN(SearchResult counted,
                         SearchPath(built->graph, tracks, path, o));
    EXPECT_TRUE(SameEdges(counted.walk, plain.walk));
    without += counted.label_mismatch_frames;
    with += labelled.label_mismatch_frames;
    frames += labelled.num_frames;
    o.label_mismatch_m2 = 1.0;
    o.exhaustive = true;
    ASSERT_OK_AND_ASSIGN(SearchResult ex,
                         SearchPath(built->graph, tracks, path, o));
    EXPECT_FALSE(ex.expansion_guard || ex.time_guard ||
                 labelled.expansion_guard || labelled.time_guard)
        << "seed " << seed;
    EXPECT_TRUE(SameEdges(ex.walk, labelled.walk)) << "seed " << seed;
    EXPECT_DOUBLE_EQ(ex.total_error_m2, labelled.total_error_m2);
    // The bound on mismatches to come changes nothing but the work.
    o.exhaustive = false;
    o.label_lower_bound = false;
    ASSERT_OK_AND_ASSIGN(SearchResult unbounded,
                         SearchPath(built->graph, tracks, path, o));
    EXPECT_TRUE(SameEdges(unbounded.walk, labelled.walk)) << "seed " << seed;
    EXPECT_LE(labelled.expansions, unbounded.expansions) << "seed " << seed;
    expansions_with += labelled.expansions;
    expansions_without += unbounded.expansions;
    ++compared;
  }
  std::printf(
      "[search] path labels: %d of %d frames of the wrong kind, %d "
      "without asking; %lld expansions, %lld without the label bound\n",
      with, frames, without, static_cast<long long>(expansions_with),
      static_cast<long long>(expansions_without));
  EXPECT_GE(compared, 5);
  EXPECT_LT(expansions_with, expansions_without);
  EXPECT_LT(with, without);
  // A label the graph lacks, or a stretch off the path, is refused.
  auto db = testing::RandomDatabase(3, 4, 40);
  ASSERT_NE(db, nullptr);
  ASSERT_OK_AND_ASSIGN(BuiltGraph built, SyntheticGraph(3));
  const EdgeTracks tracks = EdgeTracks::Build(built.graph);
  ASSERT_OK_AND_ASSIGN(Path path, Path::FromPolyline(LinePath(6.0), 0.01));
  SearchOptions o;
  o.path_labels = {{0.0, 3.0, "swim"}};
  EXPECT_STATUS(SearchPath(built.graph, tracks, path, o),
                absl::StatusCode::kInvalidArgument, "path label 'swim'");
  // An empty name is no label (not the unlabelled clips').
  o.path_labels = {{0.0, 3.0, ""}};
  EXPECT_STATUS(SearchPath(built.graph, tracks, path, o),
                absl::StatusCode::kInvalidArgument, "path label ''");
  o.path_labels = {{2.0, 9.0, built.graph.labels()[0]}};
  EXPECT_STATUS(SearchPath(built.graph, tracks, path, o),
                absl::StatusCode::kInvalidArgument, "covers [2, 9) m");
  o.path_labels = {};
  o.label_mismatch_m2 = -1;
  EXPECT_STATUS(SearchPath(built.graph, tracks, path, o),
                absl::StatusCode::kInvalidArgument, "label_mismatch_m2 -1");
}

// The same random graphs at a tighter threshold, with bridges between "a"
// and "b": branch and bound over them still finds the exhaustive search's
// walk for a path asking for "a" then "b".
TEST(PathSearchLabelsTest, BridgesKeepTheSearchExact) {
  int bridged = 0, crossed = 0;
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    auto built = LabelledRandomGraph(seed, 0.2,
                                     GraphBuildOptions{}.bridges_per_kind_pair);
    if (!built.ok() || built->report.bridges == 0) continue;
    ++bridged;
    const EdgeTracks tracks = EdgeTracks::Build(built->graph);
    ASSERT_OK_AND_ASSIGN(Path path, Path::FromPolyline(LinePath(6.0), 0.01));
    SearchOptions o;
    o.horizon_s = 1.2;
    o.max_motion_s = 8;
    o.path_labels = {{0.0, 3.0, "a"}, {3.0, 6.0, "b"}};
    o.label_mismatch_m2 = 1.0;
    ASSERT_OK_AND_ASSIGN(SearchResult bnb,
                         SearchPath(built->graph, tracks, path, o));
    o.exhaustive = true;
    ASSERT_OK_AND_ASSIGN(SearchResult ex,
                         SearchPath(built->graph, tracks, path, o));
    EXPECT_FALSE(ex.expansion_guard || ex.time_guard || bnb.expansion_guard ||
                 bnb.time_guard)
        << "seed " << seed;
    EXPECT_TRUE(SameEdges(ex.walk, bnb.walk)) << "seed " << seed;
    EXPECT_DOUBLE_EQ(ex.total_error_m2, bnb.total_error_m2);
    for (const PlacedEdge& pe : bnb.walk.edges)
      crossed += built->graph.IsBridge(built->graph.edges()[pe.edge]);
    // A random walk asks for no kind: it never takes a bridge.
    ASSERT_OK_AND_ASSIGN(Walk random, RandomWalk(built->graph, 60.0, seed));
    for (const PlacedEdge& pe : random.edges)
      EXPECT_FALSE(built->graph.IsBridge(built->graph.edges()[pe.edge]));
  }
  std::printf("[search] %d bridged graphs, %d bridges crossed\n", bridged,
              crossed);
  EXPECT_GE(bridged, 3);
  EXPECT_GT(crossed, 0);
}

// A path asking to run is run on a graph whose walks and runs never blend
// (walks and runs of subject 16, as in the server's `walk-run`): the walks'
// core alone held every walk, and a newcomer's run stretches were walked with
// every frame a mismatch. Asked to run all the way, every frame is a run's,
// at a run's speed.
TEST(PathSearchLabelsTest, ARunIsRunWhereTheWalksNeverBlendIntoRuns) {
  ASSERT_OK_AND_ASSIGN(
      GraphSources src,
      testing::Subject16("16_1[5-9],16_2[0-2],16_3[5-9],16_4[0-2]", 30.0));
  std::vector<std::string> labels;
  for (const Clip& c : src.db->clips())
    labels.push_back(c.name >= "16_35" ? "run" : "walk");
  GraphBuildOptions b;
  b.accept = AcceptRule::kAuto;
  // No bridges between the kinds: with the default ones there are none
  // either, the closest pairs above the threshold (0.184-0.200 m) all blend
  // roughly (a joint would turn faster than it ever does in the source;
  // taken, they made the fastest joint 1.5x its fastest), and the build says
  // so.
  ASSERT_OK_AND_ASSIGN(BuiltGraph rough, BuildMotionGraph(*src.db, labels, b));
  EXPECT_EQ(rough.report.bridges, 0);
  ASSERT_EQ(rough.report.bridge_pairs.size(), 1u);
  EXPECT_THAT(rough.report.bridge_pairs[0],
              ::testing::HasSubstr("none blending without turning a joint "
                                   "faster than the source does"));
  b.bridges_per_kind_pair = 0;
  ASSERT_OK_AND_ASSIGN(BuiltGraph built, BuildMotionGraph(*src.db, labels, b));
  const MotionGraph& g = built.graph;
  const EdgeTracks tracks = EdgeTracks::Build(g);
  ASSERT_OK_AND_ASSIGN(Path path, Path::FromPolyline(LinePath(20.0), 0.01));
  SearchOptions o;
  o.path_labels = {PathLabel{0.0, 20.0, "run"}};
  ASSERT_OK_AND_ASSIGN(SearchResult r, SearchPath(g, tracks, path, o));
  EXPECT_TRUE(r.halted);
  EXPECT_EQ(r.label_mismatch_frames, 0);
  const double speed = 20.0 / (r.num_frames / g.frame_rate_hz());
  EXPECT_GT(speed, 2.5) << "m/s over the line";
  int runs = 0;
  for (const PlacedEdge& pe : r.walk.edges)
    runs += g.labels()[g.clips()[g.edges()[pe.edge].clip].label] == "run";
  EXPECT_EQ(runs, static_cast<int>(r.walk.edges.size()));
  // Walk then run cannot be: no walk leads from one kind to the other, as
  // KindConnections (and so the build's check) says.
  const std::vector<KindReach> apart = KindConnections(g);
  ASSERT_EQ(apart.size(), 2u);
  for (const KindReach& k : apart) EXPECT_FALSE(k.reachable) << k.from;
  o.path_labels = {PathLabel{0.0, 10.0, "walk"}, PathLabel{10.0, 20.0, "run"}};
  ASSERT_OK_AND_ASSIGN(SearchResult unserved, SearchPath(g, tracks, path, o));
  EXPECT_GT(unserved.label_mismatch_frames, 0);
  // With a looser threshold the same clips connect, both ways, and the same
  // path is served.
  b.accept = AcceptRule::kMaxRms;
  b.max_rms_m = 0.2;
  ASSERT_OK_AND_ASSIGN(BuiltGraph loose, BuildMotionGraph(*src.db, labels, b));
  for (const KindReach& k : KindConnections(loose.graph))
    EXPECT_TRUE(k.reachable) << k.from << " to " << k.to;
  const EdgeTracks loose_tracks = EdgeTracks::Build(loose.graph);
  ASSERT_OK_AND_ASSIGN(SearchResult served,
                       SearchPath(loose.graph, loose_tracks, path, o));
  EXPECT_LT(served.label_mismatch_frames, unserved.label_mismatch_frames / 4);
}

// The server's `walk-run` clips at the automatic threshold, where no
// transition under it joins walks and runs: the default bridges (the closest
// window pairs between kept walks and kept runs above it that blend without
// turning a joint faster than the source) serve walk then run and run then
// walk, and a path without labels walks exactly as on the graph without them.
TEST(PathSearchLabelsTest, BridgesServeWalkThenRunAndChangeNothingElse) {
  ASSERT_OK_AND_ASSIGN(GraphSources src,
                       testing::Subject16(testing::kWalkRunClips, 30.0));
  std::vector<std::string> labels;
  for (const Clip& c : src.db->clips()) {
    const bool run =
        c.name >= "16_35" && c.name <= "16_56" && c.name != "16_47";
    labels.push_back(run ? "run" : "walk");
  }
  GraphBuildOptions b;
  b.accept = AcceptRule::kAuto;
  b.bridges_per_kind_pair = 0;
  ASSERT_OK_AND_ASSIGN(BuiltGraph apart, BuildMotionGraph(*src.db, labels, b));
  b.bridges_per_kind_pair = GraphBuildOptions{}.bridges_per_kind_pair;
  ASSERT_OK_AND_ASSIGN(BuiltGraph bridged,
                       BuildMotionGraph(*src.db, labels, b));
  EXPECT_GT(bridged.report.bridges, 0);
  EXPECT_EQ(bridged.report.frames_kept_fraction,
            apart.report.frames_kept_fraction);
  for (const KindReach& k : KindConnections(apart.graph))
    EXPECT_FALSE(k.reachable) << k.from << " to " << k.to;
  for (const KindReach& k : KindConnections(bridged.graph))
    EXPECT_TRUE(k.reachable) << k.from << " to " << k.to;
  const EdgeTracks apart_tracks = EdgeTracks::Build(apart.graph);
  const EdgeTracks bridged_tracks = EdgeTracks::Build(bridged.graph);
  ASSERT_OK_AND_ASSIGN(Path path, Path::FromPolyline(LinePath(20.0), 0.01));
  for (const auto& [first, then] :
       {std::pair{"walk", "run"}, std::pair{"run", "walk"}}) {
    SearchOptions o;
    o.path_labels = {PathLabel{0.0, 8.0, first}, PathLabel{8.0, 20.0, then}};
    ASSERT_OK_AND_ASSIGN(SearchResult unserved,
                         SearchPath(apart.graph, apart_tracks, path, o));
    ASSERT_OK_AND_ASSIGN(SearchResult served,
                         SearchPath(bridged.graph, bridged_tracks, path, o));
    EXPECT_TRUE(served.halted) << first;
    EXPECT_LT(served.label_mismatch_frames, unserved.label_mismatch_frames / 4)
        << first << " then " << then;
    int crossed = 0;
    for (const PlacedEdge& pe : served.walk.edges)
      crossed += bridged.graph.IsBridge(bridged.graph.edges()[pe.edge]);
    EXPECT_GT(crossed, 0) << first << " then " << then;
  }
  auto played = [](const MotionGraph& graph, const SearchResult& r) {
    std::vector<int> frames;
    for (const PlacedEdge& pe : r.walk.edges) {
      for (int f = 0; f < pe.num_frames; ++f)
        frames.push_back(graph.edges()[pe.edge].pool_begin + f);
    }
    return frames;
  };
  ASSERT_OK_AND_ASSIGN(SearchResult plain,
                       SearchPath(apart.graph, apart_tracks, path, {}));
  ASSERT_OK_AND_ASSIGN(SearchResult plain_bridged,
                       SearchPath(bridged.graph, bridged_tracks, path, {}));
  EXPECT_EQ(played(bridged.graph, plain_bridged), played(apart.graph, plain));
}

TEST(PathSearchLabelsTest, LabelsKeepTheWalkToThoseClips) {
  ASSERT_OK_AND_ASSIGN(
      GraphSources src,
      testing::Subject16("16_1[5-6],16_2[12],16_3[56],16_4[56]", 30.0));
  std::vector<std::string> labels;
  for (const Clip& c : src.db->clips()) {
    labels.push_back(c.name == "16_35" || c.name == "16_36" ||
                             c.name == "16_45" || c.name == "16_46"
                         ? "run"
                         : "walk");
  }
  ASSERT_OK_AND_ASSIGN(BuiltGraph built,
                       BuildMotionGraph(*src.db, labels, GraphBuildOptions{}));
  const MotionGraph& g = built.graph;
  const EdgeTracks tracks = EdgeTracks::Build(g);
  ASSERT_OK_AND_ASSIGN(Path path, Path::FromPolyline(LinePath(8.0), 0.01));
  SearchOptions o;
  o.labels = {"walk"};
  ASSERT_OK_AND_ASSIGN(SearchResult r, SearchPath(g, tracks, path, o));
  EXPECT_TRUE(r.halted);
  for (const PlacedEdge& pe : r.walk.edges) {
    const GraphEdge& e = g.edges()[pe.edge];
    EXPECT_EQ(g.labels()[g.clips()[e.clip].label], "walk")
        << g.clips()[e.clip].name;
    EXPECT_EQ(g.labels()[g.clips()[g.nodes()[e.from].clip].label], "walk");
  }
  o.labels = {"swim"};
  EXPECT_STATUS(SearchPath(g, tracks, path, o),
                absl::StatusCode::kInvalidArgument,
                "label 'swim' is not in the graph");
  // An empty name is refused, not taken as the unlabelled clips (`--labels
  // ""` said "no cycle of motion uses only the labels ").
  o.labels = {""};
  EXPECT_STATUS(SearchPath(g, tracks, path, o),
                absl::StatusCode::kInvalidArgument, "a label is empty");
}

}  // namespace
}  // namespace motiongraph
