// Inputs of a graph build: mocap clips from a data directory (filtered by a
// glob, resampled to the graph's frame rate), clip labels from an optional
// sidecar file, joint weights, and a text record of the parameters and source
// checksums that goes into the graph file.
#ifndef MOTIONGRAPH_COMMON_GRAPH_GRAPH_SOURCES_H_
#define MOTIONGRAPH_COMMON_GRAPH_GRAPH_SOURCES_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "common/graph/graph_build.h"
#include "common/io/mocap_loader.h"
#include "common/motion/clip.h"

namespace motiongraph {

struct GraphSourceOptions {
  // A directory searched recursively for ASF/AMC/BVH, or one file.
  std::string data_dir;
  std::string clip_glob;    // Only clips whose name matches (empty: all).
  double fps = 0;           // Resample to this rate; 0 keeps the source rate.
  std::string labels_file;  // Optional "<clip glob> <label>" lines.
  // The same lines as text, used when labels_file is empty (a server's
  // built-in labels); labels_name names them in errors and records.
  std::string labels_text;
  std::string labels_name;
  // Without labels_file or labels_text: label clips by root speed
  // (auto_labels.h) so per-label pruning keeps walks and runs both.
  bool auto_labels = true;
  // Reading (mocap_loader.h): AMC files store no rate; metres per BVH unit,
  // 0 guessing each file's unit from its figure; the files' up axis.
  double amc_frame_rate_hz = 120.0;
  double bvh_metres_per_unit = 0;
  UpAxis up_axis = UpAxis::kY;
  // Split clips at teleports and joint flips (clip_jumps.h).
  bool split_at_jumps = true;
  // Leave out motion files that cannot be read, with a warning each
  // (MocapLoadOptions::skip_unreadable), instead of failing.
  bool skip_unreadable = false;
  // The skeleton group to use when the data holds several (a name from
  // MocapCollection::groups, e.g. "16"); empty: the data must hold one.
  std::string skeleton;
  // Also use every clip mirrored left for right ("<name>_mirror", with its
  // source's label; see mirror.h): twice the motion, turns both ways.
  bool mirror = false;
  // With mirror: a skeleton whose sides cannot be mirrored (MirrorJointMap)
  // gives a warning and unmirrored clips instead of an error (for callers
  // that mirror by default rather than on request).
  bool mirror_optional = false;
};

struct GraphSources {
  std::unique_ptr<ClipDatabase> db;
  std::vector<std::string> clip_labels;  // One per clip ("" when unlabelled).
  std::string info;  // "source: <path> <bytes> <fnv64>" lines, sorted.
  // What was read and decided, one line each, for build reports: skeleton,
  // units, stature, labels, splits ("skeleton 16 (16.asf): 58 clips ...").
  std::vector<std::string> report;
  // Findings a user should act on (units, floors, jumps, other skeletons).
  std::vector<std::string> warnings;
};

// Loads and checks the clips of one skeleton group. FailedPrecondition when
// the data holds several groups and options.skeleton names none of them (the
// message names every group and the flags that choose); NotFound /
// InvalidArgument from the readers.
absl::StatusOr<GraphSources> LoadGraphSources(
    const GraphSourceOptions& options);

// The same from a collection already loaded (LoadMocap with
// MocapOptionsFor(options)), for tools that build one graph per group.
absl::StatusOr<GraphSources> GraphSourcesFromMocap(
    MocapCollection mocap, const GraphSourceOptions& options);

// The loader options that `options` implies.
MocapLoadOptions MocapOptionsFor(const GraphSourceOptions& options);

// Labels sidecar: one "<clip glob> <label>" per line, '#' comments; the first
// matching line labels a clip. InvalidArgument "file:line: ..." for malformed
// lines.
absl::StatusOr<std::vector<std::string>> ReadClipLabels(
    const std::string& path, const std::vector<std::string>& clip_names);
// The same for text already in memory; `source_name` is used as the file
// name in errors.
absl::StatusOr<std::vector<std::string>> ParseClipLabels(
    absl::string_view source_name, absl::string_view text,
    const std::vector<std::string>& clip_names);

// "name=weight,name=weight" (others 1; "*=w" sets the default). NotFound for
// unknown joints, InvalidArgument for bad numbers. Empty spec: uniform (returns
// an empty vector).
absl::StatusOr<std::vector<double>> ParseJointWeights(const std::string& spec,
                                                      const Skeleton& skeleton);

// The parameters of a build as "key: value" lines (stored in graph files,
// printed by tools).
std::string DescribeBuild(const GraphSourceOptions& sources,
                          const GraphBuildOptions& build);

}  // namespace motiongraph

#endif  // MOTIONGRAPH_COMMON_GRAPH_GRAPH_SOURCES_H_
