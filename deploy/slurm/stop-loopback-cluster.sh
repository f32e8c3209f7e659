#!/bin/bash
# SPDX-License-Identifier: Apache-2.0
# Stops what deploy/slurm/start-loopback-cluster.sh DIR started (slurmd,
# slurmctld, munged, by their pid files in DIR) and removes DIR.
#
#   deploy/slurm/stop-loopback-cluster.sh [DIR]    # DIR default /tmp/ldem-slurm
set -euo pipefail

dir=$(realpath -m "${1:-/tmp/ldem-slurm}")
stop() {  # stop <pid file>: SIGTERM, then wait up to 10 s for the process to go
  local pid
  [[ -s "$1" ]] || return 0
  pid=$(cat "$1")
  kill "$pid" 2>/dev/null || return 0
  for _ in $(seq 1 100); do
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.1
  done
  echo "pid $pid (from $1) did not stop in 10 s" >&2
}
# Jobs first: their slurmstepd processes would outlive slurmd.
if [[ -s "$dir/slurm.conf" ]] && SLURM_CONF="$dir/slurm.conf" scontrol ping 2>/dev/null | grep -q UP; then
  SLURM_CONF="$dir/slurm.conf" scancel --quiet --user="$(id -un)" || true
  sleep 1
fi
stop "$dir/d/slurmd.pid"
stop "$dir/ctld/slurmctld.pid"
stop "$dir/munge/munged.pid"
rm -rf "$dir"
echo "slurm on 127.0.0.1 stopped; $dir removed"
