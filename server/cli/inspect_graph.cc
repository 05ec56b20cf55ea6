// `motiongraph inspect G.mgraph...`: what a graph file holds — skeleton, frame
// rate, size, labels, how much of each clip the graph kept, and the build
// record — without a server.
#include "server/cli/inspect_graph.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "common/base/json.h"
#include "common/base/order_statistics.h"
#include "common/graph/graph_file.h"
#include "common/graph/motion_graph.h"
#include "common/synthesis/usable_edges.h"
#include "server/cli/commands.h"

namespace motiongraph::cli {
namespace {

// Frames of each clip on the graph's clip segments (what a walk can play of
// it outside blends), by clip index.
std::vector<int> KeptFramesPerClip(const MotionGraph& g) {
  std::vector<int> kept(g.clips().size(), 0);
  for (const GraphEdge& e : g.edges()) {
    if (e.kind == EdgeKind::kSegment) kept[e.clip] += e.num_frames;
  }
  return kept;
}

// RMS point distance of the graph's transitions (metres; 0 without any), the
// bridges between kinds apart: how rough its blends may be, and in effect the
// threshold the build chose.
struct TransitionSpread {
  double median_m = 0, max_m = 0;
  int bridges = 0;
  double bridge_min_m = 0, bridge_max_m = 0;
};
TransitionSpread SpreadOf(const MotionGraph& g) {
  TransitionSpread out;
  std::vector<double> rms;
  rms.reserve(g.transitions().size());
  for (const GraphTransition& t : g.transitions()) {
    if (!t.bridge) {
      rms.push_back(t.rms_m);
      continue;
    }
    out.bridge_min_m =
        out.bridges == 0 ? t.rms_m : std::min(out.bridge_min_m, t.rms_m);
    out.bridge_max_m = std::max(out.bridge_max_m, t.rms_m);
    ++out.bridges;
  }
  if (rms.empty()) return out;
  out.max_m = *std::max_element(rms.begin(), rms.end());
  out.median_m = ValueAtRank(rms, rms.size() / 2);
  return out;
}

std::string LabelName(const MotionGraph& g, int label) {
  if (label < 0 || label >= static_cast<int>(g.labels().size())) return "";
  return g.labels()[label];
}

void PrintText(const std::string& path, const MotionGraph& g) {
  const std::vector<int> kept = KeptFramesPerClip(g);
  const double fps = g.frame_rate_hz();
  int dropped = 0;
  for (int k : kept) dropped += k == 0;
  std::printf(
      "graph %s: skeleton '%s' (%d joints), %.6g Hz, %zu clip(s), %d frames "
      "(%.1f s) of motion\n",
      path.c_str(), g.skeleton().name().c_str(), g.num_joints(), fps,
      g.clips().size(), g.num_database_frames(), g.num_database_frames() / fps);
  std::printf(
      "  %zu nodes, %zu edges (%zu transitions), window %.3f s; %.1f%% of the "
      "frames kept, %d clip(s) dropped whole\n",
      g.nodes().size(), g.edges().size(), g.transitions().size(),
      g.window_frames() / fps, 100 * g.FractionOfFramesKept(), dropped);
  const TransitionSpread spread = SpreadOf(g);
  std::printf(
      "  transitions' RMS point distance: median %.3f m, largest %.3f m\n",
      spread.median_m, spread.max_m);
  if (spread.bridges > 0) {
    std::printf(
        "  bridges between kinds no transition joins: %d, RMS %.3f-%.3f m "
        "(used only by paths asking for one kind and then the other)\n",
        spread.bridges, spread.bridge_min_m, spread.bridge_max_m);
  }
  // Labels with their clips (the unlabelled clips' label is the empty name).
  std::map<int, int> clips_per_label;
  for (const GraphClip& c : g.clips()) ++clips_per_label[c.label];
  std::string labels;
  for (const auto& [label, count] : clips_per_label) {
    const std::string name = LabelName(g, label);
    absl::StrAppendFormat(
        &labels, "%s%s (%d clip%s)", labels.empty() ? "" : ", ",
        name.empty() ? "unlabelled" : name, count, count == 1 ? "" : "s");
  }
  std::printf("  labels: %s\n", labels.c_str());
  // Which kinds a path may ask for one after the other (path labels).
  std::string reach;
  for (const KindReach& k : KindConnections(g)) {
    absl::StrAppendFormat(&reach, "%s%s to %s %s", reach.empty() ? "" : ", ",
                          k.from, k.to, k.reachable ? "yes" : "NO");
  }
  if (!reach.empty()) std::printf("  a walk leads from: %s\n", reach.c_str());
  std::printf("\n%-24s %-12s %7s %7s %6s\n", "clip", "label", "frames", "kept",
              "kept%");
  for (std::size_t i = 0; i < g.clips().size(); ++i) {
    const GraphClip& c = g.clips()[i];
    const int frames = c.end - c.begin;
    std::printf("%-24s %-12s %7d %7d %5.1f%%\n", c.name.c_str(),
                LabelName(g, c.label).c_str(), frames, kept[i],
                frames > 0 ? 100.0 * kept[i] / frames : 0.0);
  }
  if (!g.build_info().empty()) {
    std::printf("\nbuild:\n");
    for (absl::string_view line :
         absl::StrSplit(g.build_info(), '\n', absl::SkipEmpty()))
      std::printf("  %.*s\n", static_cast<int>(line.size()), line.data());
  }
}

void WriteJson(const std::string& path, const MotionGraph& g, JsonWriter& w) {
  const std::vector<int> kept = KeptFramesPerClip(g);
  w.BeginObject();
  w.Key("path").String(path);
  w.Key("skeleton").String(g.skeleton().name());
  w.Key("joints").Int(g.num_joints());
  w.Key("frame_rate_hz").Number(g.frame_rate_hz());
  w.Key("database_frames").Int(g.num_database_frames());
  w.Key("nodes").Int(static_cast<std::int64_t>(g.nodes().size()));
  w.Key("edges").Int(static_cast<std::int64_t>(g.edges().size()));
  w.Key("transitions").Int(static_cast<std::int64_t>(g.transitions().size()));
  w.Key("window_s").Number(g.window_frames() / g.frame_rate_hz());
  w.Key("frames_kept_fraction").Number(g.FractionOfFramesKept());
  // The kinds a request may ask for, as ListGraphs lists them.
  w.Key("labels").BeginArray();
  for (const std::string& l : CarriedLabels(g)) w.String(l);
  w.EndArray();
  w.Key("kind_reach").BeginArray();
  for (const KindReach& k : KindConnections(g)) {
    w.BeginObject();
    w.Key("from").String(k.from);
    w.Key("to").String(k.to);
    w.Key("reachable").Bool(k.reachable);
    w.EndObject();
  }
  w.EndArray();
  w.Key("transition_rms_m").BeginObject();
  const TransitionSpread spread = SpreadOf(g);
  w.Key("median").Number(spread.median_m);
  w.Key("max").Number(spread.max_m);
  w.EndObject();
  w.Key("bridges").Int(spread.bridges);
  w.Key("clips").BeginArray();
  for (std::size_t i = 0; i < g.clips().size(); ++i) {
    const GraphClip& c = g.clips()[i];
    w.BeginObject();
    w.Key("name").String(c.name);
    w.Key("label").String(LabelName(g, c.label));
    w.Key("frames").Int(c.end - c.begin);
    w.Key("kept_frames").Int(kept[i]);
    w.EndObject();
  }
  w.EndArray();
  w.Key("build_info").String(g.build_info());
  w.EndObject();
}

}  // namespace

bool IsGraphFilePath(absl::string_view path) {
  return absl::EndsWithIgnoreCase(path, kGraphFileExtension);
}

int InspectGraphFiles(const std::vector<std::string>& paths, bool json) {
  JsonWriter w(/*pretty=*/true);
  w.BeginObject().Key("graphs").BeginArray();
  for (std::size_t i = 0; i < paths.size(); ++i) {
    absl::StatusOr<MotionGraph> g = ReadGraphFile(paths[i]);
    if (!g.ok()) {
      std::fprintf(stderr, "motiongraph inspect: %s\n",
                   g.status().ToString().c_str());
      return ExitCodeOf(g.status());
    }
    if (json) {
      WriteJson(paths[i], *g, w);
    } else {
      if (i > 0) std::printf("\n");
      PrintText(paths[i], *g);
    }
  }
  if (json) {
    w.EndArray().EndObject();
    std::printf("%s\n", w.str().c_str());
  }
  return 0;
}

}  // namespace motiongraph::cli
