// Filling a GraphRegistry at server start: every NAME.mgraph of a graphs
// directory, then each build spec whose name is still missing, built from
// mocap and cached.
//
// A build spec "NAME=SUBDIR:GLOB@FPS" takes the clips matching GLOB (the
// mocap loader's glob: '*', '?', '[...]', ',' alternatives) from
// DATA/SUBDIR, resamples them to FPS Hz and builds with the default
// GraphBuildOptions. The built graph is written to CACHE/NAME-HASH.mgraph,
// where HASH is the FNV-1a 64 of the build description (DescribeBuild), the
// source files' sizes and checksums and the graph file version: the next
// start finds it, and a changed clip, option or format rebuilds (stale
// NAME-*.mgraph entries are then removed). Temporaries of a cache write that
// was killed mid-way (NAME-HASH.mgraph.tmp.PID.N, see WriteFileAtomically)
// are removed at start when process PID is gone.
#ifndef MOTIONGRAPH_SERVER_GRAPH_LOADER_H_
#define MOTIONGRAPH_SERVER_GRAPH_LOADER_H_

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "common/graph/graph_build.h"
#include "server/graph_registry.h"

namespace motiongraph::server {

struct GraphBuildSpec {
  std::string name;       // Graph name (IsValidGraphName).
  std::string subdir;     // Relative to the data directory; "" = itself.
  std::string clip_glob;  // "" = every clip.
  double fps = 30;        // Resampling rate, Hz.
  // Built only when its mocap directory (data directory / subdir) exists;
  // otherwise skipped with a log line, not recorded as a failed graph
  // (--build=default-if-data: an image's default, whose own graphs may need
  // no CMU data).
  bool only_with_data = false;
};

// "NAME=SUBDIR:GLOB@FPS"; "SUBDIR:" and "@FPS" are optional (defaults: the
// data directory itself, 30 Hz). InvalidArgument naming the part that is
// wrong.
absl::StatusOr<GraphBuildSpec> ParseGraphBuildSpec(absl::string_view text);
std::string FormatGraphBuildSpec(const GraphBuildSpec& spec);

// The out-of-the-box graph: "walk-run", subject 16's walks and runs at 30 Hz
// (deploy/graphs/subject16.labels; no stops or jumps, where a path search
// would stand still)
// ("walk-run=16:16_1[1-9],16_2[0-9],16_3[0-2],16_3[5-9],16_4[0-9],16_5[0-6],16_58@30").
GraphBuildSpec DefaultGraphBuildSpec();

// $XDG_CACHE_HOME/motiongraph, else $HOME/.cache/motiongraph, else
// ./.motiongraph-cache.
std::string DefaultCacheDirectory();

struct GraphLoadOptions {
  std::string graphs_dir;  // "" = none.
  std::string data_dir;    // Mocap root for builds.
  std::vector<GraphBuildSpec> builds;
  std::string cache_dir;  // Where built graphs are kept.
  int build_threads = 0;  // GraphBuildOptions::threads (0 = all cores).
  // Clip labels for the graphs built: a "<clip glob> <label>" file, "" for
  // the built-in subject 16 labels (default_labels.h), "none" for none.
  // Labelled graphs are pruned per label and searches can keep to a label.
  std::string labels_file;
  // One progress/result line at a time (no trailing newline).
  std::function<void(const std::string&)> log;
  // Build options for every build spec (the CLI's build flags of the same
  // names): the accept rule (auto, as `motiongraph build`: on the default
  // walk-run graph the hard-path suite's mean RMS is 2.8 cm against 6.1 cm
  // with a fixed rms:0.08, worst 8 cm against 28), metres per BVH unit (0 =
  // guessed from each figure), the AMC frame rate (Hz).
  std::string threshold = "auto";
  double bvh_metres_per_unit = 0;
  double amc_frame_rate_hz = 120;
  // Bridges between kinds (GraphBuildOptions::bridges_per_kind_pair,
  // bridge_max_rms_m; the CLI's --bridges and --bridge-max-rms).
  int bridges_per_kind_pair = GraphBuildOptions{}.bridges_per_kind_pair;
  double bridge_max_rms_m = GraphBuildOptions{}.bridge_max_rms_m;
  // Leave out mocap files that cannot be read, each logged as a warning
  // (GraphSourceOptions::skip_unreadable), instead of failing the graph.
  bool skip_unreadable = false;
  // Also build from every clip mirrored left-right when the skeleton's sides
  // pair up (a warning otherwise), as `motiongraph build` does by default.
  bool mirror = true;
  // Fail the whole load when any graph fails (otherwise a failed graph is
  // recorded in the registry and logged, and the others are served).
  bool require_all_graphs = false;
  // Checked between graphs and during builds: true stops loading
  // (Cancelled).
  const std::atomic<bool>* stop = nullptr;
};

// Loads/builds everything into `registry`. A graph file that cannot be read
// (bad name, corrupt, an older version) or a build that fails (missing
// clips, no graph) is that graph's failure: logged, recorded with
// GraphRegistry::AddFailure, and the other graphs are still loaded. Errors:
// NotFound (graphs_dir missing), FailedPrecondition (nothing loaded; or a
// failure with require_all_graphs; the message names every failure),
// Cancelled (stop). A corrupt or mismatching cache entry is rebuilt, not an
// error; a cache that cannot be written is logged and the graph still served.
absl::Status LoadGraphs(const GraphLoadOptions& options,
                        GraphRegistry& registry);

}  // namespace motiongraph::server

#endif  // MOTIONGRAPH_SERVER_GRAPH_LOADER_H_
