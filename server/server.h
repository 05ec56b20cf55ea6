// The motiongraph gRPC server: MotionGraphService plus the standard health
// and reflection services, on one listening address.
//
// Lifecycle. Start binds the address and starts serving at once with health
// NOT_SERVING (the overall "" service and "motiongraph.v1.MotionGraphService"),
// writes the port file, then loads and builds the graphs on a background
// thread; health turns SERVING when every graph is ready. Shutdown(deadline)
// drains in two steps: first health turns NOT_SERVING while the server keeps
// listening and answering (so readiness probes see NOT_SERVING, not a
// refused connection), new streams get UNAVAILABLE and running streams may
// finish, until none is left or the deadline passes; then it stops
// accepting calls, cancels what still runs (their searches stop) and stops
// the worker pool. Wait blocks until that is done. A graph that fails to
// load shuts the server down and Wait returns the error.
//
// Reflection is served only when no bearer token is required: with
// --auth-token-file every call except health needs the token, and clients
// use the published .proto instead of reflection.
#ifndef MOTIONGRAPH_SERVER_SERVER_H_
#define MOTIONGRAPH_SERVER_SERVER_H_

#include <grpcpp/server.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/status.h"
#include "common/graph/graph_build.h"
#include "server/graph_loader.h"
#include "server/graph_registry.h"
#include "server/limits.h"
#include "server/memory_trimmer.h"
#include "server/metrics_http.h"
#include "server/server_stats.h"
#include "server/stall_timer.h"
#include "server/worker_pool.h"

namespace motiongraph::server {

class MotionGraphServiceImpl;

class Server {
 public:
  struct Options {
    std::string listen = "127.0.0.1:50051";  // host:port; port 0 = any free.
    std::string port_file;   // If set, the bound port is written there.
    std::string graphs_dir;  // Every NAME.mgraph is served as NAME.
    std::string data_dir;  // Mocap root for builds ("" = MocapDataDirectory()).
    // Built when missing from graphs_dir (default: walk-run; the server's
    // main passes none when --graphs is given without --build).
    std::vector<GraphBuildSpec> builds = {DefaultGraphBuildSpec()};
    // GraphLoadOptions::threshold, bvh_metres_per_unit, amc_frame_rate_hz.
    std::string threshold = "auto";
    double bvh_metres_per_unit = 0;
    double amc_frame_rate_hz = 120;
    // GraphLoadOptions::bridges_per_kind_pair, bridge_max_rms_m.
    int bridges_per_kind_pair = GraphBuildOptions{}.bridges_per_kind_pair;
    double bridge_max_rms_m = GraphBuildOptions{}.bridge_max_rms_m;
    bool skip_unreadable = false;  // GraphLoadOptions::skip_unreadable
    bool mirror = true;            // GraphLoadOptions::mirror
    // Exit when any graph fails to load, instead of serving the others.
    bool require_all_graphs = false;
    std::string cache_dir;    // "" = DefaultCacheDirectory().
    int build_threads = 0;    // 0 = all cores.
    std::string labels_file;  // GraphLoadOptions::labels_file ("" built in).
    std::string tls_cert_file, tls_key_file;  // PEM; both or neither.
    std::string auth_token_file;              // "" = no token required.
    ServerLimits limits;
    // Keepalive: the server pings idle connections every keepalive_time_s
    // and drops them after keepalive_timeout_s without an answer; clients may
    // ping as often as every min_client_ping_interval_s.
    double keepalive_time_s = 60;
    double keepalive_timeout_s = 20;
    double min_client_ping_interval_s = 10;
    double max_connection_age_s = 0;  // 0 = unlimited.
    double max_connection_age_grace_s = 30;
    int max_receive_message_bytes = 4 << 20;
    int max_send_message_bytes = 16 << 20;
    std::string server_id;  // "" = hostname:pid.
    // host:port of the Prometheus /metrics page (plain HTTP); "" = none.
    // Port 0 = any free port (logged; metrics_port()).
    std::string metrics_listen;
  };

  Server();
  ~Server();  // Shuts down now if still running.
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // InvalidArgument for bad options, NotFound/PermissionDenied for
  // unreadable TLS or token files, Unavailable if the address cannot be
  // bound. Call once.
  absl::Status Start(const Options& options);

  // Blocks until Shutdown has completed; returns the graph loading error, if
  // loading failed, else OK.
  absl::Status Wait();

  // Thread-safe and idempotent; returns when no call is running any more.
  void Shutdown(std::chrono::system_clock::time_point deadline);

  int port() const { return port_; }
  int metrics_port() const { return metrics_ ? metrics_->port() : 0; }
  bool serving() const { return ready_.load(); }

 private:
  void Load(GraphLoadOptions options);
  void SetServing(bool serving);
  // Waits until no stream runs or `deadline` passes.
  void DrainStreams(std::chrono::system_clock::time_point deadline);

  Options options_;
  int port_ = 0;
  GraphRegistry registry_;
  std::atomic<bool> ready_{false};
  std::atomic<bool> stopping_{false};
  // Set when the drain deadline passed with streams still running.
  std::atomic<bool> drain_expired_{false};
  std::unique_ptr<ServerStats> stats_;
  std::unique_ptr<StallTimer> stall_timer_;
  std::unique_ptr<MemoryTrimmer> trimmer_;
  std::unique_ptr<WorkerPool> pool_;
  std::unique_ptr<MetricsHttpServer> metrics_;
  std::unique_ptr<MotionGraphServiceImpl> service_;
  std::unique_ptr<grpc::Server> grpc_server_;
  std::thread loader_;
  std::mutex mu_;  // Guards the fields below and serialises Shutdown.
  bool shut_down_ = false;
  absl::Status load_status_;
};

}  // namespace motiongraph::server

#endif  // MOTIONGRAPH_SERVER_SERVER_H_
