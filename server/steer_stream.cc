// A steering session paced to real time (see steer_stream.h).
#include "server/steer_stream.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "common/base/order_statistics.h"
#include "common/base/status_macros.h"
#include "common/motion/rotation.h"
#include "common/synthesis/steering_metrics.h"
#include "server/frame_encoder.h"
#include "server/stream_pump.h"

namespace motiongraph::server {
namespace {

using Clock = std::chrono::steady_clock;
using motiongraph::v1::SteerSummary;
using motiongraph::v1::SynthesizeResponse;

double Seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

// Frames that became late, for the summary.
struct Lateness {
  int frames = 0;
  double max_s = 0;
};

void FillSummary(const SteeringSession& s, SteerSummary::EndReason reason,
                 const Lateness& late, int inputs,
                 motiongraph::v1::StreamSummary* out) {
  const SteeringStats& st = s.stats();
  const double motion_s = s.num_frames() / s.frame_rate_hz();
  motiongraph::v1::Metrics* m = out->mutable_metrics();
  m->set_duration_s(motion_s);
  m->set_search_cpu_s(st.generate_cpu_s);
  m->set_search_cpu_s_per_motion_s(motion_s > 0 ? st.generate_cpu_s / motion_s
                                                : 0);
  m->set_transitions_used(st.jumps);
  out->set_frames(s.num_frames());
  const bool capped = reason == SteerSummary::END_REASON_SESSION_LIMIT;
  out->set_motion_cap(capped);
  out->set_outcome(capped ? motiongraph::v1::OUTCOME_MOTION_CAP
                          : motiongraph::v1::OUTCOME_COMPLETED);
  SteerSummary* steer = out->mutable_steer();
  steer->set_end_reason(reason);
  steer->set_planner(SteerPlannerName(s.options().planner));
  steer->set_inputs(inputs);
  steer->set_searches(st.searches);
  steer->set_jumps(st.jumps);
  steer->set_cpu_s(st.generate_cpu_s);
  steer->set_cpu_s_per_motion_s(motion_s > 0 ? st.generate_cpu_s / motion_s
                                             : 0);
  steer->set_max_search_cpu_s(st.max_search_cpu_s);
  steer->set_late_frames(late.frames);
  steer->set_max_late_s(late.max_s);
  std::vector<double> latencies;
  int unanswered = 0;
  for (const TurnResponse& r :
       TurnResponses(s, 10 * kDegToRad, 45 * kDegToRad)) {
    if (r.latency_s >= 0) {
      latencies.push_back(r.latency_s);
    } else {
      ++unanswered;
    }
  }
  steer->set_turns(static_cast<int>(latencies.size()));
  steer->set_turns_unanswered(unanswered);
  steer->set_turn_response_p50_s(Percentile(latencies, 50));
  steer->set_turn_response_p95_s(Percentile(latencies, 95));
}

// Encodes and pushes `pending` (frames [first, first + pending frames) of the
// session) with their contact masks (`contacts`, one per pending frame);
// false once the stream is closed.
bool PushFrames(FrameEncoder& encoder, const Clip& pending,
                std::span<const std::uint32_t> contacts, int first,
                const motiongraph::v1::SteerStatus& status,
                StreamQueue& queue) {
  for (int b = 0; b < pending.num_frames(); b += kMaxFramesPerMessage) {
    const int e = std::min(pending.num_frames(), b + kMaxFramesPerMessage);
    SynthesizeResponse message;
    motiongraph::v1::FrameChunk* chunk = message.mutable_chunk();
    encoder.Encode(pending, b, e, chunk, contacts);
    chunk->set_first_frame(first + b);
    *chunk->mutable_steer() = status;
    if (!queue.Push(std::move(message))) return false;
  }
  return true;
}

}  // namespace

absl::Status RunSteerSession(const SteerRun& run, SteerInbox& inbox,
                             StreamQueue& queue) {
  SteeringSession& session = *run.session;
  const double fps = session.frame_rate_hz();
  const double lead_s = run.plan.lead_s;
  const int max_frames = std::max(
      1, static_cast<int>(std::ceil(run.limits.max_steer_session_s * fps)));
  FrameEncoder encoder(run.graph->graph.skeleton(), run.plan.global_positions);
  Clip pending;
  // Contacts of the pending frames: those of the pool frames they come from.
  std::vector<std::uint32_t> contacts;
  MG_RETURN_IF_ERROR(session.SetInput(0.0, run.plan.input));
  motiongraph::v1::SteerStatus status;
  status.set_input_sequence(run.plan.input_sequence);
  const Clock::time_point t0 = Clock::now();
  Lateness late;
  int inputs = 1;
  SteerSummary::EndReason reason = SteerSummary::END_REASON_UNSPECIFIED;
  while (reason == SteerSummary::END_REASON_UNSPECIFIED) {
    if (queue.closed()) {
      return absl::CancelledError("the stream was closed; steering stopped");
    }
    const Clock::time_point now = Clock::now();
    const double clock_s = Seconds(now - t0);
    SteerInbox::Taken in = inbox.Take();
    if (!in.error.ok()) return in.error;
    inputs = 1 + in.inputs;
    if (in.input) {
      const double at = std::max(0.0, Seconds(in.received - t0));
      MG_RETURN_IF_ERROR(session.SetInput(at, *in.input));
      status.set_input_sequence(in.sequence);
      status.set_input_received_motion_s(at);
    }
    if (in.end) {
      reason = SteerSummary::END_REASON_CLIENT;
    } else if (run.stopping != nullptr && run.stopping->load()) {
      reason = SteerSummary::END_REASON_DRAINING;
    } else if (Seconds(now - in.last_message) >=
               run.limits.steer_idle_timeout_s) {
      reason = SteerSummary::END_REASON_IDLE;
    } else if (session.num_frames() >= max_frames) {
      reason = SteerSummary::END_REASON_SESSION_LIMIT;
    }
    if (reason != SteerSummary::END_REASON_UNSPECIFIED) break;
    const int target =
        std::min(max_frames,
                 static_cast<int>(std::ceil((clock_s + lead_s) * fps - 1e-9)));
    if (target > session.num_frames()) {
      const int first = session.num_frames();
      pending.root_positions.clear();
      pending.local_rotations.clear();
      session.GenerateUntil(target, pending);
      // A frame generated after its display time on the session's clock
      // reaches the client late, whatever the network.
      for (int f = first; f < target; ++f) {
        const double behind = clock_s - f / fps;
        if (behind > 1e-3) {
          ++late.frames;
          late.max_s = std::max(late.max_s, behind);
        }
      }
      status.set_lead_s(target / fps - clock_s);
      contacts.clear();
      for (int f = first; f < session.num_frames(); ++f) {
        contacts.push_back(
            run.graph->contacts.mask(session.history()[f].pool_frame));
      }
      if (!PushFrames(encoder, pending, contacts, first, status, queue)) {
        return absl::CancelledError("the stream was closed; steering stopped");
      }
    }
    // The next frame is due when the clock is lead_s short of it.
    const double due_s = session.num_frames() / fps - lead_s;
    inbox.WaitUntil(t0 + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(due_s + 5e-4)));
  }
  SynthesizeResponse message;
  FillSummary(session, reason, late, inputs, message.mutable_summary());
  if (!queue.Push(std::move(message))) {
    return absl::CancelledError("the stream was closed before the summary");
  }
  if (reason == SteerSummary::END_REASON_DRAINING) {
    return absl::UnavailableError(
        "the server is shutting down; the steering session was ended");
  }
  return absl::OkStatus();
}

}  // namespace motiongraph::server
