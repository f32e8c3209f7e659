# SPDX-License-Identifier: Apache-2.0
"""`pip install --no-build-isolation --no-deps ./python` into a virtual
environment over Debian's packages, offline, as python/README.md says: the
installed package imports from elsewhere, with its stubs and the project's
version."""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

from fixture import SOURCE_DIR


class PipInstall(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="ldem_py_install_")
        self.addCleanup(shutil.rmtree, self.dir, True)

    def test_installs_from_the_source_tree(self):
        # A copy of what the install reads, so that its build files stay out of the tree.
        src = os.path.join(self.dir, "src")
        shutil.copytree(os.path.join(SOURCE_DIR, "python"), os.path.join(src, "python"),
                        ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))
        shutil.copytree(os.path.join(SOURCE_DIR, "proto"), os.path.join(src, "proto"))
        shutil.copy(os.path.join(SOURCE_DIR, "CMakeLists.txt"), src)
        venv = os.path.join(self.dir, "venv")
        subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", venv], check=True)
        env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        done = subprocess.run([os.path.join(venv, "bin", "pip"), "install", "--no-index",
                               "--no-build-isolation", "--no-deps", os.path.join(src, "python")],
                              env=env, capture_output=True, text=True)
        self.assertEqual(done.returncode, 0, done.stdout + done.stderr)
        probe = ("import ldem, ldem.v1.service_pb2_grpc as g; "
                 "print(ldem.__version__); print(ldem.__file__); print(g.JobServiceStub.__name__)")
        done = subprocess.run([os.path.join(venv, "bin", "python"), "-c", probe], env=env,
                              cwd=self.dir, capture_output=True, text=True)
        self.assertEqual(done.returncode, 0, done.stderr)
        version, where, stub = done.stdout.split()
        with open(os.path.join(SOURCE_DIR, "CMakeLists.txt"), encoding="utf-8") as f:
            project = re.search(r"project\(ldem VERSION ([0-9.]+)", f.read()).group(1)
        self.assertEqual(version, project)
        self.assertTrue(where.startswith(venv), where)
        self.assertEqual(stub, "JobServiceStub")


if __name__ == "__main__":
    unittest.main()
