# save_proto: the generated C++ of the save.v1 API plus the standard health service
# client (for `save health` and the tests). Generated code gets no project warnings.
set(SAVE_PROTOS
  ${CMAKE_CURRENT_SOURCE_DIR}/save/v1/common.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/save/v1/planner.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/save/v1/simulator.proto)
# The planner's data-dir format: messages only, no service.
set(SAVE_STORE_PROTOS ${CMAKE_CURRENT_SOURCE_DIR}/save/store/v1/journal.proto)
set(SAVE_PROTOS ${SAVE_PROTOS} PARENT_SCOPE)

add_library(save_proto STATIC ${SAVE_PROTOS} ${SAVE_STORE_PROTOS})
target_link_libraries(save_proto PUBLIC save::grpc)
set(gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${gen})
target_include_directories(save_proto PUBLIC ${gen})
protobuf_generate(TARGET save_proto LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR} PROTOC_OUT_DIR ${gen})
protobuf_generate(TARGET save_proto LANGUAGE grpc
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR} PROTOC_OUT_DIR ${gen})

# protobuf_generate names its outputs after the proto's path relative to this source
# directory, which a system proto does not have, so protoc is called directly.
set(health_out ${gen}/grpc/health/v1/health)
add_custom_command(
  OUTPUT ${health_out}.pb.h ${health_out}.pb.cc ${health_out}.grpc.pb.h ${health_out}.grpc.pb.cc
  COMMAND protobuf::protoc --cpp_out=${gen} --grpc_out=${gen}
          --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
          -I ${SAVE_GRPC_PROTO_ROOT} ${SAVE_HEALTH_PROTO}
  DEPENDS ${SAVE_HEALTH_PROTO}
  COMMENT "Generating the grpc.health.v1 client and messages")
add_library(save_health_proto STATIC ${health_out}.pb.cc ${health_out}.grpc.pb.cc)
target_link_libraries(save_health_proto PUBLIC save::grpc)
target_include_directories(save_health_proto PUBLIC ${gen})
