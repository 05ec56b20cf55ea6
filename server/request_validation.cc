// Request checks.
#include "server/request_validation.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "common/base/status_macros.h"
#include "common/synthesis/path_io.h"
#include "common/synthesis/search_parameters.h"
#include "server/log.h"

namespace motiongraph::server {
namespace {

// Coordinates beyond kMaxPathCoordinateM (path.h) are refused here with the
// field named, before Path::FromPolyline would.
constexpr double kMaxCoordinateM = kMaxPathCoordinateM;

using absl::InvalidArgumentError;
using absl::ResourceExhaustedError;
using absl::StrCat;

absl::Status CheckCoordinate(int i, const char* field, double v) {
  if (!std::isfinite(v)) {
    return InvalidArgumentError(
        StrCat("path[", i, "].", field, " is not finite (", v, ")"));
  }
  if (std::fabs(v) > kMaxCoordinateM) {
    return InvalidArgumentError(StrCat("path[", i, "].", field, " ", v,
                                       " m is outside [-", kMaxCoordinateM,
                                       ", ", kMaxCoordinateM, "] m"));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<glm::dvec2>> CheckPathPoints(
    const motiongraph::v1::SynthesizeRequest& r, const ServerLimits& limits) {
  const int n = r.path_size();
  if (n == 0) {
    return InvalidArgumentError(
        "path is empty: give at least 2 distinct floor points (x_m, z_m)");
  }
  std::vector<glm::dvec2> points;
  points.reserve(n);
  double length = 0;
  for (int i = 0; i < n; ++i) {
    const motiongraph::v1::FloorPoint& p = r.path(i);
    if (absl::Status s = CheckCoordinate(i, "x_m", p.x_m()); !s.ok()) return s;
    if (absl::Status s = CheckCoordinate(i, "z_m", p.z_m()); !s.ok()) return s;
    points.emplace_back(p.x_m(), p.z_m());
    if (i > 0) length += glm::length(points[i] - points[i - 1]);
  }
  if (n < 2) {
    return InvalidArgumentError(
        "path has 1 point: give at least 2 distinct floor points");
  }
  if (length < PathLimits{}.min_length_m) {
    return InvalidArgumentError(
        StrCat("path is degenerate: its ", n, " points span ", length,
               " m (at least 2 distinct points, ", PathLimits{}.min_length_m,
               " m apart in total, are needed)"));
  }
  if (length > limits.max_path_length_m) {
    return InvalidArgumentError(
        absl::StrFormat("path is %.6g m long; this server accepts at most "
                        "%.6g m (--max-path-length-m)",
                        length, limits.max_path_length_m));
  }
  // After the length: a path too long is usually also too many points, and
  // its length is what the user can change (a 100 m circle is 12,566 points).
  if (n > limits.max_path_points) {
    return InvalidArgumentError(
        StrCat("path has ", n, " points; this server accepts at most ",
               limits.max_path_points, " (--max-path-points)"));
  }
  return points;
}

// OK if `label` (the request's `field`) is one the graph's clips carry
// (ListGraphs labels; not the unlabelled clips' empty one); InvalidArgument
// naming the field and the graph's labels otherwise. The client's value is
// echoed cut to 64 characters (the status conversion bounds the whole message
// too).
absl::Status CheckGraphLabel(const std::string& field, const std::string& label,
                             const LoadedGraph& g) {
  const auto known = g.graph.labels();
  if (!label.empty() &&
      std::find(known.begin(), known.end(), label) != known.end()) {
    return absl::OkStatus();
  }
  std::vector<std::string> names;
  for (const std::string& k : known) {
    if (!k.empty()) names.push_back(k);
  }
  return InvalidArgumentError(StrCat(
      field, " ", QuoteForLog(label, 64), " is not a label of graph '", g.name,
      "' (its labels: ", names.empty() ? "none" : absl::StrJoin(names, ", "),
      ")"));
}

// Each label must be one the graph's clips carry (ListGraphs labels).
absl::Status CheckLabels(const motiongraph::v1::SearchParameters& p,
                         const LoadedGraph& g, SearchOptions* o) {
  if (p.labels_size() > 64) {
    return InvalidArgumentError(StrCat("search.labels has ", p.labels_size(),
                                       " entries; at most 64 are allowed"));
  }
  for (int i = 0; i < p.labels_size(); ++i) {
    MG_RETURN_IF_ERROR(
        CheckGraphLabel(StrCat("search.labels[", i, "]"), p.labels(i), g));
    o->labels.push_back(p.labels(i));
  }
  return absl::OkStatus();
}

// The per-segment labels (path_labels): none, or one per segment of `points`,
// each a label of the graph; as arc stretches for the search (LabelStretches).
absl::Status CheckPathLabels(const motiongraph::v1::SynthesizeRequest& r,
                             const std::vector<glm::dvec2>& points,
                             const LoadedGraph& g, SearchOptions* o) {
  if (r.path_labels_size() == 0) return absl::OkStatus();
  if (r.path_labels_size() + 1 != static_cast<int>(points.size())) {
    return InvalidArgumentError(StrCat("path_labels has ", r.path_labels_size(),
                                       " entries; a path of ", points.size(),
                                       " points takes ", points.size() - 1,
                                       " (one per segment) or none"));
  }
  PathFile file{points, {}};
  for (int i = 0; i < r.path_labels_size(); ++i) {
    MG_RETURN_IF_ERROR(
        CheckGraphLabel(StrCat("path_labels[", i, "]"), r.path_labels(i), g));
    file.labels.push_back(r.path_labels(i));
  }
  o->path_labels = LabelStretches(file);
  return absl::OkStatus();
}

// `field` of the request, or the parameter's default when unset (proto3: 0).
double ValueOrDefault(double value, const NumericParameter& param) {
  return value == 0 ? param.default_value : value;
}

absl::Status CheckSearch(const motiongraph::v1::SearchParameters& p,
                         const ServerLimits& limits, SearchOptions* o,
                         SynthesisOptions* synthesis) {
  namespace sp = search_parameters;
  auto check = [](const NumericParameter& param, double v) {
    return param.Check(v, StrCat("search.", param.name));
  };
  // Unset: the default, or this server's limit when that is lower (a server
  // started with --max-horizon-s below the default still serves requests that
  // leave the horizon to it).
  o->horizon_s = p.horizon_s() == 0 ? std::min(sp::kHorizon.default_value,
                                               limits.max_horizon_s)
                                    : p.horizon_s();
  MG_RETURN_IF_ERROR(check(sp::kHorizon, o->horizon_s));
  if (o->horizon_s > limits.max_horizon_s) {
    return ResourceExhaustedError(StrCat(
        "search.horizon_s ", o->horizon_s, " s exceeds this server's limit of ",
        limits.max_horizon_s, " s (--max-horizon-s)"));
  }
  o->first_horizon_s = ValueOrDefault(p.first_horizon_s(), sp::kFirstHorizon);
  MG_RETURN_IF_ERROR(check(sp::kFirstHorizon, o->first_horizon_s));
  o->keep_ratio = ValueOrDefault(p.keep_ratio(), sp::kKeepRatio);
  MG_RETURN_IF_ERROR(check(sp::kKeepRatio, o->keep_ratio));
  o->halt_radius_m = ValueOrDefault(p.halt_radius_m(), sp::kHaltRadius);
  MG_RETURN_IF_ERROR(check(sp::kHaltRadius, o->halt_radius_m));
  o->halt_min_fraction = p.has_halt_min_fraction()
                             ? p.halt_min_fraction()
                             : sp::kHaltMinFraction.default_value;
  MG_RETURN_IF_ERROR(check(sp::kHaltMinFraction, o->halt_min_fraction));
  o->cost_to_go_s =
      p.has_cost_to_go_s() ? p.cost_to_go_s() : sp::kCostToGo.default_value;
  MG_RETURN_IF_ERROR(check(sp::kCostToGo, o->cost_to_go_s));
  synthesis->follow_tolerance_m =
      ValueOrDefault(p.follow_tolerance_m(), sp::kFollowTolerance);
  MG_RETURN_IF_ERROR(
      check(sp::kFollowTolerance, synthesis->follow_tolerance_m));
  o->max_cpu_s_per_horizon = limits.search_cpu_s_per_horizon;
  return absl::OkStatus();
}

// cleanup (unset: on) and transition_blend (unset: linear) of a request;
// InvalidArgument naming transition_blend for a value this server does not
// know.
absl::Status CheckMotion(bool has_cleanup, bool cleanup, int blend,
                         MotionOptions* o) {
  o->cleanup = has_cleanup ? cleanup : true;
  switch (blend) {
    case motiongraph::v1::TRANSITION_BLEND_UNSPECIFIED:
    case motiongraph::v1::TRANSITION_BLEND_LINEAR:
      o->transition_blend = TransitionBlend::kLinear;
      return absl::OkStatus();
    case motiongraph::v1::TRANSITION_BLEND_INERTIALIZED:
      o->transition_blend = TransitionBlend::kInertialized;
      return absl::OkStatus();
    default:
      return InvalidArgumentError(
          StrCat("transition_blend ", blend,
                 " is not a TransitionBlend this server knows (LINEAR = 1, "
                 "INERTIALIZED = 2)"));
  }
}

}  // namespace

absl::Status ValidateGraphField(absl::string_view graph) {
  if (graph.empty()) {
    return InvalidArgumentError(
        "graph is empty: name one of the graphs ListGraphs returns");
  }
  return absl::OkStatus();
}

absl::Status ValidateClientTag(absl::string_view tag) {
  if (tag.size() > kMaxClientTagChars) {
    return InvalidArgumentError(StrCat("client_tag has ", tag.size(),
                                       " characters; at most ",
                                       kMaxClientTagChars, " are allowed"));
  }
  for (std::size_t i = 0; i < tag.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(tag[i]);
    if (c < 0x20 || c > 0x7e) {
      return InvalidArgumentError(
          StrCat("client_tag character ", i, " is not printable ASCII"));
    }
  }
  return absl::OkStatus();
}

double MotionCapSeconds(const LoadedGraph& g, const ServerLimits& limits) {
  return std::min(limits.max_motion_s,
                  limits.max_frames / g.graph.frame_rate_hz());
}

absl::StatusOr<SynthesisPlan> PlanSynthesis(
    const motiongraph::v1::SynthesizeRequest& r, const LoadedGraph& g,
    const ServerLimits& limits) {
  if (absl::Status s = ValidateClientTag(r.client_tag()); !s.ok()) return s;
  absl::StatusOr<std::vector<glm::dvec2>> points = CheckPathPoints(r, limits);
  if (!points.ok()) return points.status();
  const NumericParameter& spacing_param = search_parameters::kPathSpacing;
  const double spacing = ValueOrDefault(r.path_spacing_m(), spacing_param);
  MG_RETURN_IF_ERROR(spacing_param.Check(spacing, spacing_param.name));
  SynthesisPlan plan;
  if (absl::Status s = CheckLabels(r.search(), g, &plan.search); !s.ok()) {
    return s;
  }
  MG_RETURN_IF_ERROR(CheckPathLabels(r, *points, g, &plan.search));
  MG_RETURN_IF_ERROR(
      CheckSearch(r.search(), limits, &plan.search, &plan.synthesis));
  MG_RETURN_IF_ERROR(CheckMotion(r.has_cleanup(), r.cleanup(),
                                 r.transition_blend(), &plan.synthesis.motion));
  PathLimits path_limits;
  path_limits.max_points = limits.max_path_points;
  path_limits.max_length_m = limits.max_path_length_m;
  absl::StatusOr<Path> path = Path::FromPolyline(*points, spacing, path_limits);
  if (!path.ok()) {
    return absl::Status(path.status().code(),
                        StrCat("path: ", path.status().message()));
  }
  plan.path = *std::move(path);
  // The search's own cap (3 s + 3x the time to walk the path at 0.5 m/s),
  // never above the server's.
  const double cap_s = MotionCapSeconds(g, limits);
  plan.search.max_motion_s =
      std::min(cap_s, 3.0 + 3.0 * plan.path.length_m() / 0.5);
  // Even at the graph's fastest clip speed the path needs this much motion.
  if (g.top_clip_speed_m_s > 0) {
    const double need_s = plan.path.length_m() / g.top_clip_speed_m_s;
    if (need_s > cap_s) {
      return ResourceExhaustedError(absl::StrFormat(
          "path of %.1f m needs at least %.1f s of motion at the top speed "
          "of graph %s (%.2f m/s); this server generates at most %.1f s per "
          "request (--max-motion-s, --max-frames)",
          plan.path.length_m(), need_s, g.name, g.top_clip_speed_m_s, cap_s));
    }
  }
  plan.global_positions = r.include_global_positions();
  return plan;
}

absl::StatusOr<RandomWalkPlan> PlanRandomWalk(
    const motiongraph::v1::RandomWalkRequest& r, const LoadedGraph& g,
    const ServerLimits& limits) {
  if (absl::Status s = ValidateClientTag(r.client_tag()); !s.ok()) return s;
  const double cap_s = MotionCapSeconds(g, limits);
  if (!std::isfinite(r.seconds()) || !(r.seconds() > 0)) {
    return InvalidArgumentError(
        StrCat("seconds ", r.seconds(), " is not in (0, ", cap_s, "]"));
  }
  if (r.seconds() > cap_s) {
    return ResourceExhaustedError(StrCat(
        "seconds ", r.seconds(), " exceeds this server's limit of ", cap_s,
        " s of motion per request (--max-motion-s, ", "--max-frames)"));
  }
  RandomWalkPlan plan;
  plan.seconds = r.seconds();
  plan.seed = r.seed();
  // The tolerance keeps seconds = frames / rate (the cap itself, say) from
  // rounding up to one frame more than the cap.
  plan.frames =
      std::min(limits.max_frames,
               std::max(1, static_cast<int>(std::ceil(
                               r.seconds() * g.graph.frame_rate_hz() - 1e-6))));
  plan.global_positions = r.include_global_positions();
  MG_RETURN_IF_ERROR(CheckMotion(r.has_cleanup(), r.cleanup(),
                                 r.transition_blend(), &plan.motion));
  return plan;
}

}  // namespace motiongraph::server
