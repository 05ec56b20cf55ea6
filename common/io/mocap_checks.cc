// Jump splitting, figure sizes, skeleton groups and unit checks after loading.
#include "common/io/mocap_checks.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "common/base/file_io.h"
#include "common/motion/foot_contacts.h"

namespace motiongraph {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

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
// CMU's): at twice the real rate every motion plays at double speed. Feet
// tell: a leg plants about once a second walking (CMU subject 16's walks
// 0.6-1.35 Hz, median 0.9) and up to about 1.5 Hz running, but walks
// recorded at 60 Hz and read at 120 plant 1.4-2.0 times a second (median
// 1.7). Above this median over a group's clips, a warning names --amc-fps.
constexpr double kMaxPlantsPerLegPerSecond = 1.5;

// Plants per leg per second of a clip while its root moves at least 0.5 m/s
// (0 if it moves for less than a second or has no legs): a leg's plant
// starts where any of its contact points becomes planted.
double PlantsPerLegPerSecond(const Skeleton& skeleton, const Clip& clip) {
  const FootContactTable t = DetectClipContacts(skeleton, clip);
  const int n = clip.num_frames();
  const int half = std::max(1, static_cast<int>(0.125 * clip.frame_rate_hz));
  if (t.points.empty() || n <= 2 * half) return 0;
  int legs = 0;
  for (const ContactPoint& p : t.points) legs = std::max(legs, p.leg + 1);
  int plants = 0, moving = 0;
  std::uint32_t before = 0;
  for (int f = half; f + half < n; ++f) {
    std::uint32_t planted = 0;
    for (std::size_t p = 0; p < t.points.size(); ++p) {
      if (t.contact(f, static_cast<int>(p))) planted |= 1u << t.points[p].leg;
    }
    const glm::vec3 d =
        clip.root_positions[f + half] - clip.root_positions[f - half];
    if (std::hypot(d.x, d.z) * clip.frame_rate_hz / (2 * half) >= 0.5) {
      ++moving;
      plants += std::popcount(planted & ~before);
    }
    before = planted;
  }
  const double moving_s = moving / clip.frame_rate_hz;
  return moving_s >= 1.0 ? plants / (legs * moving_s) : 0;
}

// Warns, naming --amc-fps, when a group read from AMC files plants its feet
// faster than people do.
void CheckAmcRate(const MocapLoadOptions& o, MocapCollection& m, int g) {
  MocapGroup& group = m.groups[g];
  const LoadedSkeleton& first = m.skeletons[group.skeletons.members[0]];
  if (first.skeleton->source().format != SourceFormat::kAsf) return;
  std::vector<double> rates;
  for (int c : group.clips) {
    const double r = PlantsPerLegPerSecond(*first.skeleton, m.clips[c].clip);
    if (r > 0) rates.push_back(r);
  }
  if (rates.empty() || Median(rates) <= kMaxPlantsPerLegPerSecond) return;
  const std::string line = absl::StrFormat(
      "skeleton '%s': read at %.6g Hz (AMC files carry no frame rate), each "
      "foot plants %.1f times a second in the median clip, where people "
      "walking plant about once and running at most %.1f times: if these "
      "files were recorded at a lower rate, give it with --amc-fps (60 Hz "
      "read as 120 plays at double speed)",
      group.skeletons.name, o.amc_frame_rate_hz, Median(rates),
      kMaxPlantsPerLegPerSecond);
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
