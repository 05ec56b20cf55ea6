// Walks through a motion graph and their conversion to motion (seed §3.3.7).
//
// A walk is a sequence of edges where each starts at the node the previous
// ended at. Each edge is placed in the world by a planar pose (position of its
// first root on the floor, heading of its first root): the edge's own frames
// are moved by the rigid transform taking its first root position/heading onto
// that pose. The next edge's pose is the previous pose advanced by the edge's
// (dx, dz, dheading), so consecutive pieces join without a jump.
//
// Planar angles follow docs/kovar-notes.md: R_θ(x, z) = (x cos θ + z sin θ, −x
// sin θ + z cos θ) is a rotation by θ about +Y; a heading is the yaw of the
// root about +Y.
#ifndef MOTIONGRAPH_COMMON_SYNTHESIS_WALK_H_
#define MOTIONGRAPH_COMMON_SYNTHESIS_WALK_H_

#include <cstdint>
#include <glm/vec2.hpp>
#include <span>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "common/graph/motion_graph.h"
#include "common/motion/clip.h"

namespace motiongraph {

// Where the next edge's first root goes: (x, z) metres and heading radians.
struct PlanarPose {
  glm::dvec2 position_m{0.0};
  double heading_rad = 0.0;
};

inline glm::dvec2 Rotate(double theta, glm::dvec2 v) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {v.x * c + v.y * s, -v.x * s + v.y * c};
}

// Angle of a floor vector measured from +Z towards +X, so that Rotate adds to
// it.
inline double AngleOf(glm::dvec2 v) { return std::atan2(v.x, v.y); }

// The pose after playing `edge` from `pose`.
PlanarPose Advance(const GraphEdge& edge, const PlanarPose& pose);

struct PlacedEdge {
  int edge = 0;
  PlanarPose pose;     // Placement of the edge's first frame.
  int num_frames = 0;  // Frames played (the edge's, or fewer for a walk's
                       // final, halted edge).
};

struct Walk {
  std::vector<PlacedEdge> edges;
  int num_frames() const;
};

// Per-edge root trajectories in each edge's own start frame, for searches:
// frame i of edge e is at local_xz[begin[e] + i] (relative to the first root,
// in its heading frame) and has travelled arc[begin[e] + i] metres on the floor
// since the edge's first frame; end_arc[e] reaches the successor's first frame.
struct EdgeTracks {
  std::vector<int> begin;
  std::vector<glm::vec2> local_xz;
  std::vector<float> arc;
  std::vector<float> end_arc;
  // Per edge, what a search step reads of it, in one 40-byte record (one or
  // two cache lines instead of a miss in each of the graph's arrays and the
  // ones above): built once here, read by the branch and bound's inner loop.
  // Whoever changes begin or end_arc after Build must rebuild it.
  struct SearchEdge {
    int begin;       // begin[e]
    int num_frames;  // GraphEdge::num_frames
    int to;          // GraphEdge::to
    // The label of the clip the edge plays (a transition's: the one it
    // enters).
    int label;
    float dx_m, dz_m, dheading_rad;  // GraphEdge's end pose
    float end_arc;                   // end_arc[e]
    // std::cos and std::sin of dheading_rad.
    float cos_dh, sin_dh;
  };
  std::vector<SearchEdge> search_edges;
  // The direction the character walks in, in the root's heading frame (unit;
  // measured over the database), used to face a walk along a path.
  glm::dvec2 forward{0.0, 1.0};
  // Largest arc-length increment between consecutive frames anywhere in the
  // graph (metres).
  double max_step_m = 0.0;

  // `trajectory_s` > 0 replaces the raw root by the character's trajectory: the
  // root averaged over a centred window of that many seconds within its clip
  // (transition frames blend the averaged trajectories like the root), which
  // removes the side-to-side sway of the pelvis from positions and arc lengths.
  // 0 uses the raw root.
  static EdgeTracks Build(const MotionGraph& graph, double trajectory_s = 0.0);
  double trajectory_s = 0.0;

  // Exact best progress: max_progress(t, node) is the most arc length a walk
  // from `node` can cover over its next t frames (the arc of its t-th frame
  // since its first), for t up to progress_frames. Computed by dynamic
  // programming over edges, O(frames x edges).
  int progress_frames = 0;
  // Node-major, nodes x (progress_frames + 1): one node's row is contiguous
  // (the search's lower bound reads a row frame by frame).
  std::vector<float> max_progress_m;
  float max_progress(int t, int node) const {
    return max_progress_m[static_cast<std::size_t>(node) *
                              (progress_frames + 1) +
                          t];
  }
  // max_progress(0 .. progress_frames, node).
  const float* max_progress_row(int node) const {
    return &max_progress_m[static_cast<std::size_t>(node) *
                           (progress_frames + 1)];
  }
  int num_nodes = 0;
  // The locomotion core: nodes from which the character can keep moving at
  // viable_speed_m_s on average forever (the largest set closed under "some
  // walk within it covers viable_speed_m_s x progress_frames of arc in
  // progress_frames frames"). Standing regions (stops, jump preparations) that
  // can only be left slowly fall outside. Empty when no node qualifies.
  double viable_speed_m_s = 0.0;
  std::vector<std::uint8_t> viable;  // per node
  bool any_viable = false;

  // Recomputes max_progress and viable for a speed and a look-ahead (seconds).
  void ComputeProgress(const MotionGraph& graph, double speed_m_s,
                       double lookahead_s);
};

// How a transition edge's frames are made when it is played: Kovar's linear
// blend, stored in the graph's pool at build time (transition.h), or Bollo's
// inertialization, computed from the source frames when played
// (inertialization.h). The graph, its edges and every placement are the same
// for both: only the k frames inside a transition differ.
enum class TransitionBlend { kLinear = 0, kInertialized = 1 };

// "linear" / "inertialized".
absl::string_view TransitionBlendName(TransitionBlend blend);
// The blend named `name` ("linear" or "inertialized"); InvalidArgument
// naming `field` otherwise.
absl::StatusOr<TransitionBlend> ParseTransitionBlend(absl::string_view name,
                                                     absl::string_view field);

// The frames of a placed walk as a clip in the graph's skeleton: root positions
// moved onto the world placement, root rotations turned by the heading change,
// other joints as stored (transitions as `blend` makes them).
Clip WalkToClip(const MotionGraph& graph, const Walk& walk,
                std::string name = "walk",
                TransitionBlend blend = TransitionBlend::kLinear);

// Appends one placed edge's frames to `clip` (used by streaming).
void AppendPlacedEdge(const MotionGraph& graph, const PlacedEdge& placed,
                      Clip& clip,
                      TransitionBlend blend = TransitionBlend::kLinear);

// A random walk of at least `seconds` of motion, seeded and reproducible on
// every platform: starts at a node picked from the seed, placed at the origin
// facing +Z, then picks uniformly among the out-edges at each node.
// InvalidArgument for seconds outside (0, 3600].
absl::StatusOr<Walk> RandomWalk(const MotionGraph& graph, double seconds,
                                std::uint64_t seed);

}  // namespace motiongraph

#endif  // MOTIONGRAPH_COMMON_SYNTHESIS_WALK_H_
