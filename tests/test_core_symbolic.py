"""Symbolic results come out in the chapter's compact form, and print in its notation."""
from __future__ import annotations

import pytest
import sympy as sp

import course_lib as cl
from core_helpers import S, rrp_book_jacobian, sym_equal

th1, th2, th3 = S("theta1"), S("theta2"), S("theta3")
a1, a2, a3, d3 = S("a1"), S("a2"), S("a3"), S("d3")
C, Sn = sp.cos, sp.sin


def _no_bigger_than(lib, book, slack=0):
    """Entry by entry: equal to the book's, and no more operations than the book's form."""
    lib, book = sp.Matrix(lib), sp.Matrix(book)
    assert lib.shape == book.shape
    for i in range(lib.rows):
        for j in range(lib.cols):
            x, y = lib[i, j], book[i, j]
            assert sym_equal(x, y), (i, j, x, y)
            assert sp.count_ops(x) <= sp.count_ops(y) + slack, f"entry ({i},{j}) {x} is longer than {y}"


def test_planar_3r_fkine_is_in_compact_form():
    T = cl.robots.planar_3r().symbolic().fkine()
    assert T[0, 0] == C(th1 + th2 + th3)
    assert T[1, 0] == Sn(th1 + th2 + th3)
    assert T[0, 1] == -Sn(th1 + th2 + th3)
    assert sp.expand(T[0, 3] - (a1 * C(th1) + a2 * C(th1 + th2) + a3 * C(th1 + th2 + th3))) == 0
    assert T[2, :3] == sp.Matrix([[0, 0, 1]])


def test_planar_3r_jacobian_is_in_compact_form():
    s1, s12, s123 = Sn(th1), Sn(th1 + th2), Sn(th1 + th2 + th3)
    c1, c12, c123 = C(th1), C(th1 + th2), C(th1 + th2 + th3)
    book = sp.Matrix(
        [
            [-a1 * s1 - a2 * s12 - a3 * s123, -a2 * s12 - a3 * s123, -a3 * s123],
            [a1 * c1 + a2 * c12 + a3 * c123, a2 * c12 + a3 * c123, a3 * c123],
            [0, 0, 0], [0, 0, 0], [0, 0, 0], [1, 1, 1],
        ]
    )
    _no_bigger_than(cl.robots.planar_3r().symbolic().jacobian(), book)


def test_ex3_3_tool_frame_jacobian_is_simplified():
    book = sp.Matrix(
        [
            [a2 * Sn(th3) + a1 * Sn(th2 + th3), a2 * Sn(th3), 0],
            [a3 + a2 * C(th3) + a1 * C(th2 + th3), a3 + a2 * C(th3), a3],
            [1, 1, 1],
        ]
    )
    J3 = cl.reduce(cl.robots.planar_3r().symbolic().jacobian(frame="tool"), "planar")
    _no_bigger_than(J3, book)


def test_rrp_0T3_is_in_textbook_form():
    c1, s1, c2, s2 = C(th1), Sn(th1), C(th2), Sn(th2)
    book = sp.Matrix(
        [
            [c1 * c2, -s1, c1 * s2, d3 * c1 * s2],
            [s1 * c2, c1, s1 * s2, d3 * s1 * s2],
            [-s2, 0, c2, d3 * c2],
            [0, 0, 0, 1],
        ]
    )
    _no_bigger_than(cl.robots.rrp_spherical().symbolic().fkine(), book)


def test_numeric_parameters_that_are_multiples_of_pi_become_exact():
    # alpha = pi/2 given as a float must not leave 6.1e-17 terms in the symbolic result
    arm = cl.SerialArm.from_dh(
        [
            {"joint": "R", "d": 0, "a": 0, "alpha": cl.pi / 2},
            {"joint": "R", "d": 0, "a": 1, "alpha": 0},
        ]
    )
    T = arm.symbolic().fkine()
    assert all(not any(isinstance(a, sp.Float) and abs(a) < 1e-9 for a in e.atoms(sp.Float)) for e in T)
    assert T[2, 2] == 0  # exact zero, not cos(1.5707963267948966)


def test_subs_numeric():
    sym = cl.robots.planar_rr(0.5, 0.5).symbolic()
    import numpy as np

    J = sym.subs_numeric(sym.jacobian(), [0.3, -0.4])
    np.testing.assert_allclose(J, cl.robots.planar_rr(0.5, 0.5).jacobian([0.3, -0.4]), atol=1e-12)
    with pytest.raises(ValueError, match="(?i)joint"):
        sym.subs_numeric(sym.jacobian(), [0.3])


# --------------------------------------------------------------------------- chapter notation
@pytest.mark.parametrize(
    "expr,expected",
    [
        (C(th1), "C_{1}"),
        (Sn(th1 + th2), "S_{12}"),
        (C(th1 + th2 + th3), "C_{123}"),
        (Sn(th2 + th3), "S_{23}"),
    ],
)
def test_tex_uses_chapter_shorthand(expr, expected):
    # C_{1} and C_1 are the same LaTeX
    assert cl.tex(expr).replace(" ", "") in (expected, expected.replace("{", "").replace("}", ""))


def test_tex_of_the_3r_jacobian():
    out = cl.tex(cl.reduce(cl.robots.planar_3r().symbolic().jacobian(), "planar"))
    assert "S_{123}" in out and "C_{12}" in out and "a_{3}" in out
    assert r"\sin" not in out and r"\cos" not in out
    assert "bmatrix" in out


def test_tex_leaves_other_arguments_alone():
    x = S("x")
    assert r"\cos" in cl.tex(C(2 * th1)) or "C_" not in cl.tex(C(2 * th1))
    assert r"\sin" in cl.tex(Sn(x))


def test_show_displays_lhs_and_expression():
    obj = cl.show(Sn(th1 + th2), lhs="y")
    latex = obj._repr_latex_()
    assert "y" in latex and "S_{12}" in latex


def test_elbow_J11_is_in_textbook_form_3_33():
    s1, c1, s2, c2 = Sn(th1), C(th1), Sn(th2), C(th2)
    s23, c23 = Sn(th2 + th3), C(th2 + th3)
    book = sp.Matrix(
        [
            [-a2 * s1 * c2 - a3 * s1 * c23, -a2 * c1 * s2 - a3 * c1 * s23, -a3 * c1 * s23],
            [a2 * c1 * c2 + a3 * c1 * c23, -a2 * s1 * s2 - a3 * s1 * s23, -a3 * s1 * s23],
            [0, a2 * c2 + a3 * c23, a3 * c23],
        ]
    )
    _no_bigger_than(cl.robots.elbow().symbolic().jacobian()[:3, :3], book)


def test_rrp_jacobian_is_in_textbook_form():
    book = rrp_book_jacobian()
    _no_bigger_than(cl.robots.rrp_spherical().symbolic().jacobian(), book)


def test_det_factors_are_in_textbook_form():
    det, factors = cl.det_factors(cl.robots.elbow().symbolic().jacobian()[:3, :3])
    book = -a2 * a3 * Sn(th3) * (a2 * C(th2) + a3 * C(th2 + th3))
    assert sp.count_ops(det) <= sp.count_ops(book)
    assert all(sp.count_ops(f) <= sp.count_ops(a2 * C(th2) + a3 * C(th2 + th3)) for f in factors)
