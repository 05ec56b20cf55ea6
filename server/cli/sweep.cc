// `motiongraph sweep`: the seed report's experiments on our data — its Table 1
// (circle, straight line, a complex path on both graphs) and Tables 3–7
// (threshold, window size, search depth, keep ratio, resolution on the circle)
// — and our Table 8 (circle radius × build × cost-to-go), written as CSV and
// as markdown tables; or, with --suite hard, the hard-path suite.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/base/file_io.h"
#include "common/base/status_macros.h"
#include "common/graph/graph_build.h"
#include "common/io/mocap_loader.h"
#include "common/synthesis/path_io.h"
#include "common/synthesis/path_search.h"
#include "common/synthesis/path_suite.h"
#include "server/cli/commands.h"
#include "server/cli/sweep_runner.h"
#include "server/cli/sweep_tables.h"

namespace motiongraph::cli {
namespace {

struct SweepArgs {
  std::string data;
  std::string out_dir = "sweep";
  double fps = 120;
  std::string all_clips = "16_*";
  std::string walk_clips = "16_1[1-9],16_2[0-9],16_3[0-2],16_47,16_58";
  std::string tables = "1,3,4,5,6,7,8";
  std::string
      labels_file;  // clip labels; with it, all-clips searches keep to walking
  // "hard": run the hard-path suite (common/synthesis/path_suite) on the
  // all-clips graph with the default search instead of the tables.
  std::string suite;
  bool mirror = false;  // the suite's graph also uses every clip mirrored
  // The suite's search: the defaults, with this cost-to-go and horizon
  // (seconds).
  double cost_to_go_s = search_parameters::kCostToGo.default_value;
  double horizon_s = search_parameters::kHorizon.default_value;
  double first_horizon_s = search_parameters::kFirstHorizon.default_value;
  // The suite on this graph file instead of one built here (any data).
  std::string graph_file;
};

// The seed's base configuration (its Table 2) at full resolution.
GraphBuildOptions SeedBuild() {
  GraphBuildOptions b;
  b.accept = AcceptRule::kBestFraction;
  b.keep_fraction = 0.6;
  b.window_s = 1.0 / 3.0;
  return b;
}

// The seed report's search: a 2 s horizon on every step (ours looks further
// after the first step).
SearchOptions SeedSearch() {
  SearchOptions s;
  s.horizon_s = 2.0;
  s.first_horizon_s = 2.0;
  return s;
}

absl::Status WriteOutputs(const std::string& dir, const std::string& name,
                          const std::string& csv, const std::string& md) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  for (const auto& [p, text] : {std::pair{dir + "/" + name + ".csv", csv},
                                std::pair{dir + "/" + name + ".md", md}}) {
    MG_RETURN_IF_ERROR(WriteFileAtomically(p, text));
  }
  return absl::OkStatus();
}

// `--suite hard`: every path of the hard-path suite, and the circle,
// line and figure-eight, on the all-clips graph built with the defaults, with
// the default search.
int RunSuite(const SweepArgs& a) {
  SweepRunner sweep({a.data, a.fps, a.labels_file});
  std::vector<SuitePath> paths = {{.name = "circle-1.41",
                                   .family = "circle",
                                   .parameters = "radius_m=1.41",
                                   .points = CirclePath(1.41),
                                   .min_radius_m = 1.41},
                                  {.name = "line-14.1",
                                   .family = "line",
                                   .parameters = "length_m=14.1",
                                   .points = LinePath(14.1)},
                                  {.name = "figure-eight-1.5",
                                   .family = "figure-eight",
                                   .parameters = "lobe_radius_m=1.5",
                                   .points = FigureEightPath(1.5),
                                   .min_radius_m = 1.5}};
  for (SuitePath& sp : HardPathSuite()) paths.push_back(std::move(sp));
  const std::string graph =
      !a.graph_file.empty()
          ? a.graph_file
          : absl::StrFormat(
                "all clips at %.0f Hz%s%s", a.fps,
                a.labels_file.empty() ? ", automatic labels" : ", labelled",
                a.mirror ? ", mirrored" : "");
  SearchOptions search;
  search.cost_to_go_s = a.cost_to_go_s;
  search.horizon_s = a.horizon_s;
  search.first_horizon_s = a.first_horizon_s;
  std::string changed;
  if (a.cost_to_go_s != search_parameters::kCostToGo.default_value)
    absl::StrAppendFormat(&changed, " cost-to-go %.2g s", a.cost_to_go_s);
  if (a.horizon_s != search_parameters::kHorizon.default_value)
    absl::StrAppendFormat(&changed, " horizon %.2g s", a.horizon_s);
  if (a.first_horizon_s != search_parameters::kFirstHorizon.default_value)
    absl::StrAppendFormat(&changed, " first horizon %.2g s", a.first_horizon_s);
  const std::string settings =
      absl::StrCat(a.graph_file.empty() ? "default build, " : "",
                   changed.empty() ? std::string("default search")
                                   : absl::StrCat("search with", changed));
  std::vector<SuiteRow> rows;
  std::string csv = SuiteCsvHeader();
  for (std::size_t i = 0; i < paths.size(); ++i) {
    std::fprintf(stderr, "sweep: suite %zu/%zu %s\n", i + 1, paths.size(),
                 paths[i].name.c_str());
    rows.push_back(sweep.RunSuitePath(a.all_clips, a.mirror, a.graph_file,
                                      paths[i], search));
    rows.back().graph = graph;
    csv += SuiteCsv(rows.back());
  }
  const std::string md = SuiteMarkdown(
      absl::StrCat("Hard-path suite — ", graph, " (", settings, ")"), rows);
  if (absl::Status s = WriteOutputs(a.out_dir, "suite", csv, md); !s.ok()) {
    std::fprintf(stderr, "motiongraph sweep: %s\n", s.ToString().c_str());
    return 1;
  }
  std::printf("%s", md.c_str());
  int failed = 0;
  for (const SuiteRow& r : rows) failed += r.failed ? 1 : 0;
  std::fprintf(stderr,
               "sweep: wrote %s/suite.csv and %s/suite.md (%d failed)\n",
               a.out_dir.c_str(), a.out_dir.c_str(), failed);
  return failed == 0 ? 0 : 1;
}

int RunSweep(SweepArgs a) {
  if (a.data.empty()) a.data = MocapDataDirectory();
  if (!a.suite.empty()) {
    if (a.suite != "hard") {
      std::fprintf(stderr, "motiongraph sweep: --suite '%s': expected 'hard'\n",
                   a.suite.c_str());
      return 2;
    }
    return RunSuite(a);
  }
  SweepRunner sweep({a.data, a.fps, a.labels_file});
  std::vector<Row> all_rows;
  std::string md = absl::StrFormat(
      "## Sweep at %.0f Hz (motiongraph sweep --fps %.0f)\n\nBase "
      "configuration (the seed's "
      "Table 2): best 60%% of local minima, window 1/3 s, horizon 2 s, keep "
      "50%%, full "
      "resolution unless the table varies it (Tables 3-7). Tables 1 and 8 use "
      "our default build and search. Circle radius 1.41 m (the seed's "
      "25 units).\n\n",
      a.fps, a.fps);
  const auto circle = CirclePath(1.41);
  int failures = 0;
  auto run = [&](const std::string& table, const std::string& graph,
                 const std::string& glob, const std::string& path_name,
                 const std::vector<glm::dvec2>& pts, const std::string& param,
                 const std::string& value, const GraphBuildOptions& b,
                 const SearchOptions& s, bool mirror = false) -> Row {
    std::fprintf(stderr, "sweep: table %s %s %s %s=%s\n", table.c_str(),
                 graph.c_str(), path_name.c_str(), param.c_str(),
                 value.c_str());
    auto row = sweep.Run(glob, b, pts, s, mirror);
    Row r;
    if (!row.ok()) {
      std::fprintf(stderr, "sweep:   failed: %s\n",
                   row.status().ToString().c_str());
      ++failures;
      r.failed = true;
    } else {
      r = *row;
    }
    r.table = table;
    r.graph = graph;
    r.path = path_name;
    r.parameter = param;
    r.value = value;
    all_rows.push_back(r);
    return r;
  };
  auto want = [&](const char* t) { return absl::StrContains(a.tables, t); };
  if (want("1")) {
    for (const auto& [graph, glob] :
         {std::pair{"all 58 clips", a.all_clips},
          std::pair{"24 walking clips", a.walk_clips}}) {
      std::vector<Row> rows;
      for (const auto& [name, pts] :
           {std::pair{"circle r=1.41 m", circle},
            std::pair{"line 14.1 m", LinePath(14.1)},
            std::pair{"figure-eight 3 m lobes", FigureEightPath(3.0)}}) {
        SearchOptions search;
        if (!a.labels_file.empty() && glob == a.all_clips)
          search.labels = {"walk"};
        rows.push_back(run("1", graph, glob, name, pts, "path", name,
                           GraphBuildOptions{}, search));
      }
      md += Markdown(absl::StrCat("Table 1 — paths, ", graph,
                                  " (library build options: rms:0.08, not "
                                  "mirrored; default search)"),
                     "Path", rows);
    }
  }
  const std::string walks = a.walk_clips;
  if (want("3")) {
    std::vector<Row> rows;
    for (double f : {0.2, 0.4, 0.6, 0.8, 1.0}) {
      GraphBuildOptions b = SeedBuild();
      b.keep_fraction = f;
      rows.push_back(run("3", "walking", walks, "circle", circle, "threshold",
                         absl::StrFormat("%.0f%%", 100 * f), b, SeedSearch()));
    }
    md += Markdown("Table 3 — threshold (share of local minima accepted)",
                   "Threshold", rows);
  }
  if (want("4")) {
    std::vector<Row> rows;
    for (const auto& [label, w] :
         {std::pair{"1/6 s", 1.0 / 6}, std::pair{"1/3 s", 1.0 / 3},
          std::pair{"2/3 s", 2.0 / 3}}) {
      GraphBuildOptions b = SeedBuild();
      b.window_s = w;
      rows.push_back(run("4", "walking", walks, "circle", circle, "window",
                         label, b, SeedSearch()));
    }
    md += Markdown("Table 4 — transition window", "Window", rows);
  }
  if (want("5")) {
    std::vector<Row> rows;
    for (double h : {1.0, 1.5, 2.0, 3.0, 4.0}) {
      SearchOptions s = SeedSearch();
      s.horizon_s = h;
      s.first_horizon_s = h;
      rows.push_back(run("5", "walking", walks, "circle", circle, "horizon",
                         absl::StrFormat("%.1f s", h), SeedBuild(), s));
    }
    md += Markdown("Table 5 — search depth (horizon)", "Horizon", rows);
  }
  if (want("6")) {
    std::vector<Row> rows;
    for (double k : {0.2, 0.4, 0.5, 0.6, 0.8, 1.0}) {
      SearchOptions s = SeedSearch();
      s.keep_ratio = k;
      rows.push_back(run("6", "walking", walks, "circle", circle, "keep",
                         absl::StrFormat("%.0f%%", 100 * k), SeedBuild(), s));
    }
    md += Markdown("Table 6 — keep ratio", "Keep ratio", rows);
  }
  if (want("7")) {
    std::vector<Row> rows;
    // The seed's resolutions are shares of 120 Hz window starts: 5% = every
    // 20th frame.
    for (double share : {0.05, 0.10, 0.20, 1.0}) {
      GraphBuildOptions b = SeedBuild();
      b.stride =
          std::max(1, static_cast<int>(std::lround(a.fps / 120.0 / share)));
      rows.push_back(
          run("7", "walking", walks, "circle", circle, "resolution",
              absl::StrFormat("%.0f%% (stride %d)", 100 * share, b.stride), b,
              SeedSearch()));
    }
    md += Markdown("Table 7 — distance-map resolution", "Resolution", rows);
  }
  if (want("8")) {
    // Ours: how the circle's error depends on its radius, for our default
    // build, a looser one (more transitions accepted) and the defaults with
    // mirrored clips, each with and without a cost-to-go.
    GraphBuildOptions loose;
    loose.max_rms_m = 0.12;
    loose.min_transition_spacing_s = 0.1;
    struct Variant {
      std::string name;
      GraphBuildOptions build;
      bool mirror;
    };
    const std::vector<Variant> builds = {
        {"rms 0.08 m, spacing 0.2 s (defaults)", GraphBuildOptions{}, false},
        {"rms 0.12 m, spacing 0.1 s", loose, false},
        {"defaults + mirrored clips", GraphBuildOptions{}, true}};
    const std::vector<double> radii = {1.30, 1.35, 1.41, 1.45, 1.50, 2.0, 3.0};
    std::vector<std::string> columns;
    std::vector<std::vector<Row>> cells;  // [column][radius]
    for (const auto& [build_name, build, mirror] : builds) {
      for (double to_go : {0.0, 0.5}) {
        SearchOptions s;
        s.cost_to_go_s = to_go;
        columns.push_back(
            absl::StrFormat("%s, cost-to-go %.1f s", build_name, to_go));
        cells.emplace_back();
        for (double r : radii) {
          cells.back().push_back(
              run("8", build_name, walks, absl::StrFormat("circle r=%.2f m", r),
                  CirclePath(r), "cost_to_go_s", absl::StrFormat("%.1f", to_go),
                  build, s, mirror));
        }
      }
    }
    md += RadiusMarkdown(columns, radii, cells);
  }
  std::string csv = CsvHeader();
  for (const Row& r : all_rows) csv += Csv(r);
  if (absl::Status s = WriteOutputs(a.out_dir, "sweep", csv, md); !s.ok()) {
    std::fprintf(stderr, "motiongraph sweep: %s\n", s.ToString().c_str());
    return 1;
  }
  std::printf("%s", md.c_str());
  std::fprintf(stderr,
               "sweep: wrote %s/sweep.csv and %s/sweep.md (%d failed runs)\n",
               a.out_dir.c_str(), a.out_dir.c_str(), failures);
  return failures == 0 ? 0 : 1;
}

}  // namespace

void RegisterSweep(CLI::App& app, Runner& run) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd =
      app.add_subcommand("sweep",
                         "Run the seed report's experiments (Tables 1, 3-7), "
                         "our circle-radius table (8), and write CSV + "
                         "markdown");
  cmd->add_option("--data", args->data,
                  "Mocap directory (default $MOTIONGRAPH_DATA)");
  cmd->add_option("--out-dir", args->out_dir, "Where sweep.csv and sweep.md go")
      ->capture_default_str();
  cmd->add_option("--fps", args->fps, "Graph frame rate")
      ->capture_default_str();
  cmd->add_option("--tables", args->tables, "Which tables, e.g. 1,5")
      ->capture_default_str();
  cmd->add_option("--walk-clips", args->walk_clips, "Glob of the walking clips")
      ->capture_default_str();
  cmd->add_option("--suite", args->suite,
                  "Run the hard-path suite instead of the tables: 'hard' "
                  "(writes suite.csv and suite.md)");
  cmd->add_flag("--mirror", args->mirror,
                "The suite's graph also uses every clip mirrored left-right");
  cmd->add_option("--cost-to-go", args->cost_to_go_s,
                  "The suite's search with this cost-to-go (s)")
      ->check(CLI::Range(search_parameters::kCostToGo.min,
                         search_parameters::kCostToGo.max))
      ->capture_default_str();
  cmd->add_option("--horizon", args->horizon_s,
                  "The suite's search with this horizon (s)")
      ->check(CLI::Range(search_parameters::kHorizon.min,
                         search_parameters::kHorizon.max))
      ->capture_default_str();
  cmd->add_option("--first-horizon", args->first_horizon_s,
                  "The suite's search with this first-step horizon (s)")
      ->check(CLI::Range(search_parameters::kFirstHorizon.min,
                         search_parameters::kFirstHorizon.max))
      ->capture_default_str();
  cmd->add_option("--graph", args->graph_file,
                  "Run the suite on this graph file (e.g. from `motiongraph "
                  "build` on your own data) instead of building one")
      ->check(CLI::ExistingFile);
  cmd->add_option(
      "--labels", args->labels_file,
      "Clip labels (deploy/graphs/subject16.labels): graphs are pruned per "
      "label and all-clips searches keep to 'walk'");
  cmd->callback([args, &run] { run = [args] { return RunSweep(*args); }; });
}

}  // namespace motiongraph::cli
