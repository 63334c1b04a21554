"""Grading one submission: copy, restore the checks, run nbval in a subprocess, score.

The student's code only ever runs in a Jupyter kernel started by nbval inside a throw-away
folder; the run has a time limit, and when it ends (or is stopped) every process it started is
killed. The answers the canonical check cells recorded are then scored in another fresh process
(:mod:`course_lib.grading._score`) that the student's code never touched.
"""
from __future__ import annotations

import atexit
import importlib
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import uuid
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import nbformat

from .notebook import (InvalidSubmission, check_part_of, find_solutions, identify_exercise,
                       load_submission, restore_checks, MAX_NOTEBOOK_BYTES)

__all__ = ["Options", "Course", "PartRow", "SubmissionResult", "grade_submission",
           "find_course_root", "kill_all_running", "close_scorers", "score_answers"]

PACKAGE_PARENT = str(Path(__file__).resolve().parents[2])   # the folder that holds course_lib/
MAX_REASON = 300
MAX_JUNIT_BYTES = 32 * 1024 * 1024
MAX_LOG_BYTES = 32 * 1024 * 1024
_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")
HOOKS_FILE = Path(__file__).resolve().with_name("_nbval_hooks.py")
SCORER_FILE = Path(__file__).resolve().with_name("_score.py")

#: how the nbval run starts: with an address-space limit (inherited by the kernel, so a memory
#: hog gets a MemoryError instead of taking the machine down), ``pytest.main`` with our hooks
#: loaded from their file (importing them as ``course_lib.grading._nbval_hooks`` would import
#: all of course_lib first), and without
#: ``rfc3987_syntax``, an optional jsonschema helper that nbformat pulls in and that takes
#: seconds to import (it builds a grammar)
_PYTEST_BOOT = (
    "import sys, importlib.util, resource\n"
    "limit = int(sys.argv[2])\n"
    "if limit > 0:\n"
    "    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))\n"
    "sys.modules.setdefault('rfc3987_syntax', None)\n"
    "spec = importlib.util.spec_from_file_location('robocourse_grade_hooks', sys.argv[1])\n"
    "hooks = importlib.util.module_from_spec(spec); spec.loader.exec_module(hooks)\n"
    "import pytest\n"
    "sys.exit(pytest.main(sys.argv[3:], plugins=[hooks]))\n"
)
_SCORER_BOOT = (
    "import sys, importlib.util\n"
    "sys.modules.setdefault('rfc3987_syntax', None)\n"
    "spec = importlib.util.spec_from_file_location('robocourse_scorer', sys.argv[1])\n"
    "mod = importlib.util.module_from_spec(spec); spec.loader.exec_module(mod)\n"
    "sys.exit(mod.main())\n"
)


@dataclass
class Options:
    """Limits and locations for grading (the command line's options)."""

    timeout: float = 300.0          #: seconds for the whole nbval run of one submission
    cell_timeout: float = 60.0      #: seconds per cell (nbval's --nbval-cell-timeout)
    score_timeout: float = 60.0     #: seconds to score one part
    python: str = sys.executable    #: the interpreter that runs pytest and the kernel
    keep_temp: bool = False         #: keep each submission's temporary folder (debugging)
    max_bytes: int = MAX_NOTEBOOK_BYTES
    memory_limit_mb: float = 4096.0 #: address-space limit of the run (pytest and kernel); 0: none


@dataclass
class PartInfo:
    part: str
    max_points: float
    hidden: bool = False
    title: str = ""


def find_course_root(start=None):
    """The folder holding ``solutions/``: ``start``, else the repository around course_lib, else
    the current directory (ValueError if none has one)."""
    candidates = [Path(start)] if start is not None else [Path(PACKAGE_PARENT), Path.cwd()]
    for c in candidates:
        if (c / "solutions").is_dir():
            return c.resolve()
    where = ", ".join(str(c) for c in candidates)
    raise ValueError(f"no solutions/ folder found in {where}; pass --course DIR")


class Course:
    """The course being graded: its solution notebooks and its checks module.

    ``root`` is the folder with ``solutions/`` (default: :func:`find_course_root`);
    ``checks_module`` the module providing ``parts_for``/``PARTS``, ``score`` and
    ``load_answer`` (default ``course_lib.checks``); ``python_path`` extra folders put on the
    path of the kernel and of the scorer (for a checks module that is not installed).
    """

    def __init__(self, root=None, checks_module="course_lib.checks", python_path=()):
        self.root = find_course_root(root)
        self.solutions = find_solutions(self.root / "solutions")
        if not self.solutions:
            raise ValueError(f"{self.root / 'solutions'} has no solution notebooks")
        self.checks_module = checks_module
        self.python_path = [str(Path(p).resolve()) for p in python_path]
        for p in reversed(self.python_path):
            if p not in sys.path:
                sys.path.insert(0, p)
        self.checks = importlib.import_module(checks_module)
        self._parts = {}

    @property
    def exercises(self):
        return sorted(self.solutions)

    def title(self, exercise):
        sol = self.solutions.get(exercise)
        return sol.title if sol else ""

    def parts(self, exercise):
        """:class:`PartInfo` of every graded part of ``exercise``, in notebook order."""
        if exercise in self._parts:
            return self._parts[exercise]
        registry = getattr(self.checks, "PARTS", {}) or {}
        ids = []
        parts_for = getattr(self.checks, "parts_for", None)
        if parts_for is not None:
            for p in parts_for(exercise):
                pid = _part_id(p, registry)
                if pid and pid not in ids:
                    ids.append(pid)
        sol = self.solutions.get(exercise)
        if sol is not None:   # parts only the notebook knows (a registry gap) still get rows
            for pid in sol.parts():
                if pid not in ids and pid in registry:
                    ids.append(pid)
        hidden_cells = sol.hidden_parts() if sol else set()
        out = []
        for pid in ids:
            info = registry.get(pid)
            out.append(PartInfo(part=pid,
                                max_points=float(getattr(info, "points", 0.0) or 0.0),
                                hidden=bool(getattr(info, "hidden", False) or pid in hidden_cells),
                                title=str(getattr(info, "title", "") or "")))
        self._parts[exercise] = out
        return out

    def path_entries(self):
        return [PACKAGE_PARENT] + [p for p in self.python_path if p != PACKAGE_PARENT]


def _part_id(p, registry):
    for attr in ("id", "part", "part_id", "name"):
        v = getattr(p, attr, None)
        if isinstance(v, str) and v:
            return v
    if isinstance(p, str):
        return p
    for k, v in registry.items():
        if v is p:
            return k
    return None


@dataclass
class PartRow:
    """One gradebook row."""

    part: str
    points: float
    max_points: float
    status: str                      #: pass | fail | error | timeout | invalid
    reason: str = ""                 #: for the instructor (gradebook)
    message: str = ""                #: student-facing feedback from the check
    mistakes: list = field(default_factory=list)
    hidden: bool = False


@dataclass
class SubmissionResult:
    submission: str                  #: as shown in the gradebook
    path: Path
    exercise: str = ""
    title: str = ""
    rows: list = field(default_factory=list)
    invalid: str = ""                #: why the file is not a usable notebook ("" if it is)
    notes: list = field(default_factory=list)   #: what happened in the run (student-safe)
    repairs: dict = field(default_factory=dict)
    seconds: float = 0.0
    run_seconds: float = 0.0
    timed_out: bool = False

    @property
    def points(self):
        return float(sum(r.points for r in self.rows))

    @property
    def max_points(self):
        return float(sum(r.max_points for r in self.rows))


# ------------------------------------------------------------------ processes
_RUNNING = {}
_RUNNING_LOCK = threading.Lock()


def _register(proc, token):
    with _RUNNING_LOCK:
        _RUNNING[proc.pid] = (proc, token)


def _unregister(proc):
    with _RUNNING_LOCK:
        _RUNNING.pop(proc.pid, None)


def _kill_tree(proc, token=None):
    """Kill ``proc``, everything it started, and anything still carrying ``token`` in its
    environment (a kernel runs in its own session; a student's code may start daemons)."""
    try:
        import psutil
    except ImportError:  # pragma: no cover - psutil comes with ipykernel
        psutil = None
    victims = []
    if psutil is not None:
        try:
            root = psutil.Process(proc.pid)
            victims = root.children(recursive=True)
        except psutil.Error:
            victims = []
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError, OSError):
        pass
    for v in victims:
        try:
            v.kill()
        except Exception:  # noqa: BLE001
            pass
    try:
        proc.kill()
    except OSError:
        pass
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:  # pragma: no cover
        pass
    if token and psutil is not None:
        _sweep(token, psutil)


def _sweep(token, psutil):
    me = os.getpid()
    for p in psutil.process_iter(["pid"]):
        if p.pid == me:
            continue
        try:
            if p.environ().get("ROBOCOURSE_GRADE_TOKEN") == token:
                p.kill()
        except Exception:  # noqa: BLE001 - gone, zombie, or not ours
            continue


def kill_all_running():
    """Stop every grading subprocess still running (after Ctrl-C)."""
    with _RUNNING_LOCK:
        items = list(_RUNNING.values())
    for proc, token in items:
        _kill_tree(proc, token)


def _run_with_timeout(cmd, *, cwd, env, timeout, log_path, token):
    """Run ``cmd`` in its own session; returns ``(returncode or None, timed_out, seconds)``."""
    t0 = time.monotonic()
    with open(log_path, "wb") as log:
        proc = subprocess.Popen(cmd, cwd=cwd, env=env, stdin=subprocess.DEVNULL, stdout=log,
                                stderr=subprocess.STDOUT, start_new_session=True)
        _register(proc, token)
        try:
            rc = proc.wait(timeout=timeout)
            timed_out = False
        except subprocess.TimeoutExpired:
            rc, timed_out = None, True
        finally:
            _kill_tree(proc, token)
            _unregister(proc)
    return rc, timed_out, time.monotonic() - t0


def _tail(path, n=2000):
    try:
        with open(path, "rb") as fh:
            fh.seek(0, 2)
            size = fh.tell()
            fh.seek(max(0, size - n))
            return _ANSI.sub("", fh.read().decode("utf-8", "replace"))
    except OSError:
        return ""


# ------------------------------------------------------------------ nbval run
@dataclass
class CellRecord:
    index: int                      #: nbval's code-cell number in the notebook that was run
    started: bool = False
    ended: bool = False
    outcome: str = ""               #: passed | failed | skipped
    xfail: bool = False
    message: str = ""
    died: bool = False
    exit_code: object = None

    @property
    def timed_out(self):
        return self.outcome == "failed" and "Timeout of" in self.message

    @property
    def failed(self):
        return self.outcome == "failed" or (self.xfail and self.outcome == "skipped")


def _read_log(path):
    cells = {}
    try:
        if os.path.getsize(path) > MAX_LOG_BYTES:
            return cells
        lines = Path(path).read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError:
        return cells
    for line in lines:
        try:
            rec = json.loads(line)
            k = int(rec["cell"])
        except (ValueError, KeyError, TypeError):
            continue
        c = cells.setdefault(k, CellRecord(k))
        if rec.get("event") == "start":
            c.started = True
        elif rec.get("event") == "end":
            c.started = c.ended = True
            c.outcome = str(rec.get("outcome", ""))
            c.xfail = bool(rec.get("xfail"))
            c.message = str(rec.get("message", ""))[:4000]
            c.died = bool(rec.get("died"))
            c.exit_code = rec.get("exit_code")
    return cells


def _read_junit(path, cells):
    """Fill in outcomes from nbval's junit XML for cells the log does not have."""
    try:
        if not os.path.exists(path) or os.path.getsize(path) > MAX_JUNIT_BYTES:
            return
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError):
        return
    for tc in root.iter("testcase"):
        m = re.match(r"Cell (\d+)$", tc.get("name", ""))
        if not m:
            continue
        k = int(m.group(1))
        if k in cells and cells[k].ended:
            continue
        c = cells.setdefault(k, CellRecord(k))
        c.started = c.ended = True
        fail = tc.find("failure")
        if fail is None:
            fail = tc.find("error")
        skip = tc.find("skipped")
        if fail is not None:
            c.outcome, c.message = "failed", _ANSI.sub("", fail.get("message", ""))[:4000]
        elif skip is not None:
            c.outcome = "skipped"
            c.xfail = "xfail" in (skip.get("type") or "")
            c.message = skip.get("message", "")[:4000]
        else:
            c.outcome = "passed"


def _exception_line(message):
    """The last line of a traceback in an nbval failure message ("ValueError: boom")."""
    text = _ANSI.sub("", message)
    if "Traceback:" in text:
        lines = [ln.strip() for ln in text.split("Traceback:", 1)[1].splitlines() if ln.strip()]
        for ln in reversed(lines):
            if not set(ln) <= set("-"):
                return ln[:MAX_REASON]
    m = re.search(r"Cell \d+: (.*)", text)
    return (m.group(1) if m else text.strip().splitlines()[0] if text.strip() else "failed")[:MAX_REASON]


def _pytest_env(workdir, answers, log, token, course):
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("ROBOCOURSE_", "PYTEST_", "COV_", "JPY_"))}
    paths = course.path_entries()
    if env.get("PYTHONPATH"):
        paths.append(env["PYTHONPATH"])
    env.update({
        "PYTHONPATH": os.pathsep.join(paths),
        "PYTEST_DISABLE_PLUGIN_AUTOLOAD": "1",   # only nbval and our hooks: no other plugins
        "ROBOCOURSE_ANSWERS_DIR": str(answers),
        "ROBOCOURSE_GRADE_LOG": str(log),
        "ROBOCOURSE_GRADE_TOKEN": token,
        "ROBOCOURSE_GRADING": "1",
        "ROBOCOURSE_CHECKS_RAISE": "0",
        "MPLBACKEND": "Agg",
        "IPYTHONDIR": str(Path(workdir).parent / "ipython"),
        "PYTHONDONTWRITEBYTECODE": "1",
        "PYDEVD_DISABLE_FILE_VALIDATION": "1",
        "JUPYTER_PLATFORM_DIRS": "1",
        "OMP_NUM_THREADS": "1",
        "OPENBLAS_NUM_THREADS": "1",
        "MKL_NUM_THREADS": "1",
    })
    return env


def run_nbval(nb, tmp, course, opts):
    """Run ``nb`` (already restored) under nbval in ``tmp``; returns a dict describing the run."""
    tmp = Path(tmp)
    work, answers, meta = tmp / "work", tmp / "answers", tmp / "meta"
    for d in (work, answers, meta, tmp / "ipython"):
        d.mkdir(parents=True, exist_ok=True)
    nb_path = work / "submission.ipynb"
    nbformat.write(nb, str(nb_path))
    ini = meta / "pytest.ini"
    ini.write_text("[pytest]\naddopts =\n", encoding="utf-8")
    junit, log, out = meta / "junit.xml", meta / "cells.jsonl", meta / "pytest.log"
    token = uuid.uuid4().hex
    limit = int(opts.memory_limit_mb * 2**20) if opts.memory_limit_mb else 0
    cmd = [opts.python, "-c", _PYTEST_BOOT, str(HOOKS_FILE), str(limit), "-c", str(ini), "--rootdir", str(work),
           "-p", "nbval.plugin", "-p", "no:cacheprovider", "-p", "no:stepwise", "--color=no",
           "-q", "--nbval-lax", "--nbval-current-env", f"--nbval-cell-timeout={opts.cell_timeout:g}",
           f"--junitxml={junit}", nb_path.name]
    rc, timed_out, seconds = _run_with_timeout(
        cmd, cwd=str(work), env=_pytest_env(work, answers, log, token, course),
        timeout=opts.timeout, log_path=out, token=token)
    cells = _read_log(log)
    _read_junit(junit, cells)
    return {"rc": rc, "timed_out": timed_out, "seconds": seconds, "cells": cells,
            "answers": answers, "output": _tail(out), "token": token}


# ------------------------------------------------------------------ scoring
class _Scorer:
    """A scorer process (:mod:`course_lib.grading._score`) and a line reader on its output."""

    def __init__(self, python, token):
        self.token = token
        self.cwd = tempfile.mkdtemp(prefix="robocourse-scorer-")
        env = {k: v for k, v in os.environ.items() if not k.startswith(("ROBOCOURSE_", "PYTHON"))}
        env.update({"MPLBACKEND": "Agg", "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
                    "ROBOCOURSE_GRADE_TOKEN": token})
        self.proc = subprocess.Popen([python, "-I", "-c", _SCORER_BOOT, str(SCORER_FILE)],
                                     cwd=self.cwd, env=env,
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=subprocess.DEVNULL, start_new_session=True)
        _register(self.proc, token)
        self._buf = b""

    def send(self, job):
        self.proc.stdin.write((json.dumps(job) + "\n").encode("utf-8"))
        self.proc.stdin.flush()

    def readline(self, deadline):
        """The next line as a dict; None at the deadline; {"event": "eof"} if the process ended."""
        import select
        fd = self.proc.stdout.fileno()
        while b"\n" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            ready, _w, _x = select.select([fd], [], [], min(left, 1.0))
            if not ready:
                continue
            chunk = os.read(fd, 65536)
            if not chunk:
                return {"event": "eof"}
            self._buf += chunk
            if len(self._buf) > MAX_LOG_BYTES:
                return {"event": "eof"}
        line, self._buf = self._buf.split(b"\n", 1)
        try:
            return json.loads(line.decode("utf-8", "replace"))
        except ValueError:
            return {"event": "garbage"}

    def close(self):
        try:
            self.proc.stdin.close()
        except OSError:
            pass
        _kill_tree(self.proc, self.token)
        _unregister(self.proc)
        shutil.rmtree(self.cwd, ignore_errors=True)


_IDLE_SCORERS = []
_IDLE_LOCK = threading.Lock()


def _acquire_scorer(python):
    with _IDLE_LOCK:
        while _IDLE_SCORERS:
            sc = _IDLE_SCORERS.pop()
            if sc.proc.poll() is None:
                return sc
            sc.close()
    return _Scorer(python, uuid.uuid4().hex)


def _release_scorer(sc):
    with _IDLE_LOCK:
        _IDLE_SCORERS.append(sc)


def close_scorers():
    """Stop the idle scorer processes (called at the end of :func:`course_lib.grading.grade`)."""
    with _IDLE_LOCK:
        items = list(_IDLE_SCORERS)
        _IDLE_SCORERS.clear()
    for sc in items:
        sc.close()


atexit.register(close_scorers)

#: seconds a new scorer may take to start and import the checks before its first answer
SCORER_STARTUP = 90.0


def score_answers(pairs, course, opts):
    """Score ``[(part, answer file)]`` in scorer processes; ``{part: result dict}``.

    A part whose scoring takes longer than ``opts.score_timeout`` (or crashes the scorer) gets an
    error result; the scorer is killed and a new one scores the remaining parts.
    """
    results = {}
    remaining = list(pairs)
    while remaining:
        sc = _acquire_scorer(opts.python)
        fresh = sc.proc.poll() is None and not getattr(sc, "used", False)
        sc.used = True
        job = {"checks": course.checks_module, "path": course.path_entries(),
               "parts": [[p, str(f)] for p, f in remaining]}
        current, healthy = None, False
        try:
            sc.send(job)
            deadline = time.monotonic() + opts.score_timeout + (SCORER_STARTUP if fresh else 5)
            while True:
                rec = sc.readline(deadline)
                if rec is None:                       # too slow
                    results[current or remaining[0][0]] = {
                        "error": f"scoring this answer took longer than {opts.score_timeout:g} s"}
                    break
                ev = rec.get("event")
                if ev == "begin":
                    current = rec.get("part")
                    deadline = time.monotonic() + opts.score_timeout
                elif ev == "result":
                    results[rec.get("part")] = rec
                    current = None
                elif ev == "done":
                    healthy = True
                    break
                elif ev == "fatal":
                    for p, _f in remaining:
                        results.setdefault(p, {"error": "the checks could not be loaded ("
                                                        f"{str(rec.get('error'))[:200]})"})
                    break
                else:                                 # eof or garbage: the scorer crashed
                    results[current or remaining[0][0]] = {
                        "error": "the checker crashed on this answer"}
                    break
        except (OSError, ValueError) as exc:
            results[current or remaining[0][0]] = {
                "error": f"the checker could not be reached ({type(exc).__name__})"}
        finally:
            if healthy:
                _release_scorer(sc)
            else:
                sc.close()
        remaining = [(p, f) for p, f in remaining if p not in results]
    return results


# ------------------------------------------------------------------ one submission
def _describe_cell(cell):
    lines = [ln.strip() for ln in str(cell.get("source", "")).splitlines() if ln.strip()]
    first = lines[0] if lines else ""
    return (first[:57] + "...") if len(first) > 60 else first


def _plain_points(x, max_points):
    v = float(x)
    if not math.isfinite(v):
        return 0.0
    return float(min(max(v, 0.0), max_points))


def grade_submission(path, display, course, opts=None):
    """Grade one file; never raises for anything about the file (it becomes rows)."""
    opts = opts or Options()
    t0 = time.monotonic()
    res = SubmissionResult(submission=display, path=Path(path))
    try:
        _grade_into(res, course, opts)
    except Exception as exc:  # noqa: BLE001 - one bad submission never stops the others
        reason = f"internal grading error ({type(exc).__name__}: {str(exc)[:200]})"
        parts = course.parts(res.exercise) if res.exercise in course.solutions else []
        res.rows = ([PartRow(p.part, 0.0, p.max_points, "error", reason, hidden=p.hidden)
                     for p in parts] or [PartRow("", 0.0, 0.0, "error", reason)])
    res.seconds = time.monotonic() - t0
    return res


def _invalid(res, course, reason, exercise=None):
    res.invalid = reason
    if exercise and exercise in course.solutions:
        res.exercise, res.title = exercise, course.title(exercise)
        res.rows = [PartRow(p.part, 0.0, p.max_points, "invalid", reason, hidden=p.hidden)
                    for p in course.parts(exercise)]
    if not res.rows:
        res.rows = [PartRow("", 0.0, 0.0, "invalid", reason)]


def _grade_into(res, course, opts):
    try:
        nb = load_submission(res.path, max_bytes=opts.max_bytes)
    except InvalidSubmission as exc:
        guess = identify_exercise({"cells": []}, res.path.name, course.exercises)
        return _invalid(res, course, str(exc), guess)
    ex = identify_exercise(nb, res.path.name, course.exercises)
    if ex is None:
        named = identify_exercise(nb, res.path.name)
        why = (f"exercise {named} is not part of this course" if named
               else "cannot tell which exercise this is (no robocourse metadata, no check "
                    "cells, no exNN in the file name)")
        return _invalid(res, course, why)
    res.exercise, res.title = ex, course.title(ex)
    solution = course.solutions[ex]
    parts = course.parts(ex)
    restored, res.repairs = restore_checks(nb, solution)

    # what each code cell of the run notebook is, for the messages
    sub_code_index = {}
    k = 0
    for cell in nb.cells:
        if cell.get("cell_type") == "code":
            k += 1
            if cell.get("id"):
                sub_code_index.setdefault(cell["id"], k)
    code_cells = [c for c in restored.cells if c.get("cell_type") == "code"]

    def describe(i):
        cell = code_cells[i] if 0 <= i < len(code_cells) else {}
        part = check_part_of(cell) if cell else None
        if part:
            hidden = bool(cell.get("metadata", {}).get("robocourse", {}).get("hidden"))
            return f"the hidden check of {part}" if hidden else f"the check cell of {part}"
        n = sub_code_index.get(cell.get("id")) if cell else None
        first = _describe_cell(cell) if cell else ""
        where = f"your code cell {n}" if n else "one of your code cells"
        return f'{where} ("{first}")' if first else where

    first_check = {}
    for i, cell in enumerate(code_cells):
        p = check_part_of(cell)
        if p and p not in first_check:
            first_check[p] = i

    tmp = Path(tempfile.mkdtemp(prefix="robocourse-grade-"))
    try:
        run = run_nbval(restored, tmp, course, opts)
        res.run_seconds, res.timed_out = run["seconds"], run["timed_out"]
        cells = run["cells"]
        running = [c.index for c in cells.values() if c.started and not c.ended]
        stuck_at = min(running) if running else None

        # student-safe notes on what happened
        for i in sorted(cells):
            c = cells[i]
            if c.died:
                res.notes.append(f"The kernel died in {describe(i)}"
                                 + (f" (exit code {c.exit_code})." if c.exit_code is not None
                                    else "."))
            elif c.timed_out:
                res.notes.append(f"{describe(i)[0].upper()}{describe(i)[1:]} ran longer than "
                                 f"the {opts.cell_timeout:g} s limit for one cell and was stopped.")
            elif c.outcome == "failed" and not check_part_of(code_cells[i] if i < len(code_cells) else {}):
                res.notes.append(f"{describe(i)[0].upper()}{describe(i)[1:]} raised "
                                 f"{_exception_line(c.message)}")
        if run["timed_out"]:
            where = f" (it was running {describe(stuck_at)})" if stuck_at is not None else ""
            res.notes.append(f"The notebook ran longer than the {opts.timeout:g} s limit for a "
                             f"whole submission and was stopped{where}.")
        elif run["rc"] not in (0, 1) and not cells:
            res.notes.append("The notebook could not be run (pytest exit code "
                             f"{run['rc']}).")

        answers = run["answers"]
        pairs = []
        for p in parts:
            f = answers / f"{p.part}.json"
            if f.is_file():
                pairs.append((p.part, f))
        scored = score_answers(pairs, course, opts) if pairs else {}

        check_idx = sorted(i for i, c in enumerate(code_cells) if check_part_of(c))
        for p in parts:
            if p.part in scored:
                row = _row_from_score(p, scored[p.part])
                if row.status == "fail" and p.part in first_check:
                    _blame_segment(row, first_check[p.part], check_idx, cells, describe, opts)
                res.rows.append(row)
            else:
                status, reason = _why_missing(p, first_check.get(p.part), cells, run, stuck_at,
                                              describe, opts)
                res.rows.append(PartRow(p.part, 0.0, p.max_points, status, reason,
                                        hidden=p.hidden))
    finally:
        if not opts.keep_temp:
            shutil.rmtree(tmp, ignore_errors=True)
        else:
            res.notes.append(f"(temporary folder kept: {tmp})")


def _row_from_score(p, r):
    if "error" in r:
        return PartRow(p.part, 0.0, p.max_points, "error", str(r["error"])[:MAX_REASON],
                       hidden=p.hidden)
    points = _plain_points(r.get("points", 0.0), p.max_points)
    st = str(r.get("status", ""))
    message = str(r.get("message", ""))
    mistakes = [str(m) for m in r.get("mistakes", [])]
    if st == "pass" and points >= p.max_points - 1e-9:
        status, reason = "pass", ""
    else:
        status = "fail"
        reason = "not attempted" if st == "not_attempted" else (
            "; ".join(mistakes) if mistakes else _first_line(message))
    return PartRow(p.part, points, p.max_points, status, reason[:MAX_REASON], message,
                   mistakes, p.hidden)


def _blame_segment(row, idx, check_idx, cells, describe, opts):
    """A part that did not pass whose own cells (after the previous check cell, up to its check)
    raised, timed out or killed the kernel gets that status and reason; its points stay."""
    checks = set(check_idx)
    k = idx - 1
    while k >= 0 and k in checks:       # a check right after another one shares its answer cells
        k -= 1
    seg = []
    while k >= 0 and k not in checks:
        if k in cells:
            seg.insert(0, cells[k])
        k -= 1
    died = [c for c in seg if c.died]
    slow = [c for c in seg if c.timed_out]
    bad = [c for c in seg if c.failed]
    if died:
        row.status = "error"
        row.reason = f"the kernel died in {describe(died[0].index)}"
    elif slow:
        row.status = "timeout"
        row.reason = f"{describe(slow[0].index)} ran longer than {opts.cell_timeout:g} s"
    elif bad:
        row.status = "error"
        row.reason = f"{describe(bad[0].index)} raised {_exception_line(bad[0].message)}"
    row.reason = row.reason[:MAX_REASON]


def _first_line(text):
    lines = [ln.strip() for ln in str(text).splitlines() if ln.strip()]
    return lines[0] if lines else ""


def _why_missing(p, idx, cells, run, stuck_at, describe, opts):
    """(status, reason) for a part whose check recorded no answer."""
    if idx is None:
        return "error", "its check cell is not in the notebook that ran"
    died = [c for k, c in cells.items() if c.died and k <= idx]
    if died:
        d = min(died, key=lambda c: c.index)
        code = f" (exit code {d.exit_code})" if d.exit_code is not None else ""
        return "error", f"the kernel died in {describe(d.index)}{code} before this check ran"
    c = cells.get(idx)
    if run["timed_out"] and (c is None or not c.ended):
        where = f" in {describe(stuck_at)}" if stuck_at is not None else ""
        return "timeout", (f"the notebook ran longer than {opts.timeout:g} s{where} "
                           "before this check ran")
    if c is not None and c.timed_out:
        return "timeout", f"{describe(idx)} ran longer than {opts.cell_timeout:g} s"
    if c is not None and c.failed:
        if "Failed to interrupt" in c.message or "Kernel dead" in c.message:
            return "error", "the kernel stopped responding before this check ran"
        return "error", f"{describe(idx)} failed: {_exception_line(c.message)}"
    if c is not None and c.outcome == "passed":
        return "error", ("the check ran but recorded no answer (was course_lib.checks "
                         "replaced or changed by the notebook?)")
    if c is not None and c.outcome == "skipped":
        return "error", "the check cell was skipped"
    tail = _first_line(run["output"][-300:]) if run["output"] else ""
    return "error", f"the run stopped before this check (pytest exit code {run['rc']}) {tail}".strip()
