// `motiongraph merge`: the part files of a sharded build -> the motion graph
// file, byte-identical to a one-process `motiongraph build` with the same
// options. The inputs are reloaded with the arguments stored in the parts
// (--data / --labels point elsewhere if the mocap is mounted at another path
// here) and checked against the parts' source checksums.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "common/base/file_io.h"
#include "common/base/status_macros.h"
#include "common/graph/graph_file.h"
#include "common/graph/graph_shards.h"
#include "server/cli/commands.h"
#include "server/cli/progress_bar.h"

namespace motiongraph::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct MergeArgs {
  // Part files, or directories standing for every *.mgpart in them.
  std::vector<std::string> parts;
  std::string out;
  std::string data;
  std::string labels;
  // How long to wait for shards that are still running (their parts missing).
  double wait_s = 0;
  int threads = 0;
  bool quiet = false;
};

// The parts read so far, by path (a part file is written atomically, so once
// it can be read it is complete).
struct PartSet {
  std::map<std::string, ShardPart> by_path;
  std::vector<ShardPart> parts;
  std::vector<std::string> names;
};

// Expands directories and reads parts not read yet. A named file that does
// not exist yet is NotFound (a merge waiting for shards retries).
absl::Status Collect(const std::vector<std::string>& args, PartSet& set) {
  std::vector<std::string> paths;
  for (const std::string& a : args) {
    std::error_code ec;
    if (!std::filesystem::is_directory(a, ec)) {
      paths.push_back(a);
      continue;
    }
    std::vector<std::string> in_dir;
    for (const auto& e : std::filesystem::directory_iterator(a, ec)) {
      if (e.path().extension() == ".mgpart") in_dir.push_back(e.path());
    }
    if (ec) {
      return absl::NotFoundError(
          absl::StrCat("cannot list ", a, ": ", ec.message()));
    }
    std::sort(in_dir.begin(), in_dir.end());
    paths.insert(paths.end(), in_dir.begin(), in_dir.end());
  }
  set.parts.clear();
  set.names.clear();
  for (const std::string& path : paths) {
    auto it = set.by_path.find(path);
    if (it == set.by_path.end()) {
      MG_ASSIGN_OR_RETURN(ShardPart p, ReadShardFile(path));
      it = set.by_path.emplace(path, std::move(p)).first;
    }
    set.parts.push_back(it->second);
    set.names.push_back(BaseName(path));
  }
  return CheckShardSet(set.parts, set.names);
}

// Collects until the set is complete, or until `wait_s` has passed while
// parts were only missing (NotFound).
absl::Status CollectWaiting(const MergeArgs& a, PartSet& set) {
  const auto deadline =
      Clock::now() + std::chrono::duration<double>(std::max(0.0, a.wait_s));
  auto next_note = Clock::now();
  while (true) {
    absl::Status s = Collect(a.parts, set);
    if (s.ok() || !absl::IsNotFound(s) || Clock::now() >= deadline) return s;
    if (Clock::now() >= next_note) {
      std::fprintf(stderr, "motiongraph merge: waiting: %s\n",
                   std::string(s.message()).c_str());
      next_note = Clock::now() + std::chrono::seconds(60);
    }
    std::this_thread::sleep_for(std::chrono::seconds(2));
  }
}

int Fail(const absl::Status& s) {
  std::fprintf(stderr, "motiongraph merge: %s\n", s.ToString().c_str());
  return ExitCodeOf(s);
}

// The build's inputs from the arguments stored in the first part.
absl::StatusOr<BuildInputArgs> StoredInputs(const ShardPart& part,
                                            const std::string& name) {
  BuildInputArgs in;
  CLI::App parser("stored build arguments");
  AddBuildInputOptions(&parser, in);
  std::vector<std::string> tokens = part.arguments;
  std::reverse(tokens.begin(), tokens.end());  // CLI11 parses from the back.
  try {
    parser.parse(tokens);
  } catch (const CLI::ParseError& e) {
    return absl::InvalidArgumentError(absl::StrCat(
        name, ": stored build arguments '", absl::StrJoin(part.arguments, " "),
        "' do not parse with this version of motiongraph: ", e.what()));
  }
  return in;
}

int RunMerge(const MergeArgs& a) {
  Stopwatch watch;
  RunTimes times;
  if (absl::Status s = EnsureParentDirectory(a.out); !s.ok()) return Fail(s);
  // Before loading any mocap: a missing or foreign part fails at once.
  PartSet set;
  if (absl::Status s = CollectWaiting(a, set); !s.ok()) return Fail(s);
  const std::vector<ShardPart>& parts = set.parts;
  const std::vector<std::string>& names = set.names;
  auto stored = StoredInputs(parts[0], names[0]);
  if (!stored.ok()) return Fail(stored.status());
  if (!a.data.empty()) stored->sources.data_dir = a.data;
  if (!a.labels.empty()) stored->sources.labels_file = a.labels;
  stored->build.threads = a.threads;
  auto in = LoadBuildInputs(*stored);
  if (!in.ok()) return Fail(in.status());
  times.read = watch.Lap();
  auto bar = std::make_shared<ProgressBar>();
  if (!a.quiet) {
    in->options.progress = [bar](absl::string_view stage, double f) {
      bar->Update(stage, f);
    };
  }
  auto built = MergeShards(*in->sources.db, in->sources.clip_labels,
                           in->options, in->build_info, parts, names);
  bar->Finish();
  if (!built.ok()) return Fail(built.status());
  times.build = watch.Lap();
  if (absl::Status s = WriteGraphFile(a.out, built->graph); !s.ok())
    return Fail(s);
  times.write = watch.Lap();
  times.total = watch.Total();
  std::printf("merged %zu parts (%d shards)\n", parts.size(), parts[0].shards);
  PrintGraphSummary(a.out, built->report);
  PrintRunTimes(built->report.stages, times, built->report.warnings);
  return 0;
}

}  // namespace

void RegisterMerge(CLI::App& app, Runner& run) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "merge",
      "Finish a sharded build: the part files of every `motiongraph build "
      "--shard I/N` -> one graph file, byte-identical to a one-process build");
  cmd->add_option("parts", args->parts,
                  "Part files (NAME.mgpart), all N, or directories of them")
      ->required();
  cmd->add_option("--out", args->out, "Output NAME.mgraph")->required();
  cmd->add_option("--data", args->data,
                  "Mocap directory, if not where the shards read it");
  cmd->add_option("--labels", args->labels,
                  "Labels sidecar, if not where the shards read it");
  cmd->add_option("--wait-s", args->wait_s,
                  "Wait up to this long for missing parts of shards still "
                  "running (a merge Job started beside the shard Job)")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads,
                  "Worker threads for blending (0 = all cores)");
  cmd->add_flag("--quiet", args->quiet, "No progress bar");
  cmd->callback([args, &run] { run = [args] { return RunMerge(*args); }; });
}

}  // namespace motiongraph::cli
