// The monotonic clock shared by the UI and network threads.
#include "client/network.h"

#include <chrono>

namespace motiongraph::client {

double MonotonicSeconds() {
  static const auto start = std::chrono::steady_clock::now();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace motiongraph::client
