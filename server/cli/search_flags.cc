// Search flags from the one definition of their defaults and ranges.
#include "server/cli/search_flags.h"

#include <map>
#include <string>

#include "absl/strings/str_cat.h"
#include "common/synthesis/search_parameters.h"

namespace motiongraph::cli {
namespace {

// A flag for `param`, checked against its range (CLI11 prints the failure
// with the flag's name and exits 2).
void AddParameter(CLI::App* cmd, const NumericParameter& param, double& value) {
  const std::string unit =
      param.unit.empty() ? std::string() : absl::StrCat(" (", param.unit, ")");
  cmd->add_option(std::string(param.cli_flag), value,
                  absl::StrCat(param.help, unit))
      ->check(CLI::Validator(
          [&param](std::string& text) -> std::string {
            double v = 0;
            if (!CLI::detail::lexical_cast(text, v)) return "not a number";
            const absl::Status s = param.Check(v, param.cli_flag);
            return s.ok() ? std::string() : std::string(s.message());
          },
          absl::StrCat(param.min_open ? "(" : "[", param.min, ", ", param.max,
                       "]"),
          "range"))
      ->capture_default_str();
}

}  // namespace

void AddSearchFlags(CLI::App* cmd, SearchOptions& o, SynthesisOptions& so) {
  namespace sp = search_parameters;
  AddParameter(cmd, sp::kHorizon, o.horizon_s);
  AddParameter(cmd, sp::kFirstHorizon, o.first_horizon_s);
  AddParameter(cmd, sp::kKeepRatio, o.keep_ratio);
  AddParameter(cmd, sp::kHaltRadius, o.halt_radius_m);
  AddParameter(cmd, sp::kHaltMinFraction, o.halt_min_fraction);
  AddParameter(cmd, sp::kCostToGo, o.cost_to_go_s);
  AddParameter(cmd, sp::kFollowTolerance, so.follow_tolerance_m);
  cmd->add_option("--max-expansions", o.max_expansions_per_horizon,
                  "Guard: expansions per horizon")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--max-cpu", o.max_cpu_s_per_horizon,
                  "Guard: CPU seconds per horizon")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--max-motion", o.max_motion_s,
                  "Motion cap in seconds (0: 3 s + 3x the time to walk the "
                  "path at 0.5 m/s)")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  cmd->add_flag("--exhaustive", o.exhaustive,
                "No pruning (reference; exponential)");
  cmd->add_option("--labels", o.labels,
                  "Use only clips with these labels, e.g. walk,run")
      ->delimiter(',');
}

void AddMotionFlags(CLI::App* cmd, MotionOptions& motion) {
  cmd->add_flag("!--no-cleanup", motion.cleanup,
                "Leave foot skating in: no footskate cleanup (IK that keeps "
                "planted feet still)");
  const std::map<std::string, TransitionBlend> blends{
      {"linear", TransitionBlend::kLinear},
      {"inertialized", TransitionBlend::kInertialized}};
  cmd->add_option("--transition-blend", motion.transition_blend,
                  "Transitions: linear (Kovar's blend) or inertialized "
                  "(Bollo's offset decay)")
      ->transform(CLI::CheckedTransformer(blends))
      ->default_str("linear");
}

}  // namespace motiongraph::cli
