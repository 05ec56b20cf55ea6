// Integration: malformed and over-limit requests get their exact status code
// and a message naming the field, before any stream message.
#include <cmath>
#include <limits>

#include "tests/server/server_fixture.h"

namespace motiongraph::testing {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct BadSynthesis {
  const char* name;
  v1::SynthesizeRequest request;
  grpc::StatusCode code;
  const char* fragment;
};

std::vector<BadSynthesis> BadSyntheses() {
  std::vector<BadSynthesis> cases;
  auto add = [&](const char* name, v1::SynthesizeRequest r,
                 grpc::StatusCode code, const char* fragment) {
    cases.push_back({name, std::move(r), code, fragment});
  };
  using C = grpc::StatusCode;
  const std::vector<std::pair<double, double>> four = {
      {0, 0}, {0, 1}, {1, 1}, {1, 2}};
  add("unknown graph", LineRequest(5, "nope"), C::NOT_FOUND,
      "graph \"nope\" is not on this server; it has: test");
  add("empty graph", LineRequest(5, ""), C::INVALID_ARGUMENT, "graph is empty");
  add("empty path", PathRequest({}), C::INVALID_ARGUMENT, "path is empty");
  add("one point", PathRequest({{1, 1}}), C::INVALID_ARGUMENT,
      "path has 1 point");
  {
    auto r = PathRequest(four);
    r.mutable_path(3)->set_x_m(kNaN);
    add("NaN", r, C::INVALID_ARGUMENT, "path[3].x_m is not finite");
  }
  {
    auto r = PathRequest(four);
    r.mutable_path(1)->set_z_m(-kInf);
    add("inf", r, C::INVALID_ARGUMENT, "path[1].z_m is not finite");
  }
  add("absurd coordinate", PathRequest({{0, 0}, {0, 1e9}}), C::INVALID_ARGUMENT,
      "path[1].z_m 1e+09 m is outside [-10000, 10000] m");
  add("degenerate", PathRequest({{1, 1}, {1, 1}, {1, 1}}), C::INVALID_ARGUMENT,
      "path is degenerate");
  {
    std::vector<std::pair<double, double>> many;
    for (int i = 0; i < 1001; ++i) many.emplace_back(0, 0.01 * i);
    add("too many points", PathRequest(many), C::INVALID_ARGUMENT,
        "path has 1001 points; this server accepts at most 1000 "
        "(--max-path-points)");
  }
  add("too long", LineRequest(150), C::INVALID_ARGUMENT,
      "path is 150 m long; this server accepts at most 100 m "
      "(--max-path-length-m)");
  {
    auto r = LineRequest(5);
    r.set_path_spacing_m(5);
    add("spacing", r, C::INVALID_ARGUMENT,
        "path_spacing_m 5 m is not in [0.001, 1] m");
  }
  {
    auto r = LineRequest(5);
    r.mutable_search()->add_labels("walk");
    r.mutable_search()->add_labels("fly");
    add("unknown label", r, C::INVALID_ARGUMENT,
        "search.labels[1] \"fly\" is not a label of graph 'test' (its "
        "labels: walk)");
  }
  {
    auto r = LineRequest(5);
    r.mutable_search()->set_keep_ratio(1.5);
    add("keep ratio", r, C::INVALID_ARGUMENT,
        "search.keep_ratio 1.5 is not in [0.05, 1]");
  }
  {
    auto r = LineRequest(5);
    r.mutable_search()->set_horizon_s(-1);
    add("negative horizon", r, C::INVALID_ARGUMENT,
        "search.horizon_s -1 s is not in [0.1, 10] s");
  }
  {
    auto r = LineRequest(5);
    r.mutable_search()->set_horizon_s(kNaN);
    add("NaN horizon", r, C::INVALID_ARGUMENT, "search.horizon_s nan");
  }
  {
    auto r = LineRequest(5);
    r.mutable_search()->set_first_horizon_s(kNaN);
    add("NaN first horizon", r, C::INVALID_ARGUMENT,
        "search.first_horizon_s nan");
  }
  {
    auto r = LineRequest(5);
    r.mutable_search()->set_first_horizon_s(20);
    add("first horizon out of range", r, C::INVALID_ARGUMENT,
        "search.first_horizon_s 20 s is not in [0.1, 10] s");
  }
  {
    auto r = LineRequest(5);
    r.mutable_search()->set_horizon_s(5);
    add("horizon over the limit", r, C::RESOURCE_EXHAUSTED,
        "search.horizon_s 5 s exceeds this server's limit of 3 s "
        "(--max-horizon-s)");
  }
  {
    auto r = LineRequest(5);
    r.mutable_search()->set_halt_min_fraction(2);
    add("halt fraction", r, C::INVALID_ARGUMENT,
        "search.halt_min_fraction 2 is not in [0, 1]");
  }
  {
    auto r = LineRequest(5);
    r.mutable_search()->set_halt_radius_m(-0.1);
    add("halt radius", r, C::INVALID_ARGUMENT,
        "search.halt_radius_m -0.1 m is not in [0.01, 10] m");
  }
  {
    auto r = LineRequest(5);
    r.set_client_tag(std::string(100, 'x'));
    add("client tag", r, C::INVALID_ARGUMENT,
        "client_tag has 100 characters; at most 64");
  }
  add("more motion than allowed", LineRequest(90), C::RESOURCE_EXHAUSTED,
      "s of motion at the top speed of graph test");
  return cases;
}

class BadRequestTest : public ServerTest {
 protected:
  void SetUp() override {
    StartServer({"--max-path-points", "1000", "--max-path-length-m", "100",
                 "--max-motion-s", "30", "--max-horizon-s", "3"});
  }
};

TEST_F(BadRequestTest, SynthesizeRejectsEachBadRequestBeforeStreaming) {
  const std::vector<BadSynthesis> cases = BadSyntheses();
  ASSERT_GE(cases.size(), 10u);
  for (const BadSynthesis& c : cases) {
    SCOPED_TRACE(c.name);
    const StreamResult r = Synthesize(*stub_, c.request);
    EXPECT_EQ(r.status.error_code(), c.code) << r.status.error_message();
    EXPECT_THAT(r.status.error_message(), ::testing::HasSubstr(c.fragment));
    EXPECT_FALSE(r.header.has_value()) << "no message before the error";
  }
  const auto stats = Stats(*stub_);
  EXPECT_EQ(CountOf(stats, "Synthesize", "INVALID_ARGUMENT") +
                CountOf(stats, "Synthesize", "RESOURCE_EXHAUSTED") +
                CountOf(stats, "Synthesize", "NOT_FOUND"),
            static_cast<std::int64_t>(cases.size()));
}

TEST_F(BadRequestTest, RandomWalkAndGetSkeletonRejectBadRequests) {
  struct Case {
    const char* graph;
    double seconds;
    grpc::StatusCode code;
    const char* fragment;
  };
  const Case cases[] = {
      {"test", 0, grpc::StatusCode::INVALID_ARGUMENT,
       "seconds 0 is not in (0, 30]"},
      {"test", kNaN, grpc::StatusCode::INVALID_ARGUMENT,
       "seconds nan is not in"},
      {"test", -kInf, grpc::StatusCode::INVALID_ARGUMENT,
       "seconds -inf is not in"},
      {"test", 1000, grpc::StatusCode::RESOURCE_EXHAUSTED,
       "seconds 1000 exceeds this server's limit of 30 s"},
      {"walk", 5, grpc::StatusCode::NOT_FOUND, "graph \"walk\" is not on"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.fragment);
    v1::RandomWalkRequest request;
    request.set_graph(c.graph);
    request.set_seconds(c.seconds);
    const StreamResult r = RandomWalk(*stub_, request);
    EXPECT_EQ(r.status.error_code(), c.code) << r.status.error_message();
    EXPECT_THAT(r.status.error_message(), ::testing::HasSubstr(c.fragment));
    EXPECT_FALSE(r.header.has_value());
  }
  for (const std::string graph : {"", "nope"}) {
    auto context = MakeContext();
    v1::GetSkeletonRequest request;
    request.set_graph(graph);
    v1::GetSkeletonResponse response;
    const grpc::Status s =
        stub_->GetSkeleton(context.get(), request, &response);
    EXPECT_EQ(s.error_code(), graph.empty() ? grpc::StatusCode::INVALID_ARGUMENT
                                            : grpc::StatusCode::NOT_FOUND);
  }
}

// A request at exactly the limits is accepted: the limits are inclusive.
TEST_F(BadRequestTest, RequestsAtTheLimitsAreServed) {
  v1::RandomWalkRequest walk;
  walk.set_graph(kTestGraph);
  walk.set_seconds(30);
  const StreamResult r = RandomWalk(*stub_, walk);
  ASSERT_TRUE(r.status.ok()) << r.status.error_message();
  EXPECT_EQ(r.frames, 900);
  v1::SynthesizeRequest line = LineRequest(10);
  line.mutable_search()->set_horizon_s(3);
  EXPECT_TRUE(Synthesize(*stub_, line).status.ok());
}

}  // namespace
}  // namespace motiongraph::testing
