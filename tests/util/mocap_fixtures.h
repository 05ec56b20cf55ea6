// Real-data fixtures for graph tests: subject 16 clips as a ClipDatabase.
#ifndef MOTIONGRAPH_TESTS_UTIL_MOCAP_FIXTURES_H_
#define MOTIONGRAPH_TESTS_UTIL_MOCAP_FIXTURES_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "common/graph/graph_sources.h"
#include "tests/util/test_util.h"

namespace motiongraph::testing {

// Subject 16 clips matching `glob`, resampled to `fps` (0: 120 Hz source).
inline absl::StatusOr<GraphSources> Subject16(const std::string& glob,
                                              double fps) {
  GraphSourceOptions o;
  o.data_dir = DataPath("16");
  o.clip_glob = glob;
  o.fps = fps;
  // The search tests' limits were measured on the clips as recorded: the
  // loader's default trimming of subject 16's one-frame arm flips (1-5
  // frames at the start of 16_15, 16_16, 16_23, 16_28; clip_jumps.h) shifts
  // every resampled frame of those takes, and the 30 Hz walks' circle then
  // measures 21 cm instead of 4.6 (README: path following's sensitivity).
  // Splitting itself is tested in clip_jumps_test and own_mocap_test.
  o.split_at_jumps = false;
  return LoadGraphSources(o);
}

// The 24 walking clips of subject 16: straight, veering and 90-degree turns.
inline constexpr const char* kWalkClips =
    "16_1[1-9],16_2[0-9],16_3[0-2],16_47,16_58";

// The clips of the server's default graph `walk-run` (server/graph_loader.h).
inline constexpr const char* kWalkRunClips =
    "16_1[1-9],16_2[0-9],16_3[0-2],16_3[5-9],16_4[0-9],16_5[0-6],16_58";

}  // namespace motiongraph::testing

#endif  // MOTIONGRAPH_TESTS_UTIL_MOCAP_FIXTURES_H_
