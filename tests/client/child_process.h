// Child processes for the client's end-to-end test: spawn with output to a log
// file, wait with a timeout, kill. (tests/server/server_process.h does the same
// for the server's tests with health checks on top; the client test needs only
// this much because the client waits for the server.)
#ifndef MOTIONGRAPH_TESTS_CLIENT_CHILD_PROCESS_H_
#define MOTIONGRAPH_TESTS_CLIENT_CHILD_PROCESS_H_

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace motiongraph::testing {

class ChildProcess {
 public:
  // Starts argv[0] with argv, stdout and stderr appended to `log_path`. `env`
  // entries
  // ("NAME=value") are added to the environment.
  static absl::StatusOr<ChildProcess> Start(
      const std::vector<std::string>& argv, const std::string& log_path,
      const std::vector<std::string>& env = {});
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ~ChildProcess();  // SIGKILL and reap if still running.

  // The exit code (128 + signal when killed), or nothing after `timeout`.
  std::optional<int> Wait(std::chrono::milliseconds timeout);
  // SIGTERM, then SIGKILL after `grace`; returns the exit code.
  int Stop(std::chrono::milliseconds grace = std::chrono::seconds(10));
  pid_t pid() const { return pid_; }

 private:
  explicit ChildProcess(pid_t pid) : pid_(pid) {}
  pid_t pid_ = -1;
  bool exited_ = false;
};

// Waits until `path` holds a positive integer (a --port-file), up to `timeout`.
// FailedPrecondition with `log_path`'s contents if `process` exits first.
absl::StatusOr<int> WaitForPortFile(ChildProcess& process,
                                    const std::string& path,
                                    const std::string& log_path,
                                    std::chrono::milliseconds timeout);

}  // namespace motiongraph::testing

#endif  // MOTIONGRAPH_TESTS_CLIENT_CHILD_PROCESS_H_
