// The one place where engine errors (absl::Status) become wire errors
// (grpc::Status), plus the canonical names of gRPC codes for logs and
// counters.
#ifndef MOTIONGRAPH_SERVER_STATUS_CONVERT_H_
#define MOTIONGRAPH_SERVER_STATUS_CONVERT_H_

#include <grpcpp/support/status.h>

#include <string>

#include "absl/status/status.h"

namespace motiongraph::server {

// Same code (absl and gRPC share the canonical code numbering) and message.
// An OK status maps to grpc::Status::OK.
grpc::Status ToGrpcStatus(const absl::Status& status);

// "OK", "INVALID_ARGUMENT", ... as in the gRPC documentation.
std::string StatusCodeName(grpc::StatusCode code);

}  // namespace motiongraph::server

#endif  // MOTIONGRAPH_SERVER_STATUS_CONVERT_H_
