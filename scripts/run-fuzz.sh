#!/usr/bin/env bash
# Builds the libFuzzer targets (the `fuzz` preset: clang, ASan + UBSan) and
# runs each for a bounded time from its corpus in tests/fuzz/corpus/<target>.
# A crash, leak, timeout or sanitizer report fails the script, with the input
# kept in tests/fuzz/crashes/ (commit it beside a fix: it is then a seed).
#   scripts/run-fuzz.sh            # 45 s per target (what CI runs)
#   scripts/run-fuzz.sh 600        # longer, by hand
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-45}
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)" --target fuzz_scenario fuzz_framing
mkdir -p tests/fuzz/crashes
for target in scenario framing; do
  # New inputs go to a scratch directory (the first one given), so that a run
  # leaves the committed corpus as it was.
  scratch=$(mktemp -d)
  echo "fuzz_${target}: ${seconds} s"
  if ! build/fuzz/tests/fuzz/fuzz_${target} -max_total_time="$seconds" -timeout=20 \
      -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1 \
      -artifact_prefix=tests/fuzz/crashes/${target}- "$scratch" tests/fuzz/corpus/${target} \
      > "$scratch.log" 2>&1; then
    tail -n 60 "$scratch.log"
    echo "fuzz_${target}: FAILED; the input is in tests/fuzz/crashes/" >&2
    rm -rf "$scratch" "$scratch.log"
    exit 1
  fi
  grep -E "^(INFO: Seed|stat::number_of_executed_units|stat::peak_rss_mb|#[0-9]+ +DONE)" "$scratch.log"
  echo "fuzz_${target}: $(find "$scratch" -type f | wc -l) new corpus inputs this run (not kept)"
  rm -rf "$scratch" "$scratch.log"
done
