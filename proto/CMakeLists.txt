# The one schema, compiled to C++ into the ldem_proto library.
set(LDEM_PROTO_FILES ${CMAKE_CURRENT_SOURCE_DIR}/ldem/v1/scenario.proto
                     ${CMAKE_CURRENT_SOURCE_DIR}/ldem/v1/study.proto)
set(LDEM_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${LDEM_PROTO_OUT})
set(LDEM_PROTO_SRCS)
foreach(proto ${LDEM_PROTO_FILES})
  get_filename_component(stem ${proto} NAME_WE)
  set(cc ${LDEM_PROTO_OUT}/ldem/v1/${stem}.pb.cc)
  set(h ${LDEM_PROTO_OUT}/ldem/v1/${stem}.pb.h)
  add_custom_command(
    OUTPUT ${cc} ${h}
    COMMAND protobuf::protoc --proto_path=${CMAKE_CURRENT_SOURCE_DIR} --cpp_out=${LDEM_PROTO_OUT} ${proto}
    DEPENDS ${proto} protobuf::protoc
    COMMENT "protoc ${stem}.proto")
  list(APPEND LDEM_PROTO_SRCS ${cc})
endforeach()
add_library(ldem_proto STATIC ${LDEM_PROTO_SRCS})
target_include_directories(ldem_proto SYSTEM PUBLIC ${LDEM_PROTO_OUT})
target_link_libraries(ldem_proto PUBLIC protobuf::libprotobuf)
target_compile_options(ldem_proto PRIVATE -w)

# The daemon's schemas (job service, worker seam, daemon config) with gRPC
# stubs, in their own library so that ldem_proto and the core stay free of
# network code.
set(LDEM_SERVICE_PROTO_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/ldem/v1/service.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/ldem/v1/worker.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/ldem/v1/daemon_config.proto)
set(LDEM_SERVICE_PROTO_SRCS)
foreach(proto ${LDEM_SERVICE_PROTO_FILES})
  get_filename_component(stem ${proto} NAME_WE)
  set(outputs ${LDEM_PROTO_OUT}/ldem/v1/${stem}.pb.cc ${LDEM_PROTO_OUT}/ldem/v1/${stem}.pb.h)
  set(grpc_args)
  if(stem STREQUAL "service")
    list(APPEND outputs ${LDEM_PROTO_OUT}/ldem/v1/${stem}.grpc.pb.cc ${LDEM_PROTO_OUT}/ldem/v1/${stem}.grpc.pb.h)
    set(grpc_args --grpc_out=${LDEM_PROTO_OUT} --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>)
  endif()
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND protobuf::protoc --proto_path=${CMAKE_CURRENT_SOURCE_DIR} --cpp_out=${LDEM_PROTO_OUT} ${grpc_args} ${proto}
    DEPENDS ${proto} protobuf::protoc gRPC::grpc_cpp_plugin
    COMMENT "protoc ${stem}.proto")
  list(FILTER outputs INCLUDE REGEX "\\.cc$")
  list(APPEND LDEM_SERVICE_PROTO_SRCS ${outputs})
endforeach()
add_library(ldem_service_proto STATIC ${LDEM_SERVICE_PROTO_SRCS})
target_link_libraries(ldem_service_proto PUBLIC ldem_proto gRPC::grpc++)
target_compile_options(ldem_service_proto PRIVATE -w)
