// steer_load_bench: N concurrent Steer sessions (default 32) against the real
// motiongraph-server over loopback with its default flags and the walk-run
// graph, each driving a scripted timeline (a 90° turn or a speed change every
// 1.5–2.5 s, left/right and walk/run at random).
//
// Reports, for the server process (/proc/PID/stat user + system time): CPU
// while idle and during the run, and per session (run minus idle, over
// sessions and wall time) as a share of one core. Real time, on the client's
// side: every frame's arrival against its display time on a playback clock
// started at the session's first frame (a stall is a frame arriving after its
// display time: the client's buffer ran dry), and the server's own count of
// frames it queued late. Responses: the 10° turn time in motion time over all
// sessions. The load average is printed before and after.
//
// Not a ctest: absolute numbers on a shared 2-core machine are noisy.
// Usage: steer_load_bench [--sessions N] [--seconds S] [--lead S]
//                         [--planner mm|bnb] [--extra-flag F ...]
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/base/order_statistics.h"
#include "tests/server/server_process.h"
#include "tests/server/steer_client.h"
#include "tests/util/test_util.h"

namespace motiongraph::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;

// utime + stime of a process, seconds.
double ProcessCpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)),
                   std::istreambuf_iterator<char>());
  const std::size_t close = text.rfind(')');
  if (close == std::string::npos) return 0;
  std::istringstream rest(text.substr(close + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

SteerScript Timeline(unsigned seed, double seconds, double lead_s,
                     bool branch_and_bound) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> gap(1.5, 2.5);
  std::bernoulli_distribution coin(0.5);
  SteerScript s;
  s.start = SteerStartFor("walk-run");
  s.start.mutable_options()->set_lead_s(lead_s);
  if (branch_and_bound) {
    s.start.mutable_options()->set_planner(
        v1::SteerOptions::PLANNER_BRANCH_AND_BOUND);
  }
  double dir = 0, speed = 1.3;
  *s.start.mutable_input() = SteerInputAt(dir, speed, 1);
  std::uint64_t seq = 2;
  for (double t = gap(rng); t < seconds - 1.0; t += gap(rng)) {
    if (coin(rng)) {
      dir += (coin(rng) ? 1 : -1) * kPi / 2;
    } else {
      speed = speed < 2 ? 3.5 : 1.3;
    }
    s.inputs.push_back({t, SteerInputAt(dir, speed, seq++)});
  }
  s.end_s = seconds;
  s.deadline =
      std::chrono::milliseconds(static_cast<long long>(1000 * (seconds + 60)));
  return s;
}

int Main(int argc, char** argv) {
  int sessions = 32;
  double seconds = 20, lead_s = 0.1;
  bool bnb = false;
  std::vector<std::string> extra;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--sessions")
      sessions = std::stoi(argv[i + 1]);
    else if (k == "--seconds")
      seconds = std::stod(argv[i + 1]);
    else if (k == "--lead")
      lead_s = std::stod(argv[i + 1]);
    else if (k == "--planner")
      bnb = std::string(argv[i + 1]) == "bnb";
    else if (k == "--extra-flag")
      extra.push_back(argv[i + 1]);
    else {
      std::fprintf(stderr, "unknown flag %s\n", k.c_str());
      return 2;
    }
  }
  std::vector<std::string> args = {
      "--data",
      DataDir(),
      "--cache-dir",
      std::string(MG_TEST_BUILD_DIR) + "/graph-cache",
      "--build",
      "walk-run=16:16_1[1-9],16_2[0-9],16_3[0-2],16_3[5-9],16_4[0-9],16_5[0-6],"
      "16_58@30"};
  args.insert(args.end(), extra.begin(), extra.end());
  auto server = ServerProcess::Start(args);
  if (!server.ok()) {
    std::fprintf(stderr, "%s\n", server.status().ToString().c_str());
    return 1;
  }
  auto channel = MakeChannel((*server)->address());
  auto stub = MakeStub(channel);
  const pid_t pid = (*server)->pid();
  std::printf("load average before: %s\n", LoadAverage().c_str());
  // Warm up (builds the steering database), then the idle baseline.
  {
    SteerScript warm = Timeline(0, 1.0, lead_s, bnb);
    const SteerResult r = RunSteer(*stub, warm);
    if (!r.status.ok()) {
      std::fprintf(stderr, "warm-up failed: %s\n",
                   r.status.error_message().c_str());
      return 1;
    }
  }
  const double idle0 = ProcessCpuSeconds(pid);
  const auto idle_t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const double idle_cpu_per_s =
      (ProcessCpuSeconds(pid) - idle0) / SecondsSince(idle_t0);

  std::vector<SteerScript> scripts;
  for (int i = 0; i < sessions; ++i) {
    scripts.push_back(Timeline(100 + i, seconds, lead_s, bnb));
  }
  std::vector<SteerResult> results(sessions);
  const double cpu0 = ProcessCpuSeconds(pid);
  const double client0 = static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> threads;
  for (int i = 0; i < sessions; ++i) {
    threads.emplace_back([&, i] { results[i] = RunSteer(*stub, scripts[i]); });
  }
  for (std::thread& t : threads) t.join();
  const double wall = SecondsSince(t0);
  const double server_cpu = ProcessCpuSeconds(pid) - cpu0;
  const double client_cpu =
      static_cast<double>(std::clock()) / CLOCKS_PER_SEC - client0;

  int ok = 0, frames = 0, late_client = 0, late_server = 0;
  double max_late = 0;
  std::vector<double> turns, summary_cpu;
  for (int i = 0; i < sessions; ++i) {
    const SteerResult& r = results[i];
    if (!r.status.ok()) {
      std::printf("session %d: %s\n", i, r.status.error_message().c_str());
      continue;
    }
    ++ok;
    frames += r.frames;
    for (int f = 0; f < r.frames; ++f) {
      const double behind = r.arrival_s[f] - f / r.frame_rate_hz;
      if (behind > 0) {
        ++late_client;
        max_late = std::max(max_late, behind);
      }
    }
    if (r.summary) {
      late_server += r.summary->steer().late_frames();
      summary_cpu.push_back(r.summary->steer().cpu_s_per_motion_s());
    }
    for (double l : TurnLatencies(r, scripts[i], 10 * kPi / 180)) {
      if (l >= 0) turns.push_back(l);
    }
  }
  const double per_session =
      (server_cpu - idle_cpu_per_s * wall) / std::max(1, sessions) / wall;
  std::printf(
      "%d sessions x %.0f s (%s, lead %.2f s): %d ok, %d frames in %.1f s "
      "wall\n",
      sessions, seconds, bnb ? "branch and bound" : "motion matching", lead_s,
      ok, frames, wall);
  std::printf(
      "server CPU: idle %.2f%% of a core; during the run %.1f s = %.1f%% of a "
      "core; per session %.2f%% of a core (planning and poses alone: median "
      "%.2f%%)\n",
      100 * idle_cpu_per_s, server_cpu, 100 * server_cpu / wall,
      100 * per_session, 100 * Percentile(summary_cpu, 50));
  std::printf("client (this process) CPU %.1f s = %.1f%% of a core\n",
              client_cpu, 100 * client_cpu / wall);
  std::printf(
      "real time: %d of %d frames arrived after their display time (max %.3f "
      "s late); server queued %d frames late\n",
      late_client, frames, max_late, late_server);
  std::printf(
      "turn 10 deg (motion time): n=%zu p50 %.3f s p95 %.3f s max %.3f s\n",
      turns.size(), Percentile(turns, 50), Percentile(turns, 95),
      Percentile(turns, 100));
  std::printf("load average after: %s\n", LoadAverage().c_str());
  return ok == sessions ? 0 : 1;
}

}  // namespace
}  // namespace motiongraph::testing

int main(int argc, char** argv) {
  return motiongraph::testing::Main(argc, argv);
}
