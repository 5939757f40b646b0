# proto/ is the contract. Every .proto here compiles into one library,
# pendular_proto, with messages and gRPC stubs.

file(GLOB_RECURSE PROTO_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.proto)
set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${GEN_DIR})

set(GEN_SRCS)
foreach(proto ${PROTO_FILES})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${proto})
  string(REGEX REPLACE "\\.proto$" "" stem ${rel})
  set(outs ${GEN_DIR}/${stem}.pb.cc ${GEN_DIR}/${stem}.pb.h
           ${GEN_DIR}/${stem}.grpc.pb.cc ${GEN_DIR}/${stem}.grpc.pb.h)
  add_custom_command(
    OUTPUT ${outs}
    COMMAND protobuf::protoc
      --proto_path=${CMAKE_CURRENT_SOURCE_DIR}
      --cpp_out=${GEN_DIR}
      --grpc_out=${GEN_DIR}
      --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
      ${proto}
    DEPENDS ${proto}
    COMMENT "protoc ${rel}")
  list(APPEND GEN_SRCS ${GEN_DIR}/${stem}.pb.cc ${GEN_DIR}/${stem}.grpc.pb.cc)
endforeach()

add_library(pendular_proto STATIC ${GEN_SRCS})
target_include_directories(pendular_proto PUBLIC ${GEN_DIR})
target_link_libraries(pendular_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
# Generated code is not ours to keep warning-clean.
target_compile_options(pendular_proto PRIVATE -w)
