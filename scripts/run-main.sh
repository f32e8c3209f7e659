#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the paper's
# Simulation 1 end to end with ldemctl, writing results/sim1.h5.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh release
ldemctl=build/release/client/ldemctl
mkdir -p results
"$ldemctl" validate examples/sim1.textproto
"$ldemctl" run examples/sim1.textproto -o results/sim1.h5
echo "Result: results/sim1.h5 (layout: docs/results.md). Receiver A's history:"
echo "  h5dump -d /probes/A/displacement results/sim1.h5 | head"
