// What a graph can follow, checked right after it is built: the default search
// on three standard paths (a 10 m line, and a circle of radius 1.5 m turning
// left and one turning right), so that a graph that cannot turn — one take,
// clips that turn only one way, stops and starts only — is reported with advice
// before anyone draws a path on it.
#ifndef MOTIONGRAPH_COMMON_SYNTHESIS_GRAPH_CHECK_H_
#define MOTIONGRAPH_COMMON_SYNTHESIS_GRAPH_CHECK_H_

#include <string>
#include <vector>

#include "common/synthesis/outcome.h"
#include "common/synthesis/synthesis.h"

namespace motiongraph {

// One standard path followed with the default search (cleanup off: the
// check is about the walk, not the feet).
struct GraphCheckRow {
  // "line 10 m", "circle r 1.5 m left", ...
  std::string path;
  Outcome outcome = Outcome::kCompleted;
  // Against the path as drawn, metres.
  double rms_m = 0;
  double max_cross_track_m = 0;
  // Where the walk ended from the path's end, metres (a walk that never
  // moves has an RMS of 0 over the frames it made, and ends a path away).
  double end_distance_m = 0;
  double cpu_s = 0;
  // Followed (outcome) and within kGraphCheckRmsM.
  bool ok = false;
  // The search failed before any motion (its status message), else empty.
  std::string error;
};

// A path followed farther off than this (RMS, metres) counts as not followed
// by the check: ten times what the default graph of subject 16 gives.
inline constexpr double kGraphCheckRmsM = 0.15;

struct GraphCheck {
  std::vector<GraphCheckRow> rows;
  // One sentence per problem, with what to do about it; empty when every
  // path was followed.
  std::vector<std::string> warnings;
};

// Runs the check (about 0.1-0.5 s of CPU on subject 16's graphs) with
// `search` (the defaults: what a user of the graph gets, guards included, so
// on a slow or busy CPU a result can differ; tests pass deterministic
// guards).
GraphCheck CheckGraphFollowing(const PreparedGraph& graph,
                               const SearchOptions& search = {});

// "line 10 m 1.1 cm, circle r 1.5 m left 1.3 cm, ... (0.41 s search CPU)".
std::string DescribeGraphCheck(const GraphCheck& check);

}  // namespace motiongraph

#endif  // MOTIONGRAPH_COMMON_SYNTHESIS_GRAPH_CHECK_H_
