# ldemd: the job daemon. ldem_server holds everything but main(), so that the
# server tests can link the pieces.
file(GLOB LDEM_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM LDEM_SERVER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(ldem_server STATIC ${LDEM_SERVER_SOURCES})
target_include_directories(ldem_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ldem_server
  PUBLIC ldem_core ldem_service_proto gRPC::grpc++ gRPC::grpc++_reflection
         prometheus-cpp::pull SQLite::SQLite3 OpenSSL::Crypto PkgConfig::SYSTEMD)

add_executable(ldemd main.cpp)
target_link_libraries(ldemd PRIVATE ldem_server CLI11::CLI11)
install(TARGETS ldemd)
