// `motiongraph`: offline tool for mocap and motion graphs (inspect, import,
// build, merge, synth, sweep).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "server/cli/commands.h"

int main(int argc, char** argv) {
  CLI::App app{
      "motiongraph: motion-graph synthesis from motion capture (Kovar et al. "
      "2002)"};
  app.require_subcommand(1);
  motiongraph::cli::Runner run;
  motiongraph::cli::RegisterInspect(app, run);
  motiongraph::cli::RegisterBuild(app, run);
  motiongraph::cli::RegisterMerge(app, run);
  motiongraph::cli::RegisterImport(app, run);
  motiongraph::cli::RegisterSynth(app, run);
  motiongraph::cli::RegisterSweep(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; any other parse error (an unknown flag, a
    // value out of range or of the wrong type) is invalid input: exit 2.
    return app.exit(e) == 0 ? 0 : 2;
  }
  return run ? run() : 1;
}
