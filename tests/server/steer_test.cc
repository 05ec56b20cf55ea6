// Integration: Steer against the real motiongraph-server over loopback, on the
// server's default graph walk-run. Scripted timelines (turn left 90°, reverse,
// stop and start, walk -> run) answer within bounds in motion time (measured
// from the motion time the server received each input, so load cannot make
// them flaky); cancel, deadline and a killed client free the steering worker;
// the session, idle and input-rate limits and bad messages end a session with
// the documented codes naming the flag or field; drain ends it with its
// summary.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cmath>
#include <fstream>
#include <thread>

#include "absl/strings/str_cat.h"
#include "tests/server/server_fixture.h"
#include "tests/server/steer_client.h"

extern char** environ;

namespace motiongraph::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr char kGraph[] = "walk-run";

// The test graph and the server's default graph (built once into the test
// cache, then loaded from it).
std::vector<std::string> SteerArgs(std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {
      "--build",
      "walk-run=16:16_1[1-9],16_2[0-9],16_3[0-2],16_3[5-9],"
      "16_4[0-9],16_5[0-6],16_58@30"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

double MeanOver(const std::vector<double>& v, double fps, double a_s,
                double b_s) {
  const int a = static_cast<int>(a_s * fps);
  const int b = std::min<int>(v.size(), static_cast<int>(b_s * fps));
  double sum = 0;
  for (int f = a; f < b; ++f) sum += v[f];
  return b > a ? sum / (b - a) : 0;
}

void ExpectWellFormed(const SteerResult& r) {
  EXPECT_TRUE(r.errors.empty()) << r.errors.front();
  ASSERT_TRUE(r.header.has_value());
  EXPECT_EQ(r.header->graph(), kGraph);
  ASSERT_TRUE(r.summary.has_value());
  EXPECT_EQ(r.summary->frames(), r.frames);
}

class SteerTest : public ServerTest {};

// Three sessions at once, each a scripted timeline.
TEST_F(SteerTest, ScriptedTimelinesAnswerInMotionTime) {
  StartServer(SteerArgs());
  // Turn left 90°, then reverse.
  SteerScript turns;
  turns.start = SteerStartFor(kGraph);
  *turns.start.mutable_input() = SteerInputAt(0, 1.3, 1);
  turns.inputs = {{2.5, SteerInputAt(kPi / 2, 1.3, 2)},
                  {5.0, SteerInputAt(-kPi / 2, 1.3, 3)}};
  turns.end_s = 7.5;
  // Walk, stop, walk again.
  SteerScript stop = turns;
  stop.inputs = {{2.5, SteerInputAt(0, 0.0, 2)},
                 {5.0, SteerInputAt(0, 1.3, 3)}};
  stop.end_s = 7.0;
  // Walk, then run.
  SteerScript run = turns;
  *run.start.mutable_input() = SteerInputAt(0, 1.3, 1, "walk");
  run.inputs = {{2.5, SteerInputAt(0, 3.5, 2, "run")}};
  run.end_s = 5.5;
  SteerResult rt, rs, rr;
  std::thread a([&] { rt = RunSteer(*stub_, turns); });
  std::thread b([&] { rs = RunSteer(*stub_, stop); });
  rr = RunSteer(*stub_, run);
  a.join();
  b.join();
  for (const SteerResult* r : {&rt, &rs, &rr}) {
    ASSERT_TRUE(r->status.ok()) << r->status.error_message();
    ExpectWellFormed(*r);
    EXPECT_EQ(r->summary->steer().end_reason(),
              v1::SteerSummary::END_REASON_CLIENT);
    EXPECT_EQ(r->summary->outcome(), v1::OUTCOME_COMPLETED);
  }
  const double fps = rt.frame_rate_hz;
  // Turn left and reverse: 10° within 0.45 s of motion (the README's
  // numbers are ~0.3 s; the lead of 0.1 s is part of it).
  const std::vector<double> lat = TurnLatencies(rt, turns, 10 * kPi / 180);
  ASSERT_EQ(lat.size(), 2u);
  for (double l : lat) {
    EXPECT_GE(l, 0) << "did not turn";
    EXPECT_LE(l, 0.45);
  }
  std::printf(
      "[steer] turn left 10 deg after %.3f s, reverse %.3f s (motion)\n",
      lat[0], lat[1]);
  EXPECT_EQ(rt.summary->steer().turns(), 2);
  // No stall through the reversal.
  const std::vector<double> speed_t = SteerRootSpeeds(rt);
  for (int f = static_cast<int>(5.0 * fps); f < static_cast<int>(7.2 * fps);
       ++f) {
    ASSERT_GT(speed_t[f], 0.3) << "stalled at " << f / fps << " s";
  }
  // Stop and start: the walk-run graph has no standing motion, so the stop
  // slows to its slowest walk; then it walks on.
  const std::vector<double> speed_s = SteerRootSpeeds(rs);
  const double walking = MeanOver(speed_s, fps, 1.0, 2.5);
  const double slowed = MeanOver(speed_s, fps, 3.5, 5.0);
  const double again = MeanOver(speed_s, fps, 6.0, 7.0);
  std::printf("[steer] walk %.2f, stop %.2f, walk again %.2f m/s\n", walking,
              slowed, again);
  EXPECT_LT(slowed, walking - 0.15);
  EXPECT_GT(again, slowed + 0.15);
  // Walk -> run: running speed within 1.5 s of motion.
  const std::vector<double> speed_r = SteerRootSpeeds(rr);
  EXPECT_LT(MeanOver(speed_r, fps, 1.0, 2.5), 2.0);
  EXPECT_GT(MeanOver(speed_r, fps, 4.0, 5.5), 2.2);
  // Foot contacts come with the frames, as for the other streams: the
  // header names the ankles and toes, and most walking frames plant one.
  ASSERT_EQ(rt.header->contact_joints_size(), 4);
  int planted = 0;
  for (std::uint32_t mask : rt.contacts) planted += mask != 0;
  EXPECT_GT(planted, static_cast<int>(rt.contacts.size()) / 2);
  EXPECT_EQ(rt.contacts.size(), static_cast<std::size_t>(rt.frames));
  // Frames are paced to real time: about duration × rate of them, never more
  // than the lead ahead.
  EXPECT_NEAR(rt.frames, 7.5 * fps, 0.5 * fps);
  for (const SteerResult::Chunk& c : rt.chunks) {
    ASSERT_LE(c.steer.lead_s(), 0.1 + 1.0 / fps + 1e-6);
  }
}

// A client that starts a session and stops reading: once the transport and
// the stream's buffer are full, the server ends the session after
// --stream-stall-timeout-s with that reason and frees the steering worker.
// End to end only: a write blocked past the timeout and the session's own
// push into a full buffer give the same status, and either may come first.
TEST_F(SteerTest, ClientThatStopsReadingIsCancelledAndFreesItsWorker) {
  StartServer(SteerArgs({"--stream-stall-timeout-s", "1"}));
  auto stub = MakeSmallWindowStub(server_->address());
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() +
                       std::chrono::seconds(60));
  auto stream = stub->Steer(&context);
  v1::SteerRequest start;
  *start.mutable_start() = SteerStartFor(kGraph);
  start.mutable_start()->set_include_global_positions(true);
  *start.mutable_start()->mutable_input() = SteerInputAt(0, 1.3, 1);
  ASSERT_TRUE(stream->Write(start));
  v1::SynthesizeResponse message;
  ASSERT_TRUE(stream->Read(&message) && message.has_header());
  // No more reads: frames come at real time (about 30 KB/s with positions),
  // so the window and the buffer fill in seconds, then the timeout runs.
  const double freed_s =
      WaitForNoActiveStreams(*stub_, std::chrono::seconds(30));
  EXPECT_GE(freed_s, 0) << server_->Log();
  EXPECT_THAT(server_->Log(),
              ::testing::HasSubstr("read nothing for 1 s "
                                   "(--stream-stall-timeout-s); steering was "
                                   "stopped"));
  stream->WritesDone();
  while (stream->Read(&message)) {
  }
  EXPECT_EQ(stream->Finish().error_code(), grpc::StatusCode::CANCELLED);
  std::printf(
      "[steer] stalled reader: session freed %.3f s after the client "
      "stopped reading (timeout 1 s)\n",
      freed_s);
}

// Cancel, a deadline and a killed client each free the one steering worker.
TEST_F(SteerTest, CancelDeadlineAndDisconnectFreeTheWorker) {
  StartServer(SteerArgs({"--max-steer-sessions", "1"}));
  SteerScript s;
  s.start = SteerStartFor(kGraph);
  *s.start.mutable_input() = SteerInputAt(0, 1.3, 1);
  s.on_chunk = [](grpc::ClientContext&, const SteerResult& r) {
    return r.frames < 20;
  };
  const SteerResult cancelled = RunSteer(*stub_, s);
  EXPECT_EQ(cancelled.status.error_code(), grpc::StatusCode::CANCELLED);
  ASSERT_GE(WaitForNoActiveStreams(*stub_, std::chrono::seconds(3)), 0);

  SteerScript d = s;
  d.on_chunk = nullptr;
  d.deadline = std::chrono::milliseconds(800);
  const SteerResult expired = RunSteer(*stub_, d);
  EXPECT_EQ(expired.status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  ASSERT_GE(WaitForNoActiveStreams(*stub_, std::chrono::seconds(3)), 0);

  // A client process killed mid-session (no cancel, no close): the
  // connection's end frees the worker.
  ScratchDir dir("steer-kill");
  {
    std::ofstream(dir.File("t.json"))
        << R"({"duration_s": 60, "inputs": [{"t": 0, "heading_deg": 0}]})";
  }
  std::vector<std::string> argv_s = {
      "/usr/bin/python3",
      std::string(MG_SOURCE_DIR) + "/client/python/motiongraph_client.py",
      "--server",
      server_->address(),
      "steer",
      "--graph",
      kGraph,
      dir.File("t.json")};
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s = {
      std::string("MOTIONGRAPH_PYTHON_STUBS=") + MG_PYTHON_STUBS,
      "PYTHONDONTWRITEBYTECODE=1"};
  for (char** e = environ; *e != nullptr; ++e) env_s.push_back(*e);
  std::vector<char*> envp;
  for (std::string& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = -1;
  ASSERT_EQ(
      posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), envp.data()),
      0);
  // Wait until its session runs, then kill it.
  bool running = false;
  for (int i = 0; i < 200 && !running; ++i) {
    running = Stats(*stub_).active_streams() > 0;
    if (!running) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(running) << "the Python client's session never started";
  const double freed_s =
      WaitForNoActiveStreams(*stub_, std::chrono::seconds(5));
  EXPECT_GE(freed_s, 0) << "the killed client's session still runs";
  std::printf("[steer] killed client: worker free after %.3f s\n", freed_s);

  // And the one worker takes a new session.
  SteerScript again = s;
  again.on_chunk = nullptr;
  again.end_s = 0.5;
  const SteerResult ok = RunSteer(*stub_, again);
  EXPECT_TRUE(ok.status.ok()) << ok.status.error_message();
  const auto stats = Stats(*stub_);
  EXPECT_EQ(CountOf(stats, "Steer", "CANCELLED"), 2);
  EXPECT_EQ(CountOf(stats, "Steer", "DEADLINE_EXCEEDED"), 1);
  EXPECT_EQ(CountOf(stats, "Steer", "OK"), 1);
}

TEST_F(SteerTest, LimitsEndOrRefuseSessions) {
  StartServer(
      SteerArgs({"--max-steer-sessions", "1", "--max-steer-session-s", "1.5",
                 "--steer-idle-timeout-s", "1", "--max-steer-input-hz", "20"}));
  // The session-length limit ends a session that keeps sending inputs, and a
  // second session meanwhile finds no steering worker.
  SteerScript longer;
  longer.start = SteerStartFor(kGraph);
  for (int i = 0; i < 6; ++i) {
    longer.inputs.push_back({0.4 * i, SteerInputAt(0, 1.3, i + 1)});
  }
  SteerResult capped, refused;
  std::thread t([&] { capped = RunSteer(*stub_, longer); });
  while (Stats(*stub_).active_streams() == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  SteerScript second;
  second.start = SteerStartFor(kGraph);
  refused = RunSteer(*stub_, second);
  t.join();
  ASSERT_TRUE(capped.status.ok()) << capped.status.error_message();
  ExpectWellFormed(capped);
  EXPECT_EQ(capped.summary->steer().end_reason(),
            v1::SteerSummary::END_REASON_SESSION_LIMIT);
  EXPECT_EQ(capped.summary->outcome(), v1::OUTCOME_MOTION_CAP);
  EXPECT_EQ(capped.frames, 45);
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(refused.status.error_message(),
              ::testing::HasSubstr("--max-steer-sessions"));

  // A client that sends nothing after start is ended after the idle time
  // (once the sessions above have freed the one steering worker).
  ASSERT_GE(WaitForNoActiveStreams(*stub_, std::chrono::seconds(3)), 0);
  SteerScript idle;
  idle.start = SteerStartFor(kGraph);
  const auto t0 = std::chrono::steady_clock::now();
  const SteerResult idled = RunSteer(*stub_, idle);
  ASSERT_TRUE(idled.status.ok()) << idled.status.error_message();
  EXPECT_EQ(idled.summary->steer().end_reason(),
            v1::SteerSummary::END_REASON_IDLE);
  EXPECT_GE(SecondsSince(t0), 1.0);
  EXPECT_LT(SecondsSince(t0), 4.0);

  // Inputs faster than --max-steer-input-hz (the idle session's worker freed
  // first: a busy one would refuse it for --max-steer-sessions instead).
  ASSERT_GE(WaitForNoActiveStreams(*stub_, std::chrono::seconds(3)), 0);
  SteerScript flood;
  flood.start = SteerStartFor(kGraph);
  for (int i = 0; i < 40; ++i) {
    v1::SteerRequest r;
    *r.mutable_input() = SteerInputAt(0, 1.0, i + 1);
    flood.raw.push_back(r);
  }
  // The idle session's worker counts as free before its stream ends
  // (WorkerPool::ReleaseCurrentTask), so this session is never refused for
  // it ("all 1 steering workers are busy": seen once before that).
  const SteerResult flooded = RunSteer(*stub_, flood);
  EXPECT_EQ(flooded.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(flooded.status.error_message(),
              ::testing::HasSubstr("--max-steer-input-hz"));
  ASSERT_GE(WaitForNoActiveStreams(*stub_, std::chrono::seconds(3)), 0);

  // A client that keeps its side open past the summary is cancelled after
  // 2 s, and the server counts it as cancelled (it counted OK).
  SteerScript open;
  open.start = SteerStartFor(kGraph);
  open.end_s = 0.2;
  open.close_after_summary = false;
  const SteerResult lingered = RunSteer(*stub_, open);
  ASSERT_TRUE(lingered.summary.has_value());
  EXPECT_EQ(lingered.summary->steer().end_reason(),
            v1::SteerSummary::END_REASON_CLIENT);
  EXPECT_EQ(lingered.status.error_code(), grpc::StatusCode::CANCELLED);
  ASSERT_GE(WaitForNoActiveStreams(*stub_, std::chrono::seconds(3)), 0);
  int cancelled = 0;
  const v1::GetServerStatsResponse stats = Stats(*stub_);
  for (const v1::MethodCount& c : stats.counts()) {
    if (c.method() == "Steer" && c.code() == "CANCELLED")
      cancelled += c.count();
  }
  EXPECT_EQ(cancelled, 1);
}

TEST_F(SteerTest, BadMessagesAreInvalidArgumentNamingTheField) {
  StartServer(SteerArgs());
  struct Case {
    std::string name;
    std::function<void(SteerScript&)> edit;
    grpc::StatusCode code;
    std::string fragment;
  };
  auto with_input = [](std::function<void(v1::SteerInput&)> f) {
    return [f](SteerScript& s) {
      v1::SteerRequest r;
      *r.mutable_input() = SteerInputAt(0, 1.0, 2);
      f(*r.mutable_input());
      s.raw.push_back(r);
    };
  };
  const std::vector<Case> cases = {
      {"nan velocity", with_input([](v1::SteerInput& i) {
         i.mutable_velocity_m_s()->set_x(std::nan(""));
       }),
       grpc::StatusCode::INVALID_ARGUMENT, "input #2: velocity_m_s"},
      {"absurd speed", with_input([](v1::SteerInput& i) {
         i.mutable_velocity_m_s()->set_z(120);
       }),
       grpc::StatusCode::INVALID_ARGUMENT, "speed 120 m/s"},
      {"unknown label",
       with_input([](v1::SteerInput& i) { i.set_label("swim"); }),
       grpc::StatusCode::INVALID_ARGUMENT, "label \"swim\""},
      {"huge label, echoed cut", with_input([](v1::SteerInput& i) {
         i.set_label(std::string(100000, 'x'));
       }),
       grpc::StatusCode::INVALID_ARGUMENT, "input #2: label \"xxx"},
      // Decoded by the server: the client's libprotobuf logs an error but
      // sends the bytes.
      {"undecodable input",
       with_input([](v1::SteerInput& i) { i.set_label("\xff"); }),
       grpc::StatusCode::INVALID_ARGUMENT,
       "message #2: the request is not a valid motiongraph.v1.SteerRequest: "
       "String field 'motiongraph.v1.SteerInput.label' contains invalid "
       "UTF-8"},
      {"zero facing", with_input([](v1::SteerInput& i) { i.mutable_facing(); }),
       grpc::StatusCode::INVALID_ARGUMENT, "facing is a zero vector"},
      {"empty message",
       [](SteerScript& s) { s.raw.push_back(v1::SteerRequest()); },
       grpc::StatusCode::INVALID_ARGUMENT, "message #2 is empty"},
      {"second start",
       [](SteerScript& s) {
         v1::SteerRequest r;
         *r.mutable_start() = s.start;
         s.raw.push_back(r);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "start may only be the first"},
      {"bad option",
       [](SteerScript& s) { s.start.mutable_options()->set_lead_s(0.5); },
       grpc::StatusCode::INVALID_ARGUMENT, "options.lead_s 0.5 s"},
      {"bad start input",
       [](SteerScript& s) {
         s.start.mutable_input()->mutable_velocity_m_s()->set_z(INFINITY);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "start.input: velocity_m_s"},
      {"unknown session label",
       [](SteerScript& s) { s.start.mutable_options()->add_labels("swim"); },
       grpc::StatusCode::INVALID_ARGUMENT, "options.labels[0] \"swim\""},
      {"unknown graph", [](SteerScript& s) { s.start.set_graph("nope"); },
       grpc::StatusCode::NOT_FOUND, "nope"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    SteerScript s;
    s.start = SteerStartFor(kGraph);
    c.edit(s);
    const SteerResult r = RunSteer(*stub_, s);
    EXPECT_EQ(r.status.error_code(), c.code) << r.status.error_message();
    EXPECT_THAT(r.status.error_message(), ::testing::HasSubstr(c.fragment));
    EXPECT_LE(r.status.error_message().size(), 1024u) << "bounded";
  }
  // A first message that is not `start`: the client sends an input first.
  {
    auto context = MakeContext(std::chrono::seconds(10));
    auto stream = stub_->Steer(context.get());
    v1::SteerRequest r;
    *r.mutable_input() = SteerInputAt(0, 1.0, 1);
    ASSERT_TRUE(stream->Write(r));
    stream->WritesDone();
    v1::SynthesizeResponse m;
    while (stream->Read(&m)) {
    }
    const grpc::Status s = stream->Finish();
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(s.error_message(), ::testing::HasSubstr("message #1 is input"));
  }
  // A client that closes its side without a message: invalid input, said to
  // it (it once saw CANCELLED while the log said it waited 30 s).
  {
    auto context = MakeContext(std::chrono::seconds(10));
    auto stream = stub_->Steer(context.get());
    stream->WritesDone();
    v1::SynthesizeResponse m;
    while (stream->Read(&m)) {
    }
    const grpc::Status s = stream->Finish();
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT)
        << s.error_message();
    EXPECT_THAT(s.error_message(),
                ::testing::HasSubstr("the stream ended before its first "
                                     "message"));
  }
  ASSERT_GE(WaitForNoActiveStreams(*stub_, std::chrono::seconds(3)), 0);
  EXPECT_EQ(CountOf(Stats(*stub_), "Steer", "INVALID_ARGUMENT"), 13);
}

TEST_F(SteerTest, TokenAndDrain) {
  ScratchDir dir("steer-token");
  { std::ofstream(dir.File("token")) << "steer-token-0123456789abcdef\n"; }
  StartServer(SteerArgs({"--auth-token-file", dir.File("token")}));
  SteerScript s;
  s.start = SteerStartFor(kGraph);
  const SteerResult refused = RunSteer(*stub_, s);
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  // SIGTERM mid-session: the session ends at once with its summary and
  // UNAVAILABLE, and the server exits 0.
  s.token = "steer-token-0123456789abcdef";
  bool signalled = false;
  s.on_chunk = [&](grpc::ClientContext&, const SteerResult& r) {
    if (!signalled && r.frames >= 15) {
      signalled = true;
      server_->Signal(SIGTERM);
    }
    return true;
  };
  const SteerResult drained = RunSteer(*stub_, s);
  EXPECT_EQ(drained.status.error_code(), grpc::StatusCode::UNAVAILABLE)
      << drained.status.error_message();
  ASSERT_TRUE(drained.summary.has_value());
  EXPECT_EQ(drained.summary->steer().end_reason(),
            v1::SteerSummary::END_REASON_DRAINING);
  auto code = server_->WaitExit(std::chrono::seconds(20));
  ASSERT_TRUE(code.ok()) << code.status();
  EXPECT_EQ(*code, 0);
}

}  // namespace
}  // namespace motiongraph::testing
