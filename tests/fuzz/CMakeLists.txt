# libFuzzer targets (clang, the `fuzz` preset: LDEM_SANITIZE=fuzzer builds
# everything with -fsanitize=fuzzer-no-link,address,undefined). Run by
# scripts/run-fuzz.sh; corpus in corpus/<target>/, crash inputs in crashes/.
add_executable(fuzz_scenario scenario_fuzzer.cpp)
target_link_libraries(fuzz_scenario PRIVATE ldem_core)

# The framing alone, not the whole daemon library.
add_executable(fuzz_framing framing_fuzzer.cpp ${PROJECT_SOURCE_DIR}/server/framing.cpp)
target_include_directories(fuzz_framing PRIVATE ${PROJECT_SOURCE_DIR}/server)
target_link_libraries(fuzz_framing PRIVATE ldem_service_proto)

foreach(target fuzz_scenario fuzz_framing)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
