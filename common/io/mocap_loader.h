// Loading mocap from files and directories (issue 13: "your own motion
// capture"): finds ASF, AMC and BVH files (extensions in any case), pairs each
// AMC with its ASF (the rule is in skeleton_pairing.h: an ASF named on the
// command line wins; then "<subject>_<trial>.amc" or "Subject.Take.amc" ->
// "<subject>.asf" in the same directory; then the AMC's "#!OML:ASF" name; then
// the directory's only ASF), reads everything in metres and Y up (guessing a
// BVH file's length unit from the figure's stature unless it is given), checks
// each clip for teleports and joint flips (splitting it there), and groups the
// skeletons by structure (skeleton_groups.h), so BVH files with one hierarchy
// make one skeleton and a folder with two subjects makes two.
//
// Also says where the real data lives: $MOTIONGRAPH_DATA, else the build's
// default (../shared/mocap beside the source tree).
#ifndef MOTIONGRAPH_COMMON_IO_MOCAP_LOADER_H_
#define MOTIONGRAPH_COMMON_IO_MOCAP_LOADER_H_

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "common/io/clip_jumps.h"
#include "common/io/figure_units.h"
#include "common/io/skeleton_groups.h"
#include "common/motion/clip.h"
#include "common/motion/skeleton.h"

namespace motiongraph {

struct MocapLoadOptions {
  // AMC files store no rate; CMU captures at 120 Hz.
  double amc_frame_rate_hz = 120.0;
  // Metres per BVH file unit (0.01 for centimetres). 0, the default, guesses
  // each file's unit from its figure's stature (figure_units.h).
  double bvh_metres_per_unit = 0;
  // The files' up axis; Z-up motion is turned Y-up on reading.
  UpAxis up_axis = UpAxis::kY;
  // Only clips whose name (file stem) matches this glob ('*', '?', '[...]'
  // sets, '\' escapes the next character, comma-separated alternatives like
  // "16_1*,16_2?"). A glob that is exactly some clip's name selects that clip
  // alone, commas and all ("walk, fast"). Empty: all.
  std::string clip_glob;
  int max_files = 10000;
  SkeletonMatchOptions match;
  // Split clips at teleports and joint flips (clip_jumps.h); false keeps them
  // whole and only warns.
  bool split_at_jumps = true;
  JumpCheckOptions jumps;
  // A motion file (AMC or BVH) that cannot be read — truncated, malformed,
  // without a skeleton — is left out with a warning naming it and why
  // (MocapCollection::skipped), instead of failing the whole load. At least
  // one motion file must still be read.
  bool skip_unreadable = false;
};

struct LoadedSkeleton {
  std::string path;
  std::shared_ptr<const Skeleton> skeleton;
  // How its length unit was set: "ASF :units (0.05644 m per unit)",
  // "centimetres (guessed: in these units 16_15.bvh's figure is 1.74 m
  // tall)", "centimetres (--bvh-scale)".
  std::string units;
  // The unit alone ("centimetres", "inches", "ASF :units"), to tell files of
  // one skeleton in different units apart.
  std::string unit_name;
};

struct LoadedClip {
  // The skeleton of its file, into MocapCollection::skeletons.
  int skeleton_index = -1;
  // Its skeleton group, into MocapCollection::groups.
  int group = -1;
  // Its file's stem: the name globs and labels match ("16_15"); clip.name
  // differs for the pieces of a split clip ("16_15@231").
  std::string take;
  // Size in metres (figure_units.h).
  FigureSize figure;
  Clip clip;
  // What the checks found in its take and did to it (also in
  // MocapCollection::warnings and notes; on the first piece of a split take).
  std::vector<std::string> warnings;
  std::vector<std::string> notes;
};

// Clips whose skeletons agree: one graph source.
struct MocapGroup {
  SkeletonGroup skeletons;  // Members index MocapCollection::skeletons.
  std::vector<int> clips;   // Into MocapCollection::clips.
  // Medians over its clips (metres).
  double stature_m = 0;
  double floor_m = 0;
  // The warnings and notes of its clips and of its own checks.
  std::vector<std::string> warnings;
  std::vector<std::string> notes;
};

struct MocapCollection {
  std::vector<LoadedSkeleton> skeletons;
  std::vector<LoadedClip> clips;
  std::vector<MocapGroup> groups;
  // Findings about units, heights, floors, up axes and jumps, one line each,
  // naming the file.
  std::vector<std::string> warnings;
  // Changes made to the input: clip splits, dropped pieces.
  std::vector<std::string> notes;
  // With MocapLoadOptions::skip_unreadable: the motion files left out, as
  // "<path>: <why>" (each also a warning).
  std::vector<std::string> skipped;

  // The skeleton every clip of group g is read with.
  std::shared_ptr<const Skeleton> group_skeleton(int g) const {
    return skeletons[groups[g].skeletons.members[0]].skeleton;
  }
};

// Reads every path (files, or directories searched recursively in sorted
// order). Errors from any file name it by the path it was found at (a folder
// given, the folder and the file) and the line, and end with how to build
// without it (unless MocapLoadOptions::skip_unreadable leaves it out); NotFound
// if a path does not exist, an AMC has no skeleton, or no clip matches a
// non-empty clip_glob (the message lists the clips there); InvalidArgument if
// nothing readable was found or several named ASF files fit one AMC.
absl::StatusOr<MocapCollection> LoadMocap(std::span<const std::string> paths,
                                          const MocapLoadOptions& options = {});

// Shell-style glob match of a whole name (see MocapLoadOptions::clip_glob).
bool GlobMatch(absl::string_view pattern, absl::string_view name);

// InvalidArgument naming the position of a '[' that no ']' closes within its
// comma-separated alternative (a ']' right after '[' or '[!' is a member, as
// in the shell): GlobMatch would read such a set to the alternative's end,
// so '16_1[1-9' would select what '16_1[1-9]' does, and '16_[1,2]5' would
// hold the alternatives '16_[1' and '2]5'.
absl::Status CheckGlob(absl::string_view pattern);

// $MOTIONGRAPH_DATA if set and non-empty, else the compiled-in default.
std::string MocapDataDirectory();

}  // namespace motiongraph

#endif  // MOTIONGRAPH_COMMON_IO_MOCAP_LOADER_H_
