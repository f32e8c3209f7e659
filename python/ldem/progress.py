# SPDX-License-Identifier: Apache-2.0
"""Progress displays for Job.wait and fetch: a widget in Jupyter (ipywidgets,
else an updating text line), one redrawn line on a terminal, or plain
timestamped lines at most every few seconds otherwise (a log, a pipe)."""
import sys
import time


def _in_jupyter() -> bool:
    try:
        from IPython import get_ipython
    except ImportError:
        return False
    shell = get_ipython()
    return shell is not None and type(shell).__name__ == "ZMQInteractiveShell"


class _Terminal:
    def __init__(self, stream, width=28):
        self.stream, self.width, self.last = stream, width, 0.0

    def update(self, fraction, text):
        now = time.monotonic()
        if now - self.last < 0.1 and fraction < 1:
            return
        self.last = now
        filled = int(round(self.width * max(0.0, min(1.0, fraction))))
        bar = "#" * filled + "." * (self.width - filled)
        self.stream.write(f"\r[{bar}] {100 * fraction:5.1f}%  {text}\x1b[K")
        self.stream.flush()

    def message(self, text):
        self.stream.write(f"\r\x1b[K{text}\n")
        self.stream.flush()

    def close(self):
        self.stream.write("\n")
        self.stream.flush()


class _Lines:
    def __init__(self, stream, every=2.0):
        self.stream, self.every, self.last = stream, every, -1e300

    def update(self, fraction, text):
        now = time.monotonic()
        if now - self.last < self.every and fraction < 1:
            return
        self.last = now
        self.message(f"{100 * fraction:5.1f}%  {text}")

    def message(self, text):
        stamp = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
        self.stream.write(f"{stamp} {text}\n")
        self.stream.flush()

    def close(self):
        pass


class _Notebook:
    def __init__(self):
        from IPython.display import display
        try:
            import ipywidgets
            self.bar = ipywidgets.FloatProgress(min=0.0, max=1.0)
            self.label = ipywidgets.Label()
            display(ipywidgets.HBox([self.bar, self.label]))
            self.handle = None
        except ImportError:
            self.bar = None
            self.handle = display("", display_id=True)
        self.last = 0.0

    def update(self, fraction, text):
        now = time.monotonic()
        if now - self.last < 0.2 and fraction < 1:
            return
        self.last = now
        line = f"{100 * fraction:5.1f}%  {text}"
        if self.bar is not None:
            self.bar.value, self.label.value = fraction, line
        else:
            self.handle.update(line)

    def message(self, text):
        print(text)

    def close(self):
        pass


class _Silent:
    def update(self, fraction, text):
        pass

    def message(self, text):
        pass

    def close(self):
        pass


def display(enabled: bool, stream=None):
    """The display for this place: Jupyter, a terminal, or plain lines; a
    silent one when not `enabled`."""
    if not enabled:
        return _Silent()
    stream = stream or sys.stderr
    if _in_jupyter():
        return _Notebook()
    if hasattr(stream, "isatty") and stream.isatty():
        return _Terminal(stream)
    return _Lines(stream)
