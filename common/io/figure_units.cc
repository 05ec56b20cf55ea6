// Figure size from sampled forward kinematics; length-unit guesses; Z-up to
// Y-up.
#include "common/io/figure_units.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_format.h"
#include "common/base/order_statistics.h"
#include "common/motion/clip_stats.h"
#include "common/motion/kinematics.h"

namespace motiongraph {
namespace {

// Stature / pelvis height of a standing adult (anthropometric tables put the
// hip joint at 0.50–0.55 of the stature; the root of mocap skeletons sits a
// little above it).
constexpr double kPelvisShareOfStature = 0.55;

struct Unit {
  double metres_per_unit;
  const char* name;
};
constexpr std::array<Unit, 6> kUnits{{
    {1.0, "metres"},
    {0.01, "centimetres"},
    {0.001, "millimetres"},
    {0.0254, "inches"},
    {0.3048, "feet"},
    {0.0254 / 0.45, "CMU ASF units (1/0.45 inch)"},
}};

}  // namespace

bool ParseUpAxis(const std::string& text, UpAxis* axis) {
  const std::string t = absl::AsciiStrToLower(text);
  if (t == "y") {
    *axis = UpAxis::kY;
  } else if (t == "z") {
    *axis = UpAxis::kZ;
  } else {
    return false;
  }
  return true;
}

FigureSize MeasureFigure(const Skeleton& skeleton, const Clip& clip,
                         int max_frames) {
  FigureSize out;
  const int nf = clip.num_frames();
  const int nj = skeleton.num_joints();
  if (nf == 0 || nj == 0 || max_frames < 1) return out;
  std::vector<int> feet = FootJoints(skeleton);
  const int samples = std::min(nf, max_frames);
  std::vector<double> extent_y, extent_h, root_height, floor;
  std::vector<glm::vec3> pos(nj);
  std::vector<glm::quat> rot(nj);
  for (int s = 0; s < samples; ++s) {
    const int f = samples == 1 ? 0
                               : static_cast<int>(std::lround(
                                     double(s) * (nf - 1) / (samples - 1)));
    ForwardKinematics(skeleton.parents(), skeleton.offsets(),
                      clip.root_positions[f], clip.rotations(f), pos, rot);
    glm::vec3 lo = pos[0], hi = pos[0];
    for (const glm::vec3& p : pos) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    double lowest_foot = lo.y;
    if (!feet.empty()) {
      lowest_foot = pos[feet[0]].y;
      for (int j : feet) lowest_foot = std::min<double>(lowest_foot, pos[j].y);
    }
    extent_y.push_back(hi.y - lo.y);
    extent_h.push_back(std::max(hi.x - lo.x, hi.z - lo.z));
    root_height.push_back(pos[0].y - lowest_foot);
    floor.push_back(lowest_foot);
  }
  out.extent_y = Quantile(extent_y, 0.9);
  out.extent_horizontal = Quantile(extent_h, 0.9);
  out.stature = std::max(out.extent_y,
                         Quantile(root_height, 0.9) / kPelvisShareOfStature);
  out.floor = Quantile(floor, 0.05);
  return out;
}

UnitGuess GuessLengthUnit(double stature) {
  UnitGuess best;
  best.metres_per_unit = 0.01;
  best.unit_name = "centimetres";
  best.stature_m = stature * 0.01;
  best.plausible = false;
  double best_error = 1e300;
  for (const Unit& u : kUnits) {
    const double h = stature * u.metres_per_unit;
    if (!(h >= kMinFigureHeightM && h <= kMaxFigureHeightM)) continue;
    const double error = std::fabs(std::log(h / 1.7));
    if (error < best_error) {
      best_error = error;
      best = UnitGuess{u.metres_per_unit, u.name, h, true};
    }
  }
  return best;
}

std::string UnitName(double metres_per_unit) {
  for (const Unit& u : kUnits) {
    if (std::fabs(metres_per_unit / u.metres_per_unit - 1) < 1e-6)
      return u.name;
  }
  return absl::StrFormat("%.6g m per unit", metres_per_unit);
}

void ConvertZUpToYUp(Clip& clip) {
  // q = rotation of -90° about X; maps +Z to +Y.
  const glm::quat q =
      glm::angleAxis(static_cast<float>(-M_PI / 2), glm::vec3(1, 0, 0));
  for (int f = 0; f < clip.num_frames(); ++f) {
    glm::vec3& p = clip.root_positions[f];
    p = glm::vec3(p.x, p.z, -p.y);
    if (clip.num_joints > 0) {
      glm::quat& r = clip.mutable_rotations(f)[0];
      r = glm::normalize(q * r);
    }
  }
}

}  // namespace motiongraph
