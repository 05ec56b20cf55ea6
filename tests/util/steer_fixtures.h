// Steering fixtures shared by the steering tests and tests/bench/steer_bench:
// the server's default graph built in process, and a simulated driver that
// feeds a SteeringSession a scripted timeline of inputs the way the server's
// pacing does, on a virtual clock (so results do not depend on load).
#ifndef MOTIONGRAPH_TESTS_UTIL_STEER_FIXTURES_H_
#define MOTIONGRAPH_TESTS_UTIL_STEER_FIXTURES_H_

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "common/graph/graph_build.h"
#include "common/graph/graph_sources.h"
#include "common/synthesis/steering.h"
#include "tests/util/mocap_fixtures.h"
#include "tests/util/test_util.h"

namespace motiongraph::testing {

// Subject 16 clips matching `glob` at `fps`, labelled with
// deploy/graphs/subject16.labels (`labels_file`), built with the defaults.
inline absl::StatusOr<std::shared_ptr<const PreparedGraph>> BuildLabelledGraph(
    const std::string& glob, double fps, const std::string& labels_file) {
  GraphSourceOptions o;
  o.data_dir = DataPath("16");
  o.clip_glob = glob;
  o.fps = fps;
  o.labels_file = labels_file;
  absl::StatusOr<GraphSources> src = LoadGraphSources(o);
  if (!src.ok()) return src.status();
  auto built =
      BuildMotionGraph(*src->db, src->clip_labels, GraphBuildOptions{});
  if (!built.ok()) return built.status();
  return std::make_shared<const PreparedGraph>(
      PrepareGraph(std::move(built->graph)));
}

// A floor velocity of `speed` m/s in direction `angle_rad` (AngleOf: from +Z
// towards +X).
inline SteerInput Heading(double angle_rad, double speed, int label = -1) {
  SteerInput in;
  in.velocity_m_s =
      speed * glm::dvec2(std::sin(angle_rad), std::cos(angle_rad));
  in.label = label;
  return in;
}

struct TimedInput {
  double time_s = 0;  // motion time at which the client sends it
  SteerInput input;
};

struct Drive {
  std::unique_ptr<SteeringSession> session;
  Clip motion;
};

// Plays `timeline` for `duration_s` of motion: every 1 / input_hz seconds the
// newest input due is sent (stamped with that time) and frames are generated
// up to `lead_s` ahead, as the server does in real time.
inline absl::StatusOr<Drive> DriveTimeline(
    std::shared_ptr<const SteeringDatabase> db, const SteeringOptions& options,
    const std::vector<TimedInput>& timeline, double duration_s,
    double lead_s = 0.1, double input_hz = 60.0) {
  auto session = SteeringSession::Create(std::move(db), options);
  if (!session.ok()) return session.status();
  Drive d;
  d.session = *std::move(session);
  const double fps = d.session->frame_rate_hz();
  std::size_t next = 0;
  const int ticks = static_cast<int>(std::ceil(duration_s * input_hz));
  for (int tick = 0; tick <= ticks; ++tick) {
    const double t = tick / input_hz;
    int due = -1;
    while (next < timeline.size() && timeline[next].time_s <= t + 1e-9) {
      due = static_cast<int>(next++);
    }
    if (due >= 0) {
      absl::Status s = d.session->SetInput(t, timeline[due].input);
      if (!s.ok()) return s;
    }
    d.session->GenerateUntil(
        static_cast<int>(std::ceil((t + lead_s) * fps - 1e-9)), d.motion);
  }
  return d;
}

}  // namespace motiongraph::testing

#endif  // MOTIONGRAPH_TESTS_UTIL_STEER_FIXTURES_H_
