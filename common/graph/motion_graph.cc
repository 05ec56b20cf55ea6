// MotionGraph validation and indexing.
#include "common/graph/motion_graph.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/motion/rotation.h"

namespace motiongraph {
namespace {

float WrapAngle(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return static_cast<float>(a);
}

bool Finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

absl::StatusOr<MotionGraph> MotionGraph::FromParts(Parts parts) {
  auto bad = [](auto... what) {
    return absl::InvalidArgumentError(absl::StrCat("motion graph: ", what...));
  };
  if (parts.skeleton == nullptr || parts.skeleton->num_joints() == 0)
    return bad("no skeleton");
  const int nj = parts.skeleton->num_joints();
  if (!(parts.frame_rate_hz > 0) || parts.frame_rate_hz > 10000)
    return bad("bad frame rate");
  if (parts.window_frames < 1 || parts.window_frames > 100000)
    return bad("bad window");
  const std::size_t pool = parts.root_positions.size();
  if (pool > (1u << 30) || parts.local_rotations.size() != pool * nj) {
    return bad("pool has ", pool, " root positions and ",
               parts.local_rotations.size(), " rotations for ", nj, " joints");
  }
  if (parts.num_database_frames < 0 ||
      static_cast<std::size_t>(parts.num_database_frames) > pool) {
    return bad("database frames out of range");
  }
  for (std::size_t f = 0; f < pool; ++f) {
    if (!Finite(parts.root_positions[f]))
      return bad("pool frame ", f, ": root not finite");
  }
  for (std::size_t i = 0; i < parts.local_rotations.size(); ++i) {
    const glm::quat& q = parts.local_rotations[i];
    const float n = glm::dot(q, q);
    if (!std::isfinite(n) || std::fabs(n - 1.0f) > 1e-3f) {
      return bad("pool frame ", i / nj, " joint ", i % nj,
                 ": not a unit quaternion");
    }
  }
  if (parts.labels.empty()) parts.labels.push_back("");
  const int num_clips = static_cast<int>(parts.clips.size());
  int expect_begin = 0;
  for (int c = 0; c < num_clips; ++c) {
    const GraphClip& clip = parts.clips[c];
    if (clip.begin != expect_begin || clip.end <= clip.begin ||
        clip.end > parts.num_database_frames) {
      return bad("clip ", c, " '", clip.name, "' has frames [", clip.begin,
                 ", ", clip.end, ")");
    }
    if (clip.label < 0 || clip.label >= static_cast<int>(parts.labels.size())) {
      return bad("clip ", c, " has an unknown label");
    }
    expect_begin = clip.end;
  }
  if (expect_begin != parts.num_database_frames)
    return bad("clips do not cover the database");
  if (absl::Status s = ValidateContactTable(
          parts.foot_contacts, *parts.skeleton, parts.num_database_frames);
      !s.ok()) {
    return bad(s.message());
  }
  const int k = parts.window_frames;
  for (std::size_t t = 0; t < parts.transitions.size(); ++t) {
    const GraphTransition& tr = parts.transitions[t];
    if (tr.pool_begin < parts.num_database_frames ||
        static_cast<std::size_t>(tr.pool_begin) + k > pool ||
        tr.from_frame < 0 || tr.from_frame >= parts.num_database_frames ||
        tr.to_frame < 0 || tr.to_frame >= parts.num_database_frames ||
        !std::isfinite(tr.distance) || !std::isfinite(tr.align.theta_rad) ||
        !std::isfinite(tr.align.x0_m) || !std::isfinite(tr.align.z0_m)) {
      return bad("transition ", t, " is out of range");
    }
  }
  const int num_nodes = static_cast<int>(parts.nodes.size());
  for (int n = 0; n < num_nodes; ++n) {
    const GraphNode& node = parts.nodes[n];
    if (node.clip < 0 || node.clip >= num_clips ||
        node.frame < parts.clips[node.clip].begin ||
        node.frame > parts.clips[node.clip].end) {
      return bad("node ", n, " is out of range");
    }
  }
  MotionGraph g;
  for (std::size_t e = 0; e < parts.edges.size(); ++e) {
    GraphEdge& edge = parts.edges[e];
    if (edge.from < 0 || edge.from >= num_nodes || edge.to < 0 ||
        edge.to >= num_nodes || edge.num_frames < 1 || edge.pool_begin < 0 ||
        static_cast<std::size_t>(edge.pool_begin) + edge.num_frames > pool ||
        edge.clip < 0 || edge.clip >= num_clips ||
        !std::isfinite(edge.end_root_xz.x) ||
        !std::isfinite(edge.end_root_xz.y) ||
        !std::isfinite(edge.end_yaw_rad)) {
      return bad("edge ", e, " is out of range");
    }
    if (edge.kind == EdgeKind::kSegment) {
      const GraphClip& clip = parts.clips[edge.clip];
      if (edge.transition != -1 ||
          edge.pool_begin != parts.nodes[edge.from].frame ||
          edge.pool_begin + edge.num_frames > clip.end ||
          parts.nodes[edge.from].clip != edge.clip) {
        return bad("segment edge ", e, " does not start at its node");
      }
    } else if (edge.kind == EdgeKind::kTransition) {
      if (edge.transition < 0 ||
          edge.transition >= static_cast<int>(parts.transitions.size()) ||
          parts.transitions[edge.transition].pool_begin != edge.pool_begin ||
          edge.num_frames != k) {
        return bad("transition edge ", e, " does not match its transition");
      }
    } else {
      return bad("edge ", e, " has an unknown kind");
    }
  }
  g.p_ = std::move(parts);
  // Root headings, edge displacements and the adjacency index.
  g.yaw_.resize(pool);
  for (std::size_t f = 0; f < pool; ++f) {
    g.yaw_[f] =
        static_cast<float>(YawOf(glm::dquat(g.p_.local_rotations[f * nj])));
  }
  for (GraphEdge& edge : g.p_.edges) {
    const glm::vec3 start = g.p_.root_positions[edge.pool_begin];
    const double h = g.yaw_[edge.pool_begin];
    const double dx = edge.end_root_xz.x - start.x,
                 dz = edge.end_root_xz.y - start.z;
    // Express the displacement in the start heading frame: rotate by −h
    // (R_{−h}).
    const double c = std::cos(-h), s = std::sin(-h);
    edge.dx_m = static_cast<float>(dx * c + dz * s);
    edge.dz_m = static_cast<float>(-dx * s + dz * c);
    edge.dheading_rad = WrapAngle(edge.end_yaw_rad - h);
  }
  g.out_begin_.assign(num_nodes + 1, 0);
  for (const GraphEdge& edge : g.p_.edges) ++g.out_begin_[edge.from + 1];
  for (int n = 0; n < num_nodes; ++n) g.out_begin_[n + 1] += g.out_begin_[n];
  g.out_.resize(g.p_.edges.size());
  std::vector<int> fill(g.out_begin_.begin(), g.out_begin_.end() - 1);
  for (std::size_t e = 0; e < g.p_.edges.size(); ++e)
    g.out_[fill[g.p_.edges[e].from]++] = static_cast<int>(e);
  return g;
}

std::vector<std::string> CarriedLabels(const MotionGraph& g) {
  std::vector<std::uint8_t> carried(g.labels().size(), 0);
  for (const GraphClip& c : g.clips()) carried[c.label] = 1;
  std::vector<std::string> out;
  for (std::size_t i = 0; i < g.labels().size(); ++i) {
    if (carried[i] && !g.labels()[i].empty()) out.push_back(g.labels()[i]);
  }
  return out;
}

double MotionGraph::FractionOfFramesKept() const {
  if (p_.num_database_frames == 0) return 0;
  std::int64_t kept = 0;
  for (const GraphEdge& e : p_.edges) {
    if (e.kind == EdgeKind::kSegment) kept += e.num_frames;
  }
  return static_cast<double>(kept) / p_.num_database_frames;
}

}  // namespace motiongraph
