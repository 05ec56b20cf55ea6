// Motion-graph construction: options, point clouds, and the stage list of a
// one-process build (graph_build_stages.h).
#include "common/graph/graph_build.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/base/status_macros.h"
#include "common/graph/graph_build_stages.h"
#include "common/motion/kinematics.h"

namespace motiongraph {

double GraphBuildReport::StageSeconds(absl::string_view name) const {
  for (const StageTime& t : stages) {
    if (t.name == name) return t.seconds;
  }
  return 0;
}

FrameClouds MakeFrameClouds(const ClipDatabase& db,
                            const std::vector<double>& joint_weights) {
  FrameClouds c;
  const Skeleton& s = db.skeleton();
  const int nj = s.num_joints();
  c.num_joints = nj;
  c.weights =
      joint_weights.empty() ? std::vector<double>(nj, 1.0) : joint_weights;
  c.positions.resize(static_cast<std::size_t>(db.num_frames()) * nj);
  c.root_yaw_rad = RootHeadings(db);
  c.clip_begin.push_back(0);
  std::vector<glm::quat> rot(nj);
  for (int ci = 0; ci < db.num_clips(); ++ci) {
    const Clip& clip = db.clip(ci);
    const int base = db.clip_begin(ci);
    for (int f = 0; f < clip.num_frames(); ++f) {
      ForwardKinematics(
          s.parents(), s.offsets(), clip.root_positions[f], clip.rotations(f),
          std::span<glm::vec3>(c.positions)
              .subspan(static_cast<std::size_t>(base + f) * nj, nj),
          rot);
    }
    c.clip_begin.push_back(db.clip_end(ci));
  }
  return c;
}

std::vector<double> RootHeadings(const ClipDatabase& db) {
  std::vector<double> yaw(db.num_frames());
  for (int ci = 0; ci < db.num_clips(); ++ci) {
    const Clip& clip = db.clip(ci);
    // The root's global rotation is its local one (forward kinematics).
    for (int f = 0; f < clip.num_frames(); ++f)
      yaw[db.clip_begin(ci) + f] = YawOf(glm::dquat(clip.rotations(f)[0]));
  }
  return yaw;
}

absl::StatusOr<int> CheckGraphBuildOptions(
    const ClipDatabase& db, const std::vector<std::string>& clip_labels,
    const GraphBuildOptions& o) {
  const int nj = db.skeleton().num_joints();
  const double fps = db.frame_rate_hz();
  if (db.num_clips() == 0)
    return absl::InvalidArgumentError("no clips to build a graph from");
  if (!(o.window_s > 0) || o.window_s > 10) {
    return absl::InvalidArgumentError(
        absl::StrCat("window ", o.window_s, " s: expected (0, 10]"));
  }
  const int k = static_cast<int>(std::lround(o.window_s * fps));
  if (k < 2) {
    return absl::InvalidArgumentError(
        absl::StrCat("window ", o.window_s, " s at ", fps, " Hz is ", k,
                     " frame(s): need at least 2"));
  }
  if (!(o.max_rms_m > 0)) {
    return absl::InvalidArgumentError(
        "the RMS threshold must be positive (metres)");
  }
  if (const std::string bad = CheckThresholdSelectOptions(o.auto_threshold);
      o.accept == AcceptRule::kAuto && !bad.empty()) {
    return absl::InvalidArgumentError(bad);
  }
  if (o.accept == AcceptRule::kBestFraction &&
      !(o.keep_fraction > 0 && o.keep_fraction <= 1)) {
    return absl::InvalidArgumentError("the keep fraction must be in (0, 1]");
  }
  if (o.bridges_per_kind_pair < 0 || o.bridges_per_kind_pair > 10000) {
    return absl::InvalidArgumentError(
        absl::StrCat("bridges per pair of kinds ", o.bridges_per_kind_pair,
                     " is not in [0, 10000] (--bridges)"));
  }
  if (!(o.bridge_max_rms_m >= 0 && o.bridge_max_rms_m <= 10)) {
    return absl::InvalidArgumentError(
        absl::StrCat("the bridges' largest RMS distance ", o.bridge_max_rms_m,
                     " m is not in [0, 10] m (--bridge-max-rms)"));
  }
  if (!o.joint_weights.empty() &&
      static_cast<int>(o.joint_weights.size()) != nj) {
    return absl::InvalidArgumentError(absl::StrCat(
        o.joint_weights.size(), " joint weights for ", nj, " joints"));
  }
  if (!clip_labels.empty() &&
      static_cast<int>(clip_labels.size()) != db.num_clips()) {
    return absl::InvalidArgumentError("one label per clip expected");
  }
  return k;
}

namespace build {

void ForChunks(std::size_t n, int threads,
               const std::function<void(std::size_t, std::size_t)>& fn) {
  // Below this many items per thread a thread costs more than it saves.
  constexpr std::size_t kMinChunk = 64;
  std::size_t t = threads > 0 ? threads : std::thread::hardware_concurrency();
  t = std::clamp<std::size_t>(n / kMinChunk, 1, std::max<std::size_t>(t, 1));
  std::vector<std::thread> pool;
  for (std::size_t w = 1; w < t; ++w)
    pool.emplace_back(fn, n * w / t, n * (w + 1) / t);
  fn(0, n / t);
  for (std::thread& th : pool) th.join();
}

absl::Status RunStages(BuildState& s, std::span<const BuildStage> stages) {
  using Clock = std::chrono::steady_clock;
  auto process_cpu = [] {
    timespec t;
    ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
  };
  const auto start = Clock::now();
  for (const BuildStage& stage : stages) {
    if (s.options->progress) s.options->progress(stage.name, 0);
    const auto t0 = Clock::now();
    const double cpu0 = process_cpu();
    MG_RETURN_IF_ERROR(stage.run(s));
    s.report.stages.push_back(StageTime{
        stage.name, std::chrono::duration<double>(Clock::now() - t0).count(),
        process_cpu() - cpu0});
    if (s.options->stop != nullptr && s.options->stop->load()) {
      return absl::CancelledError("graph build: stopped");
    }
  }
  s.report.total_s +=
      std::chrono::duration<double>(Clock::now() - start).count();
  return absl::OkStatus();
}

absl::StatusOr<BuildState> StartBuild(
    const ClipDatabase& db, const std::vector<std::string>& clip_labels,
    const GraphBuildOptions& options, std::string build_info) {
  BuildState s;
  MG_ASSIGN_OR_RETURN(s.k, CheckGraphBuildOptions(db, clip_labels, options));
  s.db = &db;
  s.clip_labels = &clip_labels;
  s.options = &options;
  s.build_info = std::move(build_info);
  double weight_sum = 0;
  if (options.joint_weights.empty()) {
    for (int j = 0; j < db.skeleton().num_joints(); ++j) weight_sum += 1.0;
  } else {
    for (double w : options.joint_weights) weight_sum += w;
  }
  s.window_weight = s.k * weight_sum;
  GraphBuildReport& r = s.report;
  r.clips = db.num_clips();
  r.frames = db.num_frames();
  r.frame_rate_hz = db.frame_rate_hz();
  r.window_frames = s.k;
  return s;
}

std::span<const BuildStage> GraphStages() {
  static constexpr BuildStage kStages[] = {
      {"accept", AcceptCandidates}, {"align", AlignTransitions},
      {"nodes", PlaceNodes},        {"edges", ConnectEdges},
      {"prune", PruneGraph},        {"bridge", BridgeKinds},
      {"blend", BlendTransitions},  {"assemble", AssembleGraph},
  };
  return kStages;
}

}  // namespace build

absl::StatusOr<BuiltGraph> BuildMotionGraph(
    const ClipDatabase& db, const std::vector<std::string>& clip_labels,
    const GraphBuildOptions& options, std::string build_info) {
  MG_ASSIGN_OR_RETURN(
      build::BuildState s,
      build::StartBuild(db, clip_labels, options, std::move(build_info)));
  std::vector<build::BuildStage> stages = {
      {"clouds", build::ComputeClouds},
      {"distance map", build::FindCandidates},
  };
  for (const build::BuildStage& stage : build::GraphStages())
    stages.push_back(stage);
  MG_RETURN_IF_ERROR(build::RunStages(s, stages));
  if (options.progress) options.progress("done", 1);
  return BuiltGraph{std::move(s.graph), std::move(s.report)};
}

absl::Status ParseThreshold(const std::string& spec, GraphBuildOptions& build) {
  double v = 0;
  if (spec == "auto") {
    build.accept = AcceptRule::kAuto;
  } else if (std::sscanf(spec.c_str(), "rms:%lf", &v) == 1) {
    if (!(v > 0 && std::isfinite(v))) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "--threshold '%s': the RMS distance must be metres > 0", spec));
    }
    build.accept = AcceptRule::kMaxRms;
    build.max_rms_m = v;
  } else if (std::sscanf(spec.c_str(), "best:%lf", &v) == 1) {
    if (!(v > 0 && v <= 100)) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "--threshold '%s': the share of local minima kept must be a "
          "percentage in (0, 100] (or a fraction in (0, 1])",
          spec));
    }
    build.accept = AcceptRule::kBestFraction;
    build.keep_fraction = v > 1.0 ? v / 100.0 : v;
  } else {
    return absl::InvalidArgumentError(
        absl::StrFormat("--threshold '%s': expected auto, rms:<metres> (e.g. "
                        "rms:0.05) or best:<percent> (e.g. best:60)",
                        spec));
  }
  return absl::OkStatus();
}

}  // namespace motiongraph
