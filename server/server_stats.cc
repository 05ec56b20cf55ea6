// Request accounting.
#include "server/server_stats.h"

#include <unistd.h>

#include <cstdio>
#include <random>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "server/log.h"
#include "server/status_convert.h"

namespace motiongraph::server {
namespace {

bool IsValidRequestId(const grpc::string_ref& id) {
  if (id.empty() || id.size() > 64) return false;
  for (char c : id) {
    if (c <= 0x20 || c >= 0x7f) return false;
  }
  return true;
}

}  // namespace

ServerStats::ServerStats(std::string server_id)
    : server_id_(std::move(server_id)),
      start_(std::chrono::steady_clock::now()),
      id_prefix_(std::random_device{}()) {}

double ServerStats::uptime_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                       start_)
      .count();
}

std::string ServerStats::NextRequestId() {
  return absl::StrFormat("%08x-%06d", id_prefix_, next_id_.fetch_add(1));
}

void ServerStats::Count(const std::string& method, grpc::StatusCode code) {
  std::lock_guard<std::mutex> lock(mu_);
  ++counts_[{method, StatusCodeName(code)}];
}

std::vector<MethodCodeCount> ServerStats::Counts() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<MethodCodeCount> out;
  out.reserve(counts_.size());
  for (const auto& [key, n] : counts_)
    out.push_back({key.first, key.second, n});
  return out;
}

bool ServerStats::TryAcquireStream(int max) {
  int n = active_streams_.load();
  while (n < max) {
    if (active_streams_.compare_exchange_weak(n, n + 1)) return true;
  }
  return false;
}

void ServerStats::ReleaseStream() { active_streams_.fetch_sub(1); }

std::string DefaultServerId() {
  char host[256] = {0};
  if (::gethostname(host, sizeof(host) - 1) != 0) host[0] = '\0';
  return absl::StrCat(host[0] ? host : "unknown-host", ":",
                      static_cast<long>(::getpid()));
}

std::int64_t ResidentMemoryBytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (f == nullptr) return 0;
  long long pages_total = 0, pages_resident = 0;
  const int got = std::fscanf(f, "%lld %lld", &pages_total, &pages_resident);
  std::fclose(f);
  if (got != 2) return 0;
  return pages_resident * static_cast<std::int64_t>(::sysconf(_SC_PAGESIZE));
}

CallScope::CallScope(ServerStats& stats, std::string method,
                     grpc::ServerContext* context)
    : stats_(stats),
      method_(std::move(method)),
      peer_(context->peer()),
      start_(std::chrono::steady_clock::now()) {
  const auto& md = context->client_metadata();
  if (auto it = md.find("x-request-id");
      it != md.end() && IsValidRequestId(it->second)) {
    request_id_.assign(it->second.data(), it->second.size());
  } else {
    request_id_ = stats_.NextRequestId();
  }
  context->AddInitialMetadata("x-request-id", request_id_);
}

grpc::Status CallScope::Finish(grpc::Status status) {
  const double ms = std::chrono::duration<double, std::milli>(
                        std::chrono::steady_clock::now() - start_)
                        .count();
  std::string line = absl::StrFormat(
      "request id=%s peer=%s method=%s graph=%s code=%s duration_ms=%.1f "
      "frames=%d",
      request_id_, peer_, method_, graph_, StatusCodeName(status.error_code()),
      ms, frames_);
  if (!tag_.empty()) absl::StrAppend(&line, " tag=", QuoteForLog(tag_));
  if (stop_latency_s_ >= 0) {
    absl::StrAppendFormat(&line, " stop_ms=%.2f", 1000 * stop_latency_s_);
  }
  if (!status.ok()) {
    absl::StrAppend(&line, " error=", QuoteForLog(status.error_message()));
  }
  LogLine(line);
  stats_.Count(method_, status.error_code());
  return status;
}

}  // namespace motiongraph::server
