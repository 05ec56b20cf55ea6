// Motion-graph construction from a clip database: point clouds (FK), the exact
// distance map and its local minima, accepted transitions, blended transition
// frames, the node/edge graph and pruning to the largest strongly connected
// component — as named stages (graph_build_stages.h), each timed in the
// report. Sharded builds over many machines: graph_shards.h.
#ifndef MOTIONGRAPH_COMMON_GRAPH_GRAPH_BUILD_H_
#define MOTIONGRAPH_COMMON_GRAPH_GRAPH_BUILD_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "common/graph/distance_map.h"
#include "common/graph/motion_graph.h"
#include "common/graph/threshold_select.h"
#include "common/motion/clip.h"

namespace motiongraph {

enum class AcceptRule : std::uint8_t {
  // Accept local minima whose RMS point distance sqrt(D / Σw) is at most
  // max_rms_m.
  kMaxRms = 0,
  // The seed's rule: accept the best keep_fraction of all local minima.
  kBestFraction = 1,
  // Chosen from the data (threshold_select.h): the CLI's default.
  kAuto = 2,
};

struct GraphBuildOptions {
  // Transition and comparison window (k = round(window_s · fps)), seconds.
  double window_s = 1.0 / 3.0;
  // The library keeps the fixed rms:0.08 so callers that name no rule (the
  // server, the search tests) build the graphs they did; `motiongraph build`
  // and `import` default to kAuto (--threshold auto).
  AcceptRule accept = AcceptRule::kMaxRms;
  // kMaxRms: metres; kBestFraction: (0, 1].
  double max_rms_m = 0.08;
  double keep_fraction = 0.6;
  // The grid and rule of AcceptRule::kAuto.
  ThresholdSelectOptions auto_threshold;
  // Distance-map resolution (1 = every frame).
  int stride = 1;
  Alignment alignment = Alignment::kOptimal;
  // Per joint; empty means uniform.
  std::vector<double> joint_weights;
  // 0: all hardware threads.
  int threads = 0;
  // Distance-map kernel (kernel_dispatch.h): "" = $MOTIONGRAPH_SIMD, else the
  // best this CPU runs. Changes the speed, never the graph.
  std::string kernel_target;
  // Keep only the largest strongly connected component.
  bool prune = true;
  // Clip segments longer than this are split by extra nodes (with no
  // transitions), so a search never commits to more motion than it has looked
  // at. 0 keeps Kovar's maximal segments.
  double max_segment_s = 0.5;
  // Of accepted minima closer than this (in both window starts, same clip
  // pair), keep only the best: valleys of the map hold runs of near-identical
  // minima a few frames apart. 0: keep all.
  double min_transition_spacing_s = 0.2;
  // Motion kinds (clip labels) whose kept clips no accepted transition joins
  // get up to this many bridges between them (GraphTransition::bridge, both
  // directions each): the closest local minima above the threshold between
  // kept stretches of the two kinds, spaced as above, with an RMS point
  // distance of at most bridge_max_rms_m (metres; looser than the automatic
  // threshold's quality ceiling, ThresholdSelectOptions::max_rms_m, as a
  // rougher switch between kinds beats none). Bridges are left out of pruning
  // and of every locomotion core; a walk uses them only where its path asks
  // for one kind and then the other. 0: none.
  int bridges_per_kind_pair = 32;
  double bridge_max_rms_m = 0.2;
  // (stage, fraction done in [0, 1]) from the calling thread.
  std::function<void(absl::string_view, double)> progress;
  // Checked during the distance map and between stages: once true, the build
  // returns Cancelled (a server shutting down mid-build).
  const std::atomic<bool>* stop = nullptr;
};

// Time of one build stage (graph_build_stages.h): wall seconds, and CPU
// seconds of the whole process (all threads) meanwhile.
struct StageTime {
  std::string name;
  double seconds = 0;
  double cpu_seconds = 0;
};

struct GraphBuildReport {
  int clips = 0;
  int frames = 0;
  double frame_rate_hz = 0;
  int window_frames = 0;
  // Window pairs whose distance was computed (halos included) and map tiles.
  std::int64_t pairs_evaluated = 0;
  int tiles = 0;
  int local_minima = 0;
  int accepted = 0;
  // Two per accepted minimum (both directions), bridges included.
  int transitions = 0;
  // Bridge transitions kept (GraphBuildOptions::bridges_per_kind_pair), and
  // one line per pair of kinds that needed them: how many, their RMS.
  int bridges = 0;
  std::vector<std::string> bridge_pairs;
  int nodes_before = 0, edges_before = 0;
  int nodes_after = 0, edges_after = 0;
  int components = 0;
  // Nodes on no cycle.
  int dead_end_nodes = 0;
  // Nodes on cycles outside the kept component.
  int sink_nodes = 0;
  double frames_kept_fraction = 0;
  // AcceptRule::kAuto: the threshold chosen, why, and every one tried.
  ThresholdChoice threshold;
  // Every clip that keeps no frame after pruning, with why
  // (ExplainDroppedClips).
  std::vector<std::string> dropped_clips;
  // The distance-map kernel that ran ("avx2", ...; kernel_dispatch.h).
  std::string kernel_target;
  // Every stage run, in order, and the whole build.
  std::vector<StageTime> stages;
  double total_s = 0;
  std::vector<std::string> warnings;

  // Seconds of the stage called `name` (0 if it did not run).
  double StageSeconds(absl::string_view name) const;
};

struct BuiltGraph {
  MotionGraph graph;
  GraphBuildReport report;
};

// `clip_labels` gives a label name per clip of `db` (empty: every clip
// unlabelled); `build_info` is stored in the graph. InvalidArgument for bad
// options or a database too short for one window; FailedPrecondition if no
// transition is accepted or nothing survives pruning.
absl::StatusOr<BuiltGraph> BuildMotionGraph(
    const ClipDatabase& db, const std::vector<std::string>& clip_labels,
    const GraphBuildOptions& options, std::string build_info = "");

// Point clouds of a database by forward kinematics (for the distance map and
// tests).
FrameClouds MakeFrameClouds(const ClipDatabase& db,
                            const std::vector<double>& joint_weights);

// Root heading (radians about +Y) of every database frame, as in
// MakeFrameClouds but without the joints.
std::vector<double> RootHeadings(const ClipDatabase& db);

// Sets the accept rule from "auto", "rms:<metres>" or "best:<percent>" (the
// CLI's and the server's --threshold). InvalidArgument naming the text and
// the accepted forms.
absl::Status ParseThreshold(const std::string& spec, GraphBuildOptions& build);

// Checks options and labels against `db` as BuildMotionGraph does; returns
// the window in frames, k = round(window_s · fps).
absl::StatusOr<int> CheckGraphBuildOptions(
    const ClipDatabase& db, const std::vector<std::string>& clip_labels,
    const GraphBuildOptions& options);

}  // namespace motiongraph

#endif  // MOTIONGRAPH_COMMON_GRAPH_GRAPH_BUILD_H_
