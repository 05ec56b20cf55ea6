// The user-facing numbers of a path synthesis — search depth, commit share,
// halting, cost-to-go, path spacing — each defined once: its default, its
// accepted range and its unit. SearchOptions takes its defaults from here,
// SearchPath and the server check values against these ranges, the CLI's and
// the desktop client's flags and sliders read their defaults and bounds from
// here, so the four can never drift apart.
//
// A range is closed, [min, max], unless min_open says (min, max]. Values are in
// the parameter's unit (seconds, metres or a share); the proto and JSON field
// of each is its `name`.
#ifndef MOTIONGRAPH_COMMON_SYNTHESIS_SEARCH_PARAMETERS_H_
#define MOTIONGRAPH_COMMON_SYNTHESIS_SEARCH_PARAMETERS_H_

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace motiongraph {

struct NumericParameter {
  // Field name in SearchParameters (proto), the metrics JSON and the docs.
  absl::string_view name;
  // The `motiongraph synth` flag (the desktop client uses the same).
  absl::string_view cli_flag;
  // "s", "m" or "" for a share.
  absl::string_view unit;
  double default_value;
  double min;
  double max;
  // True: min itself is not accepted, (min, max].
  bool min_open;
  // One line for --help and tooltips.
  absl::string_view help;

  bool Accepts(double v) const {
    return (min_open ? v > min : v >= min) && v <= max;
  }
  // OK, or InvalidArgument "<field> <v> <unit> is not in [min, max] <unit>"
  // (NaN and infinities included). `field` names the value where it came from,
  // e.g. "search.horizon_s" or "--horizon".
  absl::Status Check(double v, absl::string_view field) const;
};

namespace search_parameters {

// n: each branch and bound looks this far ahead. Below 0.1 s a horizon holds
// a few frames and cannot see a turn coming; above 10 s the search is
// exponential in practice. 2.5 s: over the hard-path suite on four graphs it
// follows better than 2 s (walkable worst 15.2 -> 5.5 cm on the default
// build, largest deviation 1.71 -> 0.33 m) at 1.3-2.9x the search CPU; 3 s
// runs into the CPU guard on a quarter of the paths (README, "The default
// build and the default search").
inline constexpr NumericParameter kHorizon{
    "horizon_s", "--horizon",
    "s",         2.5,
    0.1,         10.0,
    false,       "Search horizon n: how far ahead each branch and bound looks"};

// The first step's horizon (at most kHorizon's value): the first chunk waits
// for it, and it starts every clip at the path's start, so it costs most of a
// search. 2 s keeps the first chunk where it was with a 2 s horizon (suite
// median about 50 ms here) while later steps look further.
inline constexpr NumericParameter kFirstHorizon{
    "first_horizon_s",
    "--first-horizon",
    "s",
    2.0,
    0.1,
    10.0,
    false,
    "Horizon of the first step only, which the first chunk waits for (at most "
    "the horizon)"};

// m: the share of each horizon's best walk committed before searching again.
inline constexpr NumericParameter kKeepRatio{
    "keep_ratio", "--keep",
    "",           0.5,
    0.05,         1.0,
    false,        "Share m of each horizon's best walk to commit"};

// Halting: the root this close to the path's end ...
inline constexpr NumericParameter kHaltRadius{
    "halt_radius_m",
    "--halt-radius",
    "m",
    0.3,
    0.01,
    10.0,
    false,
    "Halt within this distance of the path's end"};

// ... after covering this share of the path's length.
inline constexpr NumericParameter kHaltMinFraction{
    "halt_min_fraction",
    "--halt-fraction",
    "",
    0.95,
    0.0,
    1.0,
    false,
    "Halt only after covering this share of the path"};

// Cost-to-go (ours): a horizon's walk is also charged its final deviation for
// this many seconds more. 0 is Kovar's objective.
inline constexpr NumericParameter kCostToGo{
    "cost_to_go_s",
    "--cost-to-go",
    "s",
    0.0,
    0.0,
    4.0,
    false,
    "Charge a horizon's walk its final deviation for this many seconds more "
    "(0: Kovar's objective)"};

// Resampling of the user's polyline (seed Algorithm 2).
inline constexpr NumericParameter kPathSpacing{
    "path_spacing_m",
    "--spacing",
    "m",
    0.01,
    0.001,
    1.0,
    false,
    "Resample the path at this spacing"};

// A path synthesis whose character strays further than this from the drawn
// line (cross-track), or leaves a point of the line further than this from
// its walk, did not follow it (Outcome::kCannotFollow).
inline constexpr NumericParameter kFollowTolerance{
    "follow_tolerance_m",
    "--follow-tolerance",
    "m",
    1.0,
    0.01,
    100.0,
    false,
    "Report 'cannot follow' when the character strays further than this from "
    "the path, or the path traced in order gets further than this from the "
    "walk (less for a drawing under 3 m across: a third of its size, not "
    "below what its walkable version may leave out unless that is over half "
    "its size)"};

// A drawing smaller than three follow tolerances is held to a third of its
// size (its bounding box's diagonal) instead, but never to less than its
// walkable version may leave out (kWalkableMaxMissRadii turning radii): a
// 0.3 m circle walked as a 1.7 m loop strayed 0.86 m and, within the 1 m
// tolerance, "followed". A quarter of the size with no floor failed walks
// that follow their walkable version well (corner-150 of the hard-path
// suite: 0.87 m against 0.84 m; a 1.5 m spike on its keyhole).
inline constexpr double kFollowToleranceShareOfSize = 1.0 / 3.0;

// ... and that floor is at most half the drawing's size: a 0.2 m circle
// (0.57 m across) was "followed" by a 9 cm stub of walk, every drawn point
// within the 0.75 m floor of it.
inline constexpr double kFollowToleranceFloorShareOfSize = 0.5;

}  // namespace search_parameters
}  // namespace motiongraph

#endif  // MOTIONGRAPH_COMMON_SYNTHESIS_SEARCH_PARAMETERS_H_
