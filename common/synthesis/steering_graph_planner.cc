// The re-rooted branch-and-bound planner (SteerPlanner::kBranchAndBound,
// steering.h): the desired trajectory predicted by the velocity spring becomes
// a path, and the path search's exact branch and bound over graph walks
// (horizon_search.h) plans from the node where the current edge ends. The
// walk plays whole graph edges, so every switch is one of Kovar's blended
// transitions.
#include <algorithm>
#include <cmath>
#include <deque>

#include "common/graph/scc.h"
#include "common/synthesis/horizon_search.h"
#include "common/synthesis/steering_planner.h"
#include "common/synthesis/steering_spring.h"

namespace motiongraph::internal {
namespace {

// Per-plan guards: a plan must fit in a frame's time budget.
constexpr std::int64_t kMaxExpansionsPerPlan = 20000;
constexpr double kMaxCpuPerPlanS = 0.01;
// Cost-to-go of each plan (path_search.h): prefer walks that end on the
// predicted trajectory.
constexpr double kCostToGoS = 0.5;
// A plan must cover this share of the desired speed times its horizon (the
// path error alone does not reward speed).
constexpr double kProgressShare = 0.7;
// Shortest predicted path (metres): a stop still needs a direction.
constexpr double kMinPathM = 0.05;

// Edges a walk wanting the label set `in` may take: inside the largest
// strongly connected part of that set's edges (both clips labelled, bridges
// between kinds left out as in every search without path labels: with them,
// walk-speed changes on walk-run slowed, 90% p50 0.47 -> 0.77 s), or anything
// at all from nodes outside it, so a walk elsewhere can get there.
std::vector<std::uint8_t> LabelMask(const MotionGraph& g,
                                    const std::vector<std::uint8_t>& in) {
  const auto edges = g.edges();
  auto clip_ok = [&](int clip) { return in[g.clips()[clip].label] != 0; };
  std::vector<std::pair<int, int>> pairs;
  std::vector<int> ids;
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const GraphEdge& edge = edges[e];
    bool ok = clip_ok(edge.clip) && !g.IsBridge(edge);
    if (edge.kind == EdgeKind::kTransition) {
      ok = ok && clip_ok(g.nodes()[edge.from].clip);
    }
    if (ok) {
      pairs.emplace_back(edge.from, edge.to);
      ids.push_back(static_cast<int>(e));
    }
  }
  const int nodes = static_cast<int>(g.nodes().size());
  const SccResult scc = StronglyConnectedComponents(nodes, pairs);
  std::vector<std::int64_t> frames(scc.num_components, 0);
  for (int e : ids) {
    const GraphEdge& edge = edges[e];
    if (scc.component[edge.from] == scc.component[edge.to]) {
      frames[scc.component[edge.from]] += edge.num_frames;
    }
  }
  int keep = -1;
  for (int c = 0; c < scc.num_components; ++c) {
    if (frames[c] > 0 && (keep < 0 || frames[c] > frames[keep])) keep = c;
  }
  std::vector<std::uint8_t> core(nodes, 0);
  if (keep >= 0) {
    for (int n = 0; n < nodes; ++n) core[n] = scc.component[n] == keep;
  }
  std::vector<std::uint8_t> inside(edges.size(), 0);
  for (int e : ids) inside[e] = 1;
  std::vector<std::uint8_t> mask(edges.size(), 0);
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const GraphEdge& edge = edges[e];
    mask[e] = !core[edge.from] || (core[edge.to] && inside[e]);
  }
  return mask;
}

class GraphPlanner final : public SteeringPlanner {
 public:
  GraphPlanner(const SteeringDatabase& db, const SteeringOptions& o,
               std::span<const int> labels)
      : db_(db),
        g_(db.graph()),
        t_(db.prepared().tracks),
        o_(o),
        n_(std::max(1, static_cast<int>(std::lround(o.plan_horizon_s *
                                                    g_.frame_rate_hz())))),
        interval_frames_(std::max(
            1, static_cast<int>(
                   std::lround(o.search_interval_s * g_.frame_rate_hz())))) {
    const int nl = static_cast<int>(g_.labels().size());
    std::vector<std::uint8_t> all(nl, 0);
    for (int l : labels) all[l] = 1;
    if (static_cast<int>(labels.size()) < db.num_labels()) {
      session_mask_ = LabelMask(g_, all);
    }
    masks_.resize(nl);
    for (int l : labels) {
      std::vector<std::uint8_t> one(nl, 0);
      one[l] = 1;
      masks_[l] = LabelMask(g_, one);
    }
  }

  PlannedFrame Next(const Desire& d, int frame) override {
    (void)frame;
    if (d.changed) replan_ = true;
    ++since_plan_;
    PlannedFrame p;
    if (edge_ < 0 || index_ >= g_.edges()[edge_].num_frames) {
      // At a node: the walk may change course here.
      const int node = edge_ < 0 ? -1 : g_.edges()[edge_].to;
      PlanarPose pose;
      if (edge_ < 0) {
        pose.position_m = o_.start_position_m;
        pose.heading_rad = o_.start_facing_rad - db_.forward_angle();
      } else {
        pose = Advance(g_.edges()[edge_], pose_);
      }
      if (replan_ || since_plan_ >= interval_frames_ || plan_.empty() ||
          g_.edges()[plan_.front()].from != node) {
        Plan(d, node, pose);
      }
      edge_ = plan_.front();
      plan_.pop_front();
      pose_ = pose;
      index_ = 0;
      p.transition = g_.edges()[edge_].kind == EdgeKind::kTransition;
    }
    const GraphEdge& e = g_.edges()[edge_];
    p.pool_frame = e.pool_begin + index_++;
    const glm::vec3 start = g_.root_positions()[e.pool_begin];
    p.placement.turn_rad = pose_.heading_rad - g_.root_yaw()[e.pool_begin];
    p.placement.offset_m =
        pose_.position_m -
        Rotate(p.placement.turn_rad, glm::dvec2(start.x, start.z));
    Remember(p);
    return p;
  }

 private:
  // The character's floor velocity now (world, m/s): the database's smoothed
  // velocity of the frame just played, or the root's over the last frames
  // inside a blend.
  glm::dvec2 CurrentVelocity() const {
    if (recent_.empty()) return glm::dvec2(0.0);
    if (last_frame_ < g_.num_database_frames()) {
      return Rotate(last_turn_, db_.velocity(last_frame_));
    }
    if (recent_.size() < 2) return glm::dvec2(0.0);
    return (recent_.back() - recent_.front()) * g_.frame_rate_hz() /
           double(recent_.size() - 1);
  }

  void Remember(const PlannedFrame& p) {
    const glm::vec3 r = g_.root_positions()[p.pool_frame];
    recent_.push_back(p.placement.Apply(glm::dvec2(r.x, r.z)));
    if (recent_.size() > 7) recent_.pop_front();
    last_frame_ = p.pool_frame;
    last_turn_ = p.placement.turn_rad;
  }

  // The predicted trajectory from `pose` over the horizon, frame by frame.
  absl::StatusOr<Path> PredictedPath(const Desire& d,
                                     const PlanarPose& pose) const {
    const SteerInput& input = d.input;
    const double dt = 1.0 / g_.frame_rate_hz();
    std::vector<glm::dvec2> points = {pose.position_m};
    glm::dvec2 p = pose.position_m, v = CurrentVelocity(), a(0.0);
    if (d.motion != nullptr) {
      v = d.motion->velocity_m_s;
      a = d.motion->acceleration_m_s2;
    }
    double length = 0;
    for (int i = 0; i < n_; ++i) {
      SpringVelocity(p, v, a, input.velocity_m_s, o_.trajectory_halflife_s, dt);
      length += glm::length(p - points.back());
      points.push_back(p);
    }
    if (length < kMinPathM) {
      const double facing = pose.heading_rad + db_.forward_angle();
      points = {pose.position_m,
                pose.position_m +
                    kMinPathM * glm::dvec2(std::sin(facing), std::cos(facing))};
    }
    return Path::FromPolyline(points, 0.01);
  }

  void Plan(const Desire& d, int node, const PlanarPose& pose) {
    const double cpu0 = SteerCpuSeconds();
    replan_ = false;
    since_plan_ = 0;
    absl::StatusOr<Path> path = PredictedPath(d, pose);
    if (!path.ok()) {
      // Only a non-finite pose could do this; keep the old plan.
      if (plan_.empty()) plan_.push_back(FallbackEdge(node));
      return;
    }
    SearchOptions so;
    so.horizon_s = o_.plan_horizon_s;
    so.halt_min_fraction = 1e9;  // Never halts: there is no end to reach.
    so.cost_to_go_s = kCostToGoS;
    so.max_expansions_per_horizon = kMaxExpansionsPerPlan;
    so.max_cpu_s_per_horizon = kMaxCpuPerPlanS;
    // Re-rooted plans are short and many: the beam's incumbent costs more
    // than it saves there (steer_bench, 1 s plans: twice the CPU with it).
    so.beam_prime = false;
    const std::vector<std::uint8_t>& mask =
        d.input.label >= 0 ? masks_[d.input.label] : session_mask_;
    State start;
    start.node = node;
    start.pose = pose;
    start.cos_h = std::cos(pose.heading_rad);
    start.sin_h = std::sin(pose.heading_rad);
    std::vector<int> roots;
    if (node < 0) {
      for (std::size_t e = 0; e < g_.edges().size(); ++e) {
        if (g_.edges()[e].kind == EdgeKind::kSegment &&
            (mask.empty() || mask[e])) {
          roots.push_back(static_cast<int>(e));
        }
      }
    }
    const std::vector<int> seed(plan_.begin(), plan_.end());
    // The progress asked of a plan: a share of the desired speed, but no more
    // than 90% of what any walk from here can cover (the path error alone
    // does not reward speed, so this is what makes the walk run); halved,
    // then dropped, when no walk within the labels makes it.
    const double speed = glm::length(d.input.velocity_m_s);
    double progress = kProgressShare * speed * o_.plan_horizon_s;
    if (node >= 0) progress = std::min(progress, 0.9 * BestProgress(node));
    HorizonWalk best;
    bool guarded_any = false;
    for (int attempt = 0; attempt < 4 && best.edges.empty(); ++attempt) {
      // 0: as asked; 1: half; 2: none; 3: anywhere in the graph.
      HorizonRequest request;
      request.start = start;
      request.roots = node < 0 ? &roots : nullptr;
      request.seed = attempt == 0 ? &seed : nullptr;
      request.required_progress_m = attempt == 0   ? progress
                                    : attempt == 1 ? 0.5 * progress
                                                   : 0.0;
      request.core_only = request.required_progress_m > 0 && t_.any_viable;
      request.cpu_deadline_s = ThreadCpuSeconds() + kMaxCpuPerPlanS;
      HorizonSearch hs(g_, t_, *path, so, n_,
                       attempt == 3 ? std::vector<std::uint8_t>{} : mask);
      hs.Run(request);
      guarded_any = guarded_any || hs.time_guard() || hs.expansion_guard();
      best = hs.best();
    }
    if (guarded_any) ++guarded;
    plan_.clear();
    for (const auto& [edge, frames] : best.edges) plan_.push_back(edge);
    if (plan_.empty()) plan_.push_back(FallbackEdge(node));
    CountSearch(SteerCpuSeconds() - cpu0);
  }

  // The most arc a walk from `node` can cover over the horizon (metres): the
  // exact table within the locomotion core (where it was computed), else the
  // fastest step every frame.
  double BestProgress(int node) const {
    if (!t_.any_viable || !t_.viable[node]) return n_ * t_.max_step_m;
    const int t = std::min(n_, t_.progress_frames);
    return t_.max_progress(t, node) + (n_ - t) * t_.max_step_m;
  }

  // Any edge out of `node` (the graph has no dead ends), or any segment at
  // the start.
  int FallbackEdge(int node) const {
    if (node >= 0 && !g_.out_edges(node).empty()) return g_.out_edges(node)[0];
    for (std::size_t e = 0; e < g_.edges().size(); ++e) {
      if (g_.edges()[e].kind == EdgeKind::kSegment) return static_cast<int>(e);
    }
    return 0;
  }

  const SteeringDatabase& db_;
  const MotionGraph& g_;
  const EdgeTracks& t_;
  const SteeringOptions o_;
  const int n_;
  const int interval_frames_;
  std::vector<std::uint8_t> session_mask_;
  std::vector<std::vector<std::uint8_t>> masks_;  // by graph label
  int edge_ = -1;
  int index_ = 0;
  PlanarPose pose_;
  std::deque<int> plan_;
  int since_plan_ = 0;
  bool replan_ = true;
  std::deque<glm::dvec2> recent_;
  int last_frame_ = 0;
  double last_turn_ = 0;
};

}  // namespace

absl::StatusOr<std::unique_ptr<SteeringPlanner>> MakeGraphPlanner(
    const SteeringDatabase& db, const SteeringOptions& options,
    std::span<const int> labels) {
  if (db.graph().edges().empty()) {
    return absl::FailedPreconditionError("the graph has no edges");
  }
  return std::unique_ptr<SteeringPlanner>(
      new GraphPlanner(db, options, labels));
}

}  // namespace motiongraph::internal
