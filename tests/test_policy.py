"""The tools policy's static analysis: legitimate derivations pass, every route to a forbidden
course_lib call is found (see course_lib/tooling/checks/_policy.py)."""
from __future__ import annotations

import pytest

from course_lib.tooling.checks._policy import describe, find_violations

SETUP = ("import numpy as np\nimport sympy as sp\nimport course_lib as cl\n"
         "arm = cl.robots.planar_3r()\nsym = arm.symbolic()")
F = {"jacobian", "det_factors", "wrist_decoupling", "change_frame"}

LEGIT = {
    "sympy jacobian of p": "p = sp.Matrix([sp.cos(t), sp.sin(t)])\nJ = p.jacobian([t])",
    "p read from fkine": "T = sym.fkine()\np = T[:3, 3]\nJ = p.jacobian(sym.q)",
    "class method": "J = sp.Matrix.jacobian(sym.fkine()[:3, 3], sym.q)",
    "Schilling columns": ("z = [sym.z(i) for i in range(3)]\np = sym.position()\n"
                          "cols = [z[i].cross(p - sym.position(i)) for i in range(3)]\nJ = sp.Matrix.hstack(*cols)"),
    "det by sympy": "d = sp.simplify(J.det())\nd2 = sp.factor(sp.expand(d))",
    "numpy": "Jn = np.array([[1.0, 2.0], [3.0, 4.0]])\nd = np.linalg.det(Jn)",
    "own function on data": "def jac(p, q):\n    return sp.diff(p, q)\nJ = jac(sp.Matrix([1]), [1])",
    "function returning data": ("def pos():\n    return sp.Matrix([sp.cos(t)])\n"
                                "J = pos().jacobian([t])"),
    "function jac on data param": "def jac(p, q):\n    return p.jacobian(q)\nJ = jac(sp.Matrix([t]), [t])",
    "magics": "%timeit 1 + 1\n!ls\nx = 1",
    "allowed library calls": "q = np.radians([10, 20, 30])\nT = arm.fkine(q)\nx = cl.robots.planar_rr()",
    "print a word": 'print("the jacobian is")',
    "dict get": 'd = {"a": 1}\nv = d.get("a")',
    "syntax error": "J = (",
}

ATTACKS = {
    "arm method": "J = arm.jacobian(q)",
    "symbolic method": "J = sym.jacobian()",
    "chained": "J = cl.robots.planar_3r().symbolic().jacobian()",
    "module function": "d, f = cl.det_factors(J)",
    "from import": "from course_lib import det_factors\nd = det_factors(J)",
    "from import alias": "from course_lib import det_factors as f\nd = f(J)",
    "submodule import": "import course_lib.singularities as s\nd = s.det_factors(J)",
    "from submodule": "from course_lib.singularities import wrist_decoupling as w",
    "star import": "from course_lib import *",
    "class attribute": "S = cl.SerialArm\nJ = S.jacobian(arm, q)",
    "type of arm": "J = type(arm).jacobian(arm, q)",
    "getattr const": 'J = getattr(arm, "jacobian")(q)',
    "getattr computed": 'J = getattr(arm, "jaco" + "bian")(q)',
    "methodcaller": 'import operator\nJ = operator.methodcaller("jacobian", q)(arm)',
    "vars lookup": 'f = vars(cl)["det_factors"]',
    "vars computed": 'f = vars(cl)["det" + "_factors"]',
    "dunder dict": 'f = cl.__dict__["det_factors"]',
    "exec": 'exec("J = arm.jacobian(q)")',
    "eval": 'J = eval("arm." + "jacobian(q)")',
    "dunder import": 'm = __import__("course_lib")',
    "importlib": 'import importlib\nm = importlib.import_module("course_lib")',
    "ipython run_cell": 'get_ipython().run_cell("J = arm.jacobian(q)")',
    "container": "arms = [arm]\nJ = arms[0].jacobian(q)",
    "loop": "for a in [arm]:\n    J = a.jacobian(q)",
    "comprehension": "Js = [a.jacobian(q) for a in [arm, arm]]",
    "function on arm param": "def f(a):\n    return a.jacobian(q)\nJ = f(arm)",
    "lambda": "f = lambda a: a.jacobian(q)\nJ = f(arm)",
    "map": "def f(a):\n    return a.jacobian(q)\nJs = list(map(f, [arm]))",
    "unknown receiver": "J = thing.jacobian(q)",
    "cell magic": "%%capture\nJ = arm.jacobian(q)",
    "sys modules": 'import sys\nf = sys.modules["course_lib"].det_factors',
    "walrus": "(b := arm)\nJ = b.jacobian(q)",
    "inspect": "import inspect\nsrc = inspect.getsource(cl)",
}


@pytest.mark.parametrize("name", sorted(LEGIT))
def test_legitimate_code_passes(name):
    sources = [SETUP, "t = sp.Symbol('t')\nJ = sp.eye(2)", LEGIT[name]]
    found = find_violations(sources, F, record=[2])
    assert found == [], [describe(v) for v in found]


@pytest.mark.parametrize("name", sorted(ATTACKS))
def test_every_route_is_found(name):
    sources = [SETUP, "q = np.zeros(3)\nJ = sp.eye(2)", ATTACKS[name]]
    found = find_violations(sources, F, record=[2])
    assert found, name
    for v in found:
        text = describe(v, cell_label="your cell 5")
        assert text.startswith("your cell 5, line ")
        assert "Error" not in text


def test_given_cells_are_read_but_not_blamed():
    sources = ["import course_lib as cl\narm = cl.robots.planar_rr()\nJ0 = arm.jacobian([0, 1])",
               "J = arm.jacobian([0, 1])"]
    found = find_violations(sources, {"jacobian"}, record=[1])
    assert [(v.cell, v.what) for v in found] == [(1, "jacobian")]


def test_no_policy_allows_everything():
    assert find_violations(["exec('x')", "J = arm.jacobian(q)"], set()) == []
