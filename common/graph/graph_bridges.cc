// The "bridge" stage of a graph build (graph_build_stages.h): transitions
// between motion kinds that no kept transition joins. On subject 16's walks
// and runs at the automatic threshold (0.145 m) no walk blends into a run nor
// back, so a path asking to walk and then run could only be walked; the
// closest pairs of windows between kept walks and kept runs lie a little
// above the threshold. This stage adds the best few of them as transitions
// flagged `bridge`, after a first pruning has said which stretches are kept,
// and then places nodes, connects edges and prunes again. Pruning ignores
// bridges, so the kept motion and every locomotion core stay as they were
// (checked: a bridge that would change the kept frames is not kept); only a
// search whose path asks for one kind and then the other uses them
// (common/synthesis/usable_edges.cc).
//
// RMS distance alone does not say a blend is smooth: a pair close on average
// can hold one limb far apart (bridges of 0.18-0.20 m between fewer clips
// turned a joint 1.5x faster than it ever turns in the source), so a bridge
// whose blend turns any joint faster than that joint's fastest
// frame-to-frame turn in the database is not taken.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_format.h"
#include "common/base/status_macros.h"
#include "common/graph/graph_build_stages.h"
#include "common/graph/transition.h"

namespace motiongraph::build {
namespace {

using KindPair = std::pair<std::string, std::string>;

KindPair PairOf(std::string x, std::string y) {
  if (y < x) std::swap(x, y);
  return {std::move(x), std::move(y)};
}

// Per database frame: whether a kept segment edge plays it.
std::vector<char> KeptFrames(const BuildState& s) {
  std::vector<char> kept(s.db->num_frames(), 0);
  for (int i = 0; i < s.first_transition_edge; ++i) {
    const GraphEdge& e = s.edges[i];
    if (s.node_map[e.from] < 0 || s.node_map[e.to] < 0) continue;
    std::fill_n(kept.begin() + e.pool_begin, e.num_frames, 1);
  }
  return kept;
}

// Whether a transition may arrive at window start `f` or leave from it and
// go on: frames f - 1 (the way in) to f + k (the way on) are all kept and in
// one clip.
bool WindowKept(const BuildState& s, const std::vector<char>& kept, int f) {
  const int c = s.db->ClipOf(f);
  if (f - 1 < s.db->clip_begin(c) || f + s.k >= s.db->clip_end(c)) return false;
  return std::all_of(kept.begin() + f - 1, kept.begin() + f + s.k + 1,
                     [](char k) { return k != 0; });
}

// The ordered pairs of kinds some kept transition leads from one to the
// other.
std::set<KindPair> JoinedKinds(const BuildState& s) {
  const std::vector<std::string>& labels = *s.clip_labels;
  std::set<KindPair> joined;
  for (std::size_t i = s.first_transition_edge; i < s.edges.size(); ++i) {
    const GraphEdge& e = s.edges[i];
    if (s.node_map[e.from] < 0 || s.node_map[e.to] < 0) continue;
    const std::string& from = labels[s.nodes[e.from].clip];
    const std::string& to = labels[e.clip];
    if (from != to) joined.emplace(from, to);
  }
  return joined;
}

// The pairs of kinds (each once, in name order) with kept motion that no
// kept transition leads between, one way or the other.
std::set<KindPair> UnjoinedKinds(const BuildState& s,
                                 const std::vector<char>& kept) {
  const std::vector<std::string>& labels = *s.clip_labels;
  std::set<std::string> kinds;
  for (int c = 0; c < s.db->num_clips(); ++c) {
    if (labels[c].empty()) continue;
    if (std::any_of(kept.begin() + s.db->clip_begin(c),
                    kept.begin() + s.db->clip_end(c),
                    [](char k) { return k != 0; }))
      kinds.insert(labels[c]);
  }
  const std::set<KindPair> joined = JoinedKinds(s);
  std::set<KindPair> out;
  for (const std::string& a : kinds) {
    for (const std::string& b : kinds) {
      if (a < b && (!joined.count({a, b}) || !joined.count({b, a})))
        out.emplace(a, b);
    }
  }
  return out;
}

// Radians between two unit quaternions.
double AngleBetween(const glm::quat& p, const glm::quat& q) {
  const double d =
      std::min(1.0, std::fabs(static_cast<double>(glm::dot(p, q))));
  return 2.0 * std::acos(d);
}

// The database's frames in one pool (as FrameArrays wants them), and per
// joint the largest turn between consecutive frames of a clip (radians per
// frame; the root, whose heading the alignment turns, is left out).
struct SourceMotion {
  std::vector<glm::vec3> root;
  std::vector<glm::quat> rotations;
  int num_joints = 0;
  std::vector<double> max_turn;

  explicit SourceMotion(const ClipDatabase& db)
      : num_joints(db.skeleton().num_joints()), max_turn(num_joints, 0.0) {
    for (const Clip& c : db.clips()) {
      root.insert(root.end(), c.root_positions.begin(), c.root_positions.end());
      rotations.insert(rotations.end(), c.local_rotations.begin(),
                       c.local_rotations.end());
      for (int f = 1; f < c.num_frames(); ++f) {
        for (int j = 1; j < num_joints; ++j) {
          max_turn[j] =
              std::max(max_turn[j],
                       AngleBetween(c.local_rotations[(f - 1) * num_joints + j],
                                    c.local_rotations[f * num_joints + j]));
        }
      }
    }
  }
  const glm::quat& at(int frame, int joint) const {
    return rotations[static_cast<std::size_t>(frame) * num_joints + joint];
  }
};

// Whether the transition leaving at window start `a` into window `b` (blended
// with `align`) turns no joint faster than the source does: over the frame
// before the window, the k blended frames and the frame the walk goes on to.
bool BlendIsSmooth(const BuildState& s, const SourceMotion& m, int a, int b,
                   const PlanarTransform& align) {
  // Rounding slack for joints that never turn (end sites).
  constexpr double kSlackRad = 1e-4;
  const int k = s.k, nj = m.num_joints;
  std::vector<glm::vec3> root(k);
  std::vector<glm::quat> blend(static_cast<std::size_t>(k) * nj);
  BlendTransition(FrameArrays{m.root, m.rotations, nj}, a, b, k, align, root,
                  blend);
  for (int j = 1; j < nj; ++j) {
    const double limit = m.max_turn[j] + kSlackRad;
    const glm::quat* prev = &m.at(a - 1, j);
    for (int f = 0; f <= k; ++f) {
      const glm::quat& q =
          f < k ? blend[static_cast<std::size_t>(f) * nj + j] : m.at(b + k, j);
      if (AngleBetween(*prev, q) > limit) return false;
      prev = &q;
    }
  }
  return true;
}

// The local minima that could bridge each pair of `pairs`: above the
// loosest accepted distance, within the cap, between windows that kept
// stretches of the two kinds arrive at and leave from.
std::map<KindPair, std::vector<Candidate>> BridgeCandidates(
    const BuildState& s, const std::vector<char>& kept,
    const std::set<KindPair>& pairs, double loosest, double cap) {
  const std::vector<std::string>& labels = *s.clip_labels;
  std::map<KindPair, std::vector<Candidate>> by_pair;
  for (const KindPair& p : pairs) by_pair[p];
  for (const Candidate& c : s.map.local_minima) {
    if (c.distance <= loosest || c.distance > cap) continue;
    const std::string& la = labels[s.db->ClipOf(c.a)];
    const std::string& lb = labels[s.db->ClipOf(c.b)];
    if (la.empty() || lb.empty() || la == lb) continue;
    auto it = by_pair.find(PairOf(la, lb));
    if (it == by_pair.end()) continue;
    if (!WindowKept(s, kept, c.a) || !WindowKept(s, kept, c.b)) continue;
    it->second.push_back(c);
  }
  return by_pair;
}

// Adds the best of `minima` (spaced out, aligned both ways, blending smoothly
// both ways) as bridges for `pair`, at most bridges_per_kind_pair of them;
// returns the report's line for the pair and counts them into s.report.
std::string AddBridges(BuildState& s, const SourceMotion& source,
                       const KindPair& pair,
                       const std::vector<Candidate>& minima, double loosest) {
  const GraphBuildOptions& o = *s.options;
  const std::string head =
      absl::StrFormat("%s and %s: no transition under the threshold joins them",
                      pair.first, pair.second);
  if (minima.empty()) {
    return absl::StrFormat(
        "%s, and no bridge: no pair of windows between their kept stretches "
        "is within %.3f m RMS (--bridge-max-rms)",
        head, o.bridge_max_rms_m);
  }
  std::vector<Candidate> best = o.min_transition_spacing_s > 0
                                    ? SpaceOut(*s.db, minima, SpacingFrames(s))
                                    : minima;
  std::stable_sort(best.begin(), best.end(),
                   [](const Candidate& x, const Candidate& y) {
                     return x.distance < y.distance;
                   });
  int added = 0, rough = 0;
  double lo = 0, hi = 0;
  for (const Candidate& c : best) {
    if (added == o.bridges_per_kind_pair) break;
    PlanarTransform forward, backward;
    // A merge whose shards did not align it (not expected: they align up to
    // the bridges' cap).
    if (!AlignBothWays(s, c, forward, backward)) continue;
    if (!BlendIsSmooth(s, source, c.a, c.b, forward) ||
        !BlendIsSmooth(s, source, c.b, c.a, backward)) {
      ++rough;
      continue;
    }
    s.transitions.push_back(
        RawTransition{c.a, c.b, c.distance, forward, /*bridge=*/true});
    s.transitions.push_back(
        RawTransition{c.b, c.a, c.distance, backward, /*bridge=*/true});
    const double rms = std::sqrt(c.distance / s.window_weight);
    lo = added == 0 ? rms : std::min(lo, rms);
    hi = std::max(hi, rms);
    ++added;
  }
  if (added == 0) {
    return absl::StrFormat(
        "%s, and no bridge: %d pairs of windows within %.3f m RMS, none "
        "blending without turning a joint faster than the source does",
        head, rough, o.bridge_max_rms_m);
  }
  s.report.bridges += 2 * added;
  return absl::StrFormat(
      "%s; %d bridges each way, RMS %.3f-%.3f m (the loosest transition %.3f "
      "m; %d rougher blends left out), used only by paths asking for one and "
      "then the other",
      head, added, lo, hi, std::sqrt(loosest / s.window_weight), rough);
}

// Places nodes, connects edges and prunes again for the current transitions.
absl::Status Rebuild(BuildState& s) {
  MG_RETURN_IF_ERROR(PlaceNodes(s));
  MG_RETURN_IF_ERROR(ConnectEdges(s));
  return PruneGraph(s);
}

}  // namespace

absl::Status BridgeKinds(BuildState& s) {
  const GraphBuildOptions& o = *s.options;
  s.report.bridges = 0;
  s.report.bridge_pairs.clear();
  // Without pruning there is no kept motion to bridge (--no-prune).
  if (!MayBridge(s) || s.accepted.empty()) return absl::OkStatus();
  const std::vector<char> kept = KeptFrames(s);
  const std::set<KindPair> pairs = UnjoinedKinds(s, kept);
  if (pairs.empty()) return absl::OkStatus();
  double loosest = 0;
  for (const Candidate& c : s.accepted) loosest = std::max(loosest, c.distance);
  const double cap = o.bridge_max_rms_m * o.bridge_max_rms_m * s.window_weight;
  const std::size_t unbridged = s.transitions.size();
  const SourceMotion source(*s.db);
  for (const auto& [pair, minima] :
       BridgeCandidates(s, kept, pairs, loosest, cap))
    s.report.bridge_pairs.push_back(
        AddBridges(s, source, pair, minima, loosest));
  if (s.report.bridges == 0) return absl::OkStatus();
  MG_RETURN_IF_ERROR(Rebuild(s));
  // Nodes at the bridges' ends split kept segments; were one to fall on no
  // cycle, pruning would drop motion it kept before: then no bridges.
  if (KeptFrames(s) != kept) {
    s.transitions.resize(unbridged);
    s.report.bridges = 0;
    s.report.bridge_pairs = {
        "no bridges: their nodes would have cut kept motion off its cycles"};
    return Rebuild(s);
  }
  s.report.transitions = static_cast<int>(s.transitions.size());
  return absl::OkStatus();
}

}  // namespace motiongraph::build
