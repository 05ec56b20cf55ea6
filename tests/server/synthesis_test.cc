// Integration: listing, skeletons, path synthesis and random walks over
// loopback against a real server process.
#include <filesystem>
#include <glm/glm.hpp>
#include <thread>

#include "absl/strings/match.h"
#include "common/graph/graph_file.h"
#include "common/motion/kinematics.h"
#include "common/motion/rotation.h"
#include "tests/server/server_fixture.h"
#include "tests/util/test_util.h"

namespace motiongraph::testing {
namespace {

class SynthesisTest : public ServerTest {};

TEST_F(SynthesisTest, ListGraphsDescribesTheServedGraph) {
  StartServer();
  auto context = MakeContext();
  v1::ListGraphsResponse response;
  ASSERT_TRUE(stub_->ListGraphs(context.get(), {}, &response).ok());
  ASSERT_EQ(response.graphs_size(), 1);
  const v1::GraphSummary& g = response.graphs(0);
  EXPECT_EQ(g.name(), kTestGraph);
  EXPECT_EQ(g.skeleton_name(), "16");
  EXPECT_DOUBLE_EQ(g.frame_rate_hz(), 30);
  EXPECT_EQ(g.clips(), 6);
  EXPECT_EQ(g.joints(), 38);
  EXPECT_GT(g.database_frames(), 600);
  EXPECT_GT(g.nodes(), 0);
  EXPECT_GT(g.edges(), g.nodes());
  EXPECT_GT(g.transitions(), 0);
  EXPECT_GT(g.frames_kept_fraction(), 0);
  EXPECT_LE(g.frames_kept_fraction(), 1);
  EXPECT_NEAR(g.window_s(), 1.0 / 3.0, 1e-9);
  EXPECT_THAT(g.build_info(), ::testing::HasSubstr("clips: 16_1[1-6]"));
  EXPECT_THAT(g.build_info(), ::testing::HasSubstr("source: 16_15.amc"));
  // The built-in subject 16 labels: these six trials are walks.
  EXPECT_THAT(g.labels(), ::testing::Contains("walk"));
  EXPECT_THAT(
      g.build_info(),
      ::testing::HasSubstr("labels-source: subject16.labels (built in)"));
}

TEST_F(SynthesisTest, GetSkeletonMatchesTheGraphFile) {
  StartServer();
  auto context = MakeContext();
  v1::GetSkeletonRequest request;
  request.set_graph(kTestGraph);
  v1::GetSkeletonResponse response;
  ASSERT_TRUE(stub_->GetSkeleton(context.get(), request, &response).ok());
  std::string file;
  for (const auto& e : std::filesystem::directory_iterator(
           std::string(MG_TEST_BUILD_DIR) + "/graph-cache")) {
    if (absl::StartsWith(e.path().filename().string(), "test-")) {
      file = e.path().string();
    }
  }
  ASSERT_FALSE(file.empty());
  ASSERT_OK_AND_ASSIGN(MotionGraph graph, ReadGraphFile(file));
  const Skeleton& s = graph.skeleton();
  const v1::Skeleton& got = response.skeleton();
  EXPECT_EQ(got.name(), s.name());
  ASSERT_EQ(got.joints_size(), s.num_joints());
  for (int j = 0; j < s.num_joints(); ++j) {
    const v1::Joint& joint = got.joints(j);
    EXPECT_EQ(joint.name(), s.names()[j]);
    EXPECT_EQ(joint.parent(), s.parents()[j]);
    EXPECT_LT(joint.parent(), j);
    EXPECT_VEC3_NEAR(glm::vec3(joint.offset_m().x(), joint.offset_m().y(),
                               joint.offset_m().z()),
                     s.offsets()[j], 0.0f);
    EXPECT_EQ(joint.end_site(), s.is_end_site()[j] != 0);
  }
}

// A long line: the search takes long enough that the first chunk must arrive
// well before the last one is computed.
TEST_F(SynthesisTest, LabelledSearchFollowsThePath) {
  StartServer();
  v1::SynthesizeRequest request = LineRequest(10);
  request.mutable_search()->add_labels("walk");
  const StreamResult r = Synthesize(*stub_, request);
  ASSERT_TRUE(r.status.ok()) << r.status.error_message();
  ASSERT_TRUE(r.summary);
  EXPECT_TRUE(r.summary->halted());
  EXPECT_LT(r.summary->metrics().rms_deviation_m(), 0.05);
}

// Cleanup is on unless the request turns it off; the summary says what ran
// and the planted feet stay put only with it.
TEST_F(SynthesisTest, FeetAreCleanedUnlessTheRequestSaysNo) {
  StartServer();
  v1::SynthesizeRequest request = LineRequest(5);
  const StreamResult on = Synthesize(*stub_, request);
  request.set_cleanup(false);
  request.set_transition_blend(v1::TRANSITION_BLEND_INERTIALIZED);
  const StreamResult off = Synthesize(*stub_, request);
  for (const StreamResult* r : {&on, &off}) {
    ASSERT_TRUE(r->status.ok()) << r->status.error_message();
    ASSERT_TRUE(r->summary);
    EXPECT_EQ(r->summary->frames(), r->frames);
  }
  const v1::Metrics& a = on.summary->metrics();
  const v1::Metrics& b = off.summary->metrics();
  EXPECT_TRUE(a.cleanup());
  EXPECT_EQ(a.transition_blend(), v1::TRANSITION_BLEND_LINEAR);
  EXPECT_FALSE(b.cleanup());
  EXPECT_EQ(b.transition_blend(), v1::TRANSITION_BLEND_INERTIALIZED);
  EXPECT_GT(a.contact_frames(), 0);
  EXPECT_LE(a.mean_slide_per_contact_m(), 0.001);
  EXPECT_EQ(a.skate_ratio(), 0.0);
  EXPECT_LT(a.ik_max_error_m(), 0.001);
  EXPECT_GT(a.cleanup_delay_s(), 0.0);
  EXPECT_LE(a.cleanup_delay_s(), 0.2);
  EXPECT_GT(b.mean_slide_per_contact_m(), a.mean_slide_per_contact_m());
  // The speed limits' numbers: an ankle lags by centimetres at most, and a
  // lag only where legs were slowed (MetricsToProto's own test checks the
  // fields are carried).
  EXPECT_LT(a.max_speed_limited_lag_m(), 0.1);
  if (a.speed_limited_leg_frames() == 0) {
    EXPECT_EQ(a.max_speed_limited_lag_m(), 0.0);
  }
  // The pop yardstick reaches the wire: some joint moves, none faster than
  // its source ever turns it by much on a straight line.
  for (const v1::Metrics* m : {&a, &b}) {
    EXPECT_GT(m->max_rotation_speed_over_source_max(), 0.2);
    EXPECT_LT(m->max_rotation_speed_over_source_max(), 1.5);
  }
}

// 90-degree corners every 2 m, which the test graph's veering walks once
// circled the end of until a rule ended them: the search follows the walkable
// path (corners rounded to 0.5 m) to the end, and the summary says so.
// On the test graph (six walks, which turn poorly) this zigzag reaches its end
// with a 2 s horizon and strays 1.8 m off with the default 2.5 s (its walks
// are about 1 m off either way; on the real graphs both horizons reach the
// end), so the test, which is about corners being rounded to the end and
// halting there, asks for 2 s.
TEST_F(SynthesisTest, SharpCornersAreFollowedToTheEnd) {
  StartServer();
  v1::SynthesizeRequest request = ZigzagRequest(2.0, 6, kPi / 4);
  request.mutable_search()->set_horizon_s(2);
  const StreamResult r = Synthesize(*stub_, request);
  ASSERT_TRUE(r.status.ok()) << r.status.error_message();
  ASSERT_TRUE(r.summary);
  EXPECT_TRUE(r.summary->halted());
  EXPECT_FALSE(r.summary->motion_cap());
  EXPECT_FALSE(r.summary->overshoot());
  EXPECT_LT(r.summary->end_distance_m(), 0.3 + 1e-6);
  EXPECT_LT(r.summary->metrics().duration_s(), 40);
}

TEST_F(SynthesisTest, SynthesizeStreamsFramesInOrderWhileSearching) {
  StartServer();
  constexpr double kLength = 80;
  v1::SynthesizeRequest request = LineRequest(kLength);
  request.set_include_global_positions(true);
  const StreamResult r = Synthesize(*stub_, request);
  ASSERT_TRUE(r.status.ok()) << r.status.error_message();
  EXPECT_THAT(r.errors, ::testing::IsEmpty());
  ASSERT_TRUE(r.header && r.summary);
  const v1::StreamHeader& h = *r.header;
  EXPECT_FALSE(h.request_id().empty());
  EXPECT_EQ(h.graph(), kTestGraph);
  EXPECT_EQ(h.num_joints(), 38);
  EXPECT_EQ(h.skeleton().joints_size(), 38);
  EXPECT_NEAR(h.path_length_m(), kLength, 1e-9);
  // Resampled at 1 cm, thinned to 10 cm for the header, both ends kept.
  ASSERT_EQ(h.resampled_path_size(), 801);
  EXPECT_NEAR(h.resampled_path(800).z_m(), kLength, 1e-9);

  ASSERT_GE(r.chunks.size(), 20u);
  EXPECT_EQ(r.frames, r.summary->frames());
  EXPECT_TRUE(r.summary->halted());
  EXPECT_TRUE(r.chunks.back().final());
  EXPECT_NEAR(r.summary->metrics().duration_s(), r.frames / 30.0, 1e-9);
  double progress = 0;
  for (const v1::FrameChunk& c : r.chunks) {
    EXPECT_GE(c.progress(), progress);
    EXPECT_LE(c.progress(), 1.0);
    progress = c.progress();
  }
  // Arrival: first chunk long before the summary, and the server agrees.
  const double first = r.chunk_arrival_s.front();
  std::cout << "[server] 80 m line: " << r.frames << " frames, first chunk "
            << 1000 * first << " ms, summary " << 1000 * r.summary_arrival_s
            << " ms after the call\n";
  EXPECT_LT(first, 0.5 * r.summary_arrival_s);
  const v1::StreamSummary& s = *r.summary;
  EXPECT_GT(s.metrics().first_chunk_wall_s(), 0);
  EXPECT_LT(s.metrics().first_chunk_wall_s(), 0.5 * s.server_wall_s());
  EXPECT_GT(s.metrics().search_cpu_s(), s.metrics().first_chunk_cpu_s());
  EXPECT_LT(s.metrics().rms_deviation_m(), 0.2);

  // Frames: unit quaternions; global positions are FK of the local rotations.
  std::vector<int> parents;
  std::vector<glm::vec3> offsets;
  for (const v1::Joint& j : h.skeleton().joints()) {
    parents.push_back(j.parent());
    offsets.emplace_back(j.offset_m().x(), j.offset_m().y(), j.offset_m().z());
  }
  std::vector<glm::quat> local(38), global_rot(38);
  std::vector<glm::vec3> global(38);
  float worst = 0;
  // Contacts: per leg the ankle and the toe (subject 16: lfoot, ltoes,
  // rfoot, rtoes); a planted joint is near the floor and, with the footskate
  // cleanup, still from one planted frame to the next.
  ASSERT_EQ(h.contact_joints_size(), 4);
  for (int joint : h.contact_joints()) {
    EXPECT_THAT(h.skeleton().joints(joint).name(),
                ::testing::AnyOf(::testing::HasSubstr("foot"),
                                 ::testing::HasSubstr("toe")));
  }
  int planted_frames = 0, frames_seen = 0;
  float highest_planted = 0, fastest_planted = 0;
  std::vector<glm::vec3> before(4);
  std::uint32_t mask_before = 0;
  for (const v1::FrameChunk& c : r.chunks) {
    for (const v1::Frame& f : c.frames()) {
      ++frames_seen;
      planted_frames += f.contacts() != 0;
      for (int i = 0; i < h.contact_joints_size(); ++i) {
        const float* p =
            f.global_positions_m().data() + 3 * h.contact_joints(i);
        const glm::vec3 at(p[0], p[1], p[2]);
        if ((f.contacts() >> i) & 1u) {
          highest_planted = std::max(highest_planted, at.y);
          if ((mask_before >> i) & 1u)
            fastest_planted =
                std::max(fastest_planted, 30.0f * glm::length(at - before[i]));
        }
        before[i] = at;
      }
      mask_before = f.contacts();
    }
  }
  std::cout << "[server] contacts: " << planted_frames << " of " << frames_seen
            << " frames with a planted point, highest planted "
            << 100 * highest_planted << " cm, fastest " << fastest_planted
            << " m/s\n";
  EXPECT_GT(planted_frames, frames_seen / 2);
  EXPECT_LT(highest_planted, 0.15f);
  EXPECT_LT(fastest_planted, 0.05f);
  for (const v1::FrameChunk& c : r.chunks) {
    for (const v1::Frame& f : c.frames()) {
      ASSERT_EQ(f.root_position_m_size(), 3);
      ASSERT_EQ(f.local_rotations_wxyz_size(), 4 * 38);
      ASSERT_EQ(f.global_positions_m_size(), 3 * 38);
      for (int j = 0; j < 38; ++j) {
        const float* q = f.local_rotations_wxyz().data() + 4 * j;
        local[j] = glm::quat(q[0], q[1], q[2], q[3]);
        EXPECT_NEAR(glm::length(local[j]), 1.0f, 1e-4f);
      }
      const glm::vec3 root(f.root_position_m(0), f.root_position_m(1),
                           f.root_position_m(2));
      ForwardKinematics(parents, offsets, root, local, global, global_rot);
      for (int j = 0; j < 38; ++j) {
        const float* p = f.global_positions_m().data() + 3 * j;
        worst = std::max(worst,
                         glm::length(global[j] - glm::vec3(p[0], p[1], p[2])));
      }
    }
  }
  EXPECT_LT(worst, 1e-4f);
  const v1::Frame& last =
      r.chunks.back().frames(r.chunks.back().frames_size() - 1);
  EXPECT_LT(
      std::hypot(last.root_position_m(0), last.root_position_m(2) - kLength),
      0.35);
}

TEST_F(SynthesisTest, RandomWalkIsReproducibleBySeed) {
  StartServer();
  v1::RandomWalkRequest request;
  request.set_graph(kTestGraph);
  request.set_seconds(5);
  request.set_seed(7);
  const StreamResult a = RandomWalk(*stub_, request);
  const StreamResult b = RandomWalk(*stub_, request);
  request.set_seed(8);
  const StreamResult c = RandomWalk(*stub_, request);
  for (const StreamResult* r : {&a, &b, &c}) {
    ASSERT_TRUE(r->status.ok()) << r->status.error_message();
    EXPECT_THAT(r->errors, ::testing::IsEmpty());
    ASSERT_TRUE(r->header && r->summary);
    EXPECT_EQ(r->header->resampled_path_size(), 0);
    EXPECT_EQ(r->frames, 150);  // ceil(5 s x 30 Hz), exactly.
    EXPECT_EQ(r->summary->frames(), 150);
    EXPECT_TRUE(r->chunks.back().final());
    EXPECT_DOUBLE_EQ(r->chunks.back().progress(), 1.0);
  }
  auto flat = [](const StreamResult& r) {
    std::string bytes;
    for (const auto& chunk : r.chunks) bytes += chunk.SerializeAsString();
    return bytes;
  };
  EXPECT_EQ(flat(a), flat(b));
  EXPECT_NE(flat(a), flat(c));
}

// 16 streams at once; each must equal the same request run alone (the search
// is deterministic), so streams cannot have mixed frames.
TEST_F(SynthesisTest, SixteenConcurrentStreamsAllCompleteCorrectly) {
  StartServer();
  constexpr int kStreams = 16;
  std::vector<StreamResult> results(kStreams);
  std::vector<std::thread> threads;
  for (int i = 0; i < kStreams; ++i) {
    threads.emplace_back([&, i] {
      auto stub = MakeStub(MakeChannel(server_->address()));
      results[i] = Synthesize(*stub, CircleRequest(1.2 + 0.05 * (i % 4)));
    });
  }
  for (std::thread& t : threads) t.join();
  for (int i = 0; i < kStreams; ++i) {
    SCOPED_TRACE(i);
    const StreamResult& r = results[i];
    ASSERT_TRUE(r.status.ok()) << r.status.error_message();
    EXPECT_THAT(r.errors, ::testing::IsEmpty());
    ASSERT_TRUE(r.summary);
    EXPECT_EQ(r.frames, r.summary->frames());
    EXPECT_TRUE(r.summary->halted());
  }
  for (int i = 0; i < 4; ++i) {
    const StreamResult alone =
        Synthesize(*stub_, CircleRequest(1.2 + 0.05 * i));
    ASSERT_TRUE(alone.status.ok());
    for (int k = i; k < kStreams; k += 4) {
      ASSERT_EQ(results[k].chunks.size(), alone.chunks.size());
      for (std::size_t c = 0; c < alone.chunks.size(); ++c) {
        EXPECT_EQ(results[k].chunks[c].SerializeAsString(),
                  alone.chunks[c].SerializeAsString());
      }
    }
  }
  EXPECT_EQ(CountOf(Stats(*stub_), "Synthesize", "OK"), kStreams + 4);
}

TEST_F(SynthesisTest, GetServerStatsCountsCallsAndEchoesRequestIds) {
  StartServer();
  for (int i = 0; i < 2; ++i) {
    auto context = MakeContext();
    v1::ListGraphsResponse response;
    ASSERT_TRUE(stub_->ListGraphs(context.get(), {}, &response).ok());
  }
  auto context = MakeContext();
  context->AddMetadata("x-request-id", "my-request-42");
  v1::GetSkeletonRequest request;
  request.set_graph("no-such-graph");
  v1::GetSkeletonResponse response;
  EXPECT_EQ(stub_->GetSkeleton(context.get(), request, &response).error_code(),
            grpc::StatusCode::NOT_FOUND);
  const auto& md = context->GetServerInitialMetadata();
  auto it = md.find("x-request-id");
  ASSERT_NE(it, md.end());
  EXPECT_EQ(std::string(it->second.data(), it->second.size()), "my-request-42");

  const v1::GetServerStatsResponse stats = Stats(*stub_);
  EXPECT_TRUE(
      absl::EndsWith(stats.server_id(), ":" + std::to_string(server_->pid())))
      << stats.server_id();
  EXPECT_GT(stats.uptime_s(), 0);
  EXPECT_EQ(stats.active_streams(), 0);
  EXPECT_EQ(stats.max_concurrent_streams(), 64);
  EXPECT_GE(stats.worker_threads(), 4);
  EXPECT_GT(stats.resident_memory_bytes(), 10 << 20);
  EXPECT_EQ(CountOf(stats, "ListGraphs", "OK"), 2);
  EXPECT_EQ(CountOf(stats, "GetSkeleton", "NOT_FOUND"), 1);
  const std::string log = server_->Log();
  EXPECT_THAT(log, ::testing::HasSubstr(
                       "request id=my-request-42 peer=ipv4:127.0.0.1:"));
  EXPECT_THAT(log,
              ::testing::HasSubstr(
                  "method=GetSkeleton graph=no-such-graph code=NOT_FOUND"));
}

}  // namespace
}  // namespace motiongraph::testing
