// The "bridge" stage of a graph build (graph_build_stages.h): transitions
// between motion kinds that no kept transition joins. On subject 16's walks
// and runs at the automatic threshold (0.145 m) no walk blends into a run nor
// back, so a path asking to walk and then run could only be walked; the
// closest pairs of windows between kept walks and kept runs lie a little
// above the threshold. This stage adds the best few of them as transitions
// flagged `bridge`, after a first pruning has said which stretches are kept,
// and then places nodes, connects edges and prunes again. RMS distance alone
// does not say a blend is smooth: a pair close on average can hold one limb
// far apart (bridges of 0.18-0.20 m between fewer clips turned a joint 1.5x
// faster than it ever turns in the source), so a bridge whose blend turns any
// joint faster than that joint's fastest frame-to-frame turn in the database
// is not taken. Pruning ignores
// bridges, so the kept motion and every locomotion core stay as they were;
// only a search whose path asks for one kind and then the other uses them
// (common/synthesis/usable_edges.cc).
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

// The pairs of kinds some kept transition already joins.
std::set<KindPair> JoinedKinds(const BuildState& s) {
  const std::vector<std::string>& labels = *s.clip_labels;
  std::set<KindPair> joined;
  for (std::size_t i = s.first_transition_edge; i < s.edges.size(); ++i) {
    const GraphEdge& e = s.edges[i];
    if (s.node_map[e.from] < 0 || s.node_map[e.to] < 0) continue;
    const std::string& from = labels[s.nodes[e.from].clip];
    const std::string& to = labels[e.clip];
    if (from != to) joined.insert(PairOf(from, to));
  }
  return joined;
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

}  // namespace

absl::Status BridgeKinds(BuildState& s) {
  const GraphBuildOptions& o = *s.options;
  const std::vector<std::string>& labels = *s.clip_labels;
  s.report.bridges = 0;
  s.report.bridge_pairs.clear();
  if (o.bridges_per_kind_pair <= 0 || !o.prune || labels.empty() ||
      s.accepted.empty())
    return absl::OkStatus();
  const ClipDatabase& db = *s.db;
  double loosest = 0;
  for (const Candidate& c : s.accepted) loosest = std::max(loosest, c.distance);
  const double cap = o.bridge_max_rms_m * o.bridge_max_rms_m * s.window_weight;
  const std::vector<char> kept = KeptFrames(s);
  const std::set<KindPair> joined = JoinedKinds(s);

  // Candidates per pair of kinds that nothing joins yet.
  std::map<KindPair, std::vector<Candidate>> by_pair;
  for (const Candidate& c : s.map.local_minima) {
    if (c.distance <= loosest || c.distance > cap) continue;
    const std::string& la = labels[db.ClipOf(c.a)];
    const std::string& lb = labels[db.ClipOf(c.b)];
    if (la.empty() || lb.empty() || la == lb) continue;
    const KindPair pair = PairOf(la, lb);
    if (joined.count(pair)) continue;
    if (!WindowKept(s, kept, c.a) || !WindowKept(s, kept, c.b)) continue;
    by_pair[pair].push_back(c);
  }
  if (by_pair.empty()) return absl::OkStatus();

  // The best few of each pair, spaced out, aligned both ways, blending
  // smoothly both ways.
  const SourceMotion source(db);
  for (auto& [pair, minima] : by_pair) {
    std::vector<Candidate> best = o.min_transition_spacing_s > 0
                                      ? SpaceOut(db, minima, SpacingFrames(s))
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
      // A merge whose shards did not align it (not expected: they align up
      // to the bridges' cap).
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
      s.report.bridge_pairs.push_back(absl::StrFormat(
          "%s and %s: no transition under the threshold joins them, and no "
          "bridge: %d pairs of windows within %.3f m RMS, none blending "
          "without turning a joint faster than the source does",
          pair.first, pair.second, rough, o.bridge_max_rms_m));
      continue;
    }
    s.report.bridges += 2 * added;
    s.report.bridge_pairs.push_back(absl::StrFormat(
        "%s and %s: no transition under the threshold joins them; %d bridges "
        "each way, RMS %.3f-%.3f m (the loosest transition %.3f m; %d rougher "
        "blends left out), used only by paths asking for one and then the "
        "other",
        pair.first, pair.second, added, lo, hi,
        std::sqrt(loosest / s.window_weight), rough));
  }
  if (s.report.bridges == 0) return absl::OkStatus();
  s.report.transitions = static_cast<int>(s.transitions.size());
  // Nodes at the bridges' ends, their edges, and pruning again (which keeps
  // what it kept: bridges join no component).
  MG_RETURN_IF_ERROR(PlaceNodes(s));
  MG_RETURN_IF_ERROR(ConnectEdges(s));
  return PruneGraph(s);
}

}  // namespace motiongraph::build
