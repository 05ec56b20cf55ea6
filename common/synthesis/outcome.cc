// Outcome names and exit codes (see outcome.h).
#include "common/synthesis/outcome.h"

namespace motiongraph {

absl::string_view OutcomeName(Outcome o) {
  switch (o) {
    case Outcome::kReachedEnd:
      return "reached_end";
    case Outcome::kGuard:
      return "guard";
    case Outcome::kMotionCap:
      return "motion_cap";
    case Outcome::kOvershoot:
      return "overshoot";
    case Outcome::kCannotFollow:
      return "cannot_follow";
    case Outcome::kCancelled:
      return "cancelled";
    case Outcome::kCompleted:
      return "completed";
  }
  return "unknown";
}

absl::string_view OutcomeDescription(Outcome o) {
  switch (o) {
    case Outcome::kReachedEnd:
      return "followed the path and reached the end";
    case Outcome::kGuard:
      return "followed the path and reached the end, but a search guard cut "
             "a search short (the walk may not be the best)";
    case Outcome::kMotionCap:
      return "DID NOT reach the end: stopped at the motion cap";
    case Outcome::kOvershoot:
      return "DID NOT reach the end: walked past the path's length circling "
             "its end (it turns too wide to get there)";
    case Outcome::kCannotFollow:
      return "DID NOT follow the path: strayed beyond the follow tolerance or "
             "left part of the path out";
    case Outcome::kCancelled:
      return "cancelled before the end";
    case Outcome::kCompleted:
      return "completed";
  }
  return "unknown";
}

int OutcomeExitCode(Outcome o) {
  switch (o) {
    case Outcome::kReachedEnd:
    case Outcome::kGuard:
    case Outcome::kCompleted:
      return 0;
    case Outcome::kCannotFollow:
      return 3;
    case Outcome::kMotionCap:
      return 4;
    case Outcome::kOvershoot:
      return 5;
    case Outcome::kCancelled:
      return 6;
  }
  return 1;
}

}  // namespace motiongraph
