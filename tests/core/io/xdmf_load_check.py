#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Loads an ldem XDMF sidecar headless with VTK's XDMF reader (ParaView's
"XDMF Reader") and checks that every array it gives equals the HDF5 dataset.

Usage: xdmf_load_check.py RESULT.xmf RESULT.h5
Exit 0: equal; 1: a difference (printed); 77: VTK's XDMF reader is absent.
"""
import sys

import numpy as np

try:
    import h5py
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline
    from vtkmodules.vtkIOXdmf2 import vtkXdmfReader
except ImportError as error:
    print(f"skip: {error} (install python3-paraview)")
    sys.exit(77)


def fail(message):
    print(f"FAIL: {message}")
    sys.exit(1)


def check_grid(name, grid, origin, spacing, dims):
    if grid is None:
        fail(f"no block {name}")
    if tuple(grid.GetDimensions()) != dims:
        fail(f"{name}: dimensions {grid.GetDimensions()}, expected {dims}")
    if not np.allclose(grid.GetOrigin(), origin, rtol=0, atol=1e-12):
        fail(f"{name}: origin {grid.GetOrigin()}, expected {tuple(origin)}")
    if not np.allclose(grid.GetSpacing(), spacing, rtol=0, atol=1e-12):
        fail(f"{name}: spacing {grid.GetSpacing()}, expected {spacing}")


def array(data, name, where):
    a = data.GetArray(name)
    if a is None:
        fail(f"{where}: no array {name}")
    return vtk_to_numpy(a)


def blocks(output):
    if not output.IsA("vtkMultiBlockDataSet"):
        return {"corner_nodes": output}
    return {output.GetMetaData(b).Get(output.NAME()): output.GetBlock(b)
            for b in range(output.GetNumberOfBlocks())}


def check_bars(grids, damage):
    """The /damage rows as points at the bar midpoints."""
    if damage is None:
        if "bars" in grids:
            fail("a bars block in a file without /damage")
        return
    bars = grids.get("bars")
    if bars is None:
        fail("no block bars for /damage")
    points = vtk_to_numpy(bars.GetPoints().GetData())
    if not np.array_equal(points, damage["midpoint"]):
        fail("bar points differ from /damage/midpoint")
    for name in ("stiffness_ratio", "broken", "family", "break_time"):
        got = array(bars.GetPointData(), name, "bars")
        if not np.array_equal(got, damage[name], equal_nan=(name == "break_time")):
            fail(f"bars {name} differs from /damage/{name}")


def main(xmf, h5):
    with h5py.File(h5, "r") as f:
        lattice = f["lattice"]
        origin = np.array(lattice.attrs["origin"], dtype=float)
        h = float(lattice.attrs["cell_size"])
        nx, ny, nz = (int(n) for n in lattice.attrs["cells"])
        material = lattice["cell_material"][:].ravel()
        times = f["snapshots/time"][:]
        snapshots = {k: f["snapshots/" + k][:] for k in (
            "corner_displacement", "corner_velocity", "centre_displacement", "centre_velocity")}
        damage = {k: f["damage/" + k][:] for k in (
            "midpoint", "stiffness_ratio", "broken", "family", "break_time")} if "damage" in f else None

    reader = vtkXdmfReader()
    reader.SetFileName(xmf)
    reader.UpdateInformation()
    info = reader.GetOutputInformation(0)
    steps = info.Get(vtkStreamingDemandDrivenPipeline.TIME_STEPS()) if info.Has(
        vtkStreamingDemandDrivenPipeline.TIME_STEPS()) else None
    if len(times) == 0:
        if steps:
            fail(f"time steps {steps} in a file without snapshots")
        reader.Update()
        grid = blocks(reader.GetOutputDataObject(0)).get("corner_nodes")
        check_grid("corner_nodes", grid, origin, (h, h, h), (nx + 1, ny + 1, nz + 1))
        if not np.array_equal(array(grid.GetCellData(), "material", "corner_nodes"), material):
            fail("material differs from /lattice/cell_material")
        check_bars(blocks(reader.GetOutputDataObject(0)), damage)
        print("ok: lattice without snapshots")
        return
    if steps is None or not np.array_equal(np.array(steps), times):
        fail(f"time steps {steps}, expected {times}")
    for i, t in enumerate(times):
        reader.UpdateTimeStep(t)
        grids = blocks(reader.GetOutputDataObject(0))
        for kind, add, shift in (("corner", 1, 0.0), ("centre", 0, h / 2)):
            name = kind + "_nodes"
            grid = grids.get(name)
            check_grid(name, grid, origin + shift, (h, h, h), (nx + add, ny + add, nz + add))
            for field in ("displacement", "velocity"):
                got = array(grid.GetPointData(), field, f"{name} at t = {t}")
                expected = snapshots[f"{kind}_{field}"][i].reshape(-1, 3)
                if not np.array_equal(got, expected):
                    fail(f"{name} {field} at t = {t} differs from /snapshots/{kind}_{field}[{i}]")
        if not np.array_equal(array(grids["corner_nodes"].GetCellData(), "material", "corner"),
                              material):
            fail("material differs from /lattice/cell_material")
        check_bars(grids, damage)
    print(f"ok: {len(times)} snapshots, corner and centre grids equal the HDF5 datasets")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__)
        sys.exit(2)
    main(sys.argv[1], sys.argv[2])
