#!/bin/bash
# SPDX-License-Identifier: Apache-2.0
# Starts a one-node Slurm cluster (Debian 12's slurm-wlm 22.05) on 127.0.0.1
# for ldemd's `executor: "slurm"`: munged, slurmctld and slurmd run as root
# without systemd, their state, logs and config under one directory.
#
#   deploy/slurm/start-loopback-cluster.sh [DIR]    # DIR default /tmp/ldem-slurm
#   deploy/slurm/stop-loopback-cluster.sh [DIR]
#
# Then: SLURM_CONF=DIR/slurm.conf sinfo; ldemd --config (see docs/slurm.md).
# Idempotent: daemons already running are kept and reconfigured. One such
# cluster per machine: it uses the ports 6817 and 6818 of 127.0.0.1.
#
# For an existing cluster none of this is needed: ldemd only runs sbatch,
# squeue, scontrol and scancel, as a user who may submit to the partition,
# on a host whose slurm.conf and munge key are the cluster's. The lines
# marked LOOPBACK are what a real cluster sets differently.
set -euo pipefail

dir=$(realpath -m "${1:-/tmp/ldem-slurm}")
started=$(date +%s.%N)

# 1. Packages (Debian 12): slurmctld and slurmd come with slurm-wlm.
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends slurm-wlm munge
fi

mkdir -p "$dir"/{ctld,d,log,munge}
chmod 700 "$dir/munge"
export SLURM_CONF="$dir/slurm.conf"

# 2. Munge: every host of a cluster shares one key (LOOPBACK: made here; a
# real cluster copies /etc/munge/munge.key from its controller).
munge_socket="$dir/munge/munge.socket"
if [[ ! -s "$dir/munge/munge.key" ]]; then
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$dir/munge/munge.key"
fi
if ! munge -n -S "$munge_socket" >/dev/null 2>&1; then
  # --force: munged refuses a key directory it does not own, and root runs it here.
  munged --force --key-file="$dir/munge/munge.key" --socket="$munge_socket" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/log/munged.log" \
    --seed-file="$dir/munge/munge.seed"
fi

# 3. slurm.conf for this machine.
cpus=$(nproc)
# 90 % of the memory, in MiB: slurmd refuses a node configured with more than it has.
memory_mb=$(($(awk '/^MemTotal:/ {print $2}' /proc/meminfo) * 9 / 10240))
cat >"$SLURM_CONF" <<CONF
# Written by deploy/slurm/start-loopback-cluster.sh
ClusterName=ldem-loopback
# LOOPBACK: the controller and the one node are this host, on 127.0.0.1 only.
SlurmctldHost=localhost(127.0.0.1)
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory_mb State=UNKNOWN
# LOOPBACK: up to 4 jobs share each core, so that a test's 4 jobs run at
# once on a 2-core machine; a real partition gives each job its own cores.
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP OverSubscribe=FORCE:4
SlurmctldPort=6817
SlurmdPort=6818
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$munge_socket
# LOOPBACK: root runs everything (a container has no slurm user services);
# a real cluster runs slurmctld as SlurmUser=slurm.
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/ctld
SlurmdSpoolDir=$dir/d
SlurmctldPidFile=$dir/ctld/slurmctld.pid
SlurmdPidFile=$dir/d/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
# LOOPBACK: no cgroups in a container; a real cluster uses proctrack/cgroup
# and task/cgroup,task/affinity to confine each job to its CPUs and memory.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
# A node that was down comes back by itself when its slurmd registers.
ReturnToService=2
# LOOPBACK: no slurmdbd. Without accounting ldemd reads job states from
# squeue and scontrol (finished jobs stay there MinJobAge seconds).
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MinJobAge=300
# Schedule a batch job as soon as it is submitted or resources free up
# (the default waits up to 3 s to batch submissions together).
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0
MpiDefault=none
CONF

# 4. The daemons, each daemonised, each only if not running already.
if scontrol ping 2>/dev/null | grep -q UP; then
  scontrol reconfigure  # already running: take the config just written
else
  slurmctld -i  # -i: start even when the state files of an earlier run are damaged
fi
if ! pgrep -F "$dir/d/slurmd.pid" slurmd >/dev/null 2>&1; then
  slurmd
fi

# 5. Ready when the node is idle (or already busy with jobs).
for _ in $(seq 1 120); do
  state=$(sinfo -h -n localhost -o %T 2>/dev/null || true)
  if [[ "$state" == idle* || "$state" == mixed* || "$state" == allocated* ]]; then
    printf 'slurm on 127.0.0.1 ready in %.1f s: SLURM_CONF=%s (node %s)\n' \
      "$(echo "$(date +%s.%N) - $started" | bc)" "$SLURM_CONF" "$state"
    exit 0
  fi
  sleep 0.5
done
echo "slurm did not become ready in 60 s; see $dir/log/" >&2
tail -n 20 "$dir"/log/*.log >&2
exit 1
