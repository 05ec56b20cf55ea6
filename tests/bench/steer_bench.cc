// steer_bench: the steering engine (common/synthesis/steering.h) on the
// server's default graph `walk-run`, both planners on the same scripted
// timelines, in motion time on a virtual clock (so the response numbers do not
// depend on the machine's load; the CPU numbers do, and are per thread):
//
//  1. Turns: many 90° changes of desired direction at walking speed, left and
//     right at random, 1.5–2.5 s apart: motion time until the root heading
//     has turned 10° towards the new direction, p50/p95/max.
//  2. Reversals: 180° changes: the same 10° time, the time to face within
//     45° of the new direction, and the slowest root speed in between (a
//     stall is a speed below 0.2 m/s).
//  3. Speed: walk (1.2 m/s) <-> run (3.5 m/s) and slow <-> fast walk (0.9 <->
//     1.6 m/s) with the motion kind left free, and walk <-> run with each
//     input naming its kind (as Drive mode's Shift does; on graphs labelled
//     walk and run): motion time to 90% of the change of root speed.
//  4. Continuity: largest jump over the source's own p99 frame-to-frame
//     motion (steering_metrics.h), foot sliding.
//  5. Cost: thread CPU per second of motion, per search, and the longest
//     search.
//
// Usage: steer_bench [--graph FILE.mgraph] [--lead S] [--changes N]
//                    [--seed N] [--planner mm|bnb|both]
// Without --graph the graph is built from $MOTIONGRAPH_DATA with the labels
// in deploy/graphs/subject16.labels (about 2 s).
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "common/base/order_statistics.h"
#include "common/graph/graph_file.h"
#include "common/motion/rotation.h"
#include "common/synthesis/steering_metrics.h"
#include "tests/util/steer_fixtures.h"

namespace motiongraph::testing {
namespace {

struct Args {
  std::string graph;
  double lead_s = steering_parameters::kLead.default_value;
  int changes = 60;
  unsigned seed = 1;
  std::string planner = "both";
  SteeringOptions options;
  SteeringDatabase::Weights weights = SteeringDatabase::kFeatureWeights;
};

struct Scenario {
  std::string name;
  std::vector<TimedInput> timeline;
  double duration_s = 0;
};

// 90° or 180° changes at walking speed, `gap` seconds apart on average.
Scenario Turns(const char* name, int changes, double angle_rad, double speed,
               unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> gap(1.5, 2.5);
  std::bernoulli_distribution left(0.5);
  Scenario s{name, {}, 0};
  double t = 0, dir = 0;
  s.timeline.push_back({0.0, Heading(dir, speed)});
  t = 2.0;
  for (int i = 0; i < changes; ++i) {
    dir += (left(rng) ? 1 : -1) * angle_rad;
    s.timeline.push_back({t, Heading(dir, speed)});
    t += angle_rad > 2.5 ? gap(rng) + 1.0 : gap(rng);
  }
  s.duration_s = t + 1.0;
  return s;
}

// Speed changes straight ahead between `a` and `b` m/s every 3 s, each input
// naming its motion kind (`label_a`, `label_b`: indices into the graph's
// labels, as Drive mode's Shift asks for "run"; -1 leaves the kind free).
Scenario Speeds(const char* name, int changes, double a, double b,
                int label_a = -1, int label_b = -1) {
  Scenario s{name, {}, 0};
  s.timeline.push_back({0.0, Heading(0, a, label_a)});
  double t = 3.0;
  for (int i = 0; i < changes; ++i) {
    s.timeline.push_back(
        {t, i % 2 == 0 ? Heading(0, b, label_b) : Heading(0, a, label_a)});
    t += 3.0;
  }
  s.duration_s = t;
  return s;
}

// Index of `name` among the graph's labels, or -1.
int LabelIndex(const MotionGraph& g, const std::string& name) {
  const auto labels = g.labels();
  const auto it = std::find(labels.begin(), labels.end(), name);
  return it == labels.end() ? -1 : static_cast<int>(it - labels.begin());
}

void PrintLatencies(const char* what, std::vector<double> v, int total) {
  std::printf("    %-34s n=%d/%d  p50 %.3f s  p95 %.3f s  max %.3f s\n", what,
              static_cast<int>(v.size()), total, Percentile(v, 50),
              Percentile(v, 95), v.empty() ? 0.0 : Percentile(v, 100));
}

void Report(const Scenario& sc, const Drive& d, bool reversal) {
  const SteeringSession& s = *d.session;
  const SteeringStats& st = s.stats();
  const double motion_s = s.num_frames() / s.frame_rate_hz();
  std::printf("  %s: %.0f s of motion, %d inputs, %d searches, %d jumps\n",
              sc.name.c_str(), motion_s, st.inputs, st.searches, st.jumps);
  if (!sc.name.starts_with("speed")) {
    const auto turns = TurnResponses(s, 10 * kDegToRad, 45 * kDegToRad, 3.0);
    std::vector<double> lat;
    for (const TurnResponse& r : turns) {
      if (r.latency_s >= 0) lat.push_back(r.latency_s);
    }
    PrintLatencies("heading turned 10 deg:", lat,
                   static_cast<int>(turns.size()));
    if (reversal) {
      const auto half = TurnResponses(s, 135 * kDegToRad, 45 * kDegToRad, 3.0);
      std::vector<double> l2;
      for (const TurnResponse& r : half) {
        if (r.latency_s >= 0) l2.push_back(r.latency_s);
      }
      PrintLatencies("heading turned 135 deg:", l2,
                     static_cast<int>(half.size()));
      // Slowest root speed within 2.5 s after each reversal.
      const std::vector<double> speed = RootSpeeds(s);
      std::vector<double> slowest;
      int stalls = 0;
      for (std::size_t i = 1; i < s.inputs().size(); ++i) {
        const int f0 =
            static_cast<int>(s.inputs()[i].time_s * s.frame_rate_hz());
        const int f1 =
            std::min<int>(speed.size(), f0 + 2.5 * s.frame_rate_hz());
        double lo = 1e9;
        for (int f = f0; f < f1; ++f) lo = std::min(lo, speed[f]);
        slowest.push_back(lo);
        stalls += lo < 0.2;
      }
      std::printf(
          "    slowest root speed after a reversal: p50 %.2f m/s, min %.2f "
          "m/s; stalls (< 0.2 m/s) %d of %zu\n",
          Percentile(slowest, 50), Percentile(slowest, 0.0001), stalls,
          slowest.size());
    }
  } else {
    const auto sp = SpeedResponses(s, 0.3);
    std::vector<double> up, down;
    double settled_fast = 0, settled_slow = 0;
    int nf = 0, ns = 0;
    for (const SpeedResponse& r : sp) {
      const bool faster = r.settled_m_s > r.from_m_s;
      if (r.latency_s >= 0) (faster ? up : down).push_back(r.latency_s);
      if (faster) {
        settled_fast += r.settled_m_s, ++nf;
      } else {
        settled_slow += r.settled_m_s, ++ns;
      }
    }
    PrintLatencies("90% of a speed-up:", up, nf);
    PrintLatencies("90% of a slow-down:", down, ns);
    std::printf("    settled speeds: fast %.2f m/s, slow %.2f m/s\n",
                nf ? settled_fast / nf : 0.0, ns ? settled_slow / ns : 0.0);
  }
  const SteerContinuity c = MeasureContinuity(s, d.motion);
  std::printf(
      "    continuity: largest jump %.2f x its joint's source p99 (joint %d, "
      "frame %d, %.3f); raw motion max %.2f x p99, %.2f%% of joint-frames "
      "above p99; foot slide %.2f cm/contact, skate %.1f%%\n",
      c.max_jump_ratio, c.worst_joint, c.worst_frame, c.worst_jump,
      c.max_motion_ratio, 100 * c.share_above_p99,
      100 * c.mean_slide_per_contact_m, 100 * c.skate_ratio);
  std::printf(
      "    cost: %.2f ms CPU per s of motion (%.2f%% of a core), %.1f us per "
      "search, longest search %.2f ms%s\n",
      1000 * st.generate_cpu_s / motion_s, 100 * st.generate_cpu_s / motion_s,
      st.searches ? 1e6 * st.search_cpu_s / st.searches : 0.0,
      1000 * st.max_search_cpu_s,
      st.guarded_plans ? " (some plans guarded)" : "");
}

// The data's own limit: the shortest time any source clip takes to go from at
// most `from` m/s to at least from + 0.9 (to - from) m/s (root speed centred
// over kSpeedWindowS, as the responses measure it), or -1 if none does.
double FastestSourceChange(const MotionGraph& g, double from, double to) {
  const double fps = g.frame_rate_hz();
  const int h =
      std::max(1, static_cast<int>(std::lround(0.5 * kSpeedWindowS * fps)));
  const double target = from + 0.9 * (to - from);
  double best = -1;
  for (const GraphClip& c : g.clips()) {
    std::vector<double> v;
    for (int f = c.begin; f < c.end; ++f) {
      const int a = std::max(c.begin, f - h), b = std::min(c.end - 1, f + h);
      const glm::vec3 p = g.root_positions()[a], q = g.root_positions()[b];
      v.push_back(b > a ? std::hypot(q.x - p.x, q.z - p.z) * fps / (b - a) : 0);
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
      if ((to > from) ? v[i] > from : v[i] < from) continue;
      for (std::size_t j = i + 1; j < v.size(); ++j) {
        if ((to > from) ? v[j] >= target : v[j] <= target) {
          const double t = (j - i) / fps;
          if (best < 0 || t < best) best = t;
          break;
        }
      }
    }
  }
  return best;
}

int Main(int argc, char** argv) {
  Args a;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--graph")
      a.graph = argv[i + 1];
    else if (k == "--lead")
      a.lead_s = std::stod(argv[i + 1]);
    else if (k == "--changes")
      a.changes = std::stoi(argv[i + 1]);
    else if (k == "--seed")
      a.seed = std::stoul(argv[i + 1]);
    else if (k == "--planner")
      a.planner = argv[i + 1];
    else if (k == "--trajectory-halflife")
      a.options.trajectory_halflife_s = std::stod(argv[i + 1]);
    else if (k == "--inertialization-halflife")
      a.options.inertialization_halflife_s = std::stod(argv[i + 1]);
    else if (k == "--search-interval")
      a.options.search_interval_s = std::stod(argv[i + 1]);
    else if (k == "--weights") {
      std::sscanf(argv[i + 1], "%f,%f,%f,%f,%f", &a.weights[0], &a.weights[1],
                  &a.weights[2], &a.weights[3], &a.weights[4]);
    } else if (k == "--persistent-desire") {
      a.options.persistent_desire = std::stoi(argv[i + 1]) != 0;
    } else if (k == "--plan-horizon")
      a.options.plan_horizon_s = std::stod(argv[i + 1]);
    else {
      std::fprintf(stderr, "unknown flag %s\n", k.c_str());
      return 2;
    }
  }
  std::shared_ptr<const PreparedGraph> graph;
  if (!a.graph.empty()) {
    auto g = ReadGraphFile(a.graph);
    if (!g.ok()) {
      std::fprintf(stderr, "%s\n", g.status().ToString().c_str());
      return 1;
    }
    graph = std::make_shared<const PreparedGraph>(PrepareGraph(*std::move(g)));
  } else {
    auto g = BuildLabelledGraph(kWalkRunClips, 30,
                                std::string(MOTIONGRAPH_SOURCE_DIR) +
                                    "/deploy/graphs/subject16.labels");
    if (!g.ok()) {
      std::fprintf(stderr, "%s\n", g.status().ToString().c_str());
      return 1;
    }
    graph = *std::move(g);
  }
  auto db = SteeringDatabase::Build(graph, a.weights);
  if (!db.ok()) {
    std::fprintf(stderr, "%s\n", db.status().ToString().c_str());
    return 1;
  }
  std::printf(
      "graph: %d database frames at %.0f Hz, %zu nodes, %zu edges; lead %.3f "
      "s; inputs at 60 Hz\n",
      graph->graph.num_database_frames(), graph->graph.frame_rate_hz(),
      graph->graph.nodes().size(), graph->graph.edges().size(), a.lead_s);
  for (const auto& [from, to] : {std::pair{1.3, 3.5}, std::pair{3.5, 1.3},
                                 std::pair{0.9, 1.6}, std::pair{1.6, 0.9}}) {
    std::printf(
        "source clips' fastest 90%% of a %.1f -> %.1f m/s change: %.3f s\n",
        from, to, FastestSourceChange(graph->graph, from, to));
  }
  std::vector<Scenario> scenarios = {
      Turns("turns 90 deg at 1.3 m/s", a.changes, kPi / 2, 1.3, a.seed),
      Turns("reversals at 1.3 m/s", a.changes / 3, kPi, 1.3, a.seed + 1),
      Speeds("speed walk 1.2 <-> run 3.5 m/s", a.changes / 3, 1.2, 3.5),
      Speeds("speed walk 0.9 <-> 1.6 m/s", a.changes / 3, 0.9, 1.6),
  };
  const int walk = LabelIndex(graph->graph, "walk");
  const int run = LabelIndex(graph->graph, "run");
  if (walk >= 0 && run >= 0) {
    scenarios.push_back(Speeds("speed walk 1.2 <-> run 3.5 m/s, labelled",
                               a.changes / 3, 1.2, 3.5, walk, run));
  }
  for (SteerPlanner planner :
       {SteerPlanner::kMotionMatching, SteerPlanner::kBranchAndBound}) {
    if ((a.planner == "mm" && planner != SteerPlanner::kMotionMatching) ||
        (a.planner == "bnb" && planner != SteerPlanner::kBranchAndBound)) {
      continue;
    }
    std::printf("\nplanner %s\n", SteerPlannerName(planner));
    SteeringOptions o = a.options;
    o.planner = planner;
    for (const Scenario& sc : scenarios) {
      auto d = DriveTimeline(*db, o, sc.timeline, sc.duration_s, a.lead_s);
      if (!d.ok()) {
        std::fprintf(stderr, "%s\n", d.status().ToString().c_str());
        return 1;
      }
      Report(sc, *d, sc.name.starts_with("reversals"));
    }
  }
  return 0;
}

}  // namespace
}  // namespace motiongraph::testing

int main(int argc, char** argv) {
  return motiongraph::testing::Main(argc, argv);
}
