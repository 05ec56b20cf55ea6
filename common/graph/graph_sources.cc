// Loading graph inputs: clips, labels, weights, and the build record.
#include "common/graph/graph_sources.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "common/base/file_io.h"
#include "common/base/status_macros.h"
#include "common/base/text_scanner.h"
#include "common/graph/auto_labels.h"
#include "common/io/mocap_loader.h"
#include "common/motion/mirror.h"
#include "common/motion/resample.h"

namespace motiongraph {

namespace {

// "'16' (58 clips from 16.asf: 16_01 ... 16_58)".
std::string GroupSummary(const MocapCollection& m, int g) {
  const MocapGroup& group = m.groups[g];
  std::string files = BaseName(m.skeletons[group.skeletons.members[0]].path);
  if (group.skeletons.members.size() > 1)
    absl::StrAppend(&files, " and ", group.skeletons.members.size() - 1,
                    " more files");
  std::string clips;
  if (!group.clips.empty()) {
    clips = absl::StrCat(": ", m.clips[group.clips.front()].clip.name);
    if (group.clips.size() > 1)
      absl::StrAppend(&clips, " ... ", m.clips[group.clips.back()].clip.name);
  }
  return absl::StrFormat("'%s' (%d clips from %s%s)", group.skeletons.name,
                         group.clips.size(), files, clips);
}

absl::StatusOr<int> ChooseGroup(const MocapCollection& m,
                                const GraphSourceOptions& o) {
  std::vector<int> used;
  std::vector<std::string> listed;
  for (int g = 0; g < static_cast<int>(m.groups.size()); ++g) {
    if (m.groups[g].clips.empty()) continue;
    used.push_back(g);
    listed.push_back(GroupSummary(m, g));
  }
  if (!o.skeleton.empty()) {
    for (int g : used) {
      if (m.groups[g].skeletons.name == o.skeleton) return g;
    }
    return absl::NotFoundError(
        absl::StrCat("no skeleton '", o.skeleton, "' with clips in ",
                     o.data_dir, ": it holds ", absl::StrJoin(listed, ", ")));
  }
  if (used.size() == 1) return used[0];
  std::vector<std::string> why;
  for (int g : used) {
    for (const std::string& w : m.groups[g].skeletons.near_misses)
      why.push_back(w);
  }
  return absl::InvalidArgumentError(absl::StrCat(
      o.data_dir, " holds ", used.size(),
      " skeletons and a graph needs one: ", absl::StrJoin(listed, ", "),
      why.empty()
          ? ""
          : absl::StrCat(
                " (they differ: ",
                absl::StrJoin(
                    why.begin(),
                    why.begin() + std::min<std::size_t>(why.size(), 3), "; "),
                ")"),
      "; choose one with --skeleton ", m.groups[used[0]].skeletons.name,
      " (or --clips), or build one graph per skeleton with `motiongraph "
      "import ",
      o.data_dir, " --out-dir DIR`"));
}

// The group's units as its first file's, or, where its files differ (two
// export pipelines, say), each unit with its number of files.
std::string UnitsOfGroup(const MocapCollection& m, const MocapGroup& group) {
  std::map<std::string, int> files;
  for (int s : group.skeletons.members) ++files[m.skeletons[s].unit_name];
  if (files.size() <= 1) return m.skeletons[group.skeletons.members[0]].units;
  std::vector<std::string> parts;
  for (const auto& [unit, n] : files)
    parts.push_back(absl::StrCat(unit, " (", n, n == 1 ? " file)" : " files)"));
  return absl::StrCat(absl::StrJoin(parts, ", "),
                      ", guessed per file: they differ");
}

// The report lines about the group: skeleton files, units, size, splits.
void ReportGroup(const MocapCollection& m, int g, GraphSources& out) {
  const MocapGroup& group = m.groups[g];
  const LoadedSkeleton& first = m.skeletons[group.skeletons.members[0]];
  out.report.push_back(absl::StrFormat(
      "skeleton '%s': %s%s, %d joints", group.skeletons.name,
      BaseName(first.path),
      group.skeletons.members.size() > 1
          ? absl::StrFormat(" and %d more files with the same hierarchy "
                            "(offsets within %.2g cm)",
                            group.skeletons.members.size() - 1,
                            100 * group.skeletons.max_offset_difference_m)
          : "",
      first.skeleton->num_joints()));
  out.report.push_back(
      absl::StrFormat("units: %s; the figure is %.2f m tall, feet at %.3f m",
                      UnitsOfGroup(m, group), group.stature_m, group.floor_m));
  for (const std::string& n : group.notes) out.report.push_back(n);
  for (const std::string& w : group.warnings) out.warnings.push_back(w);
  // Which skeleton a file that could not be read belongs to is unknown: every
  // graph from this data names it.
  for (const std::string& s : m.skipped)
    out.warnings.push_back(absl::StrCat("skipped, cannot be read: ", s));
  for (int other = 0; other < static_cast<int>(m.groups.size()); ++other) {
    if (other != g && !m.groups[other].clips.empty()) {
      out.warnings.push_back(absl::StrCat("skeleton ", GroupSummary(m, other),
                                          " is not in this graph"));
    }
  }
}

// Labels from the file or text of the options, else automatic by speed.
absl::Status AssignLabels(const GraphSourceOptions& o,
                          const std::vector<std::string>& takes,
                          double stature_m, GraphSources& out) {
  if (!o.labels_file.empty() || !o.labels_text.empty()) {
    std::string text = o.labels_text;
    std::string name = o.labels_name.empty() ? "labels" : o.labels_name;
    if (!o.labels_file.empty()) {
      MG_ASSIGN_OR_RETURN(text, ReadFile(o.labels_file, 16 << 20));
      name = BaseName(o.labels_file);
    }
    MG_ASSIGN_OR_RETURN(out.clip_labels, ParseClipLabels(name, text, takes));
    // The labels' content is part of the record, so a graph cache keyed on it
    // is rebuilt when they change.
    out.info += absl::StrFormat("\nlabels-source: %s %d %016x", name,
                                text.size(), Fnv1a64(text));
    out.report.push_back(absl::StrCat("labels: from ", name));
  } else if (o.auto_labels) {
    const std::vector<ClipMotionSummary> sums =
        SummarizeClips(*out.db, 0.53 * stature_m);
    std::map<std::string, int> count;
    for (const ClipMotionSummary& c : sums) {
      out.clip_labels.push_back(c.label);
      ++count[c.label];
    }
    std::vector<std::string> parts;
    for (const auto& [label, n] : count)
      parts.push_back(absl::StrCat(label, " ", n));
    out.report.push_back(absl::StrCat(
        "labels: automatic by root speed (clips: ", absl::StrJoin(parts, ", "),
        ")"));
  }
  return absl::OkStatus();
}

}  // namespace

MocapLoadOptions MocapOptionsFor(const GraphSourceOptions& o) {
  MocapLoadOptions lo;
  lo.clip_glob = o.clip_glob;
  lo.amc_frame_rate_hz = o.amc_frame_rate_hz;
  lo.bvh_metres_per_unit = o.bvh_metres_per_unit;
  lo.up_axis = o.up_axis;
  lo.split_at_jumps = o.split_at_jumps;
  lo.skip_unreadable = o.skip_unreadable;
  return lo;
}

absl::StatusOr<GraphSources> LoadGraphSources(const GraphSourceOptions& o) {
  if (!(o.fps == 0 || (o.fps >= 1 && o.fps <= 1000))) {
    return absl::InvalidArgumentError(
        absl::StrCat("frame rate ", o.fps,
                     " Hz (--fps): expected 0 (keep the source rate) or "
                     "[1, 1000]"));
  }
  std::vector<std::string> paths{o.data_dir};
  MG_ASSIGN_OR_RETURN(MocapCollection m, LoadMocap(paths, MocapOptionsFor(o)));
  return GraphSourcesFromMocap(std::move(m), o);
}

absl::StatusOr<GraphSources> GraphSourcesFromMocap(
    MocapCollection m, const GraphSourceOptions& o) {
  if (m.clips.empty()) {
    return absl::NotFoundError(absl::StrCat("no clips in ", o.data_dir));
  }
  MG_ASSIGN_OR_RETURN(const int g, ChooseGroup(m, o));
  GraphSources out;
  out.db = std::make_unique<ClipDatabase>(m.group_skeleton(g));
  ReportGroup(m, g, out);
  std::set<std::string> lines;
  auto record = [&](const std::string& path) -> absl::Status {
    MG_ASSIGN_OR_RETURN(std::string bytes, ReadFile(path));
    std::string rel = path;
    if (rel.rfind(o.data_dir, 0) == 0) rel = rel.substr(o.data_dir.size());
    while (!rel.empty() && rel[0] == '/') rel.erase(0, 1);
    lines.insert(absl::StrFormat("source: %s %d %016x", rel, bytes.size(),
                                 Fnv1a64(bytes)));
    return absl::OkStatus();
  };
  for (int s : m.groups[g].skeletons.members)
    MG_RETURN_IF_ERROR(record(m.skeletons[s].path));
  std::vector<std::string> takes;
  std::vector<int> joint_map;
  bool mirror = o.mirror;
  if (mirror) {
    absl::StatusOr<std::vector<int>> map = MirrorJointMap(out.db->skeleton());
    if (map.ok()) {
      joint_map = *std::move(map);
    } else if (o.mirror_optional) {
      mirror = false;
      out.warnings.push_back(absl::StrCat(
          "clips not mirrored (the skeleton's sides do not pair up): ",
          map.status().message()));
    } else {
      return map.status();
    }
  }
  std::vector<Clip> mirrored;
  for (int ci : m.groups[g].clips) {
    LoadedClip& c = m.clips[ci];
    MG_RETURN_IF_ERROR(record(c.clip.source_path));
    Clip clip = std::move(c.clip);
    if (o.fps > 0 && std::fabs(clip.frame_rate_hz - o.fps) > 1e-9) {
      MG_ASSIGN_OR_RETURN(clip, ResampleClip(clip, o.fps));
    }
    takes.push_back(c.take);
    if (o.fps == 0 && out.db->num_clips() > 0 &&
        std::fabs(clip.frame_rate_hz - out.db->frame_rate_hz()) > 1e-6) {
      return absl::InvalidArgumentError(absl::StrCat(
          clip.source_path, ": at ", clip.frame_rate_hz, " Hz, and ",
          out.db->clip(0).source_path, " at ", out.db->frame_rate_hz(),
          " Hz: one graph has one frame rate, and --fps 0 keeps each "
          "file's; give --fps 30, 60 or 120 to resample them all"));
    }
    if (mirror)
      mirrored.push_back(MirrorClip(clip, joint_map, clip.name + "_mirror"));
    MG_RETURN_IF_ERROR(out.db->Add(std::move(clip)));
  }
  for (Clip& clip : mirrored) MG_RETURN_IF_ERROR(out.db->Add(std::move(clip)));
  out.info = absl::StrJoin(lines, "\n");
  if (mirror) out.info += "\nmirror: every clip also mirrored left-right";
  // Mirrored clips are the same kind of motion as their sources.
  // (A copy first: inserting a vector's own range into it is undefined.)
  if (mirror) {
    const std::vector<std::string> sources = takes;
    takes.insert(takes.end(), sources.begin(), sources.end());
  }
  MG_RETURN_IF_ERROR(AssignLabels(o, takes, m.groups[g].stature_m, out));
  out.report.push_back(absl::StrFormat(
      "clips: %d, %d frames (%.1f s) at %.6g Hz", out.db->num_clips(),
      out.db->num_frames(), out.db->num_frames() / out.db->frame_rate_hz(),
      out.db->frame_rate_hz()));
  return out;
}

absl::StatusOr<std::vector<std::string>> ReadClipLabels(
    const std::string& path, const std::vector<std::string>& names) {
  MG_ASSIGN_OR_RETURN(std::string text, ReadFile(path, 16 << 20));
  return ParseClipLabels(BaseName(path), text, names);
}

absl::StatusOr<std::vector<std::string>> ParseClipLabels(
    absl::string_view source_name, absl::string_view text,
    const std::vector<std::string>& names) {
  LineScanner s(source_name, text);
  std::vector<std::pair<std::string, std::string>> rules;
  while (s.NextNonBlank()) {
    MG_RETURN_IF_ERROR(s.CheckPrintable());
    const auto& t = s.Tokens();
    if (t.size() != 2) return s.Error("expected '<clip glob> <label>'");
    if (absl::Status bad = CheckGlob(t[0]); !bad.ok())
      return s.Error(bad.message());
    rules.emplace_back(std::string(t[0]), std::string(t[1]));
  }
  std::vector<std::string> labels(names.size());
  for (std::size_t c = 0; c < names.size(); ++c) {
    for (const auto& [glob, label] : rules) {
      if (GlobMatch(glob, names[c])) {
        labels[c] = label;
        break;
      }
    }
  }
  return labels;
}

absl::StatusOr<std::vector<double>> ParseJointWeights(
    const std::string& spec, const Skeleton& skeleton) {
  if (spec.empty()) return std::vector<double>{};
  std::vector<double> w(skeleton.num_joints(), 1.0);
  std::vector<std::pair<std::string, double>> entries;
  for (absl::string_view item : absl::StrSplit(spec, ',', absl::SkipEmpty())) {
    std::vector<absl::string_view> kv = absl::StrSplit(item, '=');
    double v;
    if (kv.size() != 2 || !ParseFiniteDouble(TrimWhitespace(kv[1]), &v) ||
        v < 0) {
      return absl::InvalidArgumentError(absl::StrCat(
          "joint weight '", item, "': expected name=non-negative number"));
    }
    entries.emplace_back(std::string(TrimWhitespace(kv[0])), v);
  }
  for (const auto& [name, v] : entries) {
    if (name == "*") std::fill(w.begin(), w.end(), v);
  }
  for (const auto& [name, v] : entries) {
    if (name == "*") continue;
    const int j = skeleton.FindJoint(name);
    if (j < 0)
      return absl::NotFoundError(
          absl::StrCat("joint weight: no joint named '", name, "'"));
    w[j] = v;
  }
  return w;
}

std::string DescribeBuild(const GraphSourceOptions& s,
                          const GraphBuildOptions& b) {
  std::string out;
  absl::StrAppendFormat(&out, "clips: %s\n",
                        s.clip_glob.empty() ? "*" : s.clip_glob);
  absl::StrAppendFormat(&out, "fps: %s\n",
                        s.fps > 0 ? absl::StrCat(s.fps) : "source");
  absl::StrAppendFormat(&out, "window_s: %.6g\n", b.window_s);
  if (b.accept == AcceptRule::kMaxRms) {
    absl::StrAppendFormat(&out, "threshold: rms %.6g m\n", b.max_rms_m);
  } else if (b.accept == AcceptRule::kAuto) {
    const ThresholdSelectOptions& t = b.auto_threshold;
    absl::StrAppendFormat(&out,
                          "threshold: auto rms %.6g..%.6g m step %.6g, kept "
                          "%.6g of bound, knee %.6g, transitions %.6g of "
                          "ceiling\n",
                          t.min_rms_m, t.max_rms_m, t.step_m,
                          t.kept_target_of_bound, t.knee_gain,
                          t.transitions_target_of_ceiling);
  } else {
    absl::StrAppendFormat(&out, "threshold: best %.6g of local minima\n",
                          b.keep_fraction);
  }
  absl::StrAppendFormat(&out, "stride: %d\n", b.stride);
  absl::StrAppendFormat(&out, "max_segment_s: %.6g\n", b.max_segment_s);
  absl::StrAppendFormat(&out, "min_transition_spacing_s: %.6g\n",
                        b.min_transition_spacing_s);
  absl::StrAppendFormat(&out, "bridges: %d per pair of kinds, rms <= %.6g m\n",
                        b.bridges_per_kind_pair, b.bridge_max_rms_m);
  absl::StrAppendFormat(
      &out, "alignment: %s\n",
      b.alignment == Alignment::kOptimal ? "optimal" : "first_frame");
  absl::StrAppendFormat(&out, "weights: %s\n",
                        b.joint_weights.empty() ? "uniform" : "custom");
  absl::StrAppendFormat(&out, "labels: %s\n",
                        !s.labels_file.empty() ? BaseName(s.labels_file)
                        : !s.labels_text.empty()
                            ? (s.labels_name.empty() ? "labels" : s.labels_name)
                        : s.auto_labels ? std::string("automatic (root speed)")
                                        : std::string("none"));
  absl::StrAppendFormat(
      &out, "reading: amc %.6g Hz, bvh %s, up %s%s%s\n", s.amc_frame_rate_hz,
      s.bvh_metres_per_unit > 0 ? absl::StrCat(s.bvh_metres_per_unit, " m/unit")
                                : "units guessed",
      s.up_axis == UpAxis::kZ ? "z" : "y",
      s.split_at_jumps ? ", split at jumps" : "",
      s.skeleton.empty() ? "" : absl::StrCat(", skeleton ", s.skeleton));
  absl::StrAppendFormat(
      &out, "pruned: %s\n",
      b.prune ? "largest strongly connected component" : "no");
  return out;
}

}  // namespace motiongraph
