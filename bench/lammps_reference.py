#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
# Sample runs:
#   /usr/bin/python3 bench/lammps_reference.py            # one JSON record a line
#   /usr/bin/python3 bench/lammps_reference.py --json     # one JSON array of records
#   /usr/bin/python3 bench/lammps_reference.py --steps 400 --keep /tmp/lmp_sim1
#
# Description: the LAMMPS anchor of the speed figure (SPEC.md section 6). It
# writes the Simulation 1 lattice (240 x 5 x 48 cubic cells of L = 0.5 m, a
# body-centred cubic lattice: 128,454 nodes, 819,653 bars; SPEC.md section 2.1)
# as a LAMMPS data file with harmonic bonds, runs LAMMPS (Debian package
# `lammps`, binary `lmp`) with fix nve and no pair interactions, and prints
# records in the shape of bench/ldem_bench.cpp's: bar updates per second
# (bars x steps / LAMMPS "Loop time") and bytes per node (peak resident set of
# the LAMMPS processes, summed over MPI ranks, / nodes). 1 MPI rank, and 2 when
# mpirun works and the machine has 2 cores; always 1 OpenMP thread per rank.
#
# How LAMMPS is set up so that the bonds are what is timed:
#   - no pair style at all: no pair neighbour list is built; the "neighbour"
#     work is only the per-step displacement check, and the bond list is built
#     once at setup (the reported neighbor_builds is 0 in the timed runs);
#   - special_bonds lj/coul 0 1 1: LAMMPS skips the 1-3 and 1-4 special lists
#     (with 14 bonds a node they would be large and are useless without pairs);
#   - newton_bond on (the default): each bond is computed once per step;
#   - atoms written in spatial order (z, y, x) and atom sorting off (with no
#     pair cutoff LAMMPS could not pick a sort bin anyway);
#   - comm_modify cutoff above the longest bond, so that 2 ranks have the ghost
#     atoms their bonds need (LAMMPS warns otherwise);
#   - a small random initial velocity (1e-3 m/s) so that the bonds carry force;
#     timestep 5e-4 s, below the lattice's stability limit (about 6.4e-4 s).
import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

import numpy as np

NX, NY, NZ = 240, 5, 48
L = 0.5
E = 0.33e9
RHO = 1750.0
K_N = 0.4 * E * L  # longitudinal bar stiffness E*phi*L, nu = 0.25 (N/m)
K_D = 0.6 * E * L  # diagonal bar stiffness (4 delta / 3) E phi L (N/m)
DT = 5e-4
EXPECTED_NODES = 128454
EXPECTED_BARS = 819653


def build_lattice():
    """Nodes (positions, cell count per node) and bars (i, j, type), 0-based ids."""
    nx, ny, nz = NX, NY, NZ
    ncorner = (nx + 1) * (ny + 1) * (nz + 1)

    def corner(i, j, k):
        return i + (nx + 1) * (j + (ny + 1) * k)

    def centre(i, j, k):
        return ncorner + i + nx * (j + ny * k)

    ci, cj, ck = np.meshgrid(np.arange(nx + 1), np.arange(ny + 1), np.arange(nz + 1), indexing="ij")
    ei, ej, ek = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    pos = np.zeros((ncorner + nx * ny * nz, 3))
    cells = np.zeros(len(pos), dtype=np.int64)  # cells touching the node
    c_ids = corner(ci, cj, ck).ravel()
    pos[c_ids] = np.stack([ci.ravel(), cj.ravel(), ck.ravel()], axis=1) * L

    def touching(a, n):  # cells along one axis next to corner index a
        return np.where((a == 0) | (a == n), 1, 2)

    cells[c_ids] = (touching(ci, nx) * touching(cj, ny) * touching(ck, nz)).ravel()
    m_ids = centre(ei, ej, ek).ravel()
    pos[m_ids] = (np.stack([ei.ravel(), ej.ravel(), ek.ravel()], axis=1) + 0.5) * L
    cells[m_ids] = 8  # the centre node gets rho L^3 / 2 = 8 x rho L^3 / 16

    # Bond types: 1 diagonal k_d; 2 longitudinal k_n (centre bars, interior edges);
    # 3 edge bar on a face k_n / 2; 4 edge bar on a domain edge k_n / 4.
    bars = []
    # Diagonals: centre to the 8 corners of its cell.
    for di in (0, 1):
        for dj in (0, 1):
            for dk in (0, 1):
                a = centre(ei, ej, ek).ravel()
                b = corner(ei + di, ej + dj, ek + dk).ravel()
                bars.append(np.stack([a, b, np.full_like(a, 1)], axis=1))
    # Edge bars along x, y, z; stiffness share from the cells around the edge (1, 2 or 4).
    edge_type = {4: 2, 2: 3, 1: 4}
    for axis, (mx, my, mz) in enumerate([(nx, ny + 1, nz + 1), (nx + 1, ny, nz + 1), (nx + 1, ny + 1, nz)]):
        i, j, k = np.meshgrid(np.arange(mx), np.arange(my), np.arange(mz), indexing="ij")
        d = [0, 0, 0]
        d[axis] = 1
        a = corner(i, j, k).ravel()
        b = corner(i + d[0], j + d[1], k + d[2]).ravel()
        share = np.ones_like(i)
        for ax, (idx, n) in enumerate([(i, nx), (j, ny), (k, nz)]):
            if ax != axis:
                share = share * touching(idx, n)
        t = np.vectorize(edge_type.get)(share.ravel())
        bars.append(np.stack([a, b, t], axis=1))
    # Centre bars between face-adjacent cells.
    for axis, (mx, my, mz) in enumerate([(nx - 1, ny, nz), (nx, ny - 1, nz), (nx, ny, nz - 1)]):
        i, j, k = np.meshgrid(np.arange(mx), np.arange(my), np.arange(mz), indexing="ij")
        d = [0, 0, 0]
        d[axis] = 1
        a = centre(i, j, k).ravel()
        b = centre(i + d[0], j + d[1], k + d[2]).ravel()
        bars.append(np.stack([a, b, np.full_like(a, 2)], axis=1))
    bars = np.concatenate(bars)
    return pos, cells, bars


def write_inputs(directory, steps, repeat):
    pos, cells, bars = build_lattice()
    nodes, nbars = len(pos), len(bars)
    if nodes != EXPECTED_NODES or nbars != EXPECTED_BARS:
        sys.exit(f"lattice mismatch: {nodes} nodes (expected {EXPECTED_NODES}), "
                 f"{nbars} bars (expected {EXPECTED_BARS})")
    if len(np.unique(np.sort(bars[:, :2], axis=1), axis=0)) != nbars:
        sys.exit("lattice has duplicate bars")
    length = np.linalg.norm(pos[bars[:, 1]] - pos[bars[:, 0]], axis=1)
    want = np.where(bars[:, 2] == 1, L * np.sqrt(3) / 2, L)
    if not np.allclose(length, want):
        sys.exit("lattice has bars of the wrong length")
    # LAMMPS ids in spatial order (z slowest, x fastest), corners and centres interleaved.
    order = np.lexsort((pos[:, 0], pos[:, 1], pos[:, 2]))
    new_id = np.empty(nodes, dtype=np.int64)
    new_id[order] = np.arange(1, nodes + 1)
    atom_type = {8: 1, 4: 2, 2: 3, 1: 4}
    types = np.vectorize(atom_type.get)(cells)
    # Bonds stored (newton_bond on) with their first atom: the lower id, sorted by it.
    a, b = new_id[bars[:, 0]], new_id[bars[:, 1]]
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    border = np.lexsort((hi, lo))
    rng = np.random.default_rng(12345)
    vel = rng.uniform(-1e-3, 1e-3, size=(nodes, 3))
    cell_mass = RHO * L**3 / 16

    data = os.path.join(directory, "sim1.data")
    with open(data, "w") as f:
        f.write("LDEM Simulation 1 lattice, 240 x 5 x 48 cells of 0.5 m (bench/lammps_reference.py)\n\n")
        f.write(f"{nodes} atoms\n{nbars} bonds\n4 atom types\n4 bond types\n\n")
        f.write(f"{-L} {NX * L + L} xlo xhi\n{-L} {NY * L + L} ylo yhi\n{-L} {NZ * L + L} zlo zhi\n\n")
        f.write("Masses\n\n")
        for n, t in sorted(atom_type.items(), key=lambda kv: kv[1]):
            f.write(f"{t} {n * cell_mass:.10g}\n")
        f.write("\nBond Coeffs # harmonic\n\n")  # E = K (r - r0)^2, so K = k / 2
        f.write(f"1 {K_D / 2:.10g} {L * np.sqrt(3) / 2:.17g}\n")
        f.write(f"2 {K_N / 2:.10g} {L:.17g}\n3 {K_N / 4:.10g} {L:.17g}\n4 {K_N / 8:.10g} {L:.17g}\n")
        f.write("\nAtoms # bond\n\n")
        rows = np.column_stack([new_id[order], np.ones(nodes, dtype=np.int64), types[order]])
        np.savetxt(f, np.column_stack([rows, pos[order]]), fmt=["%d", "%d", "%d", "%.6f", "%.6f", "%.6f"])
        f.write("\nVelocities\n\n")
        np.savetxt(f, np.column_stack([new_id[order], vel[order]]), fmt=["%d", "%.6e", "%.6e", "%.6e"])
        f.write("\nBonds\n\n")
        np.savetxt(f, np.column_stack([np.arange(1, nbars + 1), bars[border, 2], lo[border], hi[border]]),
                   fmt="%d")

    script = os.path.join(directory, "in.sim1")
    with open(script, "w") as f:
        f.write(f"""# Simulation 1 lattice with harmonic bonds: the LAMMPS speed anchor.
units si
atom_style bond
boundary f f f
atom_modify map array sort 0 0.0
newton on
special_bonds lj/coul 0.0 1.0 1.0
bond_style harmonic
read_data {data}
neighbor 0.1 bin
neigh_modify delay 0 every 1 check yes
comm_modify cutoff 1.0
fix 1 all nve
timestep {DT}
thermo_style custom step pe ke etotal
thermo 0
run 20
""")
        for _ in range(repeat):
            f.write(f"run {steps}\n")
    return script, nodes, nbars


def rank_wrapper(argv):
    """Run argv, then write its peak resident set (bytes) to PREFIX.<rank>."""
    prefix, cmd = argv[0], argv[2:]
    p = subprocess.Popen(cmd)
    _, status, usage = os.wait4(p.pid, 0)
    p.returncode = os.waitstatus_to_exitcode(status)
    rank = os.environ.get("OMPI_COMM_WORLD_RANK", os.environ.get("PMI_RANK", "0"))
    with open(f"{prefix}.{rank}", "w") as f:
        f.write(str(usage.ru_maxrss * 1024))
    sys.exit(p.returncode)


def run_lammps(lmp, script, directory, procs, mpirun):
    log = os.path.join(directory, f"log.np{procs}")
    out = os.path.join(directory, f"stdout.np{procs}")
    rss_prefix = os.path.join(directory, f"rss.np{procs}")
    env = dict(os.environ, OMP_NUM_THREADS="1")
    lmp_cmd = [lmp, "-nocite", "-in", script, "-log", log, "-screen", "none"]
    if procs == 1:
        cmd = [sys.executable, os.path.abspath(__file__), "--rank-rss", rss_prefix, "--"] + lmp_cmd
    else:
        cmd = [mpirun, "--allow-run-as-root", "--oversubscribe", "--bind-to", "core", "-np", str(procs),
               sys.executable, os.path.abspath(__file__), "--rank-rss", rss_prefix, "--"] + lmp_cmd
    env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    with open(out, "w") as f:
        rc = subprocess.call(cmd, stdout=f, stderr=subprocess.STDOUT, env=env)
    text = open(log).read() if os.path.exists(log) else ""
    if rc != 0 or "Loop time" not in text:
        tail = (text + open(out).read())[-2000:]
        raise RuntimeError(f"LAMMPS on {procs} procs failed (exit {rc}):\n{tail}")
    rss = sum(int(open(os.path.join(directory, n)).read())
              for n in os.listdir(directory) if n.startswith(os.path.basename(rss_prefix) + "."))
    return text, rss


def parse(text, procs, nodes, bars):
    m = re.search(r"^\s*(\d+) atoms\s*$", text, re.M)
    b = re.search(r"^\s*(\d+) bonds\s*$", text, re.M)
    if not m or int(m.group(1)) != nodes or not b or int(b.group(1)) != bars:
        raise RuntimeError(f"LAMMPS read {m and m.group(1)} atoms and {b and b.group(1)} bonds, "
                           f"expected {nodes} and {bars}")
    loops = [(float(t), int(p), int(n)) for t, p, n in
             re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps", text)]
    timed = loops[1:]  # the first run is the warm-up
    assert all(p == procs for _, p, _ in timed)
    steps = timed[0][2]
    loop = statistics.median(t for t, _, _ in timed)
    builds = [int(x) for x in re.findall(r"Neighbor list builds = (\d+)", text)][1:]
    bond = [float(x) for x in re.findall(r"^Bond\s*\|\s*([0-9.eE+-]+)", text, re.M)][1:]
    cpu = [float(x) for x in re.findall(r"^([0-9.]+)% CPU use", text, re.M)][1:]
    etot = [float(x) for x in re.findall(r"^\s*\d+\s+[-0-9.eE+]+\s+[-0-9.eE+]+\s+([-0-9.eE+naif]+)\s*$", text, re.M)]
    return (steps, loop, len(timed), sum(builds), statistics.median(bond) if bond else None,
            statistics.median(cpu) if cpu else None, etot)


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--rank-rss":
        rank_wrapper(sys.argv[2:])
    ap = argparse.ArgumentParser(description="LAMMPS harmonic-bond reference on the Simulation 1 lattice")
    ap.add_argument("--json", action="store_true", help="print one JSON array only")
    ap.add_argument("--steps", type=int, default=200, help="steps of each timed run (default 200)")
    ap.add_argument("--repeat", type=int, default=3, help="timed runs, the median is reported (default 3)")
    ap.add_argument("--keep", metavar="DIR", help="write and keep the generated files in DIR")
    ap.add_argument("--procs", type=int, nargs="+", help="MPI ranks to run (default 1, and 2 if possible)")
    args = ap.parse_args()

    lmp = shutil.which("lmp") or shutil.which("lmp_serial") or shutil.which("lmp_openmpi")
    if not lmp:
        sys.exit("LAMMPS is not installed (no lmp, lmp_serial or lmp_openmpi on PATH): "
                 "apt-get install -y lammps")
    mpirun = shutil.which("mpirun")
    procs = args.procs or ([1, 2] if mpirun and (os.cpu_count() or 1) >= 2 else [1])
    if any(p > 1 for p in procs) and not mpirun:
        sys.exit("mpirun not found: cannot run LAMMPS on more than 1 rank")

    if args.keep:
        os.makedirs(args.keep, exist_ok=True)
        directory = args.keep
    else:
        directory = tempfile.mkdtemp(prefix="ldem_lammps_")
    try:
        script, nodes, bars = write_inputs(directory, args.steps, args.repeat)
        records = []
        for p in procs:
            text, rss = run_lammps(lmp, script, directory, p, mpirun)
            steps, loop, reps, builds, bond_s, cpu, etot = parse(text, p, nodes, bars)
            rec = {"lattice": "sim1", "variant": "lammps-harmonic", "threads": p, "nodes": nodes,
                   "bars": bars, "steps": steps * reps, "seconds_per_step": loop / steps,
                   "bar_updates_per_second": bars * steps / loop,
                   "bytes_per_node": round(rss / nodes, 1),
                   "bond_fraction": round(bond_s / loop, 3) if bond_s else None,
                   "neighbor_builds": builds,
                   "cpu_use_percent": cpu}  # LAMMPS's CPU/wall per rank: under 100 = other load
            if etot and not all(np.isfinite(etot)):
                raise RuntimeError("LAMMPS run went unstable (non-finite energy)")
            records.append(rec)
            if not args.json:
                print(json.dumps(rec), flush=True)
        if args.json:
            print("[\n" + ",\n".join("  " + json.dumps(r) for r in records) + "\n]")
    except RuntimeError as e:
        sys.exit(str(e))
    finally:
        if not args.keep:
            shutil.rmtree(directory, ignore_errors=True)


if __name__ == "__main__":
    main()
