"""pytest plugin loaded into the nbval run of a submission (by file, see ``runner._PYTEST_BOOT``).

It runs in the pytest process, never in the student's kernel, and does two things:

* it notices a kernel that died (``os._exit``, a segfault, the out-of-memory killer) while a cell
  ran. nbval by itself waits for the cell timeout and then reports a timeout; here the waits for
  kernel messages are cut into half-second slices, and between slices the kernel process is
  polled, so the cell fails at once with "the kernel died" and the rest of the notebook is not
  kept waiting;
* for every cell it appends a JSON line to ``$ROBOCOURSE_GRADE_LOG``: when the cell started, and
  when it ended with its outcome, a short message and whether the kernel died. The grader reads
  this log (and nbval's junit XML); unlike the XML, it survives the grader killing the run when
  the submission's time is up.
"""
from __future__ import annotations

import json
import os
import re
import time
from queue import Empty

import pytest

_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")
MAX_MESSAGE = 4000
SLICE = 0.5


def _log(record):
    path = os.environ.get("ROBOCOURSE_GRADE_LOG")
    if not path:
        return
    with open(path, "a", encoding="utf-8") as fh:
        fh.write(json.dumps(record) + "\n")
        fh.flush()


class KernelDied(Exception):
    """The kernel process ended while a cell was running."""


def _exit_code(kernel):
    try:
        return kernel.km.provisioner.process.returncode
    except Exception:  # noqa: BLE001
        return None


class _Guard:
    """Wraps ``kernel.get_message`` for one cell so that a dead kernel is noticed at once."""

    def __init__(self, kernel):
        self.kernel = kernel
        self.died = False
        self.exit_code = None
        self.stopped = False
        self.alive_at_start = self._alive_now()
        self._orig_get = kernel.get_message
        self._orig_stop = kernel.stop
        kernel.get_message = self._get_message
        kernel.stop = self._stop

    def _alive_now(self):
        try:
            return bool(self.kernel.km.is_alive())
        except Exception:  # noqa: BLE001
            return False

    def _alive(self):
        try:
            return bool(self.kernel.km.is_alive())
        except Exception:  # noqa: BLE001 - no kernel manager left: it is gone
            return False

    def _stop(self, *a, **k):
        self.stopped = True
        return self._orig_stop(*a, **k)

    def _get_message(self, stream, timeout=None):
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            step = SLICE if deadline is None else max(0.0, min(SLICE, deadline - time.monotonic()))
            try:
                return self._orig_get(stream, timeout=step)
            except Empty:
                if not self.stopped and not self._alive():
                    self.died = True
                    self.exit_code = _exit_code(self.kernel)
                    code = f" (exit code {self.exit_code})" if self.exit_code is not None else ""
                    raise KernelDied(f"The kernel died while this cell ran{code}.") from None
                if deadline is not None and time.monotonic() >= deadline:
                    raise

    def restore(self):
        self.kernel.get_message = self._orig_get
        self.kernel.stop = self._orig_stop
        if not self.died and not self.stopped and self.alive_at_start:
            try:
                alive = self.kernel.km.is_alive()
            except Exception:  # noqa: BLE001
                alive = True
            if not alive:
                self.died, self.exit_code = True, _exit_code(self.kernel)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_call(item):
    cell = getattr(item, "cell_num", None)
    kernel = getattr(getattr(item, "parent", None), "kernel", None)
    _log({"event": "start", "cell": cell, "t": time.time()})
    guard = None
    if kernel is not None and hasattr(kernel, "get_message") and hasattr(kernel, "stop"):
        guard = _Guard(kernel)
    try:
        yield
    finally:
        if guard is not None:
            guard.restore()
            item._robocourse_died = (guard.died, guard.exit_code)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    rep = outcome.get_result()
    cell = getattr(item, "cell_num", None)
    if cell is None:
        return
    if rep.when == "call" or (rep.when == "setup" and rep.outcome != "passed"):
        message = ""
        if call.excinfo is not None and rep.when == "call":
            if call.excinfo.errisinstance(KernelDied):
                message = str(call.excinfo.value)
            else:
                try:
                    message = str(item.repr_failure(call.excinfo))
                except Exception:  # noqa: BLE001
                    message = str(call.excinfo.value)
        elif rep.failed:
            message = str(rep.longrepr)
        message = _ANSI.sub("", message)[:MAX_MESSAGE]
        died, code = getattr(item, "_robocourse_died", (False, None))
        _log({"event": "end", "cell": cell, "t": time.time(), "when": rep.when,
              "outcome": rep.outcome, "xfail": hasattr(rep, "wasxfail"),
              "message": message, "died": bool(died), "exit_code": code})
