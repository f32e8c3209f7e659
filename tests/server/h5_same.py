#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Exit 0 when two ldem result files hold bitwise the same datasets and
attributes, apart from the facts that differ between any two runs (the
creation time, the wall time and the throughput); otherwise print every
difference and exit 1. Usage: h5_same.py A.h5 B.h5"""
import sys

import h5py
import numpy as np

VARYING = {("/", "created"), ("/run", "wall_seconds"), ("/run", "kernel_seconds"),
           ("/run", "bar_updates_per_second")}
# The dimension scales' bookkeeping: object references (file addresses); the
# scales themselves are compared by name below.
SCALE_ATTRIBUTES = {"DIMENSION_LIST", "REFERENCE_LIST"}


def scale_names(dataset):
    return [[scale.name for scale in dim.values()] for dim in dataset.dims]


def items(f):
    out = {}

    def visit(name, obj):
        out["/" + name] = obj

    out["/"] = f
    f.visititems(visit)
    return out


def same_value(a, b):
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype != b.dtype or a.shape != b.shape:
        return False
    if a.dtype.kind == "O":  # variable-length strings: compare the values, not the pointers
        return a.tolist() == b.tolist()
    return a.tobytes() == b.tobytes()


def main(a_path, b_path):
    problems = []
    with h5py.File(a_path, "r") as a, h5py.File(b_path, "r") as b:
        ia, ib = items(a), items(b)
        for name in sorted(set(ia) ^ set(ib)):
            problems.append(f"{name}: only in one file")
        for name in sorted(set(ia) & set(ib)):
            oa, ob = ia[name], ib[name]
            if isinstance(oa, h5py.Dataset):
                if not same_value(oa[()], ob[()]):
                    problems.append(f"{name}: data differ")
                if scale_names(oa) != scale_names(ob):
                    problems.append(f"{name}: dimension scales differ")
            for key in sorted(set(oa.attrs) | set(ob.attrs)):
                if (name, key) in VARYING or key in SCALE_ATTRIBUTES:
                    continue
                if key not in oa.attrs or key not in ob.attrs:
                    problems.append(f"{name}@{key}: only in one file")
                elif not same_value(oa.attrs[key], ob.attrs[key]):
                    problems.append(f"{name}@{key}: {oa.attrs[key]!r} != {ob.attrs[key]!r}")
    for p in problems:
        print(p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
