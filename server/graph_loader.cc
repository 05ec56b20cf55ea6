// Graph loading, building and caching.
#include "server/graph_loader.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/base/file_io.h"
#include "common/base/status_macros.h"
#include "common/graph/graph_build.h"
#include "common/graph/graph_file.h"
#include "common/graph/graph_sources.h"
#include "common/synthesis/graph_check.h"
#include "server/default_labels.h"

namespace motiongraph::server {
namespace {

namespace fs = std::filesystem;

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
      .count();
}

void Log(const GraphLoadOptions& o, const std::string& line) {
  if (o.log) o.log(line);
}

std::string Describe(const MotionGraph& g) {
  return absl::StrFormat(
      "%d clips, %d frames at %.0f Hz, %d nodes, %d edges, %.1f%% kept",
      static_cast<int>(g.clips().size()), g.num_database_frames(),
      g.frame_rate_hz(), static_cast<int>(g.nodes().size()),
      static_cast<int>(g.edges().size()), 100 * g.FractionOfFramesKept());
}

bool Stopped(const GraphLoadOptions& o) {
  return o.stop != nullptr && o.stop->load();
}

// For a file or folder this process may not read: who it runs as (in the
// image, uid 10001, which a mounted volume's files must be readable by).
std::string ReadableHint() {
  return absl::StrCat(" (this server runs as uid ", geteuid(),
                      ": the folder and its files must be readable by it)");
}

// Every *.mgraph directly in `dir`, sorted, as (name, path).
absl::StatusOr<std::vector<std::pair<std::string, std::string>>> ListGraphFiles(
    const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    return absl::NotFoundError(
        absl::StrCat("--graphs ", dir, ": no such directory"));
  }
  std::vector<std::pair<std::string, std::string>> out;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file(ec) || e.path().extension() != kGraphFileExtension)
      continue;
    out.emplace_back(e.path().stem().string(), e.path().string());
  }
  if (ec) {
    return absl::PermissionDeniedError(
        absl::StrCat("--graphs ", dir, ": ", ec.message(), ReadableHint()));
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Logs one line per stage and per quarter of a stage (the build calls this
// often).
std::function<void(absl::string_view, double)> ProgressLogger(
    const GraphLoadOptions& o, const std::string& name) {
  auto last_stage = std::make_shared<std::string>();
  auto last_quarter = std::make_shared<int>(-1);
  return
      [&o, name, last_stage, last_quarter](absl::string_view stage, double f) {
        const int quarter =
            static_cast<int>(std::floor(std::clamp(f, 0.0, 1.0) * 4));
        if (stage == *last_stage && quarter == *last_quarter) return;
        *last_stage = std::string(stage);
        *last_quarter = quarter;
        Log(o, absl::StrFormat("graph %s: building: %s %3.0f%%", name, stage,
                               100.0 * f));
      };
}

bool IsHex16(absl::string_view s) {
  return s.size() == 16 &&
         s.find_first_not_of("0123456789abcdef") == absl::string_view::npos;
}

// Removes NAME-<16 hex>.mgraph files in `dir` other than `keep`.
void RemoveStaleCacheEntries(const GraphLoadOptions& o, const std::string& dir,
                             const std::string& name, const std::string& keep) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string file = e.path().filename().string();
    if (file.size() != name.size() + 1 + 16 + 7 ||
        !absl::StartsWith(file, name + "-") ||
        !absl::EndsWith(file, ".mgraph") || e.path().string() == keep) {
      continue;
    }
    if (!IsHex16(absl::string_view(file).substr(name.size() + 1, 16))) {
      continue;
    }
    std::error_code rm;
    if (fs::remove(e.path(), rm)) {
      Log(o, absl::StrCat("graph ", name, ": removed stale cache entry ",
                          e.path().string()));
    }
  }
}

// The writer's pid of a WriteFileAtomically temporary of NAME's cache,
// "NAME-<16 hex>.mgraph.tmp.<pid>.<random>", or 0 if `file` is not one.
long TempFileWriterPid(absl::string_view file, const std::string& name) {
  constexpr absl::string_view kTmp = ".mgraph.tmp.";
  if (!absl::StartsWith(file, name + "-")) return 0;
  absl::string_view rest = file.substr(name.size() + 1);
  if (rest.size() < 16 || !IsHex16(rest.substr(0, 16))) return 0;
  rest.remove_prefix(16);
  if (!absl::StartsWith(rest, kTmp)) return 0;
  rest.remove_prefix(kTmp.size());
  const std::size_t dot = rest.find('.');
  long pid = 0;
  std::uint64_t random = 0;
  if (dot == absl::string_view::npos ||
      !absl::SimpleAtoi(rest.substr(0, dot), &pid) || pid <= 0 ||
      !absl::SimpleAtoi(rest.substr(dot + 1), &random)) {
    return 0;
  }
  return pid;
}

// Removes the temporaries that a cache write killed mid-way (SIGKILL, a
// crash, a full disk) left behind for graph `name`: those whose writer
// process is gone. A running writer's file (another server building the
// same graph into the same cache) is kept.
void RemoveAbandonedTempFiles(const GraphLoadOptions& o, const std::string& dir,
                              const std::string& name) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const long pid = TempFileWriterPid(e.path().filename().string(), name);
    if (pid == 0 || !e.is_regular_file(ec)) continue;
    // kill(pid, 0): ESRCH means no such process; EPERM means it exists.
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code rm;
    if (fs::remove(e.path(), rm)) {
      Log(o, absl::StrCat("graph ", name, ": removed ", e.path().string(),
                          " (left by a cache write of process ", pid,
                          ", which is gone)"));
    }
  }
}

// The graph of `spec`: from its cache file when the build record matches,
// else built (and cached). `origin` receives where it came from, `built_now`
// whether it was built by this call.
absl::StatusOr<MotionGraph> BuildOrLoadCached(const GraphLoadOptions& o,
                                              const GraphBuildSpec& spec,
                                              std::string* origin,
                                              bool* built_now) {
  *built_now = false;
  const auto t0 = std::chrono::steady_clock::now();
  GraphSourceOptions sources;
  sources.data_dir = spec.subdir.empty()
                         ? o.data_dir
                         : (fs::path(o.data_dir) / spec.subdir).string();
  sources.clip_glob = spec.clip_glob;
  sources.fps = spec.fps;
  sources.bvh_metres_per_unit = o.bvh_metres_per_unit;
  sources.amc_frame_rate_hz = o.amc_frame_rate_hz;
  sources.skip_unreadable = o.skip_unreadable;
  sources.mirror = o.mirror;
  sources.mirror_optional = true;
  if (o.labels_file == "none") sources.auto_labels = false;
  if (o.labels_file.empty()) {
    sources.labels_text = kDefaultClipLabels;
    sources.labels_name = kDefaultClipLabelsName;
  } else if (o.labels_file != "none") {
    sources.labels_file = o.labels_file;
  }
  Log(o, absl::StrCat("graph ", spec.name, ": reading clips '",
                      spec.clip_glob.empty() ? "*" : spec.clip_glob, "' from ",
                      sources.data_dir));
  MG_ASSIGN_OR_RETURN(GraphSources src, LoadGraphSources(sources));
  for (const std::string& w : src.warnings) {
    Log(o, absl::StrCat("graph ", spec.name, ": warning: ", w));
  }
  GraphBuildOptions build;
  if (!o.threshold.empty())
    MG_RETURN_IF_ERROR(ParseThreshold(o.threshold, build));
  build.bridges_per_kind_pair = o.bridges_per_kind_pair;
  build.bridge_max_rms_m = o.bridge_max_rms_m;
  build.threads = o.build_threads;
  build.stop = o.stop;
  const std::string info = DescribeBuild(sources, build) + src.info;
  const std::uint64_t key =
      Fnv1a64(absl::StrCat(info, "\ngraph-file-version: ", kGraphFileVersion));
  const std::string cache_file =
      (fs::path(o.cache_dir) /
       absl::StrFormat("%s-%016x.mgraph", spec.name, key))
          .string();
  *origin = cache_file;
  std::error_code ec;
  RemoveAbandonedTempFiles(o, o.cache_dir, spec.name);
  if (fs::exists(cache_file, ec)) {
    absl::StatusOr<MotionGraph> cached = ReadGraphFile(cache_file);
    if (cached.ok() && cached->build_info() == info) {
      Log(o, absl::StrFormat("graph %s: loaded cache %s (%.2f s)", spec.name,
                             cache_file, SecondsSince(t0)));
      return cached;
    }
    Log(o,
        absl::StrCat(
            "graph ", spec.name, ": ignoring cache ", cache_file, ": ",
            cached.ok() ? "build record differs" : cached.status().ToString()));
  }
  Log(o, absl::StrFormat("graph %s: building from %d clips (%d frames at "
                         "%.0f Hz); cache %s",
                         spec.name, src.db->num_clips(), src.db->num_frames(),
                         spec.fps, cache_file));
  build.progress = ProgressLogger(o, spec.name);
  MG_ASSIGN_OR_RETURN(BuiltGraph built,
                      BuildMotionGraph(*src.db, src.clip_labels, build, info));
  for (const std::string& w : built.report.warnings) {
    Log(o, absl::StrCat("graph ", spec.name, ": warning: ", w));
  }
  for (const std::string& b : built.report.bridge_pairs) {
    Log(o, absl::StrCat("graph ", spec.name, ": bridges: ", b));
  }
  fs::create_directories(o.cache_dir, ec);
  if (absl::Status s = WriteGraphFile(cache_file, built.graph); !s.ok()) {
    Log(o, absl::StrCat("graph ", spec.name,
                        ": warning: cache not written: ", s.ToString()));
    *origin = absl::StrCat("built from ", sources.data_dir, " (not cached)");
  } else {
    RemoveStaleCacheEntries(o, o.cache_dir, spec.name, cache_file);
  }
  Log(o, absl::StrFormat("graph %s: built in %.2f s", spec.name,
                         SecondsSince(t0)));
  *built_now = true;
  return std::move(built.graph);
}

// Records a graph that could not be loaded and logs it; loading goes on
// with the next one (a stop is the caller's business).
void RecordFailure(const GraphLoadOptions& o, GraphRegistry& registry,
                   std::string name, std::string origin, absl::Status error) {
  Log(o, absl::StrCat("graph ", name, ": FAILED (", origin,
                      "): ", error.ToString(),
                      "; it is not served (any others load as usual)"));
  registry.AddFailure(
      FailedGraph{std::move(name), std::move(origin), std::move(error)});
}

// Every NAME.mgraph of graphs_dir; a file that cannot be read is recorded
// as that graph's failure. Errors: only a missing/unreadable directory and
// a stop.
absl::Status LoadGraphFiles(const GraphLoadOptions& o,
                            GraphRegistry& registry) {
  if (o.graphs_dir.empty()) return absl::OkStatus();
  MG_ASSIGN_OR_RETURN(auto files, ListGraphFiles(o.graphs_dir));
  for (const auto& [name, path] : files) {
    if (Stopped(o)) return absl::CancelledError("loading stopped");
    const auto t0 = std::chrono::steady_clock::now();
    if (!IsValidGraphName(name)) {
      RecordFailure(o, registry, name, path,
                    absl::InvalidArgumentError(absl::StrCat(
                        path, ": graph name '", name,
                        "' must be 1-64 characters of A-Z a-z 0-9 . _ -")));
      continue;
    }
    absl::StatusOr<MotionGraph> g = ReadGraphFile(path);
    if (!g.ok()) {
      absl::Status s = g.status();
      if (absl::IsPermissionDenied(s))
        s = absl::PermissionDeniedError(
            absl::StrCat(s.message(), ReadableHint()));
      RecordFailure(o, registry, name, path, s);
      continue;
    }
    const std::string line = Describe(*g);
    MG_RETURN_IF_ERROR(
        registry.Add(MakeLoadedGraph(name, path, *std::move(g))));
    Log(o, absl::StrFormat("graph %s: loaded %s: %s (%.2f s)", name, path, line,
                           SecondsSince(t0)));
  }
  return absl::OkStatus();
}

// When `subdir` is missing under `data_dir` but `data_dir` itself holds mocap
// files (the subject's folder mounted or given as the data root, one level
// too deep), what to do instead; else empty.
std::string MocapLayoutHint(const std::string& data_dir,
                            const std::string& subdir) {
  if (subdir.empty()) return "";
  std::error_code ec;
  for (fs::directory_iterator it(data_dir, ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string ext =
        absl::AsciiStrToLower(it->path().extension().string());
    if (ext == ".asf" || ext == ".amc" || ext == ".bvh") {
      return absl::StrCat("; ", data_dir, " itself holds mocap files (",
                          it->path().filename().string(),
                          "): give the folder above it, whose ", subdir,
                          "/ holds them");
    }
  }
  return "";
}

// One build spec, unless a graph of that name is already loaded; a build
// that fails is recorded as that graph's failure. Errors: only a stop.
absl::Status LoadBuiltGraph(const GraphLoadOptions& o,
                            const GraphBuildSpec& spec,
                            GraphRegistry& registry) {
  if (registry.Contains(spec.name)) {
    Log(o, absl::StrCat("graph ", spec.name, ": already loaded (",
                        registry.Find(spec.name)->origin, "), not built"));
    return absl::OkStatus();
  }
  if (spec.only_with_data) {
    const fs::path dir = spec.subdir.empty()
                             ? fs::path(o.data_dir)
                             : fs::path(o.data_dir) / spec.subdir;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
      Log(o, absl::StrCat("graph ", spec.name, ": not built: no mocap at ",
                          dir.string(),
                          " (--build=default-if-data builds it only when its "
                          "data is there)",
                          MocapLayoutHint(o.data_dir, spec.subdir)));
      return absl::OkStatus();
    }
  }
  std::string origin;
  bool built_now = false;
  absl::StatusOr<MotionGraph> g =
      BuildOrLoadCached(o, spec, &origin, &built_now);
  if (!g.ok()) {
    if (Stopped(o)) return absl::CancelledError("loading stopped");
    RecordFailure(o, registry, spec.name,
                  absl::StrCat("--build ", FormatGraphBuildSpec(spec)),
                  g.status());
    return absl::OkStatus();
  }
  const std::string line = Describe(*g);
  std::shared_ptr<const LoadedGraph> loaded =
      MakeLoadedGraph(spec.name, origin, *std::move(g));
  // A graph built just now (not read from the cache) is checked once, as
  // `motiongraph build` does: can it follow a line and turn both ways?
  if (built_now) {
    const GraphCheck check = CheckGraphFollowing(*loaded);
    Log(o, absl::StrCat("graph ", spec.name,
                        ": following check: ", DescribeGraphCheck(check)));
    for (const std::string& w : check.warnings)
      Log(o, absl::StrCat("graph ", spec.name, ": warning: ", w));
  }
  MG_RETURN_IF_ERROR(registry.Add(std::move(loaded)));
  Log(o, absl::StrCat("graph ", spec.name, ": ready: ", line));
  return absl::OkStatus();
}

// FailedPrecondition when nothing can be served, or when a graph failed and
// options.require_all_graphs is set; the message names every failure.
absl::Status CheckWhatLoaded(const GraphLoadOptions& o,
                             const GraphRegistry& registry) {
  const std::vector<FailedGraph> failed = registry.Failures();
  std::string failures;
  for (const FailedGraph& f : failed) {
    absl::StrAppend(&failures, failures.empty() ? "" : "; ", f.name, " (",
                    f.origin, "): ", f.error.message());
  }
  if (registry.size() == 0) {
    if (failed.empty()) {
      // Nothing failed: no graph files, and no build, or only builds skipped
      // for want of their mocap (--build=default-if-data).
      for (const GraphBuildSpec& spec : o.builds) {
        if (spec.only_with_data) {
          return absl::FailedPreconditionError(absl::StrCat(
              "no graphs to serve: --graphs holds no .mgraph file and ",
              spec.name, " was not built: no mocap at ",
              (fs::path(o.data_dir) / spec.subdir).string(),
              " (set MOTIONGRAPH_DATA or --data, or mount graph files)",
              MocapLayoutHint(o.data_dir, spec.subdir)));
        }
      }
      return absl::FailedPreconditionError(
          "no graphs to serve: --graphs holds no .mgraph file and no --build "
          "spec was given");
    }
    return absl::FailedPreconditionError(absl::StrCat(
        "no graphs to serve: every graph failed to load: ", failures));
  }
  if (o.require_all_graphs && !failed.empty()) {
    return absl::FailedPreconditionError(absl::StrCat(
        failed.size(),
        " graph(s) failed to load (--require-all-graphs): ", failures));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<GraphBuildSpec> ParseGraphBuildSpec(absl::string_view text) {
  GraphBuildSpec spec;
  const std::size_t eq = text.find('=');
  if (eq == absl::string_view::npos) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--build '", text, "': expected NAME=SUBDIR:GLOB@FPS, e.g. ",
        FormatGraphBuildSpec(DefaultGraphBuildSpec())));
  }
  spec.name = std::string(text.substr(0, eq));
  if (!IsValidGraphName(spec.name)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--build '", text, "': graph name '", spec.name,
                     "' must be 1-64 characters of A-Z a-z 0-9 . _ -"));
  }
  absl::string_view rest = text.substr(eq + 1);
  if (const std::size_t at = rest.rfind('@'); at != absl::string_view::npos) {
    double fps = 0;
    if (!absl::SimpleAtod(rest.substr(at + 1), &fps) || !std::isfinite(fps) ||
        fps < 1 || fps > 1000) {
      return absl::InvalidArgumentError(
          absl::StrCat("--build '", text, "': frame rate '",
                       rest.substr(at + 1), "' is not a number in [1, 1000]"));
    }
    spec.fps = fps;
    rest = rest.substr(0, at);
  }
  if (const std::size_t colon = rest.find(':');
      colon != absl::string_view::npos) {
    spec.subdir = std::string(rest.substr(0, colon));
    rest = rest.substr(colon + 1);
  }
  spec.clip_glob = std::string(rest);
  return spec;
}

std::string FormatGraphBuildSpec(const GraphBuildSpec& s) {
  return absl::StrCat(s.name, "=", s.subdir.empty() ? "" : s.subdir + ":",
                      s.clip_glob, "@", s.fps);
}

GraphBuildSpec DefaultGraphBuildSpec() {
  return GraphBuildSpec{
      "walk-run", "16",
      "16_1[1-9],16_2[0-9],16_3[0-2],16_3[5-9],16_4[0-9],16_5[0-6],16_58", 30};
}

std::string DefaultCacheDirectory() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && xdg[0] == '/') {
    return (fs::path(xdg) / "motiongraph").string();
  }
  if (const char* home = std::getenv("HOME"); home && home[0] != '\0') {
    return (fs::path(home) / ".cache" / "motiongraph").string();
  }
  return ".motiongraph-cache";
}

absl::Status LoadGraphs(const GraphLoadOptions& o, GraphRegistry& registry) {
  MG_RETURN_IF_ERROR(LoadGraphFiles(o, registry));
  for (const GraphBuildSpec& spec : o.builds) {
    if (Stopped(o)) return absl::CancelledError("loading stopped");
    MG_RETURN_IF_ERROR(LoadBuiltGraph(o, spec, registry));
  }
  return CheckWhatLoaded(o, registry);
}

}  // namespace motiongraph::server
