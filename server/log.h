// Server log lines on stderr: "<UTC time> motiongraph-server <text>\n", each
// written with one call under a lock so lines from different threads never
// interleave.
#ifndef MOTIONGRAPH_SERVER_LOG_H_
#define MOTIONGRAPH_SERVER_LOG_H_

#include <string>

#include "absl/strings/string_view.h"

namespace motiongraph::server {

void LogLine(absl::string_view text);

// `text` as a double-quoted log value: quotes, backslashes and control
// characters escaped, cut to `max_chars`.
std::string QuoteForLog(absl::string_view text, std::size_t max_chars = 200);

}  // namespace motiongraph::server

#endif  // MOTIONGRAPH_SERVER_LOG_H_
