// `motiongraph build`: mocap -> motion graph file (or, with --shard, one band
// of the distance map into a part file for `motiongraph merge`), with a
// progress bar, the build report, wall/CPU time and peak memory.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "common/base/status_macros.h"
#include "common/graph/graph_file.h"
#include "common/graph/graph_shards.h"
#include "common/graph/kernel_dispatch.h"
#include "common/io/mocap_loader.h"
#include "common/synthesis/graph_check.h"
#include "server/cli/commands.h"
#include "server/cli/progress_bar.h"

namespace motiongraph::cli {
namespace {

struct BuildArgs {
  BuildInputArgs inputs;
  std::string out;
  // "I/N" for one shard of a sharded build; empty for a whole graph.
  std::string shard;
  bool quiet = false;
  bool show_thresholds = false;
  // Skip the following check after the build (graph_check.h).
  bool no_check = false;
};

// Options of `build` that do not change its output.
bool IsRunOption(const std::string& name) {
  return name == "--out" || name == "--shard" || name == "--threads" ||
         name == "--quiet" || name == "--help" || name == "--show-thresholds";
}

absl::Status ParseShard(const std::string& spec, int* shard, int* shards) {
  char tail = 0;
  if (std::sscanf(spec.c_str(), "%d/%d%c", shard, shards, &tail) != 2 ||
      spec.find_first_not_of("0123456789/") != std::string::npos ||
      *shards < 1 || *shard < 0 || *shard >= *shards) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "--shard '%s': expected I/N with 0 <= I < N, e.g. 0/4", spec));
  }
  return absl::OkStatus();
}

std::string KernelLine(const std::string& used) {
  const char* env = std::getenv(kKernelTargetEnv);
  return absl::StrFormat("  distance kernel %s (%s=%s; this CPU runs %s)", used,
                         kKernelTargetEnv,
                         env != nullptr && *env ? env : "native",
                         absl::StrJoin(SupportedKernelTargets(), ", "));
}

// Exit 2 for invalid input (a value out of range, a file whose contents are
// invalid), 1 for anything else, unless `code` says.
int Fail(const absl::Status& s, int code = 0) {
  std::fprintf(stderr, "motiongraph build: %s\n", s.ToString().c_str());
  return code != 0 ? code : ExitCodeOf(s);
}

int RunShard(const BuildArgs& args, int shard, int shards,
             const LoadedBuild& in, std::vector<std::string> tokens,
             Stopwatch& watch, RunTimes& times) {
  ShardReport report;
  auto part =
      BuildShard(*in.sources.db, in.sources.clip_labels, in.options,
                 in.build_info, shard, shards, std::move(tokens), &report);
  if (!part.ok()) return Fail(part.status());
  times.build = watch.Lap();
  if (absl::Status s = WriteShardFile(args.out, *part); !s.ok()) return Fail(s);
  times.write = watch.Lap();
  times.total = watch.Total();
  std::printf("part %s: shard %d of %d\n", args.out.c_str(), shard, shards);
  std::printf("  clips %d, frames %d at %.0f Hz, window %d frames\n",
              part->num_clips, part->num_frames, in.sources.db->frame_rate_hz(),
              part->window_frames);
  std::printf("%s\n", KernelLine(report.kernel_target).c_str());
  std::printf(
      "  tiles %d of %d, window pairs evaluated %lld, local minima %lld, "
      "kept for the merge %zu%s\n",
      part->tiles, part->tiles_total,
      static_cast<long long>(part->pairs_evaluated),
      static_cast<long long>(part->local_minima), part->minima.size(),
      part->prefiltered ? " (within the RMS threshold)" : "");
  PrintRunTimes(report.stages, times, {});
  return 0;
}

int RunBuild(BuildArgs& args, std::vector<std::string> tokens) {
  Stopwatch watch;
  RunTimes times;
  // Argument errors before any loading.
  int shard = 0, shards = 1;
  if (!args.shard.empty()) {
    if (absl::Status s = ParseShard(args.shard, &shard, &shards); !s.ok())
      return Fail(s, 2);
  }
  if (auto k = ResolveKernelTarget(""); !k.ok()) return Fail(k.status(), 2);
  if (absl::Status s = EnsureParentDirectory(args.out); !s.ok()) return Fail(s);
  auto in = LoadBuildInputs(args.inputs);
  if (!in.ok()) {
    return Fail(in.status());
  }
  times.read = watch.Lap();
  auto bar = std::make_shared<ProgressBar>();
  if (!args.quiet) {
    in->options.progress = [bar](absl::string_view stage, double f) {
      bar->Update(stage, f);
    };
  }
  if (!args.shard.empty()) {
    const int code =
        RunShard(args, shard, shards, *in, std::move(tokens), watch, times);
    bar->Finish();
    return code;
  }
  auto built = BuildMotionGraph(*in->sources.db, in->sources.clip_labels,
                                in->options, in->build_info);
  bar->Finish();
  if (!built.ok()) {
    // What was read (figure heights, unit and up-axis warnings) often says
    // why no graph came out: a wrong --bvh-scale gives a figure 88 m tall.
    PrintSourcesReport(in->sources);
    std::fflush(stdout);  // before the error on stderr, also in a piped log
    return Fail(built.status());
  }
  times.build = watch.Lap();
  if (absl::Status s = WriteGraphFile(args.out, built->graph); !s.ok())
    return Fail(s);
  times.write = watch.Lap();
  times.total = watch.Total();
  PrintGraphSummary(args.out, built->report, args.show_thresholds);
  PrintSourcesReport(in->sources);
  // A server serves graph files by their stem: say so now, not when the
  // server leaves it out.
  const std::filesystem::path out(args.out);
  if (const std::string stem = out.stem(); !IsValidGraphName(stem)) {
    std::printf(
        "  warning: motiongraph-server --graphs would not serve it: its name "
        "'%s' is not 1-64 characters of A-Z a-z 0-9 . _ - (rename the "
        "file)\n",
        stem.c_str());
  } else if (out.extension() != kGraphFileExtension) {
    std::printf(
        "  warning: motiongraph-server --graphs would not serve it: it reads "
        "only %s files (rename the file)\n",
        kGraphFileExtension);
  }
  PrintRunTimes(built->report.stages, times, built->report.warnings);
  if (!args.no_check) PrintGraphCheck(std::move(built->graph));
  return 0;
}

}  // namespace

double CpuSeconds() {
  struct rusage u;
  ::getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec +
         (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

double PeakRssMiB() {
  struct rusage u;
  ::getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // Linux reports KiB.
}

absl::Status EnsureParentDirectory(const std::string& path) {
  const std::filesystem::path parent =
      std::filesystem::path(path).parent_path();
  if (parent.empty()) return absl::OkStatus();
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec) {
    return absl::InternalError(
        absl::StrFormat("cannot create the directory %s for %s: %s",
                        parent.string(), path, ec.message()));
  }
  return absl::OkStatus();
}

absl::StatusOr<LoadedBuild> LoadBuildInputs(const BuildInputArgs& args) {
  LoadedBuild out;
  out.options = args.build;
  MG_RETURN_IF_ERROR(ParseThreshold(args.threshold, out.options));
  if (args.alignment == "optimal") {
    out.options.alignment = Alignment::kOptimal;
  } else if (args.alignment == "first_frame") {
    out.options.alignment = Alignment::kFirstFrame;
  } else {
    return absl::InvalidArgumentError(absl::StrFormat(
        "--alignment '%s': expected optimal or first_frame", args.alignment));
  }
  out.options.prune = !args.no_prune;
  GraphSourceOptions sources = args.sources;
  sources.mirror = args.mirror != "off";
  sources.mirror_optional = args.mirror == "auto";
  if (sources.labels_file == "none") {
    sources.labels_file.clear();
    sources.auto_labels = false;
  } else if (sources.labels_file == "auto") {
    sources.labels_file.clear();
    sources.auto_labels = true;
  }
  if (!ParseUpAxis(args.up_axis, &sources.up_axis)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("--up-axis '%s': expected y or z", args.up_axis));
  }
  if (sources.data_dir.empty()) sources.data_dir = MocapDataDirectory();
  MG_ASSIGN_OR_RETURN(out.sources, LoadGraphSources(sources));
  MG_ASSIGN_OR_RETURN(
      out.options.joint_weights,
      ParseJointWeights(args.weights, out.sources.db->skeleton()));
  out.build_info = DescribeBuild(sources, out.options) + out.sources.info;
  return out;
}

void PrintGraphSummary(const std::string& out, const GraphBuildReport& r,
                       bool every_trial) {
  std::printf("graph %s\n", out.c_str());
  std::printf("  clips %d, frames %d at %.0f Hz, window %d frames\n", r.clips,
              r.frames, r.frame_rate_hz, r.window_frames);
  std::printf("%s\n", KernelLine(r.kernel_target).c_str());
  std::printf(
      "  window pairs evaluated %lld in %d tiles, local minima %d, accepted "
      "%d, transitions %d\n",
      static_cast<long long>(r.pairs_evaluated), r.tiles, r.local_minima,
      r.accepted, r.transitions);
  std::printf(
      "  nodes %d -> %d, edges %d -> %d after pruning (%d components, %d "
      "dead-end and %d sink nodes removed)\n",
      r.nodes_before, r.nodes_after, r.edges_before, r.edges_after,
      r.components, r.dead_end_nodes, r.sink_nodes);
  std::printf("  frames kept %.1f%%\n", 100 * r.frames_kept_fraction);
  const ThresholdChoice& c = r.threshold;
  if (!c.trials.empty()) {
    std::printf("  threshold auto: rms %.3f m, %s\n", c.rms_m,
                c.reason.c_str());
    for (const ThresholdTrial& t : c.trials) {
      if (every_trial || t.rms_m == c.rms_m)
        std::printf("    %s\n", DescribeTrial(t, c.kept_bound).c_str());
    }
  }
  for (const std::string& d : r.dropped_clips)
    std::printf("  dropped: %s\n", d.c_str());
  for (const std::string& b : r.bridge_pairs)
    std::printf("  bridges: %s\n", b.c_str());
}

void PrintGraphCheck(MotionGraph graph) {
  const PreparedGraph prepared = PrepareGraph(std::move(graph));
  const GraphCheck check = CheckGraphFollowing(prepared);
  std::printf("  following check: %s\n", DescribeGraphCheck(check).c_str());
  for (const std::string& w : check.warnings)
    std::printf("  warning: %s\n", w.c_str());
}

void PrintSourcesReport(const GraphSources& sources) {
  for (const std::string& line : sources.report)
    std::printf("  %s\n", line.c_str());
  for (const std::string& w : sources.warnings)
    std::printf("  warning: %s\n", w.c_str());
}

Stopwatch::Stopwatch()
    : wall0_(std::chrono::steady_clock::now()),
      lap_wall_(wall0_),
      cpu0_(CpuSeconds()),
      lap_cpu_(cpu0_) {}

PhaseTime Stopwatch::Lap() {
  const auto now = std::chrono::steady_clock::now();
  const double cpu = CpuSeconds();
  const PhaseTime t{std::chrono::duration<double>(now - lap_wall_).count(),
                    cpu - lap_cpu_};
  lap_wall_ = now;
  lap_cpu_ = cpu;
  return t;
}

PhaseTime Stopwatch::Total() const {
  return PhaseTime{
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_)
          .count(),
      CpuSeconds() - cpu0_};
}

void PrintRunTimes(const std::vector<StageTime>& stages, const RunTimes& t,
                   const std::vector<std::string>& warnings) {
  std::string line;
  for (const StageTime& s : stages)
    absl::StrAppendFormat(&line, "%s%s %.2f s (CPU %.2f s)",
                          line.empty() ? "" : ", ", s.name, s.seconds,
                          s.cpu_seconds);
  std::printf("  stages: %s\n", line.c_str());
  std::printf(
      "  read mocap %.2f s (CPU %.2f s), build %.2f s (CPU %.2f s), write "
      "%.2f s (CPU %.2f s)\n",
      t.read.wall_s, t.read.cpu_s, t.build.wall_s, t.build.cpu_s,
      t.write.wall_s, t.write.cpu_s);
  std::printf("  total wall %.2f s, CPU %.2f s, peak memory %.0f MiB\n",
              t.total.wall_s, t.total.cpu_s, PeakRssMiB());
  for (const std::string& w : warnings)
    std::printf("  warning: %s\n", w.c_str());
}

void AddBuildInputOptions(CLI::App* cmd, BuildInputArgs& a) {
  cmd->add_option("--data", a.sources.data_dir,
                  "Mocap directory (default $MOTIONGRAPH_DATA)");
  cmd->add_option("--clips", a.sources.clip_glob,
                  "Only clips matching this glob, e.g. '16_*'");
  // 30 Hz by default: a horizon of the same seconds is a quarter of the
  // frames, so the search looks as far for less CPU (README "Path following
  // on any graph": at 120 Hz the CPU guard fires on most hard paths).
  a.sources.fps = 30;
  cmd->add_option("--fps", a.sources.fps,
                  "Resample clips to this rate (30, 60, 120; 0 = source)")
      ->capture_default_str();
  cmd->add_option("--window", a.build.window_s, "Transition window in seconds")
      ->capture_default_str();
  cmd->add_option("--threshold", a.threshold,
                  "auto (chosen from the data, reported), rms:<metres> RMS "
                  "point distance, or the best:<percent> of local minima")
      ->capture_default_str();
  cmd->add_option("--stride", a.build.stride,
                  "Distance map resolution: every Nth window start")
      ->capture_default_str();
  cmd->add_option("--alignment", a.alignment,
                  "optimal (Kovar) or first_frame (the seed)")
      ->capture_default_str();
  cmd->add_option("--weights", a.weights, "Joint weights, e.g. 'head=2,*=1'");
  cmd->add_option("--labels", a.sources.labels_file,
                  "Sidecar of '<clip glob> <label>' lines; 'none' for no "
                  "labels; 'auto' (the default) for labels by root speed: "
                  "idle, walk, run, jump");
  cmd->add_option("--amc-fps", a.sources.amc_frame_rate_hz,
                  "Frame rate of AMC files (they do not store it)")
      ->capture_default_str();
  cmd->add_option("--bvh-scale", a.sources.bvh_metres_per_unit,
                  "Metres per BVH unit (0.01 = centimetres; 0 = guess each "
                  "file's unit from its figure's height)")
      ->capture_default_str();
  cmd->add_option("--up-axis", a.up_axis,
                  "Up axis of the files: y or z (Z-up is turned Y-up)")
      ->capture_default_str();
  cmd->add_flag("--skip-unreadable", a.sources.skip_unreadable,
                "Leave out AMC/BVH files that cannot be read (truncated, "
                "malformed, no skeleton), each named in a warning, instead of "
                "failing");
  cmd->add_option("--skeleton", a.sources.skeleton,
                  "With several skeletons in --data: build from this one "
                  "(names as `motiongraph import` lists them)");
  cmd->add_flag_callback(
      "--mirror", [&a] { a.mirror = "on"; },
      "Also use every clip mirrored left-right (the default when the "
      "skeleton's sides pair up; with this flag, an error when they do not)");
  cmd->add_flag_callback(
      "--no-mirror", [&a] { a.mirror = "off"; },
      "Do not mirror the clips (about 1/3 of the build time and memory)");
  cmd->add_option("--max-segment", a.build.max_segment_s,
                  "Split clip segments longer than this (s)")
      ->capture_default_str();
  cmd->add_option(
         "--transition-spacing", a.build.min_transition_spacing_s,
         "Keep only the best of minima closer than this (s) in both clips")
      ->capture_default_str();
  cmd->add_option("--bridges", a.build.bridges_per_kind_pair,
                  "Bridge transitions (each way) between two labels that no "
                  "transition under the threshold joins, used only by paths "
                  "asking for one and then the other; 0 for none (none with "
                  "--no-prune either)")
      ->capture_default_str();
  cmd->add_option("--bridge-max-rms", a.build.bridge_max_rms_m,
                  "Largest RMS point distance of a bridge (m)")
      ->capture_default_str();
  cmd->add_flag("--no-prune", a.no_prune,
                "Keep every component (for inspection only)");
}

std::vector<std::string> BuildInputTokens(const CLI::App& cmd) {
  std::vector<std::string> tokens;
  for (const CLI::Option* opt : cmd.get_options()) {
    const std::string name = opt->get_name();
    if (opt->count() == 0 || name.rfind("--", 0) != 0 || IsRunOption(name))
      continue;
    if (opt->get_expected_min() == 0) {
      tokens.push_back(name);
      continue;
    }
    for (const std::string& r : opt->results()) {
      tokens.push_back(name);
      tokens.push_back(r);
    }
  }
  return tokens;
}

void RegisterBuild(CLI::App& app, Runner& run) {
  auto args = std::make_shared<BuildArgs>();
  CLI::App* cmd = app.add_subcommand(
      "build", "Build a motion graph file from motion capture");
  AddBuildInputOptions(cmd, args->inputs);
  cmd->add_option("--threads", args->inputs.build.threads,
                  "Worker threads (0 = all cores)");
  cmd->add_option("--shard", args->shard,
                  "I/N: compute only band I of N of the distance map into a "
                  "part file (--out NAME.mgpart) for `motiongraph merge`");
  cmd->add_flag("--no-check", args->no_check,
                "Skip the check that follows a line and two circles on the "
                "new graph (about 0.5 s)");
  cmd->add_flag("--show-thresholds", args->show_thresholds,
                "With --threshold auto: print every threshold tried");
  cmd->add_flag("--quiet", args->quiet, "No progress bar");
  cmd->add_option("--out", args->out,
                  "Output NAME.mgraph (NAME.mgpart with --shard)")
      ->required();
  cmd->footer(absl::StrFormat(
      "The distance-map kernel runs on the best instruction set of this CPU "
      "(here: %s). %s=avx2|sse4|scalar|... forces a lower one, e.g. to "
      "measure another machine's speed; every kernel builds the same graph.",
      absl::StrJoin(SupportedKernelTargets(), ", "), kKernelTargetEnv));
  cmd->callback([args, cmd, &run] {
    run = [args, tokens = BuildInputTokens(*cmd)] {
      return RunBuild(*args, tokens);
    };
  });
}

}  // namespace motiongraph::cli
