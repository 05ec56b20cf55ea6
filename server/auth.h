// Bearer-token authentication for the MotionGraphService methods. Clients
// send metadata "authorization: Bearer <token>". The health and reflection
// services are not checked (load balancer and Kubernetes probes send no
// token). Checked in the service itself, so it works with and without TLS
// (gRPC's AuthMetadataProcessor only runs on secure channels).
#ifndef MOTIONGRAPH_SERVER_AUTH_H_
#define MOTIONGRAPH_SERVER_AUTH_H_

#include <grpcpp/server_context.h>

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace motiongraph::server {

class BearerTokenAuth {
 public:
  // The token is the file's content without surrounding whitespace: at least
  // 16 characters of printable non-space ASCII. NotFound/PermissionDenied for
  // unreadable files, InvalidArgument for bad content.
  static absl::StatusOr<BearerTokenAuth> FromFile(const std::string& path);
  static absl::StatusOr<BearerTokenAuth> FromToken(std::string token);

  // OK if the call carries the token; Unauthenticated otherwise (the message
  // says whether it was missing or wrong, never the token). The comparison
  // takes the same time wherever the tokens differ.
  absl::Status Check(const grpc::ServerContext& context) const;

 private:
  explicit BearerTokenAuth(std::string token) : token_(std::move(token)) {}
  std::string token_;
};

}  // namespace motiongraph::server

#endif  // MOTIONGRAPH_SERVER_AUTH_H_
