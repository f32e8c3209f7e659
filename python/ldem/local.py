# SPDX-License-Identifier: Apache-2.0
"""The validator on this machine, without a daemon: `ldemctl validate` on the
scenario, its report as the same ValidationReport that Client.validate
returns."""
import json
import os
import shutil
import subprocess
import tempfile
from typing import Optional

from .client import ValidationReport
from .errors import _BY_CODE, FieldViolation, LdemError, NotFound
from .scenario import ScenarioLike, as_scenario, save

_DERIVED = ("cells", "nodes", "bars", "memory_estimate_bytes", "dt", "dt_limit", "steps",
            "lambda_min", "cells_per_wavelength")


def find_ldemctl(given: Optional[str] = None) -> str:
    """`given`, else $LDEMCTL, else the build tree's (<build>/client/ldemctl
    beside <build>/python/ldem), else ldemctl on PATH."""
    built = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "client",
                         "ldemctl")
    for candidate in (given, os.environ.get("LDEMCTL"), os.path.normpath(built),
                      shutil.which("ldemctl")):
        if candidate and os.access(candidate, os.X_OK):
            return candidate
    raise NotFound("ldemctl not found: give ldemctl=, set LDEMCTL or put it on PATH",
                   reason="LDEMCTL_NOT_FOUND")


def validate(scenario: ScenarioLike, ldemctl: Optional[str] = None) -> ValidationReport:
    """The validator's report on `scenario` (as for Client.submit), computed
    here by `ldemctl validate`: every problem with its field path, or the
    derived quantities (summary: what `ldemctl validate` prints)."""
    program = find_ldemctl(ldemctl)
    with tempfile.TemporaryDirectory(prefix="ldem_validate_") as directory:
        path = save(as_scenario(scenario), os.path.join(directory, "scenario.textproto"))
        done = subprocess.run([program, "-o", "json", "validate", path], capture_output=True,
                              text=True)
        try:
            answer = json.loads(done.stdout)
        except json.JSONDecodeError:
            raise LdemError(f"{program} validate failed (exit {done.returncode}): "
                            f"{done.stderr.strip()}", reason="LDEMCTL_FAILED") from None
        if not answer.get("ok"):
            if answer.get("reason") != "INVALID_SCENARIO":
                # e.g. RESOURCE_EXHAUSTED: too large for this machine
                code = answer.get("code", "LOCAL")
                error = {c.name: cls for c, cls in _BY_CODE.items()}.get(code, LdemError)
                raise error(answer.get("message", ""), code=code, reason=answer.get("reason", ""))
            problems = [FieldViolation(v["field"], v["reason"]) for v in answer["violations"]]
            return ValidationReport(False, problems, [], {}, "")
        summary = subprocess.run([program, "validate", path], capture_output=True, text=True)
        text = summary.stdout.split("\n", 1)[1] if "\n" in summary.stdout else ""
        return ValidationReport(True, [], list(answer.get("warnings", [])),
                                {k: answer[k] for k in _DERIVED if k in answer}, text.rstrip())
