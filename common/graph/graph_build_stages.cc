// Stages of a graph build up to the transitions: point clouds, the distance
// map, acceptance and alignment (graph_build_stages.h).
#include "common/graph/graph_build_stages.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "absl/strings/str_format.h"
#include "common/base/status_macros.h"

namespace motiongraph::build {
namespace {

bool ByAB(const Candidate& x, const Candidate& y) {
  return x.a != y.a ? x.a < y.a : x.b < y.b;
}

WindowAlignment Align(const BuildState& s, int a, int b) {
  const FrameClouds& c = s.clouds;
  return s.options->alignment == Alignment::kOptimal
             ? AlignWindowsOptimal(c.positions, c.num_joints, c.weights, a, b,
                                   s.k)
             : AlignWindowsFirstFrame(c.positions, c.num_joints, c.weights, a,
                                      b, s.k);
}

// The fixed RMS threshold as a bound on D.
double MaxDistance(const BuildState& s) {
  const double r = s.options->max_rms_m;
  return r * r * s.window_weight;
}

}  // namespace

std::vector<Candidate> SpaceOut(const ClipDatabase& db,
                                const std::vector<Candidate>& minima, int r) {
  std::vector<Candidate> order = minima;
  std::stable_sort(order.begin(), order.end(),
                   [](const Candidate& x, const Candidate& y) {
                     return x.distance < y.distance;
                   });
  std::vector<Candidate> kept;
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> by_pair;
  for (const Candidate& c : order) {
    auto& near = by_pair[{db.ClipOf(c.a), db.ClipOf(c.b)}];
    bool close = false;
    for (const auto& [a, b] : near)
      close |= std::abs(a - c.a) < r && std::abs(b - c.b) < r;
    if (close) continue;
    near.emplace_back(c.a, c.b);
    kept.push_back(c);
  }
  std::sort(kept.begin(), kept.end(), ByAB);
  return kept;
}

int SpacingFrames(const BuildState& s) {
  return std::max(
      1, static_cast<int>(std::lround(s.options->min_transition_spacing_s *
                                      s.db->frame_rate_hz())));
}

bool ThresholdIsLocal(const GraphBuildOptions& o) {
  return o.accept == AcceptRule::kMaxRms;
}

bool MayBridge(const BuildState& s) {
  const GraphBuildOptions& o = *s.options;
  if (o.bridges_per_kind_pair <= 0 || !o.prune) return false;
  const std::vector<std::string>& labels = *s.clip_labels;
  const auto first =
      std::find_if(labels.begin(), labels.end(),
                   [](const std::string& l) { return !l.empty(); });
  return first != labels.end() &&
         std::any_of(first, labels.end(), [&](const std::string& l) {
           return !l.empty() && l != *first;
         });
}

double MaxAlignedDistance(const BuildState& s) {
  const double bridge = MayBridge(s) ? s.options->bridge_max_rms_m : 0;
  return std::max(MaxDistance(s), bridge * bridge * s.window_weight);
}

bool AlignBothWays(const BuildState& s, const Candidate& c,
                   PlanarTransform& forward, PlanarTransform& backward) {
  if (s.aligned.empty()) {
    forward = Align(s, c.a, c.b).transform;
    backward = Align(s, c.b, c.a).transform;
    return true;
  }
  auto it = std::lower_bound(s.aligned.begin(), s.aligned.end(), c,
                             [](const AlignedMinimum& m, const Candidate& x) {
                               return ByAB(m.minimum, x);
                             });
  if (it == s.aligned.end() || !(it->minimum == c)) return false;
  forward = it->forward;
  backward = it->backward;
  return true;
}

absl::Status ComputeClouds(BuildState& s) {
  s.clouds = MakeFrameClouds(*s.db, s.options->joint_weights);
  return absl::OkStatus();
}

absl::Status ComputeHeadings(BuildState& s) {
  s.clouds = FrameClouds{};
  s.clouds.root_yaw_rad = RootHeadings(*s.db);
  return absl::OkStatus();
}

absl::Status FindCandidates(BuildState& s) {
  const GraphBuildOptions& o = *s.options;
  DistanceMapOptions dm;
  dm.window_frames = s.k;
  dm.stride = o.stride;
  dm.alignment = o.alignment;
  dm.threads = o.threads;
  dm.kernel_target = o.kernel_target;
  dm.shard = s.shard;
  dm.shards = s.shards;
  dm.stop = o.stop;
  dm.progress = [&](std::int64_t done, std::int64_t total) {
    if (o.progress)
      o.progress("distance map",
                 total > 0 ? static_cast<double>(done) / total : 1.0);
  };
  MG_ASSIGN_OR_RETURN(s.map, FindLocalMinima(s.clouds, dm));
  s.report.pairs_evaluated = s.map.pairs_evaluated;
  s.report.local_minima = static_cast<int>(s.map.local_minima.size());
  s.report.kernel_target = s.map.kernel_target;
  s.report.tiles = s.map.tiles;
  return absl::OkStatus();
}

absl::Status AlignMinima(BuildState& s) {
  const bool local = ThresholdIsLocal(*s.options);
  // Bridges (graph_bridges.cc) may use minima above the threshold.
  const double max_d = MaxAlignedDistance(s);
  s.aligned.clear();
  for (const Candidate& c : s.map.local_minima) {
    if (!local || c.distance <= max_d) s.aligned.push_back({c, {}, {}});
  }
  ForChunks(s.aligned.size(), s.options->threads,
            [&](std::size_t begin, std::size_t end) {
              for (std::size_t i = begin; i < end; ++i) {
                AlignedMinimum& m = s.aligned[i];
                m.forward = Align(s, m.minimum.a, m.minimum.b).transform;
                m.backward = Align(s, m.minimum.b, m.minimum.a).transform;
              }
            });
  return absl::OkStatus();
}

absl::Status AcceptCandidates(BuildState& s) {
  const GraphBuildOptions& o = *s.options;
  const std::vector<Candidate>& minima = s.map.local_minima;
  std::vector<Candidate>& accepted = s.accepted;
  accepted.clear();
  if (o.accept == AcceptRule::kMaxRms) {
    const double max_d = MaxDistance(s);
    for (const Candidate& c : minima) {
      if (c.distance <= max_d) accepted.push_back(c);
    }
  } else if (o.accept == AcceptRule::kAuto) {
    accepted = minima;  // Chosen from below, after the spacing.
  } else {
    accepted = minima;
    std::stable_sort(accepted.begin(), accepted.end(),
                     [](const Candidate& x, const Candidate& y) {
                       return x.distance < y.distance;
                     });
    accepted.resize(
        static_cast<std::size_t>(std::ceil(o.keep_fraction * accepted.size())));
    std::sort(accepted.begin(), accepted.end(), ByAB);
  }
  if (o.min_transition_spacing_s > 0 && accepted.size() > 1)
    accepted = SpaceOut(*s.db, accepted, SpacingFrames(s));
  // The automatic threshold, and why clips would be dropped
  // (threshold_select.h).
  const ClipDatabase& db = *s.db;
  s.clip_begin.clear();
  for (int c = 0; c < db.num_clips(); ++c)
    s.clip_begin.push_back(db.clip_begin(c));
  s.clip_begin.push_back(db.num_frames());
  std::vector<std::string> clip_names;
  for (const Clip& c : db.clips()) clip_names.push_back(c.name);
  ApplyThresholdChoice(o.accept == AcceptRule::kAuto, o.prune,
                       ThresholdInput(s), o.auto_threshold, clip_names,
                       accepted, s.report.threshold, s.report.dropped_clips);
  s.report.accepted = static_cast<int>(accepted.size());
  if (accepted.empty()) {
    return absl::FailedPreconditionError(
        absl::StrFormat("no transition accepted among %d local minima: %s",
                        s.report.local_minima,
                        ThresholdAdvice(ThresholdInput(s), o.auto_threshold)));
  }
  return absl::OkStatus();
}

ThresholdSelectInput ThresholdInput(const BuildState& s) {
  return ThresholdSelectInput{
      s.clip_begin,          *s.clip_labels,  s.k,
      s.db->frame_rate_hz(), s.window_weight, s.map.local_minima};
}

absl::Status AlignTransitions(BuildState& s) {
  const std::size_t n = s.accepted.size();
  s.transitions.assign(2 * n, RawTransition{});
  std::vector<char> found(n, 1);
  ForChunks(n, s.options->threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const Candidate& c = s.accepted[i];
      PlanarTransform forward, backward;
      found[i] = AlignBothWays(s, c, forward, backward);
      if (!found[i]) continue;
      s.transitions[2 * i] = RawTransition{c.a, c.b, c.distance, forward};
      s.transitions[2 * i + 1] = RawTransition{c.b, c.a, c.distance, backward};
    }
  });
  for (std::size_t i = 0; i < n; ++i) {
    if (!found[i]) {
      return absl::InternalError(
          absl::StrFormat("no alignment for the minimum at frames %d, %d",
                          s.accepted[i].a, s.accepted[i].b));
    }
  }
  s.report.transitions = static_cast<int>(s.transitions.size());
  return absl::OkStatus();
}

}  // namespace motiongraph::build
