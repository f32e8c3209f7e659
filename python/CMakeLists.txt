# Python stubs of the schema (proto/) for scripts that talk to ldemd, such as
# examples/python/: generated at build time with protoc and Debian's gRPC
# Python plugin into <build>/python (put it on PYTHONPATH). Nothing generated
# is committed.
find_program(LDEM_GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)
set(LDEM_PYTHON_OUT ${CMAKE_CURRENT_BINARY_DIR})
set(LDEM_PYTHON_PROTOS ldem/v1/scenario.proto ldem/v1/service.proto)
set(LDEM_PYTHON_STUBS
  ${LDEM_PYTHON_OUT}/ldem/v1/scenario_pb2.py
  ${LDEM_PYTHON_OUT}/ldem/v1/scenario_pb2_grpc.py
  ${LDEM_PYTHON_OUT}/ldem/v1/service_pb2.py
  ${LDEM_PYTHON_OUT}/ldem/v1/service_pb2_grpc.py)
add_custom_command(
  OUTPUT ${LDEM_PYTHON_STUBS}
  COMMAND protobuf::protoc --proto_path=${PROJECT_SOURCE_DIR}/proto
          --python_out=${LDEM_PYTHON_OUT} --grpc_python_out=${LDEM_PYTHON_OUT}
          --plugin=protoc-gen-grpc_python=${LDEM_GRPC_PYTHON_PLUGIN} ${LDEM_PYTHON_PROTOS}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/proto
  DEPENDS ${PROJECT_SOURCE_DIR}/proto/ldem/v1/scenario.proto
          ${PROJECT_SOURCE_DIR}/proto/ldem/v1/service.proto protobuf::protoc
  COMMENT "protoc --python_out --grpc_python_out (ldem.v1)")
add_custom_target(ldem_python_stubs ALL DEPENDS ${LDEM_PYTHON_STUBS})
