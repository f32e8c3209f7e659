#!/usr/bin/python3
"""The Section 4 numbers (issue: damage): broken bars, the extent of the damaged
zone, the dissipated energy, and whether the cracked ground filters the burst's
wave, from the three runs of scripts/run-sec4.sh.

usage: sec4-summary.py DAMAGED.h5 PULSE_ONLY.h5 UNDAMAGED.h5 [MAPS.png]

The burst's wave in cracked ground is DAMAGED - PULSE_ONLY (the two runs share
stage 1 bit for bit), compared with UNDAMAGED (the burst through intact ground),
at the same time into the burst stage."""
import sys

import h5py
import numpy as np

SOURCE = np.array([0.0, 24.0])  # x, z of the loaded patch's edge at the surface


def damage_summary(name, f):
    g = f["damage"]
    broken = g["broken"][:] == 1
    mid = g["midpoint"][:]
    fam = g["family"][:]
    print(f"{name}: {broken.sum()} of {broken.size} damageable bars broken, "
          f"dissipated {g.attrs['dissipated_energy']:.4g} J")
    if broken.any():
        m = mid[broken]
        r = np.hypot(m[:, 0] - SOURCE[0], m[:, 2] - SOURCE[1])
        p = np.percentile(r, [50, 90, 99])
        print(f"  broken bars' distance from the source: median {p[0]:.1f} m, 90 % within "
              f"{p[1]:.1f} m, 99 % within {p[2]:.1f} m; x {m[:, 0].min():.1f}..{m[:, 0].max():.1f} m,"
              f" depth to {SOURCE[1] - m[:, 2].min():.1f} m")
        near = (mid[:, 0] <= 10) & (mid[:, 2] >= 14)
        print(f"  in the 10 x 10 m region at the source: {(broken & near).sum()} of {near.sum()} broken"
              f" (z bars {(broken & near & np.isin(fam, [2, 5])).sum()},"
              f" x bars {(broken & near & np.isin(fam, [0, 3])).sum()}, diagonals"
              f" {(broken & near & (fam >= 6)).sum()})")
    e = f["energy"]
    print(f"  energy at the end: work {e['external_work'][-1]:.4g} J, fracture {e['fracture'][-1]:.4g} J,"
          f" damping {e['damping'][-1]:.4g} J, absorbed {e['absorbed'][-1]:.4g} J, residual"
          f" {abs(e['residual'][:]).max() / abs(e['external_work'][:]).max():.2e} of the work")


def stage_start(f):
    return float(f["stages/start_time"][-1])


def line_z(f):
    line = f["lines/surface"]
    t = line["time"][:]
    u = line["displacement"][:].reshape(len(t), -1, 3)
    return t, line["positions"][:, 0], u[:, :, 2]


def main():
    damaged, pulse, intact = (h5py.File(p, "r") for p in sys.argv[1:4])
    if len(sys.argv) > 4:
        burst_maps(damaged, pulse, intact, sys.argv[4])
    damage_summary("damaged (pulse + burst)", damaged)
    damage_summary("undamaged (burst alone)", intact)
    t2 = stage_start(damaged)
    e = damaged["energy"]
    i = np.searchsorted(e["time"][:], t2)
    print(f"stage 1 (to {t2:g} s) dissipated {e['fracture'][i]:.4g} J of {e['fracture'][-1]:.4g} J")

    td, x, zd = line_z(damaged)
    tp, _, zp = line_z(pulse)
    ti, _, zi = line_z(intact)
    assert np.array_equal(td, tp), "damaged and pulse-only runs must share their sampling"
    burst = zd - zp  # what the burst adds in the cracked ground
    after = td >= t2
    print(f"surface line u_z (x = {x[0]:.2f}..{x[-1]:.2f} m): peak of the burst's wave, cracked "
          f"ground vs intact ground")
    peak_c = np.abs(burst[after]).max(axis=0)
    peak_i = np.abs(zi).max(axis=0)
    for k in range(0, len(x), max(1, len(x) // 6)):
        print(f"  x = {x[k]:6.2f} m: cracked {peak_c[k]:.3e} m, intact {peak_i[k]:.3e} m,"
              f" ratio {peak_c[k] / peak_i[k]:.3f}")
    print(f"  mean ratio over the line {np.mean(peak_c / peak_i):.3f}")
    # Arrival of the burst's wave at the line's first point, 10 % of its peak.
    for label, t, z in (("cracked", td[after] - t2, burst[after, 0]), ("intact", ti, zi[:, 0])):
        j = np.argmax(np.abs(z) >= 0.1 * np.abs(z).max())
        print(f"  first motion at x = {x[0]:.2f} m ({label}): {t[j]:.4f} s into the burst")


def burst_maps(damaged, pulse, intact, out):
    """|u| of the burst's wave on the plane y = 0 (corner nodes, j = 0), cracked
    ground (damaged - pulse-only) against intact ground, at the same times into
    the burst stage, x 0..40 m: the paper's Fig. 13 for the burst alone."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t2 = stage_start(damaged)
    lat = damaged["lattice"]
    nx, ny, nz = (int(n) for n in lat.attrs["cells"])
    h = float(lat.attrs["cell_size"])
    x0, _, z0 = lat.attrs["origin"]
    td, ti = damaged["snapshots/time"][:], intact["snapshots/time"][:]
    pairs = [(i, int(np.argmin(abs(td - t2 - t)))) for i, t in enumerate(ti) if t > 0]
    cols = int(40 / h) + 1
    fig, axes = plt.subplots(len(pairs), 2, figsize=(11, 2.4 * len(pairs)), squeeze=False)

    def field(f, k):
        u = f["snapshots/corner_displacement"][k].reshape(nz + 1, ny + 1, nx + 1, 3)
        return u[:, ny // 2, :cols, :]

    for row, (i, k) in enumerate(pairs):
        cracked = np.linalg.norm(field(damaged, k) - field(pulse, k), axis=-1)
        whole = np.linalg.norm(field(intact, i), axis=-1)
        # A few loose nodes at the patch (bars the load broke) would set the
        # scale; the 99th percentile shows the wave.
        vmax = np.percentile(np.concatenate([cracked.ravel(), whole.ravel()]), 99)
        for col, (m, label) in enumerate(((whole, "intact ground (burst alone)"),
                                          (cracked, "cracked ground (damaged - pulse only)"))):
            ax = axes[row][col]
            im = ax.imshow(m, origin="lower", extent=[x0, x0 + (cols - 1) * h, z0, z0 + nz * h],
                           vmin=0, vmax=vmax, cmap="magma", aspect="equal")
            ax.set_title(f"{label}, {ti[i]:.2f} s into the burst", fontsize=9)
            ax.set_ylabel("z (m)")
            if row == len(pairs) - 1:
                ax.set_xlabel("x (m)")
        fig.colorbar(im, ax=list(axes[row]), label="|u| of the burst's wave (m)", shrink=0.9)
    fig.suptitle("Section 4: the burst's wave through intact and cracked ground, plane y = 0")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
