"""pytest plugin loaded (``-p course_lib.grading._nbval_hooks``) into the nbval run of a submission.

It runs in the pytest process, never in the student's kernel. For every notebook cell it appends
one JSON line to the file named by ``ROBOCOURSE_GRADE_LOG``: when the cell started, and when it
ended with its outcome, a short message and whether the kernel died while it ran. nbval itself
reports a dead kernel (``os._exit``, a segfault) as a cell timeout; this log tells them apart,
and it survives the grader killing the run when the submission's time is up (the junit XML is
only written at the end).
"""
from __future__ import annotations

import json
import os
import re
import threading
import time

import pytest

_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")
MAX_MESSAGE = 4000


def _log(record):
    path = os.environ.get("ROBOCOURSE_GRADE_LOG")
    if not path:
        return
    with open(path, "a", encoding="utf-8") as fh:
        fh.write(json.dumps(record) + "\n")
        fh.flush()


class _Watch:
    """Polls the kernel while a cell runs, to notice that it died (not stopped by nbval)."""

    def __init__(self, kernel):
        self.kernel = kernel
        self.died = False
        self.exit_code = None
        self.stopped_by_nbval = False
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        orig_stop = getattr(kernel, "stop", None)
        if orig_stop is not None:
            def stop(*a, **k):
                self.stopped_by_nbval = True
                return orig_stop(*a, **k)
            kernel.stop = stop
            self._orig_stop = orig_stop

    def _alive(self):
        try:
            return bool(self.kernel.is_alive())
        except Exception:  # noqa: BLE001
            return True

    def _run(self):
        while not self._stop.wait(0.2):
            if not self.stopped_by_nbval and not self._alive():
                self.died = True
                try:
                    proc = self.kernel.km.provisioner.process
                    self.exit_code = proc.returncode
                except Exception:  # noqa: BLE001
                    self.exit_code = None
                return

    def start(self):
        self._thread.start()

    def stop(self):
        self._stop.set()
        self._thread.join(timeout=2)
        if getattr(self, "_orig_stop", None) is not None:
            self.kernel.stop = self._orig_stop


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_call(item):
    cell = getattr(item, "cell_num", None)
    kernel = getattr(getattr(item, "parent", None), "kernel", None)
    _log({"event": "start", "cell": cell, "t": time.time()})
    watch = None
    if kernel is not None:
        watch = _Watch(kernel)
        watch.start()
    try:
        yield
    finally:
        if watch is not None:
            watch.stop()
            item._robocourse_died = (watch.died, watch.exit_code)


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
