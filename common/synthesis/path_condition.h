// A walkable version of a drawn path: turns no tighter than a walker can make.
//
// Kovar's error matches the walk to the path by arc length, so a turn tighter
// than the walker can make is paid for long after it: a walker that rounds a
// corner of deflection φ on a radius ρ is left ρ(2 tan(φ/2) − φ) behind its
// arc-length match for the rest of the path (0.43ρ at 90°, 4.85ρ at 150°), and
// one that skips a handwriting loop is ahead by the loop's length. The search
// therefore follows the drawn path with its too-tight stretches (corners,
// small loops, hand-drawn jitter) smoothed until they turn on at least the
// walkable radius, and reports that path as the one it followed
// (SearchResult::followed_path); everywhere else the two are the same.
//
// Method: the path is resampled at a coarse spacing h (a tenth of the radius,
// 1–5 cm); points where the heading turns faster than 1/radius over a window
// of 0.2 m, and those within one radius of them, take a Laplacian smoothing
// step (the discrete curve-shortening flow: corners round off, small loops
// shrink and vanish); the path is resampled at h after each step. The steps
// stop when no point is too tight, after 4 (radius / h)² steps, by which
// the smoothing has reached about one radius (a hairpin narrower than two
// radii cannot be made walkable without moving it, and is left at that), or
// before a step that would leave a drawn point more than 1.5 radii from the
// path (a 150-degree corner rounded on the whole radius leaves its vertex
// 2.86 radii away, and a spike drawn out and back would shrink from its tip
// to nothing); what is left too tight then stays so (report.walkable false).
// Before the smoothing, a spike drawn out and back (the heading reversing by
// more than 164.5° within a radius, on straight legs) is given a keyhole: a
// veer to one side, a loop of the radius through the tip and back onto the
// return leg, as a walker turns round; a walk that reversed on the bare spike
// strayed 1.26 m from it. The end points never move.
#ifndef MOTIONGRAPH_COMMON_SYNTHESIS_PATH_CONDITION_H_
#define MOTIONGRAPH_COMMON_SYNTHESIS_PATH_CONDITION_H_

#include "common/synthesis/path.h"

namespace motiongraph {

// The walkable version leaves no drawn point farther than this many radii
// from it (the smoothing stops first; see above).
inline constexpr double kWalkableMaxMissRadii = 1.5;

struct WalkablePathReport {
  // Smoothing steps taken (0: the path was already walkable and is returned
  // as it is).
  int steps = 0;
  // Out-and-back spikes turned into keyholes (a loop of the radius at the
  // tip) before the smoothing.
  int keyholes = 0;
  // Whether every turn now meets the radius.
  bool walkable = true;
  // Largest distance of a conditioned point from the drawn path (metres).
  double max_shift_m = 0;
};

// The walkable version of `drawn` at the same spacing. `min_radius_m` <= 0
// returns `drawn` unchanged. Never fails: if the smoothed polyline were
// rejected by Path::FromPolyline (it cannot be, the end points stay), the
// drawn path is returned.
Path WalkablePath(const Path& drawn, double min_radius_m,
                  WalkablePathReport* report = nullptr);

}  // namespace motiongraph

#endif  // MOTIONGRAPH_COMMON_SYNTHESIS_PATH_CONDITION_H_
