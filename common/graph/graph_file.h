// Graph files (.mgraph): a MotionGraph with its skeleton, frames, build
// parameters and source checksums, in one versioned, checksummed little-endian
// binary file.
//
// Layout: magic "MGRAPH\r\n\x1a\n" (8 bytes; catches text-mode mangling),
// format version (u32), payload size (u64), payload, FNV-1a 64 checksum of the
// payload (u64). The payload is a sequence of length-prefixed sections. Writing
// is atomic (temporary file + rename) and deterministic: building twice gives
// byte-identical files.
#ifndef MOTIONGRAPH_COMMON_GRAPH_GRAPH_FILE_H_
#define MOTIONGRAPH_COMMON_GRAPH_GRAPH_FILE_H_

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "common/graph/motion_graph.h"

namespace motiongraph {

// 2: foot contacts (a section after the edges). 3: bridge transitions (a
// section after the contacts); version 2 files are still read, as graphs
// without bridges.
inline constexpr std::uint32_t kGraphFileVersion = 3;
inline constexpr std::uint32_t kOldestGraphFileVersion = 2;

// Serialises a graph to bytes.
std::string SerializeGraph(const MotionGraph& graph);

// Parses bytes. Errors: InvalidArgument (not a graph file: bad magic; or a
// version this build does not read), DataLoss (truncated, checksum mismatch,
// inconsistent contents). `label` names the file in messages.
absl::StatusOr<MotionGraph> ParseGraph(absl::string_view bytes,
                                       absl::string_view label = "graph");

// Writes atomically / reads a graph file (file errors as in ReadFile, plus the
// above).
absl::Status WriteGraphFile(const std::string& path, const MotionGraph& graph);
absl::StatusOr<MotionGraph> ReadGraphFile(const std::string& path);

// True for 1-64 characters of [A-Za-z0-9._-], the names a server serves
// (a graph file's stem under --graphs): they appear in file names, logs and
// metadata.
bool IsValidGraphName(absl::string_view name);

// The extension a server's --graphs directory is read for.
inline constexpr char kGraphFileExtension[] = ".mgraph";

}  // namespace motiongraph

#endif  // MOTIONGRAPH_COMMON_GRAPH_GRAPH_FILE_H_
