#!/usr/bin/env bash
# Every test: the release build's unit and validation tests (the paper-sized
# runs need an optimised build), then the unit tests again under
# AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh release
ctest --preset release -j 2
scripts/build.sh asan
ASAN_OPTIONS=detect_leaks=1 ctest --preset asan -j 2
