# SPDX-License-Identifier: Apache-2.0
"""The client of the job service (proto/ldem/v1/service.proto): a Client on
one channel to ldemd, and Job, a job as it was last seen. Requests have the
timeout as deadline and are retried with backoff while the daemon is
UNAVAILABLE; watch and fetch streams have no deadline (a job may run for
hours) and resume by themselves after a dropped connection, as ldemctl's do
(client/remote/job_follower.cpp, result_download.cpp)."""
import builtins
import hashlib
import os
import re
import time
import uuid
import warnings
from dataclasses import dataclass, field
from typing import Dict, Iterator, List, Mapping, Optional, Union

import grpc

from . import progress as progress_display
from .config import resolve_connection
from .errors import (DataLoss, FieldViolation, JobCancelled, JobFailed, LdemError, NotFound,
                     FailedPrecondition, ScenarioInvalid, Unavailable, from_rpc_error)
from .scenario import ScenarioLike, as_scenario
from .v1 import service_pb2, service_pb2_grpc

State = service_pb2.Job.State
_MAX_RECEIVE_BYTES = 64 << 20  # result chunks are up to the daemon's fetch_chunk_bytes
_FIRST_DELAY = 0.25  # s, doubling to _LONGEST_DELAY between reconnection attempts
_LONGEST_DELAY = 5.0
# UNAVAILABLE: the daemon is down or restarting, or the connection broke;
# ABORTED and a server-side CANCELLED: the daemon ended the stream while stopping.
_TRANSIENT = (grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.ABORTED, grpc.StatusCode.CANCELLED)


def _state_value(state) -> int:
    if state is None:
        return State.STATE_UNSPECIFIED
    if isinstance(state, int):
        return state
    try:
        return State.Value(str(state).upper())
    except ValueError:
        names = ", ".join(n.lower() for n in State.keys()[1:])
        raise ValueError(f"state must be one of {names}, got {state!r}") from None


@dataclass
class ValidationReport:
    """The validator's findings (ValidateScenario): `valid` exactly when
    `problems` is empty; `derived` holds cells, nodes, bars,
    memory_estimate_bytes, dt, dt_limit, steps, lambda_min,
    cells_per_wavelength and highest_frequency (SI) when valid."""

    valid: bool
    problems: List[FieldViolation]
    warnings: List[str]
    derived: Dict[str, float]
    summary: str

    @classmethod
    def from_message(cls, report):
        derived = {f.name: getattr(report.derived, f.name)
                   for f in report.derived.DESCRIPTOR.fields} if report.valid else {}
        return cls(report.valid, [FieldViolation(p.field, p.reason) for p in report.problems],
                   builtins.list(report.warnings), derived, report.summary)

    def raise_if_invalid(self):
        """ScenarioInvalid with every problem when the scenario is not valid."""
        if not self.valid:
            n = len(self.problems)
            raise ScenarioInvalid(f"invalid scenario: {n} problem{'s' * (n != 1)}",
                                  self.problems, reason="INVALID_SCENARIO")
        return self

    def __str__(self):
        if self.valid:
            return self.summary + "".join(f"\nwarning: {w}" for w in self.warnings)
        return "invalid scenario:" + "".join(f"\n  {p}" for p in self.problems)


@dataclass
class Download:
    """What a fetch wrote: the file, its size and SHA-256 (checked against the
    daemon's), the byte it resumed from (0: from the start), and its wall time."""

    path: str
    size_bytes: int
    sha256: str
    resumed_from: int
    wall_seconds: float = field(repr=False, default=0.0)


def result_path_for(job, given: Union[None, str, "os.PathLike[str]"]) -> str:
    """Where a fetch writes, as ldemctl fetch PATH: `given` itself, or
    `given/<scenario name>.h5` for a directory (or a path ending in '/'), or
    `<scenario name>.h5` here when None; the job id when the name is not a
    plain file name."""
    scenario = job.scenario_name
    plain = (scenario and not scenario.startswith(".") and len(scenario) <= 200
             and re.fullmatch(r"[A-Za-z0-9._-]+", scenario))
    name = (scenario if plain else job.job_id) + ".h5"
    if given is None or os.fspath(given) == "":
        return name
    given = os.fspath(given)
    if given.endswith("/") or os.path.isdir(given):
        return os.path.join(given, name)
    return given


class Job:
    """A job as the daemon last described it. The Job message's fields
    (labels, failure, result, progress, nodes, ...) read through:
    `job.result.sha256`; `refresh()` asks again."""

    def __init__(self, client: "Client", message):
        self._client = client
        self.message = message

    @property
    def id(self) -> str:
        return self.message.job_id

    @property
    def state(self) -> str:
        """"QUEUED", "RUNNING", "SUCCEEDED", "FAILED" or "CANCELLED"."""
        return State.Name(self.message.state)

    @property
    def done(self) -> bool:
        return self.message.state in (State.SUCCEEDED, State.FAILED, State.CANCELLED)

    def __getattr__(self, name):
        if "message" not in self.__dict__:  # while unpickling or copying
            raise AttributeError(name)
        return getattr(self.__dict__["message"], name)

    def __repr__(self):
        return f"<ldem.Job {self.id} {self.state} {self.message.scenario_name!r}>"

    def refresh(self) -> "Job":
        self.message = self._client.get(self.id).message
        return self

    def watch(self, from_sequence: int = 1) -> "Watch":
        return self._client.watch(self.id, from_sequence)

    def wait(self, progress: bool = False, raise_on_failure: bool = True) -> "Job":
        """Follows the job to its end (see Client.wait) and refreshes it."""
        self.message = self._client.wait(self.id, progress, raise_on_failure).message
        return self

    def cancel(self) -> "Job":
        self.message = self._client.cancel(self.id).message
        return self

    def delete(self) -> None:
        self._client.delete(self.id)

    def fetch(self, path=None, progress=False):
        """Downloads the result (see Client.fetch); returns the opened Result."""
        return self._client.fetch(self.id, path, progress)


class Watch:
    """The events of one job (JobEvent messages) in sequence order, to its
    Outcome: iterate it. A dropped connection is resumed from the last event
    received + 1 for `retry_for` seconds, so no event is lost or seen twice;
    a gap in the sequence is DataLoss. `reconnects` counts the resumptions,
    `outcome` is the Outcome once seen. close() (or leaving a `with` block)
    ends the stream, not the job; so does dropping the last reference."""

    def __init__(self, client: "Client", job_id: str, from_sequence: int = 1):
        self.job_id = job_id
        self.next_sequence = max(int(from_sequence), 1)
        self.reconnects = 0
        self.outcome = None
        self._client = client
        self._events = self._follow()

    def __iter__(self):
        return self

    def __next__(self):
        return next(self._events)

    def close(self):
        self._events.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _follow(self):
        client = self._client
        if not client.wait_for_connection(client.settings.timeout):
            client.get(self.job_id)  # raises, saying what gRPC saw
        lost_since, delay = None, _FIRST_DELAY
        while True:
            request = service_pb2.WatchJobRequest(job_id=self.job_id,
                                                  from_sequence=self.next_sequence)
            call = client._stub.WatchJob(request, metadata=client._metadata)
            try:
                for event in call:
                    if lost_since is not None:
                        self.reconnects += 1
                        lost_since, delay = None, _FIRST_DELAY
                    if event.sequence < self.next_sequence:
                        continue  # already seen before a reconnect
                    if event.sequence > self.next_sequence:
                        raise DataLoss(f"job {self.job_id}: event {event.sequence} came where "
                                       f"{self.next_sequence} was expected", code="DATA_LOSS")
                    self.next_sequence = event.sequence + 1
                    if event.HasField("outcome"):
                        self.outcome = event.outcome
                    yield event
                if self.outcome is not None:
                    return
                error = Unavailable(f"the stream from {client.settings.describe_server()} "
                                    "ended before the job did", code="UNAVAILABLE")
            except grpc.RpcError as e:
                if e.code() not in _TRANSIENT:
                    raise from_rpc_error(e, client.settings.describe_server()) from None
                error = from_rpc_error(e, client.settings.describe_server())
            finally:
                call.cancel()
            now = time.monotonic()
            lost_since = now if lost_since is None else lost_since
            if now - lost_since > client.retry_for:
                error.message += (f"\n  gave up reconnecting; the job may still be running: "
                                  f"watch({self.job_id!r}, from_sequence={self.next_sequence}) "
                                  "resumes")
                error.args = (error.message,)
                raise error
            # Not faster than the first delay, and on as soon as the daemon is back.
            time.sleep(_FIRST_DELAY)
            client.wait_for_connection(delay)
            delay = min(2 * delay, _LONGEST_DELAY)


class Client:
    """A connection to ldemd. Each argument left as None is taken from the
    environment (LDEM_SERVER, LDEM_TOKEN), else the config file, else the
    default, exactly as ldemctl does (docs/ldemctl.md); `settings` says what
    is in force and where each value came from.

    server: "host:port"; token / token_file: the bearer token (not both);
    tls: True for TLS; ca_cert: a PEM file of the CA (implies TLS);
    tls_server_name: the name to check the certificate against; timeout: the
    deadline of each request, seconds or "30s", "500ms", "2m"; retries: how
    often a request that found the daemon UNAVAILABLE is tried again, after
    waiting for the connection up to 0.25 s, doubling to 5 s; retry_for: seconds a watch or fetch stream keeps
    trying to resume; env: the environment to read (default os.environ)."""

    def __init__(self, server: Optional[str] = None, *, token: Optional[str] = None,
                 token_file=None, tls: Optional[bool] = None, ca_cert=None,
                 tls_server_name: Optional[str] = None, timeout=None, retries: int = 4,
                 retry_for: float = 300.0, env: Optional[Mapping[str, str]] = None):
        self.settings = resolve_connection(server, token, token_file, tls, ca_cert,
                                           tls_server_name, timeout, env)
        for warning in self.settings.warnings:
            warnings.warn(warning, stacklevel=2)
        self.retries = int(retries)
        self.retry_for = float(retry_for)
        options = [("grpc.max_receive_message_length", _MAX_RECEIVE_BYTES),
                   # gRPC's own reconnect backoff (1 s growing to 120 s) would make a
                   # call fail at once while the channel waits; keep it short, so that
                   # a restarted daemon is found within seconds.
                   ("grpc.initial_reconnect_backoff_ms", 250),
                   ("grpc.min_reconnect_backoff_ms", 250),
                   ("grpc.max_reconnect_backoff_ms", 5000)]
        s = self.settings
        if s.tls:
            root = None
            if s.ca_cert:
                try:
                    with open(s.ca_cert, "rb") as f:
                        root = f.read()
                except FileNotFoundError:
                    raise NotFound(f"{s.ca_cert} (CA certificate): cannot read: "
                                   "No such file or directory") from None
            if s.tls_server_name:
                options.append(("grpc.ssl_target_name_override", s.tls_server_name))
            self._channel = grpc.secure_channel(
                s.server, grpc.ssl_channel_credentials(root_certificates=root), options)
        else:
            self._channel = grpc.insecure_channel(s.server, options)
        self._stub = service_pb2_grpc.JobServiceStub(self._channel)
        self._metadata = [("authorization", "Bearer " + s.token)] if s.token else []

    def __repr__(self):
        return f"<ldem.Client {self.settings.describe_server()}>"

    def close(self):
        self._channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def wait_for_connection(self, seconds: float) -> bool:
        """Tries to (re)connect for up to `seconds`; True once connected."""
        ready = grpc.channel_ready_future(self._channel)
        try:
            ready.result(timeout=seconds)
            return True
        except grpc.FutureTimeoutError:
            ready.cancel()  # stops its polling, which would outlive a closed channel
            return False

    def _call(self, method: str, request, scenario_call: bool = False):
        rpc = getattr(self._stub, method)
        delay = _FIRST_DELAY
        for attempt in range(self.retries + 1):
            try:
                return rpc(request, metadata=self._metadata, timeout=self.settings.timeout)
            except grpc.RpcError as e:
                if (e.code() == grpc.StatusCode.DEADLINE_EXCEEDED
                        and not self.wait_for_connection(0)):
                    raise Unavailable(f"no connection to the ldem server at "
                                      f"{self.settings.describe_server()} within "
                                      f"{self.settings.timeout:g} s (timeout=)",
                                      code="DEADLINE_EXCEEDED") from None
                # CANCELLED: a unary call here is never cancelled by this side,
                # so the daemon ended it as it shut down; a submit carries a
                # request_id, so a retry cannot run it twice.
                if (e.code() not in (grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.CANCELLED)
                        or attempt == self.retries):
                    raise from_rpc_error(e, self.settings.describe_server(),
                                         scenario_call) from None
            # Waiting for the connection (rather than sleeping) makes the channel
            # try again, and goes on as soon as the daemon is back.
            self.wait_for_connection(delay)
            delay = min(2 * delay, _LONGEST_DELAY)

    def submit(self, scenario: ScenarioLike, *, labels: Optional[Mapping[str, str]] = None,
               priority: int = 0, request_id: Optional[str] = None) -> Job:
        """Queues a scenario (a Scenario message, a dict, a .textproto or .json
        path, or text/JSON) and returns its Job, QUEUED. The request id (a new
        UUID unless given) makes a retried submit return the same job.
        ScenarioInvalid lists every problem with its field path;
        ResourceExhausted says which limit the scenario is over."""
        request = service_pb2.SubmitJobRequest(
            scenario=as_scenario(scenario), priority=priority, labels=dict(labels or {}),
            request_id=request_id or str(uuid.uuid4()))
        return Job(self, self._call("SubmitJob", request, scenario_call=True))

    def get(self, job_id: str) -> Job:
        """One job; NotFound when there is no such job for this caller."""
        return Job(self, self._call("GetJob", service_pb2.GetJobRequest(job_id=job_id)))

    def list(self, state=None, labels: Optional[Mapping[str, str]] = None,
             page_size: int = 0, limit: Optional[int] = None) -> Iterator[Job]:
        """The caller's jobs, newest first, page after page: only those in
        `state` ("running", ...) and having all `labels`; at most `limit`."""
        request = service_pb2.ListJobsRequest(page_size=page_size, state=_state_value(state),
                                              labels=dict(labels or {}))
        count = 0
        while True:
            page = self._call("ListJobs", request)
            for message in page.jobs:
                if limit is not None and count >= limit:
                    return
                count += 1
                yield Job(self, message)
            if not page.next_page_token:
                return
            request.page_token = page.next_page_token

    def cancel(self, job_id: str) -> Job:
        """Stops a queued job at once, a running one within about a second;
        FailedPrecondition for a job that has ended."""
        return Job(self, self._call("CancelJob", service_pb2.CancelJobRequest(job_id=job_id)))

    def delete(self, job_id: str) -> None:
        """Removes the job, its events and its result file (cancelling it first)."""
        self._call("DeleteJob", service_pb2.DeleteJobRequest(job_id=job_id))

    def watch(self, job_id: str, from_sequence: int = 1) -> Watch:
        """The job's events from `from_sequence` to its Outcome (see Watch)."""
        return Watch(self, job_id, from_sequence)

    def wait(self, job_id: str, progress: bool = False, raise_on_failure: bool = True) -> Job:
        """Follows the job to its end and returns it. `progress`: a bar in
        Jupyter or on a terminal, plain lines elsewhere. JobFailed (with
        Failure.reason) or JobCancelled unless not `raise_on_failure`."""
        display = progress_display.display(progress)
        energy = ""
        try:
            for event in self.watch(job_id):
                kind = event.WhichOneof("kind")
                if kind == "progress":
                    p = event.progress
                    display.update(p.fraction, f"t {p.time:.4g}/{p.end_time:.4g} s  "
                                   f"{p.bar_updates_per_second:.3g} bar/s  "
                                   f"ETA {p.eta_seconds:5.1f} s{energy}")
                elif kind == "energy":
                    e = event.energy
                    energy = f"  Ek {e.kinetic:.3g} J  Ee {e.elastic:.3g} J"
                elif kind == "state_change":
                    display.message(f"job {job_id}: {State.Name(event.state_change.state)} "
                                    f"(attempt {event.state_change.attempt})")
                elif kind == "warning":
                    display.message(f"warning: {event.warning}")
        finally:
            display.close()
        job = self.get(job_id)
        if raise_on_failure and job.message.state == State.FAILED:
            raise JobFailed(job.message)
        if raise_on_failure and job.message.state == State.CANCELLED:
            raise JobCancelled(job.message)
        return job

    def validate(self, scenario: ScenarioLike) -> ValidationReport:
        """The daemon's validator on a scenario: the report, never an error
        for an invalid scenario (report.raise_if_invalid() makes it one)."""
        request = service_pb2.ValidateScenarioRequest(scenario=as_scenario(scenario))
        return ValidationReport.from_message(self._call("ValidateScenario", request))

    def fetch(self, job_id: str, path=None, progress=False):
        """Downloads a SUCCEEDED job's result as ldemctl fetch does: into
        `<path>.partial`, resuming from the bytes a broken fetch left there
        (and a broken stream by itself for retry_for seconds), checked
        against the daemon's SHA-256, fsynced and renamed into place. `path`:
        a file, or a directory for `<scenario name>.h5`, or None for the
        current directory. `progress`: True for a display, or a function
        called as progress(bytes_done, bytes_total) after each chunk.
        Returns the Result (ldem.open), its `download` a Download.
        JobFailed / JobCancelled for a job that did not succeed, NotFound for
        an unknown job or an expired result, FailedPrecondition for one not
        finished, DataLoss when the file fails its checksum twice."""
        from .results import Result

        job = self.get(job_id).message
        if job.state != State.SUCCEEDED:
            if job.state == State.FAILED:
                raise JobFailed(job)
            if job.state == State.CANCELLED:
                raise JobCancelled(job)
            raise FailedPrecondition(f"job {job_id} is {State.Name(job.state)}; its result "
                                     "can be fetched once it has SUCCEEDED",
                                     code="FAILED_PRECONDITION")
        if job.result.expired:
            raise NotFound(f"the result of job {job_id} was removed by the daemon's retention "
                           "policy", code="NOT_FOUND", reason="RESULT_EXPIRED")
        target = result_path_for(job, path)
        started = time.monotonic()
        if callable(progress):
            report, display = progress, progress_display.display(False)
        else:
            report, display = None, progress_display.display(progress)
        try:
            resumed_from, sha = self._download(job, target, report, display)
        finally:
            display.close()
        result = Result(target)
        result.download = Download(target, job.result.size_bytes, sha, resumed_from,
                                   time.monotonic() - started)
        return result

    def _download(self, job, target, report, display):
        size, expected = job.result.size_bytes, job.result.sha256
        directory = os.path.dirname(target)
        if directory:
            os.makedirs(directory, exist_ok=True)
        partial = target + ".partial"
        for _ in range(2):
            fd = os.open(partial, os.O_WRONLY | os.O_CREAT | os.O_CLOEXEC, 0o644)
            try:
                # Resume from the bytes a broken fetch left, unless there are too many.
                have = os.fstat(fd).st_size
                offset = have if have <= size else 0
                os.ftruncate(fd, offset)
                resumed_from = offset
                self._stream_into(job, fd, offset, report, display)
                os.fsync(fd)
            finally:
                os.close(fd)
            digest = hashlib.sha256()
            with open(partial, "rb") as f:
                for block in iter(lambda: f.read(1 << 20), b""):
                    digest.update(block)
            if digest.hexdigest() == expected:
                os.replace(partial, target)
                dir_fd = os.open(directory or ".", os.O_RDONLY | os.O_DIRECTORY)
                try:
                    os.fsync(dir_fd)
                finally:
                    os.close(dir_fd)
                return resumed_from, expected
            os.remove(partial)
            if resumed_from == 0:
                raise DataLoss(f"the downloaded file's SHA-256 is {digest.hexdigest()}, the "
                               f"server's {expected}; nothing was written to {target}",
                               code="DATA_LOSS")
            # The old .partial was of another file: start afresh.
        raise DataLoss(f"the download of {target} failed its SHA-256 check twice",
                       code="DATA_LOSS")

    def _stream_into(self, job, fd, offset, report, display):
        """Writes bytes [offset, size) of the result into fd, resuming broken streams."""
        size = job.result.size_bytes
        lost_since, delay = None, _FIRST_DELAY
        while offset < size:
            request = service_pb2.FetchResultRequest(job_id=job.job_id, offset=offset)
            call = self._stub.FetchResult(request, metadata=self._metadata)
            try:
                for chunk in call:
                    lost_since, delay = None, _FIRST_DELAY
                    if (chunk.offset != offset or chunk.total_size != size
                            or chunk.sha256 != job.result.sha256):
                        raise DataLoss(f"the server sent a chunk at offset {chunk.offset} of a "
                                       f"{chunk.total_size}-byte file while {offset} of the "
                                       f"{size}-byte result were expected", code="DATA_LOSS")
                    data = chunk.data
                    written = 0
                    while written < len(data):
                        written += os.pwrite(fd, data[written:], offset + written)
                    offset += len(data)
                    display.update(offset / size if size else 1.0,
                                   f"{offset / 2**20:.1f} of {size / 2**20:.1f} MiB")
                    if report is not None:
                        report(offset, size)
                if offset >= size:
                    break
                error = DataLoss(f"the stream ended at byte {offset} of {size}",
                                 code="DATA_LOSS")
            except grpc.RpcError as e:
                error = from_rpc_error(e, self.settings.describe_server())
                if e.code() != grpc.StatusCode.UNAVAILABLE:
                    raise error from None
            finally:
                call.cancel()
            now = time.monotonic()
            lost_since = now if lost_since is None else lost_since
            if now - lost_since > self.retry_for:
                error.message += (f"\n  gave up; fetch({job.job_id!r}) again resumes from "
                                  f"byte {offset}")
                error.args = (error.message,)
                raise error
            time.sleep(_FIRST_DELAY)
            self.wait_for_connection(delay)
            delay = min(2 * delay, _LONGEST_DELAY)


__all__ = ["Client", "Job", "Watch", "ValidationReport", "Download", "result_path_for",
           "LdemError"]
