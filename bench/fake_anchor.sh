#!/bin/sh
# A stand-in for the anchor kernel in the bench_anchor_records test: its two
# lines that ldem_bench reads, with a fixed rate (the ratio is then the core's
# own rate over 1e6).
echo "allocated 1.0 MB = 137.0 bytes/node (stand-in)"
echo "RESULT variant=nonlinear threads=${OMP_NUM_THREADS:-1} median_time=1 s ms_per_step=1 bar_updates_per_s=1.0000e+06 ns_per_bar=1000"
