// Walk placement, per-edge root tracks, walk-to-motion and random walks.
#include "common/synthesis/walk.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/graph/inertialization.h"
#include "common/graph/transition.h"
#include "common/motion/rotation.h"

namespace motiongraph {

PlanarPose Advance(const GraphEdge& edge, const PlanarPose& pose) {
  PlanarPose next;
  next.position_m = pose.position_m +
                    Rotate(pose.heading_rad, glm::dvec2(edge.dx_m, edge.dz_m));
  next.heading_rad = pose.heading_rad + edge.dheading_rad;
  return next;
}

int Walk::num_frames() const {
  int n = 0;
  for (const PlacedEdge& e : edges) n += e.num_frames;
  return n;
}

namespace {

// Floor position of every pool frame: the raw root, or its centred moving
// average within the clip (window shrunk symmetrically at clip ends);
// transition frames blend the averages.
std::vector<glm::dvec2> TrajectoryPositions(const MotionGraph& g,
                                            double window_s) {
  const auto root = g.root_positions();
  std::vector<glm::dvec2> out(root.size());
  for (std::size_t f = 0; f < root.size(); ++f)
    out[f] = glm::dvec2(root[f].x, root[f].z);
  const int half =
      static_cast<int>(std::lround(0.5 * window_s * g.frame_rate_hz()));
  if (half <= 0) return out;
  for (const GraphClip& c : g.clips()) {
    for (int f = c.begin; f < c.end; ++f) {
      const int h = std::min({half, f - c.begin, c.end - 1 - f});
      glm::dvec2 sum(0.0);
      for (int i = f - h; i <= f + h; ++i)
        sum += glm::dvec2(root[i].x, root[i].z);
      out[f] = sum / double(2 * h + 1);
    }
  }
  const int k = g.window_frames();
  for (const GraphTransition& t : g.transitions()) {
    for (int p = 0; p < k; ++p) {
      const double alpha = TransitionAlpha(p, k);
      const glm::dvec2 a = out[t.from_frame + p];
      const glm::dvec3 b = t.align.Apply(
          glm::dvec3(out[t.to_frame + p].x, 0.0, out[t.to_frame + p].y));
      out[t.pool_begin + p] = alpha * a + (1.0 - alpha) * glm::dvec2(b.x, b.z);
    }
  }
  return out;
}

}  // namespace

EdgeTracks EdgeTracks::Build(const MotionGraph& g, double trajectory_s) {
  EdgeTracks t;
  t.trajectory_s = trajectory_s;
  const auto edges = g.edges();
  const auto raw_root = g.root_positions();
  const auto yaw = g.root_yaw();
  const std::vector<glm::dvec2> traj = TrajectoryPositions(g, trajectory_s);
  t.begin.reserve(edges.size() + 1);
  t.begin.push_back(0);
  for (const GraphEdge& e : edges)
    t.begin.push_back(t.begin.back() + e.num_frames);
  t.local_xz.resize(t.begin.back());
  t.arc.resize(t.begin.back());
  t.end_arc.resize(edges.size());
  for (std::size_t ei = 0; ei < edges.size(); ++ei) {
    const GraphEdge& e = edges[ei];
    // Positions are relative to the raw first root (the placement point), in
    // its heading frame.
    const glm::dvec2 start(raw_root[e.pool_begin].x, raw_root[e.pool_begin].z);
    const double h = yaw[e.pool_begin];
    double arc = 0;
    glm::dvec2 prev = traj[e.pool_begin];
    for (int i = 0; i < e.num_frames; ++i) {
      const glm::dvec2 p = traj[e.pool_begin + i];
      arc += glm::length(p - prev);
      prev = p;
      t.local_xz[t.begin[ei] + i] = glm::vec2(Rotate(-h, p - start));
      t.arc[t.begin[ei] + i] = static_cast<float>(arc);
    }
    // The successor's first trajectory point, in this edge's coordinates: the
    // next database frame for segments, the destination's frame after the blend
    // for transitions (extrapolated by the raw end pose where a clip ends).
    glm::dvec2 next(e.end_root_xz.x, e.end_root_xz.y);
    const glm::dvec2 raw_next = next;
    if (e.kind == EdgeKind::kSegment) {
      const int f = e.pool_begin + e.num_frames;
      if (f < g.clips()[e.clip].end) next = traj[f];
    } else {
      const GraphTransition& tr = g.transitions()[e.transition];
      const int f = tr.to_frame + g.window_frames();
      if (f < g.clips()[e.clip].end) {
        const glm::dvec3 b =
            tr.align.Apply(glm::dvec3(traj[f].x, 0.0, traj[f].y));
        next = glm::dvec2(b.x, b.z);
      }
    }
    (void)raw_next;
    t.end_arc[ei] = static_cast<float>(arc + glm::length(next - prev));
    t.max_step_m = std::max(t.max_step_m, glm::length(next - prev));
    for (int i = 1; i < e.num_frames; ++i) {
      t.max_step_m = std::max<double>(
          t.max_step_m, t.arc[t.begin[ei] + i] - t.arc[t.begin[ei] + i - 1]);
    }
  }
  t.search_edges.reserve(edges.size());
  for (std::size_t ei = 0; ei < edges.size(); ++ei) {
    const GraphEdge& e = edges[ei];
    t.search_edges.push_back(SearchEdge{.begin = t.begin[ei],
                                        .num_frames = e.num_frames,
                                        .to = e.to,
                                        .label = g.clips()[e.clip].label,
                                        .dx_m = e.dx_m,
                                        .dz_m = e.dz_m,
                                        .dheading_rad = e.dheading_rad,
                                        .end_arc = t.end_arc[ei],
                                        .cos_dh = std::cos(e.dheading_rad),
                                        .sin_dh = std::sin(e.dheading_rad)});
  }
  // Forward direction in the heading frame: the mean root velocity of the
  // clips.
  glm::dvec2 sum(0.0);
  for (const GraphClip& c : g.clips()) {
    for (int f = c.begin; f + 1 < c.end; ++f) {
      const glm::dvec2 v(raw_root[f + 1].x - raw_root[f].x,
                         raw_root[f + 1].z - raw_root[f].z);
      sum += Rotate(-yaw[f], v);
    }
  }
  if (glm::length(sum) > 1e-9) t.forward = sum / glm::length(sum);
  t.ComputeProgress(g, 0.8, 4.0);
  return t;
}

void EdgeTracks::ComputeProgress(const MotionGraph& g, double speed_m_s,
                                 double lookahead_s) {
  const auto edges = g.edges();
  num_nodes = static_cast<int>(g.nodes().size());
  progress_frames = std::max(
      1, static_cast<int>(std::lround(lookahead_s * g.frame_rate_hz())));
  viable_speed_m_s = speed_m_s;
  const double need = speed_m_s * progress_frames / g.frame_rate_hz();
  viable.assign(num_nodes, 1);
  // Greatest fixpoint: drop nodes that cannot make the progress using viable
  // nodes only, and recompute until nothing changes (a few rounds in practice).
  for (int round = 0; round < 64; ++round) {
    const std::size_t stride = static_cast<std::size_t>(progress_frames) + 1;
    max_progress_m.assign(stride * num_nodes, 0.0f);
    for (int tf = 1; tf <= progress_frames; ++tf) {
      for (std::size_t ei = 0; ei < edges.size(); ++ei) {
        const GraphEdge& e = edges[ei];
        if (!viable[e.to] && e.num_frames < tf)
          continue;  // It would continue from a dead spot.
        float gain;
        if (tf <= e.num_frames) {
          gain = arc[begin[ei] + tf - 1];
        } else {
          gain = end_arc[ei] + max_progress(tf - e.num_frames, e.to);
        }
        float& best = max_progress_m[e.from * stride + tf];
        best = std::max(best, gain);
      }
    }
    bool changed = false;
    for (int n = 0; n < num_nodes; ++n) {
      if (viable[n] && max_progress(progress_frames, n) < need) {
        viable[n] = 0;
        changed = true;
      }
    }
    if (!changed || speed_m_s <= 0) break;
  }
  any_viable = false;
  for (std::uint8_t v : viable) any_viable |= v != 0;
}

absl::string_view TransitionBlendName(TransitionBlend blend) {
  return blend == TransitionBlend::kInertialized ? "inertialized" : "linear";
}

absl::StatusOr<TransitionBlend> ParseTransitionBlend(absl::string_view name,
                                                     absl::string_view field) {
  if (name == "linear") return TransitionBlend::kLinear;
  if (name == "inertialized") return TransitionBlend::kInertialized;
  return absl::InvalidArgumentError(
      absl::StrCat(field, " '", name, "': expected linear or inertialized"));
}

namespace {

// Appends `n` frames (root positions, local rotations frame-major) that are
// in the coordinates of `e`'s pool frames, placed as `placed` says.
void AppendFrames(const MotionGraph& g, const GraphEdge& e,
                  const PlacedEdge& placed, std::span<const glm::vec3> root,
                  std::span<const glm::quat> rotations, Clip& clip) {
  const int nj = g.num_joints();
  const glm::vec3 start = g.root_positions()[e.pool_begin];
  const double turn = placed.pose.heading_rad - g.root_yaw()[e.pool_begin];
  const glm::quat q_turn = glm::quat(AxisAngleQuat(Axis::kY, turn));
  for (int i = 0; i < placed.num_frames; ++i) {
    const glm::dvec2 rel(root[i].x - start.x, root[i].z - start.z);
    const glm::dvec2 xz = placed.pose.position_m + Rotate(turn, rel);
    clip.root_positions.push_back(glm::vec3(static_cast<float>(xz.x), root[i].y,
                                            static_cast<float>(xz.y)));
    const auto rot = rotations.subspan(static_cast<std::size_t>(i) * nj, nj);
    clip.local_rotations.push_back(glm::normalize(q_turn * rot[0]));
    clip.local_rotations.insert(clip.local_rotations.end(), rot.begin() + 1,
                                rot.end());
  }
}

// First pool frame of the clip holding database frame `f`.
int ClipBeginOf(const MotionGraph& g, int f) {
  const auto clips = g.clips();
  const auto it = std::upper_bound(
      clips.begin(), clips.end(), f,
      [](int frame, const GraphClip& c) { return frame < c.begin; });
  return std::prev(it)->begin;
}

}  // namespace

void AppendPlacedEdge(const MotionGraph& g, const PlacedEdge& placed,
                      Clip& clip, TransitionBlend blend) {
  const GraphEdge& e = g.edges()[placed.edge];
  const int nj = g.num_joints();
  if (blend == TransitionBlend::kLinear || e.kind != EdgeKind::kTransition) {
    AppendFrames(g, e, placed, g.root_positions().subspan(e.pool_begin),
                 std::span<const glm::quat>(g.parts().local_rotations)
                     .subspan(static_cast<std::size_t>(e.pool_begin) * nj),
                 clip);
    return;
  }
  // Inertialized: the k frames from the database frames, in the same
  // coordinates as the stored blend (the source clip's), placed the same way.
  const GraphTransition& t = g.transitions()[e.transition];
  const int k = g.window_frames();
  const int db = g.num_database_frames();
  const FrameArrays frames{g.root_positions().first(db),
                           std::span<const glm::quat>(g.parts().local_rotations)
                               .first(static_cast<std::size_t>(db) * nj),
                           nj};
  std::vector<glm::vec3> root(k);
  std::vector<glm::quat> rotations(static_cast<std::size_t>(k) * nj);
  InertializeTransition(
      frames, t.from_frame, t.to_frame, k, t.align,
      {ClipBeginOf(g, t.from_frame), ClipBeginOf(g, t.to_frame)},
      g.frame_rate_hz(), root, rotations);
  AppendFrames(g, e, placed, root, rotations, clip);
}

Clip WalkToClip(const MotionGraph& g, const Walk& walk, std::string name,
                TransitionBlend blend) {
  Clip clip;
  clip.name = std::move(name);
  clip.frame_rate_hz = g.frame_rate_hz();
  clip.num_joints = g.num_joints();
  clip.root_positions.reserve(walk.num_frames());
  clip.local_rotations.reserve(static_cast<std::size_t>(walk.num_frames()) *
                               g.num_joints());
  for (const PlacedEdge& p : walk.edges) AppendPlacedEdge(g, p, clip, blend);
  return clip;
}

absl::StatusOr<Walk> RandomWalk(const MotionGraph& g, double seconds,
                                std::uint64_t seed) {
  if (!(seconds > 0) || seconds > 3600) {
    return absl::InvalidArgumentError(
        absl::StrCat("seconds ", seconds, ": expected (0, 3600]"));
  }
  if (g.nodes().empty())
    return absl::FailedPreconditionError("the graph has no nodes");
  // SplitMix64: the same sequence on every platform (std distributions are not
  // specified).
  std::uint64_t state = seed;
  auto next = [&state]() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  };
  const int want = static_cast<int>(std::ceil(seconds * g.frame_rate_hz()));
  Walk walk;
  int node = static_cast<int>(next() % g.nodes().size());
  PlanarPose pose;
  // Face +Z: the heading whose forward direction is +Z for this skeleton.
  pose.heading_rad = 0.0;
  int frames = 0;
  while (frames < want) {
    // Any out-edge but a bridge between kinds (GraphTransition::bridge: for
    // paths that ask for one kind and then the other); pruning left every
    // node one that is not.
    const auto out = g.out_edges(node);
    std::size_t usable = 0;
    for (int c : out) usable += !g.IsBridge(g.edges()[c]);
    if (usable == 0)
      return absl::InternalError("random walk reached a node without edges");
    std::size_t pick = next() % usable;
    int e = -1;
    for (int c : out) {
      if (g.IsBridge(g.edges()[c])) continue;
      if (pick-- == 0) {
        e = c;
        break;
      }
    }
    const GraphEdge& edge = g.edges()[e];
    PlacedEdge placed{e, pose, edge.num_frames};
    if (walk.edges.empty())
      placed.pose.heading_rad = g.root_yaw()[edge.pool_begin];
    pose = Advance(edge, placed.pose);
    walk.edges.push_back(placed);
    frames += edge.num_frames;
    node = edge.to;
  }
  return walk;
}

}  // namespace motiongraph
