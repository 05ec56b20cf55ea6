// `motiongraph inspect FILE_OR_DIR...`: skeleton and clip summaries from
// forward kinematics.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "absl/strings/str_format.h"
#include "common/graph/graph_file.h"
#include "common/io/mocap_loader.h"
#include "common/motion/clip_stats.h"
#include "server/cli/commands.h"
#include "server/cli/inspect_graph.h"

namespace motiongraph::cli {
namespace {

struct InspectArgs {
  std::vector<std::string> paths;
  double amc_fps = 120.0;
  // 0: guess each BVH file's unit from its figure.
  double bvh_scale = 0;
  std::string up_axis = "y";
  std::string clips;
  bool skip_unreadable = false;
  bool json = false;
};

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20) {
      out += absl::StrFormat("\\u%04x", c);
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

int RunInspect(const InspectArgs& args) {
  MocapLoadOptions options;
  options.amc_frame_rate_hz = args.amc_fps;
  options.bvh_metres_per_unit = args.bvh_scale;
  options.clip_glob = args.clips;
  options.skip_unreadable = args.skip_unreadable;
  if (!ParseUpAxis(args.up_axis, &options.up_axis)) {
    std::fprintf(stderr, "motiongraph inspect: --up-axis must be y or z\n");
    return 2;
  }
  std::vector<std::string> paths = args.paths;
  if (paths.empty()) paths.push_back(MocapDataDirectory());
  // Graph files are summarised as graphs; mixed with mocap, which is meant is
  // unclear.
  std::size_t graphs = 0;
  for (const std::string& p : paths) graphs += IsGraphFilePath(p);
  if (graphs == paths.size()) return InspectGraphFiles(paths, args.json);
  if (graphs > 0) {
    std::fprintf(stderr,
                 "motiongraph inspect: give either mocap (ASF/AMC/BVH files "
                 "or folders) or graph files (%s), not both\n",
                 kGraphFileExtension);
    return 2;
  }
  absl::StatusOr<MocapCollection> loaded = LoadMocap(paths, options);
  if (!loaded.ok()) {
    std::fprintf(stderr, "motiongraph inspect: %s\n",
                 loaded.status().ToString().c_str());
    return ExitCodeOf(loaded.status());
  }
  const MocapCollection& m = *loaded;
  if (args.json) std::printf("{\"skeletons\": [");
  for (std::size_t i = 0; i < m.skeletons.size(); ++i) {
    const Skeleton& sk = *m.skeletons[i].skeleton;
    int end_sites = 0;
    for (auto e : sk.is_end_site()) end_sites += e;
    if (args.json) {
      std::printf(
          "%s{\"path\": %s, \"name\": %s, \"joints\": %d, \"end_sites\": %d, "
          "\"channels\": %d, \"metres_per_unit\": %.9g, \"units\": %s}",
          i ? ", " : "", JsonString(m.skeletons[i].path).c_str(),
          JsonString(sk.name()).c_str(), sk.num_joints(), end_sites,
          sk.num_channels(), sk.source().metres_per_unit,
          JsonString(m.skeletons[i].units).c_str());
    } else {
      std::printf(
          "skeleton %-10s %-40s %3d joints (%d end sites), %3d channels, %s\n",
          sk.name().c_str(), m.skeletons[i].path.c_str(), sk.num_joints(),
          end_sites, sk.num_channels(), m.skeletons[i].units.c_str());
    }
  }
  if (args.json) {
    std::printf("], \"clips\": [");
  } else if (!m.clips.empty()) {
    std::printf("\n%-10s %-8s %6s %5s %7s %8s %8s %20s %9s %8s\n", "clip",
                "skeleton", "frames", "fps", "dur_s", "path_m", "net_m",
                "bbox_m (x y z)", "foot_m", "height_m");
  }
  double total_s = 0, total_path = 0;
  int total_frames = 0;
  double worst_drift = 0;
  for (std::size_t i = 0; i < m.clips.size(); ++i) {
    const LoadedClip& lc = m.clips[i];
    const Skeleton& sk = *m.skeletons[lc.skeleton_index].skeleton;
    const ClipStats st = ComputeClipStats(sk, lc.clip);
    const glm::vec3 size = st.bbox_max - st.bbox_min;
    total_s += st.duration_s;
    total_path += st.root_path_length_m;
    total_frames += st.num_frames;
    worst_drift = std::max(worst_drift, st.max_bone_length_drift_m);
    if (args.json) {
      std::printf(
          "%s{\"name\": %s, \"skeleton\": %s, \"frames\": %d, \"fps\": %.6g, "
          "\"duration_s\": %.6g, \"root_path_m\": %.6g, \"root_net_m\": %.6g, "
          "\"bbox_min_m\": [%.4f, %.4f, %.4f], \"bbox_max_m\": [%.4f, %.4f, "
          "%.4f], "
          "\"lowest_foot_m\": %.5f, \"bone_length_drift_m\": %.3g, "
          "\"height_m\": %.4f, \"group\": %s}",
          i ? ", " : "", JsonString(lc.clip.name).c_str(),
          JsonString(sk.name()).c_str(), st.num_frames, st.frame_rate_hz,
          st.duration_s, st.root_path_length_m, st.root_net_distance_m,
          st.bbox_min.x, st.bbox_min.y, st.bbox_min.z, st.bbox_max.x,
          st.bbox_max.y, st.bbox_max.z,
          std::isnan(st.lowest_foot_height_m) ? 0.0 : st.lowest_foot_height_m,
          st.max_bone_length_drift_m, lc.figure.stature,
          JsonString(m.groups[lc.group].skeletons.name).c_str());
    } else {
      std::printf(
          "%-10s %-8s %6d %5.0f %7.2f %8.2f %8.2f %6.2f %6.2f %6.2f %9.4f "
          "%8.2f\n",
          lc.clip.name.c_str(), sk.name().c_str(), st.num_frames,
          st.frame_rate_hz, st.duration_s, st.root_path_length_m,
          st.root_net_distance_m, size.x, size.y, size.z,
          st.lowest_foot_height_m, lc.figure.stature);
    }
  }
  if (args.json) {
    std::printf("], \"groups\": [");
    for (std::size_t g = 0; g < m.groups.size(); ++g) {
      const MocapGroup& group = m.groups[g];
      // Height and floor are measured from clips: null without any.
      const std::string height = group.clips.empty()
                                     ? "null"
                                     : absl::StrFormat("%.4f", group.stature_m);
      const std::string floor =
          group.clips.empty() ? "null" : absl::StrFormat("%.4f", group.floor_m);
      std::printf(
          "%s{\"name\": %s, \"skeletons\": %zu, \"clips\": %zu, "
          "\"height_m\": %s, \"floor_m\": %s}",
          g ? ", " : "", JsonString(group.skeletons.name).c_str(),
          group.skeletons.members.size(), group.clips.size(), height.c_str(),
          floor.c_str());
    }
    std::printf("], \"warnings\": [");
    for (std::size_t w = 0; w < m.warnings.size(); ++w)
      std::printf("%s%s", w ? ", " : "", JsonString(m.warnings[w]).c_str());
    std::printf("]}\n");
  } else {
    std::printf("\n");
    for (const MocapGroup& g : m.groups) {
      if (g.clips.empty()) {
        // No motion to measure a height or floor from (say so, not 0 m).
        std::printf(
            "skeleton group '%s': %zu skeleton file(s), no clips (no motion "
            "file of it was read)\n",
            g.skeletons.name.c_str(), g.skeletons.members.size());
        continue;
      }
      std::printf(
          "skeleton group '%s': %zu skeleton file(s), %zu clip(s), "
          "%.2f m tall, feet at %.3f m\n",
          g.skeletons.name.c_str(), g.skeletons.members.size(), g.clips.size(),
          g.stature_m, g.floor_m);
    }
    for (const std::string& n : m.notes) std::printf("note: %s\n", n.c_str());
    for (const std::string& w : m.warnings)
      std::printf("warning: %s\n", w.c_str());
    std::printf(
        "\n%zu skeleton(s), %zu clip(s), %d frames, %.1f s of motion, %.1f m "
        "of root "
        "travel; largest bone-length drift under FK %.2g m\n",
        m.skeletons.size(), m.clips.size(), total_frames, total_s, total_path,
        worst_drift);
  }
  return 0;
}

}  // namespace

void RegisterInspect(CLI::App& app, Runner& run) {
  auto args = std::make_shared<InspectArgs>();
  CLI::App* cmd = app.add_subcommand(
      "inspect",
      "Summarise skeletons and clips: joints, frames, fps, duration, root "
      "travel, bounding box, lowest foot height (all in metres, seconds); "
      "given .mgraph files, what each graph holds: skeleton, rate, size, "
      "labels, frames kept per clip, how it was built");
  cmd->add_option(
      "paths", args->paths,
      "ASF/AMC/BVH files or directories (default: $MOTIONGRAPH_DATA), or "
      "graph files (.mgraph)");
  cmd->add_option("--amc-fps", args->amc_fps,
                  "Frame rate of AMC files (they do not store it)")
      ->capture_default_str();
  cmd->add_option("--bvh-scale", args->bvh_scale,
                  "Metres per BVH unit (0.01 = centimetres; 0 = guess each "
                  "file's unit from its figure's height)")
      ->capture_default_str();
  cmd->add_option("--up-axis", args->up_axis, "Up axis of the files: y or z")
      ->capture_default_str();
  cmd->add_option("--clips", args->clips,
                  "Only clips matching this glob, e.g. '16_1*,16_2?'");
  cmd->add_flag("--skip-unreadable", args->skip_unreadable,
                "Leave out AMC/BVH files that cannot be read, each named in "
                "a warning, instead of failing");
  cmd->add_flag("--json", args->json, "Machine-readable output");
  cmd->callback([args, &run] { run = [args] { return RunInspect(*args); }; });
}

}  // namespace motiongraph::cli
