// Graphs and single runs for `motiongraph sweep` (see sweep_runner.h).
#include "server/cli/sweep_runner.h"

#include <cmath>
#include <cstdio>

#include "absl/strings/str_cat.h"
#include "common/graph/graph_build.h"
#include "common/graph/graph_file.h"
#include "common/synthesis/search_parameters.h"
#include "common/synthesis/synthesis.h"

namespace motiongraph::cli {

absl::StatusOr<const GraphSources*> SweepRunner::Sources(
    const std::string& glob, bool mirror) {
  const std::string key = absl::StrCat(glob, mirror ? "|mirror" : "");
  auto it = sources_.find(key);
  if (it != sources_.end()) return it->second.get();
  GraphSourceOptions o;
  o.data_dir = a_.data + "/16";
  o.clip_glob = glob;
  o.fps = a_.fps;
  o.labels_file = a_.labels_file;
  o.mirror = mirror;
  auto s = LoadGraphSources(o);
  if (!s.ok()) return s.status();
  auto ptr = std::make_unique<GraphSources>(*std::move(s));
  const GraphSources* raw = ptr.get();
  sources_[key] = std::move(ptr);
  return raw;
}

absl::StatusOr<const SweepRunner::Entry*> SweepRunner::Graph(
    const std::string& glob, const GraphBuildOptions& build, bool mirror) {
  auto src = Sources(glob, mirror);
  if (!src.ok()) return src.status();
  const std::string key =
      absl::StrCat(glob, mirror ? "|mirror|" : "|", DescribeBuild({}, build),
                   build.window_s);
  auto it = graphs_.find(key);
  if (it == graphs_.end()) {
    auto built = BuildMotionGraph(*(*src)->db, (*src)->clip_labels, build);
    if (!built.ok()) return built.status();
    it = graphs_.emplace(key, Prepare(std::move(built->graph))).first;
  }
  return it->second.get();
}

absl::StatusOr<const SweepRunner::Entry*> SweepRunner::GraphFromFile(
    const std::string& path) {
  const std::string key = absl::StrCat("file|", path);
  auto it = graphs_.find(key);
  if (it == graphs_.end()) {
    auto graph = ReadGraphFile(path);
    if (!graph.ok()) return graph.status();
    it = graphs_.emplace(key, Prepare(*std::move(graph))).first;
  }
  return it->second.get();
}

std::unique_ptr<SweepRunner::Entry> SweepRunner::Prepare(MotionGraph graph) {
  auto entry = std::make_unique<Entry>(Entry{std::move(graph), {}, {}});
  entry->tracks = EdgeTracks::Build(entry->graph);
  entry->contacts = FootContacts::FromGraph(entry->graph);
  return entry;
}

SuiteRow SweepRunner::RunSuitePath(const std::string& glob, bool mirror,
                                   const std::string& graph_file,
                                   const SuitePath& sp,
                                   const SearchOptions& search) {
  SuiteRow row;
  row.path = sp.name;
  row.family = sp.family;
  row.parameters = sp.parameters;
  row.walkable = sp.walkable();
  auto entry = graph_file.empty() ? Graph(glob, GraphBuildOptions{}, mirror)
                                  : GraphFromFile(graph_file);
  auto path = Path::FromPolyline(sp.points, 0.01);
  if (!entry.ok() || !path.ok()) {
    std::fprintf(
        stderr, "sweep:   failed: %s\n",
        (!entry.ok() ? entry.status() : path.status()).ToString().c_str());
    row.failed = true;
    return row;
  }
  const Entry& e = **entry;
  auto result = SearchPath(e.graph, e.tracks, *path, search);
  if (!result.ok()) {
    std::fprintf(stderr, "sweep:   failed: %s\n",
                 result.status().ToString().c_str());
    row.failed = true;
    return row;
  }
  const Clip motion = WalkToClip(e.graph, result->walk);
  const std::vector<double> followed =
      WalkDeviations(e.graph, e.tracks, result->followed_path, result->walk);
  row.m = ComputeMetrics(e.graph, e.contacts, result->walk, motion, followed,
                         &*path);
  row.m.max_path_miss_m = MaxPathMissM(motion, *path, search.halt_radius_m);
  double drawn = 0;
  const std::vector<double> d =
      WalkDeviations(e.graph, e.tracks, *path, result->walk);
  for (double x : d) drawn += x;
  row.rms_drawn_m = d.empty() ? 0 : std::sqrt(drawn / d.size());
  row.m.cpu_s = result->cpu_s;
  row.m.cpu_s_per_motion_s =
      row.m.duration_s > 0 ? result->cpu_s / row.m.duration_s : 0;
  row.m.first_chunk_cpu_s = result->first_chunk_cpu_s;
  row.m.expansions = result->expansions;
  row.m.halted = result->halted;
  row.m.overshoot = result->overshoot;
  row.m.guard_fired = result->expansion_guard || result->time_guard;
  row.first_chunk_expansions = result->first_chunk_expansions;
  row.reanchors = result->reanchors;
  row.diverged = result->diverged;
  // The outcome `synth` would report (default follow tolerance).
  row.m.follow_tolerance_m = FollowToleranceFor(
      *path, search_parameters::kFollowTolerance.default_value,
      search.min_turn_radius_m);
  row.m.outcome = PathOutcome(*result, row.m, row.m.follow_tolerance_m);
  return row;
}

absl::StatusOr<Row> SweepRunner::Run(const std::string& glob,
                                     const GraphBuildOptions& build,
                                     const std::vector<glm::dvec2>& points,
                                     const SearchOptions& search, bool mirror) {
  auto entry = Graph(glob, build, mirror);
  if (!entry.ok()) return entry.status();
  const Entry& e = **entry;
  auto path = Path::FromPolyline(points, 0.01);
  if (!path.ok()) return path.status();
  auto result = SearchPath(e.graph, e.tracks, *path, search);
  if (!result.ok()) return result.status();
  const Clip motion = WalkToClip(e.graph, result->walk);
  const std::vector<double> dev =
      WalkDeviations(e.graph, e.tracks, *path, result->walk);
  Row row;
  row.m =
      ComputeMetrics(e.graph, e.contacts, result->walk, motion, dev, &*path);
  row.m.cpu_s = result->cpu_s;
  row.m.cpu_s_per_motion_s =
      row.m.duration_s > 0 ? result->cpu_s / row.m.duration_s : 0;
  row.m.halted = result->halted;
  row.m.overshoot = result->overshoot;
  row.m.guard_fired = result->expansion_guard || result->time_guard;
  row.transitions = static_cast<int>(e.graph.transitions().size());
  return row;
}

}  // namespace motiongraph::cli
