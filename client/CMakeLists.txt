# ldemctl: the command line. Local commands drive ldem_core in-process; the
# remote ones talk to ldemd through the gRPC stubs of ldem_service_proto.
file(GLOB_RECURSE LDEM_CLIENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(ldemctl ${LDEM_CLIENT_SOURCES})
target_include_directories(ldemctl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# libmseed (Debian's libmseed-dev): miniSEED records for `ldemctl export`.
find_library(LIBMSEED mseed REQUIRED)
find_path(LIBMSEED_INCLUDE libmseed.h REQUIRED)
target_include_directories(ldemctl SYSTEM PRIVATE ${LIBMSEED_INCLUDE})
target_link_libraries(ldemctl PRIVATE ldem_core ldem_service_proto gRPC::grpc++ OpenSSL::Crypto
                                      CLI11::CLI11 ${LIBMSEED})
install(TARGETS ldemctl)

# The bash completion script, generated from the command tree (`ldemctl
# completion bash`), so that it always matches the binary.
set(LDEMCTL_COMPLETION ${CMAKE_CURRENT_BINARY_DIR}/ldemctl.bash)
add_custom_command(
  OUTPUT ${LDEMCTL_COMPLETION}
  COMMAND ldemctl completion bash > ${LDEMCTL_COMPLETION}
  DEPENDS ldemctl
  COMMENT "ldemctl completion bash")
add_custom_target(ldemctl_completion ALL DEPENDS ${LDEMCTL_COMPLETION})
install(FILES ${LDEMCTL_COMPLETION} DESTINATION share/bash-completion/completions RENAME ldemctl)
