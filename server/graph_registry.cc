// Graph registry.
#include "server/graph_registry.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace motiongraph::server {

std::shared_ptr<const LoadedGraph> MakeLoadedGraph(std::string name,
                                                   std::string origin,
                                                   MotionGraph graph) {
  auto g = std::make_shared<LoadedGraph>();
  static_cast<PreparedGraph&>(*g) = PrepareGraph(std::move(graph));
  g->name = std::move(name);
  g->origin = std::move(origin);
  g->kind_reach = KindConnections(g->graph);
  return g;
}

absl::Status GraphRegistry::Add(std::shared_ptr<const LoadedGraph> graph) {
  if (!IsValidGraphName(graph->name)) {
    return absl::InvalidArgumentError(
        absl::StrCat("graph name '", graph->name,
                     "' must be 1-64 characters of A-Z a-z 0-9 . _ -"));
  }
  std::lock_guard<std::mutex> lock(mu_);
  auto [it, inserted] = graphs_.emplace(graph->name, graph);
  if (!inserted) {
    return absl::AlreadyExistsError(
        absl::StrCat("two graphs are named '", graph->name,
                     "': ", it->second->origin, " and ", graph->origin));
  }
  return absl::OkStatus();
}

std::shared_ptr<const LoadedGraph> GraphRegistry::Find(
    absl::string_view name) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = graphs_.find(name);
  return it == graphs_.end() ? nullptr : it->second;
}

bool GraphRegistry::Contains(absl::string_view name) const {
  return Find(name) != nullptr;
}

std::vector<std::shared_ptr<const LoadedGraph>> GraphRegistry::List() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<std::shared_ptr<const LoadedGraph>> out;
  out.reserve(graphs_.size());
  for (const auto& [name, g] : graphs_) out.push_back(g);
  return out;
}

int GraphRegistry::size() const {
  std::lock_guard<std::mutex> lock(mu_);
  return static_cast<int>(graphs_.size());
}

void GraphRegistry::AddFailure(FailedGraph failure) {
  std::lock_guard<std::mutex> lock(mu_);
  std::string name = failure.name;
  failures_.insert_or_assign(std::move(name), std::move(failure));
}

std::optional<FailedGraph> GraphRegistry::FindFailure(
    absl::string_view name) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = failures_.find(name);
  if (it == failures_.end()) return std::nullopt;
  return it->second;
}

std::vector<FailedGraph> GraphRegistry::Failures() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<FailedGraph> out;
  for (const auto& [name, f] : failures_) out.push_back(f);
  return out;
}

}  // namespace motiongraph::server
