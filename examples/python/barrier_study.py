#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
#
# Sample runs (a daemon must be listening: ldemd --data-dir /tmp/ldemd &):
#   PYTHONPATH=build/release/python examples/python/barrier_study.py --out results/study/
#   PYTHONPATH=build/release/python examples/python/barrier_study.py --full --server host:50551
#
# Description: the paper's Simulation 2 from Python, as a notebook would do
# it (the `# %%` cells open as a notebook in Jupyter with jupytext, VS Code or
# Spyder): load the baseline and the barrier scenarios, shrink them to a
# miniature that runs in seconds (unless --full), validate them on the
# daemon, submit both, wait with a progress display, fetch the results,
# compute the reduction ratio r_uz(x') with ldem.compare (the same table as
# `ldemctl compare`) and plot it against x'/lambda_min into r_uz.png.

# %% Settings
import argparse
import os

import matplotlib

matplotlib.use("Agg")  # no display needed; in Jupyter drop this line
import matplotlib.pyplot as plt  # noqa: E402

import ldem  # noqa: E402

EXAMPLES = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
parser = argparse.ArgumentParser(description="Simulation 2's reduction ratio through ldemd.")
parser.add_argument("--server", help="host:port of ldemd (else LDEM_SERVER, the config file)")
parser.add_argument("--out", default="results/barrier_study/", help="directory for the results")
parser.add_argument("--full", action="store_true",
                    help="the paper's full-size scenarios (minutes per run) instead of a miniature")
parser.add_argument("--depth", type=float, default=2.5,
                    help="barrier depth (m) of the miniature (the paper's is 5 m)")
args = parser.parse_args()

# %% The two scenarios: Simulation 2 without and with the barrier
baseline = ldem.load(os.path.join(EXAMPLES, "sim2_baseline.textproto"))
barrier = ldem.load(os.path.join(EXAMPLES, "sim2_barrier.textproto"))
origin = barrier.regions[0].box.min.x  # x' = 0 at the barrier's face: 25 m in the paper


def miniature(s, depth):
    """Simulation 2 at a fifth of its volume: 30 x 1.5 x 12 m, the barrier at
    x = 10 m, 0.15 s. Same ground, load, barrier material and line spacing."""
    s.name += "_mini"
    d = s.domain
    d.cells_x, d.cells_y, d.cells_z = 60, 3, 24
    d.origin.y = -0.75
    top = d.origin.z + d.cells_z * d.cell_size
    rect = s.excitations[0].pressure.rectangle
    rect.min.y, rect.max.y = -0.75, 0.75
    for r in s.regions:
        r.box.min.x, r.box.max.x = 10.0, 10.5
        r.box.min.y, r.box.max.y = -0.75, 0.75
        r.box.min.z, r.box.max.z = top - depth, top
    line = s.outputs.lines[0]
    line.start.x, line.end.x, line.count = 5.25, 29.75, 50
    line.start.z = line.end.z = top - 0.25
    s.time.end_time = 0.15
    return s


if not args.full:
    baseline, barrier = miniature(baseline, args.depth), miniature(barrier, args.depth)
    origin = 10.0

# %% Validate both on the daemon: nodes, steps, dt, lambda_min
client = ldem.Client(args.server)
for s in (baseline, barrier):
    report = client.validate(s).raise_if_invalid()
    d = report.derived
    print(f"{s.name}: {d['nodes']} nodes, {d['bars']} bars, {d['steps']} steps of "
          f"{d['dt']:.3g} s, lambda_min {d['lambda_min']:.3g} m")

# %% Submit both and wait for them
jobs = [client.submit(s, labels={"study": "barrier"}) for s in (baseline, barrier)]
for job in jobs:
    print(f"job {job.id}: {job.scenario_name}")
    job.wait(progress=True)

# %% Fetch the results
results = [job.fetch(args.out) for job in jobs]
for res in results:
    print(f"{res.path}: {res.download.size_bytes / 2**20:.1f} MiB, SHA-256 checked")

# %% The reduction ratio along the surface line (Eq. 20)
table = ldem.compare(results[0], results[1], line="surface", origin=origin)
print(table[["x_prime", "x_prime_over_lambda_min", "peak_baseline", "peak_barrier",
             "r_uz"]].to_string(index=False, float_format="%.4g"))
csv_path = os.path.join(args.out, "r_uz.csv")
table.to_csv(csv_path, index=False)

# %% The figure: r_uz against x'/lambda_min, and both peak profiles
fig, (ax, peaks) = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
ax.plot(table.x_prime_over_lambda_min, table.r_uz, "o-", ms=3)
ax.axhline(1.0, color="0.5", lw=0.8)
box = barrier.regions[0].box
ax.set(xlabel="$x'/\\lambda_{min}$", ylabel="$r_{uz}$",
       title=f"reduction ratio, barrier {box.max.z - box.min.z:g} m deep")
ax.grid(alpha=0.3)
for res, label in zip(results, ("without barrier", "with barrier")):
    peak = res.line("surface").peak("uz")
    peaks.plot(peak.x - origin, 1e3 * peak, label=label)
peaks.set(xlabel="$x'$ (m)", ylabel="max $|u_z|$ (mm)", title="peak vertical displacement")
peaks.legend()
peaks.grid(alpha=0.3)
png_path = os.path.join(args.out, "r_uz.png")
fig.savefig(png_path, dpi=130)
print(f"wrote {csv_path} and {png_path}")
