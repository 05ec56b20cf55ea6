// A real motiongraph-server child process for integration tests: started on
// 127.0.0.1 with an ephemeral port (--listen 127.0.0.1:0 --port-file), its
// stderr captured to a log file, killed if a test forgets to stop it.
#ifndef MOTIONGRAPH_TESTS_SERVER_SERVER_PROCESS_H_
#define MOTIONGRAPH_TESTS_SERVER_SERVER_PROCESS_H_

#include <sys/types.h>

#include <chrono>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"

namespace motiongraph::testing {

// The small graph every integration test serves: subject 16's walks 11-16 at
// 30 Hz, built once into a cache under the build tree.
inline constexpr char kTestGraph[] = "test";
std::vector<std::string> TestGraphArgs();

// A fresh directory for one test, removed by the destructor.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name);
  ~ScratchDir();
  const std::string& path() const { return path_; }
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

class ServerProcess {
 public:
  using Env = std::vector<std::pair<std::string, std::string>>;

  // Spawns the server with `args` after --listen/--port-file, waits for the
  // port file (up to 60 s); when `wait_serving`, also for health SERVING.
  // `env` entries are set in the child (value "" unsets).
  static absl::StatusOr<std::unique_ptr<ServerProcess>> Start(
      const std::vector<std::string>& args, bool wait_serving = true,
      const Env& env = {});
  ~ServerProcess();  // SIGKILL if still running.

  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  std::string Log() const;  // Everything on its stderr so far.
  // Health "" SERVING within `timeout` (plaintext, or TLS with `ca_pem`).
  absl::Status WaitServing(std::chrono::milliseconds timeout,
                           const std::string& ca_pem = "");
  void Signal(int signal);
  // The exit code (or 128 + signal) within `timeout`.
  absl::StatusOr<int> WaitExit(std::chrono::milliseconds timeout);

 private:
  ServerProcess() = default;
  pid_t pid_ = -1;
  int port_ = 0;
  std::unique_ptr<ScratchDir> dir_;
  bool exited_ = false;
};

}  // namespace motiongraph::testing

#endif  // MOTIONGRAPH_TESTS_SERVER_SERVER_PROCESS_H_
