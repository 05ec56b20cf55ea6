// Integration: start-up (health while loading, graph cache, defaults), load
// and flag failures, and graceful shutdown on SIGTERM/SIGINT.
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "absl/strings/match.h"
#include "tests/server/server_fixture.h"
#include "tests/util/test_util.h"

namespace motiongraph::testing {
namespace {

namespace fs = std::filesystem;

int CountCacheFiles(const std::string& dir, const std::string& name) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string f = e.path().filename().string();
    n += absl::StartsWith(f, name + "-") && absl::EndsWith(f, ".mgraph");
  }
  return n;
}

// The server's ListGraphs answer (ok asserted by the caller's EXPECT).
v1::ListGraphsResponse ListGraphsOf(ServerProcess& server) {
  auto stub = MakeStub(MakeChannel(server.address()));
  auto context = MakeContext();
  v1::ListGraphsResponse list;
  EXPECT_TRUE(stub->ListGraphs(context.get(), {}, &list).ok());
  return list;
}

// SIGTERM, a clean exit, then the server's log.
std::string StopAndLog(ServerProcess& server) {
  server.Signal(SIGTERM);
  EXPECT_EQ(server.WaitExit(std::chrono::seconds(20)).value_or(-1), 0);
  return server.Log();
}

class LifecycleTest : public ServerTest {};

TEST_F(LifecycleTest, HealthIsNotServingWhileLoadingThenServing) {
  ScratchDir cache("fresh-cache");
  auto started = ServerProcess::Start(
      {"--data", DataDir(), "--build", "fresh=16:16_1[1-6]@30", "--cache-dir",
       cache.path()},
      /*wait_serving=*/false);
  ASSERT_TRUE(started.ok()) << started.status();
  server_ = *std::move(started);
  channel_ = MakeChannel(server_->address());
  stub_ = MakeStub(channel_);
  // The port file appears before the graph is built.
  EXPECT_EQ(HealthStatus(channel_), kNotServing);
  EXPECT_EQ(HealthStatus(channel_, "motiongraph.v1.MotionGraphService"),
            kNotServing);
  auto context = MakeContext();
  v1::ListGraphsResponse list;
  const grpc::Status loading = stub_->ListGraphs(context.get(), {}, &list);
  EXPECT_EQ(loading.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_THAT(loading.error_message(), ::testing::HasSubstr("still loading"));

  ASSERT_TRUE(server_->WaitServing(std::chrono::seconds(60)).ok());
  EXPECT_EQ(HealthStatus(channel_, "motiongraph.v1.MotionGraphService"),
            kServing);
  auto context2 = MakeContext();
  ASSERT_TRUE(stub_->ListGraphs(context2.get(), {}, &list).ok());
  ASSERT_EQ(list.graphs_size(), 1);
  EXPECT_EQ(list.graphs(0).name(), "fresh");
  const std::string log = server_->Log();
  EXPECT_THAT(log, ::testing::HasSubstr("graph fresh: building: distance map"));
  EXPECT_THAT(log, ::testing::HasSubstr("SERVING 1 graph(s): fresh"));
  EXPECT_EQ(CountCacheFiles(cache.path(), "fresh"), 1);
}

// SIGTERM while a graph is being built (all 58 clips at 120 Hz: seconds of
// distance map) stops the build instead of waiting for it.
TEST_F(LifecycleTest, SigtermDuringAGraphBuildStopsItPromptly) {
  ScratchDir cache("stop-cache");
  auto started =
      ServerProcess::Start({"--data", DataDir(), "--build", "big=16:16_*@120",
                            "--cache-dir", cache.path()},
                           /*wait_serving=*/false);
  ASSERT_TRUE(started.ok()) << started.status();
  server_ = *std::move(started);
  const auto t_wait = std::chrono::steady_clock::now();
  while (!absl::StrContains(server_->Log(), "building: distance map") &&
         SecondsSince(t_wait) < 30) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_THAT(server_->Log(), ::testing::HasSubstr("building: distance map"));
  const auto t0 = std::chrono::steady_clock::now();
  server_->Signal(SIGTERM);
  EXPECT_EQ(server_->WaitExit(std::chrono::seconds(20)).value_or(-1), 0);
  const double exit_s = SecondsSince(t0);
  std::cout << "[server] SIGTERM mid-build: exited after " << exit_s << " s\n";
  EXPECT_LT(exit_s, 1.5) << server_->Log();
  EXPECT_EQ(CountCacheFiles(cache.path(), "big"), 0) << "nothing half-built";
}

TEST_F(LifecycleTest, NextStartLoadsTheCacheAndAChangedInputRebuilds) {
  ScratchDir data("data"), cache("cache");
  const fs::path subject = fs::path(data.path()) / "16";
  fs::create_directories(subject);
  for (const char* f : {"16.asf", "16_15.amc", "16_16.amc", "16_21.amc"}) {
    fs::copy_file(DataPath(std::string("16/") + f), subject / f);
  }
  const std::vector<std::string> args = {"--data",      data.path(),
                                         "--build",     "walks=16:*@30",
                                         "--cache-dir", cache.path()};
  auto start_and_stop = [&]() -> std::string {
    auto s = ServerProcess::Start(args);
    EXPECT_TRUE(s.ok()) << s.status();
    if (!s.ok()) return "";
    (*s)->Signal(SIGTERM);
    EXPECT_EQ((*s)->WaitExit(std::chrono::seconds(20)).value_or(-1), 0);
    return (*s)->Log();
  };
  std::string log = start_and_stop();
  EXPECT_THAT(log, ::testing::HasSubstr("graph walks: building from 6 clips"));
  log = start_and_stop();
  EXPECT_THAT(log, ::testing::HasSubstr("graph walks: loaded cache"));
  EXPECT_THAT(log, ::testing::Not(::testing::HasSubstr("building from")));
  fs::copy_file(DataPath("16/16_22.amc"), subject / "16_22.amc");
  log = start_and_stop();
  EXPECT_THAT(log, ::testing::HasSubstr("graph walks: building from 8 clips"));
  EXPECT_THAT(log, ::testing::HasSubstr("removed stale cache entry"));
  EXPECT_EQ(CountCacheFiles(cache.path(), "walks"), 1);
}

// No flags at all: $MOTIONGRAPH_DATA, the walk-run graph, the XDG cache.
TEST_F(LifecycleTest, DefaultsBuildWalkRunIntoTheXdgCacheAndReuseIt) {
  ScratchDir xdg("xdg");
  const ServerProcess::Env env = {{"XDG_CACHE_HOME", xdg.path()},
                                  {"MOTIONGRAPH_DATA", DataDir()}};
  for (int run = 0; run < 2; ++run) {
    auto s = ServerProcess::Start({}, true, env);
    ASSERT_TRUE(s.ok()) << s.status();
    auto stub = MakeStub(MakeChannel((*s)->address()));
    auto context = MakeContext();
    v1::ListGraphsResponse list;
    ASSERT_TRUE(stub->ListGraphs(context.get(), {}, &list).ok());
    ASSERT_EQ(list.graphs_size(), 1);
    EXPECT_EQ(list.graphs(0).name(), "walk-run");
    // Walks and runs, no stops, each also mirrored (the default).
    EXPECT_EQ(list.graphs(0).clips(), 90);
    // Pruned per label: the runs stay (unlabelled, only the walks' part did).
    // The kinds a request may ask for (not the unlabelled clips' "").
    EXPECT_THAT(list.graphs(0).labels(),
                ::testing::UnorderedElementsAre("walk", "run"));
    EXPECT_GT(list.graphs(0).frames_kept_fraction(), 0.6);
    EXPECT_DOUBLE_EQ(list.graphs(0).frame_rate_hz(), 30);
    (*s)->Signal(SIGINT);
    EXPECT_EQ((*s)->WaitExit(std::chrono::seconds(20)).value_or(-1), 0);
    const std::string log = (*s)->Log();
    EXPECT_THAT(
        log, ::testing::HasSubstr(run == 0 ? "graph walk-run: building"
                                           : "graph walk-run: loaded cache"));
    EXPECT_THAT(log, ::testing::HasSubstr("received SIGINT"));
  }
  EXPECT_EQ(CountCacheFiles(xdg.path() + "/motiongraph", "walk-run"), 1);
}

TEST_F(LifecycleTest, SigtermLetsAnInFlightStreamFinishAndExitsZero) {
  StartServer({"--drain-timeout-s", "60"});
  v1::SynthesizeRequest request = LineRequest(15);
  request.mutable_search()->set_horizon_s(3);
  bool signalled = false;
  int health_during_drain = kServing;
  const StreamResult r = Synthesize(
      *stub_, request, std::chrono::seconds(60),
      [&](grpc::ClientContext&, const StreamResult&) {
        if (!signalled) {
          signalled = true;
          server_->Signal(SIGTERM);
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
          health_during_drain = HealthStatus(MakeChannel(server_->address()));
        }
        return true;
      });
  ASSERT_TRUE(signalled);
  EXPECT_TRUE(r.status.ok()) << r.status.error_message();
  ASSERT_TRUE(r.summary.has_value());
  EXPECT_EQ(r.frames, r.summary->frames());
  EXPECT_NE(health_during_drain, kServing);
  EXPECT_EQ(server_->WaitExit(std::chrono::seconds(30)).value_or(-1), 0);
  const std::string log = server_->Log();
  EXPECT_THAT(log, ::testing::HasSubstr("received SIGTERM"));
  EXPECT_THAT(log,
              ::testing::HasSubstr("draining: health NOT_SERVING, 1 active"));
  EXPECT_THAT(log,
              ::testing::HasSubstr("method=Synthesize graph=test code=OK"));
}

TEST_F(LifecycleTest, SigtermCancelsStreamsStillRunningAtTheDrainDeadline) {
  StartServer({"--drain-timeout-s", "0.5"});
  const v1::SynthesizeRequest request = SlowSearchRequest();
  std::chrono::steady_clock::time_point signalled_at;
  bool signalled = false;
  const StreamResult r =
      Synthesize(*stub_, request, std::chrono::seconds(60),
                 [&](grpc::ClientContext&, const StreamResult&) {
                   if (!signalled) {
                     signalled = true;
                     signalled_at = std::chrono::steady_clock::now();
                     server_->Signal(SIGTERM);
                   }
                   return true;
                 });
  EXPECT_EQ(r.status.error_code(), grpc::StatusCode::UNAVAILABLE)
      << r.status.error_message();
  EXPECT_FALSE(r.summary.has_value());
  EXPECT_EQ(server_->WaitExit(std::chrono::seconds(10)).value_or(-1), 0);
  EXPECT_LT(SecondsSince(signalled_at), 3.0);
  // Logged and counted as the drain's doing, not as a client cancel.
  EXPECT_THAT(
      server_->Log(),
      ::testing::HasSubstr("method=Synthesize graph=test code=UNAVAILABLE"));
  EXPECT_THAT(server_->Log(), ::testing::HasSubstr("drain time ran out"));
}

// --graphs alone serves exactly its files: no default build, so no mocap is
// needed; a file that cannot be read fails alone and is listed as failed.
TEST_F(LifecycleTest, GraphsDirAloneServesItsFilesWithoutMocap) {
  ScratchDir cache("own-cache"), graphs("own-graphs"), home("own-home");
  {
    auto builder = ServerProcess::Start({"--data", DataDir(), "--build",
                                         "small=16:16_1[1-3]@30", "--cache-dir",
                                         cache.path()});
    ASSERT_TRUE(builder.ok()) << builder.status();
    (*builder)->Signal(SIGTERM);
    ASSERT_EQ((*builder)->WaitExit(std::chrono::seconds(20)).value_or(-1), 0);
  }
  for (const auto& e : fs::directory_iterator(cache.path())) {
    if (absl::EndsWith(e.path().string(), ".mgraph")) {
      fs::copy_file(e.path(), graphs.File("mine.mgraph"));
    }
  }
  ASSERT_TRUE(fs::exists(graphs.File("mine.mgraph")));
  {
    std::ofstream broken(graphs.File("broken.mgraph"), std::ios::binary);
    broken << "not a motion graph file";
  }
  const ServerProcess::Env no_mocap = {{"MOTIONGRAPH_DATA", "/nonexistent"},
                                       {"HOME", home.path()},
                                       {"XDG_CACHE_HOME", ""}};
  auto s = ServerProcess::Start({"--graphs", graphs.path()}, true, no_mocap);
  ASSERT_TRUE(s.ok()) << s.status();
  auto stub = MakeStub(MakeChannel((*s)->address()));
  auto context = MakeContext();
  v1::ListGraphsResponse list;
  ASSERT_TRUE(stub->ListGraphs(context.get(), {}, &list).ok());
  ASSERT_EQ(list.graphs_size(), 1);
  EXPECT_EQ(list.graphs(0).name(), "mine");
  ASSERT_EQ(list.failed_graphs_size(), 1);
  EXPECT_EQ(list.failed_graphs(0).name(), "broken");
  EXPECT_THAT(list.failed_graphs(0).origin(),
              ::testing::HasSubstr("broken.mgraph"));
  auto context2 = MakeContext();
  v1::GetSkeletonRequest request;
  request.set_graph("broken");
  v1::GetSkeletonResponse skeleton;
  const grpc::Status refused =
      stub->GetSkeleton(context2.get(), request, &skeleton);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(refused.error_message(),
              ::testing::HasSubstr("graph broken failed to load"));
  (*s)->Signal(SIGTERM);
  EXPECT_EQ((*s)->WaitExit(std::chrono::seconds(20)).value_or(-1), 0);
  const std::string log = (*s)->Log();
  EXPECT_THAT(log, ::testing::HasSubstr("SERVING 1 graph(s): mine"));
  EXPECT_THAT(log, ::testing::HasSubstr("FAILED to load: broken"));
  EXPECT_THAT(log, ::testing::Not(::testing::HasSubstr("walk-run")));

  // --build=default-if-data (the image's default): without mocap the default
  // graph is skipped with a reason, not listed as failed; with mocap it is
  // built (or read from the cache) as --build=default would.
  {
    auto own = ServerProcess::Start(
        {"--graphs", graphs.path(), "--build=default-if-data"}, true, no_mocap);
    ASSERT_TRUE(own.ok()) << own.status();
    const v1::ListGraphsResponse own_list = ListGraphsOf(**own);
    ASSERT_EQ(own_list.graphs_size(), 1);
    EXPECT_EQ(own_list.graphs(0).name(), "mine");
    ASSERT_EQ(own_list.failed_graphs_size(), 1);
    EXPECT_EQ(own_list.failed_graphs(0).name(), "broken");
    EXPECT_THAT(StopAndLog(**own),
                ::testing::HasSubstr("graph walk-run: not built: no mocap at "
                                     "/nonexistent/16"));
  }
  {
    auto with_data = ServerProcess::Start(
        {"--graphs", graphs.path(), "--build=default-if-data", "--data",
         DataDir(), "--cache-dir",
         std::string(MG_TEST_BUILD_DIR) + "/graph-cache"},
        true, {{"HOME", home.path()}, {"XDG_CACHE_HOME", ""}});
    ASSERT_TRUE(with_data.ok()) << with_data.status();
    EXPECT_EQ(ListGraphsOf(**with_data).graphs_size(), 2);
    EXPECT_THAT(StopAndLog(**with_data),
                ::testing::HasSubstr("graph walk-run: ready"));
  }

  // Strict: any failure is fatal.
  auto strict = ServerProcess::Start(
      {"--graphs", graphs.path(), "--require-all-graphs"}, true, no_mocap);
  ASSERT_FALSE(strict.ok());
  EXPECT_THAT(strict.status().message(), ::testing::HasSubstr("code 1"));
  EXPECT_THAT(strict.status().message(),
              ::testing::HasSubstr("1 graph(s) failed to load"));
}

// One --build that fails (no such directory) next to a good one: the good
// one is served, the bad one is listed with its error.
TEST_F(LifecycleTest, ABadBuildNextToAGoodOneServesTheGoodOne) {
  ScratchDir cache("mixed-cache");
  auto s = ServerProcess::Start({"--data", DataDir(), "--build",
                                 "good=16:16_1[1-3]@30", "--build",
                                 "bad=no-such-dir:*@30", "--cache-dir",
                                 cache.path(), "--threshold", "rms:0.06"});
  ASSERT_TRUE(s.ok()) << s.status();
  auto stub = MakeStub(MakeChannel((*s)->address()));
  auto context = MakeContext();
  v1::ListGraphsResponse list;
  ASSERT_TRUE(stub->ListGraphs(context.get(), {}, &list).ok());
  ASSERT_EQ(list.graphs_size(), 1);
  EXPECT_EQ(list.graphs(0).name(), "good");
  ASSERT_EQ(list.failed_graphs_size(), 1);
  EXPECT_EQ(list.failed_graphs(0).name(), "bad");
  EXPECT_THAT(list.failed_graphs(0).origin(),
              ::testing::HasSubstr("--build bad=no-such-dir:*@30"));
  EXPECT_THAT(list.failed_graphs(0).error(),
              ::testing::HasSubstr("no-such-dir"));
  // The server's build flags reach the build (its record names them).
  EXPECT_THAT(list.graphs(0).build_info(), ::testing::HasSubstr("0.06"));
  auto channel = MakeChannel((*s)->address());
  EXPECT_EQ(HealthStatus(channel, "motiongraph.v1.MotionGraphService"),
            kServing);
  // Health per graph: the good one serves, the failed one does not.
  EXPECT_EQ(HealthStatus(channel, "motiongraph.v1.MotionGraphService/good"),
            kServing);
  EXPECT_EQ(HealthStatus(channel, "motiongraph.v1.MotionGraphService/bad"),
            kNotServing);
  // A graph built just now gets the following check in the log (three
  // straight walks at 0.06 m cannot turn: the warning says so).
  EXPECT_THAT((*s)->Log(),
              ::testing::HasSubstr("graph good: following check: line 10 m"));
  EXPECT_THAT((*s)->Log(),
              ::testing::HasSubstr("graph good: warning: this graph cannot "
                                   "follow a circle"));
  (*s)->Signal(SIGTERM);
  EXPECT_EQ((*s)->WaitExit(std::chrono::seconds(20)).value_or(-1), 0);
}

TEST_F(LifecycleTest, LoadFailuresAndBadFlagsExitNonZero) {
  auto missing = ServerProcess::Start(
      {"--data", DataDir(), "--build", "bad=no-such-dir:*@30"});
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.status().message(), ::testing::HasSubstr("code 1"));
  EXPECT_THAT(missing.status().message(),
              ::testing::HasSubstr("cannot load graphs"));

  // Only a build skipped for want of its mocap: nothing to serve, said why.
  auto skipped = ServerProcess::Start(
      {"--data", "/nonexistent", "--build=default-if-data"});
  ASSERT_FALSE(skipped.ok());
  EXPECT_THAT(skipped.status().message(), ::testing::HasSubstr("code 1"));
  EXPECT_THAT(skipped.status().message(),
              ::testing::HasSubstr("walk-run was not built: no mocap at "
                                   "/nonexistent/16"));
  // The subject's own folder given as the data root (a container's mocap
  // mounted one level too deep): the message says which folder to give.
  auto too_deep = ServerProcess::Start(
      {"--data", DataDir() + "/16", "--build=default-if-data"});
  ASSERT_FALSE(too_deep.ok());
  EXPECT_THAT(too_deep.status().message(),
              ::testing::HasSubstr("/16 itself holds mocap files"));
  EXPECT_THAT(too_deep.status().message(),
              ::testing::HasSubstr("give the folder above it, whose 16/ holds "
                                   "them"));

  // --build=none appended to a command that builds (the Kubernetes overlay
  // on the image's default command): nothing is built, even with the mocap
  // there, so an empty graphs volume fails loudly.
  ScratchDir empty("none-graphs");
  auto none =
      ServerProcess::Start({"--data", DataDir(), "--graphs", empty.path(),
                            "--build=default-if-data", "--build=none"});
  ASSERT_FALSE(none.ok());
  EXPECT_THAT(none.status().message(),
              ::testing::HasSubstr("no --build spec was given"));

  auto bad_flag = ServerProcess::Start({"--max-streams", "0"});
  ASSERT_FALSE(bad_flag.ok());
  EXPECT_THAT(bad_flag.status().message(), ::testing::HasSubstr("code 2"));
  EXPECT_THAT(bad_flag.status().message(),
              ::testing::HasSubstr("--max-streams 0 must be at least 1"));

  auto bad_spec = ServerProcess::Start({"--build", "no-equals-sign"});
  ASSERT_FALSE(bad_spec.ok());
  EXPECT_THAT(bad_spec.status().message(), ::testing::HasSubstr("code 2"));

  auto bad_threshold = ServerProcess::Start({"--threshold", "rms"});
  ASSERT_FALSE(bad_threshold.ok());
  EXPECT_THAT(bad_threshold.status().message(), ::testing::HasSubstr("code 2"));
  EXPECT_THAT(bad_threshold.status().message(),
              ::testing::HasSubstr("--threshold 'rms': expected auto"));

  auto bad_bridges = ServerProcess::Start({"--bridge-max-rms", "nan"});
  ASSERT_FALSE(bad_bridges.ok());
  EXPECT_THAT(bad_bridges.status().message(), ::testing::HasSubstr("code 2"));
  EXPECT_THAT(bad_bridges.status().message(),
              ::testing::HasSubstr("--bridge-max-rms in [0, 10] m"));

  auto no_stall = ServerProcess::Start({"--stream-stall-timeout-s", "0"});
  ASSERT_FALSE(no_stall.ok());
  EXPECT_THAT(no_stall.status().message(), ::testing::HasSubstr("code 2"));
  EXPECT_THAT(no_stall.status().message(),
              ::testing::HasSubstr("--stream-stall-timeout-s 0 must be in"));

  auto endless_drain = ServerProcess::Start({"--drain-timeout-s", "inf"});
  ASSERT_FALSE(endless_drain.ok());
  EXPECT_THAT(endless_drain.status().message(), ::testing::HasSubstr("code 2"));
  EXPECT_THAT(endless_drain.status().message(),
              ::testing::HasSubstr("--drain-timeout-s must be in [0, 86400]"));

  ScratchDir cache("labels-cache");
  auto no_labels = ServerProcess::Start(
      {"--data", DataDir(), "--build", "l=16:16_11@30", "--cache-dir",
       cache.path(), "--labels", "/nonexistent/kinds.labels"});
  ASSERT_FALSE(no_labels.ok());
  EXPECT_THAT(no_labels.status().message(), ::testing::HasSubstr("code 1"));
  EXPECT_THAT(no_labels.status().message(),
              ::testing::HasSubstr("/nonexistent/kinds.labels"));
}

}  // namespace
}  // namespace motiongraph::testing
