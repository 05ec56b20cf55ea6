// Path following by incremental branch and bound (Kovar §4; seed §2.3.2.7,
// §3.3.9).
//
// The error of a walk is Σ_f ‖r_f − P(s_f)‖² over its frames, where r_f is the
// root projected on the floor and s_f the arc length the root has travelled up
// to frame f (metres; the first frame is at s = 0). A walk is complete when it
// has n frames (the horizon) or when it halts: its root is within halt_radius_m
// of the path's end after covering at least halt_min_fraction of the path's
// length. Within a horizon the search is exact: depth-first, children ordered
// by their mean error per frame, and a branch is cut only when its error
// already reaches the best complete walk found (errors only grow, so nothing
// better is lost). The first keep_ratio·n frames of the best walk (whole edges,
// at least one) are committed and delivered at once through a callback; the
// search then continues from where they end. With SearchOptions::cost_to_go_s
// > 0 a complete walk that does not halt also counts its last frame's squared
// deviation cost_to_go_s · fps times more, and the search is exact for that
// objective. In the first horizon, where any clip may start the walk, a walk
// that halts counts its mean error per frame times n instead of its sum, so a
// path short enough to finish in one horizon is not sprinted because the
// quickest finish sums the fewest frames (on the 58-clip default build a 2 m
// line took 0.5 s at 4 m/s; now 1.6 s). Measured on every horizon, the mean
// walked the suite the same within 0.3 cm but cost 8-30% more search CPU and
// brought the guard to hairpin-1.5's last horizon, so later horizons, which
// continue a committed gait, keep the sum.
//
// Walks that cannot make the minimum progress are infeasible and cut (exactness
// holds over the feasible walks). Guards: a cap on expansions and on CPU time
// per horizon (the best walk found so far is used and the result says which
// guard fired), a cap on total motion, and cancellation.
#ifndef MOTIONGRAPH_COMMON_SYNTHESIS_PATH_SEARCH_H_
#define MOTIONGRAPH_COMMON_SYNTHESIS_PATH_SEARCH_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "common/graph/motion_graph.h"
#include "common/synthesis/path.h"
#include "common/synthesis/search_parameters.h"
#include "common/synthesis/walk.h"

namespace motiongraph {

// Defaults and ranges of the user-facing numbers are in search_parameters.h.
struct SearchOptions {
  // n = round(horizon_s · fps) frames per branch and bound.
  double horizon_s = search_parameters::kHorizon.default_value;
  // The first step's horizon: min(first_horizon_s, horizon_s).
  double first_horizon_s = search_parameters::kFirstHorizon.default_value;
  // m: share of each horizon's best walk to commit.
  double keep_ratio = search_parameters::kKeepRatio.default_value;
  // Halting: root this close to the path's end ...
  double halt_radius_m = search_parameters::kHaltRadius.default_value;
  // ... after covering this share of its length.
  double halt_min_fraction = search_parameters::kHaltMinFraction.default_value;
  std::int64_t max_expansions_per_horizon = 5'000'000;
  double max_cpu_s_per_horizon = 0.5;
  // Progress: a horizon's walk must advance the root's arc length by at least
  // this speed times the horizon (unless it halts). The path error alone does
  // not reward progress — standing still keeps it constant — so without this a
  // walk may stand and never reach the end. 0 disables the constraint.
  double min_progress_m_s = 0.3;
  // Cap on generated motion: 0 means 3 s + 3x the time to walk the path at 0.5
  // m/s.
  double max_motion_s = 0;
  // Past the path's length every path point is its end, and a walker that
  // cannot get within halt_radius_m of it (it turns too wide) circles it until
  // the motion cap. So once the root's arc exceeds the path's length, the walk
  // also ends when its root has travelled this many metres plus one circle
  // around the end at its closest distance d (2π·d) without coming 5 cm nearer
  // to the end than d. A walker far off that turns back still gets there. 0: no
  // such end.
  double overshoot_m = 1.0;
  // Divergence: when a chunk ends farther than this from its path point
  // (arc-length matched, metres), the walk has lost its match — on a graph
  // that cannot make a turn the reference runs on along the path while the
  // walk falls behind, and no later horizon can win it back — so the reference
  // is re-anchored at the path point nearest to the walk (from 5 m behind to
  // 2 m ahead) and following resumes from there (SearchResult::reanchors).
  // The reported errors stay Kovar's, matched by the root's own arc. A walk
  // farther than this from the whole path for max_off_path_s seconds ends,
  // with SearchResult::diverged. 0 disables both; at most 100.
  double divergence_m = 1.0;
  // (0, 600] seconds.
  double max_off_path_s = 5.0;
  // Cost-to-go (ours, not Kovar's): a walk that fills the horizon without
  // halting is charged its last frame's squared deviation once per frame of
  // this many seconds more, as if the deviation it ends with lasted that long.
  // Without it a horizon's best walk may end far off the path, which the next
  // horizon inherits; with it a horizon prefers walks that end on the path.
  // The search stays exact for this objective. 0: Kovar's objective.
  double cost_to_go_s = search_parameters::kCostToGo.default_value;
  // Prune partial walks by an admissible lower bound on the error their frames
  // still to come must add (HorizonSearch::LowerBoundToCome): a root that
  // covers arc m stays within m of where it was while its path point moves m
  // along the path. Exact either way.
  bool lower_bound = true;
  // ... and, with path_labels, the mismatches still to come: frames in a
  // stretch before any walk from the node can play its label (a walk then
  // run on walk-run, whose walks and runs hardly connect: 5.8M expansions and
  // a guard without it). Exact either way; off only to measure it.
  bool label_lower_bound = true;
  // Prime every horizon's incumbent by a beam search besides the greedy walks
  // (HorizonSearch::BeamPrime): 42% less search CPU on the hard-path suite.
  // Exact either way; off only to measure it.
  bool beam_prime = true;
  bool exhaustive =
      false;  // No pruning at all (the reference for tests and benchmarks).
  const std::atomic<bool>* cancel = nullptr;  // Checked between expansions.
  // Walkable radius: the search follows WalkablePath(path, this) — the drawn
  // path with stretches that turn tighter than this (corners, small loops,
  // hand-drawn jitter) smoothed until they do, identical elsewhere; see
  // path_condition.h for why Kovar's error needs it. The path followed is
  // returned in SearchResult::followed_path and the errors reported are
  // measured against it. 0 follows the drawn path as it is; at most 10 m.
  double min_turn_radius_m = 0.5;
  // Locomotion core: path following keeps to the largest strongly connected
  // part (by clip frames) of the graph whose nodes move at least this fast —
  // the root's net displacement over 0.5 s around the node in its clip, m/s.
  // Standing, idling and the standing phases of jumps fall outside: a walk
  // that stops there can leave only by motions that cannot steer (on subject
  // 16 without labels, forward jumps that carried the walk off the path; every
  // walking node and no jump node qualifies at 0.3–0.5 m/s, at 30 and 120 Hz).
  // When no node qualifies the whole graph is used. 0 disables; at most 10.
  double min_locomotion_speed_m_s = 0.4;
  // Motion kinds to use (clip labels, e.g. {"walk", "run"}): the walk keeps to
  // edges whose clips carry one of them — a transition needs both its clips —
  // within the largest strongly connected part of that subgraph (Kovar's
  // per-label pruning). Empty: the whole graph. InvalidArgument names a label
  // the graph does not have.
  std::vector<std::string> labels;
  // What the path asks for where ("walk here, run there"; LabelStretches in
  // path_io.h turns a path file's per-segment labels into these): a frame
  // whose path point lies in a stretch and that plays a clip of another label
  // (a transition counts by the clip it enters) adds label_mismatch_m2 to the
  // horizon objective. Stretches are arcs of the drawn path, carried over to
  // the path followed by nearest points. InvalidArgument for a label the graph
  // does not have or a stretch that is empty or off the drawn path. Without
  // `labels`, the walk may use each asked-for kind's own locomotion core
  // besides the graph-wide one, and the edges between them; a kind the walk
  // cannot reach from where it is stays unserved (SearchResult::
  // label_mismatch_frames says how much): subject 16's walks and runs, for
  // one, never blend either way.
  std::vector<PathLabel> path_labels;
  // [0, 100] m². The default, (0.3 m)², prefers being 30 cm off the path to
  // playing the wrong kind of motion. The errors reported stay Kovar's.
  double label_mismatch_m2 = 0.09;
};

// One committed piece of the walk, in order.
struct SearchChunk {
  std::vector<PlacedEdge> edges;
  int first_frame = 0;  // Index of its first frame in the whole motion.
  int num_frames = 0;
  double error_m2 = 0;       // Σ squared deviations over its frames.
  double arc_m = 0;          // Root arc length at the end of the chunk.
  double path_length_m = 0;  // For progress: arc_m / path_length_m.
  bool final = false;
};

struct SearchResult {
  Walk walk;
  // The path the walk followed: the drawn path made walkable
  // (SearchOptions::min_turn_radius_m). Errors are matched against it.
  Path followed_path;
  double total_error_m2 = 0;
  int num_frames = 0;
  bool halted = false;           // Reached the end of the path.
  bool expansion_guard = false;  // Some horizon hit max_expansions_per_horizon.
  bool time_guard = false;       // Some horizon hit max_cpu_s_per_horizon.
  bool motion_cap = false;       // Stopped at max_motion_s without halting.
  bool overshoot = false;  // Ended past the path's length, circling the end
                           // without getting within halt_radius_m of it.
  // Ended farther than divergence_m from the whole path for max_off_path_s:
  // the graph cannot follow this path.
  bool diverged = false;
  // Times the arc-length reference was re-anchored (SearchOptions::
  // divergence_m).
  int reanchors = 0;
  // Committed frames of another kind than their stretch of the path asks for
  // (SearchOptions::path_labels).
  int label_mismatch_frames = 0;
  // From the last committed frame's tracked root (the raw root unless the
  // tracks follow a smoothed trajectory) to the path's end, metres.
  double end_distance_m = 0;
  bool cancelled = false;
  std::int64_t expansions = 0;  // Partial walks extended, over all horizons.
  // Expansions until the first chunk was committed (a load-independent measure
  // of the first chunk's cost).
  std::int64_t first_chunk_expansions = 0;
  int horizons = 0;
  double cpu_s = 0;  // Thread CPU time of the search.
  double first_chunk_cpu_s =
      0;  // CPU time until the first chunk was committed.
};

// Searches for a walk following `path`. `on_chunk` (may be empty) receives each
// committed chunk as soon as it is committed; returning false stops the search
// (reported as cancelled). InvalidArgument for options out of range;
// FailedPrecondition for an empty graph.
absl::StatusOr<SearchResult> SearchPath(
    const MotionGraph& graph, const EdgeTracks& tracks, const Path& path,
    const SearchOptions& options,
    const std::function<bool(const SearchChunk&)>& on_chunk = {});

// The error of a placed walk against a path, frame by frame (for metrics and
// tests): returns the squared deviation of every frame, with the arc length
// accumulated as in the search.
std::vector<double> WalkDeviations(const MotionGraph& graph,
                                   const EdgeTracks& tracks, const Path& path,
                                   const Walk& walk);

}  // namespace motiongraph

#endif  // MOTIONGRAPH_COMMON_SYNTHESIS_PATH_SEARCH_H_
