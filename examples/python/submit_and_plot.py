#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
#
# Sample runs:
#   PYTHONPATH=build/release/python examples/python/submit_and_plot.py examples/sim1.textproto
#   PYTHONPATH=build/release/python examples/python/submit_and_plot.py \
#       examples/sim1.textproto --server 127.0.0.1:50551 --out results/ --probe A
#
# Description: drives ldemd with the `ldem` package (python/README.md):
# submits a scenario, follows the job with a progress display (resuming by
# itself if the connection drops), fetches the HDF5 result (checked against
# the server's SHA-256), and plots a receiver's displacement history and the
# energy balance into a PNG next to the result. The server address and token
# come from --server / --token-file, else LDEM_SERVER / LDEM_TOKEN, else the
# config file, as for ldemctl.
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402

import ldem  # noqa: E402


def parse_args():
    p = argparse.ArgumentParser(description="Submit, watch, fetch and plot a run.")
    p.add_argument("scenario", help="scenario file (.textproto or .json)")
    p.add_argument("--server", help="host:port of ldemd (else LDEM_SERVER, the config file)")
    p.add_argument("--token-file", help="file holding the bearer token (else LDEM_TOKEN)")
    p.add_argument("--out", default=".", help="directory for the result file and the PNG")
    p.add_argument("--probe", help="receiver to plot (default: the first probe)")
    return p.parse_args()


def plot(res, probe, png_path):
    """The receiver's history and the energy balance, as xarray objects."""
    r = res.probe(probe or res.probes[0])
    x, y, z = r.attrs["position"]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(10.5, 7.5), sharex=True,
                                      constrained_layout=True)
    for component, label in (("x", "$u_x$ (horizontal)"), ("z", "$u_z$ (vertical)")):
        top.plot(r.time, 1e3 * r.displacement.sel(component=component), lw=1.2, label=label)
    top.axhline(0, color="0.6", lw=0.6)
    top.set(ylabel="displacement (mm)",
            title=f"{res.name}: receiver {r.attrs['probe']} at ({x:.2f}, {y:.2f}, {z:.2f}) m")
    top.legend(loc="upper left", bbox_to_anchor=(1.01, 1), frameon=False)
    top.grid(alpha=0.3)

    e = res.energy()
    for key, label, style in (("external_work", "external work $W$", "k-"),
                              ("kinetic", "kinetic $K$", "C0-"),
                              ("elastic", "elastic $U$", "C1-"),
                              ("damping", "dissipated by damping $D$", "C2-"),
                              ("absorbed", "absorbed by the boundaries $A$", "C3-")):
        bottom.plot(e.time, e[key], style, lw=1.2, label=label)
    stored = e.kinetic + e.elastic + e.damping + e.absorbed + e.fracture
    bottom.plot(e.time, stored, "k:", lw=1.5, label="$K + U + D + A + F$")
    worst = float(abs(e.residual).max() / max(float(abs(e.external_work).max()), 1e-300))
    bottom.set(xlabel="time $t$ (s)", ylabel="energy (J)",
               title=f"energy balance: max |W - (K + U + D + A + F)| = {worst:.1e} of the work")
    bottom.legend(loc="upper left", bbox_to_anchor=(1.01, 1), frameon=False)
    bottom.grid(alpha=0.3)
    fig.savefig(png_path, dpi=130)
    print(f"wrote {png_path}")


def main():
    args = parse_args()
    client = ldem.Client(args.server, token_file=args.token_file)
    try:
        job = client.submit(args.scenario, labels={"client": "python-example"})
    except ldem.ScenarioInvalid as e:
        print(f"error: {e}", file=sys.stderr)
        return 3
    print(f"submitted {args.scenario} as job {job.id}")
    try:
        job.wait(progress=True)
    except (ldem.JobFailed, ldem.JobCancelled) as e:
        print(f"error: {e}", file=sys.stderr)
        return 5 if isinstance(e, ldem.JobFailed) else 6
    print(f"job {job.id} {job.state}")
    res = job.fetch(args.out + "/")
    print(f"wrote {res.path} ({res.download.size_bytes / 2**20:.1f} MiB, SHA-256 verified)")
    plot(res, args.probe, os.path.splitext(res.path)[0] + ".png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
