// The motion graph (Kovar §3.3): nodes are transition points, edges are pieces
// of motion.
//
// All motion lives in one frame pool: pool frames [0, num_database_frames) are
// the database's clips back to back (clip c owns [clips()[c].begin,
// clips()[c].end)), and each transition t owns the k blended frames
// [transitions()[t].pool_begin, + k). A node is a point (clip, frame) where
// motion can continue along the clip or leave through a transition; an edge is
// either a clip segment between consecutive nodes of a clip or a transition.
// Edge e plays pool frames [pool_begin, pool_begin + num_frames) in its own
// coordinates; its successor's first frame would sit at (end_root_xz, end_yaw)
// in those coordinates, so a search can append an edge in O(1) from (dx, dz,
// dheading): the end pose relative to the start pose, in the start's heading
// frame. Root positions are metres (world, Y up), headings radians about +Y.
//
// Only MotionGraph::FromParts creates a graph, and it validates every index and
// value, so a builder bug or a corrupt file can never produce a graph that
// crashes a search.
#ifndef MOTIONGRAPH_COMMON_GRAPH_MOTION_GRAPH_H_
#define MOTIONGRAPH_COMMON_GRAPH_MOTION_GRAPH_H_

#include <cstdint>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "common/graph/window_distance.h"
#include "common/motion/foot_contacts.h"
#include "common/motion/skeleton.h"

namespace motiongraph {

struct GraphClip {
  std::string name;        // "16_15"
  int label = 0;           // index into labels()
  int begin = 0, end = 0;  // pool frames
};

struct GraphTransition {
  int from_frame = 0;   // window start a in the source clip (pool frame)
  int to_frame = 0;     // window start b in the destination clip (pool frame)
  double distance = 0;  // D(a, b), weighted metres²
  double rms_m = 0;  // sqrt(D / Σ weights over the window): RMS point distance
  PlanarTransform
      align;  // moves the destination clip onto the source clip's coordinates
  int pool_begin = 0;  // its k blended frames
  // A bridge between two motion kinds that no transition under the threshold
  // joins (GraphBuildOptions::bridges_per_kind_pair): above the threshold,
  // left out of every locomotion core, used only by walks whose path asks for
  // one kind and then the other (usable_edges.h).
  bool bridge = false;
};

struct GraphNode {
  int clip = 0;
  int frame = 0;  // pool frame where outgoing segment edges start (may equal
                  // the clip's end)
};

enum class EdgeKind : std::uint8_t { kSegment = 0, kTransition = 1 };

struct GraphEdge {
  EdgeKind kind = EdgeKind::kSegment;
  int from = 0, to = 0;  // nodes
  int pool_begin = 0;    // first pool frame
  int num_frames = 0;    // >= 1
  int clip = 0;          // segment: its clip; transition: the destination clip
  int transition = -1;   // index into transitions() for transition edges
  glm::vec2 end_root_xz{
      0.0f};  // successor's first root position (x, z), edge coordinates
  float end_yaw_rad = 0.0f;  // successor's first root heading, edge coordinates
  // Derived by FromParts: end pose relative to the start pose, in the start
  // heading frame.
  float dx_m = 0.0f, dz_m = 0.0f, dheading_rad = 0.0f;
};

class MotionGraph {
 public:
  struct Parts {
    std::shared_ptr<const Skeleton> skeleton;
    double frame_rate_hz = 0;
    int window_frames = 0;
    std::vector<glm::vec3> root_positions;   // one per pool frame
    std::vector<glm::quat> local_rotations;  // pool frames x joints
    int num_database_frames = 0;
    std::vector<std::string> labels;
    std::vector<GraphClip> clips;
    std::vector<GraphTransition> transitions;
    std::vector<GraphNode> nodes;
    std::vector<GraphEdge> edges;
    std::string
        build_info;  // Build parameters and sources, "key: value" lines.
    // Foot contacts of the database frames (foot_contacts.h), detected at
    // build time; empty when unknown.
    FootContactTable foot_contacts;
  };

  // Validates and indexes. InvalidArgument naming the first inconsistency.
  static absl::StatusOr<MotionGraph> FromParts(Parts parts);

  MotionGraph() = default;

  const Skeleton& skeleton() const { return *p_.skeleton; }
  std::shared_ptr<const Skeleton> shared_skeleton() const {
    return p_.skeleton;
  }
  int num_joints() const { return p_.skeleton->num_joints(); }
  double frame_rate_hz() const { return p_.frame_rate_hz; }
  int window_frames() const { return p_.window_frames; }
  int num_pool_frames() const {
    return static_cast<int>(p_.root_positions.size());
  }
  int num_database_frames() const { return p_.num_database_frames; }
  std::span<const glm::vec3> root_positions() const {
    return p_.root_positions;
  }
  std::span<const glm::quat> rotations(int pool_frame) const {
    return std::span<const glm::quat>(p_.local_rotations)
        .subspan(static_cast<std::size_t>(pool_frame) * num_joints(),
                 num_joints());
  }
  // Root heading (yaw about +Y) of every pool frame.
  std::span<const float> root_yaw() const { return yaw_; }
  std::span<const std::string> labels() const { return p_.labels; }
  std::span<const GraphClip> clips() const { return p_.clips; }
  std::span<const GraphTransition> transitions() const {
    return p_.transitions;
  }
  std::span<const GraphNode> nodes() const { return p_.nodes; }
  std::span<const GraphEdge> edges() const { return p_.edges; }
  // Edges leaving `node`, in edge index order.
  std::span<const int> out_edges(int node) const {
    return std::span<const int>(out_).subspan(
        out_begin_[node], out_begin_[node + 1] - out_begin_[node]);
  }
  const std::string& build_info() const { return p_.build_info; }
  const FootContactTable& foot_contacts() const { return p_.foot_contacts; }
  const Parts& parts() const { return p_; }
  // Whether edge `e` is a bridge transition (GraphTransition::bridge).
  bool IsBridge(const GraphEdge& e) const {
    return e.kind == EdgeKind::kTransition &&
           p_.transitions[e.transition].bridge;
  }

  // Frames played by segment edges, over all database frames (the share of
  // motion kept).
  double FractionOfFramesKept() const;

 private:
  Parts p_;
  std::vector<float> yaw_;
  std::vector<int> out_begin_, out_;
};

// The labels some clip of `g` carries, in the graph's order, without the
// unlabelled clips' empty one: the motion kinds a request may ask for.
std::vector<std::string> CarriedLabels(const MotionGraph& g);

}  // namespace motiongraph

#endif  // MOTIONGRAPH_COMMON_GRAPH_MOTION_GRAPH_H_
