#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Soak test of ldemd: for a bounded time, a seeded random mix of submits
(with request ids, retried across restarts), watchers (resuming from their
last sequence), cancels, deletes, fetches, SIGKILL and SIGTERM of the daemon
and SIGKILL of workers; then every job is driven to its end and checked:

  - no job lost or duplicated (each request id is one job; every job that was
    not deleted is listed);
  - every SUCCEEDED result is bitwise the result of an uninterrupted run of
    its scenario (tests/server/h5_same.py) and its fetched bytes match the
    job's SHA-256;
  - no job FAILED (crashes are retried, restarts resume from checkpoints);
  - every watcher saw a gapless sequence from where it started to the outcome;
  - the daemon's resident memory stayed under --max-rss-mb.

  tests/soak/soak.py build/release/server/ldemd                  # 90 s, seed 1 (CI)
  tests/soak/soak.py build/release/server/ldemd --seconds 3600 --seed 7

Prints what it did and found as one JSON object; exit 1 on any violation.
"""
import argparse
import hashlib
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SAME = os.path.join(ROOT, "tests/server/h5_same.py")
END_TIMES = (1.0, 4.0, 12.0)  # the scenario variants: small_valid run this long (s)


sys.path.insert(0, os.path.join(ROOT, "bench"))
import daemon_bench  # noqa: E402  (the stubs and the small scenario, shared with the bench)


def load_stubs(out):
    """The Python stubs of proto/, generated into `out` by daemon_bench."""
    daemon_bench.load_stubs(out)
    global grpc, pb, rpc
    import grpc
    from ldem.v1 import service_pb2 as pb
    from ldem.v1 import service_pb2_grpc as rpc


class Daemon:
    """One ldemd on a loopback port; restarts keep its data directory."""

    def __init__(self, ldemd, data_dir):
        self.ldemd, self.data_dir = ldemd, data_dir
        self.lock = threading.Lock()
        self.proc, self.stub, self.max_rss = None, None, 0
        self.start()

    def start(self):
        port_file = os.path.join(self.data_dir, "ldemd.port")
        if os.path.exists(port_file):
            os.remove(port_file)
        log = open(os.path.join(self.data_dir, "ldemd.log"), "a")
        self.proc = subprocess.Popen(
            [self.ldemd, "--data-dir", self.data_dir, "--listen", "127.0.0.1:0", "--concurrency",
             "2", "--worker-threads", "1", "--checkpoint-interval", "0.3",
             "--worker-crash-backoff", "0.2", "--max-worker-crashes", "50", "--max-attempts", "50"],
            stdout=log, stderr=log)
        deadline = time.time() + 60
        while not os.path.exists(port_file):
            if self.proc.poll() is not None or time.time() > deadline:
                sys.exit("ldemd did not start; see " + log.name)
            time.sleep(0.02)
        port = open(port_file).read().strip()
        with self.lock:
            self.stub = rpc.JobServiceStub(grpc.insecure_channel("127.0.0.1:" + port))

    def current(self):
        with self.lock:
            return self.stub

    def rss(self):
        try:
            with open("/proc/%d/status" % self.proc.pid) as f:
                for line in f:
                    if line.startswith("VmRSS:"):
                        kb = int(line.split()[1])
                        self.max_rss = max(self.max_rss, kb * 1024)
        except OSError:
            pass

    def restart(self, sig):
        self.proc.send_signal(sig)
        self.proc.wait(timeout=120)
        self.start()

    def workers(self):
        # From the job records: a re-adopted worker is no child of this daemon.
        page = call(self, "ListJobs", pb.ListJobsRequest(page_size=1000))
        return [j.worker.pid for j in page.jobs if j.state == pb.Job.RUNNING and j.worker.pid > 0]


def call(daemon, method, request, timeout=30):
    """A unary call that rides out restarts: retried while the daemon is away."""
    deadline = time.time() + 120
    while True:
        try:
            return getattr(daemon.current(), method)(request, timeout=timeout)
        except grpc.RpcError as e:
            if e.code() not in (grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.CANCELLED) or \
                    time.time() > deadline:
                raise
            time.sleep(0.1)


class Watcher(threading.Thread):
    """Follows one job from `start` to its outcome, resuming after cuts."""

    def __init__(self, daemon, job_id, start):
        super().__init__(daemon=True)
        self.daemon_, self.job_id, self.start_seq = daemon, job_id, start
        self.sequences, self.outcome, self.gone, self.error = [], None, False, None

    def run(self):
        next_seq = self.start_seq
        deadline = time.time() + 600
        while self.outcome is None and not self.gone and time.time() < deadline:
            try:
                for e in self.daemon_.current().WatchJob(
                        pb.WatchJobRequest(job_id=self.job_id, from_sequence=next_seq), timeout=300):
                    self.sequences.append(e.sequence)
                    next_seq = e.sequence + 1
                    if e.WhichOneof("kind") == "outcome":
                        self.outcome = e.outcome.state
                return_ok = True
            except grpc.RpcError as e:
                return_ok = False
                if e.code() == grpc.StatusCode.NOT_FOUND:
                    self.gone = True
                elif e.code() not in (grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.CANCELLED):
                    self.error = "%s %s" % (e.code(), e.details())
                    return
                time.sleep(0.1)
            if return_ok and self.outcome is None and not self.gone:
                self.gone = True  # began past the end of a finished log

    def gapless(self):
        expected = list(range(max(self.start_seq, 1), max(self.start_seq, 1) + len(self.sequences)))
        return self.sequences == expected


def fetch(daemon, job):
    data = b"".join(c.data for c in daemon.current().FetchResult(
        pb.FetchResultRequest(job_id=job.job_id), timeout=120))
    if hashlib.sha256(data).hexdigest() != job.result.sha256:
        raise AssertionError("job %s: fetched bytes do not match its SHA-256" % job.job_id)
    return data


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("ldemd")
    parser.add_argument("--seconds", type=float, default=90)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--max-rss-mb", type=float, default=400)
    args = parser.parse_args()
    rng = random.Random(args.seed)
    problems, counts = [], {}
    with tempfile.TemporaryDirectory() as tmp:
        load_stubs(tmp)
        data = os.path.join(tmp, "data")
        os.makedirs(data)
        daemon = Daemon(os.path.abspath(args.ldemd), data)
        # References: each variant run once, undisturbed.
        references = {}
        for k, end in enumerate(END_TIMES):
            request = pb.SubmitJobRequest(scenario=daemon_bench.small_scenario(end))
            job = call(daemon, "SubmitJob", request)
            while job.state != pb.Job.SUCCEEDED:
                time.sleep(0.05)
                job = call(daemon, "GetJob", pb.GetJobRequest(job_id=job.job_id))
                if job.state in (pb.Job.FAILED, pb.Job.CANCELLED):
                    sys.exit("reference run %d ended %s" % (k, pb.Job.State.Name(job.state)))
            references[k] = os.path.join(tmp, "reference%d.h5" % k)
            open(references[k], "wb").write(fetch(daemon, job))
        jobs = {}  # request id -> (variant, job id)
        cancelled, deleted, watchers = set(), set(), []
        stop_at = time.time() + args.seconds
        actions = ["submit"] * 6 + ["watch"] * 3 + ["cancel", "delete", "fetch", "sigkill_worker",
                                                     "sigkill_daemon", "sigterm_daemon"]
        n = 0
        while time.time() < stop_at:
            action = rng.choice(actions)
            counts[action] = counts.get(action, 0) + 1
            ids = [job_id for _, job_id in jobs.values() if job_id not in deleted]
            if action == "submit":
                k, request_id = rng.randrange(len(END_TIMES)), "soak-%d-%d" % (args.seed, n)
                n += 1
                request = pb.SubmitJobRequest(scenario=daemon_bench.small_scenario(END_TIMES[k]),
                                              request_id=request_id)
                job = call(daemon, "SubmitJob", request)
                # A retry of the same request (as after a cut) must give the same job.
                again = call(daemon, "SubmitJob", request)
                if again.job_id != job.job_id:
                    problems.append("request %s gave two jobs" % request_id)
                jobs[request_id] = (k, job.job_id)
            elif action == "watch" and ids:
                w = Watcher(daemon, rng.choice(ids), rng.choice([0, 1, 2, 5]))
                w.start()
                watchers.append(w)
            elif action == "cancel" and ids:
                # Mostly a running job (its worker gets SIGTERM, maybe a re-adopted
                # one), else one of the latest submits, likely still queued.
                page = call(daemon, "ListJobs", pb.ListJobsRequest(page_size=1000))
                running = [j.job_id for j in page.jobs
                           if j.state == pb.Job.RUNNING and j.job_id not in deleted]
                if running and rng.random() < 0.7:
                    job_id = rng.choice(running)
                else:
                    job_id = rng.choice(ids[-4:] if rng.random() < 0.8 else ids)
                try:
                    call(daemon, "CancelJob", pb.CancelJobRequest(job_id=job_id))
                    cancelled.add(job_id)
                    counts["cancel_accepted"] = counts.get("cancel_accepted", 0) + 1
                    if job_id in running:
                        counts["cancel_of_running"] = counts.get("cancel_of_running", 0) + 1
                except grpc.RpcError as e:
                    if e.code() != grpc.StatusCode.FAILED_PRECONDITION:  # already ended
                        problems.append("cancel %s: %s" % (job_id, e.details()))
            elif action == "delete" and ids and rng.random() < 0.5:
                job_id = rng.choice(ids)
                try:
                    call(daemon, "DeleteJob", pb.DeleteJobRequest(job_id=job_id), timeout=60)
                except grpc.RpcError as e:
                    if e.code() != grpc.StatusCode.NOT_FOUND:  # a retry after a lost reply
                        raise
                deleted.add(job_id)
            elif action == "fetch" and ids:
                job = call(daemon, "GetJob", pb.GetJobRequest(job_id=rng.choice(ids)))
                if job.state == pb.Job.SUCCEEDED:
                    fetch(daemon, job)
            elif action == "sigkill_worker":
                workers = daemon.workers()
                if workers:
                    try:
                        os.kill(rng.choice(workers), signal.SIGKILL)
                    except ProcessLookupError:
                        pass  # it ended since the listing
            elif action == "sigkill_daemon":
                daemon.restart(signal.SIGKILL)
            elif action == "sigterm_daemon":
                daemon.restart(signal.SIGTERM)
            daemon.rss()
            time.sleep(rng.uniform(0.05, 0.4))

        # Everything left runs to its end, undisturbed.
        finals = {}
        for request_id, (k, job_id) in jobs.items():
            if job_id in deleted:
                continue
            deadline = time.time() + 600
            while True:
                job = call(daemon, "GetJob", pb.GetJobRequest(job_id=job_id))
                if job.state in (pb.Job.SUCCEEDED, pb.Job.FAILED, pb.Job.CANCELLED):
                    break
                if time.time() > deadline:
                    problems.append("job %s never ended (%s)" % (job_id, pb.Job.State.Name(job.state)))
                    break
                daemon.rss()
                time.sleep(0.1)
            finals[job_id] = job
            if job.state == pb.Job.FAILED:
                problems.append("job %s FAILED: %s %s" % (job_id, job.failure.reason,
                                                          job.failure.message))
            elif job.state == pb.Job.CANCELLED and job_id not in cancelled:
                problems.append("job %s CANCELLED without a cancel" % job_id)
            elif job.state == pb.Job.SUCCEEDED:
                path = os.path.join(tmp, job_id + ".h5")
                open(path, "wb").write(fetch(daemon, job))
                same = subprocess.run(["/usr/bin/python3", SAME, path, references[k]],
                                      capture_output=True, text=True)
                if same.returncode != 0:
                    problems.append("job %s differs from the uninterrupted run: %s" %
                                    (job_id, same.stdout[-500:]))
                os.remove(path)
        # Listed exactly once each, deleted ones gone.
        listed, token = [], ""
        while True:
            page = call(daemon, "ListJobs", pb.ListJobsRequest(page_size=1000, page_token=token))
            listed += [j.job_id for j in page.jobs]
            token = page.next_page_token
            if not token:
                break
        if len(listed) != len(set(listed)):
            problems.append("a job is listed twice")
        missing = set(finals) - set(listed)
        if missing:
            problems.append("jobs lost: %s" % sorted(missing))
        back = deleted & set(listed)
        if back:
            problems.append("deleted jobs listed: %s" % sorted(back))
        for w in watchers:
            w.join(timeout=300)
            if w.error:
                problems.append("watcher of %s: %s" % (w.job_id, w.error))
            elif not w.gapless():
                problems.append("watcher of %s from %d saw %s" % (w.job_id, w.start_seq,
                                                                  w.sequences[:50]))
            elif w.outcome is None and not w.gone:
                problems.append("watcher of %s never saw an outcome" % w.job_id)
        if daemon.max_rss > args.max_rss_mb * 2**20:
            problems.append("daemon RSS %.0f MB above %.0f" % (daemon.max_rss / 2**20,
                                                              args.max_rss_mb))
        states = {}
        for job in finals.values():
            name = pb.Job.State.Name(job.state)
            states[name] = states.get(name, 0) + 1
        # How often a restarted daemon re-adopted a worker the previous one left.
        with open(os.path.join(daemon.data_dir, "ldemd.log")) as f:
            readopted = sum("re-adopted its worker" in line for line in f)
        print(json.dumps({"seed": args.seed, "seconds": args.seconds, "actions": counts,
                          "workers_readopted": readopted,
                          "jobs": len(jobs), "deleted": len(deleted), "final_states": states,
                          "watchers": len(watchers), "max_rss_mb": daemon.max_rss / 2**20,
                          "problems": problems}, indent=1))
        daemon.proc.terminate()
        daemon.proc.wait(timeout=120)
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
