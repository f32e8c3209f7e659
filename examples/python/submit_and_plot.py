#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
#
# Sample runs:
#   PYTHONPATH=build/release/python examples/python/submit_and_plot.py examples/sim1.textproto
#   PYTHONPATH=build/release/python examples/python/submit_and_plot.py \
#       examples/sim1.textproto --server 127.0.0.1:50551 --out results/ --probe A
#
# Description: drives ldemd from Python with the stubs generated from proto/
# (python/README.md): submits a scenario, follows the job's WatchJob stream
# (resuming with from_sequence if the connection drops), fetches the HDF5
# result (checked against the server's SHA-256), and plots a receiver's
# displacement history and the energy balance with h5py and matplotlib into
# a PNG next to the result. The server address and token come from --server /
# --token-file, else LDEM_SERVER / LDEM_TOKEN, as for ldemctl.
import argparse
import hashlib
import os
import sys
import time
import uuid

import grpc
import h5py
import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402
from google.protobuf import json_format, text_format  # noqa: E402

from ldem.v1 import scenario_pb2, service_pb2, service_pb2_grpc  # noqa: E402

STATE = service_pb2.Job.State


def parse_args():
    p = argparse.ArgumentParser(description=__doc__ or "Submit, watch, fetch and plot a run.")
    p.add_argument("scenario", help="scenario file (.textproto or .json)")
    p.add_argument("--server", default=os.environ.get("LDEM_SERVER", "127.0.0.1:50551"))
    p.add_argument("--token-file", help="file holding the bearer token (else LDEM_TOKEN)")
    p.add_argument("--out", default=".", help="directory for the result file and the PNG")
    p.add_argument("--probe", help="receiver to plot (default: the first probe)")
    return p.parse_args()


def read_scenario(path):
    """1. The scenario, parsed here: a syntax error names the line and column."""
    scenario = scenario_pb2.Scenario()
    with open(path, encoding="utf-8") as f:
        text = f.read()
    if path.endswith(".json"):
        json_format.Parse(text, scenario)
    else:
        text_format.Parse(text, scenario)
    return scenario


def call_metadata(token_file):
    token = os.environ.get("LDEM_TOKEN", "")
    if token_file:
        with open(token_file, encoding="utf-8") as f:
            token = f.read().strip()
    return [("authorization", "Bearer " + token)] if token else []


def print_problems(error):
    """The daemon puts the validator's report in binary trailing metadata."""
    for key, value in error.trailing_metadata() or ():
        if key == "ldem-validation-report-bin":
            report = service_pb2.ValidationReport.FromString(value)
            for problem in report.problems:
                print(f"  {problem.field}: {problem.reason}", file=sys.stderr)


def submit(stub, scenario, metadata):
    """2. SubmitJob; the request id makes a retried submit return the same job."""
    request = service_pb2.SubmitJobRequest(
        scenario=scenario, request_id=str(uuid.uuid4()), labels={"client": "python-example"}
    )
    try:
        return stub.SubmitJob(request, metadata=metadata, timeout=30)
    except grpc.RpcError as e:
        print(f"error: {e.code().name}: {e.details()}", file=sys.stderr)
        print_problems(e)
        sys.exit(3 if e.code() == grpc.StatusCode.INVALID_ARGUMENT else 1)


def watch(stub, job_id, metadata):
    """3. WatchJob to the Outcome, resuming after the last event on a dropped stream."""
    next_sequence, delay = 1, 0.25
    while True:
        try:
            request = service_pb2.WatchJobRequest(job_id=job_id, from_sequence=next_sequence)
            for event in stub.WatchJob(request, metadata=metadata):
                next_sequence, delay = event.sequence + 1, 0.25
                kind = event.WhichOneof("kind")
                if kind == "state_change":
                    change = event.state_change
                    print(f"job {job_id}: {STATE.Name(change.state)} (attempt {change.attempt})")
                elif kind == "progress" and event.progress.fraction > 0:
                    p = event.progress
                    print(f"  {100 * p.fraction:5.1f}%  t = {p.time:.4g} s of {p.end_time:.4g} s"
                          f"  ETA {p.eta_seconds:.1f} s")
                elif kind == "warning":
                    print(f"  warning: {event.warning}")
                elif kind == "outcome":
                    return event.outcome
        except grpc.RpcError as e:
            if e.code() != grpc.StatusCode.UNAVAILABLE:
                raise
            print(f"  connection lost ({e.code().name}); resuming at event {next_sequence}")
            time.sleep(delay)
            delay = min(2 * delay, 5.0)


def fetch(stub, job, directory, metadata):
    """4. FetchResult into a .partial file, SHA-256 checked, renamed when complete."""
    os.makedirs(directory, exist_ok=True)
    path = os.path.join(directory, f"{job.scenario_name or job.job_id}.h5")
    partial = path + ".partial"
    digest = hashlib.sha256()
    with open(partial, "wb") as f:
        request = service_pb2.FetchResultRequest(job_id=job.job_id, offset=0)
        for chunk in stub.FetchResult(request, metadata=metadata):
            f.write(chunk.data)
            digest.update(chunk.data)
            expected = chunk.sha256
        f.flush()
        os.fsync(f.fileno())
    if digest.hexdigest() != expected:
        os.remove(partial)
        sys.exit(f"error: SHA-256 mismatch for {path}")
    os.replace(partial, path)
    print(f"wrote {path} ({os.path.getsize(path) / 2**20:.1f} MiB, SHA-256 verified)")
    return path


def plot(result_path, probe, png_path):
    """5. The receiver's history and the energy balance, from the HDF5 file."""
    with h5py.File(result_path, "r") as f:
        name = f.attrs["scenario_name"]
        probes = f["probes"]
        probe = probe or sorted(probes.keys())[0]
        r = probes[probe]
        t, u = r["time"][:], r["displacement"][:]
        x, y, z = r.attrs["position"]
        e = f["energy"]
        energy = {k: e[k][:] for k in ("time", "kinetic", "elastic", "damping", "absorbed",
                                        "external_work", "residual")}

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(10.5, 7.5), sharex=True,
                                   constrained_layout=True)
    scale = 1e3  # m -> mm
    for component, label, style in ((0, "$u_x$ (horizontal)", "-"), (2, "$u_z$ (vertical)", "-")):
        top.plot(t, scale * u[:, component], style, lw=1.2, label=label)
    top.axhline(0, color="0.6", lw=0.6)
    top.set(ylabel="displacement (mm)",
            title=f"{name}: receiver {probe} at ({x:.2f}, {y:.2f}, {z:.2f}) m")
    top.legend(loc="upper left", bbox_to_anchor=(1.01, 1), frameon=False)
    top.grid(alpha=0.3)

    te = energy["time"]
    for key, label, style in (("external_work", "external work $W$", "k-"),
                              ("kinetic", "kinetic $K$", "C0-"),
                              ("elastic", "elastic $U$", "C1-"),
                              ("damping", "dissipated by damping $D$", "C2-"),
                              ("absorbed", "absorbed by the boundaries $A$", "C3-")):
        bottom.plot(te, energy[key], style, lw=1.2, label=label)
    stored = energy["kinetic"] + energy["elastic"] + energy["damping"] + energy["absorbed"]
    bottom.plot(te, stored, "k:", lw=1.5, label="$K + U + D + A$")
    work = max(abs(energy["external_work"]).max(), 1e-300)
    worst = abs(energy["residual"]).max() / work
    bottom.set(xlabel="time $t$ (s)", ylabel="energy (J)",
               title=f"energy balance: max |W - (K + U + D + A)| = {worst:.1e} of the work")
    bottom.legend(loc="upper left", bbox_to_anchor=(1.01, 1), frameon=False)
    bottom.grid(alpha=0.3)
    fig.savefig(png_path, dpi=130)
    print(f"wrote {png_path}")


def main():
    args = parse_args()
    scenario = read_scenario(args.scenario)
    metadata = call_metadata(args.token_file)
    with grpc.insecure_channel(args.server, options=[
            ("grpc.max_receive_message_length", 64 << 20)]) as channel:
        stub = service_pb2_grpc.JobServiceStub(channel)
        job = submit(stub, scenario, metadata)
        print(f"submitted {args.scenario} as job {job.job_id}")
        outcome = watch(stub, job.job_id, metadata)
        if outcome.state != STATE.SUCCEEDED:
            reason = f": {outcome.failure.reason}: {outcome.failure.message}" \
                if outcome.state == STATE.FAILED else ""
            print(f"job {job.job_id} {STATE.Name(outcome.state)}{reason}", file=sys.stderr)
            return 5 if outcome.state == STATE.FAILED else 6
        job = stub.GetJob(service_pb2.GetJobRequest(job_id=job.job_id), metadata=metadata,
                          timeout=30)
        result = fetch(stub, job, args.out, metadata)
    plot(result, args.probe, os.path.splitext(result)[0] + ".png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
