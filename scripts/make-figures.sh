#!/usr/bin/env bash
# Every figure of docs/figures.md from the example runs, in one command:
#   scripts/make-figures.sh [RESULTS_DIR [FIGURES_DIR]]   (default results/, results/figures/)
# Runs the examples whose result files are missing or older than their
# scenario (Simulation 1 and its S-wave variant, Simulation 2's barrier runs,
# and Section 4's damage runs when those examples exist), then
# scripts/ldem-plot all. LDEMCTL=path picks another ldemctl (default: the
# release build, built if missing). Nothing here is committed: results/ is
# ignored by git.
set -euo pipefail
cd "$(dirname "$0")/.."
results=${1:-results}
figures=${2:-$results/figures}
ldemctl=${LDEMCTL:-build/release/client/ldemctl}
if [ ! -x "$ldemctl" ]; then
  scripts/install-deps.sh
  scripts/build.sh release
fi
mkdir -p "$results" "$figures"
runs=(sim1 sim1_swave sim2_baseline sim2_barrier sim2_baseline_damped sim2_barrier_damped
      sec4_damaged sec4_undamaged)
for run in "${runs[@]}"; do
  scenario=examples/$run.textproto
  [ -f "$scenario" ] || continue
  if [ ! -f "$results/$run.h5" ] || [ "$scenario" -nt "$results/$run.h5" ]; then
    echo "make-figures: running $run"
    "$ldemctl" -q run "$scenario" -o "$results/$run.h5"
  fi
done
scripts/ldem-plot all "$results" "$figures"
echo "make-figures: figures in $figures (what each shows: docs/figures.md)"
