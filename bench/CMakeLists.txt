# ldem_bench: prints speed and memory figures; never a test that fails on time.
add_executable(ldem_bench ldem_bench.cpp)
target_link_libraries(ldem_bench PRIVATE ldem_core)
target_compile_definitions(ldem_bench PRIVATE LDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
