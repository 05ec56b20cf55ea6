// motiongraph-server: parses flags, runs a Server until SIGINT/SIGTERM, then
// drains for --drain-timeout-s and exits 0 (1 if no graph could be loaded, or
// any failed with --require-all-graphs; 2 for bad flags).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "common/graph/graph_build.h"
#include "server/graph_loader.h"
#include "server/log.h"
#include "server/memory_trimmer.h"
#include "server/server.h"
#include "server/termination_signals.h"

namespace mgs = motiongraph::server;

int main(int argc, char** argv) {
  // Before anything allocates on a second thread (server/memory_trimmer.h).
  mgs::LimitMallocArenas();
  // Before any thread exists, so every thread inherits the mask.
  if (absl::Status s = mgs::TerminationSignals::Block(); !s.ok()) {
    std::fprintf(stderr, "motiongraph-server: %s\n", s.ToString().c_str());
    return 1;
  }
  mgs::Server::Options o;
  mgs::ServerLimits& l = o.limits;
  std::vector<std::string> builds;
  double drain_timeout_s = 20;

  CLI::App app{"motiongraph-server: motion synthesis over gRPC"};
  app.add_option("--listen", o.listen, "host:port to listen on (port 0: any)")
      ->capture_default_str();
  app.add_option("--port-file", o.port_file, "Write the bound port here");
  app.add_option("--graphs", o.graphs_dir,
                 "Serve every NAME.mgraph here (alone: only these; nothing "
                 "is built)");
  app.add_option("--data", o.data_dir,
                 "Mocap root for --build (default $MOTIONGRAPH_DATA)");
  app.add_option("--build", builds,
                 "Graph to build when missing from --graphs: "
                 "NAME=SUBDIR:GLOB@FPS (repeatable; 'default' for the one "
                 "below; 'default-if-data' for it only when its mocap is "
                 "there, else skipped without a failure; 'none' for no "
                 "build, whatever other --build values say, so it can be "
                 "appended to a command that has them). Default without "
                 "--graphs: " +
                     mgs::FormatGraphBuildSpec(mgs::DefaultGraphBuildSpec()));
  app.add_option("--threshold", o.threshold,
                 "Transition threshold for --build graphs: auto (chosen from "
                 "the data, as motiongraph build does), rms:<metres> or "
                 "best:<percent>")
      ->capture_default_str();
  app.add_option("--bvh-scale", o.bvh_metres_per_unit,
                 "Metres per BVH unit for --build graphs (0: guessed from "
                 "each figure's height)")
      ->capture_default_str();
  app.add_option("--bridges", o.bridges_per_kind_pair,
                 "Bridge transitions (each way) for --build graphs between two "
                 "labels no transition under the threshold joins, used only "
                 "by paths asking for one and then the other; 0 for none")
      ->capture_default_str();
  app.add_option("--bridge-max-rms", o.bridge_max_rms_m,
                 "Largest RMS point distance of a bridge (m)")
      ->capture_default_str();
  app.add_option("--amc-fps", o.amc_frame_rate_hz,
                 "Frame rate of AMC files for --build graphs, Hz (AMC stores "
                 "none)")
      ->capture_default_str();
  app.add_flag("--skip-unreadable", o.skip_unreadable,
               "For --build graphs: leave out AMC/BVH files that cannot be "
               "read, each logged as a warning, instead of failing the graph");
  app.add_flag_callback(
      "--no-mirror", [&o] { o.mirror = false; },
      "Build graphs from the clips as recorded only (default: also every "
      "clip mirrored left-right, when the skeleton's sides pair up)");
  app.add_flag("--require-all-graphs", o.require_all_graphs,
               "Exit 1 when any graph fails to load (default: log it, "
               "list it in ListGraphs and serve the others)");
  app.add_option("--cache-dir", o.cache_dir,
                 "Built graphs are cached here (default "
                 "$XDG_CACHE_HOME/motiongraph or ~/.cache/motiongraph)");
  app.add_option("--labels", o.labels_file,
                 "Clip labels for built graphs: '<clip glob> <label>' lines "
                 "(default: subject 16's, built in; 'none': unlabelled)");
  app.add_option("--build-threads", o.build_threads,
                 "Threads for graph builds (0 = all cores)")
      ->capture_default_str();
  app.add_option("--tls-cert", o.tls_cert_file, "PEM certificate chain (TLS)");
  app.add_option("--tls-key", o.tls_key_file, "PEM private key (TLS)");
  app.add_option("--auth-token-file", o.auth_token_file,
                 "Require 'authorization: Bearer <token in this file>'");
  app.add_option("--drain-timeout-s", drain_timeout_s,
                 "On SIGTERM/SIGINT, let running calls finish this long")
      ->capture_default_str();
  app.add_option("--max-path-points", l.max_path_points,
                 "Points in a request's path")
      ->capture_default_str();
  app.add_option("--max-path-length-m", l.max_path_length_m,
                 "Length of a request's path, metres")
      ->capture_default_str();
  app.add_option("--max-motion-s", l.max_motion_s,
                 "Motion generated per request, seconds")
      ->capture_default_str();
  app.add_option("--max-frames", l.max_frames, "Frames generated per request")
      ->capture_default_str();
  app.add_option("--max-horizon-s", l.max_horizon_s,
                 "Largest search.horizon_s a request may ask for")
      ->capture_default_str();
  app.add_option("--max-streams", l.max_streams,
                 "Concurrent Synthesize/RandomWalk streams")
      ->capture_default_str();
  app.add_option("--worker-threads", l.worker_threads,
                 "Search threads (0 = 4 per core, at least 4)")
      ->capture_default_str();
  app.add_option("--queue-bound", l.queue_bound,
                 "Searches waiting for a worker before RESOURCE_EXHAUSTED")
      ->capture_default_str();
  app.add_option("--stream-stall-timeout-s", l.stream_stall_timeout_s,
                 "Cancel a stream whose client reads nothing for this long")
      ->capture_default_str();
  app.add_option("--search-cpu-guard-s", l.search_cpu_s_per_horizon,
                 "Search CPU seconds per horizon before the best walk so far "
                 "is taken")
      ->capture_default_str();
  app.add_option("--max-steer-sessions", l.max_steer_sessions,
                 "Concurrent Steer sessions (each on its own steering worker; "
                 "0 turns Steer off)")
      ->capture_default_str();
  app.add_option("--max-steer-session-s", l.max_steer_session_s,
                 "Motion per Steer session, seconds")
      ->capture_default_str();
  app.add_option("--max-steer-input-hz", l.max_steer_input_hz,
                 "Steer input messages per second a session accepts")
      ->capture_default_str();
  app.add_option("--steer-idle-timeout-s", l.steer_idle_timeout_s,
                 "End a Steer session whose client sends nothing this long")
      ->capture_default_str();
  app.add_option("--keepalive-time-s", o.keepalive_time_s,
                 "Ping idle connections this often")
      ->capture_default_str();
  app.add_option("--keepalive-timeout-s", o.keepalive_timeout_s,
                 "Drop a connection whose ping is unanswered this long")
      ->capture_default_str();
  app.add_option("--min-client-ping-interval-s", o.min_client_ping_interval_s,
                 "Clients may send keepalive pings this often")
      ->capture_default_str();
  app.add_option("--max-connection-age-s", o.max_connection_age_s,
                 "Close connections after this long (0 = never)")
      ->capture_default_str();
  app.add_option("--max-receive-message-bytes", o.max_receive_message_bytes,
                 "Largest request message")
      ->capture_default_str();
  app.add_option("--max-send-message-bytes", o.max_send_message_bytes,
                 "Largest response message")
      ->capture_default_str();
  app.add_option("--server-id", o.server_id, "Default: hostname:pid");
  app.add_option("--metrics-listen", o.metrics_listen,
                 "host:port for the Prometheus /metrics page over plain "
                 "HTTP (default: none; e.g. 127.0.0.1:9464, or "
                 "0.0.0.0:9464 in a container)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; any other parse error (an unknown flag, a
    // value out of range or of the wrong type) is invalid input: exit 2.
    return app.exit(e) == 0 ? 0 : 2;
  }

  // --graphs alone serves exactly those files: no build needs mocap.
  if (builds.empty() && !o.graphs_dir.empty()) o.builds.clear();
  // 'none' wins: appended to the image's default command (which has
  // --build=default-if-data), it must not combine with it.
  if (std::find(builds.begin(), builds.end(), "none") != builds.end())
    builds = {"none"};
  if (!builds.empty()) {
    o.builds.clear();
    for (const std::string& text : builds) {
      if (text == "none") continue;
      if (text == "default") {
        o.builds.push_back(mgs::DefaultGraphBuildSpec());
        continue;
      }
      if (text == "default-if-data") {
        mgs::GraphBuildSpec spec = mgs::DefaultGraphBuildSpec();
        spec.only_with_data = true;
        o.builds.push_back(spec);
        continue;
      }
      absl::StatusOr<mgs::GraphBuildSpec> spec = mgs::ParseGraphBuildSpec(text);
      if (!spec.ok()) {
        std::fprintf(stderr, "motiongraph-server: %s\n",
                     std::string(spec.status().message()).c_str());
        return 2;
      }
      o.builds.push_back(*spec);
    }
  }
  if (!(o.bridges_per_kind_pair >= 0 && o.bridges_per_kind_pair <= 10000) ||
      !(o.bridge_max_rms_m >= 0 && o.bridge_max_rms_m <= 10)) {
    std::fprintf(stderr,
                 "motiongraph-server: --bridges must be in [0, 10000] and "
                 "--bridge-max-rms in [0, 10] m\n");
    return 2;
  }
  if (!o.threshold.empty()) {
    motiongraph::GraphBuildOptions check;
    if (absl::Status s = motiongraph::ParseThreshold(o.threshold, check);
        !s.ok()) {
      std::fprintf(stderr, "motiongraph-server: %s\n",
                   std::string(s.message()).c_str());
      return 2;
    }
  }
  if (!(o.bvh_metres_per_unit >= 0 && o.bvh_metres_per_unit <= 1000) ||
      !(o.amc_frame_rate_hz >= 1 && o.amc_frame_rate_hz <= 1000)) {
    std::fprintf(stderr,
                 "motiongraph-server: --bvh-scale must be in [0, 1000] metres "
                 "per unit and --amc-fps in [1, 1000] Hz\n");
    return 2;
  }
  if (!(drain_timeout_s >= 0 && drain_timeout_s <= 86400)) {
    std::fprintf(stderr,
                 "motiongraph-server: --drain-timeout-s must be in [0, 86400] "
                 "seconds\n");
    return 2;
  }

  mgs::Server server;
  if (absl::Status s = server.Start(o); !s.ok()) {
    std::fprintf(stderr, "motiongraph-server: %s\n", s.ToString().c_str());
    return s.code() == absl::StatusCode::kInvalidArgument ? 2 : 1;
  }
  std::atomic<bool> finished{false};
  std::thread signals([&] {
    const int sig = mgs::TerminationSignals::WaitForSignal();
    if (finished.load()) return;
    mgs::LogLine(absl::StrCat("received ", sig == SIGINT ? "SIGINT" : "SIGTERM",
                              ", draining for up to ", drain_timeout_s, " s"));
    server.Shutdown(std::chrono::system_clock::now() +
                    std::chrono::milliseconds(
                        static_cast<long long>(drain_timeout_s * 1000)));
  });
  const absl::Status status = server.Wait();
  finished.store(true);
  mgs::TerminationSignals::Wake();
  signals.join();
  if (!status.ok()) {
    std::fprintf(stderr, "motiongraph-server: %s\n", status.ToString().c_str());
    return 1;
  }
  return 0;
}
