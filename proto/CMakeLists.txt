# The one schema, compiled to C++ into the ldem_proto library.
set(LDEM_PROTO_FILES ${CMAKE_CURRENT_SOURCE_DIR}/ldem/v1/scenario.proto)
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
