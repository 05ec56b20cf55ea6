// Foot contact detection: legs by name, hysteresis on height and speed, and a
// flicker filter (see foot_contacts.h).
#include "common/motion/foot_contacts.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "common/base/order_statistics.h"
#include "common/motion/kinematics.h"

namespace motiongraph {
namespace {

bool IsAnkleName(const std::string& name) {
  const std::string n = absl::AsciiStrToLower(name);
  return (absl::StrContains(n, "foot") || absl::StrContains(n, "ankle")) &&
         !absl::StrContains(n, "toe");
}

// Frames of a duration at a rate, at least `min`.
int Frames(double seconds, double rate_hz, int min) {
  return std::max(min, static_cast<int>(std::lround(seconds * rate_hz)));
}

// Closes gaps shorter than `min_gap` frames between two runs of 1s, then
// clears runs shorter than `min_run` frames.
void FilterRuns(std::span<std::uint8_t> flags, int min_gap, int min_run) {
  const int n = static_cast<int>(flags.size());
  int last_end = -1;  // End of the previous run of 1s, -1 before any.
  for (int f = 0; f < n;) {
    if (!flags[f]) {
      ++f;
      continue;
    }
    if (last_end >= 0 && f - last_end < min_gap) {
      std::fill(flags.begin() + last_end, flags.begin() + f, 1);
    }
    while (f < n && flags[f]) ++f;
    last_end = f;
  }
  for (int f = 0; f < n;) {
    if (!flags[f]) {
      ++f;
      continue;
    }
    const int begin = f;
    while (f < n && flags[f]) ++f;
    if (f - begin < min_run)
      std::fill(flags.begin() + begin, flags.begin() + f, 0);
  }
}

}  // namespace

std::vector<FootLeg> FindLegs(const Skeleton& s) {
  std::vector<FootLeg> legs;
  const auto parents = s.parents();
  for (int j = 1; j < s.num_joints(); ++j) {
    if (s.is_end_site()[j] || !IsAnkleName(s.names()[j])) continue;
    const int knee = parents[j];
    const int hip = knee > 0 ? parents[knee] : -1;
    if (hip <= 0) continue;
    FootLeg leg{hip, knee, j, -1};
    for (int c = j + 1; c < s.num_joints(); ++c) {
      if (parents[c] != j) continue;
      if (!s.is_end_site()[c]) {
        leg.toe = c;
        break;
      }
      if (leg.toe < 0) leg.toe = c;
    }
    legs.push_back(leg);
  }
  return legs;
}

std::vector<ContactPoint> ContactPointsOf(std::span<const FootLeg> legs) {
  std::vector<ContactPoint> points;
  for (std::size_t i = 0; i < legs.size(); ++i) {
    points.push_back({legs[i].ankle, ContactKind::kAnkle, static_cast<int>(i)});
    if (legs[i].toe >= 0)
      points.push_back({legs[i].toe, ContactKind::kToe, static_cast<int>(i)});
  }
  return points;
}

void DetectPointContacts(std::span<const glm::vec3> p, double rate_hz,
                         ContactKind kind, const FootContactParams& o,
                         std::span<std::uint8_t> out) {
  const int n = static_cast<int>(p.size());
  if (n == 0) return;
  // Floor level: a low percentile of the heights.
  std::vector<float> heights(n);
  for (int f = 0; f < n; ++f) heights[f] = p[f].y;
  const int rank = std::clamp(
      static_cast<int>(std::floor(o.floor_percentile * (n - 1))), 0, n - 1);
  const double floor_y = ValueAtRank(heights, rank);
  const bool ankle = kind == ContactKind::kAnkle;
  const double enter_h = ankle ? o.ankle_enter_height_m : o.toe_enter_height_m;
  const double exit_h = ankle ? o.ankle_exit_height_m : o.toe_exit_height_m;
  const int half = Frames(o.speed_window_s, rate_hz, 1);
  bool in = false;
  for (int f = 0; f < n; ++f) {
    const int a = std::max(0, f - half), b = std::min(n - 1, f + half);
    const double v = b > a ? glm::length(p[b] - p[a]) * rate_hz / (b - a) : 0.0;
    const double h = p[f].y - floor_y;
    in = in ? !(v > o.exit_speed_m_s || h > exit_h)
            : (v < o.enter_speed_m_s && h < enter_h);
    out[f] = in ? 1 : 0;
  }
  FilterRuns(out, Frames(o.min_gap_s, rate_hz, 1),
             Frames(o.min_plant_s, rate_hz, 1));
}

namespace {

// Appends one clip's flags (frames x points) to `table`.
void AppendClip(const Skeleton& s, const Clip& clip, FootContactTable& table) {
  const int nj = s.num_joints();
  const int n = clip.num_frames();
  const std::size_t np = table.points.size();
  const std::size_t base = table.flags.size();
  table.flags.resize(base + static_cast<std::size_t>(n) * np, 0);
  table.num_frames += n;
  if (np == 0 || n == 0) return;
  std::vector<glm::vec3> positions(static_cast<std::size_t>(n) * nj);
  ForwardKinematicsClip(s, clip, positions);
  std::vector<glm::vec3> track(n);
  std::vector<std::uint8_t> flags(n);
  for (std::size_t i = 0; i < np; ++i) {
    const int j = table.points[i].joint;
    for (int f = 0; f < n; ++f)
      track[f] = positions[static_cast<std::size_t>(f) * nj + j];
    DetectPointContacts(track, clip.frame_rate_hz, table.points[i].kind,
                        table.params, flags);
    for (int f = 0; f < n; ++f)
      table.flags[base + static_cast<std::size_t>(f) * np + i] = flags[f];
  }
}

}  // namespace

FootContactTable DetectClipContacts(const Skeleton& skeleton, const Clip& clip,
                                    const FootContactParams& params) {
  FootContactTable table;
  table.params = params;
  table.points = ContactPointsOf(FindLegs(skeleton));
  if (table.points.size() > kMaxContactPoints) table.points.clear();
  AppendClip(skeleton, clip, table);
  return table;
}

FootContactTable DetectDatabaseContacts(const ClipDatabase& db,
                                        const FootContactParams& params) {
  FootContactTable table;
  table.params = params;
  table.points = ContactPointsOf(FindLegs(db.skeleton()));
  if (table.points.size() > kMaxContactPoints) table.points.clear();
  table.flags.reserve(static_cast<std::size_t>(db.num_frames()) *
                      table.points.size());
  for (const Clip& clip : db.clips()) AppendClip(db.skeleton(), clip, table);
  return table;
}

absl::Status ValidateContactTable(const FootContactTable& t, const Skeleton& s,
                                  int num_frames) {
  auto bad = [](auto... what) {
    return absl::InvalidArgumentError(absl::StrCat("foot contacts: ", what...));
  };
  if (t.points.empty() && t.flags.empty()) return absl::OkStatus();
  if (t.num_frames != num_frames) {
    return bad("cover ", t.num_frames, " frames; the database has ",
               num_frames);
  }
  if (t.flags.size() != static_cast<std::size_t>(num_frames) * t.points.size())
    return bad(t.flags.size(), " flags for ", num_frames, " frames of ",
               t.points.size(), " points");
  for (std::uint8_t f : t.flags) {
    if (f > 1) return bad("a flag is neither 0 nor 1");
  }
  if (t.points.size() > kMaxContactPoints)
    return bad(t.points.size(), " points; at most ", kMaxContactPoints);
  const auto parents = s.parents();
  const int nj = s.num_joints();
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    const ContactPoint& p = t.points[i];
    if (p.joint <= 0 || p.joint >= nj || p.leg < 0 ||
        p.leg >= static_cast<int>(t.points.size())) {
      return bad("point ", i, " has joint ", p.joint, " and leg ", p.leg);
    }
    if (p.kind == ContactKind::kAnkle) {
      const int knee = parents[p.joint];
      if (knee <= 0 || parents[knee] <= 0)
        return bad("point ", i, " (", s.names()[p.joint],
                   ") has no hip and knee");
      for (std::size_t k = 0; k < i; ++k) {
        if (t.points[k].kind == ContactKind::kAnkle && t.points[k].leg == p.leg)
          return bad("leg ", p.leg, " has two ankles");
      }
    } else if (p.kind == ContactKind::kToe) {
      bool found = false;
      for (const ContactPoint& a : t.points) {
        found |= a.kind == ContactKind::kAnkle && a.leg == p.leg &&
                 parents[p.joint] == a.joint;
      }
      if (!found)
        return bad("toe point ", i, " (", s.names()[p.joint],
                   ") is not a child of its leg's ankle");
    } else {
      return bad("point ", i, " has an unknown kind");
    }
  }
  int legs = 0, ankles = 0;
  for (const ContactPoint& p : t.points) {
    legs = std::max(legs, p.leg + 1);
    ankles += p.kind == ContactKind::kAnkle;
  }
  if (ankles != legs) return bad(legs, " legs but ", ankles, " ankles");
  const FootContactParams& o = t.params;
  for (double v :
       {o.speed_window_s, o.enter_speed_m_s, o.exit_speed_m_s,
        o.ankle_enter_height_m, o.ankle_exit_height_m, o.toe_enter_height_m,
        o.toe_exit_height_m, o.floor_percentile, o.min_gap_s, o.min_plant_s}) {
    if (!std::isfinite(v) || v < 0) return bad("a parameter is not finite");
  }
  return absl::OkStatus();
}

std::vector<FootLeg> LegsOf(const FootContactTable& t, const Skeleton& s) {
  int num_legs = 0;
  for (const ContactPoint& p : t.points)
    num_legs = std::max(num_legs, p.leg + 1);
  std::vector<FootLeg> legs(num_legs);
  const auto parents = s.parents();
  for (const ContactPoint& p : t.points) {
    FootLeg& leg = legs[p.leg];
    if (p.kind == ContactKind::kAnkle) {
      leg.ankle = p.joint;
      leg.knee = parents[p.joint];
      leg.hip = parents[leg.knee];
    } else {
      leg.toe = p.joint;
    }
  }
  return legs;
}

}  // namespace motiongraph
