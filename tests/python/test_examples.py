# SPDX-License-Identifier: Apache-2.0
"""examples/python/barrier_study.py top to bottom against a real ldemd: it
must write the r_uz table and figure, and its table must be what `ldemctl
compare` makes of the two results it fetched."""
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

from fixture import LDEMCTL, SOURCE_DIR, Daemon, clean_environment

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


class BarrierStudy(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="ldem_py_examples_")
        self.addCleanup(shutil.rmtree, self.dir, True)
        self.daemon = Daemon()
        self.addCleanup(self.daemon.stop)

    def test_runs_top_to_bottom(self):
        out = os.path.join(self.dir, "study") + "/"
        env = clean_environment(os.path.join(self.dir, "home"))
        env["LDEM_SERVER"] = self.daemon.address
        done = subprocess.run(
            [sys.executable, os.path.join(SOURCE_DIR, "examples", "python", "barrier_study.py"),
             "--out", out], env=env, capture_output=True, text=True, timeout=240)
        self.assertEqual(done.returncode, 0, done.stdout + done.stderr)
        with open(os.path.join(out, "r_uz.png"), "rb") as f:
            self.assertEqual(f.read(8), PNG_MAGIC)
        base = os.path.join(out, "sim2_baseline_mini.h5")
        barrier = os.path.join(out, "sim2_barrier_mini.h5")
        cli_csv = os.path.join(self.dir, "cli.csv")
        subprocess.run([LDEMCTL, "-q", "compare", base, barrier, "--origin", "10",
                        "--csv", cli_csv], check=True)
        with open(os.path.join(out, "r_uz.csv"), newline="", encoding="utf-8") as f:
            ours = list(csv.DictReader(f))
        with open(cli_csv, newline="", encoding="utf-8") as f:
            cli = list(csv.DictReader(f))
        self.assertEqual(len(ours), 50)  # the miniature's line has 50 points
        self.assertEqual(len(cli), len(ours))
        for a, b in zip(ours, cli):
            for column in ("x_prime", "x_prime_over_lambda_min", "r_uz"):
                x = float(a[column]) if a[column] else math.nan
                y = float(b[column]) if b[column] else math.nan
                self.assertTrue(x == y or (math.isnan(x) and math.isnan(y)),
                                f"{column}: {x} != {y}")
        # The barrier shields the ground just behind it (the paper's r_uz < 1).
        behind = [float(r["r_uz"]) for r in ours if 0.5 < float(r["x_prime"]) < 3]
        self.assertTrue(behind and max(behind) < 1.0, behind)


if __name__ == "__main__":
    unittest.main()
