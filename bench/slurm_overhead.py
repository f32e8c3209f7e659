#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""sbatch-to-running overhead of many tiny Slurm jobs, as executor "slurm"
pays it once per job attempt: each job is submitted the way ldemd submits
(sbatch --parsable --hold --no-requeue, then scontrol release) and runs a
script that only writes the time it started. Per job: seconds from the
sbatch call to that start; for the run: jobs started per second.

Sample runs (a cluster in SLURM_CONF, e.g. deploy/slurm/start-loopback-cluster.sh):
  SLURM_CONF=/tmp/ldem-slurm/slurm.conf bench/slurm_overhead.py --jobs 100

It prints one JSON record. It is not a test: nothing fails on a time.
"""
import argparse
import json
import os
import statistics
import subprocess
import shutil
import tempfile
import time

SCRIPT = '#!/bin/sh\ndate +%s.%N > "$1.tmp" && mv "$1.tmp" "$1"\n'


def percentile(values, p):
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(p / 100 * len(ordered)))]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--jobs", type=int, default=100, help="tiny jobs to submit [100]")
    parser.add_argument("--timeout", type=float, default=600, help="seconds to wait for all")
    args = parser.parse_args()
    work = tempfile.mkdtemp(prefix="ldem-slurm-bench-")
    script = os.path.join(work, "start.sh")
    with open(script, "w", encoding="utf-8") as f:
        f.write(SCRIPT)
    os.chmod(script, 0o755)

    submitted, submit_seconds = {}, []
    began = time.time()
    for i in range(args.jobs):
        marker = os.path.join(work, f"started.{i}")
        t0 = time.time()
        out = subprocess.run(["sbatch", "--parsable", "--hold", "--no-requeue",
                              f"--job-name=ldem-bench-{i}", "--output=/dev/null",
                              f"--chdir={work}", script, marker],
                             capture_output=True, text=True, check=True).stdout
        job = out.strip().split(";")[0]
        subprocess.run(["scontrol", "release", job], capture_output=True, check=True)
        submit_seconds.append(time.time() - t0)
        submitted[marker] = t0
    deadline = time.monotonic() + args.timeout
    overheads = {}
    while len(overheads) < len(submitted) and time.monotonic() < deadline:
        for marker, t0 in submitted.items():
            if marker not in overheads and os.path.exists(marker):
                with open(marker, encoding="utf-8") as f:
                    overheads[marker] = float(f.read()) - t0
        time.sleep(0.05)
    last_start = max(submitted[m] + o for m, o in overheads.items())
    values = list(overheads.values())
    print(json.dumps({
        "figure": "sbatch_to_running",
        "jobs": args.jobs,
        "started": len(values),
        "median_s": round(statistics.median(values), 3),
        "p95_s": round(percentile(values, 95), 3),
        "max_s": round(max(values), 3),
        "sbatch_and_release_median_s": round(statistics.median(submit_seconds), 3),
        "jobs_started_per_s": round(len(values) / (last_start - began), 2),
        "wall_s": round(last_start - began, 1),
    }))
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
