# ldem_bench: prints speed and memory figures; never a test that fails on time.
add_executable(ldem_bench ldem_bench.cpp reference_kernel.cpp)
target_link_libraries(ldem_bench PRIVATE ldem_core OpenMP::OpenMP_CXX)
target_compile_definitions(ldem_bench PRIVATE LDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The smoke run on a tiny lattice, so that the benchmark never rots (no timing is checked).
add_test(NAME bench_smoke COMMAND ldem_bench --quick --json)
set_tests_properties(bench_smoke PROPERTIES LABELS "unit;bench")
# --help prints the usage and an unknown option is refused with it, neither runs a case.
add_test(NAME bench_help COMMAND ldem_bench --help)
add_test(NAME bench_unknown_option COMMAND ldem_bench --quik)
set_tests_properties(bench_help PROPERTIES LABELS "unit;bench"
                     PASS_REGULAR_EXPRESSION "^usage: ldem_bench \\[--quick\\]"
                     FAIL_REGULAR_EXPRESSION "bar_updates_per_second")
set_tests_properties(bench_unknown_option PROPERTIES LABELS "unit;bench"
                     PASS_REGULAR_EXPRESSION "error: --quik: unknown option or missing value"
                     FAIL_REGULAR_EXPRESSION "bar_updates_per_second")

# checkpoint_bench: checkpoint size, write and resume time of a scenario (Simulation 1 by default).
add_executable(checkpoint_bench checkpoint_bench.cpp)
target_link_libraries(checkpoint_bench PRIVATE ldem_core CLI11::CLI11)
target_compile_definitions(checkpoint_bench PRIVATE LDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The speed anchor (../shared/bench/anchor_kernel.cpp, not part of the project) built beside
# the benchmark where the workplace has it, with the flags its README gives:
#   build/release/bench/ldem_bench --anchor build/release/bench/anchor_kernel
set(LDEM_ANCHOR_SOURCE "${PROJECT_SOURCE_DIR}/../shared/bench/anchor_kernel.cpp"
    CACHE FILEPATH "The anchor kernel's source, built as bench/anchor_kernel if it exists")
if(EXISTS "${LDEM_ANCHOR_SOURCE}")
  add_executable(anchor_kernel "${LDEM_ANCHOR_SOURCE}")
  target_compile_options(anchor_kernel PRIVATE -O3 -march=native -fno-math-errno)
  target_link_libraries(anchor_kernel PRIVATE OpenMP::OpenMP_CXX)
endif()
# --anchor with a stand-in that prints the anchor's two lines: the records and ratios appear.
add_test(NAME bench_anchor_records
         COMMAND ldem_bench --quick --filter tiny/elastic --anchor ${CMAKE_CURRENT_SOURCE_DIR}/fake_anchor.sh)
set_tests_properties(bench_anchor_records PROPERTIES LABELS "unit;bench"
                     PASS_REGULAR_EXPRESSION "\"variant\": \"elastic-nonlinear\", \"threads\": 1, \"ratio_to_anchor\": [0-9]")
