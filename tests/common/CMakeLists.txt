# Tests of the common/ library.
add_executable(common_test
  amc_reader_test.cc
  asf_reader_test.cc
  bvh_reader_test.cc
  cross_format_test.cc
  distance_map_test.cc
  graph_build_test.cc
  graph_file_test.cc
  json_test.cc
  kinematics_test.cc
  mirror_test.cc
  mocap_loader_test.cc
  path_io_test.cc
  path_search_test.cc
  path_test.cc
  real_data_test.cc
  resample_test.cc
  rotation_test.cc
  scc_test.cc
  skeleton_test.cc
  text_scanner_test.cc
  transition_test.cc
  window_distance_test.cc
  writer_round_trip_test.cc
)
target_link_libraries(common_test PRIVATE motiongraph_test_util motiongraph_warnings
  GTest::gtest_main)
gtest_discover_tests(common_test
  PROPERTIES ENVIRONMENT "MOTIONGRAPH_DATA=${MOTIONGRAPH_DATA}"
  DISCOVERY_TIMEOUT 60)
