# SPDX-License-Identifier: Apache-2.0
"""ldem from Python: drive the daemon ldemd, build and change scenarios, read
result files as xarray objects, and compare runs (python/README.md).

    import ldem
    client = ldem.Client()                     # LDEM_SERVER / LDEM_TOKEN / config file
    job = client.submit("examples/sim1.textproto", labels={"study": "trial"})
    job.wait(progress=True)
    res = job.fetch("results/")                # resumable, SHA-256 checked
    res.probe("A")                             # xarray.Dataset
    ldem.compare("base.h5", "barrier.h5", line="surface")   # pandas.DataFrame

The result readers (open, compare) import h5py, xarray and pandas when first
used, so that the client alone needs only grpcio and protobuf.
"""
from .client import Client, Download, Job, ValidationReport, Watch
from .config import ConnectionSettings, resolve_connection
from .errors import (ConfigError, DataLoss, DeadlineExceeded, FailedPrecondition,
                     FieldViolation, JobCancelled, JobFailed, LdemError, NotFound,
                     ResourceExhausted, ScenarioInvalid, Unauthenticated, Unavailable)
from .local import validate
from .scenario import dumps, from_dict, load, loads, save, to_dict
from .v1.scenario_pb2 import Scenario

try:
    from ._version import __version__
except ImportError:  # the source tree, neither built nor installed
    __version__ = "0+unknown"


def open(path):  # noqa: A001 (ldem.open, as h5py.File or xarray.open_dataset)
    """The result file at `path` as a Result (ldem.results)."""
    from .results import Result

    return Result(path)


def compare(baseline, barrier, line="surface", **options):
    """r_uz of a barrier along a line of two runs (ldem.reduction.compare)."""
    from .reduction import compare as reduction_ratio

    return reduction_ratio(baseline, barrier, line=line, **options)


__all__ = [
    "Client", "Job", "Watch", "Download", "ValidationReport", "ConnectionSettings",
    "resolve_connection", "Scenario", "load", "loads", "dumps", "save", "from_dict", "to_dict",
    "validate",
    "open", "compare", "LdemError", "ConfigError", "ScenarioInvalid", "FieldViolation",
    "NotFound", "ResourceExhausted", "Unavailable", "Unauthenticated", "DeadlineExceeded",
    "FailedPrecondition", "DataLoss", "JobFailed", "JobCancelled", "__version__",
]
