// The clip labels built into the server: deploy/graphs/subject16.labels
// (CMU subject 16's trials as walk, run, stop, jump), compiled in so that a
// server or image without the source tree labels its default graph the same.
#ifndef MOTIONGRAPH_SERVER_DEFAULT_LABELS_H_
#define MOTIONGRAPH_SERVER_DEFAULT_LABELS_H_

namespace motiongraph::server {

extern const char kDefaultClipLabels[];      // "<clip glob> <label>" lines
extern const char kDefaultClipLabelsName[];  // For logs and build records

}  // namespace motiongraph::server

#endif  // MOTIONGRAPH_SERVER_DEFAULT_LABELS_H_
