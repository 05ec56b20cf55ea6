// Server lifecycle.
#include "server/server.h"

#include <grpc/grpc.h>
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/impl/server_builder_option.h>
#include <grpcpp/impl/server_builder_plugin.h>
#include <grpcpp/resource_quota.h>
#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server_builder.h>

#include <algorithm>
#include <cmath>
#include <thread>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "common/base/file_io.h"
#include "common/base/status_macros.h"
#include "common/io/mocap_loader.h"
#include "server/log.h"
#include "server/metrics_page.h"
#include "server/request_decode.h"
#include "server/service_impl.h"

namespace motiongraph::server {
namespace {

constexpr char kServiceName[] = "motiongraph.v1.MotionGraphService";
// After the streams drained: how long unary calls still running may take.
constexpr std::chrono::seconds kUnaryGrace{1};

int Millis(double seconds) {
  return static_cast<int>(std::lround(std::min(seconds, 2e6) * 1000));
}

// A host:port address's port is a number in [0, 65535] (gRPC would take
// 99999 modulo 65536 and listen elsewhere without a word); unix: and
// unix-abstract: sockets have none.
absl::Status CheckPort(const char* flag, const std::string& address) {
  if (absl::StartsWith(address, "unix:") ||
      absl::StartsWith(address, "unix-abstract:"))
    return absl::OkStatus();
  const std::size_t colon = address.rfind(':');
  const std::string port =
      colon == std::string::npos ? "" : address.substr(colon + 1);
  int value = -1;
  if (port.empty() || port.size() > 5 ||
      !std::all_of(port.begin(), port.end(),
                   [](char c) { return c >= '0' && c <= '9'; }) ||
      !absl::SimpleAtoi(port, &value) || value > 65535) {
    return absl::InvalidArgumentError(
        absl::StrCat(flag, " '", address,
                     "': expected host:port with a port in [0, 65535]"));
  }
  return absl::OkStatus();
}

absl::Status ValidateOptions(const Server::Options& o) {
  MG_RETURN_IF_ERROR(ValidateLimits(o.limits));
  if (o.listen.empty()) return absl::InvalidArgumentError("--listen is empty");
  MG_RETURN_IF_ERROR(CheckPort("--listen", o.listen));
  if (!o.metrics_listen.empty())
    MG_RETURN_IF_ERROR(CheckPort("--metrics-listen", o.metrics_listen));
  if (o.tls_cert_file.empty() != o.tls_key_file.empty()) {
    return absl::InvalidArgumentError(
        "--tls-cert and --tls-key must be given together");
  }
  auto check = [](const char* flag, double v, double lo) -> absl::Status {
    if (!std::isfinite(v) || v < lo) {
      return absl::InvalidArgumentError(
          absl::StrCat(flag, " ", v, " must be at least ", lo));
    }
    return absl::OkStatus();
  };
  MG_RETURN_IF_ERROR(check("--keepalive-time-s", o.keepalive_time_s, 1));
  MG_RETURN_IF_ERROR(check("--keepalive-timeout-s", o.keepalive_timeout_s, 1));
  MG_RETURN_IF_ERROR(
      check("--min-client-ping-interval-s", o.min_client_ping_interval_s, 0));
  MG_RETURN_IF_ERROR(
      check("--max-connection-age-s", o.max_connection_age_s, 0));
  MG_RETURN_IF_ERROR(
      check("max connection age grace", o.max_connection_age_grace_s, 0));
  if (o.max_receive_message_bytes < 1024 || o.max_send_message_bytes < 1024) {
    return absl::InvalidArgumentError("message size limits must be >= 1 KiB");
  }
  if (o.builds.empty() && o.graphs_dir.empty()) {
    return absl::InvalidArgumentError(
        "nothing to serve: give --graphs DIR or at least one --build spec");
  }
  return absl::OkStatus();
}

void ConfigureChannel(const Server::Options& o, grpc::ServerBuilder& b) {
  b.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS, Millis(o.keepalive_time_s));
  b.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS,
                       Millis(o.keepalive_timeout_s));
  b.AddChannelArgument(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 1);
  // Clients that send keepalive pings at most this often are not answered
  // with GOAWAY "too_many_pings".
  b.AddChannelArgument(GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS,
                       Millis(o.min_client_ping_interval_s));
  b.AddChannelArgument(GRPC_ARG_HTTP2_MAX_PINGS_WITHOUT_DATA, 0);
  if (o.max_connection_age_s > 0) {
    b.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_MS,
                         Millis(o.max_connection_age_s));
    b.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_GRACE_MS,
                         Millis(o.max_connection_age_grace_s));
  }
  // A second server on the same port must fail, not share it silently.
  b.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  b.SetMaxReceiveMessageSize(o.max_receive_message_bytes);
  b.SetMaxSendMessageSize(o.max_send_message_bytes);
  // Each running stream holds a gRPC thread; beyond this gRPC itself answers
  // RESOURCE_EXHAUSTED.
  grpc::ResourceQuota quota("motiongraph-server");
  quota.SetMaxThreads(2 * o.limits.max_streams + 32);
  b.SetResourceQuota(quota);
}

// Removes the server reflection plugin from a ServerBuilder.
class WithoutReflection final : public grpc::ServerBuilderOption {
 public:
  void UpdateArguments(grpc::ChannelArguments*) override {}
  void UpdatePlugins(std::vector<std::unique_ptr<grpc::ServerBuilderPlugin>>*
                         plugins) override {
    plugins->erase(
        std::remove_if(plugins->begin(), plugins->end(),
                       [](const std::unique_ptr<grpc::ServerBuilderPlugin>& p) {
                         return p->name() == "proto_server_reflection";
                       }),
        plugins->end());
  }
};

absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> Credentials(
    const Server::Options& o) {
  if (o.tls_cert_file.empty()) return grpc::InsecureServerCredentials();
  grpc::SslServerCredentialsOptions ssl;
  grpc::SslServerCredentialsOptions::PemKeyCertPair pair;
  MG_ASSIGN_OR_RETURN(pair.private_key, ReadFile(o.tls_key_file, 1 << 20));
  MG_ASSIGN_OR_RETURN(pair.cert_chain, ReadFile(o.tls_cert_file, 1 << 20));
  ssl.pem_key_cert_pairs.push_back(std::move(pair));
  return grpc::SslServerCredentials(ssl);
}

}  // namespace

Server::Server() = default;

Server::~Server() {
  if (grpc_server_ != nullptr) {
    Shutdown(std::chrono::system_clock::now());
    (void)Wait();
  }
}

absl::Status Server::Start(const Options& options) {
  if (grpc_server_ != nullptr) {
    return absl::FailedPreconditionError("Server::Start called twice");
  }
  MG_RETURN_IF_ERROR(ValidateOptions(options));
  options_ = options;
  ServiceEnv env;
  if (!options_.auth_token_file.empty()) {
    MG_ASSIGN_OR_RETURN(BearerTokenAuth auth,
                        BearerTokenAuth::FromFile(options_.auth_token_file));
    env.auth = std::move(auth);
  }
  MG_ASSIGN_OR_RETURN(std::shared_ptr<grpc::ServerCredentials> creds,
                      Credentials(options_));
  InstallProtobufLogHandler();
  LimitMallocArenas();
  stats_ = std::make_unique<ServerStats>(
      options_.server_id.empty() ? DefaultServerId() : options_.server_id);
  stall_timer_ = std::make_unique<StallTimer>();
  trimmer_ = std::make_unique<MemoryTrimmer>();
  stats_->set_on_request_finished([t = trimmer_.get()] { t->Note(); });
  pool_ = std::make_unique<WorkerPool>(ResolvedWorkerThreads(options_.limits),
                                       options_.limits.queue_bound);
  env.registry = &registry_;
  env.ready = &ready_;
  env.stopping = &stopping_;
  env.drain_expired = &drain_expired_;
  env.limits = options_.limits;
  env.pool = pool_.get();
  env.stats = stats_.get();
  env.stall_timer = stall_timer_.get();
  const bool token_required = env.auth.has_value();
  service_ = std::make_unique<MotionGraphServiceImpl>(std::move(env));

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  // The reflection plugin registers itself for every builder (the library
  // does so when it is loaded); with a token required it is taken out again.
  if (token_required) builder.SetOption(std::make_unique<WithoutReflection>());
  builder.AddListeningPort(options_.listen, creds, &port_);
  builder.RegisterService(service_.get());
  ConfigureChannel(options_, builder);
  grpc_server_ = builder.BuildAndStart();
  if (grpc_server_ == nullptr || port_ == 0) {
    grpc_server_.reset();
    pool_->Stop();
    return absl::UnavailableError(absl::StrCat(
        "cannot listen on ", options_.listen,
        " (address in use, not local, or malformed; use host:port)"));
  }
  SetServing(false);
  if (!options_.metrics_listen.empty()) {
    metrics_ = std::make_unique<MetricsHttpServer>();
    MetricsSources sources{stats_.get(), pool_.get(),
                           &registry_,   &ready_,
                           &stopping_,   options_.limits.max_streams};
    if (absl::Status s =
            metrics_->Start(options_.metrics_listen,
                            [sources] { return RenderMetrics(sources); });
        !s.ok()) {
      metrics_.reset();
      Shutdown(std::chrono::system_clock::now());
      (void)Wait();
      return s;
    }
    LogLine(absl::StrFormat("metrics on http://%s/metrics (port %d)",
                            options_.metrics_listen, metrics_->port()));
  }
  if (!options_.port_file.empty()) {
    if (absl::Status s =
            WriteFileAtomically(options_.port_file, absl::StrCat(port_, "\n"));
        !s.ok()) {
      Shutdown(std::chrono::system_clock::now());
      (void)Wait();
      return s;
    }
  }
  LogLine(absl::StrFormat(
      "listening on %s port %d (%s, %s); health NOT_SERVING until graphs "
      "are ready; %d search workers, queue %d, at most %d streams, %d "
      "steering sessions",
      options_.listen, port_,
      options_.tls_cert_file.empty() ? "plaintext" : "TLS",
      token_required ? "bearer token required, no reflection" : "no token",
      pool_->threads(), pool_->queue_bound(), options_.limits.max_streams,
      options_.limits.max_steer_sessions));

  GraphLoadOptions load;
  load.graphs_dir = options_.graphs_dir;
  load.data_dir =
      options_.data_dir.empty() ? MocapDataDirectory() : options_.data_dir;
  load.builds = options_.builds;
  load.cache_dir =
      options_.cache_dir.empty() ? DefaultCacheDirectory() : options_.cache_dir;
  load.build_threads = options_.build_threads;
  load.labels_file = options_.labels_file;
  load.require_all_graphs = options_.require_all_graphs;
  load.threshold = options_.threshold;
  load.bvh_metres_per_unit = options_.bvh_metres_per_unit;
  load.amc_frame_rate_hz = options_.amc_frame_rate_hz;
  load.bridges_per_kind_pair = options_.bridges_per_kind_pair;
  load.bridge_max_rms_m = options_.bridge_max_rms_m;
  load.skip_unreadable = options_.skip_unreadable;
  load.mirror = options_.mirror;
  load.log = [](const std::string& line) { LogLine(line); };
  load.stop = &stopping_;
  loader_ = std::thread([this, load = std::move(load)] { Load(load); });
  return absl::OkStatus();
}

void Server::Load(GraphLoadOptions options) {
  const auto t0 = std::chrono::steady_clock::now();
  absl::Status s = LoadGraphs(options, registry_);
  if (!s.ok()) {
    if (!stopping_.load()) {
      LogLine(absl::StrCat("cannot load graphs: ", s.ToString(),
                           "; shutting down"));
      {
        std::lock_guard<std::mutex> lock(mu_);
        load_status_ = s;
      }
      Shutdown(std::chrono::system_clock::now());
    }
    return;
  }
  std::vector<std::string> names, failed;
  for (const auto& g : registry_.List()) names.push_back(g->name);
  for (const FailedGraph& f : registry_.Failures()) failed.push_back(f.name);
  ready_.store(true);
  SetServing(true);
  LogLine(absl::StrFormat(
      "SERVING %d graph(s): %s (ready %.2f s after start)%s",
      static_cast<int>(names.size()), absl::StrJoin(names, ", "),
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count(),
      failed.empty()
          ? ""
          : absl::StrCat("; FAILED to load: ", absl::StrJoin(failed, ", "),
                         " (see above; ListGraphs lists them)")));
}

void Server::SetServing(bool serving) {
  grpc::HealthCheckServiceInterface* health =
      grpc_server_->GetHealthCheckService();
  if (health == nullptr) return;
  health->SetServingStatus(kServiceName, serving);
  health->SetServingStatus("", serving);
  // Per graph, "motiongraph.v1.MotionGraphService/NAME": SERVING with the
  // server, NOT_SERVING for a graph that failed to load.
  const std::string prefix = absl::StrCat(kServiceName, "/");
  for (const auto& g : registry_.List()) {
    health->SetServingStatus(prefix + g->name, serving);
  }
  for (const FailedGraph& f : registry_.Failures()) {
    health->SetServingStatus(prefix + f.name, false);
  }
}

void Server::DrainStreams(std::chrono::system_clock::time_point deadline) {
  // Polled: streams end at their own pace, and 10 ms is nothing next to a
  // drain of seconds.
  while (stats_->active_streams() > 0 &&
         std::chrono::system_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void Server::Shutdown(std::chrono::system_clock::time_point deadline) {
  std::lock_guard<std::mutex> lock(mu_);
  if (shut_down_ || grpc_server_ == nullptr) return;
  shut_down_ = true;
  stopping_.store(true);
  const double grace_s =
      std::chrono::duration<double>(deadline - std::chrono::system_clock::now())
          .count();
  LogLine(absl::StrFormat(
      "draining: health NOT_SERVING, %d active stream(s), up to %.1f s for "
      "running calls",
      stats_->active_streams(), std::max(0.0, grace_s)));
  // NOT_SERVING first and for good (later status changes are ignored), while
  // the listener stays open: probes are answered NOT_SERVING, new streams
  // UNAVAILABLE (stream_pump.cc), running ones may finish.
  if (auto* health = grpc_server_->GetHealthCheckService()) health->Shutdown();
  DrainStreams(deadline);
  const int left = stats_->active_streams();
  if (left > 0) drain_expired_.store(true);
  LogLine(left > 0 ? absl::StrFormat("drain time ran out: cancelling %d "
                                     "stream(s)",
                                     left)
                   : std::string("no stream left; closing connections"));
  // Unary calls take milliseconds: a second is plenty for those still
  // running. (gRPC would otherwise hold idle connections open for seconds.)
  grpc_server_->Shutdown(
      std::min(deadline, std::chrono::system_clock::now() + kUnaryGrace));
  pool_->Stop();
  if (metrics_ != nullptr) metrics_->Stop();
  LogLine("stopped");
}

absl::Status Server::Wait() {
  if (grpc_server_ == nullptr) {
    return absl::FailedPreconditionError("the server was not started");
  }
  grpc_server_->Wait();
  if (loader_.joinable()) loader_.join();
  std::lock_guard<std::mutex> lock(mu_);
  return load_status_;
}

}  // namespace motiongraph::server
