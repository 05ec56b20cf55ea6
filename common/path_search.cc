// Incremental branch and bound over graph walks (see path_search.h).
#include "common/path_search.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "common/scc.h"

namespace motiongraph {
namespace {

double ThreadCpuSeconds() {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

// Where a partial walk stands before its next edge.
struct State {
  int node = -1;     // -1: the start, before any edge
  PlanarPose pose;   // placement of the next edge
  double arc = 0;    // root arc length at the next frame
  int frames = 0;    // frames used in this horizon
  double error = 0;  // accumulated error in this horizon
  // cos and sin of pose.heading_rad, carried along so the search loop needs no
  // trigonometry (headings advance by angle addition).
  double cos_h = 1, sin_h = 0;
};

struct Child {
  int edge;
  int frames;  // frames of the edge inside the horizon (up to the halt)
  double error;
  bool halted;
  double order;     // mean error per frame: the exploration order
  double last_arc;  // root arc length at the child's last evaluated frame
};

// One DFS level: a state and its (sorted) children in the shared child stack.
struct Level {
  State state;
  std::size_t child_begin;
  std::size_t child_end;
  std::size_t next;
  int via_edge;  // edge that led here (-1 at the root)
  int via_frames;
};

class HorizonSearch {
 public:
  HorizonSearch(const MotionGraph& g, const EdgeTracks& t, const Path& p,
                const SearchOptions& o, int horizon)
      : g_(g),
        t_(t),
        p_(p),
        o_(o),
        n_(horizon),
        halt_arc_(o.halt_min_fraction * p.length_m()),
        halt_r2_(o.halt_radius_m * o.halt_radius_m),
        end_(p.end()) {
    cos_dh_.reserve(g.edges().size());
    sin_dh_.reserve(g.edges().size());
    for (const GraphEdge& e : g.edges()) {
      cos_dh_.push_back(std::cos(e.dheading_rad));
      sin_dh_.push_back(std::sin(e.dheading_rad));
    }
  }

  // Evaluates `edge` placed at `s` (at most `budget` frames). Stops early,
  // returning false, once the state's error plus the edge's reaches `bound`.
  bool Evaluate(int edge, const State& s, int budget, double bound,
                Child* out) const {
    const GraphEdge& e = g_.edges()[edge];
    const int begin = t_.begin[edge];
    const int frames = std::min(e.num_frames, budget);
    const double c = s.cos_h, sn = s.sin_h;
    const double px = s.pose.position_m.x, pz = s.pose.position_m.y;
    double err = 0;
    for (int i = 0; i < frames; ++i) {
      const glm::vec2 l = t_.local_xz[begin + i];
      const double x = px + l.x * c + l.y * sn;
      const double z = pz - l.x * sn + l.y * c;
      const double arc = s.arc + t_.arc[begin + i];
      const glm::dvec2 q = p_.At(arc);
      const double dx = x - q.x, dz = z - q.y;
      err += dx * dx + dz * dz;
      if (s.error + err >= bound) return false;
      if (arc >= halt_arc_) {
        const double ex = x - end_.x, ez = z - end_.y;
        if (ex * ex + ez * ez <= halt_r2_) {
          *out = Child{edge, i + 1, err, true, err / (i + 1), arc};
          return true;
        }
      }
    }
    *out = Child{edge,
                 frames,
                 err,
                 false,
                 err / std::max(1, frames),
                 s.arc + (frames > 0 ? t_.arc[begin + frames - 1] : 0.0f)};
    return true;
  }

  // Most arc length `frames` more frames can cover from `node` (exact up to
  // the tracks' look-ahead, then bounded by the largest step).
  double BestProgress(int frames, int node) const {
    if (frames <= 0) return 0.0;
    const int t = std::min(frames, t_.progress_frames);
    return t_.max_progress(t, node) + (frames - t) * t_.max_step_m;
  }

  State Next(const State& s, const Child& c) const {
    const GraphEdge& e = g_.edges()[c.edge];
    State n;
    n.node = e.to;
    // Advance(e, s.pose) without trigonometry: rotate the edge's displacement
    // by the heading and add the heading change by angle addition.
    const double dx = e.dx_m, dz = e.dz_m;
    n.pose.position_m =
        s.pose.position_m +
        glm::dvec2(dx * s.cos_h + dz * s.sin_h, -dx * s.sin_h + dz * s.cos_h);
    n.pose.heading_rad = s.pose.heading_rad + e.dheading_rad;
    const double cd = cos_dh_[c.edge], sd = sin_dh_[c.edge];
    n.cos_h = s.cos_h * cd - s.sin_h * sd;
    n.sin_h = s.sin_h * cd + s.cos_h * sd;
    n.arc = s.arc + t_.end_arc[c.edge];
    n.frames = s.frames + c.frames;
    n.error = s.error + c.error;
    return n;
  }

  // Children of `s` that can still beat `bound`, appended to children_ in
  // exploration order.
  void Expand(const State& s, const std::vector<int>* roots) {
    const std::size_t first = children_.size();
    const int budget = n_ - s.frames;
    const double bound =
        o_.exhaustive ? std::numeric_limits<double>::infinity() : best_;
    auto consider = [&](int edge, const State& from) {
      // Stay in the locomotion core: never walk into a spot the character
      // cannot keep moving from (see EdgeTracks::viable).
      if (core_only_ && !t_.viable[g_.edges()[edge].to]) return;
      if (!allowed_.empty() && !allowed_[edge]) return;
      Child c;
      if (Evaluate(edge, from, budget, bound, &c)) children_.push_back(c);
    };
    if (roots != nullptr) {
      for (int e : *roots) consider(e, s);
    } else {
      for (int e : g_.out_edges(s.node)) consider(e, s);
    }
    std::sort(children_.begin() + first, children_.end(),
              [](const Child& a, const Child& b) {
                return a.order != b.order ? a.order < b.order : a.edge < b.edge;
              });
  }

  // Runs the search from `start`. `roots` (first horizon only) lists candidate
  // first edges, all placed at the start pose.
  // Primes the incumbent with a complete walk: `seed` (edges the previous
  // horizon planned beyond what it committed), extended greedily by the child
  // with the lowest mean error until the horizon is full or the walk halts.
  // Any complete feasible walk is a valid upper bound, so the search stays
  // exact; a good one lets it cut from the first step.
  void Prime(const State& start, const std::vector<int>& seed) {
    State s = start;
    std::vector<std::pair<int, int>> walk;
    const double inf = std::numeric_limits<double>::infinity();
    auto allowed = [&](int edge) {
      return (!core_only_ || t_.viable[g_.edges()[edge].to]) &&
             (allowed_.empty() || allowed_[edge]);
    };
    std::size_t next_seed = 0;
    while (true) {
      Child best{-1, 0, inf, false, inf, 0};
      if (next_seed < seed.size()) {
        const int e = seed[next_seed++];
        if ((s.node >= 0 && g_.edges()[e].from != s.node) || !allowed(e) ||
            !Evaluate(e, s, n_ - s.frames, inf, &best)) {
          return;  // The seed does not fit (should not happen): no priming.
        }
      } else {
        for (int e : g_.out_edges(s.node)) {
          Child c;
          if (allowed(e) && Evaluate(e, s, n_ - s.frames, inf, &c) &&
              c.order < best.order)
            best = c;
        }
        if (best.edge < 0) return;
      }
      walk.emplace_back(best.edge, best.frames);
      if (best.halted || s.frames + best.frames >= n_) {
        const double err = s.error + best.error;
        const bool progressed =
            best.halted || best.last_arc - start.arc >= required_progress_;
        if (progressed && err < best_) {
          best_ = err;
          best_edges_ = walk;
          best_halted_ = best.halted;
        }
        return;
      }
      s = Next(s, best);
    }
  }

  void Run(const State& start, const std::vector<int>* roots,
           double cpu_deadline, const std::vector<int>& seed = {}) {
    best_ = std::numeric_limits<double>::infinity();
    best_edges_.clear();
    start_arc_ = start.arc;
    if (!o_.exhaustive && roots == nullptr) Prime(start, seed);
    children_.clear();
    levels_.clear();
    levels_.push_back(Level{start, 0, 0, 0, -1, 0});
    Expand(start, roots);
    levels_.back().child_end = children_.size();
    if (!o_.exhaustive && roots != nullptr) {
      // First horizon: prime from the most promising start edges.
      const std::size_t count = std::min<std::size_t>(4, children_.size());
      std::vector<int> firsts;
      for (std::size_t i = 0; i < count; ++i)
        firsts.push_back(children_[i].edge);
      for (int e : firsts) Prime(start, {e});
    }
    while (!levels_.empty()) {
      Level& top = levels_.back();
      if (top.next == top.child_end) {
        children_.resize(top.child_begin);
        levels_.pop_back();
        continue;
      }
      const Child c = children_[top.next++];
      const double err = top.state.error + c.error;
      if (!o_.exhaustive && err >= best_) continue;
      if (c.halted || top.state.frames + c.frames >= n_) {
        // A complete walk must have made the minimum progress (or reached the
        // end).
        if (!c.halted && c.last_arc - start_arc_ < required_progress_) continue;
        if (err < best_) {
          best_ = err;
          best_edges_.clear();
          for (std::size_t i = 1; i < levels_.size(); ++i) {
            best_edges_.push_back({levels_[i].via_edge, levels_[i].via_frames});
          }
          best_edges_.push_back({c.edge, c.frames});
          best_halted_ = c.halted;
        }
        continue;
      }
      if (++expansions_ % 1024 == 0) {
        if (o_.cancel != nullptr &&
            o_.cancel->load(std::memory_order_relaxed)) {
          cancelled_ = true;
          return;
        }
        if (ThreadCpuSeconds() > cpu_deadline && !best_edges_.empty()) {
          time_guard_ = true;
          return;
        }
      }
      if (expansions_ - start_expansions_ >= o_.max_expansions_per_horizon &&
          !best_edges_.empty()) {
        expansion_guard_ = true;
        return;
      }
      const State next = Next(top.state, c);
      // Infeasible: no continuation from here can make the required progress.
      if (required_progress_ > 0 &&
          next.arc + BestProgress(n_ - next.frames, next.node) - start_arc_ <
              required_progress_) {
        continue;
      }
      const std::size_t child_begin = children_.size();
      levels_.push_back(
          Level{next, child_begin, child_begin, child_begin, c.edge, c.frames});
      Expand(next, nullptr);
      levels_.back().child_end = children_.size();
    }
  }

  void ResetGuards() { start_expansions_ = expansions_; }

  double best_ = 0;
  bool best_halted_ = false;
  double required_progress_ = 0;  // metres of arc per horizon (0: none)
  bool core_only_ = false;        // only edges into viable nodes
  std::vector<std::uint8_t>
      allowed_;  // per edge, when labels restrict the walk
  double start_arc_ = 0;
  std::vector<std::pair<int, int>> best_edges_;  // (edge, frames)
  std::int64_t expansions_ = 0, start_expansions_ = 0;
  bool time_guard_ = false, expansion_guard_ = false, cancelled_ = false;

 private:
  const MotionGraph& g_;
  const EdgeTracks& t_;
  const Path& p_;
  const SearchOptions& o_;
  const int n_;
  const double halt_arc_, halt_r2_;
  const glm::dvec2 end_;
  std::vector<Child> children_;
  std::vector<Level> levels_;
  std::vector<double> cos_dh_, sin_dh_;  // per edge: cos/sin of dheading
};

// Edges usable with `labels`: both clips of the edge labelled with one of them,
// restricted to the largest strongly connected component (by clip frames) of
// that subgraph.
absl::StatusOr<std::vector<std::uint8_t>> LabelledEdges(
    const MotionGraph& g, const std::vector<std::string>& labels) {
  std::vector<std::uint8_t> label_ok(g.labels().size(), 0);
  for (const std::string& want : labels) {
    bool found = false;
    for (std::size_t l = 0; l < g.labels().size(); ++l) {
      if (g.labels()[l] == want) {
        label_ok[l] = 1;
        found = true;
      }
    }
    if (!found) {
      return absl::InvalidArgumentError(
          absl::StrCat("label '", want, "' is not in the graph (it has: ",
                       absl::StrJoin(g.labels(), ", "), ")"));
    }
  }
  const auto edges = g.edges();
  auto clip_ok = [&](int clip) { return label_ok[g.clips()[clip].label] != 0; };
  std::vector<std::pair<int, int>> pairs;
  std::vector<int> ids;
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const GraphEdge& edge = edges[e];
    bool ok = clip_ok(edge.clip);
    if (edge.kind == EdgeKind::kTransition) {
      ok = ok && clip_ok(g.nodes()[edge.from].clip);
    }
    if (ok) {
      pairs.emplace_back(edge.from, edge.to);
      ids.push_back(static_cast<int>(e));
    }
  }
  const SccResult scc =
      StronglyConnectedComponents(static_cast<int>(g.nodes().size()), pairs);
  std::vector<std::int64_t> frames(scc.num_components, 0);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const GraphEdge& edge = edges[ids[i]];
    if (edge.kind == EdgeKind::kSegment &&
        scc.component[edge.from] == scc.component[edge.to]) {
      frames[scc.component[edge.from]] += edge.num_frames;
    }
  }
  int keep = -1;
  for (int c = 0; c < scc.num_components; ++c) {
    if (frames[c] > 0 && (keep < 0 || frames[c] > frames[keep])) keep = c;
  }
  std::vector<std::uint8_t> allowed(edges.size(), 0);
  if (keep < 0) {
    return absl::FailedPreconditionError(
        absl::StrCat("no cycle of motion uses only the labels ",
                     absl::StrJoin(labels, ", ")));
  }
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const GraphEdge& edge = edges[ids[i]];
    if (scc.component[edge.from] == keep && scc.component[edge.to] == keep)
      allowed[ids[i]] = 1;
  }
  return allowed;
}

}  // namespace

std::vector<double> WalkDeviations(const MotionGraph& g, const EdgeTracks& t,
                                   const Path& p, const Walk& walk) {
  std::vector<double> out;
  double arc = 0;
  for (const PlacedEdge& pe : walk.edges) {
    const int begin = t.begin[pe.edge];
    for (int i = 0; i < pe.num_frames; ++i) {
      const glm::dvec2 r =
          pe.pose.position_m +
          Rotate(pe.pose.heading_rad, glm::dvec2(t.local_xz[begin + i]));
      const glm::dvec2 q = p.At(arc + t.arc[begin + i]);
      out.push_back(glm::dot(r - q, r - q));
    }
    arc += t.end_arc[pe.edge];
  }
  (void)g;
  return out;
}

absl::StatusOr<SearchResult> SearchPath(
    const MotionGraph& g, const EdgeTracks& t, const Path& p,
    const SearchOptions& o,
    const std::function<bool(const SearchChunk&)>& on_chunk) {
  if (g.edges().empty())
    return absl::FailedPreconditionError("the graph has no edges");
  if (!(o.horizon_s > 0) || o.horizon_s > 60) {
    return absl::InvalidArgumentError(
        absl::StrCat("horizon_s ", o.horizon_s, ": expected (0, 60]"));
  }
  if (!(o.keep_ratio > 0) || o.keep_ratio > 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("keep_ratio ", o.keep_ratio, ": expected (0, 1]"));
  }
  if (!(o.halt_radius_m > 0) || !(o.halt_min_fraction >= 0) ||
      o.halt_min_fraction > 1) {
    return absl::InvalidArgumentError(
        "halt_radius_m must be > 0 and halt_min_fraction in [0, 1]");
  }
  if (o.max_expansions_per_horizon < 1 || !(o.max_cpu_s_per_horizon > 0)) {
    return absl::InvalidArgumentError("search guards must be positive");
  }
  const double cpu0 = ThreadCpuSeconds();
  const double fps = g.frame_rate_hz();
  const int n = std::max(1, static_cast<int>(std::lround(o.horizon_s * fps)));
  const int keep = std::max(1, static_cast<int>(std::lround(o.keep_ratio * n)));
  const double max_motion_s =
      o.max_motion_s > 0 ? o.max_motion_s : 3.0 + 3.0 * p.length_m() / 0.5;
  const int max_frames = static_cast<int>(std::ceil(max_motion_s * fps));
  SearchResult result;
  HorizonSearch hs(g, t, p, o, n);
  // First horizon: any clip segment may start the walk, placed at the path's start
  // and turned so the character's forward direction points along the path.
  std::vector<int> roots;
  if (!o.labels.empty()) {
    absl::StatusOr<std::vector<std::uint8_t>> allowed =
        LabelledEdges(g, o.labels);
    if (!allowed.ok()) return allowed.status();
    hs.allowed_ = *std::move(allowed);
  }
  // The walk starts on a clip segment (not inside a blend), at any node.
  for (std::size_t e = 0; e < g.edges().size(); ++e) {
    if (g.edges()[e].kind == EdgeKind::kSegment &&
        (hs.allowed_.empty() || hs.allowed_[e])) {
      roots.push_back(static_cast<int>(e));
    }
  }
  State state;
  state.pose.position_m = p.start();
  state.pose.heading_rad = AngleOf(p.TangentAt(0)) - AngleOf(t.forward);
  bool first = true;
  std::vector<int> planned;  // edges the last horizon planned after its commit
  while (true) {
    hs.ResetGuards();
    State start = state;
    start.frames = 0;
    start.cos_h = std::cos(start.pose.heading_rad);
    start.sin_h = std::sin(start.pose.heading_rad);
    start.error = 0;
    hs.required_progress_ = o.min_progress_m_s * n / fps;
    hs.core_only_ = o.min_progress_m_s > 0 && t.any_viable;
    hs.Run(start, first ? &roots : nullptr,
           ThreadCpuSeconds() + o.max_cpu_s_per_horizon, planned);
    if (hs.best_edges_.empty() && !hs.cancelled_ && hs.required_progress_ > 0) {
      // No walk can make the minimum progress from here: fall back to the plain
      // objective.
      hs.required_progress_ = 0;
      hs.core_only_ = false;
      hs.ResetGuards();
      hs.Run(start, first ? &roots : nullptr,
             ThreadCpuSeconds() + o.max_cpu_s_per_horizon);
    }
    ++result.horizons;
    result.expansions = hs.expansions_;
    result.time_guard |= hs.time_guard_;
    result.expansion_guard |= hs.expansion_guard_;
    if (hs.cancelled_) {
      result.cancelled = true;
      break;
    }
    if (hs.best_edges_.empty())
      return absl::InternalError("horizon search found no walk");
    // Commit whole edges up to keep frames (at least one); a halting edge ends
    // the walk.
    planned.clear();
    SearchChunk chunk;
    chunk.first_frame = result.num_frames;
    chunk.path_length_m = p.length_m();
    bool halted = false;
    for (std::size_t i = 0; i < hs.best_edges_.size(); ++i) {
      const auto [edge, frames] = hs.best_edges_[i];
      const bool last_of_walk = i + 1 == hs.best_edges_.size();
      const bool halts = last_of_walk && hs.best_halted_;
      const GraphEdge& e = g.edges()[edge];
      PlacedEdge placed{edge, state.pose, halts ? frames : e.num_frames};
      // Exact error of the committed frames (the horizon may have cut the
      // edge).
      const int begin = t.begin[edge];
      for (int f = 0; f < placed.num_frames; ++f) {
        const glm::dvec2 r =
            state.pose.position_m +
            Rotate(state.pose.heading_rad, glm::dvec2(t.local_xz[begin + f]));
        const glm::dvec2 q = p.At(state.arc + t.arc[begin + f]);
        chunk.error_m2 += glm::dot(r - q, r - q);
      }
      chunk.edges.push_back(placed);
      chunk.num_frames += placed.num_frames;
      state.node = e.to;
      state.pose = Advance(e, state.pose);
      state.arc += t.end_arc[edge];
      if (halts) {
        halted = true;
        break;
      }
      if (chunk.num_frames >= keep) {
        // What the horizon planned beyond the commit seeds the next one.
        planned.clear();
        for (std::size_t j = i + 1; j < hs.best_edges_.size(); ++j) {
          planned.push_back(hs.best_edges_[j].first);
        }
        break;
      }
    }
    chunk.arc_m = state.arc;
    result.num_frames += chunk.num_frames;
    result.total_error_m2 += chunk.error_m2;
    result.walk.edges.insert(result.walk.edges.end(), chunk.edges.begin(),
                             chunk.edges.end());
    const bool capped = !halted && result.num_frames >= max_frames;
    chunk.final = halted || capped;
    if (first) result.first_chunk_cpu_s = ThreadCpuSeconds() - cpu0;
    first = false;
    if (on_chunk && !on_chunk(chunk)) {
      result.cancelled = true;
      break;
    }
    if (halted) {
      result.halted = true;
      break;
    }
    if (capped) {
      result.motion_cap = true;
      break;
    }
  }
  result.cpu_s = ThreadCpuSeconds() - cpu0;
  return result;
}

}  // namespace motiongraph
