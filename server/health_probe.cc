// mg-health-probe: asks a gRPC health service (grpc.health.v1.Health/Check)
// whether a server is SERVING. The image's HEALTHCHECK and compose use it
// (Debian packages neither grpcurl nor grpc_health_probe); Kubernetes uses its
// native gRPC probe instead. Health needs no token, so none is sent.
//
//   mg-health-probe [ADDR] [--service NAME] [--timeout-s S]
//                   [--tls-ca PEM] [--tls-server-name NAME]
//
// ADDR defaults to 127.0.0.1:50051; NAME to "" (the whole server, which the
// motiongraph server reports NOT_SERVING while loading graphs and draining).
// Prints one line: the status, or the RPC error.
// Exit codes: 0 SERVING, 1 any other health status, 2 the RPC failed
// (unreachable, deadline), 3 usage.
#include <grpcpp/grpcpp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "health/v1/health.grpc.pb.h"

namespace {

constexpr int kServing = 0;
constexpr int kNotServing = 1;
constexpr int kRpcFailed = 2;
constexpr int kUsage = 3;

struct ProbeArgs {
  std::string address = "127.0.0.1:50051";
  std::string service;
  double timeout_s = 3;
  std::string tls_ca_file;  // Non-empty: TLS with these roots.
  std::string tls_server_name;
};

int Usage(const char* why) {
  std::fprintf(stderr,
               "mg-health-probe: %s\nusage: mg-health-probe [ADDR] "
               "[--service NAME] [--timeout-s S] [--tls-ca PEM] "
               "[--tls-server-name NAME]\n",
               why);
  return kUsage;
}

// Returns kServing when the arguments parse, else the exit code to use.
int ParseArgs(int argc, char** argv, ProbeArgs& args) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--service" && has_value) {
      args.service = argv[++i];
    } else if (arg == "--timeout-s" && has_value) {
      char* end = nullptr;
      args.timeout_s = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(args.timeout_s > 0)) {
        return Usage("--timeout-s expects a positive number of seconds");
      }
    } else if (arg == "--tls-ca" && has_value) {
      args.tls_ca_file = argv[++i];
    } else if (arg == "--tls-server-name" && has_value) {
      args.tls_server_name = argv[++i];
    } else if (arg == "-h" || arg == "--help") {
      return Usage("gRPC health check");
    } else if (!arg.empty() && arg[0] != '-') {
      args.address = arg;
    } else {
      return Usage(("unknown or incomplete option '" + arg + "'").c_str());
    }
  }
  return kServing;
}

std::shared_ptr<grpc::Channel> Connect(const ProbeArgs& args) {
  if (args.tls_ca_file.empty()) {
    return grpc::CreateChannel(args.address,
                               grpc::InsecureChannelCredentials());
  }
  std::ifstream in(args.tls_ca_file);
  std::stringstream pem;
  pem << in.rdbuf();
  grpc::SslCredentialsOptions ssl;
  ssl.pem_root_certs = pem.str();
  grpc::ChannelArguments channel_args;
  if (!args.tls_server_name.empty()) {
    channel_args.SetSslTargetNameOverride(args.tls_server_name);
  }
  return grpc::CreateCustomChannel(args.address, grpc::SslCredentials(ssl),
                                   channel_args);
}

}  // namespace

int main(int argc, char** argv) {
  ProbeArgs args;
  if (int code = ParseArgs(argc, argv, args); code != kServing) return code;

  auto stub = grpc::health::v1::Health::NewStub(Connect(args));
  grpc::ClientContext context;
  context.set_deadline(
      std::chrono::system_clock::now() +
      std::chrono::milliseconds(static_cast<long long>(args.timeout_s * 1000)));
  // Wait for the connection within the deadline rather than failing at once
  // while the server is still binding its port.
  context.set_wait_for_ready(true);
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(args.service);
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status = stub->Check(&context, request, &response);
  if (!status.ok()) {
    std::printf("%s: health check failed: code %d: %s\n", args.address.c_str(),
                static_cast<int>(status.error_code()),
                status.error_message().c_str());
    return kRpcFailed;
  }
  const std::string name =
      grpc::health::v1::HealthCheckResponse::ServingStatus_Name(
          response.status());
  std::printf("%s: %s\n", args.address.c_str(), name.c_str());
  return response.status() == grpc::health::v1::HealthCheckResponse::SERVING
             ? kServing
             : kNotServing;
}
