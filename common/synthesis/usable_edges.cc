// Which edges a path search may use, and which motion kinds lead to which
// (see usable_edges.h).
#include "common/synthesis/usable_edges.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "common/base/status_macros.h"
#include "common/graph/scc.h"

namespace motiongraph {
namespace internal {

// The labels a search may ask for, quoted, for a message; the empty label
// of clips that have none (ones the labels file or the automatic labelling
// left out) cannot be asked for and is not listed ("none" if nothing is).
std::string LabelList(const MotionGraph& g) {
  std::vector<std::string> named;
  for (const std::string& l : g.labels()) {
    if (!l.empty()) named.push_back(absl::StrCat("'", l, "'"));
  }
  return named.empty() ? "none" : absl::StrJoin(named, ", ");
}

}  // namespace internal
namespace {

using internal::LabelList;

// Per label: whether `labels` asks for it (all when `labels` is empty).
// InvalidArgument names a label the graph does not have.
absl::StatusOr<std::vector<std::uint8_t>> WantedLabels(
    const MotionGraph& g, const std::vector<std::string>& labels) {
  std::vector<std::uint8_t> ok(g.labels().size(), labels.empty() ? 1 : 0);
  for (const std::string& want : labels) {
    if (want.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("a label is empty; the graph has: ", LabelList(g)));
    }
    const auto it = std::find(g.labels().begin(), g.labels().end(), want);
    if (it == g.labels().end()) {
      return absl::InvalidArgumentError(
          absl::StrCat("label '", want,
                       "' is not in the graph (it has: ", LabelList(g), ")"));
    }
    ok[it - g.labels().begin()] = 1;
  }
  return ok;
}

// Per node: whether the root moves at least `min_speed` there (net
// displacement over 0.5 s centred on the node's frame, within its clip).
std::vector<std::uint8_t> LocomotionNodes(const MotionGraph& g,
                                          double min_speed) {
  const auto root = g.root_positions();
  const int half =
      std::max(1, static_cast<int>(std::lround(0.25 * g.frame_rate_hz())));
  std::vector<std::uint8_t> out(g.nodes().size(), 1);
  if (!(min_speed > 0)) return out;
  for (std::size_t n = 0; n < g.nodes().size(); ++n) {
    const GraphClip& c = g.clips()[g.nodes()[n].clip];
    const int f = std::clamp(g.nodes()[n].frame, c.begin, c.end - 1);
    const int a = std::max(c.begin, f - half),
              b = std::min(c.end - 1, f + half);
    const double dist =
        glm::length(glm::dvec2(root[b].x - root[a].x, root[b].z - root[a].z));
    out[n] = b > a && dist >= min_speed * (b - a) / g.frame_rate_hz();
  }
  return out;
}

// The largest strongly connected component (by segment frames) of the edges
// `use` admits, bridges never (GraphTransition::bridge), as one flag per edge;
// empty when there is none.
std::vector<std::uint8_t> LargestComponentEdges(
    const MotionGraph& g, const std::function<bool(const GraphEdge&)>& use) {
  const auto edges = g.edges();
  std::vector<FramedEdge> framed;
  std::vector<int> ids;
  for (std::size_t e = 0; e < edges.size(); ++e) {
    if (g.IsBridge(edges[e]) || !use(edges[e])) continue;
    framed.push_back(
        {edges[e].from, edges[e].to,
         edges[e].kind == EdgeKind::kSegment ? edges[e].num_frames : 0});
    ids.push_back(static_cast<int>(e));
  }
  const LargestComponent big =
      LargestComponentByFrames(static_cast<int>(g.nodes().size()), framed);
  if (big.component < 0) return {};
  std::vector<std::uint8_t> allowed(edges.size(), 0);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (big.scc.component[framed[i].from] == big.component &&
        big.scc.component[framed[i].to] == big.component)
      allowed[ids[i]] = 1;
  }
  return allowed;
}

// `allowed` (empty: every edge) with the graph's bridges taken out; empty
// still when the graph has none.
std::vector<std::uint8_t> WithoutBridges(const MotionGraph& g,
                                         std::vector<std::uint8_t> allowed) {
  const auto edges = g.edges();
  if (std::none_of(edges.begin(), edges.end(),
                   [&](const GraphEdge& e) { return g.IsBridge(e); }))
    return allowed;
  if (allowed.empty()) allowed.assign(edges.size(), 1);
  for (std::size_t e = 0; e < edges.size(); ++e) {
    if (g.IsBridge(edges[e])) allowed[e] = 0;
  }
  return allowed;
}

// Whether both clips of `e` carry a label `label_ok` admits (a segment has
// one clip; a transition leaves one and enters another).
bool Labelled(const MotionGraph& g, const std::vector<std::uint8_t>& label_ok,
              const GraphEdge& e) {
  auto clip_ok = [&](int clip) { return label_ok[g.clips()[clip].label] != 0; };
  return clip_ok(e.clip) &&
         (e.kind != EdgeKind::kTransition || clip_ok(g.nodes()[e.from].clip));
}

// The locomotion core within `allowed` (empty: every edge): the largest
// strongly connected component of the edges between moving nodes.
std::vector<std::uint8_t> LocomotionCore(
    const MotionGraph& g, const std::vector<std::uint8_t>& moving,
    const std::vector<std::uint8_t>& allowed) {
  return LargestComponentEdges(g, [&](const GraphEdge& e) {
    const int id = static_cast<int>(&e - g.edges().data());
    return (allowed.empty() || allowed[id]) && moving[e.from] && moving[e.to];
  });
}

// The locomotion core of one kind (clips labelled `kind`); empty for none.
std::vector<std::uint8_t> KindCore(const MotionGraph& g,
                                   const std::vector<std::uint8_t>& moving,
                                   const std::string& kind) {
  absl::StatusOr<std::vector<std::uint8_t>> label_ok = WantedLabels(g, {kind});
  if (!label_ok.ok()) return {};  // PlanLabels names it.
  std::vector<std::uint8_t> labelled(g.edges().size(), 0);
  for (std::size_t e = 0; e < labelled.size(); ++e)
    labelled[e] = Labelled(g, *label_ok, g.edges()[e]);
  return LocomotionCore(g, moving, labelled);
}

// The cores `core` (the graph-wide one) and `kinds` (each kind's, as flags per
// edge, empty for none) joined, with every edge between moving nodes of two
// of them, bridges included: the edges a search with path labels may use.
std::vector<std::uint8_t> JoinCores(
    const MotionGraph& g, const std::vector<std::uint8_t>& moving,
    std::vector<std::uint8_t> core,
    const std::vector<std::vector<std::uint8_t>>& kinds) {
  std::vector<std::uint8_t> in_core(g.nodes().size(), 0);
  auto add = [&](const std::vector<std::uint8_t>& edges) {
    for (std::size_t e = 0; e < edges.size(); ++e) {
      if (!edges[e]) continue;
      core[e] = 1;
      in_core[g.edges()[e].from] = in_core[g.edges()[e].to] = 1;
    }
  };
  const std::vector<std::uint8_t> whole = core;
  add(whole);
  for (const std::vector<std::uint8_t>& k : kinds) add(k);
  for (std::size_t e = 0; e < core.size(); ++e) {
    const GraphEdge& edge = g.edges()[e];
    if (in_core[edge.from] && in_core[edge.to] && moving[edge.from] &&
        moving[edge.to])
      core[e] = 1;
  }
  return core;
}

// The nodes of the edges flagged in `edges`.
std::vector<std::uint8_t> NodesOf(const MotionGraph& g,
                                  const std::vector<std::uint8_t>& edges) {
  std::vector<std::uint8_t> nodes(g.nodes().size(), 0);
  for (std::size_t e = 0; e < edges.size(); ++e) {
    if (edges[e]) nodes[g.edges()[e].from] = nodes[g.edges()[e].to] = 1;
  }
  return nodes;
}

// Whether a walk from a node of `from` reaches a node of `to` over the edges
// flagged in `usable`.
bool Reaches(const MotionGraph& g, const std::vector<std::uint8_t>& usable,
             std::vector<std::uint8_t> from,
             const std::vector<std::uint8_t>& to) {
  std::vector<int> open;
  for (std::size_t n = 0; n < from.size(); ++n) {
    if (!from[n]) continue;
    if (to[n]) return true;
    open.push_back(static_cast<int>(n));
  }
  while (!open.empty()) {
    const int n = open.back();
    open.pop_back();
    for (int e : g.out_edges(n)) {
      const int next = g.edges()[e].to;
      if (!usable[e] || from[next]) continue;
      if (to[next]) return true;
      from[next] = 1;
      open.push_back(next);
    }
  }
  return false;
}

// With path labels ("walk here, run there") and no SearchOptions::labels: the
// graph-wide core, the core of each kind asked for, and the edges between
// them. On `walk-run` the graph-wide core is the walks (no edge leads from
// them into its runs, nor back), so without this a stretch asking to run was
// walked with every frame a mismatch. Each core is strongly connected and an
// edge between cores enters another, so every walk can still go on forever.
// A kind asked for before a stretch of another kind joins only if a walk can
// get back from it to the graph-wide core: entered for a short first stretch,
// a core with no way out kept the rest of the path unserved (run 2 m then
// walk 28 m on `walk-run`: all of it run, 290 of 317 frames mismatched).
std::vector<std::uint8_t> AddPathLabelCores(
    const MotionGraph& g, const SearchOptions& o,
    const std::vector<std::uint8_t>& moving, std::vector<std::uint8_t> core) {
  std::vector<PathLabel> stretches = o.path_labels;
  std::stable_sort(stretches.begin(), stretches.end(),
                   [](const PathLabel& a, const PathLabel& b) {
                     return a.from_m < b.from_m;
                   });
  std::vector<std::string> kinds;
  for (const PathLabel& l : stretches) {
    if (std::find(kinds.begin(), kinds.end(), l.label) == kinds.end())
      kinds.push_back(l.label);
  }
  // Whether every stretch from the kind's first one on asks for it.
  auto to_the_end = [&](const std::string& kind) {
    auto first =
        std::find_if(stretches.begin(), stretches.end(),
                     [&](const PathLabel& l) { return l.label == kind; });
    return std::all_of(first, stretches.end(),
                       [&](const PathLabel& l) { return l.label == kind; });
  };
  std::vector<std::vector<std::uint8_t>> cores;
  for (const std::string& k : kinds) cores.push_back(KindCore(g, moving, k));
  const std::vector<std::uint8_t> whole_nodes = NodesOf(g, core);
  // Drop the kinds a walk could not leave, until none is left to drop (a
  // kind's way back may have led through one dropped).
  for (bool dropped = true; dropped;) {
    dropped = false;
    const std::vector<std::uint8_t> joined = JoinCores(g, moving, core, cores);
    for (std::size_t k = 0; k < kinds.size(); ++k) {
      if (cores[k].empty() || to_the_end(kinds[k])) continue;
      if (!Reaches(g, joined, NodesOf(g, cores[k]), whole_nodes)) {
        cores[k].clear();
        dropped = true;
      }
    }
  }
  return JoinCores(g, moving, std::move(core), cores);
}

}  // namespace

namespace internal {

// The edges a walk may use, one flag per edge: with labels, both clips of the
// edge carry one of them (Kovar's per-label pruning); then, of those, the
// locomotion core (SearchOptions::min_locomotion_speed_m_s) — each time the
// largest strongly connected component, so any walk can go on forever. With
// path labels and no labels, also the cores of the kinds they ask for
// (AddPathLabelCores).
absl::StatusOr<std::vector<std::uint8_t>> UsableEdges(const MotionGraph& g,
                                                      const SearchOptions& o) {
  MG_ASSIGN_OR_RETURN(const std::vector<std::uint8_t> label_ok,
                      WantedLabels(g, o.labels));
  std::vector<std::uint8_t> allowed;
  if (!o.labels.empty()) {
    allowed = LargestComponentEdges(
        g, [&](const GraphEdge& e) { return Labelled(g, label_ok, e); });
    if (allowed.empty()) {
      return absl::FailedPreconditionError(
          absl::StrCat("no cycle of motion uses only the labels ",
                       absl::StrJoin(o.labels, ", ")));
    }
  }
  const std::vector<std::uint8_t> moving =
      LocomotionNodes(g, o.min_locomotion_speed_m_s);
  std::vector<std::uint8_t> core = LocomotionCore(g, moving, allowed);
  // No locomotion (or none within the labels): use what the labels allow,
  // bridges between kinds never (they join no locomotion core either).
  if (core.empty()) return WithoutBridges(g, std::move(allowed));
  if (o.labels.empty() && !o.path_labels.empty())
    return AddPathLabelCores(g, o, moving, std::move(core));
  return core;
}

}  // namespace internal

std::vector<KindReach> KindConnections(const MotionGraph& g,
                                       double min_locomotion_speed_m_s) {
  const std::vector<std::uint8_t> moving =
      LocomotionNodes(g, min_locomotion_speed_m_s);
  // The kinds clips carry that have a core.
  std::vector<std::string> kinds;
  std::vector<std::vector<std::uint8_t>> cores;
  for (const std::string& kind : CarriedLabels(g)) {
    std::vector<std::uint8_t> core = KindCore(g, moving, kind);
    if (core.empty()) continue;
    kinds.push_back(kind);
    cores.push_back(std::move(core));
  }
  const std::vector<std::uint8_t> whole = LocomotionCore(g, moving, {});
  std::vector<KindReach> out;
  for (std::size_t a = 0; a < kinds.size(); ++a) {
    for (std::size_t b = 0; b < kinds.size(); ++b) {
      if (a == b) continue;
      // What a search asked for kind a then kind b may use.
      const std::vector<std::uint8_t> usable =
          JoinCores(g, moving, whole, {cores[a], cores[b]});
      out.push_back(KindReach{
          kinds[a], kinds[b],
          Reaches(g, usable, NodesOf(g, cores[a]), NodesOf(g, cores[b]))});
    }
  }
  return out;
}

}  // namespace motiongraph
