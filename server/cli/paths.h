// Path choice for CLI verbs: a file, one generator (--circle R, --line L,
// ...) or a member of the hard-path suite (--suite-path NAME). Every generator
// starts at the origin heading +Z (metres, floor XZ, Y up); "left" turns
// towards +X, counter-clockwise seen from above (+Y).
#ifndef MOTIONGRAPH_SERVER_CLI_PATHS_H_
#define MOTIONGRAPH_SERVER_CLI_PATHS_H_

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "common/synthesis/path.h"

namespace motiongraph::cli {

struct PathSpec {
  std::string file;
  // Metres, as given (empty: not given).
  std::string circle_r, line_l, eight_r;
  std::string zigzag;   // "leg_m,segments,angle_deg"
  std::string spiral;   // "r0_m,r1_m,turns"
  std::string polygon;  // "vertices,radius_m[,step]"
  std::string suite;    // a hard-path suite member, e.g. "corner-90"
  double spacing_m = 0.01;
};

void AddPathOptions(CLI::App* cmd, PathSpec& spec);

// Exactly one source must be given (InvalidArgument otherwise, naming the
// options). `labels` (may be null) receives a path file's per-segment labels
// as stretches of its arc (LabelStretches; empty for generators).
absl::StatusOr<Path> MakePath(const PathSpec& spec,
                              std::vector<PathLabel>* labels = nullptr);

}  // namespace motiongraph::cli

#endif  // MOTIONGRAPH_SERVER_CLI_PATHS_H_
