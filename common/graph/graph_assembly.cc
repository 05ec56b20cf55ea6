// Stages of a graph build from the transitions on: nodes, edges, pruning,
// blending and assembly (graph_build_stages.h).
#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/base/status_macros.h"
#include "common/graph/graph_build_stages.h"
#include "common/graph/scc.h"
#include "common/graph/transition.h"
#include "common/motion/foot_contacts.h"

namespace motiongraph::build {
namespace {

// Asks the kernel to back the (untouched) memory at [p, p + bytes) with huge
// pages: one fault per 2 MiB instead of per 4 KiB, which for the pool of a
// large graph (150 MB at 120 Hz) is a measurable share of the build on
// machines where faults are slow (virtual machines). Advice only: ignored
// where transparent huge pages are off.
void AdviseHugePages(void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = 2u << 20;
  const std::uintptr_t begin =
      (reinterpret_cast<std::uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end =
      (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHuge - 1);
  if (end > begin) {
    ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  }
#else
  (void)p, (void)bytes;
#endif
}

struct Pose2 {
  glm::vec2 xz;
  float yaw;
};

// Pose of the frame after `last` in its clip (extrapolated at the clip's
// end): where the motion continues after an edge ending at `last`.
Pose2 NextPose(const BuildState& s, int last) {
  const ClipDatabase& db = *s.db;
  const int c = db.ClipOf(last);
  const Clip& clip = db.clip(c);
  const int base = db.clip_begin(c);
  const std::vector<double>& yaw = s.clouds.root_yaw_rad;
  if (last + 1 < db.clip_end(c)) {
    const glm::vec3& p = clip.root_positions[last + 1 - base];
    return Pose2{{p.x, p.z}, static_cast<float>(yaw[last + 1])};
  }
  const glm::vec3& r = clip.root_positions[last - base];
  const glm::vec3 v =
      last > base ? r - clip.root_positions[last - 1 - base] : glm::vec3(0.0f);
  const glm::vec3 p = r + v;
  return Pose2{{p.x, p.z}, static_cast<float>(yaw[last])};
}

int NodeOf(const BuildState& s, int clip, int frame) {
  const std::vector<int>& f = s.node_frames[clip];
  return s.clip_first_node[clip] +
         static_cast<int>(std::lower_bound(f.begin(), f.end(), frame) -
                          f.begin());
}

// Splits gaps longer than `max_segment` frames evenly.
std::vector<int> SplitLongSegments(const std::vector<int>& f, int max_segment) {
  std::vector<int> split;
  for (std::size_t i = 0; i + 1 < f.size(); ++i) {
    split.push_back(f[i]);
    const int gap = f[i + 1] - f[i];
    const int pieces = (gap + max_segment - 1) / max_segment;
    for (int p = 1; p < pieces; ++p)
      split.push_back(f[i] +
                      static_cast<int>(std::lround(double(gap) * p / pieces)));
  }
  split.push_back(f.back());
  return split;
}

// The strongly connected component with the most clip frames among the
// edges in `use_edge` (-1 if none has frames), and the components in *scc.
int LargestComponent(const BuildState& s, const std::vector<char>& use_edge,
                     SccResult* scc) {
  std::vector<std::pair<int, int>> pairs;
  std::vector<int> ids;
  for (std::size_t i = 0; i < s.edges.size(); ++i) {
    if (!use_edge[i]) continue;
    pairs.emplace_back(s.edges[i].from, s.edges[i].to);
    ids.push_back(static_cast<int>(i));
  }
  *scc = StronglyConnectedComponents(static_cast<int>(s.nodes.size()), pairs);
  std::vector<std::int64_t> frames(scc->num_components, 0);
  for (int i : ids) {
    const GraphEdge& e = s.edges[i];
    if (e.kind == EdgeKind::kSegment &&
        scc->component[e.from] == scc->component[e.to]) {
      frames[scc->component[e.from]] += e.num_frames;
    }
  }
  int best = -1;
  for (int c = 0; c < scc->num_components; ++c) {
    if (frames[c] > 0 && (best < 0 || frames[c] > frames[best])) best = c;
  }
  return best;
}

// Per label: the largest component of the subgraph whose edges stay within
// clips of that label (a transition needs both its clips); keep_node gets
// their union. The caller adds the largest component overall.
void KeepPerLabel(BuildState& s, std::vector<char>& keep_node) {
  const std::vector<std::string>& labels = *s.clip_labels;
  std::vector<std::string> label_sets;
  for (const std::string& l : labels) {
    if (std::find(label_sets.begin(), label_sets.end(), l) == label_sets.end())
      label_sets.push_back(l);
  }
  for (const std::string& label : label_sets) {
    std::vector<char> use(s.edges.size(), 0);
    for (std::size_t i = 0; i < s.edges.size(); ++i) {
      const GraphEdge& e = s.edges[i];
      use[i] = labels[e.clip] == label && labels[s.nodes[e.from].clip] == label;
    }
    SccResult sub;
    const int c = LargestComponent(s, use, &sub);
    if (c < 0) {
      s.report.warnings.push_back(
          absl::StrCat("label '", label,
                       "' has no cycle of its own: its clips stay only where "
                       "they join the largest component"));
      continue;
    }
    for (std::size_t n = 0; n < s.nodes.size(); ++n)
      keep_node[n] |= sub.component[n] == c;
  }
}

}  // namespace

absl::Status PlaceNodes(BuildState& s) {
  const ClipDatabase& db = *s.db;
  // Clip start, clip end, departures (a) and arrivals (b + k).
  s.node_frames.assign(db.num_clips(), {});
  for (int c = 0; c < db.num_clips(); ++c) {
    s.node_frames[c] = {db.clip_begin(c), db.clip_end(c)};
  }
  for (const RawTransition& r : s.transitions) {
    s.node_frames[db.ClipOf(r.a)].push_back(r.a);
    s.node_frames[db.ClipOf(r.b)].push_back(r.b + s.k);
  }
  const double max_segment_s = s.options->max_segment_s;
  const int max_segment =
      max_segment_s > 0 ? std::max(1, static_cast<int>(std::lround(
                                          max_segment_s * db.frame_rate_hz())))
                        : 0;
  s.nodes.clear();
  s.clip_first_node.assign(db.num_clips() + 1, 0);
  for (int c = 0; c < db.num_clips(); ++c) {
    std::vector<int>& f = s.node_frames[c];
    std::sort(f.begin(), f.end());
    f.erase(std::unique(f.begin(), f.end()), f.end());
    if (max_segment > 0) f = SplitLongSegments(f, max_segment);
    s.clip_first_node[c] = static_cast<int>(s.nodes.size());
    for (int frame : f) s.nodes.push_back(GraphNode{c, frame});
  }
  s.clip_first_node[db.num_clips()] = static_cast<int>(s.nodes.size());
  s.report.nodes_before = static_cast<int>(s.nodes.size());
  return absl::OkStatus();
}

absl::Status ConnectEdges(BuildState& s) {
  const ClipDatabase& db = *s.db;
  s.edges.clear();
  for (int c = 0; c < db.num_clips(); ++c) {
    const std::vector<int>& f = s.node_frames[c];
    for (std::size_t i = 0; i + 1 < f.size(); ++i) {
      GraphEdge e;
      e.kind = EdgeKind::kSegment;
      e.from = s.clip_first_node[c] + static_cast<int>(i);
      e.to = e.from + 1;
      e.pool_begin = f[i];
      e.num_frames = f[i + 1] - f[i];
      e.clip = c;
      const Pose2 end = NextPose(s, f[i + 1] - 1);
      e.end_root_xz = end.xz;
      e.end_yaw_rad = end.yaw;
      s.edges.push_back(e);
    }
  }
  s.first_transition_edge = static_cast<int>(s.edges.size());
  for (std::size_t i = 0; i < s.transitions.size(); ++i) {
    const RawTransition& r = s.transitions[i];
    GraphEdge e;
    e.kind = EdgeKind::kTransition;
    e.from = NodeOf(s, db.ClipOf(r.a), r.a);
    e.to = NodeOf(s, db.ClipOf(r.b), r.b + s.k);
    e.num_frames = s.k;
    e.clip = db.ClipOf(r.b);
    // Raw index until pruning renumbers.
    e.transition = static_cast<int>(i);
    const Pose2 b_next = NextPose(s, r.b + s.k - 1);
    const glm::vec3 moved =
        r.align.Apply(glm::vec3(b_next.xz.x, 0.0f, b_next.xz.y));
    e.end_root_xz = {moved.x, moved.z};
    e.end_yaw_rad = static_cast<float>(b_next.yaw + r.align.theta_rad);
    s.edges.push_back(e);
  }
  s.report.edges_before = static_cast<int>(s.edges.size());
  return absl::OkStatus();
}

// Kovar §3.4. Without labels: keep the strongly connected component with the
// most clip frames. With labels: per label the largest component of its own
// subgraph, and their union and the largest component overall with every
// edge between kept nodes — each kept node has a way on inside its label's
// component, so the union has no dead ends, and walks can change kind where
// the data allows it; a kind without a cycle of its own is still kept where
// it connects with the rest (threshold_select.cc predicts the same).
absl::Status PruneGraph(BuildState& s) {
  std::vector<char> keep_node(s.nodes.size(), 0);
  SccResult scc;
  // Bridges (graph_bridges.cc) join no component: they are kept where both
  // their nodes are, and change nothing else.
  std::vector<char> not_bridge(s.edges.size(), 1);
  for (std::size_t i = s.first_transition_edge; i < s.edges.size(); ++i)
    not_bridge[i] = !s.transitions[i - s.first_transition_edge].bridge;
  const int keep = LargestComponent(s, not_bridge, &scc);
  s.report.dead_end_nodes = s.report.sink_nodes = 0;
  s.report.components = scc.num_components;
  const std::vector<std::string>& labels = *s.clip_labels;
  const bool several_labels =
      !labels.empty() &&
      std::any_of(labels.begin(), labels.end(),
                  [&](const std::string& l) { return l != labels[0]; });
  if (several_labels) {
    KeepPerLabel(s, keep_node);
    for (std::size_t n = 0; n < s.nodes.size() && keep >= 0; ++n)
      keep_node[n] |= scc.component[n] == keep;
  } else if (keep >= 0) {
    for (std::size_t n = 0; n < s.nodes.size(); ++n)
      keep_node[n] = scc.component[n] == keep;
  }
  s.node_map.assign(s.nodes.size(), -1);
  int kept = 0;
  for (std::size_t n = 0; n < s.nodes.size(); ++n) {
    const int c = scc.component[n];
    if (!scc.cyclic[c]) {
      ++s.report.dead_end_nodes;
    } else if (!keep_node[n]) {
      ++s.report.sink_nodes;
    }
    if (!s.options->prune || keep_node[n]) s.node_map[n] = kept++;
  }
  return absl::OkStatus();
}

// Kept edges, renumbered; kept transitions get their k blended frames
// appended to the pool (allocated once, then blended on all threads: each
// transition writes its own frames and reads only database frames).
absl::Status BlendTransitions(BuildState& s) {
  const ClipDatabase& db = *s.db;
  const int nj = db.skeleton().num_joints(), k = s.k;
  MotionGraph::Parts& parts = s.parts;
  std::vector<const RawTransition*> blend;
  for (std::size_t i = 0; i < s.edges.size(); ++i) {
    GraphEdge e = s.edges[i];
    if (s.node_map[e.from] < 0 || s.node_map[e.to] < 0) continue;
    e.from = s.node_map[e.from];
    e.to = s.node_map[e.to];
    if (e.kind == EdgeKind::kTransition) {
      const RawTransition& r = s.transitions[i - s.first_transition_edge];
      GraphTransition gt;
      gt.from_frame = r.a;
      gt.to_frame = r.b;
      gt.distance = r.distance;
      gt.rms_m = std::sqrt(r.distance / s.window_weight);
      gt.align = r.align;
      gt.bridge = r.bridge;
      gt.pool_begin = db.num_frames() + static_cast<int>(blend.size()) * k;
      e.transition = static_cast<int>(parts.transitions.size());
      e.pool_begin = gt.pool_begin;
      parts.transitions.push_back(gt);
      blend.push_back(&r);
    }
    parts.edges.push_back(e);
  }
  const std::size_t pool = db.num_frames() + blend.size() * k;
  parts.root_positions.reserve(pool);
  parts.local_rotations.reserve(pool * nj);
  AdviseHugePages(parts.local_rotations.data(), pool * nj * sizeof(glm::quat));
  parts.root_positions.resize(pool);
  parts.local_rotations.resize(pool * nj);
  for (int c = 0; c < db.num_clips(); ++c) {
    const Clip& clip = db.clip(c);
    std::copy(clip.root_positions.begin(), clip.root_positions.end(),
              parts.root_positions.begin() + db.clip_begin(c));
    std::copy(clip.local_rotations.begin(), clip.local_rotations.end(),
              parts.local_rotations.begin() +
                  static_cast<std::size_t>(db.clip_begin(c)) * nj);
  }
  const FrameArrays frames{
      std::span<const glm::vec3>(parts.root_positions.data(), db.num_frames()),
      std::span<const glm::quat>(
          parts.local_rotations.data(),
          static_cast<std::size_t>(db.num_frames()) * nj),
      nj};
  ForChunks(
      blend.size(), s.options->threads,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t t = begin; t < end; ++t) {
          const std::size_t first = db.num_frames() + t * k;
          BlendTransition(
              frames, blend[t]->a, blend[t]->b, k, blend[t]->align,
              std::span<glm::vec3>(parts.root_positions).subspan(first, k),
              std::span<glm::quat>(parts.local_rotations)
                  .subspan(first * nj, static_cast<std::size_t>(k) * nj));
        }
      });
  if (parts.edges.empty()) {
    return absl::FailedPreconditionError(absl::StrCat(
        "the largest strongly connected component has no edges: ",
        ThresholdAdvice(ThresholdInput(s), s.options->auto_threshold)));
  }
  s.report.edges_after = static_cast<int>(parts.edges.size());
  return absl::OkStatus();
}

absl::Status AssembleGraph(BuildState& s) {
  const ClipDatabase& db = *s.db;
  MotionGraph::Parts& parts = s.parts;
  for (std::size_t n = 0; n < s.nodes.size(); ++n) {
    if (s.node_map[n] >= 0) parts.nodes.push_back(s.nodes[n]);
  }
  s.report.nodes_after = static_cast<int>(parts.nodes.size());
  std::map<std::string, int> label_index;
  parts.labels.push_back("");
  label_index[""] = 0;
  for (int c = 0; c < db.num_clips(); ++c) {
    const std::string label = s.clip_labels->empty() ? "" : (*s.clip_labels)[c];
    auto [it, inserted] =
        label_index.emplace(label, static_cast<int>(parts.labels.size()));
    if (inserted) parts.labels.push_back(label);
    parts.clips.push_back(GraphClip{db.clip(c).name, it->second,
                                    db.clip_begin(c), db.clip_end(c)});
  }
  parts.skeleton = db.shared_skeleton();
  parts.frame_rate_hz = db.frame_rate_hz();
  parts.window_frames = s.k;
  parts.num_database_frames = db.num_frames();
  parts.build_info = s.build_info;
  parts.foot_contacts = DetectDatabaseContacts(db);
  MG_ASSIGN_OR_RETURN(s.graph, MotionGraph::FromParts(std::move(parts)));
  s.report.frames_kept_fraction = s.graph.FractionOfFramesKept();
  if (s.report.frames_kept_fraction < 0.5) {
    s.report.warnings.push_back(absl::StrFormat(
        "the largest strongly connected component keeps only %.0f%% of the "
        "frames: %s",
        100 * s.report.frames_kept_fraction,
        ThresholdAdvice(ThresholdInput(s), s.options->auto_threshold)));
  }
  return absl::OkStatus();
}

}  // namespace motiongraph::build
