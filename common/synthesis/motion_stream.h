// A walk's motion as it is made, edge by edge, for the synthesis pipeline
// (synthesis.h): the frames as played (transitions blended linearly or
// inertialized), each frame's contact mask from the source, the footskate
// cleanup behind them, and which frames are final (may be handed out).
//
// Without cleanup every frame is final when made; with it, a frame is final
// FootskateDelayFrames() frames later, or when Finish() says no more come.
// Positions are metres (world), rotations unit quaternions, frame-major.
#ifndef MOTIONGRAPH_COMMON_SYNTHESIS_MOTION_STREAM_H_
#define MOTIONGRAPH_COMMON_SYNTHESIS_MOTION_STREAM_H_

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "common/graph/motion_graph.h"
#include "common/motion/clip.h"
#include "common/synthesis/footskate.h"
#include "common/synthesis/metrics.h"
#include "common/synthesis/walk.h"

namespace motiongraph {

class MotionStream {
 public:
  // `graph` and `contacts` must outlive the stream. Cleanup runs when asked
  // and the graph has contact points; `speed_limits_rad_s` (per joint, or
  // empty) limits the legs it does not lock (FootskateCleaner).
  MotionStream(const MotionGraph& graph, const FootContacts& contacts,
               bool cleanup, const FootskateOptions& footskate,
               TransitionBlend blend,
               std::span<const float> speed_limits_rad_s = {});

  // Plays placed edges (in walk order) and cleans what became final.
  void Append(std::span<const PlacedEdge> edges);
  // No more edges: every frame becomes final.
  void Finish();

  // Frames made so far, and how many of them are final.
  int num_frames() const { return raw_.num_frames(); }
  int final_frames() const { return motion().num_frames(); }
  // The final frames (cleaned when cleanup runs; with cleanup off, every
  // frame made).
  const Clip& motion() const { return cleaner_ ? clean_ : raw_; }
  std::span<const std::uint32_t> contacts() const { return masks_; }
  // Root travel on the floor from frame 0 to final frame `frame`, metres
  // (0 for frame < 1).
  double arc_m(int frame);
  bool cleaning() const { return cleaner_.has_value(); }
  int delay_frames() const { return cleaner_ ? cleaner_->delay_frames() : 0; }
  // Cleanup statistics (empty when it does not run).
  const FootskateStats* stats() const {
    return cleaner_ ? &cleaner_->stats() : nullptr;
  }

  // The final motion and masks, moved out (the stream is spent).
  Clip ReleaseMotion();
  std::vector<std::uint32_t> ReleaseContacts() { return std::move(masks_); }

 private:
  const MotionGraph& graph_;
  const FootContacts& contacts_;
  TransitionBlend blend_;
  Clip raw_, clean_;
  std::vector<std::uint32_t> masks_;
  std::optional<FootskateCleaner> cleaner_;
  std::vector<double> arc_;
};

}  // namespace motiongraph

#endif  // MOTIONGRAPH_COMMON_SYNTHESIS_MOTION_STREAM_H_
