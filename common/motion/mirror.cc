// Left-right mirroring of clips (see mirror.h).
#include "common/motion/mirror.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace motiongraph {
namespace {

// Names with the side swapped, most specific rule first (empty if the name
// names no side). A namespace before the last ':' ("mixamo:LeftUpLeg") is
// kept; on the rest: "Left"/"Right" at its start or after '_' or ' '
// ("LeftUpLeg", "Character1_LeftFoot"), a "L_"/"R_" prefix, a " L "/" R "
// word ("Bip01 L Thigh"), a "_l"/"_r"/".L"/".R" suffix ("thigh_l",
// "upperarm.L"), and ASF's side letter before a lower-case name ("lfemur").
std::vector<std::string> OtherSides(const std::string& name) {
  const std::size_t colon = name.rfind(':');
  const std::size_t at = colon == std::string::npos ? 0 : colon + 1;
  const absl::string_view ns = absl::string_view(name).substr(0, at);
  const absl::string_view base = absl::string_view(name).substr(at);
  std::vector<std::string> out;
  const auto swapped = [&](std::size_t pos, std::size_t len,
                           absl::string_view to) {
    out.push_back(
        absl::StrCat(ns, base.substr(0, pos), to, base.substr(pos + len)));
  };
  for (const auto& [from, to] :
       {std::pair<absl::string_view, absl::string_view>{"Left", "Right"},
        {"Right", "Left"}}) {
    for (std::size_t p = base.find(from); p != absl::string_view::npos;
         p = base.find(from, p + 1)) {
      if ((p == 0 || base[p - 1] == '_' || base[p - 1] == ' ') &&
          base.size() > p + from.size()) {
        swapped(p, from.size(), to);
        break;
      }
    }
  }
  for (const auto& [from, to] :
       {std::pair<absl::string_view, absl::string_view>{"L_", "R_"},
        {"R_", "L_"}}) {
    if (base.size() > from.size() && absl::StartsWith(base, from))
      swapped(0, from.size(), to);
  }
  for (const auto& [from, to] :
       {std::pair<absl::string_view, absl::string_view>{" L ", " R "},
        {" R ", " L "}}) {
    if (const std::size_t p = base.find(from); p != absl::string_view::npos)
      swapped(p, from.size(), to);
  }
  for (const auto& [from, to] :
       {std::pair<absl::string_view, absl::string_view>{"_l", "_r"},
        {"_r", "_l"},
        {"_L", "_R"},
        {"_R", "_L"},
        {".l", ".r"},
        {".r", ".l"},
        {".L", ".R"},
        {".R", ".L"}}) {
    if (base.size() > from.size() && absl::EndsWith(base, from))
      swapped(base.size() - from.size(), from.size(), to);
  }
  if (base.size() > 1 && (base[0] == 'l' || base[0] == 'r') &&
      std::islower(static_cast<unsigned char>(base[1]))) {
    swapped(0, 1, base[0] == 'l' ? "r" : "l");
  }
  return out;
}

}  // namespace

absl::StatusOr<std::vector<int>> MirrorJointMap(const Skeleton& skeleton) {
  const int n = skeleton.num_joints();
  std::vector<int> map(n);
  int paired = 0;
  for (int j = 0; j < n; ++j) {
    map[j] = j;
    for (const std::string& other : OtherSides(skeleton.names()[j])) {
      const int k = skeleton.FindJoint(other);
      if (k >= 0 && k != j) {
        map[j] = k;
        ++paired;
        break;
      }
    }
  }
  if (paired == 0) {
    return absl::InvalidArgumentError(
        "cannot mirror: no joint names a side (lfemur/rfemur, "
        "LeftUpLeg/RightUpLeg, also after a prefix such as mixamo: or "
        "Character1_, L_/R_, _l/_r, .L/.R, ' L '/' R ')");
  }
  // Several rules may match a name: partners must name each other.
  for (int j = 0; j < n; ++j) {
    if (map[map[j]] != j) {
      return absl::InvalidArgumentError(absl::StrCat(
          "cannot mirror: joint '", skeleton.names()[j], "' pairs with '",
          skeleton.names()[map[j]], "', which pairs with '",
          skeleton.names()[map[map[j]]], "'"));
    }
  }
  for (int j = 1; j < n; ++j) {
    const int p = skeleton.parents()[j];
    if (skeleton.parents()[map[j]] != map[p]) {
      return absl::InvalidArgumentError(absl::StrCat(
          "cannot mirror: joint '", skeleton.names()[j], "' pairs with '",
          skeleton.names()[map[j]], "' but their parents do not pair"));
    }
  }
  // A mirrored rotation is written back through the partner's ASF axis and
  // degrees of freedom (amc_writer), so they must mirror the joint's: axis C
  // -> (w, x, -y, -z) up to sign, the same channels.
  for (int j = 0; j < n; ++j) {
    const int k = map[j];
    const glm::quat a = skeleton.axes()[j], b = skeleton.axes()[k];
    const glm::quat m(a.w, a.x, -a.y, -a.z);  // GLM: (w, x, y, z)
    const bool axes_mirror =
        std::fabs(std::fabs(glm::dot(m, b)) - 1.0f) < 1e-4f;
    const auto cj = skeleton.channels(j), ck = skeleton.channels(k);
    const bool same_channels =
        cj.size() == ck.size() && std::equal(cj.begin(), cj.end(), ck.begin());
    if (!axes_mirror || !same_channels) {
      return absl::InvalidArgumentError(
          absl::StrCat("cannot mirror: joint '", skeleton.names()[j], "' and '",
                       skeleton.names()[k], "' have ",
                       axes_mirror ? "different degrees of freedom"
                                   : "axes that are not mirror images"));
    }
  }
  return map;
}

Clip MirrorClip(const Clip& clip, const std::vector<int>& joint_map,
                std::string name) {
  Clip out;
  out.name = std::move(name);
  out.source_path = clip.source_path;
  out.frame_rate_hz = clip.frame_rate_hz;
  out.num_joints = clip.num_joints;
  out.root_positions.reserve(clip.root_positions.size());
  for (const glm::vec3& p : clip.root_positions)
    out.root_positions.emplace_back(-p.x, p.y, p.z);
  out.local_rotations.resize(clip.local_rotations.size());
  for (int f = 0; f < clip.num_frames(); ++f) {
    const auto in = clip.rotations(f);
    const auto dst = out.mutable_rotations(f);
    for (int j = 0; j < clip.num_joints; ++j) {
      const glm::quat& q = in[joint_map[j]];
      dst[j] = glm::quat(q.w, q.x, -q.y, -q.z);  // GLM: (w, x, y, z)
    }
  }
  return out;
}

}  // namespace motiongraph
