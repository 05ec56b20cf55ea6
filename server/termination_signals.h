// SIGINT/SIGTERM handling that works with gRPC's threads (and as PID 1 in a
// container): Block() masks both signals in the calling thread before any
// other thread exists, so every thread inherits the mask; WaitForSignal()
// then receives them synchronously with sigwait on a thread of our choosing,
// where it is safe to log and call Server::Shutdown.
#ifndef MOTIONGRAPH_SERVER_TERMINATION_SIGNALS_H_
#define MOTIONGRAPH_SERVER_TERMINATION_SIGNALS_H_

#include "absl/status/status.h"

namespace motiongraph::server {

class TerminationSignals {
 public:
  // Call first in main. Internal if the mask cannot be set.
  static absl::Status Block();
  // Blocks until SIGINT or SIGTERM arrives (or Wake is called); returns the
  // signal number (Wake: SIGTERM).
  static int WaitForSignal();
  // Releases a thread in WaitForSignal (used when the server stopped for
  // another reason).
  static void Wake();
};

}  // namespace motiongraph::server

#endif  // MOTIONGRAPH_SERVER_TERMINATION_SIGNALS_H_
