// Verbs of the `motiongraph` command-line tool. Each Register* adds a
// subcommand to the app and sets `run` to the function that executes it once
// arguments are parsed.
#ifndef MOTIONGRAPH_SERVER_CLI_COMMANDS_H_
#define MOTIONGRAPH_SERVER_CLI_COMMANDS_H_

#include <CLI/CLI.hpp>
#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "common/graph/graph_build.h"
#include "common/graph/graph_sources.h"

namespace motiongraph::cli {

// Returns the process exit code.
using Runner = std::function<int()>;

// The exit code of a failed verb: 2 for invalid input (InvalidArgument: a
// value out of range, a file whose contents are invalid), 1 otherwise.
inline int ExitCodeOf(const absl::Status& s) {
  return s.code() == absl::StatusCode::kInvalidArgument ? 2 : 1;
}

void RegisterInspect(CLI::App& app, Runner& run);
void RegisterBuild(CLI::App& app, Runner& run);   // build, build --shard
void RegisterMerge(CLI::App& app, Runner& run);   // merge of shard parts
void RegisterImport(CLI::App& app, Runner& run);  // import DIR
void RegisterSynth(CLI::App& app, Runner& run);   // synth and random
void RegisterSweep(CLI::App& app, Runner& run);

// The arguments of `build` that decide the graph (inputs and parameters), as
// given on the command line; shared with `merge`, which reads them back from
// the part files.
struct BuildInputArgs {
  GraphSourceOptions sources;
  GraphBuildOptions build;
  std::string threshold = "auto";
  std::string alignment = "optimal";
  std::string weights;
  // y or z (mocap_loader.h ParseUpAxis).
  std::string up_axis = "y";
  bool no_prune = false;
  // --mirror (on; an error if the skeleton cannot be mirrored), --no-mirror
  // (off), or neither: mirrored when the skeleton allows (the default: on
  // subject 16 it takes the labelled 30 Hz graph's circle from 17.6 to 2.1 cm
  // RMS; README "Path following on any graph").
  std::string mirror = "auto";
};

// Adds the graph-deciding options (--data, --clips, --fps, --window,
// --threshold, --stride, --alignment, --weights, --labels, --amc-fps,
// --bvh-scale, --up-axis, --skeleton, --mirror, --max-segment,
// --transition-spacing, --no-prune) to `cmd`.
void AddBuildInputOptions(CLI::App* cmd, BuildInputArgs& args);

// Those options as given to `cmd` (flag, value, ...), for a part file.
std::vector<std::string> BuildInputTokens(const CLI::App& cmd);

// Loaded inputs of a build: the sources, the options with thresholds,
// alignment and weights applied, and the graph's build record.
struct LoadedBuild {
  GraphSources sources;
  GraphBuildOptions options;
  std::string build_info;
};

// Parses the spec strings of `args` and loads the mocap. InvalidArgument for
// bad specs (naming the option), the loaders' errors otherwise.
absl::StatusOr<LoadedBuild> LoadBuildInputs(const BuildInputArgs& args);

// The graph half of a build's summary on stdout (counts, kernel, pruning,
// the automatic threshold's choice — every trial with `every_trial` — and
// the clips pruning dropped).
void PrintGraphSummary(const std::string& out, const GraphBuildReport& r,
                       bool every_trial = false);

// What the sources report (skeleton, units, heights, labels) and warn about.
void PrintSourcesReport(const GraphSources& sources);

// The following check of a new graph (common/synthesis/graph_check.h): one
// line, and a warning per path it cannot follow.
void PrintGraphCheck(MotionGraph graph);

// Wall and process CPU seconds of one phase of a command.
struct PhaseTime {
  double wall_s = 0;
  double cpu_s = 0;
};

// Times consecutive phases: each Lap() returns the time since the last.
class Stopwatch {
 public:
  Stopwatch();
  PhaseTime Lap();
  // Since construction.
  PhaseTime Total() const;

 private:
  std::chrono::steady_clock::time_point wall0_, lap_wall_;
  double cpu0_, lap_cpu_;
};

// The phases of a build or merge: loading the inputs, the stages, the file.
struct RunTimes {
  PhaseTime read, build, write, total;
};

// Stage times, the phases, peak memory and the report's warnings, on stdout.
void PrintRunTimes(const std::vector<StageTime>& stages, const RunTimes& t,
                   const std::vector<std::string>& warnings);

// Creates the directory `path` is to be written in, if missing (a pod's
// fresh volume). Internal with the path and the system's reason on failure.
absl::Status EnsureParentDirectory(const std::string& path);

// Process CPU seconds and peak resident memory (MiB) so far.
double CpuSeconds();
double PeakRssMiB();

}  // namespace motiongraph::cli

#endif  // MOTIONGRAPH_SERVER_CLI_COMMANDS_H_
