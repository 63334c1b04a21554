"""Scorer process: scores the recorded answers of one submission with the course's checks.

Started by the grader as ``python -I -c ...`` (``-I``: no ``PYTHONPATH``, no current directory
on ``sys.path``), in a folder of its own; it never runs student code, it only reads the answer
files (safe JSON, :func:`course_lib.checks.load_answer`) after the student's kernel has been
killed. It is kept alive between submissions so the checks are imported once per worker.

Protocol: one JSON job per line on stdin, ``{"checks": module, "path": [sys.path entries],
"parts": [[part id, answer file], ...]}``; for each part it writes ``{"event": "begin"}`` and then
``{"event": "result", ...}`` on stdout, and ``{"event": "done"}`` at the end, so the grader can
stop a part that takes too long (kill, restart, carry on with the others).
"""
from __future__ import annotations

import importlib
import json
import math
import os
import sys

MAX_MESSAGE = 2000
MAX_MISTAKES = 20


def _plain(x):
    """A finite plain float from whatever the checker returned (numpy scalars included)."""
    v = float(x)
    if not math.isfinite(v):
        raise ValueError(f"non-finite points {v!r}")
    return v


def score_one(checks, part, path):
    try:
        answer = checks.load_answer(path)
    except ValueError as exc:
        why = str(exc).replace(str(path), os.path.basename(str(path)))   # no temp paths
        return {"part": part, "error": f"the recorded answer could not be read ({why[:300]})"}
    except Exception as exc:  # noqa: BLE001
        return {"part": part, "error": f"the recorded answer could not be read "
                                       f"({type(exc).__name__})"}
    try:
        res = checks.score(part, answer)
        points = _plain(res.points)
        max_points = _plain(res.max_points)
        status = str(res.status)
        message = str(getattr(res, "message", "") or "")[:MAX_MESSAGE]
        mistakes = [str(m)[:120] for m in list(getattr(res, "mistakes", None) or [])][:MAX_MISTAKES]
    except Exception as exc:  # noqa: BLE001 - the checker must not take the grader down
        return {"part": part, "error": f"the checker failed on this answer "
                                       f"({type(exc).__name__}: {str(exc)[:300]})"}
    return {"part": part, "points": points, "max_points": max_points, "status": status,
            "message": message, "mistakes": mistakes}


def main(argv=None):
    """Serve jobs: one JSON line per job on stdin, JSON lines back on the original stdout."""
    proto = os.fdopen(os.dup(1), "w", encoding="utf-8")
    os.dup2(2, 1)                       # anything the checks print goes to stderr
    sys.stdout = sys.stderr
    modules = {}
    for line in sys.stdin:
        if not line.strip():
            continue
        job = json.loads(line)
        for p in job.get("path", []):
            if p not in sys.path:
                sys.path.insert(0, p)
        name = job["checks"]
        try:
            if name not in modules:
                modules[name] = importlib.import_module(name)
            checks = modules[name]
        except Exception as exc:  # noqa: BLE001
            proto.write(json.dumps({"event": "fatal", "error": f"{type(exc).__name__}: "
                                                              f"{str(exc)[:200]}"}) + "\n")
            proto.flush()
            continue
        for part, path in job["parts"]:
            proto.write(json.dumps({"event": "begin", "part": part}) + "\n")
            proto.flush()
            res = score_one(checks, part, path)
            res["event"] = "result"
            proto.write(json.dumps(res) + "\n")
            proto.flush()
        proto.write(json.dumps({"event": "done"}) + "\n")
        proto.flush()
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
