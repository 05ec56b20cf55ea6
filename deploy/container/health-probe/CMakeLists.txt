# mg-health-probe: a tiny gRPC health-check client for the container image's HEALTHCHECK.
# A project of its own (not part of the main build): the image's build stage builds it next to
# motiongraph-server; it needs only gRPC, protobuf and Debian's grpc-proto package.
cmake_minimum_required(VERSION 3.25)
project(mg_health_probe LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

set(MG_HEALTH_ROOT /usr/share/grpc-proto/grpc)
set(MG_HEALTH_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(MG_HEALTH_GEN
  ${MG_HEALTH_OUT}/health/v1/health.pb.cc
  ${MG_HEALTH_OUT}/health/v1/health.pb.h
  ${MG_HEALTH_OUT}/health/v1/health.grpc.pb.cc
  ${MG_HEALTH_OUT}/health/v1/health.grpc.pb.h)
file(MAKE_DIRECTORY ${MG_HEALTH_OUT})
add_custom_command(
  OUTPUT ${MG_HEALTH_GEN}
  COMMAND protobuf::protoc -I ${MG_HEALTH_ROOT}
    --cpp_out=${MG_HEALTH_OUT} --grpc_out=${MG_HEALTH_OUT}
    --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
    health/v1/health.proto
  DEPENDS ${MG_HEALTH_ROOT}/health/v1/health.proto
  COMMENT "Generating C++ stubs for grpc.health.v1"
  VERBATIM)

add_executable(mg-health-probe health_probe.cc ${MG_HEALTH_GEN})
target_include_directories(mg-health-probe PRIVATE ${MG_HEALTH_OUT})
target_compile_options(mg-health-probe PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_link_libraries(mg-health-probe PRIVATE gRPC::grpc++ protobuf::libprotobuf)
install(TARGETS mg-health-probe RUNTIME DESTINATION bin)
