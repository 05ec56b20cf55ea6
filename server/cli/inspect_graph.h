// `motiongraph inspect` on graph files (.mgraph): see inspect_graph.cc.
#ifndef MOTIONGRAPH_SERVER_CLI_INSPECT_GRAPH_H_
#define MOTIONGRAPH_SERVER_CLI_INSPECT_GRAPH_H_

#include <string>
#include <vector>

#include "absl/strings/string_view.h"

namespace motiongraph::cli {

// Whether `path` names a graph file (its extension, any case).
bool IsGraphFilePath(absl::string_view path);

// Prints a summary of each graph file (text, or one JSON object with a
// "graphs" array); returns the exit code (1 or 2 for a file that cannot be
// read, as ExitCodeOf).
int InspectGraphFiles(const std::vector<std::string>& paths, bool json);

}  // namespace motiongraph::cli

#endif  // MOTIONGRAPH_SERVER_CLI_INSPECT_GRAPH_H_
