# server/: the gRPC adapter and the `motiongraph` command-line tool.
add_executable(motiongraph
  cli_build.cc
  cli_inspect.cc
  cli_main.cc
  cli_paths.cc
  cli_sweep.cc
  cli_synth.cc
  progress_bar.cc
)
target_link_libraries(motiongraph PRIVATE motiongraph_common motiongraph_warnings
)
find_package(CLI11 CONFIG REQUIRED)
target_link_libraries(motiongraph PRIVATE CLI11::CLI11)
