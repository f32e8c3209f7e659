# ldemctl: the command line. Only `run` and `validate` (local) exist so far.
file(GLOB_RECURSE LDEM_CLIENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(ldemctl ${LDEM_CLIENT_SOURCES})
target_include_directories(ldemctl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ldemctl PRIVATE ldem_core CLI11::CLI11)
install(TARGETS ldemctl)
