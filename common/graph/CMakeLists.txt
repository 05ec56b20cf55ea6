# common/graph: window distances and the full distance map, transitions,
# strongly connected components, graph construction, graph sources, the graph
# file format and the shard files of distributed builds.

# The distance-map kernels, one copy per instruction set (Highway, dynamic
# dispatch): built WITHOUT motiongraph_arch's -march=native, so a native and a
# portable build contain the same kernels and the lower ones really run on
# CPUs without the higher instruction sets. No FMA contraction: every target
# must do the same IEEE operations (distance_kernel.h).
find_package(hwy CONFIG REQUIRED)
add_library(motiongraph_graph_kernels STATIC
  distance_kernel.cc
  kernel_dispatch.cc
)
target_include_directories(motiongraph_graph_kernels PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(motiongraph_graph_kernels PRIVATE HWY_COMPILE_ALL_ATTAINABLE)
target_compile_options(motiongraph_graph_kernels PRIVATE -ffp-contract=off)
target_link_libraries(motiongraph_graph_kernels
  PUBLIC hwy::hwy absl::status absl::statusor absl::strings
  PRIVATE motiongraph_warnings)

motiongraph_common_library(motiongraph_graph
  auto_labels.cc
  distance_map.cc
  distance_tile.cc
  graph_assembly.cc
  graph_bridges.cc
  graph_build.cc
  graph_build_stages.cc
  graph_file.cc
  graph_shards.cc
  graph_sources.cc
  inertialization.cc
  motion_graph.cc
  scc.cc
  shard_file.cc
  threshold_select.cc
  transition.cc
  window_distance.cc
)
target_link_libraries(motiongraph_graph PUBLIC motiongraph_io
  motiongraph_graph_kernels)
