# Tests of common/: one executable per room's library, as the source tree.
function(motiongraph_common_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE motiongraph_test_util motiongraph_warnings
    motiongraph_test_flags
    GTest::gtest_main)
  gtest_discover_tests(${name}
    PROPERTIES ENVIRONMENT "MOTIONGRAPH_DATA=${MOTIONGRAPH_DATA}"
    DISCOVERY_TIMEOUT 60)
endfunction()

motiongraph_common_test(common_base_test
  base/json_test.cc
  base/order_statistics_test.cc
  base/text_scanner_test.cc
)
motiongraph_common_test(common_motion_test
  motion/feet_test.cc
  motion/kinematics_test.cc
  motion/mirror_test.cc
  motion/resample_test.cc
  motion/rotation_test.cc
  motion/skeleton_test.cc
)
motiongraph_common_test(common_io_test
  io/amc_reader_test.cc
  io/asf_reader_test.cc
  io/bvh_reader_test.cc
  io/clip_jumps_test.cc
  io/cross_format_test.cc
  io/figure_units_test.cc
  io/mocap_loader_test.cc
  io/real_data_test.cc
  io/skeleton_groups_test.cc
  io/writer_round_trip_test.cc
)
motiongraph_common_test(common_graph_test
  graph/auto_labels_test.cc
  graph/distance_map_test.cc
  graph/graph_build_test.cc
  graph/graph_file_test.cc
  graph/graph_shards_test.cc
  graph/kernel_dispatch_test.cc
  graph/own_mocap_test.cc
  graph/scc_test.cc
  graph/threshold_select_test.cc
  graph/transition_test.cc
  graph/window_distance_test.cc
)
motiongraph_common_test(common_synthesis_test
  synthesis/feet_test.cc
  synthesis/graph_check_test.cc
  synthesis/path_following_test.cc
  synthesis/path_io_test.cc
  synthesis/path_search_test.cc
  synthesis/path_suite_test.cc
  synthesis/path_test.cc
  synthesis/steering_test.cc
  synthesis/synthesis_test.cc
)
# steering_test builds the server's default graph with the repository's labels.
target_compile_definitions(common_synthesis_test PRIVATE
  MOTIONGRAPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Sharded graph builds with the real tool: parallel `motiongraph build --shard`
# processes, a merge byte-identical to a one-process build, and bad inputs.
if(TARGET motiongraph)
  add_test(NAME graph_shard_cli
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/graph/shard_cli_test.py
            $<TARGET_FILE:motiongraph> ${MOTIONGRAPH_DATA}
            ${CMAKE_CURRENT_BINARY_DIR}/shard-cli-work)
  set_tests_properties(graph_shard_cli PROPERTIES TIMEOUT 300)
endif()
