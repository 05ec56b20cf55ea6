// search_bench: path-following cost and quality on real graphs (subject 16 at
// 30 Hz, our default build).
//
// BM_Follow: CPU time per second of generated motion for the 1.41 m circle,
// the 14.1 m line and a 3 m figure-eight, on the 24 walking clips and on all 58
// clips restricted to walking (labels), at the seed's base search parameters
// (horizon 2 s, keep 50%), with Kovar's objective and with a 0.5 s
// cost-to-go (cost_to_go_ds = 5), and on both graphs with mirrored clips
// (graph 2, 3). BM_VersusExhaustive: branch and bound against
// exhaustive search over the same horizon, in one run. Exhaustive search is
// exponential in the horizon, so the comparison uses short horizons (0.3–0.5 s)
// where it finishes; the ratio grows quickly with the horizon. BM_Suite: the
// hard-path suite (common/synthesis/path_suite) with the default search on
// each graph — CPU per second of motion over the suite, the walkable paths'
// mean and worst RMS (against the path followed), the largest deviation, the
// largest first chunk and how many paths fired a guard or did not halt; beam:0
// without the beam search's incumbent (SearchOptions::beam_prime; the same
// walks, to measure what it saves).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>

#include "common/graph/graph_build.h"
#include "common/graph/graph_sources.h"
#include "common/io/mocap_loader.h"
#include "common/synthesis/path_io.h"
#include "common/synthesis/path_search.h"
#include "common/synthesis/path_suite.h"

namespace motiongraph {
namespace {

struct Loaded {
  MotionGraph graph;
  EdgeTracks tracks;
};

// 0: 24 walking clips, 1: all 58 clips (labelled); 2, 3: the same with every
// clip also mirrored.
const Loaded& Graph(int which) {
  static std::map<int, std::unique_ptr<Loaded>> cache;
  auto& slot = cache[which];
  if (!slot) {
    GraphSourceOptions o;
    o.data_dir = MocapDataDirectory() + "/16";
    o.fps = 30;
    if (which % 2 == 0)
      o.clip_glob = "16_1[1-9],16_2[0-9],16_3[0-2],16_47,16_58";
    if (which % 2 == 1)
      o.labels_file = std::string(MOTIONGRAPH_SOURCE_DIR) +
                      "/deploy/graphs/subject16.labels";
    o.mirror = which >= 2;
    auto src = LoadGraphSources(o);
    if (!src.ok()) {
      std::fprintf(stderr, "search_bench: %s\n",
                   src.status().ToString().c_str());
      std::exit(1);
    }
    auto built =
        BuildMotionGraph(*src->db, src->clip_labels, GraphBuildOptions{});
    if (!built.ok()) {
      std::fprintf(stderr, "search_bench: %s\n",
                   built.status().ToString().c_str());
      std::exit(1);
    }
    slot = std::make_unique<Loaded>(Loaded{std::move(built->graph), {}});
    slot->tracks = EdgeTracks::Build(slot->graph);
  }
  return *slot;
}

std::vector<glm::dvec2> PathFor(int which) {
  switch (which) {
    case 0:
      return CirclePath(1.41);
    case 1:
      return LinePath(14.1);
    default:
      return FigureEightPath(3.0);
  }
}

void BM_Follow(benchmark::State& state) {
  const Loaded& g = Graph(static_cast<int>(state.range(0)));
  const Path path =
      *Path::FromPolyline(PathFor(static_cast<int>(state.range(1))), 0.01);
  // The seed's base search: a 2 s horizon on every step.
  SearchOptions o;
  o.horizon_s = 2.0;
  o.first_horizon_s = 2.0;
  if (state.range(0) % 2 == 1) o.labels = {"walk"};
  o.cost_to_go_s = state.range(2) / 10.0;
  double cpu = 0, motion = 0, rms = 0;
  for (auto _ : state) {
    auto r = SearchPath(g.graph, g.tracks, path, o);
    if (!r.ok()) {
      state.SkipWithError(std::string(r.status().message()).c_str());
      return;
    }
    cpu += r->cpu_s;
    motion += r->num_frames / g.graph.frame_rate_hz();
    rms = std::sqrt(r->total_error_m2 / r->num_frames);
  }
  state.counters["cpu_ms_per_motion_s"] = 1000 * cpu / motion;
  state.counters["rms_m"] = rms;
}
BENCHMARK(BM_Follow)
    ->ArgsProduct({{0, 1, 2, 3}, {0, 1, 2}, {0, 5}})
    ->ArgNames({"graph", "path", "cost_to_go_ds"})
    ->Unit(benchmark::kMillisecond);

void BM_Suite(benchmark::State& state) {
  const Loaded& g = Graph(static_cast<int>(state.range(0)));
  const std::vector<SuitePath> suite = HardPathSuite();
  double cpu = 0, motion = 0, walkable_sum = 0, walkable_worst = 0, max_dev = 0,
         first = 0;
  int walkable = 0, guards = 0, not_halted = 0;
  for (auto _ : state) {
    for (const SuitePath& sp : suite) {
      const Path path = *Path::FromPolyline(sp.points, 0.01);
      SearchOptions o;
      o.beam_prime = state.range(1) != 0;
      auto r = SearchPath(g.graph, g.tracks, path, o);
      if (!r.ok()) {
        state.SkipWithError(std::string(r.status().message()).c_str());
        return;
      }
      cpu += r->cpu_s;
      motion += r->num_frames / g.graph.frame_rate_hz();
      first = std::max(first, r->first_chunk_cpu_s);
      guards += r->time_guard || r->expansion_guard ? 1 : 0;
      not_halted += r->halted ? 0 : 1;
      const std::vector<double> dev =
          WalkDeviations(g.graph, g.tracks, r->followed_path, r->walk);
      double sum = 0;
      for (double d : dev) {
        sum += d;
        max_dev = std::max(max_dev, std::sqrt(d));
      }
      const double rms = std::sqrt(sum / std::max<std::size_t>(1, dev.size()));
      if (sp.walkable()) {
        ++walkable;
        walkable_sum += rms;
        walkable_worst = std::max(walkable_worst, rms);
      }
    }
  }
  state.counters["cpu_ms_per_motion_s"] = 1000 * cpu / motion;
  state.counters["walkable_mean_rms_cm"] = 100 * walkable_sum / walkable;
  state.counters["walkable_worst_rms_cm"] = 100 * walkable_worst;
  state.counters["max_deviation_m"] = max_dev;
  state.counters["first_chunk_max_ms"] = 1000 * first;
  state.counters["guards"] = guards;
  state.counters["not_halted"] = not_halted;
}
BENCHMARK(BM_Suite)
    ->ArgsProduct({{0, 1, 2, 3}, {1, 0}})
    ->ArgNames({"graph", "beam"})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

void BM_VersusExhaustive(benchmark::State& state) {
  const Loaded& g = Graph(0);
  const Path path = *Path::FromPolyline(CirclePath(1.41), 0.01);
  SearchOptions o;
  o.horizon_s = state.range(0) / 10.0;
  o.max_motion_s = 4;
  o.max_expansions_per_horizon = 1'000'000'000;
  o.max_cpu_s_per_horizon = 600;
  double bb = 0, ex = 0;
  long long bb_exp = 0, ex_exp = 0;
  bool same = true;
  for (auto _ : state) {
    auto a = SearchPath(g.graph, g.tracks, path, o);
    SearchOptions e = o;
    e.exhaustive = true;
    auto b = SearchPath(g.graph, g.tracks, path, e);
    if (!a.ok() || !b.ok()) {
      state.SkipWithError("search failed");
      return;
    }
    bb += a->cpu_s;
    ex += b->cpu_s;
    bb_exp += a->expansions;
    ex_exp += b->expansions;
    same = same && a->total_error_m2 == b->total_error_m2;
  }
  state.counters["exhaustive_over_bb_time"] = ex / bb;
  state.counters["exhaustive_over_bb_expansions"] = double(ex_exp) / bb_exp;
  state.counters["same_optimum"] = same ? 1 : 0;
}
BENCHMARK(BM_VersusExhaustive)
    ->Arg(3)
    ->Arg(4)
    ->Arg(5)
    ->ArgName("horizon_ds")
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace
}  // namespace motiongraph

BENCHMARK_MAIN();
