// Integration: the README's scripted clients, run exactly as documented
// against a server with the default walk-run graph: the Python example
// client (its BVH must load back with the C++ reader and match the server's
// global positions) and `buf curl` through server reflection.
#include <cstdio>
#include <filesystem>

#include "absl/strings/str_cat.h"
#include "common/base/file_io.h"
#include "common/io/bvh_reader.h"
#include "common/motion/kinematics.h"
#include "tests/server/server_fixture.h"
#include "tests/util/test_util.h"

namespace motiongraph::testing {
namespace {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

CommandResult RunCommand(const std::string& command) {
  CommandResult r;
  std::FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) {
    r.output.append(buffer, n);
  }
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class ScriptedClientTest : public ServerTest {
 protected:
  // The out-of-the-box graph, cached beside the test graph.
  void StartDefaultServer(const std::vector<std::string>& extra = {}) {
    std::vector<std::string> flags = {
        "--data", DataDir(), "--cache-dir",
        std::string(MG_TEST_BUILD_DIR) + "/graph-cache"};
    flags.insert(flags.end(), extra.begin(), extra.end());
    auto s = ServerProcess::Start(flags);
    ASSERT_TRUE(s.ok()) << s.status();
    server_ = *std::move(s);
    channel_ = MakeChannel(server_->address());
    stub_ = MakeStub(channel_);
  }

  // The README's command line, run from the repository root.
  CommandResult Python(const std::string& args) {
    return RunCommand(absl::StrCat(
        "cd ", MG_SOURCE_DIR, " && MOTIONGRAPH_PYTHON_STUBS=", MG_PYTHON_STUBS,
        " /usr/bin/python3 client/python/motiongraph_client.py"
        " --server ",
        server_->address(), " ", args));
  }
};

TEST_F(ScriptedClientTest, PythonClientListsAndWritesACircleBvh) {
  StartDefaultServer();
  const CommandResult list = Python("list");
  ASSERT_EQ(list.exit_code, 0) << list.output;
  EXPECT_THAT(list.output,
              ::testing::HasSubstr("walk-run: skeleton 16, 30 Hz, 90 clips"));
  // Which kinds lead to which (GraphSummary.kind_reach): over its bridges.
  EXPECT_THAT(list.output,
              ::testing::ContainsRegex("a walk leads from: walk to run yes, "
                                       "run to walk yes; [1-9][0-9]* bridges "
                                       "between kinds"));

  ScratchDir dir("python");
  const CommandResult circle =
      Python("circle --radius 1.41 --out " + dir.File("circle.bvh"));
  ASSERT_EQ(circle.exit_code, 0) << circle.output;
  EXPECT_THAT(circle.output, ::testing::HasSubstr("outcome: reached_end"));

  ASSERT_OK_AND_ASSIGN(BvhData bvh, ReadBvhFile(dir.File("circle.bvh")));
  // The same request from C++, with the server's global positions.
  v1::SynthesizeRequest request = CircleRequest(1.41, "walk-run");
  request.set_include_global_positions(true);
  const StreamResult r = Synthesize(*stub_, request);
  ASSERT_TRUE(r.status.ok()) << r.status.error_message();
  ASSERT_EQ(bvh.clip.num_frames(), r.frames);
  EXPECT_NEAR(bvh.clip.frame_rate_hz, 30.0, 1e-6);
  const Skeleton& s = bvh.skeleton;
  // Match joints by name (the BVH may add "<joint>_end" sites).
  std::vector<int> bvh_joint;
  for (const v1::Joint& j : r.header->skeleton().joints()) {
    bvh_joint.push_back(s.FindJoint(j.name()));
  }
  std::vector<glm::vec3> positions(static_cast<std::size_t>(r.frames) *
                                   s.num_joints());
  ForwardKinematicsClip(s, bvh.clip, positions);
  float worst = 0;
  int frame = 0, matched = 0;
  for (const v1::FrameChunk& c : r.chunks) {
    for (const v1::Frame& f : c.frames()) {
      for (std::size_t j = 0; j < bvh_joint.size(); ++j) {
        if (bvh_joint[j] < 0) continue;
        ++matched;
        const float* p = f.global_positions_m().data() + 3 * j;
        const glm::vec3 got =
            positions[static_cast<std::size_t>(frame) * s.num_joints() +
                      bvh_joint[j]];
        worst = std::max(worst, glm::length(got - glm::vec3(p[0], p[1], p[2])));
      }
      ++frame;
    }
  }
  EXPECT_GE(matched, 31 * r.frames);  // Every rotated joint at least.
  std::cout << "[server] python BVH vs server global positions: " << r.frames
            << " frames, largest difference " << worst << " m\n";
  EXPECT_LT(worst, 1e-3f);
}

// Your own path from a file, JSON or CSV (comments and all) as `motiongraph
// synth` reads them: the same walk either way; a NaN is invalid input naming
// the file and line (exit 2), a file that is not there a clear error (exit 1);
// and bad numbers or timelines elsewhere are named too (exit 2, no
// traceback).
TEST_F(ScriptedClientTest, PythonClientFollowsAPathFileOfYourOwn) {
  StartDefaultServer();
  ScratchDir dir("python-path");
  ASSERT_OK(WriteFileAtomically(dir.File("l.json"),
                                "{\"points\": [[0, 0], [0, 3], [2, 3]]}"));
  ASSERT_OK(WriteFileAtomically(dir.File("l.csv"),
                                "x,z\n0,0  # the start\n0,3\n2,3\n"));
  ASSERT_OK(WriteFileAtomically(dir.File("nan.csv"), "0,0\n0,nan\n1,2\n"));
  const CommandResult json =
      Python("path " + dir.File("l.json") + " --out " + dir.File("l.bvh"));
  ASSERT_EQ(json.exit_code, 0) << json.output;
  EXPECT_THAT(json.output, ::testing::HasSubstr("outcome: reached_end"));
  EXPECT_THAT(json.output, ::testing::HasSubstr("fastest joint"));
  ASSERT_OK_AND_ASSIGN(BvhData bvh, ReadBvhFile(dir.File("l.bvh")));
  const CommandResult csv = Python("path " + dir.File("l.csv"));
  ASSERT_EQ(csv.exit_code, 0) << csv.output;
  // The same frames from the same points.
  const std::string frames =
      absl::StrCat(": ", bvh.clip.num_frames(), " frames");
  EXPECT_THAT(csv.output, ::testing::HasSubstr(frames));
  const CommandResult nan = Python("path " + dir.File("nan.csv"));
  EXPECT_EQ(nan.exit_code, 2);  // Invalid input, as synth, with file and line.
  EXPECT_THAT(nan.output, ::testing::HasSubstr("nan.csv:2:"));
  EXPECT_THAT(nan.output, ::testing::HasSubstr("is not finite"));
  // Per-segment labels are sent (they were dropped with a note), so a label
  // the graph lacks is refused as synth refuses it. (Walk then run is
  // followed too, but this graph's walks and runs hardly connect and the
  // search takes seconds: synth the same.)
  ASSERT_OK(WriteFileAtomically(dir.File("walk-run.csv"),
                                "x,z,label\n0,0\n0,3,walk\n0,6,walk\n"));
  const CommandResult labelled = Python("path " + dir.File("walk-run.csv"));
  EXPECT_EQ(labelled.exit_code, 0) << labelled.output;
  EXPECT_THAT(labelled.output, ::testing::HasSubstr("outcome: reached_end"));
  // A run asked for is run (it was walked, every frame a mismatch: walk-run's
  // walks never blend into its runs under the threshold), and so is walk then
  // run, over the graph's bridges between the two; kept to the walks
  // (--labels walk), the run cannot be served, and the frames that played
  // another kind arrive in the summary and are printed.
  ASSERT_OK(
      WriteFileAtomically(dir.File("run.csv"), "x,z,label\n0,0\n0,10,run\n"));
  const CommandResult run = Python("path " + dir.File("run.csv"));
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, ::testing::HasSubstr("outcome: reached_end"));
  EXPECT_THAT(run.output, ::testing::Not(::testing::HasSubstr("labels: ")));
  ASSERT_OK(WriteFileAtomically(dir.File("then-run.csv"),
                                "x,z,label\n0,0\n0,3,walk\n0,6,run\n"));
  const CommandResult then_run = Python("path " + dir.File("then-run.csv"));
  EXPECT_EQ(then_run.exit_code, 0) << then_run.output;
  EXPECT_THAT(then_run.output, ::testing::HasSubstr("outcome: reached_end"));
  EXPECT_THAT(then_run.output,
              ::testing::Not(::testing::HasSubstr("labels: ")));
  const CommandResult walks_only =
      Python("path " + dir.File("then-run.csv") + " --labels walk");
  EXPECT_THAT(walks_only.output,
              ::testing::ContainsRegex("labels: [1-9][0-9]* of [0-9]+ frames "
                                       "played another kind"));
  ASSERT_OK(WriteFileAtomically(dir.File("swim.csv"),
                                "x,z,label\n0,0\n0,3,walk\n0,6,swim\n"));
  const CommandResult swim = Python("path " + dir.File("swim.csv"));
  EXPECT_EQ(swim.exit_code, 2) << swim.output;
  EXPECT_THAT(swim.output, ::testing::HasSubstr("path_labels[1] \"swim\""));
  // Read as synth reads them: the first point takes no label (it was dropped).
  ASSERT_OK(WriteFileAtomically(dir.File("first.csv"),
                                "0,0,walk\n0,3,walk\n0,6,walk\n"));
  const CommandResult first = Python("path " + dir.File("first.csv"));
  EXPECT_EQ(first.exit_code, 2) << first.output;
  EXPECT_THAT(first.output, ::testing::HasSubstr(
                                "first.csv:1: the first point takes no label"));
  ASSERT_OK(WriteFileAtomically(dir.File("semi.csv"), "0;0\n0;3\n"));
  const CommandResult semi = Python("path " + dir.File("semi.csv"));
  EXPECT_EQ(semi.exit_code, 2);
  EXPECT_THAT(semi.output, ::testing::HasSubstr("this line has semicolons"));
  const CommandResult missing = Python("path " + dir.File("missing.json"));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_THAT(missing.output, ::testing::HasSubstr("missing.json"));
  EXPECT_THAT(missing.output,
              ::testing::Not(::testing::HasSubstr("Traceback")));
  // A circle of 1e9 m once built 6e10 points until the kernel killed it.
  ASSERT_OK(WriteFileAtomically(dir.File("bad.json"),
                                "{\"inputs\": [{\"t\": 0, \"heading_deg\": "
                                "0, \"speed\": -2}]}"));
  ASSERT_OK(WriteFileAtomically(dir.File("empty.json"), ""));
  ASSERT_OK(WriteFileAtomically(
      dir.File("sped.json"),
      "{\"inputs\": [{\"t\": 0, \"heading_deg\": 0, \"sped\": 3.5}]}"));
  ASSERT_OK(WriteFileAtomically(
      dir.File("stop.json"), "{\"inputs\": [{\"t\": 0, \"stop\": \"no\"}]}"));
  ASSERT_OK(WriteFileAtomically(
      dir.File("late.json"),
      "{\"duration_s\": 4, \"inputs\": [{\"t\": 1e9, \"heading_deg\": 0}]}"));
  for (const auto& [verb, says] :
       std::vector<std::pair<std::string, std::string>>{
           {"circle --radius 1e9", "--radius 1000000000.0: expected metres"},
           {"circle --radius nan", "--radius nan"},
           {"steer " + dir.File("bad.json"), "inputs[0].speed -2"},
           {"steer " + dir.File("empty.json"), "empty.json: not JSON"},
           // A misspelt key walked at the default speed, a "no" stopped, an
           // input after the end kept the session waiting for it.
           {"steer " + dir.File("sped.json"),
            "inputs[0]: unknown key \"sped\""},
           {"steer " + dir.File("stop.json"), "inputs[0].stop 'no'"},
           {"steer " + dir.File("late.json"),
            "1 input(s) after duration_s 4 s"}}) {
    const CommandResult r = Python(verb);
    EXPECT_EQ(r.exit_code, 2) << verb << ": " << r.output;
    EXPECT_THAT(r.output, ::testing::HasSubstr(says)) << verb;
    EXPECT_THAT(r.output, ::testing::Not(::testing::HasSubstr("Traceback")));
  }
}

// A steering timeline plays to its duration however long its inputs are
// apart: the server ends a session it hears nothing from for
// --steer-idle-timeout-s, so between inputs the client repeats the newest (a
// 40 s timeline with inputs at 0 and 2 s ended, exit 0, after 32 s). A
// session the server's own limit ends first says so and exits 4.
TEST_F(ScriptedClientTest, PythonSteerPlaysTheWholeTimelineOrSaysItDidNot) {
  StartDefaultServer(
      {"--steer-idle-timeout-s", "1.5", "--max-steer-session-s", "5"});
  ScratchDir dir("python-steer-idle");
  ASSERT_OK(WriteFileAtomically(
      dir.File("t.json"),
      "{\"duration_s\": 4, \"inputs\": [{\"t\": 0, \"heading_deg\": 0}]}"));
  const CommandResult whole = Python("steer " + dir.File("t.json"));
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  EXPECT_THAT(whole.output, ::testing::HasSubstr("ended: client"));
  EXPECT_THAT(whole.output, ::testing::ContainsRegex("frames \\(4\\.[0-9] s"));
  ASSERT_OK(WriteFileAtomically(
      dir.File("long.json"),
      "{\"duration_s\": 8, \"inputs\": [{\"t\": 0, \"heading_deg\": 0}]}"));
  const CommandResult cut = Python("steer " + dir.File("long.json"));
  EXPECT_EQ(cut.exit_code, 4) << cut.output;
  EXPECT_THAT(cut.output,
              ::testing::HasSubstr("the session ended before the timeline's "
                                   "8.0 s: session_limit after 5.0 s"));
}

// The container image's HEALTHCHECK command: exit 0 SERVING, 2 when nothing
// answers, 3 for bad usage.
TEST_F(ScriptedClientTest, HealthProbeExitCodesSayWhatItFound) {
  StartServer();
  const std::string probe = MG_HEALTH_PROBE;
  const CommandResult serving =
      RunCommand(absl::StrCat(probe, " ", server_->address()));
  EXPECT_EQ(serving.exit_code, 0) << serving.output;
  const CommandResult service = RunCommand(absl::StrCat(
      probe, " ", server_->address(),
      " --service motiongraph.v1.MotionGraphService --timeout-s 2"));
  EXPECT_EQ(service.exit_code, 0) << service.output;
  const CommandResult nobody =
      RunCommand(absl::StrCat(probe, " 127.0.0.1:9 --timeout-s 1"));
  EXPECT_EQ(nobody.exit_code, 2) << nobody.output;
  const CommandResult usage =
      RunCommand(absl::StrCat(probe, " --timeout-s zero"));
  EXPECT_EQ(usage.exit_code, 3) << usage.output;
}

// `npm install @bufbuild/buf` into the build tree (offline from npm's cache
// here); fails, never skips, when npm is missing.
TEST_F(ScriptedClientTest, BufCurlReadmeLinesWork) {
  const std::string prefix = std::string(MG_TEST_BUILD_DIR) + "/npm";
  const std::string buf = prefix + "/node_modules/.bin/buf";
  if (!std::filesystem::exists(buf)) {
    ASSERT_EQ(RunCommand("command -v npm").exit_code, 0)
        << "npm is not installed: it is needed to install buf for this test "
           "(apt-get install npm)";
    const CommandResult install = RunCommand(
        absl::StrCat("npm install --prefix ", prefix,
                     " --no-audit --no-fund --loglevel=error @bufbuild/buf"));
    ASSERT_EQ(install.exit_code, 0) << install.output;
  }
  StartDefaultServer();
  const std::string url = "http://" + server_->address();
  const CommandResult list = RunCommand(
      absl::StrCat(buf, " curl --protocol grpc --http2-prior-knowledge ", url,
                   "/motiongraph.v1.MotionGraphService/ListGraphs -d '{}'"));
  ASSERT_EQ(list.exit_code, 0) << list.output;
  EXPECT_THAT(list.output, ::testing::HasSubstr("\"name\": \"walk-run\""));
  const CommandResult services = RunCommand(absl::StrCat(
      buf, " curl --protocol grpc --http2-prior-knowledge --list-services ",
      url));
  ASSERT_EQ(services.exit_code, 0) << services.output;
  EXPECT_THAT(services.output,
              ::testing::HasSubstr("motiongraph.v1.MotionGraphService"));
  const CommandResult health = RunCommand(absl::StrCat(
      buf, " curl --schema /usr/share/grpc-proto/grpc/health/v1/health.proto",
      " --protocol grpc --http2-prior-knowledge ", url,
      "/grpc.health.v1.Health/Check -d '{}'"));
  ASSERT_EQ(health.exit_code, 0) << health.output;
  EXPECT_THAT(health.output, ::testing::HasSubstr("\"status\": \"SERVING\""));
  const CommandResult walk = RunCommand(absl::StrCat(
      buf, " curl --protocol grpc --http2-prior-knowledge ", url,
      "/motiongraph.v1.MotionGraphService/RandomWalk",
      " -d '{\"graph\": \"walk-run\", \"seconds\": 1, \"seed\": 3}'"));
  ASSERT_EQ(walk.exit_code, 0) << walk.output;
  EXPECT_THAT(walk.output, ::testing::HasSubstr("\"frames\": 30"));
}

}  // namespace
}  // namespace motiongraph::testing
