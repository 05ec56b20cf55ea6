// sigwait-based termination.
#include "server/termination_signals.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cstring>

#include "absl/strings/str_cat.h"

namespace motiongraph::server {
namespace {

sigset_t TerminationSet() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

}  // namespace

absl::Status TerminationSignals::Block() {
  const sigset_t set = TerminationSet();
  if (const int err = pthread_sigmask(SIG_BLOCK, &set, nullptr); err != 0) {
    return absl::InternalError(
        absl::StrCat("pthread_sigmask: ", std::strerror(err)));
  }
  return absl::OkStatus();
}

int TerminationSignals::WaitForSignal() {
  const sigset_t set = TerminationSet();
  int signal = 0;
  while (sigwait(&set, &signal) != 0) {
  }
  return signal;
}

void TerminationSignals::Wake() {
  // Blocked in every thread, so it stays pending until sigwait takes it.
  ::kill(::getpid(), SIGTERM);
}

}  // namespace motiongraph::server
