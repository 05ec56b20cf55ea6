// The incremental search driver (see path_search.h): validate, choose the
// usable edges (usable_edges.h), then horizon after horizon search, commit a
// chunk, deliver it and decide whether the walk has ended.
#include "common/synthesis/path_search.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <queue>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "common/base/status_macros.h"
#include "common/motion/rotation.h"
#include "common/synthesis/horizon_search.h"
#include "common/synthesis/path_condition.h"
#include "common/synthesis/usable_edges.h"

namespace motiongraph {
namespace {

using internal::HorizonRequest;
using internal::HorizonSearch;
using internal::HorizonWalk;
using internal::LabelList;
using internal::State;
using internal::ThreadCpuSeconds;
using internal::UsableEdges;

constexpr double kNever = std::numeric_limits<double>::infinity();
// Past the path's length: the walk counts as coming closer to the end only
// when it gains this much (metres).
constexpr double kCloserM = 0.05;

absl::Status ValidateOptions(const SearchOptions& o) {
  namespace sp = search_parameters;
  for (const auto& [param, value] :
       {std::pair{&sp::kHorizon, o.horizon_s},
        std::pair{&sp::kFirstHorizon, o.first_horizon_s},
        std::pair{&sp::kKeepRatio, o.keep_ratio},
        std::pair{&sp::kHaltRadius, o.halt_radius_m},
        std::pair{&sp::kHaltMinFraction, o.halt_min_fraction},
        std::pair{&sp::kCostToGo, o.cost_to_go_s}}) {
    MG_RETURN_IF_ERROR(param->Check(value, param->name));
  }
  if (!(o.overshoot_m >= 0) || o.overshoot_m > 1000) {
    return absl::InvalidArgumentError(
        absl::StrCat("overshoot_m ", o.overshoot_m, ": expected [0, 1000]"));
  }
  if (!(o.min_locomotion_speed_m_s >= 0) || o.min_locomotion_speed_m_s > 10) {
    return absl::InvalidArgumentError(absl::StrCat("min_locomotion_speed_m_s ",
                                                   o.min_locomotion_speed_m_s,
                                                   ": expected [0, 10]"));
  }
  if (!(o.divergence_m >= 0) || o.divergence_m > 100) {
    return absl::InvalidArgumentError(
        absl::StrCat("divergence_m ", o.divergence_m, ": expected [0, 100]"));
  }
  if (!(o.max_off_path_s > 0) || o.max_off_path_s > 600) {
    return absl::InvalidArgumentError(absl::StrCat(
        "max_off_path_s ", o.max_off_path_s, ": expected (0, 600]"));
  }
  if (!(o.label_mismatch_m2 >= 0) || o.label_mismatch_m2 > 100) {
    return absl::InvalidArgumentError(absl::StrCat(
        "label_mismatch_m2 ", o.label_mismatch_m2, ": expected [0, 100]"));
  }
  if (!(o.min_turn_radius_m >= 0) || o.min_turn_radius_m > 10) {
    return absl::InvalidArgumentError(absl::StrCat(
        "min_turn_radius_m ", o.min_turn_radius_m, ": expected [0, 10]"));
  }
  if (o.max_expansions_per_horizon < 1 || !(o.max_cpu_s_per_horizon > 0)) {
    return absl::InvalidArgumentError("search guards must be positive");
  }
  return absl::OkStatus();
}

// The walk starts on a clip segment (not inside a blend), at any node.
std::vector<int> StartEdges(const MotionGraph& g, const HorizonSearch& hs) {
  std::vector<int> roots;
  for (std::size_t e = 0; e < g.edges().size(); ++e) {
    if (g.edges()[e].kind == EdgeKind::kSegment &&
        hs.Allowed(static_cast<int>(e)))
      roots.push_back(static_cast<int>(e));
  }
  return roots;
}

// The first edge is placed at the path's start, turned so the character's
// forward direction points along the path (its start direction, which does not
// depend on how densely the path was sampled).
State StartState(const Path& p, const EdgeTracks& t) {
  State s;
  s.pose.position_m = p.start();
  s.pose.heading_rad = AngleOf(p.TangentAt(0)) - AngleOf(t.forward);
  return s;
}

// Runs one horizon of `frames` frames with what is left of the budget; when no
// walk can make the minimum progress from here, falls back to the plain
// objective.
void RunLevel(const SearchOptions& o, const EdgeTracks& t, int frames,
              double fps, const State& state, const std::vector<int>* roots,
              const std::vector<int>* seed, double cpu_deadline_s,
              std::int64_t max_expansions, HorizonSearch& hs) {
  HorizonRequest req;
  req.start = internal::HorizonStart(state);
  req.roots = roots;
  req.seed = seed;
  req.required_progress_m = o.min_progress_m_s * frames / fps;
  req.core_only = o.min_progress_m_s > 0 && t.any_viable;
  req.cpu_deadline_s = cpu_deadline_s;
  req.horizon_frames = frames;
  req.max_expansions = std::max<std::int64_t>(1, max_expansions);
  const std::int64_t before = hs.expansions();
  hs.Run(req);
  if (!hs.found() && !hs.cancelled() && req.required_progress_m > 0) {
    req.required_progress_m = 0;
    req.core_only = false;
    req.seed = nullptr;
    req.max_expansions =
        std::max<std::int64_t>(1, max_expansions - (hs.expansions() - before));
    hs.Run(req);
  }
}

// The horizon lengths one step searches, shortest first: n frames, halved
// while the half is still at least kShallowestS long (so the shallowest is
// 0.5-1 s: a 2 s horizon gives 0.5, 1, 2 s; a 3 s one 0.73, 1.5, 3 s).
std::vector<int> DeepeningLevels(int n, double fps) {
  constexpr double kShallowestS = 0.5;
  std::vector<int> levels = {n};
  while (levels.back() / 2 >= std::max(1.0, kShallowestS * fps))
    levels.push_back(levels.back() / 2);
  std::reverse(levels.begin(), levels.end());
  return levels;
}

// The first step's levels: the shallowest and the full one of DeepeningLevels.
// The first step starts every clip at the path's start, so each level costs
// much of what the full one does, and the levels in between prime the full one
// little: without them the first chunk's median over the hard-path suite is
// 12-15% lower (both default graphs, in one process, alternating) with the
// same walks where no guard fired. A first step cut by its guard still falls
// back to an exact plan, the shallowest one (the guard test, every step at 3
// s: 1.5 / 1.5 cm on the circle / figure-eight, 1.3 / 3.0 cm with every level).
std::vector<int> FirstStepLevels(int n, double fps) {
  std::vector<int> levels = DeepeningLevels(n, fps);
  if (levels.size() > 2) levels = {levels.front(), levels.back()};
  return levels;
}

// One step of the incremental search: the best walk of n frames from `state`,
// by iterative deepening. Exact searches of growing horizons
// (DeepeningLevels), each primed with the best walk of the one before (the
// previous step's plan primes the first), share one CPU and expansion budget
// (SearchOptions' guards). Without a guard the result is the exact n-frame
// walk, as a single search would find (the shallow levels cost a few
// percent), unless no n-frame walk exists at all: then the deepest level that
// found one gives it. When a guard cuts a level short, no deeper level runs and
// the step returns the walk of the deepest level that finished (the cut level's
// best only when none did): a search cut short degrades to a shorter
// horizon's plan instead of to whatever part of the tree depth-first order had
// reached (a 3 s horizon on a 1.41 m circle, cut at 0.5 s CPU: 1.12 m RMS
// before, when its first horizon's incumbent was a greedy walk; 1.9 cm now).
// `cut` says whether a guard fired.
HorizonWalk PlanStep(const SearchOptions& o, const EdgeTracks& t,
                     const std::vector<int>& levels, double fps,
                     const State& state, const std::vector<int>* roots,
                     const std::vector<int>& planned, HorizonSearch& hs,
                     bool* cut) {
  const double deadline = ThreadCpuSeconds() + o.max_cpu_s_per_horizon;
  const std::int64_t start = hs.expansions();
  HorizonWalk best;
  std::vector<int> seed = planned;
  *cut = false;
  for (int frames : levels) {
    RunLevel(o, t, frames, fps, state, roots, seed.empty() ? nullptr : &seed,
             deadline, o.max_expansions_per_horizon - (hs.expansions() - start),
             hs);
    if (hs.cancelled()) break;
    if (hs.time_guard() || hs.expansion_guard()) {
      *cut = true;
      if (best.edges.empty()) best = hs.best();
      break;
    }
    if (hs.found()) best = hs.best();
    seed.clear();
    for (const auto& [edge, played] : best.edges) seed.push_back(edge);
  }
  return best;
}

// The walk committed so far and what decides its end.
struct Commitment {
  State state;  // where the next chunk starts; state.arc is the reference arc
  SearchResult result;
  // Reference arc minus the root's own arc (re-anchoring moves the reference;
  // the errors reported stay Kovar's, matched by the root's own arc).
  double arc_shift = 0;
  // The last committed frame: root position and reference arc (metres).
  glm::dvec2 last_root{0.0};
  double last_arc = 0;
  // Past the path's length: the root's distance to the end when it last came
  // kCloserM nearer than before, and its arc then (metres).
  double closest_m = kNever, closest_arc = kNever;
  // First frame of the current stretch farther than divergence_m from the
  // whole path (-1: on the path).
  int off_path_since = -1;
};

// Root position of frame `f` of `edge` placed at `s`.
glm::dvec2 FramePosition(const EdgeTracks& t, const State& s, int edge, int f) {
  return s.pose.position_m +
         Rotate(s.pose.heading_rad, glm::dvec2(t.local_xz[t.begin[edge] + f]));
}

// Commits whole edges of the horizon's best walk up to `keep_ratio` of its
// frames (at least one edge; a halting edge ends the walk; the edge that
// crosses the motion cap is cut there). `planned` receives the edges planned
// beyond the commit.
SearchChunk CommitChunk(const MotionGraph& g, const EdgeTracks& t,
                        const Path& p, const internal::LabelCosts& labels,
                        const HorizonWalk& best, double keep_ratio,
                        int max_frames, Commitment& c,
                        std::vector<int>& planned, bool* halted) {
  planned.clear();
  *halted = false;
  int walk_frames = 0;
  for (const auto& [edge, frames] : best.edges) walk_frames += frames;
  const int keep =
      std::max(1, static_cast<int>(std::lround(keep_ratio * walk_frames)));
  SearchChunk chunk;
  chunk.first_frame = c.result.num_frames;
  chunk.path_length_m = p.length_m();
  for (std::size_t i = 0; i < best.edges.size(); ++i) {
    const auto [edge, frames] = best.edges[i];
    const bool halts = i + 1 == best.edges.size() && best.halted;
    const GraphEdge& e = g.edges()[edge];
    const int wanted = halts ? frames : e.num_frames;
    const int room = max_frames - c.result.num_frames - chunk.num_frames;
    const PlacedEdge placed{edge, c.state.pose, std::min(wanted, room)};
    for (int f = 0; f < placed.num_frames; ++f) {
      const glm::dvec2 r = FramePosition(t, c.state, edge, f);
      const double arc = c.state.arc + t.arc[t.begin[edge] + f];
      const glm::dvec2 kovar = p.At(arc - c.arc_shift) - r;
      chunk.error_m2 += glm::dot(kovar, kovar);
      // Past the path's length the path point is its end: track how close the
      // walk has come to it.
      const double d = glm::length(p.At(arc) - r);
      if (arc >= p.length_m() &&
          (c.closest_arc == kNever || d <= c.closest_m - kCloserM)) {
        c.closest_m = d;
        c.closest_arc = arc;
      }
      c.last_root = r;
      c.last_arc = arc;
      const int want = labels.At(arc);
      if (want >= 0 && want != internal::EdgeLabel(g, edge))
        ++c.result.label_mismatch_frames;
    }
    chunk.edges.push_back(placed);
    chunk.num_frames += placed.num_frames;
    if (placed.num_frames < wanted) {
      c.state.arc += t.arc[t.begin[edge] + placed.num_frames - 1];
      break;
    }
    c.state = internal::AfterEdge(g, t, c.state, edge);
    if (halts) {
      *halted = true;
      break;
    }
    if (chunk.num_frames >= keep ||
        c.result.num_frames + chunk.num_frames >= max_frames) {
      for (std::size_t j = i + 1; j < best.edges.size(); ++j)
        planned.push_back(best.edges[j].first);
      break;
    }
  }
  chunk.arc_m = c.state.arc;
  return chunk;
}

// The arc in [lo, hi] (clamped to the path) of the path point nearest to `r`,
// and its distance (metres).
std::pair<double, double> NearestPathArc(const Path& p, glm::dvec2 r, double lo,
                                         double hi) {
  const auto pts = p.points();
  const double h = p.spacing_m();
  const std::size_t last = pts.size() - 1;
  const std::size_t i0 = static_cast<std::size_t>(
      std::clamp(std::floor(lo / h), 0.0, static_cast<double>(last)));
  const std::size_t i1 = static_cast<std::size_t>(
      std::clamp(std::ceil(hi / h), 0.0, static_cast<double>(last)));
  std::pair<double, double> best{std::clamp(lo, 0.0, p.length_m()), kNever};
  for (std::size_t i = i0; i <= i1; ++i) {
    const glm::dvec2 a = pts[i];
    const glm::dvec2 ab = i < last ? pts[i + 1] - a : glm::dvec2(0.0);
    const double len2 = glm::dot(ab, ab);
    const double u =
        len2 > 0 ? std::clamp(glm::dot(r - a, ab) / len2, 0.0, 1.0) : 0.0;
    const double d = glm::length(r - (a + u * ab));
    if (d < best.second) {
      const double step = i + 1 == last ? p.length_m() - i * h : h;
      best = {std::min(p.length_m(), i * h + u * step), d};
    }
  }
  return best;
}

// Divergence (SearchOptions::divergence_m): when the last committed frame is
// that far from its path point the arc-length reference has run away from the
// walk, and it is re-anchored at the nearest path point; a walk that stays that
// far from the whole path for max_off_path_s has diverged. Returns true then.
bool CheckDivergence(const Path& p, const SearchOptions& o, double fps,
                     Commitment& c) {
  if (!(o.divergence_m > 0) || c.result.num_frames == 0) return false;
  if (glm::length(c.last_root - p.At(c.last_arc)) <= o.divergence_m) {
    c.off_path_since = -1;
    return false;
  }
  // Behind: the reference usually runs ahead of a walk in trouble.
  constexpr double kBehindM = 5.0, kAheadM = 2.0;
  const double arc = NearestPathArc(p, c.last_root, c.last_arc - kBehindM,
                                    c.last_arc + kAheadM)
                         .first;
  c.state.arc += arc - c.last_arc;
  c.arc_shift += arc - c.last_arc;
  ++c.result.reanchors;
  const double off = NearestPathArc(p, c.last_root, 0, p.length_m()).second;
  if (off <= o.divergence_m) {
    c.off_path_since = -1;
    return false;
  }
  if (c.off_path_since < 0) c.off_path_since = c.result.num_frames;
  return (c.result.num_frames - c.off_path_since) / fps >= o.max_off_path_s;
}

// Where the last committed frame stands (the state is one frame on), metres
// from the path's end.
double EndDistance(const EdgeTracks& t, const Path& p, const Walk& walk) {
  if (walk.edges.empty()) return glm::length(p.start() - p.end());
  const PlacedEdge& last = walk.edges.back();
  const glm::dvec2 r =
      last.pose.position_m +
      Rotate(last.pose.heading_rad,
             glm::dvec2(t.local_xz[t.begin[last.edge] + last.num_frames - 1]));
  return glm::length(r - p.end());
}

// For the label with index `label`: per node, the fewest frames a walk from
// it plays before its first frame of that label (LabelCosts::
// frames_to_label), by Dijkstra over the reversed graph from every edge that
// plays it (an edge plays its clip's label from its first frame).
std::vector<int> FramesToLabel(const MotionGraph& g, int label) {
  const int nodes = static_cast<int>(g.nodes().size());
  std::vector<int> dist(nodes, internal::LabelCosts::kUnreachable);
  std::vector<std::vector<int>> into(nodes);
  using Item = std::pair<int, int>;  // (frames, node)
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  for (int e = 0; e < static_cast<int>(g.edges().size()); ++e) {
    const GraphEdge& edge = g.edges()[e];
    if (internal::EdgeLabel(g, e) == label) {
      if (dist[edge.from] != 0) open.push({0, edge.from});
      dist[edge.from] = 0;
    } else {
      into[edge.to].push_back(e);
    }
  }
  while (!open.empty()) {
    const auto [d, v] = open.top();
    open.pop();
    if (d > dist[v]) continue;
    for (int e : into[v]) {
      const GraphEdge& edge = g.edges()[e];
      const int through = d + edge.num_frames;
      if (through < dist[edge.from]) {
        dist[edge.from] = through;
        open.push({through, edge.from});
      }
    }
  }
  return dist;
}

// SearchOptions::path_labels carried over to the followed path `p`: each
// stretch's ends are the points of the drawn path at its arcs, found on `p`
// near the same share of its length; the label wanted per centimetre.
absl::StatusOr<internal::LabelCosts> PlanLabels(const MotionGraph& g,
                                                const Path& drawn,
                                                const Path& p,
                                                const SearchOptions& o) {
  internal::LabelCosts costs;
  if (o.path_labels.empty()) return costs;
  costs.mismatch_m2 = o.label_mismatch_m2;
  costs.wanted.assign(
      static_cast<std::size_t>(p.length_m() / internal::LabelCosts::kStepM) + 1,
      -1);
  const double scale = p.length_m() / drawn.length_m();
  auto on_followed = [&](double s) {
    constexpr double kWindowM = 1.0;
    return NearestPathArc(p, drawn.At(s), s * scale - kWindowM,
                          s * scale + kWindowM)
        .first;
  };
  for (const PathLabel& l : o.path_labels) {
    // Arcs measured along a file's polyline may exceed the resampled path's
    // length slightly (its smooth parts are interpolated): 1% + 1 cm slack.
    if (!(l.from_m >= 0 && l.to_m > l.from_m &&
          l.to_m <= drawn.length_m() * 1.01 + 0.01)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "path label '", l.label, "' covers [", l.from_m, ", ", l.to_m,
          ") m: expected a non-empty stretch of the drawn path's ",
          drawn.length_m(), " m"));
    }
    const auto it = std::find(g.labels().begin(), g.labels().end(), l.label);
    if (l.label.empty() || it == g.labels().end()) {
      return absl::InvalidArgumentError(
          absl::StrCat("path label '", l.label,
                       "' is not in the graph (it has: ", LabelList(g), ")"));
    }
    const double a = on_followed(std::min(l.from_m, drawn.length_m())),
                 b = on_followed(std::min(l.to_m, drawn.length_m()));
    const std::size_t i0 =
        static_cast<std::size_t>(a / internal::LabelCosts::kStepM);
    const std::size_t i1 = std::min(
        costs.wanted.size(),
        static_cast<std::size_t>(std::ceil(b / internal::LabelCosts::kStepM)));
    for (std::size_t i = i0; i < i1; ++i)
      costs.wanted[i] = static_cast<std::int16_t>(it - g.labels().begin());
  }
  // For the search's bound on mismatches to come: where each run of wanted
  // labels ends, and how far every node is from each label asked for.
  costs.same_until_m.assign(costs.wanted.size(),
                            std::numeric_limits<double>::infinity());
  for (std::size_t i = costs.wanted.size(); i-- > 1;) {
    costs.same_until_m[i - 1] = costs.wanted[i - 1] == costs.wanted[i]
                                    ? costs.same_until_m[i]
                                    : i * internal::LabelCosts::kStepM;
  }
  costs.frames_to_label.resize(g.labels().size());
  for (std::size_t i = 0; i < costs.wanted.size(); ++i) {
    const int want = costs.wanted[i];
    if (want >= 0 && costs.frames_to_label[want].empty())
      costs.frames_to_label[want] = FramesToLabel(g, want);
  }
  return costs;
}

}  // namespace

std::vector<double> WalkDeviations(const MotionGraph& g, const EdgeTracks& t,
                                   const Path& p, const Walk& walk) {
  std::vector<double> out;
  out.reserve(walk.num_frames());
  State s;
  for (const PlacedEdge& pe : walk.edges) {
    s.pose = pe.pose;
    for (int i = 0; i < pe.num_frames; ++i) {
      const glm::dvec2 d = FramePosition(t, s, pe.edge, i) -
                           p.At(s.arc + t.arc[t.begin[pe.edge] + i]);
      out.push_back(glm::dot(d, d));
    }
    s.arc += t.end_arc[pe.edge];
  }
  (void)g;
  return out;
}

absl::StatusOr<SearchResult> SearchPath(
    const MotionGraph& g, const EdgeTracks& t, const Path& drawn,
    const SearchOptions& o,
    const std::function<bool(const SearchChunk&)>& on_chunk) {
  if (g.edges().empty())
    return absl::FailedPreconditionError("the graph has no edges");
  if (absl::Status s = ValidateOptions(o); !s.ok()) return s;
  // Its start within the halt radius of its end, a path would be "reached"
  // a few frames in: say so rather than report success (a newcomer's path in
  // kilometres came back REACHED_END with 3 frames).
  if (drawn.length_m() < o.halt_radius_m) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "path is %.3g m long, shorter than halt_radius_m (%.3g m): the walk "
        "would end where it starts; draw a longer path (are its points in "
        "another unit, e.g. kilometres?)",
        drawn.length_m(), o.halt_radius_m));
  }
  const double cpu0 = ThreadCpuSeconds();
  Commitment c;
  c.result.followed_path = WalkablePath(drawn, o.min_turn_radius_m);
  const Path& p = c.result.followed_path;
  const double fps = g.frame_rate_hz();
  const int n = std::max(1, static_cast<int>(std::lround(o.horizon_s * fps)));
  const double max_motion_s =
      o.max_motion_s > 0 ? o.max_motion_s : 3.0 + 3.0 * p.length_m() / 0.5;
  const int max_frames = static_cast<int>(std::ceil(max_motion_s * fps));
  MG_ASSIGN_OR_RETURN(std::vector<std::uint8_t> allowed, UsableEdges(g, o));
  MG_ASSIGN_OR_RETURN(internal::LabelCosts labels, PlanLabels(g, drawn, p, o));
  HorizonSearch hs(g, t, p, o, n, std::move(allowed), std::move(labels));
  const std::vector<int> roots = StartEdges(g, hs);
  const std::vector<int> levels =
      o.exhaustive ? std::vector<int>{n} : DeepeningLevels(n, fps);
  // The first step looks first_horizon_s ahead (SearchOptions).
  const int n_first = std::min(
      n, std::max(1, static_cast<int>(std::lround(o.first_horizon_s * fps))));
  const std::vector<int> first_levels =
      o.exhaustive ? std::vector<int>{n_first} : FirstStepLevels(n_first, fps);
  c.state = StartState(p, t);
  std::vector<int> planned;  // edges the last horizon planned after its commit
  SearchResult& result = c.result;
  while (true) {
    const bool first = result.horizons == 0;
    bool cut = false;
    const HorizonWalk best =
        PlanStep(o, t, first ? first_levels : levels, fps, c.state,
                 first ? &roots : nullptr, planned, hs, &cut);
    ++result.horizons;
    result.expansions = hs.expansions();
    result.time_guard |= cut && hs.time_guard();
    result.expansion_guard |= cut && hs.expansion_guard();
    if (hs.cancelled()) {
      result.cancelled = true;
      break;
    }
    if (best.edges.empty())
      return absl::InternalError("horizon search found no walk");
    bool halted = false;
    SearchChunk chunk = CommitChunk(g, t, p, hs.labels(), best, o.keep_ratio,
                                    max_frames, c, planned, &halted);
    result.num_frames += chunk.num_frames;
    result.total_error_m2 += chunk.error_m2;
    result.walk.edges.insert(result.walk.edges.end(), chunk.edges.begin(),
                             chunk.edges.end());
    const bool capped = !halted && result.num_frames >= max_frames;
    const bool overshot =
        !halted && !capped && o.overshoot_m > 0 && c.closest_arc != kNever &&
        c.state.arc >= c.closest_arc + o.overshoot_m + 2 * kPi * c.closest_m;
    const bool diverged =
        !halted && !capped && !overshot && CheckDivergence(p, o, fps, c);
    chunk.final = halted || capped || overshot || diverged;
    if (first) {
      result.first_chunk_cpu_s = ThreadCpuSeconds() - cpu0;
      result.first_chunk_expansions = result.expansions;
    }
    if (on_chunk && !on_chunk(chunk)) {
      result.cancelled = true;
      break;
    }
    result.halted = halted;
    result.motion_cap = capped;
    result.overshoot = overshot;
    result.diverged = diverged;
    if (chunk.final) break;
  }
  result.end_distance_m = EndDistance(t, p, result.walk);
  result.cpu_s = ThreadCpuSeconds() - cpu0;
  return result;
}

}  // namespace motiongraph
