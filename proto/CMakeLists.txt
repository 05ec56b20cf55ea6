# proto/: the wire API (package motiongraph.v1) compiled to C++ message and gRPC stub code.
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

set(MG_PROTO_SRC ${CMAKE_CURRENT_SOURCE_DIR}/motiongraph/v1/motiongraph.proto)
set(MG_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(MG_PROTO_GEN
  ${MG_PROTO_OUT}/motiongraph/v1/motiongraph.pb.cc
  ${MG_PROTO_OUT}/motiongraph/v1/motiongraph.pb.h
  ${MG_PROTO_OUT}/motiongraph/v1/motiongraph.grpc.pb.cc
  ${MG_PROTO_OUT}/motiongraph/v1/motiongraph.grpc.pb.h)
file(MAKE_DIRECTORY ${MG_PROTO_OUT})
add_custom_command(
  OUTPUT ${MG_PROTO_GEN}
  COMMAND protobuf::protoc
    --proto_path=${CMAKE_CURRENT_SOURCE_DIR}
    --cpp_out=${MG_PROTO_OUT}
    --grpc_out=${MG_PROTO_OUT}
    --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
    ${MG_PROTO_SRC}
  DEPENDS ${MG_PROTO_SRC} protobuf::protoc gRPC::grpc_cpp_plugin
  COMMENT "Generating C++ and gRPC code for motiongraph.proto"
  VERBATIM)

# Generated code is compiled without the project's warning flags.
add_library(motiongraph_proto STATIC ${MG_PROTO_GEN})
target_include_directories(motiongraph_proto PUBLIC ${MG_PROTO_OUT})
target_link_libraries(motiongraph_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)

# grpc.health.v1 C++ stubs (Debian ships only the .proto, in grpc-proto): for
# the health probe and the tests' health checks.
set(MG_HEALTH_ROOT /usr/share/grpc-proto/grpc)
set(MG_HEALTH_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(MG_HEALTH_GEN
  ${MG_HEALTH_OUT}/health/v1/health.pb.cc
  ${MG_HEALTH_OUT}/health/v1/health.pb.h
  ${MG_HEALTH_OUT}/health/v1/health.grpc.pb.cc
  ${MG_HEALTH_OUT}/health/v1/health.grpc.pb.h)
add_custom_command(
  OUTPUT ${MG_HEALTH_GEN}
  COMMAND protobuf::protoc -I ${MG_HEALTH_ROOT}
    --cpp_out=${MG_HEALTH_OUT} --grpc_out=${MG_HEALTH_OUT}
    --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
    health/v1/health.proto
  DEPENDS ${MG_HEALTH_ROOT}/health/v1/health.proto protobuf::protoc
    gRPC::grpc_cpp_plugin
  COMMENT "Generating C++ stubs for grpc.health.v1"
  VERBATIM)
add_library(motiongraph_health_proto STATIC ${MG_HEALTH_GEN})
target_include_directories(motiongraph_health_proto PUBLIC ${MG_HEALTH_OUT})
target_link_libraries(motiongraph_health_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
