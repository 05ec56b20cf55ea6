// How a synthesis ended, in one vocabulary for the metrics JSON, the server's
// stream summary (motiongraph.v1.Outcome), `motiongraph synth`'s exit code and
// every client.
//
// A path synthesis *followed* the path when it reached the path's end, the
// character never strayed further than the follow tolerance from the drawn
// line (SynthesisOptions::follow_tolerance_m, or a third of a smaller
// drawing's size, not below what its walkable version may leave out unless
// that is over half its size: FollowToleranceFor; cross-track) and the drawn
// line traced
// in order came within that tolerance of the walk (none left out or skipped:
// SynthesisMetrics::max_path_miss_m); every other outcome says why it did not.
// Checked in this order, the first that applies wins:
//   kCancelled     the caller stopped it (client cancel, deadline, shutdown);
//   kMotionCap     it stopped at the motion cap before reaching the end;
//   kOvershoot     it walked past the path's length circling the end without
//                  getting within the halt radius of it (it turns too wide);
//   kCannotFollow  the character strayed beyond the tolerance (even if it
//                  reached the end later), left part of the path farther
//                  than the tolerance (a spike or a loop it did not walk),
//                  the search ended the walk for
//                  staying off the path (SearchResult::diverged), or it ended
//                  away from the end: the graph cannot make this path;
//   kGuard         it followed and reached the end, but a per-horizon search
//                  guard (CPU or expansions) cut a search short, so the walk
//                  may not be the best the graph has;
//   kReachedEnd    it followed the path and reached its end.
// A random walk, which follows no path, ends kCompleted (or kCancelled).
#ifndef MOTIONGRAPH_COMMON_SYNTHESIS_OUTCOME_H_
#define MOTIONGRAPH_COMMON_SYNTHESIS_OUTCOME_H_

#include <cstdint>

#include "absl/strings/string_view.h"

namespace motiongraph {

// Values match motiongraph.v1.Outcome (0 there is "unspecified").
enum class Outcome : std::uint8_t {
  kReachedEnd = 1,
  kGuard = 2,
  kMotionCap = 3,
  kOvershoot = 4,
  kCannotFollow = 5,
  kCancelled = 6,
  kCompleted = 7,
};

// True for the outcomes where the path was followed to its end (kReachedEnd,
// kGuard) and for a complete random walk.
constexpr bool Followed(Outcome o) {
  return o == Outcome::kReachedEnd || o == Outcome::kGuard ||
         o == Outcome::kCompleted;
}

// snake_case name used in JSON and logs: "reached_end", "cannot_follow", ...
absl::string_view OutcomeName(Outcome o);

// One sentence for people: "reached the end of the path", ...
absl::string_view OutcomeDescription(Outcome o);

// Exit code of `motiongraph synth` / `random` for an outcome: 0 when
// Followed(), else 3 cannot follow, 4 motion cap, 5 overshoot, 6 cancelled.
// (1 is an error before or during synthesis, 2 a bad command line.)
int OutcomeExitCode(Outcome o);

}  // namespace motiongraph

#endif  // MOTIONGRAPH_COMMON_SYNTHESIS_OUTCOME_H_
