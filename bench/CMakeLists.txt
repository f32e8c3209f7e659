# ldem_bench: prints speed and memory figures; never a test that fails on time.
add_executable(ldem_bench ldem_bench.cpp reference_kernel.cpp)
target_link_libraries(ldem_bench PRIVATE ldem_core OpenMP::OpenMP_CXX)
target_compile_definitions(ldem_bench PRIVATE LDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The smoke run on a tiny lattice, so that the benchmark never rots (no timing is checked).
add_test(NAME bench_smoke COMMAND ldem_bench --quick --json)
set_tests_properties(bench_smoke PROPERTIES LABELS "unit;bench")

# checkpoint_bench: checkpoint size, write and resume time of a scenario (Simulation 1 by default).
add_executable(checkpoint_bench checkpoint_bench.cpp)
target_link_libraries(checkpoint_bench PRIVATE ldem_core CLI11::CLI11)
target_compile_definitions(checkpoint_bench PRIVATE LDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
