// `motiongraph import DIR...`: a one-screen summary of a mocap data set per
// skeleton (clips, units, stature, frame rates, foot contacts, kinds of
// motion, the kept share a default graph is expected to have, and warnings),
// and with --out-dir one graph per skeleton built with the defaults.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "common/base/file_io.h"
#include "common/graph/auto_labels.h"
#include "common/graph/graph_build.h"
#include "common/graph/graph_file.h"
#include "common/graph/graph_sources.h"
#include "common/io/bvh_writer.h"
#include "common/motion/clip_stats.h"
#include "common/motion/kinematics.h"
#include "server/cli/commands.h"
#include "server/cli/progress_bar.h"

namespace motiongraph::cli {
namespace {

struct ImportArgs {
  std::vector<std::string> paths;
  GraphSourceOptions sources;
  std::string up_axis = "y";
  // The rate of the kept-share estimate (a quick build) and of --out-dir.
  double estimate_fps = 30;
  // With --out-dir: also every clip mirrored (when the skeleton allows).
  bool mirror = true;
  std::string out_dir;
  // Write every clip as BVH here, in units of export_scale metres.
  std::string export_bvh;
  double export_scale = 0.01;
  bool quiet = false;
};

// The import's reading options as `build` flags, so the suggested build reads
// the same clips the same way (only those not at their defaults).
std::string ReadingFlags(const ImportArgs& a) {
  const GraphSourceOptions defaults;
  const GraphSourceOptions& s = a.sources;
  std::string out;
  if (!s.clip_glob.empty())
    absl::StrAppend(&out, " --clips '", s.clip_glob, "'");
  if (s.bvh_metres_per_unit != defaults.bvh_metres_per_unit)
    absl::StrAppendFormat(&out, " --bvh-scale %.6g", s.bvh_metres_per_unit);
  if (s.amc_frame_rate_hz != defaults.amc_frame_rate_hz)
    absl::StrAppendFormat(&out, " --amc-fps %.6g", s.amc_frame_rate_hz);
  if (a.up_axis != "y") absl::StrAppend(&out, " --up-axis ", a.up_axis);
  if (s.skip_unreadable) absl::StrAppend(&out, " --skip-unreadable");
  return out;
}

// Share of frames with a foot joint within 5 cm of the floor and slower than
// 0.3 m/s (the contact rule of common/synthesis/metrics.h).
double ContactShare(const ClipDatabase& db, double floor_m) {
  const Skeleton& sk = db.skeleton();
  const std::vector<int> feet = FootJoints(sk);
  if (feet.empty()) return 0;
  const int nj = sk.num_joints();
  std::int64_t contact = 0, frames = 0;
  for (const Clip& c : db.clips()) {
    std::vector<glm::vec3> pos(static_cast<std::size_t>(c.num_frames()) * nj);
    ForwardKinematicsClip(sk, c, pos);
    for (int f = 1; f < c.num_frames(); ++f, ++frames) {
      for (int j : feet) {
        const glm::vec3 p = pos[static_cast<std::size_t>(f) * nj + j];
        const glm::vec3 q = pos[static_cast<std::size_t>(f - 1) * nj + j];
        const double v = std::hypot(p.x - q.x, p.z - q.z) * c.frame_rate_hz;
        if (p.y - floor_m < 0.05 && v < 0.3) {
          ++contact;
          break;
        }
      }
    }
  }
  return frames > 0 ? static_cast<double>(contact) / frames : 0;
}

// "walk 24 clips (88.0 s), run 21 (33.1 s); 26 turn more than 20°/s".
std::string MotionKinds(const GraphSources& src) {
  const std::vector<ClipMotionSummary> sums = SummarizeClips(*src.db, 0.9);
  std::vector<std::string> kinds;
  for (const char* label : {"walk", "run", "idle", "jump"}) {
    int n = 0;
    double s = 0;
    for (int c = 0; c < src.db->num_clips(); ++c) {
      if (src.clip_labels.empty() || src.clip_labels[c] != label) continue;
      ++n;
      s += src.db->clip(c).duration_s();
    }
    if (n > 0) kinds.push_back(absl::StrFormat("%s %d (%.1f s)", label, n, s));
  }
  int turning = 0;
  double slowest = 1e9, fastest = 0;
  for (const ClipMotionSummary& m : sums) {
    turning += m.turn_deg_per_s > 20;
    slowest = std::min(slowest, m.median_speed_mps);
    fastest = std::max(fastest, m.fast_speed_mps);
  }
  return absl::StrFormat(
      "%s; %d clips turn more than 20°/s; root speeds %.1f-%.1f m/s",
      kinds.empty() ? "no labels" : absl::StrJoin(kinds, ", "), turning,
      slowest, fastest);
}

std::string FileName(const std::string& name) {
  std::string out = name;
  for (char& c : out) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' &&
        c != '.')
      c = '_';
  }
  return out;
}

// The shown share of the chosen threshold (0 for a fixed threshold).
double ChosenShownFraction(const ThresholdChoice& c) {
  for (const ThresholdTrial& t : c.trials) {
    if (t.rms_m == c.rms_m) return t.shown_fraction;
  }
  return 0;
}

void PrintGroup(const MocapCollection& m, int g, const ImportArgs& a) {
  const MocapGroup& group = m.groups[g];
  std::vector<double> rates;
  for (int c : group.clips) rates.push_back(m.clips[c].clip.frame_rate_hz);
  std::sort(rates.begin(), rates.end());
  rates.erase(std::unique(rates.begin(), rates.end()), rates.end());
  std::printf("\nskeleton '%s'\n", group.skeletons.name.c_str());
  GraphSourceOptions o = a.sources;
  o.skeleton = group.skeletons.name;
  o.fps = a.estimate_fps;
  absl::StatusOr<GraphSources> src = GraphSourcesFromMocap(m, o);
  if (!src.ok()) {
    std::printf("  cannot use: %s\n", src.status().ToString().c_str());
    return;
  }
  for (const std::string& line : src->report) {
    if (line.rfind("clips:", 0) == 0) continue;  // Resampled; shown below.
    std::printf("  %s\n", line.c_str());
  }
  int frames = 0;
  double seconds = 0;
  for (int c : group.clips) {
    frames += m.clips[c].clip.num_frames();
    seconds += m.clips[c].clip.duration_s();
  }
  std::printf("  clips: %zu, %d frames, %.1f s at %s Hz\n", group.clips.size(),
              frames, seconds,
              absl::StrJoin(rates, ", ", [](std::string* out, double r) {
                absl::StrAppendFormat(out, "%.6g", r);
              }).c_str());
  std::printf("  motion: %s\n", MotionKinds(*src).c_str());
  std::printf("  feet on the floor in %.0f%% of frames\n",
              100 * ContactShare(*src->db, group.floor_m));
  GraphBuildOptions b;
  b.accept = AcceptRule::kAuto;  // As `build` defaults to.
  absl::StatusOr<BuiltGraph> built =
      BuildMotionGraph(*src->db, src->clip_labels, b);
  if (!built.ok()) {
    std::printf("  expected graph: none: %s\n",
                std::string(built.status().message()).c_str());
  } else {
    const GraphBuildReport& r = built->report;
    std::printf(
        "  expected graph (a quick build at %.0f Hz): %.0f%% of frames kept "
        "(at most %.0f%% with a %.2f s window), %.0f%% shown, threshold %.3f "
        "m, %zu clips dropped\n",
        a.estimate_fps, 100 * r.frames_kept_fraction,
        100 * r.threshold.kept_bound, b.window_s,
        100 * ChosenShownFraction(r.threshold), r.threshold.rms_m,
        r.dropped_clips.size());
  }
  std::printf("  build: motiongraph build --data %s%s%s --out %s.mgraph\n",
              a.paths.size() == 1 ? a.paths[0].c_str() : "DIR",
              m.groups.size() > 1
                  ? absl::StrCat(" --skeleton ", group.skeletons.name).c_str()
                  : "",
              ReadingFlags(a).c_str(), FileName(group.skeletons.name).c_str());
}

int BuildAll(const MocapCollection& m, const ImportArgs& a) {
  std::error_code ec;
  std::filesystem::create_directories(a.out_dir, ec);
  int failures = 0;
  for (int g = 0; g < static_cast<int>(m.groups.size()); ++g) {
    if (m.groups[g].clips.empty()) continue;
    const std::string& name = m.groups[g].skeletons.name;
    const std::string out =
        (std::filesystem::path(a.out_dir) / (FileName(name) + ".mgraph"))
            .string();
    GraphSourceOptions o = a.sources;
    o.skeleton = name;
    // As `build` defaults to: mirrored when the skeleton's sides pair up.
    o.mirror = a.mirror;
    o.mirror_optional = true;
    absl::StatusOr<GraphSources> src = GraphSourcesFromMocap(m, o);
    GraphBuildOptions b;
    b.accept = AcceptRule::kAuto;  // As `build` defaults to.
    auto bar = std::make_shared<ProgressBar>();
    if (!a.quiet) {
      b.progress = [bar](absl::string_view stage, double f) {
        bar->Update(stage, f);
      };
    }
    absl::StatusOr<BuiltGraph> built =
        src.ok() ? BuildMotionGraph(*src->db, src->clip_labels, b,
                                    DescribeBuild(o, b) + src->info)
                 : absl::StatusOr<BuiltGraph>(src.status());
    bar->Finish();
    absl::Status s =
        built.ok() ? WriteGraphFile(out, built->graph) : built.status();
    if (!s.ok()) {
      std::fprintf(stderr, "motiongraph import: skeleton '%s': %s\n",
                   name.c_str(), s.ToString().c_str());
      ++failures;
      continue;
    }
    std::printf("graph %s: %d clips, %.1f%% of frames kept, threshold %.3f m\n",
                out.c_str(), built->report.clips,
                100 * built->report.frames_kept_fraction,
                built->report.threshold.rms_m);
    PrintGraphCheck(std::move(built->graph));
  }
  return failures == 0 ? 0 : 1;
}

int ExportBvh(const MocapCollection& m, const ImportArgs& a) {
  std::error_code ec;
  std::filesystem::create_directories(a.export_bvh, ec);
  BvhWriteOptions w;
  w.metres_per_unit = a.export_scale;
  for (const LoadedClip& c : m.clips) {
    const std::string out =
        (std::filesystem::path(a.export_bvh) / (FileName(c.clip.name) + ".bvh"))
            .string();
    if (absl::Status s =
            WriteBvhFile(out, *m.group_skeleton(c.group), c.clip, w);
        !s.ok()) {
      std::fprintf(stderr, "motiongraph import: %s\n", s.ToString().c_str());
      return 1;
    }
  }
  std::printf("wrote %zu BVH files to %s (%s)\n", m.clips.size(),
              a.export_bvh.c_str(), UnitName(a.export_scale).c_str());
  return 0;
}

int RunImport(ImportArgs& a) {
  if (!ParseUpAxis(a.up_axis, &a.sources.up_axis)) {
    std::fprintf(stderr, "motiongraph import: --up-axis must be y or z\n");
    return 2;
  }
  if (a.paths.empty()) a.paths.push_back(MocapDataDirectory());
  a.sources.data_dir = a.paths[0];
  absl::StatusOr<MocapCollection> m =
      LoadMocap(a.paths, MocapOptionsFor(a.sources));
  if (!m.ok()) {
    std::fprintf(stderr, "motiongraph import: %s\n",
                 m.status().ToString().c_str());
    return ExitCodeOf(m.status());
  }
  int with_clips = 0;
  for (const MocapGroup& g : m->groups) with_clips += !g.clips.empty();
  std::printf("%s: %zu clip%s, %d skeleton%s (%zu skeleton file%s)\n",
              absl::StrJoin(a.paths, ", ").c_str(), m->clips.size(),
              m->clips.size() == 1 ? "" : "s", with_clips,
              with_clips == 1 ? "" : "s", m->skeletons.size(),
              m->skeletons.size() == 1 ? "" : "s");
  for (int g = 0; g < static_cast<int>(m->groups.size()); ++g) {
    if (!m->groups[g].clips.empty()) PrintGroup(*m, g, a);
  }
  if (!m->warnings.empty()) std::printf("\n");
  for (const std::string& w : m->warnings)
    std::printf("warning: %s\n", w.c_str());
  if (!a.export_bvh.empty()) {
    std::printf("\n");
    if (int rc = ExportBvh(*m, a); rc != 0) return rc;
  }
  if (a.out_dir.empty()) return 0;
  std::printf("\n");
  return BuildAll(*m, a);
}

}  // namespace

void RegisterImport(CLI::App& app, Runner& run) {
  auto a = std::make_shared<ImportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "import",
      "Summarise your own motion capture per skeleton (clips, units, heights, "
      "frame rates, foot contacts, motion kinds, expected kept share, "
      "warnings); with --out-dir build one graph per skeleton");
  cmd->add_option("paths", a->paths,
                  "ASF/AMC/BVH files or directories (default: "
                  "$MOTIONGRAPH_DATA); an ASF named here pairs with every AMC");
  cmd->add_option("--clips", a->sources.clip_glob,
                  "Only clips matching this glob, e.g. '16_1*,16_2?'");
  cmd->add_option("--amc-fps", a->sources.amc_frame_rate_hz,
                  "Frame rate of AMC files (they do not store it)")
      ->capture_default_str();
  cmd->add_option("--bvh-scale", a->sources.bvh_metres_per_unit,
                  "Metres per BVH unit (0 = guess from the figure's height)")
      ->capture_default_str();
  cmd->add_option("--up-axis", a->up_axis, "Up axis of the files: y or z")
      ->capture_default_str();
  cmd->add_flag("--skip-unreadable", a->sources.skip_unreadable,
                "Leave out AMC/BVH files that cannot be read, each named in "
                "a warning, instead of failing");
  cmd->add_option("--estimate-fps", a->estimate_fps,
                  "Rate of the quick build that estimates the kept share")
      ->capture_default_str();
  // 30 Hz, as `build` defaults to.
  a->sources.fps = 30;
  cmd->add_option("--fps", a->sources.fps,
                  "With --out-dir: resample to this rate (0 = source)")
      ->capture_default_str();
  cmd->add_flag_callback(
      "--no-mirror", [a] { a->mirror = false; },
      "With --out-dir: do not also use every clip mirrored left-right");
  cmd->add_option("--out-dir", a->out_dir,
                  "Build one graph per skeleton here (<skeleton>.mgraph, "
                  "build's default options: 30 Hz, mirrored, automatic "
                  "threshold and labels, then its following check)");
  cmd->add_option("--export-bvh", a->export_bvh,
                  "Also write every clip as <clip>.bvh into this directory");
  cmd->add_option("--export-scale", a->export_scale,
                  "Metres per unit of the exported BVH (0.01 = centimetres)")
      ->capture_default_str();
  cmd->add_flag("--quiet", a->quiet, "No progress bar");
  cmd->callback([a, &run] { run = [a] { return RunImport(*a); }; });
}

}  // namespace motiongraph::cli
