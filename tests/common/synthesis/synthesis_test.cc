// The synthesis pipeline: chunks are the walk's motion frame for frame, the
// metrics and outcome describe what was produced, outcomes follow their
// documented order, random walks are exact and reproducible, and the search
// parameters are defined once.
#include "common/synthesis/synthesis.h"

#include <cmath>

#include "common/motion/rotation.h"
#include "common/synthesis/path_io.h"
#include "common/synthesis/search_parameters.h"
#include "tests/util/mocap_fixtures.h"
#include "tests/util/synthesis_fixtures.h"
#include "tests/util/test_util.h"

namespace motiongraph {
namespace {

// One prepared 30 Hz graph of subject 16's walks for every test here.
const PreparedGraph& Walks() { return testing::Walks30(); }

// Every chunk handed over, as the frame range it covered and what it said.
struct SeenChunk {
  int first_frame;
  int num_frames;
  double progress;
  bool final;
};

// Appends frames [first, first + count) of `from` to `to`.
void CopyFrames(const Clip& from, int first, int count, Clip& to) {
  to.num_joints = from.num_joints;
  for (int f = first; f < first + count; ++f) {
    to.root_positions.push_back(from.root_positions[f]);
    const auto r = from.rotations(f);
    to.local_rotations.insert(to.local_rotations.end(), r.begin(), r.end());
  }
}

void ExpectSameFrames(const Clip& a, const Clip& b) {
  ASSERT_EQ(a.num_frames(), b.num_frames());
  ASSERT_EQ(a.num_joints, b.num_joints);
  for (int f = 0; f < a.num_frames(); ++f) {
    ASSERT_EQ(a.root_positions[f], b.root_positions[f]) << "frame " << f;
    for (int j = 0; j < a.num_joints; ++j) {
      ASSERT_EQ(a.rotations(f)[j], b.rotations(f)[j]) << "frame " << f;
    }
  }
}

TEST(SynthesizePathTest, ChunksAreTheWalksMotionAndItsMetrics) {
  const PreparedGraph& g = Walks();
  ASSERT_OK_AND_ASSIGN(Path path, Path::FromPolyline(CirclePath(1.41), 0.01));
  std::vector<SeenChunk> seen;
  Clip streamed;
  ASSERT_OK_AND_ASSIGN(
      SynthesisResult r,
      SynthesizePath(
          g, path, SearchOptions{}, SynthesisOptions{},
          [&](const MotionChunk& c) {
            seen.push_back({c.first_frame, c.num_frames, c.progress, c.final});
            // Only the chunk's frames are final: copy them now.
            CopyFrames(c.motion, c.first_frame, c.num_frames, streamed);
            return true;
          }));
  ASSERT_FALSE(seen.empty());
  int next = 0;
  double progress = 0;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i].first_frame, next);
    EXPECT_GT(seen[i].num_frames, 0);
    EXPECT_GE(seen[i].progress, progress);
    EXPECT_EQ(seen[i].final, i + 1 == seen.size());
    next += seen[i].num_frames;
    progress = seen[i].progress;
  }
  EXPECT_EQ(next, r.motion.num_frames());
  // Cleaned chunk by chunk: what was streamed is the whole cleaned motion.
  ExpectSameFrames(streamed, r.motion);
  EXPECT_TRUE(r.metrics.cleanup);
  EXPECT_EQ(r.contacts.size(), static_cast<std::size_t>(r.motion.num_frames()));
  // Without cleanup the motion is the walk's frames as the graph plays them.
  SynthesisOptions raw;
  raw.motion.cleanup = false;
  ASSERT_OK_AND_ASSIGN(SynthesisResult u,
                       SynthesizePath(g, path, SearchOptions{}, raw));
  EXPECT_FALSE(u.metrics.cleanup);
  ExpectSameFrames(u.motion, WalkToClip(g.graph, u.walk));
  EXPECT_EQ(u.motion.num_frames(), r.motion.num_frames());
  EXPECT_EQ(r.metrics.frames, r.motion.num_frames());
  EXPECT_EQ(r.metrics.outcome, Outcome::kReachedEnd);
  EXPECT_TRUE(r.metrics.halted);
  EXPECT_LT(r.metrics.rms_deviation_m, 0.10);
  EXPECT_GT(r.metrics.rms_cross_track_m, 0.0);
  EXPECT_LE(r.metrics.rms_cross_track_m, r.metrics.rms_deviation_m);
  EXPECT_GT(r.metrics.cpu_s, 0.0);
  EXPECT_GT(r.metrics.expansions, 0);
  // The path as followed: thinned to 5 cm, from the start to the end.
  EXPECT_NEAR(r.metrics.path_length_m, 2 * kPi * 1.41, 0.01);
  ASSERT_GE(r.metrics.path_points.size(), 170u);
  EXPECT_EQ(r.metrics.path_points.front(), path.start());
  EXPECT_EQ(r.metrics.path_points.back(), path.end());
  const std::string json = MetricsToJson(r.metrics, false);
  EXPECT_NE(json.find("\"outcome\":\"reached_end\""), std::string::npos);
  EXPECT_NE(json.find("\"followed\":true"), std::string::npos);
  EXPECT_NE(json.find("\"path_xz_m\":[[0.0,0.0],"), std::string::npos) << json;
  // The metrics are measured against the drawn path; the walkable path the
  // search followed comes with them (a 1.41 m circle is walkable as drawn).
  EXPECT_NEAR(r.metrics.followed_path_length_m, r.metrics.path_length_m, 1e-6);
  EXPECT_EQ(r.metrics.followed_path_points.size(),
            r.metrics.path_points.size());
  EXPECT_NE(json.find("\"followed_path_xz_m\":[[0.0,0.0],"), std::string::npos);
  EXPECT_NE(json.find("\"diverged\":false"), std::string::npos);
}

TEST(SynthesizePathTest, OutcomesSayWhyAWalkDidNotFollow) {
  const PreparedGraph& g = Walks();
  ASSERT_OK_AND_ASSIGN(Path line, Path::FromPolyline(LinePath(8.0), 0.01));
  // A tolerance no walker meets: cannot follow, whatever the ending.
  SynthesisOptions strict;
  strict.follow_tolerance_m = 0.01;
  ASSERT_OK_AND_ASSIGN(SynthesisResult r,
                       SynthesizePath(g, line, SearchOptions{}, strict));
  EXPECT_TRUE(r.metrics.halted);
  EXPECT_EQ(r.metrics.outcome, Outcome::kCannotFollow);
  EXPECT_FALSE(Followed(r.metrics.outcome));
  EXPECT_EQ(OutcomeExitCode(r.metrics.outcome), 3);
  // 2 s of motion for 8 m: the motion cap.
  SearchOptions capped;
  capped.max_motion_s = 2.0;
  ASSERT_OK_AND_ASSIGN(r, SynthesizePath(g, line, capped));
  EXPECT_EQ(r.metrics.outcome, Outcome::kMotionCap);
  EXPECT_TRUE(r.metrics.motion_cap);
  EXPECT_EQ(r.metrics.frames, 60);
  EXPECT_EQ(OutcomeExitCode(r.metrics.outcome), 4);
  EXPECT_NEAR(r.metrics.end_distance_m, 8.0 - 2.0 * 1.2, 1.5);
  // The caller stops after the first chunk: cancelled, with that chunk's
  // frames as the motion.
  int chunks = 0;
  ASSERT_OK_AND_ASSIGN(
      r, SynthesizePath(g, line, SearchOptions{}, {},
                        [&](const MotionChunk&) { return ++chunks < 1; }));
  EXPECT_EQ(chunks, 1);
  EXPECT_EQ(r.metrics.outcome, Outcome::kCancelled);
  EXPECT_GT(r.motion.num_frames(), 0);
  EXPECT_EQ(r.metrics.frames, r.motion.num_frames());
  // A caller that discards a stopped synthesis (the server) gets it back at
  // once: cancelled, no motion cleaned or measured.
  SynthesisOptions discard;
  discard.motion.finish_when_stopped = false;
  chunks = 0;
  ASSERT_OK_AND_ASSIGN(
      r, SynthesizePath(g, line, SearchOptions{}, discard,
                        [&](const MotionChunk&) { return ++chunks < 1; }));
  EXPECT_EQ(chunks, 1);
  EXPECT_EQ(r.metrics.outcome, Outcome::kCancelled);
  EXPECT_TRUE(r.search.cancelled);
  EXPECT_EQ(r.motion.num_frames(), 0);
  EXPECT_EQ(r.metrics.frames, 0);
  // Out 5 m and back: the walk once "reached the end" after 0.33 s (the
  // spike had been smoothed away), then reversed on the spike 1.26 m off the
  // line (cannot_follow). Now it turns round on a keyhole at the tip and
  // follows, within about a turning radius of the line.
  ASSERT_OK_AND_ASSIGN(
      Path spike, Path::FromPolyline(
                      std::vector<glm::dvec2>{{0, 0}, {0, 5}, {0, 0.5}}, 0.01));
  ASSERT_OK_AND_ASSIGN(r, SynthesizePath(g, spike, SearchOptions{}));
  std::printf(
      "[outcome] out 5 m and back: %.2f s, %s, cross-track %.2f m, "
      "the path's farthest point from the walk %.2f m\n",
      r.metrics.duration_s, OutcomeName(r.metrics.outcome).data(),
      r.metrics.max_cross_track_m, r.metrics.max_path_miss_m);
  EXPECT_GT(r.metrics.duration_s, 5.0);
  EXPECT_TRUE(r.metrics.halted);
  EXPECT_LT(r.metrics.max_path_miss_m, 1.0);
  EXPECT_LT(r.metrics.max_cross_track_m, 0.8);
  EXPECT_TRUE(Followed(r.metrics.outcome));
  // Out-of-range options are the search's InvalidArgument, naming the field.
  SynthesisOptions bad;
  bad.follow_tolerance_m = 0;
  EXPECT_STATUS(SynthesizePath(g, line, SearchOptions{}, bad),
                absl::StatusCode::kInvalidArgument, "follow_tolerance_m 0 m");
}

// Small drawings are held to a third of their size, not below what their
// walkable version may leave out (1.5 turning radii): a 0.6 m circle to
// 0.75 m, not the 1 m that let a loop far off "follow" it; a 2.4 m line to
// 0.8 m; a 1.41 m circle (3.99 m across) keeps the 1 m; a tighter request
// stays.
TEST(PathOutcomeTest, ASmallDrawingIsHeldToAThirdOfItsSize) {
  const auto circle = [](double r) {
    return *Path::FromPolyline(CirclePath(r), 0.01);
  };
  EXPECT_DOUBLE_EQ(FollowToleranceFor(circle(0.6), 1.0, 0.5), 0.75);
  // ... but never more than half its size: a 0.2 m circle (0.57 m across)
  // was "followed" by a 9 cm stub of walk.
  EXPECT_NEAR(FollowToleranceFor(circle(0.2), 1.0, 0.5),
              0.4 * std::sqrt(2.0) / 2, 0.01);
  EXPECT_DOUBLE_EQ(FollowToleranceFor(circle(1.41), 1.0, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(FollowToleranceFor(circle(0.3), 0.1, 0.5), 0.1);
  const Path line = *Path::FromPolyline(LinePath(2.4), 0.01);
  EXPECT_NEAR(FollowToleranceFor(line, 1.0, 0.5), 0.8, 1e-9);
  // A tighter walking radius lowers the floor.
  EXPECT_NEAR(FollowToleranceFor(circle(0.3), 1.0, 0.1),
              0.6 * std::sqrt(2.0) / 3, 0.01);
}

TEST(PathOutcomeTest, ChecksInTheDocumentedOrder) {
  SearchResult s;
  SynthesisMetrics m;
  s.halted = true;
  EXPECT_EQ(PathOutcome(s, m, 1.0), Outcome::kReachedEnd);
  s.time_guard = true;
  EXPECT_EQ(PathOutcome(s, m, 1.0), Outcome::kGuard);
  EXPECT_TRUE(Followed(Outcome::kGuard));
  m.max_cross_track_m = 1.5;
  EXPECT_EQ(PathOutcome(s, m, 1.0), Outcome::kCannotFollow);
  // Near the line everywhere but a point of it far from the walk (a part
  // left out): did not follow either.
  m.max_cross_track_m = 0.1;
  m.max_path_miss_m = 1.5;
  EXPECT_EQ(PathOutcome(s, m, 1.0), Outcome::kCannotFollow);
  m.max_path_miss_m = 0.5;
  EXPECT_EQ(PathOutcome(s, m, 1.0), Outcome::kGuard);
  m.max_cross_track_m = 1.5;
  s.cancelled = true;
  EXPECT_EQ(PathOutcome(s, m, 1.0), Outcome::kCancelled);
  s = {};
  s.overshoot = true;
  EXPECT_EQ(PathOutcome(s, m, 1.0), Outcome::kOvershoot);
  s.motion_cap = true;
  EXPECT_EQ(PathOutcome(s, m, 1.0), Outcome::kMotionCap);
  m = {};
  // A walk the search ended for staying off the path did not follow, even if
  // it halted.
  s = {};
  s.halted = true;
  s.diverged = true;
  EXPECT_EQ(PathOutcome(s, m, 1.0), Outcome::kCannotFollow);
  // Neither halted nor capped nor overshot (the search ended away from the
  // end): did not follow.
  s = {};
  EXPECT_EQ(PathOutcome(s, m, 1.0), Outcome::kCannotFollow);
  for (Outcome x : {Outcome::kReachedEnd, Outcome::kGuard, Outcome::kMotionCap,
                    Outcome::kOvershoot, Outcome::kCannotFollow,
                    Outcome::kCancelled, Outcome::kCompleted}) {
    EXPECT_NE(OutcomeName(x), "unknown");
    EXPECT_EQ(OutcomeExitCode(x) == 0, Followed(x)) << OutcomeName(x);
  }
}

TEST(SynthesizeRandomWalkTest, ExactFramesInChunksReproducibly) {
  const PreparedGraph& g = Walks();
  RandomWalkOptions o;
  o.seconds = 5.0;
  o.seed = 9;
  std::vector<SeenChunk> seen;
  ASSERT_OK_AND_ASSIGN(
      SynthesisResult a, SynthesizeRandomWalk(g, o, [&](const MotionChunk& c) {
        seen.push_back({c.first_frame, c.num_frames, c.progress, c.final});
        return true;
      }));
  EXPECT_EQ(a.motion.num_frames(), 150);
  EXPECT_EQ(a.metrics.outcome, Outcome::kCompleted);
  ASSERT_GE(seen.size(), 4u);
  EXPECT_TRUE(seen.back().final);
  EXPECT_DOUBLE_EQ(seen.back().progress, 1.0);
  ASSERT_OK_AND_ASSIGN(SynthesisResult b, SynthesizeRandomWalk(g, o));
  ExpectSameFrames(a.motion, b.motion);
  RandomWalkOptions raw = o;
  raw.motion.cleanup = false;
  ASSERT_OK_AND_ASSIGN(SynthesisResult u, SynthesizeRandomWalk(g, raw));
  EXPECT_EQ(u.motion.num_frames(), 150);
  ExpectSameFrames(u.motion, WalkToClip(g.graph, u.walk));
  o.max_frames = 40;
  ASSERT_OK_AND_ASSIGN(SynthesisResult c, SynthesizeRandomWalk(g, o));
  EXPECT_EQ(c.motion.num_frames(), 40);
  o.seconds = 0;
  EXPECT_STATUS(SynthesizeRandomWalk(g, o), absl::StatusCode::kInvalidArgument,
                "seconds");
}

TEST(SearchParametersTest, DefaultsComeFromOneDefinition) {
  namespace sp = search_parameters;
  const SearchOptions o;
  EXPECT_EQ(o.horizon_s, sp::kHorizon.default_value);
  EXPECT_EQ(o.keep_ratio, sp::kKeepRatio.default_value);
  EXPECT_EQ(o.halt_radius_m, sp::kHaltRadius.default_value);
  EXPECT_EQ(o.halt_min_fraction, sp::kHaltMinFraction.default_value);
  EXPECT_EQ(o.cost_to_go_s, sp::kCostToGo.default_value);
  EXPECT_EQ(SynthesisOptions{}.follow_tolerance_m,
            sp::kFollowTolerance.default_value);
  for (const NumericParameter* p :
       {&sp::kHorizon, &sp::kKeepRatio, &sp::kHaltRadius, &sp::kHaltMinFraction,
        &sp::kCostToGo, &sp::kPathSpacing, &sp::kFollowTolerance}) {
    EXPECT_TRUE(p->Accepts(p->default_value)) << p->name;
    EXPECT_TRUE(p->Check(p->max, p->name).ok()) << p->name;
    EXPECT_FALSE(p->Check(std::nan(""), p->name).ok()) << p->name;
    EXPECT_FALSE(p->Check(p->max * 1.01 + 1e-9, p->name).ok()) << p->name;
  }
  EXPECT_STATUS(sp::kHorizon.Check(1e-9, "search.horizon_s"),
                absl::StatusCode::kInvalidArgument,
                "search.horizon_s 1e-09 s is not in [0.1, 10] s");
  EXPECT_STATUS(sp::kKeepRatio.Check(0, "--keep"),
                absl::StatusCode::kInvalidArgument,
                "--keep 0 is not in [0.05, 1]");
}

}  // namespace
}  // namespace motiongraph
