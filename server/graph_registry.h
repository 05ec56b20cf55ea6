// The graphs a server holds, by name, each prepared once at load for
// synthesis (common/synthesis/synthesis.h: the search's per-edge root tracks,
// the foot contacts for the sliding metrics, and the fastest clip speed for the
// motion-duration check of a path).
//
// A LoadedGraph is immutable once made and shared by pointer, so a request
// keeps its graph alive without holding any lock. The registry is filled
// while the server is loading and only read afterwards; every method is
// thread-safe.
#ifndef MOTIONGRAPH_SERVER_GRAPH_REGISTRY_H_
#define MOTIONGRAPH_SERVER_GRAPH_REGISTRY_H_

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "common/graph/graph_file.h"
#include "common/graph/motion_graph.h"
#include "common/synthesis/synthesis.h"
#include "common/synthesis/usable_edges.h"

namespace motiongraph::server {

// A prepared graph with the name requests use.
struct LoadedGraph : PreparedGraph {
  // Request name, e.g. "walk-run".
  std::string name;
  // Where it came from (file path), for logs.
  std::string origin;
  // Which kinds a walk can lead from one to another (KindConnections), once.
  std::vector<KindReach> kind_reach;
};

// A graph that was asked for (a --graphs file, a --build spec) and could not
// be loaded: requests naming it get FailedPrecondition with `error`, and
// ListGraphs reports it, while the other graphs are served.
struct FailedGraph {
  std::string name;
  // The file or build spec.
  std::string origin;
  absl::Status error;
};

// Prepares `graph` for synthesis (O(pool frames)) under `name`.
std::shared_ptr<const LoadedGraph> MakeLoadedGraph(std::string name,
                                                   std::string origin,
                                                   MotionGraph graph);

// Graph names: IsValidGraphName (common/graph/graph_file.h).
using ::motiongraph::IsValidGraphName;

class GraphRegistry {
 public:
  // AlreadyExists if the name is taken; InvalidArgument for a bad name.
  absl::Status Add(std::shared_ptr<const LoadedGraph> graph);
  // nullptr if unknown.
  std::shared_ptr<const LoadedGraph> Find(absl::string_view name) const;
  bool Contains(absl::string_view name) const;
  // Sorted by name.
  std::vector<std::shared_ptr<const LoadedGraph>> List() const;
  int size() const;

  // Records a graph that failed to load (the last failure per name wins).
  void AddFailure(FailedGraph failure);
  // The failure recorded under `name`, if any.
  std::optional<FailedGraph> FindFailure(absl::string_view name) const;
  // Sorted by name.
  std::vector<FailedGraph> Failures() const;

 private:
  mutable std::mutex mu_;
  std::map<std::string, std::shared_ptr<const LoadedGraph>, std::less<>>
      graphs_;
  std::map<std::string, FailedGraph, std::less<>> failures_;
};

}  // namespace motiongraph::server

#endif  // MOTIONGRAPH_SERVER_GRAPH_REGISTRY_H_
