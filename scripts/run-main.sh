#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the paper's
# Simulation 1 end to end through the daemon and the CLI on the embedded
# default: ldemd on a free loopback port with a temporary data directory,
# `ldemctl submit --watch --fetch`, writing results/sim1.h5 (its SHA-256
# checked against the daemon's), then the daemon stopped cleanly.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh release
bin=build/release
ldemctl=$bin/client/ldemctl
mkdir -p results
data=$(mktemp -d results/ldemd-data.XXXXXX)
# A throwaway daemon: its workers stop with it (the data directory goes too).
"$bin/server/ldemd" --listen 127.0.0.1:0 --data-dir "$data" --log-level warn --stop-workers-on-shutdown &
daemon=$!
stop_daemon() {
  kill -TERM "$daemon" 2>/dev/null && wait "$daemon" 2>/dev/null || true
  rm -rf "$data"
}
trap stop_daemon EXIT
for _ in $(seq 300); do
  [ -s "$data/ldemd.port" ] && break
  kill -0 "$daemon" 2>/dev/null || { echo "run-main: ldemd did not start" >&2; exit 1; }
  sleep 0.1
done
export LDEM_SERVER="127.0.0.1:$(cat "$data/ldemd.port")"
"$ldemctl" validate --remote examples/sim1.textproto
"$ldemctl" submit examples/sim1.textproto --label example=sim1 --watch --fetch results/sim1.h5
echo "Result: results/sim1.h5 (layout: docs/results.md). Receiver A's history:"
echo "  h5dump -d /probes/A/displacement results/sim1.h5 | head"
