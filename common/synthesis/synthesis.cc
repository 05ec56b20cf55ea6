// The synthesis pipeline: search or random walk -> motion -> metrics and
// outcome (see synthesis.h).
#include "common/synthesis/synthesis.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "common/synthesis/motion_stream.h"
#include "common/synthesis/path_condition.h"

namespace motiongraph {
namespace {

using Clock = std::chrono::steady_clock;

// Highest mean floor speed of any clip of at least half a second, m/s.
double TopClipSpeed(const MotionGraph& g) {
  const auto root = g.root_positions();
  double best = 0;
  for (const GraphClip& c : g.clips()) {
    const int frames = c.end - c.begin;
    if (frames < 2 || frames < g.frame_rate_hz() / 2) continue;
    double arc = 0;
    for (int f = c.begin + 1; f < c.end; ++f) {
      arc += std::hypot(root[f].x - root[f - 1].x, root[f].z - root[f - 1].z);
    }
    best = std::max(best, arc * g.frame_rate_hz() / (frames - 1));
  }
  return best;
}

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The search's cost and flags into the metrics. The search's CPU time
// includes what its chunk callback did; the cleanup's share (already in the
// metrics) is taken out, so it reads as before: search and motion.
void AddSearchNumbers(const SearchResult& r, double first_chunk_wall_s,
                      SynthesisMetrics& m) {
  m.cpu_s = std::max(0.0, r.cpu_s - m.cleanup_cpu_s);
  m.cpu_s_per_motion_s = m.duration_s > 0 ? m.cpu_s / m.duration_s : 0;
  m.first_chunk_cpu_s = r.first_chunk_cpu_s;
  m.first_chunk_wall_s = first_chunk_wall_s;
  m.expansions = r.expansions;
  m.halted = r.halted;
  m.guard_fired = r.expansion_guard || r.time_guard;
  m.motion_cap = r.motion_cap;
  m.overshoot = r.overshoot;
  m.end_distance_m = r.end_distance_m;
  m.diverged = r.diverged;
  m.reanchors = r.reanchors;
  m.label_mismatch_frames = r.label_mismatch_frames;
}

// The cleanup's numbers (none when it did not run) and how the motion was
// made.
void AddMotionNumbers(const MotionStream& stream, const MotionOptions& o,
                      const SourceMotionStats& source, SynthesisMetrics& m) {
  m.transition_blend = std::string(TransitionBlendName(o.transition_blend));
  const FootskateStats* st = stream.stats();
  if (st == nullptr) return;
  m.cleanup = true;
  m.ik_constrained_leg_frames = st->constrained_leg_frames;
  m.ik_max_ankle_error_m = st->max_ankle_error_m;
  m.ik_max_lock_error_m = st->max_lock_error_m;
  m.speed_limited_leg_frames = st->speed_limited_leg_frames;
  m.max_speed_limited_lag_m = st->max_speed_limited_lag_m;
  m.root_adjusted_frames = st->root_adjusted_frames;
  m.max_root_shift_m = st->max_root_shift_m;
  for (std::size_t j = 0; j < st->max_correction_speed_rad_s.size(); ++j) {
    const float p99 = source.rotation_speed_p99_rad_s[j];
    if (p99 > 1e-3f) {
      m.max_correction_speed_ratio =
          std::max<double>(m.max_correction_speed_ratio,
                           st->max_correction_speed_rad_s[j] / p99);
    }
  }
  m.cleanup_cpu_s = st->cpu_s;
  m.cleanup_cpu_ms_per_motion_s =
      m.duration_s > 0 ? 1000.0 * st->cpu_s / m.duration_s : 0;
  m.cleanup_delay_frames = stream.delay_frames();
  m.cleanup_delay_s = stream.delay_frames() / m.frame_rate_hz;
}

// Hands the frames of `stream` that became final since `delivered` to
// `on_chunk` (nothing when none did, unless `final`). False when the callback
// asked to stop.
bool Deliver(MotionStream& stream, const MotionChunkCallback& on_chunk,
             double progress, bool final, int& delivered) {
  const int end = stream.final_frames();
  if (!on_chunk || (end == delivered && !final)) {
    delivered = end;
    return true;
  }
  const MotionChunk out{.motion = stream.motion(),
                        .contacts = stream.contacts(),
                        .first_frame = delivered,
                        .num_frames = end - delivered,
                        .progress = std::clamp(progress, 0.0, 1.0),
                        .arc_m = stream.arc_m(end - 1),
                        .final = final};
  delivered = end;
  return on_chunk(out);
}

}  // namespace

PreparedGraph PrepareGraph(MotionGraph graph, double trajectory_s) {
  PreparedGraph g;
  g.graph = std::move(graph);
  g.tracks = EdgeTracks::Build(g.graph, trajectory_s);
  g.contacts = FootContacts::FromGraph(g.graph);
  g.source_stats = ComputeSourceMotionStats(g.graph);
  g.top_clip_speed_m_s = TopClipSpeed(g.graph);
  return g;
}

std::vector<glm::dvec2> ThinnedPathPoints(const Path& path, double spacing_m) {
  const auto points = path.points();
  std::vector<glm::dvec2> out;
  if (points.empty()) return out;
  const std::size_t step = static_cast<std::size_t>(
      std::max(1.0, std::floor(spacing_m / path.spacing_m() + 1e-9)));
  out.reserve(points.size() / step + 2);
  for (std::size_t i = 0; i < points.size(); i += step)
    out.push_back(points[i]);
  if ((points.size() - 1) % step != 0) out.push_back(points.back());
  return out;
}

double FollowToleranceFor(const Path& drawn, double tolerance_m,
                          double walkable_radius_m) {
  const auto points = drawn.points();
  if (points.empty()) return tolerance_m;
  glm::dvec2 lo = points.front(), hi = points.front();
  for (const glm::dvec2& p : points) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const double size_m = glm::length(hi - lo);
  const double share = search_parameters::kFollowToleranceShareOfSize * size_m;
  const double walkable =
      std::min(kWalkableMaxMissRadii * std::max(0.0, walkable_radius_m),
               search_parameters::kFollowToleranceFloorShareOfSize * size_m);
  return std::min(tolerance_m, std::max(share, walkable));
}

Outcome PathOutcome(const SearchResult& search, const SynthesisMetrics& m,
                    double follow_tolerance_m) {
  if (search.cancelled) return Outcome::kCancelled;
  if (search.motion_cap) return Outcome::kMotionCap;
  if (search.overshoot) return Outcome::kOvershoot;
  if (search.diverged || !search.halted ||
      m.max_cross_track_m > follow_tolerance_m ||
      m.max_path_miss_m > follow_tolerance_m) {
    return Outcome::kCannotFollow;
  }
  if (search.expansion_guard || search.time_guard) return Outcome::kGuard;
  return Outcome::kReachedEnd;
}

absl::StatusOr<SynthesisResult> SynthesizePath(
    const PreparedGraph& g, const Path& path, const SearchOptions& search,
    const SynthesisOptions& options, const MotionChunkCallback& on_chunk) {
  if (absl::Status s = search_parameters::kFollowTolerance.Check(
          options.follow_tolerance_m, "follow_tolerance_m");
      !s.ok()) {
    return s;
  }
  const Clock::time_point t0 = Clock::now();
  double first_chunk_wall_s = -1;
  const MotionOptions& mo = options.motion;
  MotionStream stream(g.graph, g.contacts, mo.cleanup, mo.footskate,
                      mo.transition_blend,
                      g.source_stats.rotation_speed_max_rad_s);
  int delivered = 0;
  bool stopped = false, finished = false;
  absl::StatusOr<SearchResult> found = SearchPath(
      g.graph, g.tracks, path, search, [&](const SearchChunk& chunk) {
        stream.Append(chunk.edges);
        if (chunk.final) {
          stream.Finish();
          finished = true;
        }
        if (first_chunk_wall_s < 0) first_chunk_wall_s = SecondsSince(t0);
        const double progress =
            path.length_m() > 0 ? chunk.arc_m / path.length_m() : 1.0;
        stopped = !Deliver(stream, on_chunk, progress, chunk.final, delivered);
        return !stopped;
      });
  if (!found.ok()) return found.status();
  if ((stopped || found->cancelled) && !mo.finish_when_stopped) {
    SynthesisResult result;
    result.search = *std::move(found);
    result.search.cancelled = true;
    result.metrics.outcome = Outcome::kCancelled;
    return result;
  }
  // A search that ended without a final chunk (cancelled): the frames still
  // held back become final, and the caller sees them unless it stopped.
  if (!finished) {
    stream.Finish();
    if (!stopped && !found->cancelled && delivered < stream.final_frames()) {
      stopped = !Deliver(stream, on_chunk, 1.0, true, delivered);
    }
  }

  SynthesisResult result;
  result.search = *std::move(found);
  result.search.cancelled |= stopped;
  result.walk = std::move(result.search.walk);
  result.search.walk = Walk{};
  result.motion = stream.ReleaseMotion();
  result.contacts = stream.ReleaseContacts();
  const std::vector<double> deviations =
      WalkDeviations(g.graph, g.tracks, path, result.walk);
  result.metrics =
      ComputeMetrics(g.graph, g.contacts, result.walk, result.motion,
                     deviations, &path, &g.source_stats);
  result.metrics.max_path_miss_m =
      MaxPathMissM(result.motion, path, search.halt_radius_m);
  AddMotionNumbers(stream, mo, g.source_stats, result.metrics);
  AddSearchNumbers(result.search, std::max(0.0, first_chunk_wall_s),
                   result.metrics);
  result.metrics.path_points = ThinnedPathPoints(path, 0.05);
  result.metrics.path_length_m = path.length_m();
  result.metrics.followed_path_points =
      ThinnedPathPoints(result.search.followed_path, 0.05);
  result.metrics.followed_path_length_m =
      result.search.followed_path.length_m();
  result.metrics.follow_tolerance_m = FollowToleranceFor(
      path, options.follow_tolerance_m, search.min_turn_radius_m);
  result.metrics.outcome = PathOutcome(result.search, result.metrics,
                                       result.metrics.follow_tolerance_m);
  return result;
}

absl::StatusOr<SynthesisResult> SynthesizeRandomWalk(
    const PreparedGraph& g, const RandomWalkOptions& options,
    const MotionChunkCallback& on_chunk) {
  if (!(options.chunk_s > 0)) {
    return absl::InvalidArgumentError("chunk_s must be > 0");
  }
  absl::StatusOr<Walk> walk =
      RandomWalk(g.graph, options.seconds, options.seed);
  if (!walk.ok()) return walk.status();
  const Clock::time_point t0 = Clock::now();
  // RandomWalk plays whole edges; cut the last one so exactly the frames asked
  // for are produced (the tolerance keeps seconds = frames / rate from
  // rounding up to one frame more).
  int wanted = std::max(
      1, static_cast<int>(
             std::ceil(options.seconds * g.graph.frame_rate_hz() - 1e-6)));
  if (options.max_frames > 0) wanted = std::min(wanted, options.max_frames);
  int total = 0;
  std::size_t kept = 0;
  while (kept < walk->edges.size() && total < wanted) {
    PlacedEdge& e = walk->edges[kept++];
    e.num_frames = std::min(e.num_frames, wanted - total);
    total += e.num_frames;
  }
  walk->edges.resize(kept);

  SynthesisResult result;
  const MotionOptions& mo = options.motion;
  MotionStream stream(g.graph, g.contacts, mo.cleanup, mo.footskate,
                      mo.transition_blend,
                      g.source_stats.rotation_speed_max_rad_s);
  const int piece = std::max(
      1,
      static_cast<int>(std::lround(options.chunk_s * g.graph.frame_rate_hz())));
  std::size_t next = 0;
  int delivered = 0;
  double first_chunk_wall_s = -1;
  bool cancelled = false;
  while (next < walk->edges.size()) {
    if (options.cancel != nullptr && options.cancel->load()) {
      cancelled = true;
      break;
    }
    std::size_t end = next;
    int frames = 0;
    while (end < walk->edges.size() && frames < piece) {
      frames += walk->edges[end++].num_frames;
    }
    stream.Append(
        std::span<const PlacedEdge>(walk->edges).subspan(next, end - next));
    next = end;
    const bool final = next == walk->edges.size();
    if (final) stream.Finish();
    if (first_chunk_wall_s < 0) first_chunk_wall_s = SecondsSince(t0);
    const double progress =
        static_cast<double>(stream.num_frames()) / std::max(1, total);
    if (!Deliver(stream, on_chunk, progress, final, delivered)) {
      cancelled = true;
      break;
    }
  }
  if (cancelled && !mo.finish_when_stopped) {
    result.search.cancelled = true;
    result.metrics.outcome = Outcome::kCancelled;
    return result;
  }
  if (next < walk->edges.size() || cancelled) stream.Finish();
  // The walk as played (a cancel keeps only the edges made).
  walk->edges.resize(next);
  result.walk = *std::move(walk);
  result.motion = stream.ReleaseMotion();
  result.contacts = stream.ReleaseContacts();
  result.metrics = ComputeMetrics(g.graph, g.contacts, result.walk,
                                  result.motion, {}, nullptr, &g.source_stats);
  AddMotionNumbers(stream, mo, g.source_stats, result.metrics);
  result.metrics.first_chunk_wall_s = std::max(0.0, first_chunk_wall_s);
  result.search.cancelled = cancelled;
  result.metrics.outcome =
      cancelled ? Outcome::kCancelled : Outcome::kCompleted;
  return result;
}

}  // namespace motiongraph
