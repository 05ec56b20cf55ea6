// The stages of a motion-graph build (Kovar §3), as named functions over one
// BuildState, so a build is a list of stages and every stage is timed under
// its own name in the report.
//
//   clouds        joint positions by forward kinematics, root headings
//   distance map  D for every window pair and its local minima (Kovar §3.1-2)
//   accept        the threshold rule and the spacing of nearby minima
//   align         transitions both ways with their planar alignments
//   nodes         transition points per clip, long segments split
//   edges         clip segments between nodes, then transitions
//   prune         strongly connected components, per label set (Kovar §3.4)
//   bridge        transitions above the threshold between kinds no kept
//                 transition joins (then nodes, edges and prune again)
//   blend         the k blended frames of every kept transition (§3.3)
//   assemble      labels, clips and the validated MotionGraph
//
// A one-process build runs them all. A shard (graph_shards.h) runs clouds,
// distance map over its band of tiles, and "align minima": the alignments of
// every minimum the threshold could accept. The merge runs "headings" (root
// headings only, no FK), then accept and the rest, with align taking the
// shards' alignments instead of recomputing them. Both paths call the same
// functions on the same values, so the files are byte-identical.
//
// To extend a build, add a field group to BuildState for what the new stage
// produces and a stage function between the ones whose output it needs and
// whose input it changes (an automatic threshold before "accept", foot
// contacts after "clouds", a pruning report after "prune"), then list it in
// the stage lists of graph_build.cc (and, if a merge needs it, of the merge).
// Stages read only fields of earlier stages; none keeps state elsewhere.
#ifndef MOTIONGRAPH_COMMON_GRAPH_GRAPH_BUILD_STAGES_H_
#define MOTIONGRAPH_COMMON_GRAPH_GRAPH_BUILD_STAGES_H_

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "common/graph/distance_map.h"
#include "common/graph/graph_build.h"
#include "common/graph/motion_graph.h"
#include "common/graph/threshold_select.h"
#include "common/motion/clip.h"

namespace motiongraph::build {

// A local minimum with the alignments of its two transitions: `forward`
// moves window b onto window a (leave at a, arrive after b), `backward` the
// reverse.
struct AlignedMinimum {
  Candidate minimum;
  PlanarTransform forward;
  PlanarTransform backward;
};

// A transition before pruning: leave the source clip at window start `a`,
// blend into the destination window `b`, arrive at b + k.
struct RawTransition {
  int a = 0, b = 0;
  double distance = 0;
  PlanarTransform align;
  // Added by "bridge" (GraphTransition::bridge).
  bool bridge = false;
};

struct BuildState {
  // Inputs (the caller's, outliving the build).
  const ClipDatabase* db = nullptr;
  const std::vector<std::string>* clip_labels = nullptr;
  const GraphBuildOptions* options = nullptr;
  std::string build_info;
  // Frames per window, k = round(window_s · fps).
  int k = 0;
  // Σ w over one window (k · Σ_m w_m): D / this is the mean squared distance.
  double window_weight = 0;
  // The band of the distance map to compute (DistanceMapOptions).
  int shard = 0;
  int shards = 1;

  // clouds: positions (needed by distance map and align) and headings.
  FrameClouds clouds;
  // distance map: local minima, sorted by (a, b).
  DistanceMapResult map;
  // Shards ("align minima") and merges (read from the shard files): the
  // minima the threshold could accept with their alignments, by (a, b).
  // When present, "align" takes alignments from here.
  std::vector<AlignedMinimum> aligned;
  // accept: the minima kept, sorted by (a, b).
  std::vector<Candidate> accepted;
  // accept: num_clips + 1 clip start frames (ThresholdInput's layout).
  std::vector<int> clip_begin;
  // align: their transitions, both directions (2i: a -> b, 2i+1: b -> a).
  std::vector<RawTransition> transitions;
  // nodes: per clip, sorted node frames; nodes of clip c start at
  // clip_first_node[c].
  std::vector<std::vector<int>> node_frames;
  std::vector<int> clip_first_node;
  std::vector<GraphNode> nodes;
  // edges: segments first, then transitions (edge first_transition_edge + i
  // is transitions[i]).
  std::vector<GraphEdge> edges;
  int first_transition_edge = 0;
  // prune: new index of each node, or -1 if pruned.
  std::vector<int> node_map;
  // blend and assemble: the graph's parts, then the graph.
  MotionGraph::Parts parts;
  MotionGraph graph;

  GraphBuildReport report;
};

using StageFn = absl::Status (*)(BuildState&);
struct BuildStage {
  // Its name in the report and the progress bar.
  const char* name;
  StageFn run;
};

absl::Status ComputeClouds(BuildState& s);
// Root headings only (a merge, which needs no joint positions).
absl::Status ComputeHeadings(BuildState& s);
absl::Status FindCandidates(BuildState& s);
// Shards: s.aligned for every minimum the threshold could accept.
absl::Status AlignMinima(BuildState& s);
absl::Status AcceptCandidates(BuildState& s);
absl::Status AlignTransitions(BuildState& s);
absl::Status PlaceNodes(BuildState& s);
absl::Status ConnectEdges(BuildState& s);
absl::Status PruneGraph(BuildState& s);
// graph_bridges.cc.
absl::Status BridgeKinds(BuildState& s);
absl::Status BlendTransitions(BuildState& s);
absl::Status AssembleGraph(BuildState& s);

// The clip layout, labels and every local minimum, for the automatic
// threshold, the dropped-clip report and the advice of errors
// (threshold_select.h). Valid once "accept" has run.
ThresholdSelectInput ThresholdInput(const BuildState& s);

// Whether the accept rule lets a shard drop minima before merging (a fixed
// RMS threshold decides each minimum alone; "best X%" needs them all).
bool ThresholdIsLocal(const GraphBuildOptions& o);

// Whether the build may add bridges (graph_bridges.cc): they are on, it
// prunes, and clips carry at least two different labels.
bool MayBridge(const BuildState& s);

// With a local threshold, the largest D a minimum may have to be used: the
// threshold's, or a bridge's (GraphBuildOptions::bridge_max_rms_m) when the
// build may add them (an unlabelled build's shards align no more than before
// bridges).
double MaxAlignedDistance(const BuildState& s);

// The alignments of minimum `c`'s two transitions: computed, or in a merge
// found in s.aligned (false if the shards did not align it).
bool AlignBothWays(const BuildState& s, const Candidate& c,
                   PlanarTransform& forward, PlanarTransform& backward);

// Greedy non-maximum suppression, best first (ties by (a, b) for
// determinism): of minima closer than `r` frames in both window starts and
// between the same two clips, only the best stays; sorted by (a, b).
std::vector<Candidate> SpaceOut(const ClipDatabase& db,
                                const std::vector<Candidate>& minima, int r);

// GraphBuildOptions::min_transition_spacing_s in frames (at least 1).
int SpacingFrames(const BuildState& s);

// Checks the options against `db` (CheckGraphBuildOptions) and starts a
// state: inputs, k, the window weight, the report's header.
absl::StatusOr<BuildState> StartBuild(
    const ClipDatabase& db, const std::vector<std::string>& clip_labels,
    const GraphBuildOptions& options, std::string build_info);

// The stages after the distance map, "accept" to "assemble", shared by
// one-process builds and merges of shards.
std::span<const BuildStage> GraphStages();

// Calls fn(begin, end) on `threads` threads (0: all cores) for consecutive
// chunks covering [0, n); chunks write disjoint outputs, so the result does
// not depend on the thread count. Small n runs on the calling thread.
void ForChunks(std::size_t n, int threads,
               const std::function<void(std::size_t, std::size_t)>& fn);

// Runs `stages` in order, each timed into s.report.stages (and added to
// total_s); stops at the first error, or with Cancelled once options->stop
// is set.
absl::Status RunStages(BuildState& s, std::span<const BuildStage> stages);

}  // namespace motiongraph::build

#endif  // MOTIONGRAPH_COMMON_GRAPH_GRAPH_BUILD_STAGES_H_
