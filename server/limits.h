// Per-request and capacity limits of the server, each set by a flag of
// motiongraph-server (named in the comments) and enforced before any work is
// queued.
//
// Codes: a request that is malformed or outside a documented range — which
// includes a path with more points or more length than the server accepts
// ("too long") — is INVALID_ARGUMENT. A well-formed request asking for more
// work than the server grants (horizon, motion duration) or arriving when the
// server is at capacity (streams, workers and queue) is RESOURCE_EXHAUSTED.
#ifndef MOTIONGRAPH_SERVER_LIMITS_H_
#define MOTIONGRAPH_SERVER_LIMITS_H_

#include "absl/status/status.h"

namespace motiongraph::server {

struct ServerLimits {
  int max_path_points = 10000;       // --max-path-points (input polyline)
  double max_path_length_m = 200.0;  // --max-path-length-m
  // --max-motion-s: motion generated per request (RandomWalk seconds; the
  // Synthesize search stops there and the summary says motion_cap). 300 s
  // lets a walk at 0.67 m/s finish the longest path accepted (at 120 s,
  // paths over about 140 m were accepted and then stopped at the cap).
  double max_motion_s = 300.0;
  int max_frames = 15000;      // --max-frames: the same cap in frames
  double max_horizon_s = 4.0;  // --max-horizon-s: search depth n
  int max_streams = 64;        // --max-streams: concurrent streaming calls
  int worker_threads = 0;      // --worker-threads (0: 4 per core, >= 4)
  int queue_bound = 64;        // --queue-bound: searches waiting for a worker
  int stream_buffer_messages = 8;  // Messages buffered per stream
  // --stream-stall-timeout-s: a stream whose client takes no message for this
  // long (a write to it stays blocked, or its queue stays full) is cancelled
  // with that reason, freeing its worker and its stream slot.
  double stream_stall_timeout_s = 30.0;
  // Guard on search CPU per horizon, seconds (SearchOptions).
  double search_cpu_s_per_horizon = 2.0;
  // Steer. --max-steer-sessions: sessions at once, each on a steering worker of
  // its own (sleeping between frames; path searches cannot starve it).
  int max_steer_sessions = 32;
  // --max-steer-session-s: motion per session; the session then ends
  // (summary: END_REASON_SESSION_LIMIT).
  double max_steer_session_s = 600.0;
  // --max-steer-input-hz: input messages per second a session accepts (over
  // any second); faster is RESOURCE_EXHAUSTED.
  double max_steer_input_hz = 60.0;
  // --steer-idle-timeout-s: a session whose client sends nothing this long
  // ends (END_REASON_IDLE).
  double steer_idle_timeout_s = 30.0;
};

// InvalidArgument naming the flag when a limit is not positive.
absl::Status ValidateLimits(const ServerLimits& limits);

// Worker threads after resolving 0 to the default.
int ResolvedWorkerThreads(const ServerLimits& limits);

}  // namespace motiongraph::server

#endif  // MOTIONGRAPH_SERVER_LIMITS_H_
