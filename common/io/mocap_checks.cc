// Jump splitting, figure sizes, skeleton groups and unit checks after loading.
#include "common/io/mocap_checks.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "common/base/file_io.h"
#include "common/base/order_statistics.h"
#include "common/motion/foot_contacts.h"
#include "common/motion/kinematics.h"

namespace motiongraph {
namespace {

// The upper median (rank n / 2).
double Median(std::vector<double> v) { return ValueAtRank(v, v.size() / 2); }

// Reports the jumps of every clip and, if asked, replaces it by its pieces.
// The lines go to the collection and to the (first piece of the) clip.
void SplitAtJumps(const MocapLoadOptions& o, MocapCollection& m) {
  std::vector<LoadedClip> out;
  for (LoadedClip& c : m.clips) {
    const Skeleton& sk = *m.skeletons[c.skeleton_index].skeleton;
    // Limits in proportion to the figure (a wrong unit is warned about once
    // by CheckGroup, not at every frame here).
    const double stature = MeasureFigure(sk, c.clip).stature;
    const double scale = stature > 0 ? std::max(1.0, stature / 1.75) : 1.0;
    const std::vector<ClipJump> jumps =
        FindClipJumps(sk, c.clip, o.jumps, scale);
    if (jumps.empty()) {
      out.push_back(std::move(c));
      continue;
    }
    std::vector<std::string> warnings, notes;
    for (const ClipJump& j : jumps) {
      warnings.push_back(absl::StrFormat(
          "%s: frames %d-%d: %s%s", BaseName(c.clip.source_path), j.frame - 1,
          j.frame, j.what,
          o.split_at_jumps ? ": no transition blends across it"
                           : ": kept (splitting is off)"));
    }
    std::vector<ClipPiece> pieces;
    if (o.split_at_jumps) {
      std::vector<std::string> dropped;
      pieces = SplitClipAtJumps(c.clip, jumps, o.jumps, &dropped);
      std::vector<std::string> kept;
      for (const ClipPiece& p : pieces) {
        kept.push_back(
            absl::StrFormat("%s (frames %d-%d)", p.clip.name, p.first_frame,
                            p.first_frame + p.clip.num_frames() - 1));
      }
      notes.push_back(absl::StrFormat(
          "%s: %s at %d jump%s%s", c.take,
          pieces.size() == 1 ? "trimmed" : "split", jumps.size(),
          jumps.size() == 1 ? "" : "s",
          kept.empty() ? ", nothing left"
                       : absl::StrCat(": ", absl::StrJoin(kept, ", "))));
    } else {
      pieces.push_back({std::move(c.clip), 0});
    }
    m.warnings.insert(m.warnings.end(), warnings.begin(), warnings.end());
    m.notes.insert(m.notes.end(), notes.begin(), notes.end());
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      LoadedClip piece;
      piece.skeleton_index = c.skeleton_index;
      piece.take = c.take;
      piece.clip = std::move(pieces[i].clip);
      if (i == 0) {
        piece.warnings = warnings;
        piece.notes = notes;
      }
      out.push_back(std::move(piece));
    }
  }
  m.clips = std::move(out);
}

void Group(const MocapLoadOptions& o, MocapCollection& m) {
  std::vector<std::shared_ptr<const Skeleton>> skeletons;
  std::vector<std::string> labels;
  for (const LoadedSkeleton& s : m.skeletons) {
    skeletons.push_back(s.skeleton);
    labels.push_back(BaseName(s.path));
  }
  SkeletonGrouping g = GroupSkeletons(skeletons, labels, o.match);
  for (SkeletonGroup& sg : g.groups) {
    MocapGroup mg;
    mg.skeletons = std::move(sg);
    m.groups.push_back(std::move(mg));
  }
  for (std::size_t c = 0; c < m.clips.size(); ++c) {
    LoadedClip& clip = m.clips[c];
    clip.group = g.group_of[clip.skeleton_index];
    MocapGroup& group = m.groups[clip.group];
    group.clips.push_back(static_cast<int>(c));
    group.warnings.insert(group.warnings.end(), clip.warnings.begin(),
                          clip.warnings.end());
    group.notes.insert(group.notes.end(), clip.notes.begin(), clip.notes.end());
  }
}

// Stature, up-axis and floor checks of one group.
void CheckGroup(const MocapLoadOptions& o, MocapCollection& m, int g) {
  MocapGroup& group = m.groups[g];
  if (group.clips.empty()) return;
  std::vector<double> stature, floor, extent_y, extent_h;
  for (int c : group.clips) {
    const FigureSize& f = m.clips[c].figure;
    stature.push_back(f.stature);
    floor.push_back(f.floor);
    extent_y.push_back(f.extent_y);
    extent_h.push_back(f.extent_horizontal);
  }
  group.stature_m = Median(stature);
  group.floor_m = Median(floor);
  const LoadedSkeleton& first = m.skeletons[group.skeletons.members[0]];
  const std::string who = absl::StrFormat(
      "skeleton '%s' (%s%s)", group.skeletons.name, BaseName(first.path),
      group.skeletons.members.size() > 1
          ? absl::StrCat(" and ", group.skeletons.members.size() - 1,
                         " more files")
          : "");
  auto warn = [&](std::string line) {
    group.warnings.push_back(line);
    m.warnings.push_back(std::move(line));
  };
  const double h = group.stature_m;
  // A Z-up file read as Y-up stands on its XY plane: short along Y, long
  // along a horizontal axis. Then its height and feet along Y mean nothing,
  // so the advice is the up axis, with what the figure would measure with it.
  const double ey = Median(extent_y), eh = Median(extent_h);
  const bool looks_z_up =
      o.up_axis == UpAxis::kY && eh > 1.5 * ey && ey < kMinFigureHeightM;
  if (looks_z_up) {
    Clip upright = m.clips[group.clips[0]].clip;
    ConvertZUpToYUp(upright);
    const FigureSize f = MeasureFigure(*first.skeleton, upright);
    warn(absl::StrFormat(
        "%s: the figure spans %.2f m horizontally but %.2f m vertically: it "
        "may be lying down or Z-up (with --up-axis z it stands %.2f m tall, "
        "feet at %.2f m)",
        who, eh, ey, f.stature, f.floor));
  }
  if (!(h >= kMinFigureHeightM && h <= kMaxFigureHeightM)) {
    std::string advice;
    const double mpu = first.skeleton->source().metres_per_unit;
    const UnitGuess better = GuessLengthUnit(h / mpu);
    if (looks_z_up) {
      advice = ": measured along Y, which looks wrong (see --up-axis z)";
    } else if (first.skeleton->source().format == SourceFormat::kBvh) {
      advice = better.plausible ? absl::StrFormat(
                                      ": if the file is in %s, pass "
                                      "--bvh-scale %.6g (a %.2f m figure)",
                                      better.unit_name, better.metres_per_unit,
                                      better.stature_m)
                                : ": check --bvh-scale and --up-axis";
    } else {
      advice = ": check the ASF's :units line and --up-axis";
    }
    warn(absl::StrFormat(
        "%s: the figure is %.3g m tall in %s, outside the %.1f-%.1f m of a "
        "person%s",
        who, h, first.units, kMinFigureHeightM, kMaxFigureHeightM, advice));
  }
  if (std::fabs(group.floor_m) > std::max(0.1, 0.1 * h)) {
    warn(absl::StrFormat(
        "%s: its feet are at y = %.2f m, not on the floor y = 0 (a graph "
        "does not need it, but check the units and the up axis)",
        who, group.floor_m));
  }
}

// The rate of AMC files, which carry none, is a guess (--amc-fps, 120 Hz as
// CMU's); read at twice the real rate every motion plays at double speed.
// Heights do not depend on the rate, so two measures of a clip's moving
// frames (root at least kMovingMps) tell, one per gait:
//  - a walk (never both feet off the floor) strides at most about once a
//    second per leg: subject 16's walks 0.71-1.13, read at 240 Hz 1.37-2.62
//    (a stride: the ankle lifts kLiftM above its floor level, the 5th
//    percentile of its heights in the clip, after coming within kDownM);
//  - a run (both feet off the floor in at least kFlightShare of its frames)
//    falls no faster than gravity: the root's downward acceleration, 95th
//    percentile over 0.05 s steps, 1.0-1.1 g in subject 16's runs, 2.8-3.4 g
//    read at 240 Hz.
// When most of a group's measured clips are beyond these, a warning names
// --amc-fps. (Foot contacts, tried first, found no plant at all in runs read
// at twice their rate.)
constexpr double kMovingMps = 0.5;
constexpr double kLiftM = 0.06;
constexpr double kDownM = 0.03;
constexpr double kFlightShare = 0.01;
constexpr double kMaxWalkStridesPerSecond = 1.3;
constexpr double kMaxRunFallG = 1.6;
constexpr double kGravityMps2 = 9.81;

struct GaitSpeed {
  bool measured = false;
  bool runs = false;
  double strides_per_s = 0;
  double fall_g = 0;
};

GaitSpeed MeasureGaitSpeed(const Skeleton& skeleton, const Clip& clip) {
  GaitSpeed out;
  const std::vector<FootLeg> legs = FindLegs(skeleton);
  const int n = clip.num_frames(), joints = skeleton.num_joints();
  const double hz = clip.frame_rate_hz;
  const int half = std::max(1, static_cast<int>(0.125 * hz));
  const int step = std::max(1, static_cast<int>(std::lround(0.05 * hz)));
  if (legs.empty() || n <= 2 * std::max(half, step)) return out;
  std::vector<std::uint8_t> moving(n, 0);
  int moving_frames = 0;
  for (int f = half; f + half < n; ++f) {
    const glm::vec3 d =
        clip.root_positions[f + half] - clip.root_positions[f - half];
    moving[f] = std::hypot(d.x, d.z) * hz / (2 * half) >= kMovingMps;
    moving_frames += moving[f];
  }
  const double moving_s = moving_frames / hz;
  if (moving_s < 0.5) return out;
  out.measured = true;
  std::vector<glm::vec3> world(static_cast<std::size_t>(n) * joints);
  ForwardKinematicsClip(skeleton, clip, world);
  const auto height = [&](int f, int j) {
    return static_cast<double>(
        world[static_cast<std::size_t>(f) * joints + j].y);
  };
  const auto floor_of = [&](int j) {
    std::vector<double> h(n);
    for (int f = 0; f < n; ++f) h[f] = height(f, j);
    return ValueAtRank(h, n / 20);
  };
  // Strides, and frames with no ankle or toe near its floor (flight).
  int strides = 0;
  std::vector<std::uint8_t> foot_down(n, 0);
  for (const FootLeg& leg : legs) {
    const double ankle_floor = floor_of(leg.ankle);
    bool down = false;
    for (int f = 0; f < n; ++f) {
      const double h = height(f, leg.ankle) - ankle_floor;
      if (h < kDownM) {
        down = true;
        foot_down[f] = 1;
      } else if (down && h > kLiftM) {
        down = false;
        strides += moving[f];
      }
    }
    if (leg.toe >= 0) {
      const double toe_floor = floor_of(leg.toe);
      for (int f = 0; f < n; ++f)
        foot_down[f] |= height(f, leg.toe) - toe_floor < kDownM;
    }
  }
  int flight = 0;
  for (int f = 0; f < n; ++f) flight += moving[f] && !foot_down[f];
  out.runs = flight >= kFlightShare * moving_frames;
  out.strides_per_s = strides / (legs.size() * moving_s);
  // Downward acceleration of the root over moving frames.
  std::vector<double> fall;
  const double dt = step / hz;
  for (int f = step; f + step < n; ++f) {
    if (!moving[f]) continue;
    fall.push_back(-(clip.root_positions[f + step].y -
                     2.0f * clip.root_positions[f].y +
                     clip.root_positions[f - step].y) /
                   (dt * dt * kGravityMps2));
  }
  if (!fall.empty()) out.fall_g = ValueAtRank(fall, fall.size() * 95 / 100);
  return out;
}

// Warns, naming --amc-fps, when most clips of a group read from AMC files
// move faster than their gait allows.
void CheckAmcRate(const MocapLoadOptions& o, MocapCollection& m, int g) {
  MocapGroup& group = m.groups[g];
  const LoadedSkeleton& first = m.skeletons[group.skeletons.members[0]];
  if (first.skeleton->source().format != SourceFormat::kAsf) return;
  int measured = 0, fast_walks = 0, fast_runs = 0;
  std::vector<double> walk_strides, run_falls;
  for (int c : group.clips) {
    const GaitSpeed s = MeasureGaitSpeed(*first.skeleton, m.clips[c].clip);
    if (!s.measured) continue;
    ++measured;
    if (s.runs) {
      run_falls.push_back(s.fall_g);
      fast_runs += s.fall_g > kMaxRunFallG;
    } else {
      walk_strides.push_back(s.strides_per_s);
      fast_walks += s.strides_per_s > kMaxWalkStridesPerSecond;
    }
  }
  if (measured == 0 || 2 * (fast_walks + fast_runs) <= measured) return;
  std::vector<std::string> why;
  if (fast_walks > 0) {
    why.push_back(absl::StrFormat(
        "%d walks stride %.1f times a second per leg in the median (people "
        "walk at most about %.1f)",
        fast_walks, Median(walk_strides), kMaxWalkStridesPerSecond));
  }
  if (fast_runs > 0) {
    why.push_back(absl::StrFormat(
        "%d runs fall at %.1f g in the median (a runner in flight falls at "
        "1 g)",
        fast_runs, Median(run_falls)));
  }
  const std::string line = absl::StrFormat(
      "skeleton '%s': read at %.6g Hz (AMC files carry no frame rate), %d of "
      "%d clips move faster than people can: %s; if these files were "
      "recorded at a lower rate, give it with --amc-fps",
      group.skeletons.name, o.amc_frame_rate_hz, fast_walks + fast_runs,
      measured, absl::StrJoin(why, "; "));
  group.warnings.push_back(line);
  m.warnings.push_back(line);
}

}  // namespace

void CheckAndGroupMocap(const MocapLoadOptions& o, MocapCollection& m) {
  SplitAtJumps(o, m);
  for (LoadedClip& c : m.clips) {
    c.figure = MeasureFigure(*m.skeletons[c.skeleton_index].skeleton, c.clip);
  }
  Group(o, m);
  for (int g = 0; g < static_cast<int>(m.groups.size()); ++g) {
    CheckGroup(o, m, g);
    CheckAmcRate(o, m, g);
  }
}

}  // namespace motiongraph
