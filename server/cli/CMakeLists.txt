# server/cli/: the offline `motiongraph` command-line tool (inspect, build,
# merge, synth, sweep) over common/; no gRPC.
add_executable(motiongraph
  build.cc
  import.cc
  inspect.cc
  inspect_graph.cc
  main.cc
  merge.cc
  paths.cc
  progress_bar.cc
  search_flags.cc
  sweep.cc
  sweep_runner.cc
  sweep_tables.cc
  synth.cc
)
target_link_libraries(motiongraph PRIVATE motiongraph_common motiongraph_warnings
  CLI11::CLI11)
# Beside motiongraph-server (build/server/motiongraph), where the README, the
# image and the tests look for it.
set_target_properties(motiongraph PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/server)
