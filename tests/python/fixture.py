# SPDX-License-Identifier: Apache-2.0
"""What the Python package's tests share: the binaries under test (from the
environment: LDEMD, LDEMCTL, LDEM_SOURCE_DIR, set by tests/CMakeLists.txt), a
real ldemd on a loopback port in a temporary data directory, a TCP proxy in
front of it whose connections a test can cut, a self-signed certificate, and
small scenarios."""
import os
import signal
import shutil
import socket
import subprocess
import tempfile
import threading
import time

import ldem

LDEMD = os.environ.get("LDEMD", "")
LDEMCTL = os.environ.get("LDEMCTL", "")
SOURCE_DIR = os.environ.get("LDEM_SOURCE_DIR",
                            os.path.dirname(os.path.dirname(os.path.dirname(
                                os.path.abspath(__file__)))))
SMALL = os.path.join(SOURCE_DIR, "tests", "data", "small_valid.textproto")


def clean_environment(home: str) -> dict:
    """os.environ without LDEM_* and with HOME / XDG_CONFIG_HOME in `home`, so
    that no user's config file or token leaks into a test."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("LDEM_")}
    env["HOME"] = home
    env["XDG_CONFIG_HOME"] = os.path.join(home, ".config")
    return env


def slow_scenario(end_time: float = 0.6) -> ldem.Scenario:
    """small_valid on a larger grid (24 x 4 x 16 cells, 3661 nodes) run for
    longer: a job that stays RUNNING for about a second per 1 s of end_time."""
    s = ldem.load(SMALL)
    s.name = "slow"
    s.domain.cells_x, s.domain.cells_y, s.domain.cells_z = 24, 4, 16
    s.domain.origin.y = -1.0
    s.excitations[0].prescribed_displacement.point.z = 7.75
    s.outputs.probes[0].point.z = 7.75
    s.outputs.lines[0].start.z = s.outputs.lines[0].end.z = 8.0
    s.time.end_time = end_time
    del s.outputs.snapshot_times[:]
    return s


def read_port(path: str) -> int:
    """The port in ldemd's port file; 0 while there is none."""
    try:
        with open(path, encoding="utf-8") as f:
            return int(f.read().strip() or 0)
    except FileNotFoundError:
        return 0


class Daemon:
    """ldemd on 127.0.0.1 (port 0: the daemon picks one and writes it to
    <data dir>/ldemd.port), worker-threads 1, in its own temporary directory;
    restart() brings it back on the same port with the same data."""

    def __init__(self, *flags: str, config_text: str = ""):
        self.dir = tempfile.mkdtemp(prefix="ldem_py_")
        self.data_dir = os.path.join(self.dir, "data")
        self.log_path = os.path.join(self.dir, "ldemd.log")
        self.args = ["--data-dir", self.data_dir, "--worker-threads", "1", "--log-level", "warn",
                     "--progress-interval", "0.05", *flags]
        if config_text:
            config = os.path.join(self.dir, "ldemd.textproto")
            with open(config, "w", encoding="utf-8") as f:
                f.write(config_text)
            self.args += ["--config", config]
        self.log = open(self.log_path, "ab")
        self.port = self._start("127.0.0.1:0")
        self.address = f"127.0.0.1:{self.port}"

    def _start(self, listen: str) -> int:
        port_file = os.path.join(self.data_dir, "ldemd.port")
        if os.path.exists(port_file):
            os.remove(port_file)
        self.process = subprocess.Popen([LDEMD, "--listen", listen, *self.args],
                                        stdout=self.log, stderr=self.log)
        deadline = time.monotonic() + 30
        while not read_port(port_file):
            if self.process.poll() is not None or time.monotonic() > deadline:
                raise RuntimeError("ldemd did not start:\n" + self.read_log())
            time.sleep(0.05)
        return read_port(port_file)

    def read_log(self) -> str:
        with open(self.log_path, encoding="utf-8", errors="replace") as f:
            return f.read()

    def _terminate(self):
        if self.process.poll() is None:
            self.process.terminate()  # graceful: running workers go on, to be re-adopted
            try:
                self.process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()

    def restart(self, down_for: float = 0.0, kill: bool = False):
        """SIGTERM (or, with `kill`, SIGKILL) and start again on the same port."""
        if kill:
            self.process.kill()
            self.process.wait()
        else:
            self._terminate()
        time.sleep(down_for)
        if self._start(self.address) != self.port:
            raise RuntimeError("ldemd came back on another port")

    def workers(self) -> list:
        """The worker processes of this daemon's data directory (they outlive
        the daemon): those whose event spool, fd 4, lies in it."""
        pids = []
        for entry in os.listdir("/proc"):
            if not entry.isdigit():
                continue
            try:
                if os.readlink(f"/proc/{entry}/fd/4").startswith(self.data_dir + "/"):
                    pids.append(int(entry))
            except OSError:
                pass
        return pids

    def stop(self):
        self._terminate()
        for pid in self.workers():
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        self.log.close()
        shutil.rmtree(self.dir, ignore_errors=True)


class Proxy:
    """A TCP proxy on a free loopback port to `target` ("host:port"). cut()
    closes every connection through it; while refusing (refuse(True)) new
    connections are closed at once, as if the daemon were down. `throttle`:
    seconds to wait after passing each 4 kB towards the client, so that a
    stream is still in flight when a test cuts it."""

    def __init__(self, target: str, throttle: float = 0.0):
        self.throttle = throttle
        host, port = target.rsplit(":", 1)
        self.target = (host, int(port))
        self.listener = socket.socket()
        self.listener.bind(("127.0.0.1", 0))
        self.listener.listen(16)
        self.address = "127.0.0.1:%d" % self.listener.getsockname()[1]
        self.connections = []
        self.refusing = False
        self.accepted = 0  # connections passed on to the target
        self.lock = threading.Lock()
        self.closed = False
        threading.Thread(target=self._accept, daemon=True).start()

    def _accept(self):
        while not self.closed:
            try:
                client, _ = self.listener.accept()
            except OSError:
                return
            if self.refusing:
                client.close()
                continue
            server = socket.create_connection(self.target)
            with self.lock:
                self.connections += [client, server]
                self.accepted += 1
            for a, b, pause in ((client, server, 0.0), (server, client, self.throttle)):
                threading.Thread(target=self._pump, args=(a, b, pause), daemon=True).start()

    @staticmethod
    def _pump(source, sink, pause):
        try:
            while True:
                data = source.recv(4096 if pause else 65536)
                if not data:
                    break
                sink.sendall(data)
                time.sleep(pause)
        except OSError:
            pass
        for s in (source, sink):
            try:
                s.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass

    def refuse(self, refusing: bool):
        self.refusing = refusing

    def cut(self):
        with self.lock:
            connections, self.connections = self.connections, []
        for s in connections:
            try:
                s.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass
            s.close()

    def close(self):
        self.closed = True
        self.listener.close()
        self.cut()


def self_signed_certificate(directory: str):
    """(cert.pem, key.pem) for localhost and 127.0.0.1, made with openssl."""
    cert, key = os.path.join(directory, "cert.pem"), os.path.join(directory, "key.pem")
    subprocess.run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "1",
                    "-subj", "/CN=localhost", "-addext",
                    "subjectAltName=DNS:localhost,IP:127.0.0.1", "-keyout", key, "-out", cert],
                   check=True, capture_output=True)
    return cert, key
