# common/: pure library (no gRPC, no GL): mocap I/O, skeleton, clips, kinematics, graphs, search.
add_library(motiongraph_common STATIC
  amc_reader.cc
  amc_writer.cc
  asf_reader.cc
  bvh_reader.cc
  bvh_writer.cc
  clip.cc
  clip_stats.cc
  distance_map.cc
  distance_tile.cc
  file_io.cc
  graph_build.cc
  graph_file.cc
  graph_sources.cc
  json.cc
  kinematics.cc
  metrics.cc
  mirror.cc
  mocap_loader.cc
  motion_io.cc
  motion_graph.cc
  number_format.cc
  path.cc
  path_io.cc
  path_search.cc
  resample.cc
  rotation.cc
  scc.cc
  skeleton.cc
  text_scanner.cc
  transition.cc
  walk.cc
  window_distance.cc
)
target_include_directories(motiongraph_common PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(motiongraph_common PRIVATE
  MOTIONGRAPH_DEFAULT_DATA_DIR="${MOTIONGRAPH_DATA}")
target_link_libraries(motiongraph_common
  PUBLIC
    glm::glm
    absl::status absl::statusor absl::strings absl::str_format absl::span
    absl::flat_hash_map absl::flat_hash_set absl::synchronization absl::time
    Threads::Threads
  PRIVATE
    motiongraph_warnings motiongraph_arch)
