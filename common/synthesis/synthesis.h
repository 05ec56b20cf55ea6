// One synthesis pipeline — search (or random walk) → motion → metrics and
// outcome — shared by the server, `motiongraph synth`/`random`/`sweep` and the
// benchmarks, so that every caller streams, exports and reports exactly the
// same thing.
//
// A PreparedGraph is a graph with what every synthesis from it precomputes
// once (O(pool frames)): the edges' root tracks for the search, the foot
// contacts (stored in the graph) for the cleanup and the metrics, the source
// clips' joint-speed percentiles, and the top clip speed for feasibility
// checks. SynthesizePath follows a path: it runs the incremental branch and
// bound (path_search.h), turns each committed chunk of the walk into motion
// frames (transitions blended as MotionOptions says), cleans the feet
// (footskate.h), hands the frames that are final to the caller, and returns
// the whole walk, its motion (a Clip in world coordinates: root positions in
// metres, local rotations as unit quaternions, frame-major) and complete
// metrics with the outcome. SynthesizeRandomWalk does the same for a seeded
// random walk.
//
// Delay: with cleanup, a frame is final FootskateDelayFrames() frames after it
// is made (4 frames, 0.13 s, at 30 Hz; 17 frames, 0.14 s, at 120 Hz with the
// default options), so each chunk's last frames wait for the next chunk (or
// the end); without cleanup every frame is final at once.
#ifndef MOTIONGRAPH_COMMON_SYNTHESIS_SYNTHESIS_H_
#define MOTIONGRAPH_COMMON_SYNTHESIS_SYNTHESIS_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "absl/status/statusor.h"
#include "common/graph/motion_graph.h"
#include "common/motion/clip.h"
#include "common/synthesis/footskate.h"
#include "common/synthesis/joint_speeds.h"
#include "common/synthesis/metrics.h"
#include "common/synthesis/outcome.h"
#include "common/synthesis/path.h"
#include "common/synthesis/path_search.h"
#include "common/synthesis/search_parameters.h"
#include "common/synthesis/walk.h"

namespace motiongraph {

// A graph ready for synthesis. Immutable once prepared (share it between
// threads as const); the server's LoadedGraph is one with a name.
struct PreparedGraph {
  MotionGraph graph;
  EdgeTracks tracks;
  FootContacts contacts;
  // Per-joint rotation-speed and velocity-jump percentiles of the source
  // clips.
  SourceMotionStats source_stats;
  // Highest mean floor speed of any clip of at least half a second (root arc
  // length / duration), m/s: no walk can cover a path faster.
  double top_clip_speed_m_s = 0;
};

// Precomputes tracks, contacts and the top speed (O(pool frames)).
// `trajectory_s` > 0 makes the search follow the root averaged over that many
// seconds instead of the raw root (EdgeTracks::Build).
PreparedGraph PrepareGraph(MotionGraph graph, double trajectory_s = 0.0);

// How a walk's frames are made (both syntheses).
struct MotionOptions {
  // Footskate cleanup: planted feet keep one position per contact.
  bool cleanup = true;
  FootskateOptions footskate;
  // How transition edges are played (walk.h).
  TransitionBlend transition_blend = TransitionBlend::kLinear;
  // A synthesis stopped early (cancelled, or its chunk callback returned
  // false) still cleans the frames it held back and measures the motion so
  // far. Off, it returns at once with only the search's result and
  // Outcome::kCancelled: for a caller that discards both (the server frees
  // the cancelled stream's worker sooner).
  bool finish_when_stopped = true;
};

// Options of a synthesis beyond the search's own.
struct SynthesisOptions {
  // A path synthesis whose character strays further than this from the drawn
  // line (cross-track, metres), or passes no nearer than this to some point
  // of it (SynthesisMetrics::max_path_miss_m), did not follow it:
  // Outcome::kCannotFollow.
  double follow_tolerance_m = search_parameters::kFollowTolerance.default_value;
  MotionOptions motion;
};

// Frames [first_frame, first_frame + num_frames) of `motion` are final and
// may be sent or shown. `motion` holds every frame produced so far.
struct MotionChunk {
  const Clip& motion;
  // Contact mask of every frame of `motion` (bit i: PreparedGraph::contacts
  // point i is planted in the source the frame was played from).
  std::span<const std::uint32_t> contacts;
  int first_frame = 0;
  int num_frames = 0;
  // Path: root arc length covered over the path's length; random walk: frames
  // produced over frames asked for. In [0, 1].
  double progress = 0;
  // Root travel on the floor from frame 0 to the chunk's last frame, metres.
  double arc_m = 0;
  // The last chunk.
  bool final = false;
};

// Receives each chunk as soon as it is final; returning false stops the
// synthesis (Outcome::kCancelled).
using MotionChunkCallback = std::function<bool(const MotionChunk&)>;

struct SynthesisResult {
  Walk walk;
  // WalkToClip(graph, walk, ..., blend), feet cleaned when asked: what the
  // callback saw, frame for frame.
  Clip motion;
  // Contact mask per frame of `motion` (as MotionChunk::contacts).
  std::vector<std::uint32_t> contacts;
  // Complete: path errors, cross-track, foot sliding, search cost and the
  // outcome (random walks: no path numbers, no search cost).
  SynthesisMetrics metrics;
  // Path synthesis: the search's flags and counts (its walk moved into walk
  // above). Random walk: default.
  SearchResult search;
};

// Follows `path` on `graph` with `search` (SearchPath's options and status
// codes: InvalidArgument for options out of range, FailedPrecondition for an
// empty graph or labels without a cycle). A cancelled search (search.cancel or
// the callback) still returns OK with Outcome::kCancelled and the motion made
// so far.
absl::StatusOr<SynthesisResult> SynthesizePath(
    const PreparedGraph& graph, const Path& path, const SearchOptions& search,
    const SynthesisOptions& options = {},
    const MotionChunkCallback& on_chunk = {});

struct RandomWalkOptions {
  // Motion to produce, seconds (exactly round-up(seconds · fps) frames, at
  // most max_frames when that is > 0).
  double seconds = 10.0;
  std::uint64_t seed = 1;
  int max_frames = 0;
  // Chunks of about this much motion (whole edges), seconds.
  double chunk_s = 1.0;
  // Checked between chunks; true stops the walk (Outcome::kCancelled).
  const std::atomic<bool>* cancel = nullptr;
  MotionOptions motion;
};

// A seeded, reproducible random walk (RandomWalk in walk.h) cut to exactly the
// frames asked for, delivered in chunks. InvalidArgument for seconds outside
// (0, 3600].
absl::StatusOr<SynthesisResult> SynthesizeRandomWalk(
    const PreparedGraph& graph, const RandomWalkOptions& options,
    const MotionChunkCallback& on_chunk = {});

// The follow tolerance a drawn path is held to: `tolerance_m`, or a third of
// the drawing's size (its bounding box's diagonal) when that is smaller, but
// not below what its walkable version (turning radius `walkable_radius_m`)
// may leave out unless that is over half its size
// (search_parameters::kFollowToleranceShareOfSize, ...FloorShareOfSize).
double FollowToleranceFor(const Path& drawn, double tolerance_m,
                          double walkable_radius_m);

// The outcome of a path synthesis from the search's flags and the metrics
// (see outcome.h for the order of the checks), with the follow tolerance
// FollowToleranceFor gave.
Outcome PathOutcome(const SearchResult& search, const SynthesisMetrics& metrics,
                    double follow_tolerance_m);

// Every `step`-th point of the path (step = spacing_m / path spacing, at least
// 1) and its last point: the path as followed, light enough for headers and
// JSON.
std::vector<glm::dvec2> ThinnedPathPoints(const Path& path, double spacing_m);

}  // namespace motiongraph

#endif  // MOTIONGRAPH_COMMON_SYNTHESIS_SYNTHESIS_H_
