# tests/: mirrors the source tree; one test executable per library target.
find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# The tests' own code (not the libraries under test, nor tests/bench) is compiled -O1 with line
# tables only in optimized builds: about 40% less compile time per test file (a clean build is
# mostly test files), the same code under test, and backtraces still name file and line.
add_library(motiongraph_test_flags INTERFACE)
target_compile_options(motiongraph_test_flags INTERFACE
  "$<$<CONFIG:RelWithDebInfo,Release>:-O1;-g1>")

add_library(motiongraph_test_util STATIC util/test_util.cc)
target_include_directories(motiongraph_test_util PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(motiongraph_test_util PRIVATE
  MOTIONGRAPH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_link_libraries(motiongraph_test_util PUBLIC motiongraph_common GTest::gtest GTest::gmock
  PRIVATE motiongraph_test_flags)

add_subdirectory(common)
if(MOTIONGRAPH_SERVER)
  add_subdirectory(server)
endif()
if(MOTIONGRAPH_BUILD_CLIENT)
  add_subdirectory(client)
endif()
add_subdirectory(bench)
add_subdirectory(deploy)
if(MOTIONGRAPH_FUZZ)
  add_subdirectory(fuzz)
endif()
