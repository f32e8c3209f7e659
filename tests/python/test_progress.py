# SPDX-License-Identifier: Apache-2.0
"""The progress displays of Job.wait and fetch: one redrawn line on a
terminal, throttled timestamped lines elsewhere, and in Jupyter an updated
display (here a stand-in for IPython's kernel, with ipywidgets hidden)."""
import io
import sys
import types
import unittest
from unittest import mock

from ldem import progress


class Tty(io.StringIO):
    def isatty(self):
        return True


class Displays(unittest.TestCase):
    def test_terminal_redraws_one_line(self):
        out = Tty()
        d = progress.display(True, out)
        for i in range(1, 11):
            d.update(i / 10, f"step {i}")
        d.close()
        text = out.getvalue()
        self.assertNotIn("\n", text.rstrip("\n"))  # one line, redrawn with \r
        self.assertIn("[" + "#" * 28 + "] 100.0%  step 10", text)

    def test_plain_lines_are_throttled_but_end_complete(self):
        out = io.StringIO()
        d = progress.display(True, out)
        for i in range(1, 101):
            d.update(i / 100, f"step {i}")
        lines = out.getvalue().splitlines()
        self.assertEqual(len(lines), 2)  # the first, then none for 2 s but the last
        self.assertTrue(lines[-1].endswith("100.0%  step 100"), lines)
        self.assertRegex(lines[0], r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ ")

    def test_disabled_writes_nothing(self):
        out = Tty()
        d = progress.display(False, out)
        d.update(0.5, "x")
        d.message("y")
        d.close()
        self.assertEqual(out.getvalue(), "")

    def test_jupyter_without_ipywidgets_updates_a_display(self):
        handle = mock.Mock()
        shown = []

        def display(obj, display_id=False):
            shown.append(obj)
            return handle

        ZMQInteractiveShell = type("ZMQInteractiveShell", (), {})
        ipython = types.ModuleType("IPython")
        ipython.get_ipython = lambda: ZMQInteractiveShell()
        ipython_display = types.ModuleType("IPython.display")
        ipython_display.display = display
        with mock.patch.dict(sys.modules, {"IPython": ipython, "IPython.display": ipython_display,
                                           "ipywidgets": None}):
            d = progress.display(True, Tty())
            d.update(0.25, "quarter")
            d.update(1.0, "done")
            d.close()
        self.assertEqual(shown, [""])
        self.assertEqual(handle.update.call_args_list,
                         [mock.call(" 25.0%  quarter"), mock.call("100.0%  done")])


if __name__ == "__main__":
    unittest.main()
