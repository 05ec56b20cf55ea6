// `motiongraph synth` (follow a path) and `motiongraph random` (random walk): a
// graph file in, motion (.bvh/.amc/.json) and metrics (JSON) out, through the
// same synthesis module as the server (common/synthesis/synthesis.h). The exit
// code says whether the walk followed the path (OutcomeExitCode).
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "absl/strings/str_format.h"
#include "common/base/file_io.h"
#include "common/graph/graph_file.h"
#include "common/io/motion_io.h"
#include "common/synthesis/synthesis.h"
#include "server/cli/commands.h"
#include "server/cli/paths.h"
#include "server/cli/progress_bar.h"
#include "server/cli/search_flags.h"
#include "server/limits.h"

namespace motiongraph::cli {
namespace {

struct SynthArgs {
  std::string graph;
  PathSpec path;
  SearchOptions search;
  SynthesisOptions synthesis;
  std::string out;
  std::string metrics;
  double trajectory_s = 0.0;
  double seconds = 10;
  std::uint64_t seed = 1;
  bool quiet = false;
};

int Fail(const char* verb, const absl::Status& s) {
  std::fprintf(stderr, "motiongraph %s: %s\n", verb, s.ToString().c_str());
  return ExitCodeOf(s);
}

std::string OutcomeLine(const SynthesisMetrics& m) {
  std::string line(OutcomeDescription(m.outcome));
  if (m.outcome == Outcome::kCannotFollow) {
    absl::StrAppendFormat(&line, " (%.2f m from the path at worst",
                          m.max_cross_track_m);
    absl::StrAppendFormat(&line,
                          "; the path %.2f m from the walk traced in order",
                          m.max_path_miss_m);
    absl::StrAppendFormat(&line,
                          "; follow tolerance %.2f m (at most a third of the "
                          "drawing's size, at least what its walkable "
                          "version may leave out, or half its size if less)",
                          m.follow_tolerance_m);
    if (m.diverged) {
      line += "; the search stopped a walk that stayed off the path";
    }
    if (!m.halted) {
      absl::StrAppendFormat(&line, "; ended %.2f m from its end",
                            m.end_distance_m);
    }
    line += ")";
  } else if (m.outcome == Outcome::kOvershoot ||
             m.outcome == Outcome::kMotionCap) {
    absl::StrAppendFormat(&line, "; ended %.2f m from the path's end",
                          m.end_distance_m);
  }
  return line;
}

void PrintMetrics(const SynthesisMetrics& m, const Skeleton& skeleton,
                  bool path) {
  std::printf("  %d frames (%.2f s at %.0f Hz), %d transitions used\n",
              m.frames, m.duration_s, m.frame_rate_hz, m.transitions_used);
  if (path) {
    std::printf(
        "  path error: total %.4g m², per frame %.4g m², RMS deviation %.4f m, "
        "max %.3f m\n",
        m.total_path_error_m2, m.mean_path_error_m2, m.rms_deviation_m,
        m.max_deviation_m);
    std::printf(
        "  cross-track: RMS %.4f m, max %.3f m; the path traced in order at "
        "most %.3f m from the walk\n",
        m.rms_cross_track_m, m.max_cross_track_m, m.max_path_miss_m);
    std::printf(
        "  (measured against the drawn path, %.2f m; the search followed its "
        "walkable version, %.2f m, %d re-anchor%s)\n",
        m.path_length_m, m.followed_path_length_m, m.reanchors,
        m.reanchors == 1 ? "" : "s");
  }
  std::printf(
      "  feet: planted drift %.3f cm per contact frame (%.4f m/s, max %.3f "
      "m/s), skate ratio %.3f (> %.3g m/s), footslide per transition frame "
      "%.4f m\n",
      100 * m.mean_slide_per_contact_m, m.planted_drift_m_s,
      m.max_planted_speed_m_s, m.skate_ratio, kSkateSpeedMps,
      m.avg_footslide_per_transition_frame_m);
  if (m.cleanup) {
    std::printf(
        "  cleanup: IK error %.3f mm, lock error %.3f mm; %d leg-frames "
        "slowed to the source's speed (fading foot up to %.1f cm behind); "
        "root moved on %d frames (max %.2f cm); correction speed %.2fx the "
        "source p99; %.3f ms CPU per second of motion; delay %d frames (%.3f "
        "s)\n",
        1000 * m.ik_max_ankle_error_m, 1000 * m.ik_max_lock_error_m,
        m.speed_limited_leg_frames, 100 * m.max_speed_limited_lag_m,
        m.root_adjusted_frames, 100 * m.max_root_shift_m,
        m.max_correction_speed_ratio, m.cleanup_cpu_ms_per_motion_s,
        m.cleanup_delay_frames, m.cleanup_delay_s);
  } else {
    std::printf("  cleanup: off\n");
  }
  std::printf(
      "  smoothness: rotation speed up to %.2fx the source p99 (%.2f%% of "
      "joint-frames above it, the source clips %.2f%%); fastest joint %.2fx "
      "its fastest in the source (%s); %s transitions: velocity jump "
      "max %.2f, p99 %.2f rad/s (source p99 %.2f)\n",
      m.max_rotation_speed_ratio, 100 * m.rotation_spike_share,
      100 * m.source_rotation_spike_share, m.max_rotation_speed_over_source_max,
      m.fastest_joint >= 0 ? skeleton.names()[m.fastest_joint].c_str() : "-",
      m.transition_blend.c_str(), m.max_transition_jump_rad_s,
      m.transition_jump_p99_rad_s, m.source_jump_p99_rad_s);
  if (path) {
    std::printf(
        "  search CPU %.4f s (%.3g ms per second of motion), first chunk after "
        "%.2f ms CPU, %lld expansions\n",
        m.cpu_s, 1000 * m.cpu_s_per_motion_s, 1000 * m.first_chunk_cpu_s,
        m.expansions);
  }
  if (m.label_mismatch_frames > 0) {
    std::printf(
        "  labels: %d of %d frames played another kind of motion than the "
        "path asks for there (a switch takes some frames; many more mean no "
        "walk leads from one kind to the other: `motiongraph inspect` on the "
        "graph says which do; a higher --threshold, or bridges "
        "(build --bridges, --bridge-max-rms), may connect them)\n",
        m.label_mismatch_frames, m.frames);
  }
  std::printf("  outcome: %s\n", OutcomeLine(m).c_str());
}

// Writes the motion and the metrics, prints the report, and returns the
// outcome's exit code.
int Finish(const char* verb, const SynthArgs& args, const MotionGraph& g,
           SynthesisResult& result, bool path) {
  result.motion.name = BaseName(args.out);
  if (!args.out.empty()) {
    if (absl::Status s = WriteMotionFile(args.out, g.skeleton(), result.motion);
        !s.ok())
      return Fail(verb, s);
  }
  if (!args.metrics.empty()) {
    if (absl::Status s = WriteFileAtomically(
            args.metrics, MetricsToJson(result.metrics) + "\n");
        !s.ok()) {
      return Fail(verb, s);
    }
  }
  const int code = OutcomeExitCode(result.metrics.outcome);
  if (!args.quiet || code != 0) {
    std::printf("%s -> %s\n", verb,
                args.out.empty() ? "(no output file)" : args.out.c_str());
    PrintMetrics(result.metrics, g.skeleton(), path);
  }
  return code;
}

// Paths longer than this get a units warning — a server's default path
// length limit, so a drawing in centimetres is caught where a server would
// refuse it (583 m of a 5 m drawing went by with none) — and from
// kProgressPathM on a progress bar (metres).
constexpr double kLongPathM = server::ServerLimits{}.max_path_length_m;
constexpr double kProgressPathM = 100;

int RunSynth(const SynthArgs& args) {
  auto graph = ReadGraphFile(args.graph);
  if (!graph.ok()) return Fail("synth", graph.status());
  SearchOptions search = args.search;
  auto path = MakePath(args.path, &search.path_labels);
  if (!path.ok()) return Fail("synth", path.status());
  // A path longer than a walk across a town is more likely in centimetres
  // or millimetres than in metres: say so before hours of motion.
  if (!args.quiet && path->length_m() > kLongPathM) {
    std::fprintf(stderr,
                 "motiongraph synth: warning: the path is %.0f m long "
                 "(coordinates are metres; in centimetres or millimetres, "
                 "divide them by 100 or 1000); a motiongraph-server takes "
                 "%.0f m by default (--max-path-length-m)\n",
                 path->length_m(), kLongPathM);
  }
  const PreparedGraph prepared =
      PrepareGraph(*std::move(graph), args.trajectory_s);
  // Long work shows progress (stderr): paths of 100 m and more.
  std::unique_ptr<ProgressBar> bar;
  if (!args.quiet && path->length_m() >= kProgressPathM)
    bar = std::make_unique<ProgressBar>();
  MotionChunkCallback progress;
  if (bar != nullptr) {
    progress = [&bar](const MotionChunk& chunk) {
      bar->Update("synthesis (share of the path walked)", chunk.progress);
      return true;
    };
  }
  auto result =
      SynthesizePath(prepared, *path, search, args.synthesis, progress);
  if (bar != nullptr) bar->Finish();
  if (!result.ok()) return Fail("synth", result.status());
  if (args.trajectory_s > 0 && !args.quiet) {
    const EdgeTracks raw = EdgeTracks::Build(prepared.graph, 0.0);
    const std::vector<double> raw_dev =
        WalkDeviations(prepared.graph, raw, *path, result->walk);
    double sum = 0;
    for (double d : raw_dev) sum += d;
    std::printf("  raw-root RMS deviation %.4f m\n",
                std::sqrt(sum / std::max<std::size_t>(1, raw_dev.size())));
  }
  return Finish("synth", args, prepared.graph, *result, /*path=*/true);
}

int RunRandom(const SynthArgs& args) {
  auto graph = ReadGraphFile(args.graph);
  if (!graph.ok()) return Fail("random", graph.status());
  const PreparedGraph prepared = PrepareGraph(*std::move(graph));
  RandomWalkOptions options;
  options.seconds = args.seconds;
  options.seed = args.seed;
  options.motion = args.synthesis.motion;
  auto result = SynthesizeRandomWalk(prepared, options);
  if (!result.ok()) return Fail("random", result.status());
  return Finish("random", args, prepared.graph, *result, /*path=*/false);
}

}  // namespace

void RegisterSynth(CLI::App& app, Runner& run) {
  auto args = std::make_shared<SynthArgs>();
  CLI::App* cmd = app.add_subcommand(
      "synth",
      "Synthesise motion following a path. Exit code: 0 the walk followed the "
      "path to its end, 3 it could not follow (strayed beyond "
      "--follow-tolerance, or the path traced in order got farther than that "
      "from the walk), 4 "
      "it stopped at the motion cap, 5 it circled the "
      "end without reaching it, 1 an error (a missing or unreadable file), 2 "
      "invalid input (a bad command line, an option out of range, a file whose "
      "contents are invalid)");
  cmd->add_option("--graph", args->graph, "Graph file (.mgraph)")->required();
  AddPathOptions(cmd, args->path);
  AddSearchFlags(cmd, args->search, args->synthesis);
  AddMotionFlags(cmd, args->synthesis.motion);
  cmd->add_option("--trajectory", args->trajectory_s,
                  "Follow the root averaged over this window (s) instead of "
                  "the raw root")
      ->check(CLI::Range(0.0, 2.0))
      ->capture_default_str();
  cmd->add_option("--out", args->out,
                  "Motion output: .bvh, .amc (+.asf) or .json");
  cmd->add_option("--metrics", args->metrics,
                  "Write metrics JSON here (with the outcome and the path as "
                  "followed)");
  cmd->add_flag("--quiet", args->quiet,
                "Print nothing when the walk followed the path");
  cmd->callback([args, &run] { run = [args] { return RunSynth(*args); }; });

  auto rargs = std::make_shared<SynthArgs>();
  CLI::App* rnd = app.add_subcommand("random", "Random walk through a graph");
  rnd->add_option("--graph", rargs->graph, "Graph file (.mgraph)")->required();
  rnd->add_option("--seconds", rargs->seconds, "Duration of motion")
      ->capture_default_str();
  rnd->add_option("--seed", rargs->seed, "Random seed (reproducible)")
      ->capture_default_str();
  AddMotionFlags(rnd, rargs->synthesis.motion);
  rnd->add_option("--out", rargs->out,
                  "Motion output: .bvh, .amc (+.asf) or .json");
  rnd->add_option("--metrics", rargs->metrics, "Write metrics JSON here");
  rnd->add_flag("--quiet", rargs->quiet, "Print nothing on success");
  rnd->callback([rargs, &run] { run = [rargs] { return RunRandom(*rargs); }; });
}

}  // namespace motiongraph::cli
