// Internal to the path search (common/synthesis/path_search.cc): one horizon
// of the branch-and-bound search.
//
// HorizonSearch finds the walk of at most n frames from a start state that
// minimises the horizon objective (see path_search.h): the squared deviations
// of its frames and the cost of its frames of another kind than the path asks
// for there (LabelCosts), plus, for a walk that fills the horizon without
// halting, the terminal cost of its last frame; in the first horizon a walk
// that halts counts its mean per frame over the whole horizon. It is exact: a
// partial walk is cut only when its error plus an admissible lower bound on
// what its frames still to come must add reaches the best complete walk found;
// children are explored in order of their mean error per frame. One instance
// serves every horizon of a search: it owns the depth-first stack and the
// children buffer.
#ifndef MOTIONGRAPH_COMMON_SYNTHESIS_HORIZON_SEARCH_H_
#define MOTIONGRAPH_COMMON_SYNTHESIS_HORIZON_SEARCH_H_

#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "common/graph/motion_graph.h"
#include "common/synthesis/path.h"
#include "common/synthesis/path_search.h"
#include "common/synthesis/walk.h"

namespace motiongraph::internal {

// Thread CPU time in seconds (CLOCK_THREAD_CPUTIME_ID).
double ThreadCpuSeconds();

// Where a partial walk stands before its next edge.
struct State {
  int node = -1;     // -1: the start, before any edge
  PlanarPose pose;   // placement of the next edge
  double arc = 0;    // root arc length at the next frame (metres)
  int frames = 0;    // frames used in this horizon
  double error = 0;  // accumulated squared deviation in this horizon (m²)
  // cos and sin of pose.heading_rad, carried along so the search loop needs no
  // trigonometry (headings advance by angle addition).
  double cos_h = 1, sin_h = 0;
};

// A state at the start of a horizon: frames and error zeroed, cos/sin set.
State HorizonStart(const State& s);

// The state after playing all of `edge` from `s` (frames and error not
// updated).
State AfterEdge(const MotionGraph& g, const EdgeTracks& t, const State& s,
                int edge);

// The kind of motion the path asks for along the followed path's arc, one
// entry per centimetre (a graph label index, -1: any), and what a frame of
// another kind costs (m²). Empty `wanted`: no preference.
struct LabelCosts {
  static constexpr double kStepM = 0.01;
  std::vector<std::int16_t> wanted;
  double mismatch_m2 = 0;
  // Per entry of `wanted`: the arc (metres) where its run of equal entries
  // ends (infinity for the last run), so a stretch's end is one lookup.
  std::vector<double> same_until_m;
  // Per graph label asked for (others empty) and node: the fewest frames a
  // walk from the node plays before its first frame of that label (over every
  // edge of the graph, so a lower bound for any walk the search allows;
  // kUnreachable if none), for the search's bound on mismatches to come.
  static constexpr int kUnreachable = 1 << 30;
  std::vector<std::vector<int>> frames_to_label;
  // The label wanted at arc `s` (metres), -1 for any.
  int At(double s) const {
    if (wanted.empty()) return -1;
    const double i = std::clamp(s / kStepM, 0.0, wanted.size() - 1.0);
    return wanted[static_cast<std::size_t>(i)];
  }
  // Where the run of At(s) that holds at `s` ends (metres; at or after s).
  double StretchEnd(double s) const {
    if (same_until_m.empty()) return s;
    const double i = std::clamp(s / kStepM, 0.0, same_until_m.size() - 1.0);
    return same_until_m[static_cast<std::size_t>(i)];
  }
};

// The label a frame of `edge` plays: its clip's (a transition's, the clip it
// enters).
inline int EdgeLabel(const MotionGraph& g, int edge) {
  return g.clips()[g.edges()[edge].clip].label;
}

// What one horizon is asked to do.
struct HorizonRequest {
  State start;
  // Candidate first edges, all placed at the start pose (the first horizon of
  // a search), or null: the out-edges of start.node.
  const std::vector<int>* roots = nullptr;
  // A walk to prime the incumbent with, extended greedily to fill the horizon
  // (any complete walk is a valid upper bound): the edges the previous horizon
  // planned beyond its commit, or a shorter horizon's best walk.
  const std::vector<int>* seed = nullptr;
  // A complete walk that does not halt must advance the root's arc by at least
  // this much (metres; 0: no constraint).
  double required_progress_m = 0;
  // Only edges into nodes of the locomotion core (EdgeTracks::viable).
  bool core_only = false;
  double cpu_deadline_s = 0;  // ThreadCpuSeconds() value that stops the run
  // Frames of this run's horizon, at most the search's (0: the search's).
  int horizon_frames = 0;
  // Expansions this run may make before its guard fires (0:
  // SearchOptions::max_expansions_per_horizon).
  std::int64_t max_expansions = 0;
};

// The best walk of one horizon: (edge, frames played) pairs, the last one
// possibly cut by the horizon or by halting.
struct HorizonWalk {
  std::vector<std::pair<int, int>> edges;
  bool halted = false;
  double objective = 0;  // error + terminal cost (m²)
};

class HorizonSearch {
 public:
  // `allowed` (empty, or one flag per edge) restricts the edges a walk may use.
  // The references must outlive the search.
  HorizonSearch(const MotionGraph& graph, const EdgeTracks& tracks,
                const Path& path, const SearchOptions& options,
                int horizon_frames, std::vector<std::uint8_t> allowed,
                LabelCosts labels = {});

  // Runs one horizon. Afterwards best() holds the best walk found (empty when
  // none is feasible or the run was cancelled before finding one).
  void Run(const HorizonRequest& request);

  const HorizonWalk& best() const { return best_; }
  bool found() const { return !best_.edges.empty(); }
  // Of the last Run: a guard stopped it early (the best walk so far is kept).
  bool time_guard() const { return time_guard_; }
  bool expansion_guard() const { return expansion_guard_; }
  // Cancellation was seen (SearchOptions::cancel); sticky.
  bool cancelled() const { return cancelled_; }
  // Partial walks extended, over every Run.
  std::int64_t expansions() const { return expansions_; }
  // Whether `edge` may be used at all (labels).
  bool Allowed(int edge) const { return allowed_.empty() || allowed_[edge]; }
  const LabelCosts& labels() const { return labels_; }

 private:
  // A candidate next edge of a partial walk.
  struct Child {
    int edge;
    int frames;  // frames of the edge inside the horizon (up to the halt)
    double error;
    bool halted;
    // The walk ends with this child: it halts or fills the frame budget.
    bool complete;
    double order;     // mean error per frame: the exploration order
    double last_arc;  // root arc length at the child's last evaluated frame
    double to_go;     // terminal cost if the child completes a walk without
                      // halting, else 0
    // Squared deviation and root position of the child's last frame.
    double last_d2;
    glm::dvec2 last_xz;
    // Admissible lower bound on what the frames after the child must add
    // (0 for a complete child).
    double to_come;
  };
  // One depth-first level: a state and its sorted children in children_.
  struct Level {
    State state;
    std::size_t child_begin, child_end, next;
    int via_edge;  // edge that led here (-1 at the root)
    int via_frames;
  };

  // A partial walk of BeamPrime: its state, the entry it extends and the
  // edge (frames played) that extends it.
  struct BeamEntry {
    State state;
    // Index in beam_entries_, -1: the start.
    int parent;
    int edge, frames;
  };
  // A child competing for the next depth of the beam.
  struct BeamCandidate {
    // Mean error per frame of the partial walk it ends.
    double order;
    int parent;
    Child child;
  };

  bool Usable(int edge) const;
  // The usable out-edges of `node` (Usable, for this run's core_only; built
  // by Run).
  std::span<const int> UsableOut(int node) const;
  void BuildUsableOut(int k);
  bool Evaluate(int edge, const State& s, int budget, double bound,
                Child* out) const;
  double BestProgress(int frames, int node) const;
  double TerminalCost(double d2) const;
  // Stops early once the bound reaches `need` (what would cut the child).
  double LowerBoundToCome(const Child& c, const State& next, double need) const;
  template <typename MovedAfter, typename MayHalt>
  double DeviationToCome(const Child& c, int left, double need,
                         const MovedAfter& moved_after,
                         const MayHalt& may_halt) const;
  double Objective(double error, int frames, const Child& last) const;
  double ErrorBound(const State& s) const;
  State Next(const State& s, const Child& c) const;
  void Expand(const State& s, const std::vector<int>* roots);
  void Prime(const State& start, const std::vector<int>& seed);
  void BeamPrime(const State& start);
  // Makes `walk` the incumbent if its objective beats it.
  void Improve(double objective, bool halted,
               std::vector<std::pair<int, int>> walk);
  void Offer(double objective, bool halted, const Child& last);
  bool Search();

  const MotionGraph& g_;
  const EdgeTracks& t_;
  const Path& p_;
  const SearchOptions& o_;
  const int n_;
  // The current run's horizon (HorizonRequest::horizon_frames).
  int run_n_;
  const std::vector<std::uint8_t> allowed_;
  const LabelCosts labels_;
  const double halt_arc_, halt_r2_;
  const glm::dvec2 end_;
  // SearchOptions::cost_to_go_s in frames (0: Kovar's objective).
  const double cost_to_go_frames_;
  // SearchOptions::lower_bound.
  const bool lower_bound_;
  // EdgeTracks::search_edges.
  const std::vector<EdgeTracks::SearchEdge>& edges_;
  // Frames per block of LowerBoundToCome (kBoundBlockS).
  const int bound_block_frames_;
  // Per node, its usable out-edges (allowed_; [1]: and into the locomotion
  // core), as compressed rows: node n's are out_[k][out_begin_[k][n] ..
  // out_begin_[k][n + 1]).
  std::vector<int> out_begin_[2], out_[2];

  // The current run.
  HorizonRequest req_;
  double best_objective_ = 0;
  HorizonWalk best_;
  std::int64_t expansions_ = 0, run_start_expansions_ = 0;
  bool time_guard_ = false, expansion_guard_ = false, cancelled_ = false;
  std::vector<Child> children_;
  std::vector<Level> levels_;
  // BeamPrime's buffers, kept between runs.
  std::vector<BeamEntry> beam_entries_;
  std::vector<BeamCandidate> beam_candidates_;
  std::vector<int> beam_;
};

}  // namespace motiongraph::internal

#endif  // MOTIONGRAPH_COMMON_SYNTHESIS_HORIZON_SEARCH_H_
