// server_load_bench: the real motiongraph-server process over loopback, with
// the out-of-the-box walk-run graph (built into the test graph cache on the
// first run).
//
//  1. Time to first frame (TTFF: call start -> first FrameChunk received) and
//     total time for a 1.41 m circle and a 14.1 m line, one stream at a time;
//     the same searches run in process (SearchPath on the same graph file) as
//     the reference, so the table shows what the server adds.
//  2. N concurrent streams (default 32; circles and lines alternating), R
//     rounds: frames served per second and TTFF p50/p99.
//  3. Cancel: TryCancel after the second chunk of a long search, then poll
//     GetServerStats until no stream is active (an upper bound of the time
//     until the search stopped), and the server's own close -> stop time.
//  4. Server RSS (GetServerStats) idle after loading, and after the load.
//
// Not a ctest: absolute times on a shared 2-core machine are noisy. Usage:
//   server_load_bench [--streams N] [--rounds R] [--repeats K]
//                     [--worker-threads W]
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <latch>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/match.h"
#include "common/base/order_statistics.h"
#include "common/graph/graph_file.h"
#include "common/synthesis/path_io.h"
#include "common/synthesis/path_search.h"
#include "tests/server/server_process.h"
#include "tests/server/test_client.h"
#include "tests/util/test_util.h"

namespace motiongraph::testing {
namespace {

using Clock = std::chrono::steady_clock;

struct Timing {
  std::vector<double> ttff_s, total_s;
  int frames = 0;
};

void Record(const StreamResult& r, Timing& t) {
  if (!r.status.ok() || r.chunk_arrival_s.empty()) {
    std::fprintf(stderr, "stream failed: %s\n",
                 r.status.error_message().c_str());
    std::exit(1);
  }
  t.ttff_s.push_back(r.chunk_arrival_s.front());
  t.total_s.push_back(r.summary_arrival_s);
  t.frames = r.frames;
}

// The same search in this process: first chunk and total wall time.
Timing InProcess(const MotionGraph& g, const EdgeTracks& tracks,
                 const std::vector<glm::dvec2>& points, int repeats) {
  Timing t;
  auto path = Path::FromPolyline(points, 0.01);
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = Clock::now();
    double first = -1;
    auto r =
        SearchPath(g, tracks, *path, SearchOptions{}, [&](const SearchChunk&) {
          if (first < 0) first = SecondsSince(t0);
          return true;
        });
    t.ttff_s.push_back(first);
    t.total_s.push_back(SecondsSince(t0));
    t.frames = r->num_frames;
  }
  return t;
}

std::string FindCacheFile(const std::string& dir, const std::string& name) {
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (absl::StartsWith(e.path().filename().string(), name + "-")) {
      return e.path().string();
    }
  }
  return "";
}

int Main(int argc, char** argv) {
  int streams = 32, rounds = 3, repeats = 10;
  std::string workers;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--streams")) streams = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--rounds")) rounds = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--repeats")) repeats = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--worker-threads")) workers = argv[i + 1];
  }
  const std::string cache = std::string(MG_TEST_BUILD_DIR) + "/graph-cache";
  std::vector<std::string> args = {
      "--data", DataDir(),       "--cache-dir",
      cache,    "--max-streams", std::to_string(std::max(64, streams))};
  if (!workers.empty()) args.insert(args.end(), {"--worker-threads", workers});
  auto server = ServerProcess::Start(args);
  if (!server.ok()) {
    std::fprintf(stderr, "%s\n",
                 std::string(server.status().message()).c_str());
    return 1;
  }
  auto stub = MakeStub(MakeChannel((*server)->address()));
  const auto idle = Stats(*stub);
  std::printf("server %s: %d search workers; RSS idle after loading %.1f MiB\n",
              idle.server_id().c_str(), idle.worker_threads(),
              idle.resident_memory_bytes() / 1048576.0);

  auto graph = ReadGraphFile(FindCacheFile(cache, "walk-run"));
  if (!graph.ok()) return 1;
  const EdgeTracks tracks = EdgeTracks::Build(*graph);
  struct Case {
    const char* name;
    std::vector<glm::dvec2> points;
  };
  const Case cases[] = {{"circle r=1.41 m", CirclePath(1.41)},
                        {"line 14.1 m", LinePath(14.1)}};
  std::printf("\n%-16s %7s | %-27s | %-27s | %s\n", "path", "frames",
              "gRPC TTFF p50/p90 (ms)", "gRPC total p50/p90 (ms)",
              "in-process first chunk / total p50 (ms)");
  for (const Case& c : cases) {
    v1::SynthesizeRequest request = PathRequest({}, "walk-run");
    for (const glm::dvec2& p : c.points) {
      auto* fp = request.add_path();
      fp->set_x_m(p.x);
      fp->set_z_m(p.y);
    }
    Timing grpc_t;
    (void)Synthesize(*stub, request);  // Warm-up.
    for (int i = 0; i < repeats; ++i)
      Record(Synthesize(*stub, request), grpc_t);
    const Timing local = InProcess(*graph, tracks, c.points, repeats);
    std::printf(
        "%-16s %7d | %12.1f / %-12.1f | %12.1f / %-12.1f | %8.1f / %.1f\n",
        c.name, grpc_t.frames, 1e3 * Percentile(grpc_t.ttff_s, 50),
        1e3 * Percentile(grpc_t.ttff_s, 90),
        1e3 * Percentile(grpc_t.total_s, 50),
        1e3 * Percentile(grpc_t.total_s, 90),
        1e3 * Percentile(local.ttff_s, 50),
        1e3 * Percentile(local.total_s, 50));
  }

  // Concurrent streams.
  std::vector<double> ttff;
  long long frames = 0;
  double wall = 0;
  for (int round = 0; round < rounds; ++round) {
    std::vector<StreamResult> results(streams);
    std::latch go(streams + 1);
    std::vector<std::thread> threads;
    for (int i = 0; i < streams; ++i) {
      threads.emplace_back([&, i] {
        auto s = MakeStub(MakeChannel((*server)->address()));
        const v1::SynthesizeRequest request =
            i % 2 ? LineRequest(14.1, "walk-run")
                  : CircleRequest(1.41, "walk-run");
        go.arrive_and_wait();
        results[i] = Synthesize(*s, request);
      });
    }
    go.arrive_and_wait();
    const auto t0 = Clock::now();
    for (std::thread& t : threads) t.join();
    wall += SecondsSince(t0);
    for (const StreamResult& r : results) {
      Timing t;
      Record(r, t);
      ttff.push_back(t.ttff_s[0]);
      frames += r.frames;
    }
  }
  std::printf(
      "\n%d concurrent streams x %d rounds: %.0f frames/s served "
      "(%lld frames in %.2f s); TTFF p50 %.1f ms, p99 %.1f ms, max %.1f ms\n",
      streams, rounds, frames / wall, frames, wall, 1e3 * Percentile(ttff, 50),
      1e3 * Percentile(ttff, 99), 1e3 * Percentile(ttff, 100));

  // Cancel latency.
  std::vector<double> observed;
  for (int i = 0; i < 20; ++i) {
    const v1::SynthesizeRequest slow = SlowSearchRequest("walk-run");
    Clock::time_point at;
    (void)Synthesize(*stub, slow, std::chrono::seconds(60),
                     [&](grpc::ClientContext&, const StreamResult& r) {
                       if (r.chunks.size() < 2) return true;
                       at = Clock::now();
                       return false;
                     });
    const double waited =
        WaitForNoActiveStreams(*stub, std::chrono::seconds(5));
    if (waited < 0)
      std::printf("cancel %d: search still running after 5 s\n", i);
    observed.push_back(SecondsSince(at));
  }
  std::vector<double> stop_ms;
  const std::string log = (*server)->Log();
  const std::regex re("code=CANCELLED [^\n]* stop_ms=([0-9.]+)");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), re);
       it != std::sregex_iterator(); ++it) {
    stop_ms.push_back(std::stod((*it)[1]));
  }
  std::printf(
      "\ncancel x%zu: TryCancel -> no active stream seen (upper bound) p50 "
      "%.2f ms, max %.2f ms; server close -> search stopped p50 %.3f ms, "
      "max %.3f ms\n",
      observed.size(), 1e3 * Percentile(observed, 50),
      1e3 * Percentile(observed, 100), Percentile(stop_ms, 50),
      Percentile(stop_ms, 100));
  const auto after = Stats(*stub);
  std::printf("\nRSS: idle %.1f MiB, after the load %.1f MiB\n",
              idle.resident_memory_bytes() / 1048576.0,
              after.resident_memory_bytes() / 1048576.0);
  return 0;
}

}  // namespace
}  // namespace motiongraph::testing

int main(int argc, char** argv) {
  return motiongraph::testing::Main(argc, argv);
}
