// Which edges a path search may use (common/synthesis/path_search.cc): the
// clips of the labels it is restricted to (Kovar's per-label pruning), of
// those the locomotion core (the largest strongly connected set of moving
// nodes, so any walk can go on forever), and, with path labels, the cores of
// the kinds they ask for; and which motion kinds a walk can lead from one to
// another.
#ifndef MOTIONGRAPH_COMMON_SYNTHESIS_USABLE_EDGES_H_
#define MOTIONGRAPH_COMMON_SYNTHESIS_USABLE_EDGES_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "common/graph/motion_graph.h"
#include "common/synthesis/path_search.h"

namespace motiongraph {

// Whether a walk can go from one motion kind to another (the labels some clip
// carries that have a locomotion core — the largest strongly connected set of
// moving nodes within the kind): from kind `from`'s core into kind `to`'s over
// the graph-wide core, those two cores and the edges between them, the most a
// search asked for `from` then `to` may use (SearchOptions::path_labels; it
// may use less: the locomotion core's progress rule is not applied here, so
// `reachable` is an upper bound). One entry per ordered pair of such kinds. A
// path asking for `to` after `from` where `reachable` is false pays a
// mismatch for every frame of it.
struct KindReach {
  std::string from, to;
  bool reachable = false;
};
std::vector<KindReach> KindConnections(
    const MotionGraph& g,
    double min_locomotion_speed_m_s = SearchOptions{}.min_locomotion_speed_m_s);

namespace internal {

// The labels a search may ask for, quoted, for a message ("none" if none).
std::string LabelList(const MotionGraph& g);

// The edges a walk may use under `o` (labels, min_locomotion_speed_m_s,
// path_labels), one flag per edge (empty: every edge). InvalidArgument for a
// label the graph does not have; FailedPrecondition when no cycle of motion
// uses only the labels.
absl::StatusOr<std::vector<std::uint8_t>> UsableEdges(const MotionGraph& g,
                                                      const SearchOptions& o);

}  // namespace internal
}  // namespace motiongraph

#endif  // MOTIONGRAPH_COMMON_SYNTHESIS_USABLE_EDGES_H_
