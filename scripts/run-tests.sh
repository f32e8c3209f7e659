#!/usr/bin/env bash
# Every test: the release build's unit and validation tests (the paper-sized
# runs need an optimised build), then the unit tests again under
# AddressSanitizer + UndefinedBehaviorSanitizer, then the daemon's tests
# under ThreadSanitizer (only those: they are the multi-threaded code).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh release
ctest --preset release -j 2
scripts/build.sh asan
ASAN_OPTIONS=detect_leaks=1 ctest --preset asan -j 2
cmake --preset tsan >/dev/null
server_tests=(ldemd)
for t in tests/server/*_test.cpp; do server_tests+=("server_$(basename "$t" .cpp)"); done
cmake --build --preset tsan -j "$(nproc)" --target "${server_tests[@]}"
ctest --test-dir build/tsan -L server --output-on-failure -j 2
