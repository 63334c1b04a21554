"""The instructor's loop past the gradebook, end to end on real exercise notebooks: the
Gradescope autograder bundle run as Gradescope runs it, and the Canvas/Moodle exports of a
graded folder."""
from __future__ import annotations

import csv
import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import nbformat
import pytest

from course_lib.grading import autograder, export
from course_lib.grading.sandbox import sandbox_problem

REPO = Path(__file__).resolve().parents[1]
SOLUTION = REPO / "solutions" / "ex05-rr-singularities.ipynb"
STUDENT = REPO / "exercises" / "ex05-rr-singularities.ipynb"


def test_bundle_layout(tmp_path):
    z = autograder.build_autograder(tmp_path / "autograder.zip", REPO)
    with zipfile.ZipFile(z) as zf:
        names = set(zf.namelist())
        modes = {i.filename: (i.external_attr >> 16) & 0o777 for i in zf.infolist()}
        setup = zf.read("setup.sh").decode()
    assert {"setup.sh", "run_autograder", "course/pyproject.toml", "course/solutions/answer_key.py",
            "course/course_lib/grading/autograder.py"} <= names
    assert modes["setup.sh"] == 0o755 and modes["run_autograder"] == 0o755
    assert "bubblewrap" in setup and "/autograder/venv" in setup
    assert not any("__pycache__" in n or n.startswith("course/notebooks/") for n in names)
    # the same course gives the same bytes
    z2 = autograder.build_autograder(tmp_path / "again.zip", REPO)
    assert z.read_bytes() == z2.read_bytes()


@pytest.mark.skipif(bool(sandbox_problem()), reason=sandbox_problem() or "sandbox available")
def test_run_autograder_as_gradescope_runs_it(tmp_path):
    """/autograder/source (the unzipped bundle), /autograder/submission (what the student
    uploaded), /autograder/results/results.json written by run_autograder."""
    root = tmp_path / "autograder"
    z = autograder.build_autograder(tmp_path / "autograder.zip", REPO)
    with zipfile.ZipFile(z) as zf:
        zf.extractall(root / "source")
    os.chmod(root / "source" / "run_autograder", 0o755)
    (root / "submission").mkdir()
    shutil.copy(SOLUTION, root / "submission" / "my-ex05.ipynb")    # full marks expected
    env = dict(os.environ, AUTOGRADER_ROOT=str(root), ROBOCOURSE_PYTHON=sys.executable)
    subprocess.run(["bash", str(root / "source" / "run_autograder")], env=env, check=True,
                   timeout=600, capture_output=True)
    data = json.loads((root / "results" / "results.json").read_text(encoding="utf-8"))
    tests = data["tests"]
    assert tests and all({"name", "score", "max_score", "output", "visibility"} <= set(t) for t in tests)
    assert data["score"] == pytest.approx(sum(t["max_score"] for t in tests
                                              if "free response" not in t["output"].lower()
                                              and "by hand" not in t["output"].lower()))
    hidden = [t for t in tests if "(hidden)" in t["name"]]
    assert hidden and all(t["visibility"] == "hidden" for t in hidden)
    assert all(t["visibility"] == "visible" for t in tests if t not in hidden)
    # a blank student notebook: zero, every visible part says so
    shutil.rmtree(root / "results")
    (root / "submission" / "my-ex05.ipynb").unlink()
    shutil.copy(STUDENT, root / "submission" / "ex05.ipynb")
    subprocess.run(["bash", str(root / "source" / "run_autograder")], env=env, check=True,
                   timeout=600, capture_output=True)
    data = json.loads((root / "results" / "results.json").read_text(encoding="utf-8"))
    assert data["score"] == 0
    assert all(t["score"] == 0 for t in data["tests"])


def test_run_autograder_with_no_notebook(tmp_path):
    root = tmp_path / "autograder"
    (root / "submission").mkdir(parents=True)
    (root / "submission" / "notes.txt").write_text("oops")
    out = autograder.run_gradescope(root, REPO)
    data = json.loads(out.read_text(encoding="utf-8"))
    assert data["score"] == 0 and "No notebook" in data["output"]


def test_exports_of_a_graded_folder(tmp_path):
    """Two students, a solved and a blank ex05, graded for real; Canvas and Moodle files."""
    from course_lib.grading import grade
    from course_lib.grading.runner import Options

    subs = tmp_path / "subs"
    (subs / "alice").mkdir(parents=True)
    (subs / "bob").mkdir()
    shutil.copy(SOLUTION, subs / "alice" / "ex05.ipynb")
    shutil.copy(STUDENT, subs / "bob" / "ex05.ipynb")
    results = grade([str(subs)], tmp_path / "gradebook.csv", workers=2,
                    options=Options(sandbox=not sandbox_problem()))
    rows = [{"submission": r.submission, "exercise": r.exercise, "points": row.points,
             "max_points": row.max_points} for r in results for row in r.rows]
    total = {r.submission: r.points for r in results}
    roster = tmp_path / "roster.csv"
    roster.write_text("submission,name,id,sis_user_id,sis_login_id,section,email\n"
                      "alice,Alice A,11,S11,alice,L1,alice@uni\nbob,Bob B,12,S12,bob,L1,bob@uni\n")
    who = export.read_roster(roster)
    canvas = list(csv.reader(open(export.write_lms_csv(rows, "canvas", tmp_path / "c.csv", roster=who))))
    moodle = list(csv.reader(open(export.write_lms_csv(rows, "moodle", tmp_path / "m.csv", roster=who))))
    assert canvas[0][:5] == ["Student", "ID", "SIS User ID", "SIS Login ID", "Section"]
    assert canvas[1][0] == "Points Possible"
    by_name = {r[0]: r for r in canvas[2:]}
    assert total["alice/ex05.ipynb"] > 0
    assert float(by_name["Alice A"][5]) == pytest.approx(total["alice/ex05.ipynb"])
    assert float(by_name["Bob B"][5]) == 0
    assert {r[0] for r in moodle[1:]} == {"11", "12"} and moodle[0][:4] == ["ID number", "Username",
                                                                            "Email address", "Full name"]
    nbformat.read(subs / "alice" / "ex05.ipynb", as_version=4)   # submissions untouched and readable
