// The build-time following check (see graph_check.h).
#include "common/synthesis/graph_check.h"

#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "common/synthesis/path_io.h"
#include "common/synthesis/usable_edges.h"

namespace motiongraph {
namespace {

constexpr double kLineM = 10.0;
constexpr double kRadiusM = 1.5;

// The circle turned the other way: mirrored across the start heading (+Z).
std::vector<glm::dvec2> MirroredPoints(std::vector<glm::dvec2> points) {
  for (glm::dvec2& p : points) p.x = -p.x;
  return points;
}

GraphCheckRow Follow(const PreparedGraph& g, const SearchOptions& search,
                     std::string name, const std::vector<glm::dvec2>& points) {
  GraphCheckRow row;
  row.path = std::move(name);
  auto path = Path::FromPolyline(points, 0.01);
  if (!path.ok()) {
    row.error = std::string(path.status().message());
    return row;
  }
  SynthesisOptions options;
  options.motion.cleanup = false;
  auto r = SynthesizePath(g, *path, search, options);
  if (!r.ok()) {
    row.error = std::string(r.status().message());
    return row;
  }
  row.outcome = r->metrics.outcome;
  row.rms_m = r->metrics.rms_deviation_m;
  row.max_cross_track_m = r->metrics.max_cross_track_m;
  row.end_distance_m = r->metrics.end_distance_m;
  row.cpu_s = r->metrics.cpu_s;
  row.ok = Followed(row.outcome) && row.rms_m <= kGraphCheckRmsM;
  return row;
}

// Whether the graph holds mirrored clips (mirror.h names them "<clip>_mirror";
// a user's own clip of that name would hide the mirroring advice).
bool HasMirroredClips(const MotionGraph& g) {
  for (const GraphClip& c : g.clips()) {
    if (absl::EndsWith(c.name, "_mirror")) return true;
  }
  return false;
}

std::string Result(const GraphCheckRow& r) {
  if (!r.error.empty()) return absl::StrCat("failed (", r.error, ")");
  if (!Followed(r.outcome)) {
    return absl::StrFormat("%s, %.2f m RMS, ended %.2f m from the end",
                           OutcomeName(r.outcome), r.rms_m, r.end_distance_m);
  }
  return absl::StrFormat("%.1f cm", 100 * r.rms_m);
}

}  // namespace

GraphCheck CheckGraphFollowing(const PreparedGraph& g,
                               const SearchOptions& search) {
  GraphCheck check;
  const std::vector<glm::dvec2> left = CirclePath(kRadiusM);
  check.rows.push_back(Follow(g, search, absl::StrFormat("line %.0f m", kLineM),
                              LinePath(kLineM)));
  check.rows.push_back(Follow(
      g, search, absl::StrFormat("circle r %.1f m left", kRadiusM), left));
  check.rows.push_back(
      Follow(g, search, absl::StrFormat("circle r %.1f m right", kRadiusM),
             MirroredPoints(left)));
  const GraphCheckRow& line = check.rows[0];
  const GraphCheckRow& l = check.rows[1];
  const GraphCheckRow& r = check.rows[2];
  if (!line.ok) {
    check.warnings.push_back(absl::StrCat(
        "this graph cannot follow a straight ", kLineM, " m line (",
        Result(line),
        "): it has too little locomotion that connects; add walking takes, "
        "or loosen --threshold"));
  }
  if (!l.ok || !r.ok) {
    const bool both = !l.ok && !r.ok;
    std::vector<std::string> remedies;
    if (!HasMirroredClips(g.graph)) {
      remedies.push_back(
          "build with the clips mirrored (the default; --no-mirror or a "
          "skeleton whose sides do not pair up turned it off)");
    }
    remedies.push_back(both ? "add takes that turn"
                            : "add takes that turn that way");
    remedies.push_back("loosen --threshold");
    check.warnings.push_back(absl::StrFormat(
        "this graph cannot follow a circle of radius %.1f m turning %s "
        "(left: %s, right: %s): %s; %s",
        kRadiusM, both ? "either way" : (!l.ok ? "left" : "right"), Result(l),
        Result(r),
        both ? "its clips hardly turn, or their turns do not connect"
             : "its turns that way are few or do not connect",
        absl::StrJoin(remedies, ", or ")));
  }
  // Kinds a path cannot ask for one after the other (path labels).
  std::vector<std::string> apart;
  for (const KindReach& k :
       KindConnections(g.graph, search.min_locomotion_speed_m_s)) {
    if (!k.reachable) apart.push_back(absl::StrCat(k.from, " to ", k.to));
  }
  if (!apart.empty()) {
    check.warnings.push_back(absl::StrCat(
        "no walk on this graph leads from ",
        absl::StrJoin(apart, ", nor from "),
        ": a path labelled one kind and then the other plays the first kind "
        "on (each alone is served); loosen --threshold to connect them, or "
        "allow bridges between them (--bridges, --bridge-max-rms)"));
  }
  return check;
}

std::string DescribeGraphCheck(const GraphCheck& check) {
  std::vector<std::string> parts;
  double cpu = 0;
  for (const GraphCheckRow& r : check.rows) {
    parts.push_back(absl::StrCat(r.path, " ", Result(r)));
    cpu += r.cpu_s;
  }
  return absl::StrFormat("%s (%.2f s search CPU)", absl::StrJoin(parts, ", "),
                         cpu);
}

}  // namespace motiongraph
