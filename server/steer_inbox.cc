// Client messages of a Steer call (see steer_inbox.h).
#include "server/steer_inbox.h"

#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"

namespace motiongraph::server {

SteerInbox::SteerInbox(double max_input_hz)
    : max_hz_(max_input_hz),
      tokens_(max_input_hz),
      refilled_(Clock::now()),
      received_(refilled_),
      last_message_(refilled_) {}

bool SteerInbox::PutFirst(motiongraph::v1::SteerRequest first) {
  std::unique_lock<std::mutex> lock(mu_);
  first_ = std::move(first);
  last_message_ = Clock::now();
  cv_.notify_all();
  cv_.wait(lock, [this] { return decision_ != Decision::kPending; });
  return decision_ == Decision::kProceed;
}

bool SteerInbox::Admit(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mu_);
  tokens_ = std::min(
      max_hz_,
      tokens_ +
          max_hz_ * std::chrono::duration<double>(now - refilled_).count());
  refilled_ = now;
  last_message_ = now;
  if (tokens_ >= 1.0) {
    tokens_ -= 1.0;
    return true;
  }
  if (error_.ok()) {
    error_ = absl::ResourceExhaustedError(absl::StrCat(
        "inputs arrive faster than this server accepts: at most ", max_hz_,
        " messages per second on average, in bursts of at most ", max_hz_,
        " (--max-steer-input-hz)"));
  }
  cv_.notify_all();
  return false;
}

void SteerInbox::PutInput(const SteerInput& input, std::uint64_t sequence,
                          Clock::time_point received) {
  std::lock_guard<std::mutex> lock(mu_);
  input_ = input;
  sequence_ = sequence;
  received_ = received;
  last_message_ = received;
  ++inputs_;
}

void SteerInbox::Touch(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mu_);
  last_message_ = now;
}

void SteerInbox::PutEnd() {
  std::lock_guard<std::mutex> lock(mu_);
  end_ = true;
  cv_.notify_all();
}

void SteerInbox::Fail(absl::Status status) {
  std::lock_guard<std::mutex> lock(mu_);
  if (error_.ok()) error_ = std::move(status);
  cv_.notify_all();
}

void SteerInbox::ReaderDone() {
  std::lock_guard<std::mutex> lock(mu_);
  reader_done_ = true;
  end_ = true;
  cv_.notify_all();
}

std::optional<motiongraph::v1::SteerRequest> SteerInbox::TakeFirst(
    std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait_for(lock, timeout,
               [this] { return first_.has_value() || reader_done_; });
  if (!first_.has_value()) return std::nullopt;
  first_taken_ = true;
  return std::move(first_);
}

void SteerInbox::Proceed() {
  std::lock_guard<std::mutex> lock(mu_);
  decision_ = Decision::kProceed;
  cv_.notify_all();
}

void SteerInbox::Stop() {
  std::lock_guard<std::mutex> lock(mu_);
  decision_ = Decision::kStop;
  cv_.notify_all();
}

bool SteerInbox::WaitReaderDone(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mu_);
  return cv_.wait_for(lock, timeout, [this] { return reader_done_; });
}

SteerInbox::Taken SteerInbox::Take() {
  std::lock_guard<std::mutex> lock(mu_);
  Taken t;
  t.input = std::move(input_);
  input_.reset();
  t.sequence = sequence_;
  t.received = received_;
  t.end = end_;
  t.error = error_;
  t.last_message = last_message_;
  t.inputs = inputs_;
  return t;
}

void SteerInbox::WaitUntil(Clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait_until(lock, deadline, [this] { return end_ || !error_.ok(); });
}

}  // namespace motiongraph::server
