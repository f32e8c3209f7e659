# SPDX-License-Identifier: Apache-2.0
"""The exceptions of the ldem package, and the one place where a failed gRPC
call becomes one of them: the status code chooses the class, the daemon's
`ldem-error-bin` trailer (ErrorDetail) gives the reason, and its
`ldem-validation-report-bin` trailer (ValidationReport) the field paths."""
from typing import List, NamedTuple, Optional

import grpc

from .v1 import service_pb2


class FieldViolation(NamedTuple):
    """One problem with one scenario field: `field` is a path such as
    "outputs.probes[2].point", `reason` says what is wrong, with the value."""

    field: str
    reason: str

    def __str__(self):
        return f"{self.field}: {self.reason}"


class LdemError(Exception):
    """Every error of this package. `code` is gRPC's canonical code name
    ("NOT_FOUND", ...; "LOCAL" for errors found here), `reason` the daemon's
    ErrorDetail.reason when it sent one, `metadata` its ErrorDetail.metadata."""

    def __init__(self, message: str, code: str = "LOCAL", reason: str = "",
                 metadata: Optional[dict] = None):
        super().__init__(message)
        self.message = message
        self.code = code
        self.reason = reason
        self.metadata = dict(metadata or {})


class ConfigError(LdemError, ValueError):
    """A bad connection setting: names the argument, or the config file and line."""


class ScenarioInvalid(LdemError, ValueError):
    """The scenario does not parse, or the validator refused it. `violations`
    lists every problem with its field path (empty for a syntax error, whose
    message gives the line and column)."""

    def __init__(self, message: str, violations: Optional[List[FieldViolation]] = None, **kw):
        self.violations = list(violations or [])
        if self.violations:
            message += "".join(f"\n  {v}" for v in self.violations)
        super().__init__(message, **kw)


class NotFound(LdemError, LookupError):
    """No such job for this caller (another owner's job is not found either),
    or no such file, probe, line or snapshot."""


class ResourceExhausted(LdemError):
    """Over the server's limits: the scenario's estimated nodes or memory
    (`metadata` holds the estimate and the limit), or too many queued jobs."""


class Unavailable(LdemError, ConnectionError):
    """The daemon cannot be reached (after the retries), or is shutting down."""


class Unauthenticated(LdemError, PermissionError):
    """The daemon wants a valid token."""


class DeadlineExceeded(LdemError, TimeoutError):
    """No answer within the client's timeout."""


class FailedPrecondition(LdemError):
    """The job is not in a state for this: cancelling a finished job, fetching
    the result of a job that did not succeed or whose result expired."""


class DataLoss(LdemError):
    """A download that failed its SHA-256 check, or a watch stream with a gap."""


class JobFailed(LdemError):
    """The job FAILED. `reason` is Failure.reason (NUMERICAL_INSTABILITY,
    OUT_OF_MEMORY, ...), `job` the final Job message."""

    def __init__(self, job, **kw):
        self.job = job
        self.job_id = job.job_id
        failure = job.failure
        super().__init__(f"job {job.job_id} FAILED: {failure.reason}: {failure.message}",
                         code="FAILED", reason=failure.reason, **kw)


class JobCancelled(LdemError):
    """The job was CANCELLED before it finished."""

    def __init__(self, job):
        self.job = job
        self.job_id = job.job_id
        super().__init__(f"job {job.job_id} was CANCELLED", code="CANCELLED")


_BY_CODE = {
    grpc.StatusCode.INVALID_ARGUMENT: LdemError,
    grpc.StatusCode.NOT_FOUND: NotFound,
    grpc.StatusCode.RESOURCE_EXHAUSTED: ResourceExhausted,
    grpc.StatusCode.UNAVAILABLE: Unavailable,
    grpc.StatusCode.UNAUTHENTICATED: Unauthenticated,
    grpc.StatusCode.DEADLINE_EXCEEDED: DeadlineExceeded,
    grpc.StatusCode.FAILED_PRECONDITION: FailedPrecondition,
    grpc.StatusCode.OUT_OF_RANGE: FailedPrecondition,
    grpc.StatusCode.DATA_LOSS: DataLoss,
}


def _trailer(error: grpc.RpcError, key: str) -> Optional[bytes]:
    try:
        trailers = error.trailing_metadata() or ()
    except Exception:  # an error raised before any call had trailers
        trailers = ()
    for k, value in trailers:
        if k == key:
            return value
    return None


def from_rpc_error(error: grpc.RpcError, where: str = "", scenario_call: bool = False
                   ) -> LdemError:
    """The LdemError for a failed call. `where` ("127.0.0.1:50551 (from
    LDEM_SERVER)") goes into the messages that are about the connection;
    `scenario_call`: INVALID_ARGUMENT means an invalid scenario."""
    code = error.code()
    details = error.details() or ""
    reason, metadata = "", {}
    detail = _trailer(error, "ldem-error-bin")
    if detail is not None:
        parsed = service_pb2.ErrorDetail.FromString(detail)
        reason, metadata = parsed.reason, dict(parsed.metadata)
    violations = []
    report = _trailer(error, "ldem-validation-report-bin")
    if report is not None:
        parsed = service_pb2.ValidationReport.FromString(report)
        violations = [FieldViolation(p.field, p.reason) for p in parsed.problems]
    kw = dict(code=code.name, reason=reason, metadata=metadata)
    if violations or (scenario_call and code == grpc.StatusCode.INVALID_ARGUMENT):
        # The message lists the problems too; they are shown once, from the report.
        first_line = details.split("\n", 1)[0] if violations else details
        return ScenarioInvalid(first_line, violations, **kw)
    if code == grpc.StatusCode.UNAVAILABLE:
        message = (f"cannot reach the ldem server at {where}: {details}\n"
                   "  is ldemd running there? set the address with server=, LDEM_SERVER or "
                   "`server = host:port` in the config file")
    elif code == grpc.StatusCode.DEADLINE_EXCEEDED:
        message = f"the ldem server at {where} did not answer in time (timeout=): {details}"
    elif code == grpc.StatusCode.UNAUTHENTICATED:
        message = (f"the ldem server at {where} wants a valid token: {details}\n"
                   "  give one with token_file=, LDEM_TOKEN or `token_file =` in the config file")
    else:
        message = details or code.name
    return _BY_CODE.get(code, LdemError)(message, **kw)
