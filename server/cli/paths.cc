// Path options shared by synth and sweep.
#include "server/cli/paths.h"

#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "common/base/status_macros.h"
#include "common/base/text_scanner.h"
#include "common/motion/rotation.h"
#include "common/synthesis/path_io.h"
#include "common/synthesis/path_suite.h"

namespace motiongraph::cli {
namespace {

absl::StatusOr<std::vector<double>> Numbers(const std::string& flag,
                                            const std::string& spec,
                                            std::size_t min, std::size_t max) {
  std::vector<double> out;
  for (absl::string_view part : absl::StrSplit(spec, ',')) {
    double v;
    if (!ParseFiniteDouble(TrimWhitespace(part), &v)) {
      return absl::InvalidArgumentError(
          absl::StrCat(flag, " '", spec, "': '", part, "' is not a number"));
    }
    out.push_back(v);
  }
  if (out.size() < min || out.size() > max) {
    return absl::InvalidArgumentError(
        absl::StrCat(flag, " '", spec, "': expected ", min, " to ", max,
                     " comma-separated numbers"));
  }
  return out;
}

// One positive length in metres (a radius, a length).
absl::StatusOr<double> Metres(const std::string& flag,
                              const std::string& spec) {
  MG_ASSIGN_OR_RETURN(std::vector<double> v, Numbers(flag, spec, 1, 1));
  if (!(v[0] > 0)) {
    return absl::InvalidArgumentError(
        absl::StrCat(flag, " ", spec, ": expected metres > 0"));
  }
  return v[0];
}

}  // namespace

// The suite's path names, comma-separated.
std::string SuiteNames() {
  std::string names;
  for (const SuitePath& sp : HardPathSuite())
    absl::StrAppend(&names, names.empty() ? "" : ", ", sp.name);
  return names;
}

void AddPathOptions(CLI::App* cmd, PathSpec& s) {
  cmd->add_option("--path", s.file,
                  "Path file (.json or .csv, metres on the floor, x,z)");
  cmd->add_option("--circle", s.circle_r,
                  "Circle of this radius (m): starts at the origin heading "
                  "+Z, turns left (towards +X, counter-clockwise seen from "
                  "above) around (R, 0), closed");
  cmd->add_option("--line", s.line_l,
                  "Straight line of this length (m) from the origin along +Z");
  cmd->add_option("--figure-eight", s.eight_r,
                  "Figure-eight with lobes of this radius (m): starts at the "
                  "origin heading +Z, the left lobe around (R, 0) first, then "
                  "the right lobe around (-R, 0), crossing the origin");
  cmd->add_option("--zigzag", s.zigzag,
                  "Zigzag 'leg_m,segments,angle_deg': from the origin, legs "
                  "alternately angle_deg left of +Z (towards +X) and right");
  cmd->add_option("--spiral", s.spiral,
                  "Archimedean spiral 'r0_m,r1_m,turns': starts at the origin "
                  "heading +Z, turns left, its radius going from r0 to r1");
  cmd->add_option("--polygon", s.polygon,
                  "Polygon or star 'vertices,radius_m[,step]': vertex 0 at the "
                  "origin, first side along +Z, turning left, closed");
  cmd->add_option("--suite-path", s.suite,
                  "A path of the hard-path suite (motiongraph sweep --suite "
                  "hard), starting at the origin heading +Z: " +
                      SuiteNames());
  cmd->add_option("--path-spacing", s.spacing_m, "Resampling spacing (m)")
      ->capture_default_str();
}

absl::StatusOr<Path> MakePath(const PathSpec& s,
                              std::vector<PathLabel>* labels) {
  const int given = !s.file.empty() + !s.circle_r.empty() + !s.line_l.empty() +
                    !s.eight_r.empty() + !s.zigzag.empty() + !s.spiral.empty() +
                    !s.polygon.empty() + !s.suite.empty();
  if (given != 1) {
    return absl::InvalidArgumentError(
        "give exactly one path: --path FILE, --circle R, --line L, "
        "--figure-eight R, --zigzag, --spiral, --polygon or --suite-path");
  }
  std::vector<glm::dvec2> points;
  if (!s.file.empty()) {
    MG_ASSIGN_OR_RETURN(PathFile f, ReadPathFile(s.file));
    if (labels != nullptr) *labels = LabelStretches(f);
    points = std::move(f.points);
  } else if (!s.circle_r.empty()) {
    MG_ASSIGN_OR_RETURN(const double r, Metres("--circle", s.circle_r));
    points = CirclePath(r);
  } else if (!s.line_l.empty()) {
    MG_ASSIGN_OR_RETURN(const double l, Metres("--line", s.line_l));
    points = LinePath(l);
  } else if (!s.eight_r.empty()) {
    MG_ASSIGN_OR_RETURN(const double r, Metres("--figure-eight", s.eight_r));
    points = FigureEightPath(r);
  } else if (!s.zigzag.empty()) {
    MG_ASSIGN_OR_RETURN(std::vector<double> v,
                        Numbers("--zigzag", s.zigzag, 3, 3));
    points = ZigzagPath(v[0], static_cast<int>(v[1]), v[2] * kDegToRad);
  } else if (!s.spiral.empty()) {
    MG_ASSIGN_OR_RETURN(std::vector<double> v,
                        Numbers("--spiral", s.spiral, 3, 3));
    points = SpiralPath(v[0], v[1], v[2]);
  } else if (!s.suite.empty()) {
    for (SuitePath& sp : HardPathSuite()) {
      if (sp.name == s.suite) points = std::move(sp.points);
    }
    if (points.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("--suite-path '", s.suite,
                       "' is not in the suite (it has: ", SuiteNames(), ")"));
    }
  } else {
    MG_ASSIGN_OR_RETURN(std::vector<double> v,
                        Numbers("--polygon", s.polygon, 2, 3));
    points = PolygonPath(static_cast<int>(v[0]), v[1],
                         v.size() > 2 ? static_cast<int>(v[2]) : 1);
  }
  return Path::FromPolyline(points, s.spacing_m);
}

}  // namespace motiongraph::cli
