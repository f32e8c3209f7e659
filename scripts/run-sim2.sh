#!/usr/bin/env bash
# Simulation 2 of the paper: the four barrier runs and the open trench, then
# the reduction ratio r_uz (Eq. 20) tables in results/ (CSV and JSON).
set -euo pipefail
cd "$(dirname "$0")/.."
ldemctl=build/release/client/ldemctl
[ -x "$ldemctl" ] || scripts/build.sh release
mkdir -p results
for run in sim2_baseline sim2_barrier sim2_baseline_damped sim2_barrier_damped sim2_trench; do
  "$ldemctl" run "examples/$run.textproto" --out "results/$run.h5"
done
compare() {  # name baseline other
  "$ldemctl" compare "results/$2.h5" "results/$3.h5" --line surface --origin 25.0 \
    --csv "results/$1.csv" --json "results/$1.json"
}
compare r_uz_undamped sim2_baseline sim2_barrier
compare r_uz_damped sim2_baseline_damped sim2_barrier_damped
compare r_uz_trench sim2_baseline sim2_trench
echo "Tables: results/r_uz_undamped.csv, results/r_uz_damped.csv, results/r_uz_trench.csv"
