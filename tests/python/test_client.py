# SPDX-License-Identifier: Apache-2.0
"""ldem.Client against a real ldemd on loopback: submit in every form, list,
watch across a dropped connection, fetch interrupted and resumed, cancel,
delete, validate, the errors (field paths, NotFound, ResourceExhausted,
JobFailed), and tokens with TLS."""
import hashlib
import os
import shutil
import stat
import tempfile
import threading
import time
import unittest
import uuid

import h5py
import numpy as np

import ldem
from fixture import SMALL, Daemon, Proxy, clean_environment, self_signed_certificate, slow_scenario


def sha256_of(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


class Interrupted(Exception):
    pass


class DaemonTestCase(unittest.TestCase):
    daemon_flags = ()
    daemon_config = ""

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="ldem_py_client_")
        cls.env = clean_environment(os.path.join(cls.dir, "home"))
        cls.daemon = Daemon(*cls.daemon_flags, config_text=cls.daemon_config)

    @classmethod
    def tearDownClass(cls):
        cls.daemon.stop()
        shutil.rmtree(cls.dir, ignore_errors=True)

    def client(self, server=None, **kw):
        c = ldem.Client(server or self.daemon.address, env=self.env, **kw)
        self.addCleanup(c.close)
        return c

    def out(self, *parts):
        return os.path.join(self.dir, self.id().rsplit(".", 1)[1], *parts)


class JobsTest(DaemonTestCase):
    # Small chunks, so that a fetch of the small result (~175 kB) has many.
    daemon_config = "fetch_chunk_bytes: 8192\n"

    def test_submit_wait_fetch_and_read(self):
        c = self.client()
        job = c.submit(SMALL, labels={"study": "python"})
        self.assertEqual(job.state, "QUEUED")
        self.assertEqual(job.labels["study"], "python")
        self.assertEqual(job.nodes, 351)  # the scenario file says 351 nodes
        job.wait()
        self.assertEqual(job.state, "SUCCEEDED")
        res = job.fetch(self.out() + "/")
        self.assertEqual(res.path, self.out("small_valid.h5"))
        self.assertEqual(sha256_of(res.path), job.result.sha256)
        self.assertEqual(os.path.getsize(res.path), job.result.size_bytes)
        self.assertEqual(res.download.resumed_from, 0)
        self.assertFalse(os.path.exists(res.path + ".partial"))
        # A file from the daemon reads as one from ldemctl run does.
        probe = res.probe("A")
        with h5py.File(res.path, "r") as f:
            np.testing.assert_array_equal(probe.displacement.values,
                                          f["probes/A/displacement"][()])
            np.testing.assert_array_equal(probe.time.values, f["probes/A/time"][()])

    def test_submit_accepts_path_text_json_dict_and_message(self):
        c = self.client()
        message = ldem.load(SMALL)
        with open(SMALL, encoding="utf-8") as f:
            text = f.read()
        forms = {"path": SMALL, "text": text, "json": ldem.dumps(message, "json"),
                 "dict": ldem.to_dict(message), "message": message}
        for form, scenario in forms.items():
            with self.subTest(form=form):
                job = c.submit(scenario, labels={"form": form})
                self.assertEqual(job.scenario_name, "small_valid")
                self.assertEqual(job.nodes, 351)

    def test_request_id_makes_a_retried_submit_return_the_same_job(self):
        c = self.client()
        request_id = str(uuid.uuid4())
        first = c.submit(SMALL, request_id=request_id)
        again = c.submit(SMALL, request_id=request_id)
        self.assertEqual(first.id, again.id)
        self.assertEqual(again.request_id, request_id)

    def test_list_pages_through_jobs_filtered_by_labels_and_state(self):
        c = self.client()
        batch = uuid.uuid4().hex[:12]
        ids = [c.submit(SMALL, labels={"batch": batch, "n": str(i)}).id for i in range(3)]
        listed = [j.id for j in c.list(labels={"batch": batch}, page_size=1)]
        self.assertEqual(listed, ids[::-1])  # newest first, across three pages
        self.assertEqual(len(list(c.list(labels={"batch": batch}, limit=2))), 2)
        self.assertEqual([j.id for j in c.list(labels={"batch": batch, "n": "1"})], [ids[1]])
        for i in ids:
            c.wait(i)
        self.assertEqual(sorted(j.id for j in c.list(state="succeeded", labels={"batch": batch})),
                         sorted(ids))
        self.assertEqual(list(c.list(state="failed", labels={"batch": batch})), [])
        with self.assertRaises(ValueError):
            list(c.list(state="finished"))

    def test_watch_resumes_after_a_dropped_connection(self):
        proxy = Proxy(self.daemon.address)
        self.addCleanup(proxy.close)
        c = self.client(proxy.address, retry_for=60)
        job = c.submit(slow_scenario())
        watch = c.watch(job.id)
        sequences, kinds, cut_at = [], [], None
        for event in watch:
            sequences.append(event.sequence)
            kinds.append(event.WhichOneof("kind"))
            if cut_at is None and kinds[-1] == "progress":
                # The daemon is "down" for half a second while the job runs on.
                cut_at = len(sequences)
                proxy.refuse(True)
                proxy.cut()
                threading.Timer(0.5, proxy.refuse, args=(False,)).start()
        self.assertIsNotNone(cut_at)
        self.assertGreater(len(sequences), cut_at, "no event came after the cut")
        self.assertEqual(sequences, list(range(1, len(sequences) + 1)))  # no gap, no repeat
        self.assertEqual(kinds[-1], "outcome")
        self.assertEqual(watch.outcome.state, ldem.client.State.SUCCEEDED)
        self.assertGreaterEqual(watch.reconnects, 1)
        self.assertGreaterEqual(proxy.accepted, 2)
        # A watch from a later sequence starts there.
        later = [e.sequence for e in c.watch(job.id, from_sequence=cut_at)]
        self.assertEqual(later, sequences[cut_at - 1:])

    def test_fetch_interrupted_then_resumed_from_the_partial_file(self):
        c = self.client()
        job = c.submit(SMALL).wait()
        target = self.out("result.h5")

        def interrupt(done, total):
            raise Interrupted  # as Ctrl-C in a notebook after the first chunk

        with self.assertRaises(Interrupted):
            c.fetch(job.id, target, progress=interrupt)
        partial = target + ".partial"
        self.assertFalse(os.path.exists(target))
        have = os.path.getsize(partial)
        self.assertGreater(have, 0)
        self.assertLess(have, job.result.size_bytes)
        seen = []
        res = c.fetch(job.id, target, progress=lambda done, total: seen.append((done, total)))
        self.assertEqual(res.download.resumed_from, have)
        self.assertEqual(seen[0][0], have + 8192)
        self.assertEqual(seen[-1], (job.result.size_bytes, job.result.size_bytes))
        self.assertEqual(sha256_of(target), job.result.sha256)
        self.assertFalse(os.path.exists(partial))

    def test_fetch_resumes_a_broken_stream_by_itself(self):
        proxy = Proxy(self.daemon.address, throttle=0.002)
        self.addCleanup(proxy.close)
        c = self.client(proxy.address, retry_for=30)
        job = c.submit(SMALL).wait()
        calls = []

        def cut_once(done, total):
            calls.append(done)
            if len(calls) == 1:
                proxy.cut()

        res = c.fetch(job.id, self.out("cut.h5"), progress=cut_once)
        self.assertEqual(sha256_of(res.path), job.result.sha256)
        self.assertGreaterEqual(proxy.accepted, 2)
        self.assertEqual(calls, sorted(calls))

    def test_fetch_starts_afresh_when_the_partial_file_is_of_another_file(self):
        c = self.client()
        job = c.submit(SMALL).wait()
        target = self.out("other.h5")
        os.makedirs(os.path.dirname(target), exist_ok=True)
        with open(target + ".partial", "wb") as f:
            f.write(b"not the result" * 100)
        res = c.fetch(job.id, target)
        self.assertEqual(res.download.resumed_from, 0)
        self.assertEqual(sha256_of(target), job.result.sha256)

    def test_cancel_a_running_job(self):
        c = self.client()
        job = c.submit(slow_scenario(end_time=20.0))
        with job.watch() as watch:
            for event in watch:
                if event.WhichOneof("kind") == "progress":
                    break
        self.assertEqual(job.cancel().id, job.id)
        with self.assertRaises(ldem.JobCancelled):
            job.wait()
        self.assertEqual(job.refresh().state, "CANCELLED")
        with self.assertRaises(ldem.FailedPrecondition):
            job.cancel()
        with self.assertRaises(ldem.JobCancelled):
            job.fetch(self.out())
        self.assertEqual(job.wait(raise_on_failure=False).state, "CANCELLED")

    def test_fetch_of_an_unfinished_job_is_failed_precondition(self):
        c = self.client()
        job = c.submit(slow_scenario(end_time=20.0))
        with self.assertRaises(ldem.FailedPrecondition):
            job.fetch(self.out())
        job.delete()
        with self.assertRaises(ldem.NotFound):
            job.refresh()

    def test_invalid_scenario_names_the_field(self):
        c = self.client()
        s = ldem.load(SMALL)
        s.domain.cell_size = -0.5
        s.materials[0].poisson_ratio = 0.5
        with self.assertRaises(ldem.ScenarioInvalid) as caught:
            c.submit(s)
        e = caught.exception
        fields = [v.field for v in e.violations]
        self.assertIn("domain.cell_size", fields)
        self.assertIn("materials[0].poisson_ratio", fields)
        self.assertEqual((e.code, e.reason), ("INVALID_ARGUMENT", "INVALID_SCENARIO"))
        self.assertIn("domain.cell_size", str(e))
        report = c.validate(s)
        self.assertFalse(report.valid)
        self.assertIn("domain.cell_size", [p.field for p in report.problems])
        with self.assertRaises(ldem.ScenarioInvalid):
            report.raise_if_invalid()

    def test_validate_reports_derived_quantities(self):
        report = self.client().validate(SMALL)
        self.assertTrue(report.valid, str(report))
        # The scenario file's header: 120 cells, 351 nodes, 1790 bars.
        self.assertEqual((report.derived["cells"], report.derived["nodes"],
                          report.derived["bars"]), (120, 351, 1790))
        self.assertAlmostEqual(report.derived["lambda_min"], 5.05, places=2)
        self.assertEqual(report.problems, [])
        self.assertIs(report.raise_if_invalid(), report)

    def test_syntax_error_names_the_line(self):
        with self.assertRaises(ldem.ScenarioInvalid) as caught:
            self.client().submit('name: "x"\nno_such_field: 3\n')
        self.assertEqual(caught.exception.reason, "SYNTAX")
        self.assertIn("2:", str(caught.exception))

    def test_unknown_job_is_not_found(self):
        c = self.client()
        for call in (c.get, c.cancel, c.delete, lambda i: list(c.watch(i)),
                     lambda i: c.fetch(i, self.out())):
            with self.subTest(call=call):
                with self.assertRaises(ldem.NotFound) as caught:
                    call("0123456789abcdef0123456789abcdef")
                self.assertEqual(caught.exception.code, "NOT_FOUND")
                self.assertEqual(caught.exception.reason, "JOB_NOT_FOUND")

    def test_requests_are_retried_while_the_server_is_unavailable(self):
        proxy = Proxy(self.daemon.address)
        proxy.refuse(True)
        self.addCleanup(proxy.close)
        threading.Timer(0.6, proxy.refuse, args=(False,)).start()
        # Waits of up to 0.25, 0.5, 1 and 2 s for the connection: it is back in the third.
        job = self.client(proxy.address, retries=4).submit(SMALL)
        self.assertEqual(job.state, "QUEUED")
        self.assertEqual(proxy.accepted, 1)

    def test_unreachable_server_names_the_address(self):
        proxy = Proxy(self.daemon.address)
        proxy.refuse(True)
        self.addCleanup(proxy.close)
        c = self.client(proxy.address, retries=1, timeout=2)
        started = time.monotonic()
        with self.assertRaises(ldem.Unavailable) as caught:
            c.get("anything")
        self.assertLess(time.monotonic() - started, 10)
        self.assertIn(proxy.address + " (from server=)", str(caught.exception))


class RestartTest(DaemonTestCase):
    daemon_flags = ("--checkpoint-interval", "0.2")

    def test_watch_and_wait_go_on_across_a_daemon_restart(self):
        c = self.client(retry_for=60)
        job = c.submit(slow_scenario(end_time=1.2))
        watch = c.watch(job.id)
        sequences, states = [], []
        for event in watch:
            sequences.append(event.sequence)
            if event.WhichOneof("kind") == "state_change":
                states.append((ldem.client.State.Name(event.state_change.state),
                               event.state_change.attempt))
            if len(states) == 2 and event.WhichOneof("kind") == "progress":
                threading.Thread(target=self.daemon.restart, args=(0.5,)).start()
                states.append(("restart", 0))
        self.assertEqual(sequences, list(range(1, len(sequences) + 1)))
        self.assertGreaterEqual(watch.reconnects, 1)
        # The worker ran on through the restart and was re-adopted: one attempt.
        self.assertEqual(states, [("QUEUED", 0), ("RUNNING", 1), ("restart", 0),
                                  ("SUCCEEDED", 1)])
        self.assertEqual(job.wait().attempt, 1)


class LimitsTest(DaemonTestCase):
    # A node limit between the small scenario's 351 nodes and the slow one's;
    # workers with too little memory to run, tried once.
    daemon_flags = ("--max-nodes", "1000", "--worker-memory-limit", "30000000",
                    "--max-attempts", "1")

    def test_over_the_node_limit_is_resource_exhausted(self):
        with self.assertRaises(ldem.ResourceExhausted) as caught:
            self.client().submit(slow_scenario())
        e = caught.exception
        self.assertEqual((e.code, e.reason), ("RESOURCE_EXHAUSTED", "OVER_LIMIT"))
        self.assertEqual(e.metadata["limit"], "1000")
        self.assertIn("limit is 1000", str(e))

    def test_a_failed_job_raises_job_failed_with_the_reason(self):
        job = self.client().submit(SMALL)
        with self.assertRaises(ldem.JobFailed) as caught:
            job.wait()
        e = caught.exception
        self.assertEqual(e.job_id, job.id)
        self.assertEqual(job.refresh().state, "FAILED")
        self.assertTrue(e.reason)
        self.assertEqual(e.reason, job.failure.reason)
        with self.assertRaises(ldem.JobFailed):
            job.fetch(self.out())


class SecureTest(DaemonTestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="ldem_py_secure_")
        cls.env = clean_environment(os.path.join(cls.dir, "home"))
        cls.cert, key = self_signed_certificate(cls.dir)
        tokens = os.path.join(cls.dir, "tokens")
        with open(tokens, "w", encoding="utf-8") as f:
            f.write("# token owner\nalice-token-5b7e31c0 alice\nbob-token-0d94aa17 bob\n")
        os.chmod(tokens, 0o600)
        cls.alice = os.path.join(cls.dir, "alice.token")
        with open(cls.alice, "w", encoding="utf-8") as f:
            f.write("alice-token-5b7e31c0\n")
        os.chmod(cls.alice, 0o600)
        cls.daemon = Daemon("--tls-cert", cls.cert, "--tls-key", key, "--tokens-file", tokens)

    def test_tls_and_tokens(self):
        alice = self.client(ca_cert=self.cert, token_file=self.alice)
        self.assertTrue(alice.settings.tls)
        job = alice.submit(SMALL).wait()
        self.assertEqual(job.owner, "alice")
        res = alice.fetch(job.id, self.out() + "/")
        self.assertEqual(sha256_of(res.path), job.result.sha256)
        by_name = self.client(ca_cert=self.cert, token="alice-token-5b7e31c0", tls_server_name="localhost")
        self.assertIn(job.id, [j.id for j in by_name.list()])
        # Another owner's job does not exist for bob; a wrong or no token is refused.
        with self.assertRaises(ldem.NotFound):
            self.client(ca_cert=self.cert, token="bob-token-0d94aa17").get(job.id)
        for token in ("wrong", None):
            with self.subTest(token=token), self.assertRaises(ldem.Unauthenticated):
                self.client(ca_cert=self.cert, token=token).get(job.id)

    def test_settings_from_environment_and_config_file(self):
        home = self.env["HOME"]
        os.makedirs(os.path.join(home, ".config", "ldem"), exist_ok=True)
        shutil.copy(self.cert, os.path.join(home, "ca.pem"))
        with open(os.path.join(home, ".config", "ldem", "config"), "w", encoding="utf-8") as f:
            f.write(f"server = {self.daemon.address}\nca_cert = ~/ca.pem\ntoken = bob-token-0d94aa17\n")
        self.addCleanup(os.remove, os.path.join(home, ".config", "ldem", "config"))
        from_file = ldem.Client(env=self.env)
        self.addCleanup(from_file.close)
        self.assertTrue(from_file.settings.tls)
        self.assertEqual(from_file.settings.server_from.rsplit(":", 1)[1], "1")
        # LDEM_TOKEN comes before the file's token.
        from_env = ldem.Client(env=dict(self.env, LDEM_TOKEN="alice-token-5b7e31c0"))
        self.addCleanup(from_env.close)
        self.assertEqual(from_env.settings.token_from, "LDEM_TOKEN")
        job = from_env.submit(SMALL)
        self.assertEqual(job.owner, "alice")
        self.assertEqual(from_file.submit(SMALL).owner, "bob")
        self.assertNotIn(job.id, [j.id for j in from_file.list()])

    def test_plaintext_client_cannot_talk_to_a_tls_server(self):
        with self.assertRaises(ldem.Unavailable):
            self.client(token="alice-token-5b7e31c0", timeout=3, retries=0).list().__next__()

    def test_missing_ca_certificate_is_not_found(self):
        missing = os.path.join(self.dir, "none.pem")
        with self.assertRaises(ldem.NotFound) as caught:
            self.client(ca_cert=missing)
        self.assertIn("none.pem", str(caught.exception))

    def test_token_file_others_can_read_gives_a_warning(self):
        loose = os.path.join(self.dir, "loose.token")
        with open(loose, "w", encoding="utf-8") as f:
            f.write("alice-token")
        os.chmod(loose, 0o644)
        self.assertTrue(os.stat(loose).st_mode & stat.S_IROTH)
        with self.assertWarnsRegex(UserWarning, "can be read by other users"):
            self.client(ca_cert=self.cert, token_file=loose)


class StoppingServerTest(unittest.TestCase):
    """A server that ends calls CANCELLED, as gRPC does to calls that arrive
    while a daemon stops (after which the daemon is back): the Python client
    tries again; ldemctl says the server was stopping, exit 4 (unreachable)."""

    def setUp(self):
        import subprocess
        from concurrent import futures

        import grpc
        from ldem.v1 import service_pb2

        self.subprocess = subprocess
        self.calls = 0
        self.cancel_first = 1

        def get_job(request, context):
            self.calls += 1
            if self.calls <= self.cancel_first:
                context.abort(grpc.StatusCode.CANCELLED, "CANCELLED")
            return service_pb2.Job(job_id=request.job_id, state=service_pb2.Job.SUCCEEDED)

        handler = grpc.method_handlers_generic_handler("ldem.v1.JobService", {
            "GetJob": grpc.unary_unary_rpc_method_handler(
                get_job, request_deserializer=service_pb2.GetJobRequest.FromString,
                response_serializer=service_pb2.Job.SerializeToString)})
        self.server = grpc.server(futures.ThreadPoolExecutor(max_workers=2))
        self.server.add_generic_rpc_handlers((handler,))
        self.address = "127.0.0.1:%d" % self.server.add_insecure_port("127.0.0.1:0")
        self.server.start()
        self.addCleanup(self.server.stop, None)
        self.dir = tempfile.mkdtemp(prefix="ldem_py_stopping_")
        self.addCleanup(shutil.rmtree, self.dir, True)
        self.env = clean_environment(os.path.join(self.dir, "home"))

    def test_the_python_client_tries_a_cancelled_call_again(self):
        with ldem.Client(self.address, env=self.env) as c:
            self.assertEqual(c.get("j1").state, "SUCCEEDED")
        self.assertEqual(self.calls, 2)

    def test_ldemctl_says_the_server_was_stopping(self):
        from fixture import LDEMCTL
        self.cancel_first = 1000
        # A whole id (32 hex digits): a shorter one is a prefix that ldemctl would look up
        # with ListJobs, which this server does not have.
        ran = self.subprocess.run([LDEMCTL, "--server", self.address, "get", "0" * 32],
                                  capture_output=True, text=True, env=self.env, timeout=60)
        self.assertEqual(ran.returncode, 4, ran.stderr)
        self.assertIn("ended the call as it was stopping", ran.stderr)
        self.assertIn("run the command again", ran.stderr)


if __name__ == "__main__":
    unittest.main()
