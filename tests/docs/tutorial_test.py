#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
#
# Sample run (ctest docs.tutorial passes the build's client directory):
#   tests/docs/tutorial_test.py build/release/client .
#
# Description: runs docs/tutorial.md as a user would and fails where the page
# and the program part. In order, every ```sh block whose first line is
# `# tutorial-step` runs under bash -e in one temporary directory that holds
# the repository's examples/, with ldemctl first on PATH; any non-zero exit
# fails. The ```text block that follows a step (before the next step) is the
# output the page promises: each of its lines must appear in the step's
# output, in order, spaces collapsed; `...` stands for lines left out, and a
# line ending in ` ...` for the end of a line (a wall time). Every ```textproto
# block must appear verbatim in a file of examples/tutorial/. Then what the
# page says the user sees: no warnings for the ground scenario, and r_uz < 1
# at every point behind the wall and the trench.
import csv
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

STEP_MARK = "# tutorial-step"


def blocks(markdown):
    """(language, text) of each fenced block, in order."""
    return [(m.group(1), m.group(2))
            for m in re.finditer(r"^```(\w*)\n(.*?)^```$", markdown, re.S | re.M)]


def squash(line):
    return " ".join(line.split())


def check_output(expected, actual, step):
    """Returns the problems: each expected line found in order in `actual`."""
    lines = [squash(line) for line in actual.splitlines()]
    at = 0
    for want in expected.splitlines():
        want = squash(want)
        if want in ("", "..."):
            continue
        prefix = want[:-4] if want.endswith(" ...") else None
        for i in range(at, len(lines)):
            if lines[i] == want or (prefix is not None and lines[i].startswith(prefix)):
                at = i + 1
                break
        else:
            return [f"step {step}: the page shows\n    {want}\n  which its output lacks"
                    f" (after line {at}):\n{actual}"]
    return []


def r_uz_behind(path):
    """r_uz at the points behind the barrier (x' > 0) of a compare CSV."""
    with open(path, newline="") as f:
        return [float(row["r_uz"]) for row in csv.DictReader(f) if float(row["x_prime"]) > 0]


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: tutorial_test.py LDEMCTL_DIR SOURCE_DIR")
    bin_dir, source = Path(sys.argv[1]).resolve(), Path(sys.argv[2]).resolve()
    page = (source / "docs/tutorial.md").read_text()
    examples = [p.read_text() for p in sorted((source / "examples/tutorial").glob("*.textproto"))]
    problems = []
    steps = []  # [command, expected output or None]
    for language, text in blocks(page):
        if language == "textproto" and not any(text in e for e in examples):
            problems.append(f"this textproto block is in no examples/tutorial/ file:\n{text}")
        elif language == "sh" and text.startswith(STEP_MARK + "\n"):
            steps.append([text, None])
        elif language == "text" and steps and steps[-1][1] is None:
            steps[-1][1] = text
    if len(steps) < 5:
        problems.append(f"only {len(steps)} `{STEP_MARK}` blocks in docs/tutorial.md")

    env = dict(os.environ, PATH=f"{bin_dir}{os.pathsep}/usr/bin{os.pathsep}{os.environ.get('PATH', '')}")
    outputs = []
    with tempfile.TemporaryDirectory(prefix="ldem-tutorial-") as work:
        os.symlink(source / "examples", Path(work) / "examples")
        for number, (command, expected) in enumerate(steps, 1):
            started = time.monotonic()
            done = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", command], cwd=work, env=env,
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            print(f"step {number}: exit {done.returncode} in {time.monotonic() - started:.1f} s:"
                  f" {command.splitlines()[1]}", flush=True)
            outputs.append(done.stdout)
            if done.returncode != 0:
                problems.append(f"step {number} exited {done.returncode}:\n{command}\n{done.stdout}")
                break
            if expected is not None:
                problems += check_output(expected, done.stdout, number)
        else:
            validate = next((o for (c, _), o in zip(steps, outputs)
                             if "ldemctl validate examples/tutorial/ground.textproto" in c), "")
            if not re.search(r"^\s*warnings:\s+none$", validate, re.M):
                problems.append(f"validate of the ground scenario shows warnings:\n{validate}")
            for name in ("barrier", "trench"):
                table = Path(work) / f"results/r_uz_{name}.csv"
                if not table.exists():
                    problems.append(f"no {table.name}: the page's compare steps changed")
                elif not all(r < 1 for r in r_uz_behind(table)):
                    problems.append(f"{table.name}: the {name} does not reduce u_z everywhere behind it")
    for p in problems:
        print("FAIL:", p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
