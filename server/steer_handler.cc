// Steer: start message -> steering session on a steering worker -> frames
// paced to real time, with the client's inputs read on a thread of their own.
#include "server/steer_handler.h"

#include <chrono>
#include <exception>
#include <utility>

#include "absl/strings/str_cat.h"
#include "server/graph_lookup.h"
#include "server/proto_convert.h"
#include "server/request_decode.h"
#include "server/status_convert.h"
#include "server/steer_stream.h"
#include "server/steer_validation.h"
#include "server/stream_pump.h"
#include "server/stream_queue.h"

namespace motiongraph::server {
namespace {

using Clock = std::chrono::steady_clock;
using motiongraph::v1::SteerRequest;
using motiongraph::v1::SynthesizeResponse;

// How long a client may keep its side open after the summary.
constexpr std::chrono::milliseconds kCloseGrace{2000};
// Steering's statuses: it ends at shutdown (SIGTERM), not only when the
// drain time ran out; no search CPU to count.
constexpr StreamKind kSteerStream{.stopped = "steering",
                                  .unavailable_while_stopping = true,
                                  .poll = std::chrono::milliseconds(10)};

const char* KindName(const SteerRequest& r) {
  switch (r.kind_case()) {
    case SteerRequest::kStart:
      return "start";
    case SteerRequest::kInput:
      return "input";
    case SteerRequest::kEnd:
      return "end";
    default:
      return "empty";
  }
}

}  // namespace

SteerResources::SteerResources(int sessions) {
  if (sessions > 0) pool_ = std::make_unique<WorkerPool>(sessions, 0);
}

SteerResources::~SteerResources() {
  if (pool_ != nullptr) pool_->Stop();
}

absl::StatusOr<std::shared_ptr<const SteeringDatabase>>
SteerResources::DatabaseFor(const std::shared_ptr<const LoadedGraph>& graph) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = dbs_.find(graph.get());
  if (it != dbs_.end()) return it->second;
  absl::StatusOr<std::shared_ptr<const SteeringDatabase>> db =
      SteeringDatabase::Build(graph);
  if (!db.ok()) {
    return absl::Status(
        db.status().code(),
        absl::StrCat("graph '", graph->name, "': ", db.status().message()));
  }
  dbs_.emplace(graph.get(), *db);
  graphs_.push_back(graph);
  return *db;
}

SteerHandler::~SteerHandler() {
  if (reader_.joinable()) {
    context_->TryCancel();
    reader_.join();
  }
}

void SteerHandler::ReadLoop(SteerInbox& inbox) {
  grpc::ByteBuffer bytes;
  SteerRequest request;
  if (!stream_->Read(&bytes)) {
    inbox.ReaderDone();
    return;
  }
  if (absl::Status s = DecodeRequest(bytes, &request); !s.ok()) {
    // Refused as the first message; the handler reports why.
    first_decode_error_ =
        absl::InvalidArgumentError(absl::StrCat("message #1: ", s.message()));
    request.Clear();
  }
  if (!inbox.PutFirst(request)) {
    inbox.ReaderDone();
    return;
  }
  for (int n = 2; stream_->Read(&bytes); ++n) {
    const Clock::time_point now = Clock::now();
    if (!inbox.Admit(now)) break;
    request.Clear();
    if (absl::Status s = DecodeRequest(bytes, &request); !s.ok()) {
      inbox.Fail(absl::InvalidArgumentError(
          absl::StrCat("message #", n, ": ", s.message())));
      break;
    }
    const std::string where = absl::StrCat(KindName(request), " #", n);
    if (request.has_input()) {
      absl::StatusOr<SteerInput> input =
          ConvertSteerInput(request.input(), *graph_, labels_, where);
      if (!input.ok()) {
        inbox.Fail(input.status());
        break;
      }
      inbox.PutInput(*input, request.input().sequence(), now);
    } else if (request.has_end()) {
      // Keep reading until the client closes its side after the summary.
      inbox.PutEnd();
    } else if (request.has_start()) {
      inbox.Fail(absl::InvalidArgumentError(absl::StrCat(
          where, ": start may only be the first message of a session")));
      break;
    } else {
      inbox.Fail(absl::InvalidArgumentError(
          absl::StrCat("message #", n, " is empty: set start, input or end")));
      break;
    }
  }
  inbox.ReaderDone();
}

bool SteerHandler::FinishReader(SteerInbox& inbox,
                                std::chrono::milliseconds grace) {
  if (!reader_.joinable()) return false;
  const bool cancel = !inbox.WaitReaderDone(grace);
  if (cancel) context_->TryCancel();
  reader_.join();
  return cancel;
}

grpc::Status SteerHandler::Refuse(SteerInbox& inbox, grpc::Status status) {
  inbox.Stop();
  FinishReader(inbox, std::chrono::milliseconds(100));
  return status;
}

grpc::Status SteerHandler::Run() {
  if (resources_.pool() == nullptr) {
    return GrpcError(absl::StatusCode::kUnimplemented,
                     "Steer is turned off on this server "
                     "(--max-steer-sessions 0)");
  }
  if (env_.stopping != nullptr && env_.stopping->load()) {
    return GrpcError(absl::StatusCode::kUnavailable,
                     "the server is draining (it received SIGTERM) and "
                     "starts no new steering sessions; retry on another "
                     "replica");
  }
  const ServerLimits& limits = env_.limits;
  auto inbox = std::make_shared<SteerInbox>(limits.max_steer_input_hz);
  reader_ = std::thread([this, inbox] { ReadLoop(*inbox); });
  std::optional<SteerRequest> first =
      inbox->TakeFirst(std::chrono::milliseconds(
          static_cast<long long>(limits.steer_idle_timeout_s * 1000)));
  if (!first.has_value()) {
    const bool closed = inbox->WaitReaderDone(std::chrono::milliseconds(0));
    // Before any cancel of ours: the client closing its side at once is
    // invalid input, not a timeout (cancelling first made CallGone true, so
    // such a client saw CANCELLED and the log said it waited 30 s).
    const bool gone = CallGone(context_);
    // Unblocks a reader still waiting for the first message.
    if (!closed) context_->TryCancel();
    FinishReader(*inbox, std::chrono::milliseconds(0));
    if (closed && !gone) {
      return GrpcError(absl::StatusCode::kInvalidArgument,
                       "the stream ended before its first message: a "
                       "session starts with `start` (graph and options)");
    }
    return GrpcError(
        absl::StatusCode::kDeadlineExceeded,
        absl::StrCat("no start message within ", limits.steer_idle_timeout_s,
                     " s (--steer-idle-timeout-s)"));
  }
  if (!first_decode_error_.ok()) {
    return Refuse(*inbox, ToGrpcStatus(first_decode_error_));
  }
  if (!first->has_start()) {
    return Refuse(*inbox,
                  GrpcError(absl::StatusCode::kInvalidArgument,
                            absl::StrCat("message #1 is ", KindName(*first),
                                         ": a session starts with `start` "
                                         "(graph and options)")));
  }
  const motiongraph::v1::SteerStart& start = first->start();
  call_.set_tag(start.client_tag());
  absl::StatusOr<std::shared_ptr<const LoadedGraph>> graph =
      LookUpGraph(env_, start.graph(), call_);
  if (!graph.ok()) return Refuse(*inbox, ToGrpcStatus(graph.status()));
  absl::StatusOr<SteerPlan> plan = PlanSteer(start, **graph);
  if (!plan.ok()) return Refuse(*inbox, ToGrpcStatus(plan.status()));
  absl::StatusOr<std::shared_ptr<const SteeringDatabase>> db =
      resources_.DatabaseFor(*graph);
  if (!db.ok()) return Refuse(*inbox, ToGrpcStatus(db.status()));
  absl::StatusOr<std::unique_ptr<SteeringSession>> session =
      SteeringSession::Create(*db, plan->options);
  if (!session.ok()) {
    return Refuse(
        *inbox,
        ToGrpcStatus(absl::Status(
            session.status().code(),
            absl::StrCat("start: options.", session.status().message()))));
  }
  if (start.has_input()) {
    absl::StatusOr<SteerInput> input = ConvertSteerInput(
        start.input(), **graph, (*session)->labels(), "start.input");
    if (!input.ok()) return Refuse(*inbox, ToGrpcStatus(input.status()));
    plan->input = *input;
    plan->input_sequence = start.input().sequence();
  }

  if (!call_.AcquireStreamSlot(limits.max_streams)) {
    return Refuse(
        *inbox,
        GrpcError(absl::StatusCode::kResourceExhausted,
                  absl::StrCat("the server already runs ", limits.max_streams,
                               " streams (--max-streams); retry "
                               "later")));
  }
  auto queue = std::make_shared<StreamQueue>(
      limits.stream_buffer_messages,
      std::chrono::milliseconds(
          static_cast<long long>(limits.stream_stall_timeout_s * 1000)),
      [context = context_, message = StallMessage(env_, kSteerStream)] {
        CancelCall(context, absl::CancelledError(message));
      });
  auto run = std::make_shared<SteerRun>();
  run->graph = graph->get();
  run->plan = *plan;
  run->limits = limits;
  run->stopping = env_.stopping;
  std::shared_ptr<SteeringSession> owned = std::move(*session);
  run->session = owned.get();
  // Read before the worker may run (it frees the session when it ends).
  labels_.assign(owned->labels().begin(), owned->labels().end());
  const bool accepted = resources_.pool()->TrySubmit(
      [queue, inbox, run, owned, keep = *graph]() mutable {
        if (!queue->BeginProducing()) return;
        absl::Status status;
        try {
          status = RunSteerSession(*run, *inbox, *queue);
        } catch (const std::exception& e) {
          status = absl::InternalError(
              absl::StrCat("the steering session failed: ", e.what()));
        }
        // The session is freed before the stream can end: a client that
        // starts its next session as soon as this one ends finds the worker
        // free (freeing it after Finish kept the worker busy that long).
        run->session = nullptr;
        owned.reset();
        // Free before the stream ends: the client may start its next session
        // as soon as it sees the end.
        WorkerPool::ReleaseCurrentTask();
        queue->Finish(std::move(status));
      },
      [queue] { return queue->closed(); });
  if (!accepted) {
    return Refuse(
        *inbox, GrpcError(absl::StatusCode::kResourceExhausted,
                          absl::StrCat("all ", resources_.pool()->threads(),
                                       " steering workers are busy "
                                       "(--max-steer-sessions); retry later")));
  }
  graph_ = *graph;
  inbox->Proceed();

  SynthesizeResponse header;
  StreamHeaderToProto(call_.request_id(), **graph, header.mutable_header());
  const PumpOutcome out = PumpStream(
      env_, context_, call_, queue, kSteerStream, header,
      [this](const SynthesizeResponse& m) { return stream_->Write(m); });
  // After the summary the client closes its side; after an error the reader
  // has usually stopped by itself (it found the bad message).
  const bool closing =
      out.finished && (out.status.ok() || out.status.error_code() ==
                                              grpc::StatusCode::UNAVAILABLE);
  if (!closing) {
    FinishReader(*inbox, std::chrono::milliseconds(100));
    return out.status;
  }
  if (FinishReader(*inbox, kCloseGrace)) {
    // The call is cancelled, so the client sees CANCELLED: say so here too
    // (the log and the server's counters said OK).
    return GrpcError(
        absl::StatusCode::kCancelled,
        absl::StrCat("the client kept its side of the stream open ",
                     kCloseGrace.count() / 1000.0,
                     " s past the summary (it closes it, WritesDone, once "
                     "the summary is in)"));
  }
  return out.status;
}

}  // namespace motiongraph::server
