# Tests of the server: server_test (the motiongraph_server library in
# process), server_integration_test (the real motiongraph-server process on
# an ephemeral loopback port, driven by C++, Python and buf clients) and
# cli_tool (the motiongraph command-line tool, tests/server/cli_test.py).
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

# motiongraph_health_proto (proto/) gives the C++ health stubs.

add_executable(server_test
  server_unit_test.cc
  request_validation_test.cc
)
target_link_libraries(server_test PRIVATE
  motiongraph_server motiongraph_test_util motiongraph_warnings motiongraph_test_flags
  GTest::gtest_main)
gtest_discover_tests(server_test
  PROPERTIES ENVIRONMENT "MOTIONGRAPH_DATA=${MOTIONGRAPH_DATA}"
  DISCOVERY_TIMEOUT 60)

# Helpers to run and drive a real server process (also used by
# tests/bench/server_load_bench).
add_library(motiongraph_server_test_support STATIC server_process.cc test_client.cc
  steer_client.cc)
target_link_libraries(motiongraph_server_test_support PUBLIC
  motiongraph_proto motiongraph_health_proto motiongraph_test_util
  PRIVATE motiongraph_warnings motiongraph_test_flags)
add_dependencies(motiongraph_server_test_support motiongraph-server)
target_compile_definitions(motiongraph_server_test_support PRIVATE
  MG_SERVER_BINARY="$<TARGET_FILE:motiongraph-server>"
  MG_TEST_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")

add_executable(server_integration_test
  bad_request_test.cc
  cancel_test.cc
  hardening_test.cc
  lifecycle_test.cc
  metrics_test.cc
  scripted_client_test.cc
  security_test.cc
  steer_test.cc
  synthesis_test.cc
)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(server_integration_test PRIVATE
  motiongraph_server_test_support motiongraph_warnings motiongraph_test_flags GTest::gtest_main
  PkgConfig::CPP_HTTPLIB)
if(TARGET motiongraph_python_stubs)
  add_dependencies(server_integration_test motiongraph_python_stubs)
endif()
add_dependencies(server_integration_test mg-health-probe)
target_compile_definitions(server_integration_test PRIVATE
  MG_HEALTH_PROBE="$<TARGET_FILE:mg-health-probe>"
  MG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MG_PYTHON_STUBS="${CMAKE_BINARY_DIR}/client/python/gen"
  MG_TEST_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")
# Each test starts its own server; the shared graph cache under the build dir
# makes every start after the first a cache hit.
gtest_discover_tests(server_integration_test
  PROPERTIES ENVIRONMENT "MOTIONGRAPH_DATA=${MOTIONGRAPH_DATA}" TIMEOUT 120
  DISCOVERY_TIMEOUT 60)

# The motiongraph command-line tool as a user runs it (build, synth, sweep).
add_test(NAME cli_tool
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.py
          $<TARGET_FILE:motiongraph> ${MOTIONGRAPH_DATA} ${CMAKE_CURRENT_BINARY_DIR}/cli-work)
set_tests_properties(cli_tool PROPERTIES TIMEOUT 300
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
