# Tests of the client: client_test (the GL-free core: path editing, playback clock, stream
# assembly, controller state transitions, camera and scene maths, headless sequencing) and
# client_e2e_test (the real server and the real client under xvfb-run).
add_executable(client_test
  app_controller_test.cc
  drive_test.cc
  grpc_network_test.cc
  headless_test.cc
  path_editor_test.cc
  playback_clock_test.cc
  png_writer_test.cc
  scene_test.cc
  shortcuts_test.cc
  stream_assembler_test.cc
)
target_link_libraries(client_test PRIVATE
  motiongraph_client motiongraph_test_util motiongraph_warnings motiongraph_test_flags
  GTest::gtest_main)
gtest_discover_tests(client_test DISCOVERY_TIMEOUT 60)

add_executable(client_e2e_test
  child_process.cc
  client_e2e_test.cc
  security_e2e_test.cc
)
target_link_libraries(client_e2e_test PRIVATE
  motiongraph_client motiongraph_test_util motiongraph_warnings motiongraph_test_flags
  GTest::gtest_main)
add_dependencies(client_e2e_test motiongraph-client motiongraph-server)
target_compile_definitions(client_e2e_test PRIVATE
  MG_CLIENT_BINARY="$<TARGET_FILE:motiongraph-client>"
  MG_SERVER_BINARY="$<TARGET_FILE:motiongraph-server>"
  MG_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders")
# Each case in its own Xvfb (xvfb-run -a picks a free display) with its own server. The lock keeps
# them from running at the same time under ctest -j: concurrent xvfb-run -a can race for a display
# number, and each case builds a graph on both cores.
foreach(case
    ClientEndToEndTest.CirclePathShowsSkeletonPathAndTrail
    ClientEndToEndTest.ServerGoneShowsTheErrorAndExitsUnreachable
    ClientEndToEndTest.RandomWalkShowsTheSkeleton
    ClientEndToEndTest.APathFileAskingToWalkThenRunIsServed
    ClientEndToEndTest.DriveWithKeysTurnsTheCharacterLeftOnScreen
    ClientEndToEndTest.ShaderCompileErrorIsReportedWithTheLog
    ClientSecurityEndToEndTest.TlsWithTokenConnectsAndSynthesizes
    ClientSecurityEndToEndTest.MissingTokenIsDrawnAsARefusal
    ClientSecurityEndToEndTest.PlaintextClientCannotReachATlsServer)
  add_test(NAME ${case}
    COMMAND xvfb-run -a -s "-screen 0 1280x800x24"
      $<TARGET_FILE:client_e2e_test> --gtest_filter=${case})
  set_tests_properties(${case} PROPERTIES
    ENVIRONMENT "MOTIONGRAPH_DATA=${MOTIONGRAPH_DATA}"
    TIMEOUT 300
    RESOURCE_LOCK motiongraph_xvfb
    LABELS "e2e;gui")
endforeach()
