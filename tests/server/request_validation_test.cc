// Validity tests of request checks: one block per malformed variant, each
// asserting the exact code and a message fragment naming the field.
#include "server/request_validation.h"

#include <limits>

#include "common/graph/graph_build.h"
#include "tests/util/synthetic_graph.h"
#include "tests/util/test_util.h"

namespace motiongraph::server {
namespace {

namespace v1 = motiongraph::v1;
using absl::StatusCode;

class RequestValidationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    graph_ = TestGraph("g", {});
    ASSERT_NE(graph_, nullptr);
    limits_.max_path_points = 50;
    limits_.max_path_length_m = 40;
    limits_.max_motion_s = 60;
    limits_.max_frames = 300;  // 30 s at the graph's 10 Hz.
  }

  // A small random graph named `name`, its four clips labelled `labels` (or
  // none); null if it cannot be built.
  static std::shared_ptr<const LoadedGraph> TestGraph(
      const std::string& name, const std::vector<std::string>& labels) {
    auto db = testing::RandomDatabase(3, 4, 40);
    if (db == nullptr) return nullptr;
    GraphBuildOptions o;
    o.window_s = 0.3;
    o.accept = AcceptRule::kBestFraction;
    o.keep_fraction = 0.35;
    auto built = BuildMotionGraph(*db, labels, o);
    EXPECT_TRUE(built.ok()) << built.status();
    if (!built.ok()) return nullptr;
    return MakeLoadedGraph(name, "test", std::move(built->graph));
  }

  v1::SynthesizeRequest Line(double length) const {
    v1::SynthesizeRequest r;
    r.set_graph("g");
    r.add_path();
    r.add_path()->set_z_m(length);
    return r;
  }

  std::shared_ptr<const LoadedGraph> graph_;
  ServerLimits limits_;
};

TEST_F(RequestValidationTest, AcceptsAndFillsDefaults) {
  ASSERT_OK_AND_ASSIGN(SynthesisPlan p,
                       PlanSynthesis(Line(10), *graph_, limits_));
  EXPECT_EQ(p.search.horizon_s, 2.5);
  EXPECT_EQ(p.search.first_horizon_s, 2.0);
  EXPECT_EQ(p.search.keep_ratio, 0.5);
  EXPECT_EQ(p.path.spacing_m(), 0.01);
  // The search cap is the server's when the path's own is larger.
  EXPECT_DOUBLE_EQ(p.search.max_motion_s, 30.0);
}

// A server whose --max-horizon-s is below the default horizon serves a request
// that leaves the horizon unset at its limit, and still refuses one that asks
// for more.
TEST_F(RequestValidationTest, UnsetHorizonFitsALowerServerLimit) {
  limits_.max_horizon_s = 1.5;
  ASSERT_OK_AND_ASSIGN(SynthesisPlan p,
                       PlanSynthesis(Line(10), *graph_, limits_));
  EXPECT_EQ(p.search.horizon_s, 1.5);
  v1::SynthesizeRequest r = Line(10);
  r.mutable_search()->set_horizon_s(2);
  EXPECT_STATUS(PlanSynthesis(r, *graph_, limits_),
                StatusCode::kResourceExhausted, "--max-horizon-s");
}

TEST_F(RequestValidationTest, MotionOptionsDefaultToCleanupAndLinear) {
  ASSERT_OK_AND_ASSIGN(SynthesisPlan p,
                       PlanSynthesis(Line(10), *graph_, limits_));
  EXPECT_TRUE(p.synthesis.motion.cleanup);
  EXPECT_EQ(p.synthesis.motion.transition_blend, TransitionBlend::kLinear);
  v1::SynthesizeRequest r = Line(10);
  r.set_cleanup(false);
  r.set_transition_blend(v1::TRANSITION_BLEND_INERTIALIZED);
  ASSERT_OK_AND_ASSIGN(p, PlanSynthesis(r, *graph_, limits_));
  EXPECT_FALSE(p.synthesis.motion.cleanup);
  EXPECT_EQ(p.synthesis.motion.transition_blend,
            TransitionBlend::kInertialized);
  r.set_transition_blend(static_cast<v1::TransitionBlend>(7));
  EXPECT_STATUS(PlanSynthesis(r, *graph_, limits_),
                StatusCode::kInvalidArgument,
                "transition_blend 7 is not a TransitionBlend");
  v1::RandomWalkRequest w;
  w.set_graph("g");
  w.set_seconds(2);
  ASSERT_OK_AND_ASSIGN(RandomWalkPlan wp, PlanRandomWalk(w, *graph_, limits_));
  EXPECT_TRUE(wp.motion.cleanup);
  w.set_cleanup(false);
  w.set_transition_blend(v1::TRANSITION_BLEND_INERTIALIZED);
  ASSERT_OK_AND_ASSIGN(wp, PlanRandomWalk(w, *graph_, limits_));
  EXPECT_FALSE(wp.motion.cleanup);
  EXPECT_EQ(wp.motion.transition_blend, TransitionBlend::kInertialized);
  w.set_transition_blend(static_cast<v1::TransitionBlend>(-1));
  EXPECT_STATUS(PlanRandomWalk(w, *graph_, limits_),
                StatusCode::kInvalidArgument, "transition_blend -1");
}

TEST_F(RequestValidationTest, RejectsMalformedPaths) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  v1::SynthesizeRequest r = Line(10);
  r.mutable_path(1)->set_x_m(nan);
  EXPECT_STATUS(PlanSynthesis(r, *graph_, limits_),
                StatusCode::kInvalidArgument, "path[1].x_m is not finite");
  r = Line(10);
  r.clear_path();
  EXPECT_STATUS(PlanSynthesis(r, *graph_, limits_),
                StatusCode::kInvalidArgument, "path is empty");
  r = Line(0);
  EXPECT_STATUS(PlanSynthesis(r, *graph_, limits_),
                StatusCode::kInvalidArgument, "path is degenerate");
  r = Line(41);
  EXPECT_STATUS(PlanSynthesis(r, *graph_, limits_),
                StatusCode::kInvalidArgument,
                "path is 41 m long; this server accepts at most 40 m");
  r = Line(10);
  for (int i = 0; i < 49; ++i) r.add_path()->set_z_m(10 + 0.1 * i);
  EXPECT_STATUS(PlanSynthesis(r, *graph_, limits_),
                StatusCode::kInvalidArgument,
                "path has 51 points; this server accepts at most 50");
  // Both too long and too many points: the length is named.
  for (int i = 0; i < 49; ++i) r.add_path()->set_z_m(15 + 1.0 * i);
  EXPECT_STATUS(PlanSynthesis(r, *graph_, limits_),
                StatusCode::kInvalidArgument,
                "path is 63 m long; this server accepts at most 40 m");
}

// Per-segment labels ("walk here, run there"): one per segment, each a
// label of the graph, become the search's arc stretches.
TEST_F(RequestValidationTest, PathLabelsBecomeStretchesOrAreNamed) {
  const auto labelled = TestGraph("l", {"walk", "walk", "run", "run"});
  ASSERT_NE(labelled, nullptr);
  v1::SynthesizeRequest r = Line(4);
  r.add_path()->set_z_m(10);
  r.add_path_labels("walk");
  r.add_path_labels("run");
  ASSERT_OK_AND_ASSIGN(SynthesisPlan plan,
                       PlanSynthesis(r, *labelled, limits_));
  ASSERT_EQ(plan.search.path_labels.size(), 2u);
  EXPECT_EQ(plan.search.path_labels[0].label, "walk");
  EXPECT_DOUBLE_EQ(plan.search.path_labels[0].to_m, 4.0);
  EXPECT_EQ(plan.search.path_labels[1].label, "run");
  EXPECT_DOUBLE_EQ(plan.search.path_labels[1].to_m, 10.0);
  r.set_path_labels(1, "swim");
  EXPECT_STATUS(PlanSynthesis(r, *labelled, limits_),
                StatusCode::kInvalidArgument,
                "path_labels[1] \"swim\" is not a label of graph 'l' (its "
                "labels: ");
  r.set_path_labels(1, "");
  EXPECT_STATUS(PlanSynthesis(r, *labelled, limits_),
                StatusCode::kInvalidArgument, "path_labels[1]");
  r.add_path_labels("walk");
  EXPECT_STATUS(PlanSynthesis(r, *labelled, limits_),
                StatusCode::kInvalidArgument,
                "path_labels has 3 entries; a path of 3 points takes 2");
  // None is the default: no stretches.
  r.clear_path_labels();
  ASSERT_OK_AND_ASSIGN(plan, PlanSynthesis(r, *labelled, limits_));
  EXPECT_TRUE(plan.search.path_labels.empty());
}

TEST_F(RequestValidationTest, RejectsOptionsOutOfRange) {
  v1::SynthesizeRequest r = Line(10);
  r.mutable_search()->set_keep_ratio(1.5);
  EXPECT_STATUS(PlanSynthesis(r, *graph_, limits_),
                StatusCode::kInvalidArgument,
                "search.keep_ratio 1.5 is not in [0.05, 1]");
  r = Line(10);
  r.mutable_search()->set_horizon_s(std::numeric_limits<double>::infinity());
  EXPECT_STATUS(PlanSynthesis(r, *graph_, limits_),
                StatusCode::kInvalidArgument,
                "search.horizon_s inf s is not in [0.1, 10] s");
  r = Line(10);
  r.mutable_search()->set_cost_to_go_s(-1);
  EXPECT_STATUS(PlanSynthesis(r, *graph_, limits_),
                StatusCode::kInvalidArgument,
                "search.cost_to_go_s -1 s is not in [0, 4] s");
  r = Line(10);
  r.mutable_search()->set_cost_to_go_s(4.5);
  EXPECT_STATUS(PlanSynthesis(r, *graph_, limits_),
                StatusCode::kInvalidArgument,
                "search.cost_to_go_s 4.5 s is not in [0, 4] s");
  r = Line(10);
  r.mutable_search()->set_cost_to_go_s(0.5);
  ASSERT_OK_AND_ASSIGN(SynthesisPlan plan, PlanSynthesis(r, *graph_, limits_));
  EXPECT_EQ(plan.search.cost_to_go_s, 0.5);
  // 0 is a value (Kovar's objective), not "unset".
  r.mutable_search()->set_cost_to_go_s(0);
  ASSERT_OK_AND_ASSIGN(plan, PlanSynthesis(r, *graph_, limits_));
  EXPECT_EQ(plan.search.cost_to_go_s, 0);
  // A horizon of a few frames or less cannot see a turn coming (issue 15,
  // defect 10: 1e-9 was accepted and overshot a 3 m path by 6.5 m).
  r = Line(10);
  r.mutable_search()->set_horizon_s(1e-9);
  EXPECT_STATUS(PlanSynthesis(r, *graph_, limits_),
                StatusCode::kInvalidArgument,
                "search.horizon_s 1e-09 s is not in [0.1, 10] s");
  r = Line(10);
  r.mutable_search()->set_follow_tolerance_m(-2);
  EXPECT_STATUS(PlanSynthesis(r, *graph_, limits_),
                StatusCode::kInvalidArgument,
                "search.follow_tolerance_m -2 m is not in [0.01, 100] m");
  r = Line(10);
  r.mutable_search()->set_horizon_s(4.5);
  EXPECT_STATUS(PlanSynthesis(r, *graph_, limits_),
                StatusCode::kResourceExhausted, "--max-horizon-s");
  r = Line(10);
  r.set_path_spacing_m(0.0001);
  EXPECT_STATUS(PlanSynthesis(r, *graph_, limits_),
                StatusCode::kInvalidArgument,
                "path_spacing_m 0.0001 m is not in [0.001, 1] m");
  r = Line(10);
  r.set_client_tag("tab\there");
  EXPECT_STATUS(PlanSynthesis(r, *graph_, limits_),
                StatusCode::kInvalidArgument,
                "client_tag character 3 is not printable");
}

TEST_F(RequestValidationTest, MotionLimits) {
  // 40 m at the synthetic graph's top speed (< 1.5 m/s) needs > 26 s; allow
  // only 20 s.
  limits_.max_motion_s = 20;
  EXPECT_STATUS(PlanSynthesis(Line(40), *graph_, limits_),
                StatusCode::kResourceExhausted, "s of motion at the top speed");
  v1::RandomWalkRequest w;
  w.set_graph("g");
  w.set_seconds(25);
  EXPECT_STATUS(PlanRandomWalk(w, *graph_, limits_),
                StatusCode::kResourceExhausted,
                "seconds 25 exceeds this server's limit of 20 s");
  w.set_seconds(-1);
  EXPECT_STATUS(PlanRandomWalk(w, *graph_, limits_),
                StatusCode::kInvalidArgument, "seconds -1 is not in (0, 20]");
  w.set_seconds(2.05);
  ASSERT_OK_AND_ASSIGN(RandomWalkPlan p, PlanRandomWalk(w, *graph_, limits_));
  EXPECT_EQ(p.frames, 21);  // ceil(2.05 s x 10 Hz)
  // At the cap itself (seconds = max_frames / rate, not exact in binary):
  // exactly max_frames, never one more.
  limits_.max_frames = 248;
  limits_.max_motion_s = 100;
  w.set_seconds(248.0 / 10.0);
  ASSERT_OK_AND_ASSIGN(p, PlanRandomWalk(w, *graph_, limits_));
  EXPECT_EQ(p.frames, 248);
  EXPECT_STATUS(ValidateGraphField(""), StatusCode::kInvalidArgument,
                "graph is empty");
}

}  // namespace
}  // namespace motiongraph::server
