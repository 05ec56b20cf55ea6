// One horizon of the incremental branch and bound (see horizon_search.h).
#include "common/synthesis/horizon_search.h"

#include <time.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace motiongraph::internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// How many of the best first edges prime the first horizon: it has every clip
// segment as a start and costs most of a search; 256 greedy walks instead of 4
// cut its expansions by 20% on the 1.41 m circle and the 14.1 m line.
constexpr std::size_t kFirstHorizonPrimes = 256;
// The lower bound on what a partial walk's frames still to come must add looks
// the path up once per block of this many seconds of frames (0.125 s: 4 frames
// at 30 Hz; blocks of 3-6 frames cost the same on the hard-path suite, per
// frame lookups 20% more).
constexpr double kBoundBlockS = 0.125;
// How many partial walks BeamPrime keeps per depth. On the hard-path suite
// (default build, the same walks either way; fastest of 4 alternating runs)
// 64 cut the search CPU per second of motion by 42% (7.2 against 12.6 ms) and
// left the first chunk where it was; 32 and 128-256 did about as well, 8 half
// as well.
constexpr std::size_t kBeamWidth = 64;
// Horizons shorter than this are not beam-primed: their depth-first search is
// cheap and the beam's cost is not repaid (the path search's 0.6 and 1.25 s
// levels: no gain; steering's 1 s plans, which turn it off: twice the CPU).
constexpr double kBeamMinHorizonS = 1.5;
// Expansions between checks of the clock and the cancel flag.
constexpr std::int64_t kCheckEvery = 1024;

}  // namespace

double ThreadCpuSeconds() {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

State HorizonStart(const State& s) {
  State out = s;
  out.frames = 0;
  out.error = 0;
  out.cos_h = std::cos(s.pose.heading_rad);
  out.sin_h = std::sin(s.pose.heading_rad);
  return out;
}

State AfterEdge(const MotionGraph& g, const EdgeTracks& t, const State& s,
                int edge) {
  const GraphEdge& e = g.edges()[edge];
  State n = s;
  n.node = e.to;
  n.pose = Advance(e, s.pose);
  n.arc = s.arc + t.end_arc[edge];
  n.cos_h = std::cos(n.pose.heading_rad);
  n.sin_h = std::sin(n.pose.heading_rad);
  return n;
}

HorizonSearch::HorizonSearch(const MotionGraph& g, const EdgeTracks& t,
                             const Path& p, const SearchOptions& o,
                             int horizon_frames,
                             std::vector<std::uint8_t> allowed,
                             LabelCosts labels)
    : g_(g),
      t_(t),
      p_(p),
      o_(o),
      n_(horizon_frames),
      run_n_(horizon_frames),
      allowed_(std::move(allowed)),
      labels_(std::move(labels)),
      halt_arc_(o.halt_min_fraction * p.length_m()),
      halt_r2_(o.halt_radius_m * o.halt_radius_m),
      end_(p.end()),
      cost_to_go_frames_(o.cost_to_go_s * g.frame_rate_hz()),
      lower_bound_(o.lower_bound && !o.exhaustive),
      edges_(t.search_edges),
      bound_block_frames_(std::max(
          1, static_cast<int>(std::lround(kBoundBlockS * g.frame_rate_hz())))) {
  assert(edges_.size() == g.edges().size());
}

// Builds the usable out-edge rows of one mode (k = 1: only into the
// locomotion core) the first time a run needs them: most searches use one.
void HorizonSearch::BuildUsableOut(int k) {
  std::vector<int>& begin = out_begin_[k];
  if (!begin.empty()) return;
  begin.reserve(g_.nodes().size() + 1);
  for (std::size_t n = 0; n < g_.nodes().size(); ++n) {
    begin.push_back(static_cast<int>(out_[k].size()));
    for (int e : g_.out_edges(static_cast<int>(n))) {
      if (Allowed(e) &&
          (k == 0 || (!t_.viable.empty() && t_.viable[g_.edges()[e].to])))
        out_[k].push_back(e);
    }
  }
  begin.push_back(static_cast<int>(out_[k].size()));
}

std::span<const int> HorizonSearch::UsableOut(int node) const {
  const int k = req_.core_only ? 1 : 0;
  return std::span<const int>(out_[k]).subspan(
      out_begin_[k][node], out_begin_[k][node + 1] - out_begin_[k][node]);
}

bool HorizonSearch::Usable(int edge) const {
  // Stay in the locomotion core: never walk into a spot the character cannot
  // keep moving from (see EdgeTracks::viable).
  // (A run is core_only only when the tracks have a core: viable is sized.)
  if (req_.core_only && !t_.viable[g_.edges()[edge].to]) return false;
  return Allowed(edge);
}

// Evaluates `edge` placed at `s` (at most `budget` frames). Stops early,
// returning false, once the state's error plus the edge's reaches `bound`.
bool HorizonSearch::Evaluate(int edge, const State& s, int budget, double bound,
                             Child* out) const {
  const EdgeTracks::SearchEdge& e = edges_[edge];
  const int begin = e.begin;
  const int frames = std::min(e.num_frames, budget);
  const double c = s.cos_h, sn = s.sin_h;
  const double px = s.pose.position_m.x, pz = s.pose.position_m.y;
  double err = 0, d2 = 0, x = px, z = pz;
  const int label = labels_.wanted.empty() ? -1 : e.label;
  for (int i = 0; i < frames; ++i) {
    const glm::vec2 l = t_.local_xz[begin + i];
    x = px + l.x * c + l.y * sn;
    z = pz - l.x * sn + l.y * c;
    const double arc = s.arc + t_.arc[begin + i];
    const glm::dvec2 q = p_.At(arc);
    const double dx = x - q.x, dz = z - q.y;
    d2 = dx * dx + dz * dz;
    err += d2;
    if (label >= 0) {
      const int want = labels_.At(arc);
      if (want >= 0 && want != label) err += labels_.mismatch_m2;
    }
    if (s.error + err >= bound) return false;
    if (arc >= halt_arc_) {
      const double ex = x - end_.x, ez = z - end_.y;
      if (ex * ex + ez * ez <= halt_r2_) {
        *out = Child{.edge = edge,
                     .frames = i + 1,
                     .error = err,
                     .halted = true,
                     .complete = true,
                     .order = err / (i + 1),
                     .last_arc = arc,
                     .to_go = 0.0,
                     .last_d2 = d2,
                     .last_xz = {x, z},
                     .to_come = 0.0};
        return true;
      }
    }
  }
  const double last_arc =
      s.arc + (frames > 0 ? t_.arc[begin + frames - 1] : 0.0f);
  // A walk this child completes (the horizon is full) is charged its terminal
  // cost.
  const bool complete = frames == budget;
  const double to_go = complete ? TerminalCost(d2) : 0.0;
  *out = Child{.edge = edge,
               .frames = frames,
               .error = err,
               .halted = false,
               .complete = complete,
               .order = err / std::max(1, frames),
               .last_arc = last_arc,
               .to_go = to_go,
               .last_d2 = d2,
               .last_xz = {x, z},
               .to_come = 0.0};
  return true;
}

// Most arc length `frames` more frames can cover from `node`: exact up to the
// tracks' look-ahead, then bounded by the largest step. The exact table holds
// for walks that keep to the locomotion core (EdgeTracks::viable: it is
// computed without continuations through other nodes), so a run that may
// leave the core gets the largest step per frame.
double HorizonSearch::BestProgress(int frames, int node) const {
  if (frames <= 0) return 0.0;
  if (!req_.core_only || node < 0) return frames * t_.max_step_m;
  const int t = std::min(frames, t_.progress_frames);
  return t_.max_progress(t, node) + (frames - t) * t_.max_step_m;
}

// The horizon objective of a complete walk of `frames` frames and `error`
// ending with `last`. In the first horizon (it has roots: every clip may start
// the walk) a walk that halts is charged its mean squared deviation over the
// whole horizon, as if it held that mean for the frames it leaves unused.
// Kovar's sum charges nothing for them, so among walks that finish a short
// path the quickest costs least, and on the 58-clip default build a 2 m line
// was sprinted in 0.5 s (4 m/s) by a running start that any clip may give.
// Later horizons continue a committed gait and keep the plain sum: there the
// mean measured no better and cost 8-30% more search CPU (see path_search.h).
// The charge is never below the sum (frames <= run_n_), so every bound on
// the sum still bounds it and the search stays exact.
double HorizonSearch::Objective(double error, int frames,
                                const Child& last) const {
  if (last.halted && req_.roots != nullptr && frames > 0)
    return error * run_n_ / frames;
  return error + last.to_go;
}

// Completions of a walk at `s` whose error reaches this cannot beat the
// incumbent.
double HorizonSearch::ErrorBound(const State& s) const {
  (void)s;
  return o_.exhaustive ? kInf : best_objective_;
}

// SearchOptions::cost_to_go_s: the last deviation² held that many more frames.
double HorizonSearch::TerminalCost(double d2) const {
  return cost_to_go_frames_ * d2;
}

// What the frames after child `c` (which leaves the walk at `next`) must add
// at least. From the child's last frame (root x, arc a), k frames on the root
// has covered some arc m ≤ M_k, where M_k is the edge's last step g plus
// max_progress(k, node) (EdgeTracks, exact per node), and lies within m of x;
// its path point is P(a + m). So its deviation is at least
// f(m) = |P(a + m) − x| − m, and f never increases with m (P is parametrised
// by arc length, so |P(a + m) − x| grows by at most 1 per unit of m): the
// deviation k frames on is at least f(M_k). The old, weaker d − 2·M_k (d: the
// last frame's deviation) follows from it, so it is not taken too; f keeps a
// root that lags behind its path point or stands beside the path far above it
// (on a straight path a lag of e stays e: the path point moves on as fast as
// the root can). Frames are taken in blocks of bound_block_frames_, each
// charged the bound at its last frame (the bound only decreases), so the path
// is looked up once per block. Frames after the first possible halt do not
// count, nor does the terminal cost when a halt is possible in the horizon.
// Stops early once the sum reaches `need` (a partial sum is still a lower
// bound).
double HorizonSearch::LowerBoundToCome(const Child& c, const State& next,
                                       double need) const {
  if (!lower_bound_ || c.complete) return 0.0;
  // Float tracks: a millimetre of slack per frame keeps the bound admissible.
  constexpr double kSlackM = 1e-3;
  const int left = run_n_ - next.frames;
  const double g = next.arc - c.last_arc;
  const double to_end = glm::length(c.last_xz - end_);
  // BestProgress(k, next.node), read straight from the node's row while the
  // exact table lasts.
  const bool exact = req_.core_only && next.node >= 0;
  const int exact_frames = exact ? std::min(left, t_.progress_frames) : 0;
  const float* row = exact ? t_.max_progress_row(next.node) : nullptr;
  auto moved_after = [&](int k) {
    const double progress =
        k <= exact_frames
            ? row[k]
            : (exact ? row[exact_frames] + (k - exact_frames) * t_.max_step_m
                     : k * t_.max_step_m);
    return g + progress + kSlackM * k;
  };
  auto may_halt = [&](double moved) {
    return c.last_arc + moved >= halt_arc_ &&
           to_end - moved <= o_.halt_radius_m;
  };
  // Mismatches to come: while every arc the root can have reached k frames on
  // lies in the stretch wanting label L that holds at the child's last frame,
  // and no walk from next.node can have played a frame of L yet, frame k is
  // of another kind and costs mismatch_m2 — up to the first frame that could
  // halt (frames after a halt do not count; the halting one does). Both
  // conditions only weaken with k, so their ends are found by bisection. The
  // deviation bound below counts the same frames, so the two add.
  double labels_lb = 0;
  if (o_.label_lower_bound && !labels_.frames_to_label.empty() &&
      next.node >= 0) {
    const int want = labels_.At(c.last_arc);
    if (want >= 0 && want < static_cast<int>(labels_.frames_to_label.size()) &&
        !labels_.frames_to_label[want].empty()) {
      const int reach = labels_.frames_to_label[want][next.node];
      const double until = labels_.StretchEnd(c.last_arc);
      // Largest k in [0, hi] with pred(k) true, pred monotone (true first).
      auto last_true = [&](int hi, auto pred) {
        int lo = 0;
        while (lo < hi) {
          const int mid = (lo + hi + 1) / 2;
          if (pred(mid))
            lo = mid;
          else
            hi = mid - 1;
        }
        return lo;
      };
      int k = std::min(left, reach);
      k = last_true(k,
                    [&](int m) { return c.last_arc + moved_after(m) < until; });
      // Frames up to and including the first that may halt.
      const int before_halt =
          last_true(k, [&](int m) { return !may_halt(moved_after(m)); });
      if (before_halt < k) k = before_halt + 1;
      labels_lb = k * labels_.mismatch_m2;
    }
  }
  return labels_lb +
         DeviationToCome(c, left, need - labels_lb, moved_after, may_halt);
}

// The deviation part of LowerBoundToCome (see there), for `left` frames after
// child `c`, with its progress and halting tests.
template <typename MovedAfter, typename MayHalt>
double HorizonSearch::DeviationToCome(const Child& c, int left, double need,
                                      const MovedAfter& moved_after,
                                      const MayHalt& may_halt) const {
  // The bound never exceeds the last deviation d: when even d at every frame
  // could not cut the child, it is not computed (0 is a bound too). Likewise
  // below, block by block. A child that the full bound would cut now is always
  // cut; only the value kept for later checks against a better incumbent is
  // weaker, which costs almost nothing (expansions +0.2% on the hard-path
  // suite) and saves most of the path lookups in a first horizon, where the
  // bound rarely cuts (its first chunk: +10% CPU with full sums, none now).
  if (left * c.last_d2 + TerminalCost(c.last_d2) < need) return 0.0;
  double sum = 0, last = 0;
  for (int k0 = 1; k0 <= left; k0 += bound_block_frames_) {
    const int k1 = std::min(left, k0 + bound_block_frames_ - 1);
    const double moved = moved_after(k1);
    const double lb =
        glm::length(p_.At(c.last_arc + moved) - c.last_xz) - moved;
    if (lb <= 0) return sum;  // no later frame adds anything either
    // Every frame from k0 on is below lb: when even that could not cut the
    // child, the rest is not computed (the partial sum is a bound too).
    if (sum + (left - k0 + 1) * lb * lb + TerminalCost(lb * lb) < need)
      return sum;
    if (may_halt(moved)) {
      // A walk could halt in this block: the frames up to the first such
      // frame count, nothing after it.
      int k = k0;
      while (k < k1 && !may_halt(moved_after(k))) ++k;
      return sum + (k - k0 + 1) * lb * lb;
    }
    sum += (k1 - k0 + 1) * lb * lb;
    if (sum >= need) return sum;
    last = lb;
  }
  return sum + TerminalCost(last * last);
}

State HorizonSearch::Next(const State& s, const Child& c) const {
  const EdgeTracks::SearchEdge& e = edges_[c.edge];
  State n;
  n.node = e.to;
  // Advance(e, s.pose) without trigonometry: rotate the edge's displacement by
  // the heading and add the heading change by angle addition.
  const double dx = e.dx_m, dz = e.dz_m;
  n.pose.position_m =
      s.pose.position_m +
      glm::dvec2(dx * s.cos_h + dz * s.sin_h, -dx * s.sin_h + dz * s.cos_h);
  n.pose.heading_rad = s.pose.heading_rad + e.dheading_rad;
  const double cd = e.cos_dh, sd = e.sin_dh;
  n.cos_h = s.cos_h * cd - s.sin_h * sd;
  n.sin_h = s.sin_h * cd + s.cos_h * sd;
  n.arc = s.arc + e.end_arc;
  n.frames = s.frames + c.frames;
  n.error = s.error + c.error;
  return n;
}

// Children of `s` that can still beat the incumbent, appended to children_ in
// exploration order.
void HorizonSearch::Expand(const State& s, const std::vector<int>* roots) {
  const std::size_t first = children_.size();
  const int budget = run_n_ - s.frames;
  const double bound = ErrorBound(s);
  auto consider = [&](int edge) {
    Child c;
    if (!Evaluate(edge, s, budget, bound, &c)) return;
    if (lower_bound_ && !c.complete) {
      c.to_come = LowerBoundToCome(c, Next(s, c), bound - s.error - c.error);
      if (s.error + c.error + c.to_come >= bound) return;
    }
    children_.push_back(c);
  };
  if (roots != nullptr) {
    for (int e : *roots) {
      if (Usable(e)) consider(e);
    }
  } else {
    // The out-edges and their tracks lie anywhere in memory: ask for all of
    // them before evaluating any, so the cache misses overlap.
    const std::span<const int> out = UsableOut(s.node);
    for (int e : out) {
      __builtin_prefetch(&edges_[e]);
      __builtin_prefetch(&edges_[e].sin_dh);  // a record may span two lines
    }
    for (int e : out) {
      __builtin_prefetch(&t_.local_xz[edges_[e].begin]);
      __builtin_prefetch(&t_.arc[edges_[e].begin]);
    }
    for (int e : out) consider(e);
  }
  std::sort(children_.begin() + first, children_.end(),
            [](const Child& a, const Child& b) {
              return a.order != b.order ? a.order < b.order : a.edge < b.edge;
            });
}

// Primes the incumbent with a complete walk: `seed`, extended greedily by the
// child with the lowest mean error until the horizon is full or the walk halts.
// Any complete feasible walk is a valid upper bound, so the search stays
// exact; a good one lets it cut from the first step.
void HorizonSearch::Prime(const State& start, const std::vector<int>& seed) {
  State s = start;
  std::vector<std::pair<int, int>> walk;
  std::size_t next_seed = 0;
  while (true) {
    Child best{.edge = -1,
               .frames = 0,
               .error = kInf,
               .halted = false,
               .complete = false,
               .order = kInf,
               .last_arc = 0,
               .to_go = 0,
               .last_d2 = 0,
               .last_xz = {0.0, 0.0},
               .to_come = 0};
    if (next_seed < seed.size()) {
      const int e = seed[next_seed++];
      // Before the first edge the walk may start only on a root.
      const bool fits =
          s.node >= 0 ? g_.edges()[e].from == s.node
                      : req_.roots == nullptr ||
                            std::find(req_.roots->begin(), req_.roots->end(),
                                      e) != req_.roots->end();
      if (!fits || !Usable(e) ||
          !Evaluate(e, s, run_n_ - s.frames, kInf, &best)) {
        return;  // The seed does not fit (should not happen): no priming.
      }
    } else {
      if (s.node < 0) return;  // No start node: nothing to extend from.
      // Only children that can still beat the incumbent: a walk through any
      // other cannot improve the bound.
      for (int e : UsableOut(s.node)) {
        Child c;
        if (Evaluate(e, s, run_n_ - s.frames, best_objective_, &c) &&
            c.order < best.order)
          best = c;
      }
      if (best.edge < 0) return;
    }
    walk.emplace_back(best.edge, best.frames);
    if (best.complete) {
      const double objective =
          Objective(s.error + best.error, s.frames + best.frames, best);
      const bool progressed =
          best.halted || best.last_arc - start.arc >= req_.required_progress_m;
      if (progressed) Improve(objective, best.halted, std::move(walk));
      return;
    }
    s = Next(s, best);
  }
}

// Primes the incumbent by a beam search: depth by depth, every child of the
// kBeamWidth partial walks with the lowest mean error per frame is evaluated;
// those that complete a walk are offered, the others compete for the next
// depth. Greedy priming follows one walk and, from a start whose first
// choices mislead (a tight S-bend, a 90-degree corner), finds an incumbent
// 10-100 times the optimum; the beam's is 2-4 times it, and the depth-first
// search then cuts from its first steps. Any complete walk is a valid upper
// bound, so the search stays exact.
void HorizonSearch::BeamPrime(const State& start) {
  beam_entries_.clear();
  beam_.assign(1, -1);
  // The walk of entry i followed by `last`.
  auto walk_of = [&](int i, const Child& last) {
    std::vector<std::pair<int, int>> walk;
    for (; i >= 0; i = beam_entries_[i].parent)
      walk.emplace_back(beam_entries_[i].edge, beam_entries_[i].frames);
    std::reverse(walk.begin(), walk.end());
    walk.emplace_back(last.edge, last.frames);
    return walk;
  };
  while (!beam_.empty()) {
    beam_candidates_.clear();
    for (int b : beam_) {
      const State& s = b < 0 ? start : beam_entries_[b].state;
      auto consider = [&](int edge) {
        Child c;
        if (!Usable(edge) ||
            !Evaluate(edge, s, run_n_ - s.frames, best_objective_, &c))
          return;
        if (!c.complete) {
          beam_candidates_.push_back(
              BeamCandidate{(s.error + c.error) / (s.frames + c.frames), b, c});
          return;
        }
        if (c.halted || c.last_arc - start.arc >= req_.required_progress_m) {
          Improve(Objective(s.error + c.error, s.frames + c.frames, c),
                  c.halted, walk_of(b, c));
        }
      };
      if (b < 0 && req_.roots != nullptr) {
        for (int e : *req_.roots) consider(e);
      } else {
        for (int e : UsableOut(s.node)) consider(e);
      }
    }
    const std::size_t keep = std::min(kBeamWidth, beam_candidates_.size());
    std::partial_sort(beam_candidates_.begin(), beam_candidates_.begin() + keep,
                      beam_candidates_.end(),
                      [](const BeamCandidate& a, const BeamCandidate& b) {
                        return a.order != b.order ? a.order < b.order
                                                  : a.child.edge < b.child.edge;
                      });
    beam_.clear();
    for (std::size_t i = 0; i < keep; ++i) {
      const BeamCandidate& k = beam_candidates_[i];
      const State& s = k.parent < 0 ? start : beam_entries_[k.parent].state;
      // The incumbent may have improved since the candidate was evaluated.
      if (s.error + k.child.error >= best_objective_) continue;
      beam_entries_.push_back(
          BeamEntry{Next(s, k.child), k.parent, k.child.edge, k.child.frames});
      beam_.push_back(static_cast<int>(beam_entries_.size()) - 1);
    }
  }
}

void HorizonSearch::Improve(double objective, bool halted,
                            std::vector<std::pair<int, int>> walk) {
  if (!(objective < best_objective_)) return;
  best_objective_ = objective;
  best_.edges = std::move(walk);
  best_.halted = halted;
  best_.objective = objective;
}

void HorizonSearch::Run(const HorizonRequest& request) {
  req_ = request;
  BuildUsableOut(req_.core_only ? 1 : 0);
  run_n_ = req_.horizon_frames > 0 ? std::min(req_.horizon_frames, n_) : n_;
  best_objective_ = kInf;
  best_ = HorizonWalk{};
  time_guard_ = expansion_guard_ = false;
  run_start_expansions_ = expansions_;
  const State& start = req_.start;
  const bool seeded = req_.seed != nullptr && !req_.seed->empty();
  if (!o_.exhaustive && (req_.roots == nullptr || seeded)) {
    Prime(start, seeded ? *req_.seed : std::vector<int>{});
  }
  const bool beam = !o_.exhaustive && o_.beam_prime &&
                    run_n_ >= kBeamMinHorizonS * g_.frame_rate_hz();
  // A later step primes before it expands its start (the children it keeps
  // are then only those that can beat the beam's walk); the first, whose start
  // has thousands of children, after its greedy walks (which the beam's
  // candidates must then beat).
  if (beam && req_.roots == nullptr) BeamPrime(start);
  children_.clear();
  levels_.clear();
  levels_.push_back(Level{start, 0, 0, 0, -1, 0});
  Expand(start, req_.roots);
  levels_.back().child_end = children_.size();
  if (!o_.exhaustive && req_.roots != nullptr) {
    // First horizon: prime from the most promising start edges.
    const std::size_t count = std::min(kFirstHorizonPrimes, children_.size());
    std::vector<int> firsts;
    for (std::size_t i = 0; i < count; ++i) firsts.push_back(children_[i].edge);
    for (int e : firsts) Prime(start, {e});
    if (beam) BeamPrime(start);
  }
  Search();
}

// Records a complete walk ending with `last` (the top level's child) if it
// beats the incumbent.
void HorizonSearch::Offer(double objective, bool halted, const Child& last) {
  if (!(objective < best_objective_)) return;
  best_objective_ = objective;
  best_.edges.clear();
  for (std::size_t i = 1; i < levels_.size(); ++i)
    best_.edges.emplace_back(levels_[i].via_edge, levels_[i].via_frames);
  best_.edges.emplace_back(last.edge, last.frames);
  best_.halted = halted;
  best_.objective = objective;
}

// The depth-first branch and bound. Returns false when a guard or
// cancellation stopped it.
bool HorizonSearch::Search() {
  const double start_arc = req_.start.arc;
  while (!levels_.empty()) {
    Level& top = levels_.back();
    if (top.next == top.child_end) {
      children_.resize(top.child_begin);
      levels_.pop_back();
      continue;
    }
    const Child c = children_[top.next++];
    const double err = top.state.error + c.error;
    if (err + c.to_come >= ErrorBound(top.state)) continue;
    if (c.complete) {
      // A complete walk must have made the minimum progress (or reached the
      // end).
      if (!c.halted && c.last_arc - start_arc < req_.required_progress_m)
        continue;
      Offer(Objective(err, top.state.frames + c.frames, c), c.halted, c);
      continue;
    }
    if (++expansions_ % kCheckEvery == 0) {
      if (o_.cancel != nullptr && o_.cancel->load(std::memory_order_relaxed)) {
        cancelled_ = true;
        return false;
      }
      if (ThreadCpuSeconds() > req_.cpu_deadline_s && found()) {
        time_guard_ = true;
        return false;
      }
    }
    const std::int64_t max_expansions = req_.max_expansions > 0
                                            ? req_.max_expansions
                                            : o_.max_expansions_per_horizon;
    if (expansions_ - run_start_expansions_ >= max_expansions && found()) {
      expansion_guard_ = true;
      return false;
    }
    const State next = Next(top.state, c);
    // Infeasible: no continuation from here can make the required progress.
    if (req_.required_progress_m > 0 &&
        next.arc + BestProgress(run_n_ - next.frames, next.node) - start_arc <
            req_.required_progress_m) {
      continue;
    }
    const std::size_t child_begin = children_.size();
    levels_.push_back(
        Level{next, child_begin, child_begin, child_begin, c.edge, c.frames});
    Expand(next, nullptr);
    levels_.back().child_end = children_.size();
  }
  return true;
}

}  // namespace motiongraph::internal
