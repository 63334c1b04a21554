"""Every worked result of chapter 3, with the errata's corrected values.

Expected symbolic matrices are typed from the chapter (corrected by the errata) with sympy
here, independently of the library; expected numbers are the errata's, or the chapter's
rounded ones where the errata say the chapter is right.
"""
from __future__ import annotations

import itertools

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

import course_lib as cl
from core_helpers import FAST, S, rrp_book_jacobian, sym_equal

th1, th2, th3, th4, th5, th6 = (S(f"theta{i}") for i in range(1, 7))
d3 = S("d3")
a1, a2, a3 = S("a1"), S("a2"), S("a3")
C, Sn = sp.cos, sp.sin
DEG = np.pi / 180


# --------------------------------------------------------------------------- Example 3.1
def chapter_J_3_14():
    s1, s12, s123 = Sn(th1), Sn(th1 + th2), Sn(th1 + th2 + th3)
    c1, c12, c123 = C(th1), C(th1 + th2), C(th1 + th2 + th3)
    return sp.Matrix(
        [
            [-a1 * s1 - a2 * s12 - a3 * s123, -a2 * s12 - a3 * s123, -a3 * s123],
            [a1 * c1 + a2 * c12 + a3 * c123, a2 * c12 + a3 * c123, a3 * c123],
            [0, 0, 0],
            [0, 0, 0],
            [0, 0, 0],
            [1, 1, 1],  # errata 1: three entries, not four
        ]
    )


def test_ex3_1_symbolic_jacobian_3_14():
    sym = cl.robots.planar_3r().symbolic()
    assert list(sym.q) == [th1, th2, th3]
    J = sym.jacobian()
    assert J.shape == (6, 3)
    assert list(J.row(5)) == [1, 1, 1]
    assert sym_equal(J, chapter_J_3_14())


def test_ex3_1_forward_kinematics_3_9_and_3_12():
    sym = cl.robots.planar_3r().symbolic()
    c123, s123 = C(th1 + th2 + th3), Sn(th1 + th2 + th3)
    T = sp.Matrix(
        [
            [c123, -s123, 0, a1 * C(th1) + a2 * C(th1 + th2) + a3 * c123],
            [s123, c123, 0, a1 * Sn(th1) + a2 * Sn(th1 + th2) + a3 * s123],
            [0, 0, 1, 0],
            [0, 0, 0, 1],
        ]
    )
    assert sym_equal(sym.fkine(), T)
    # z1 = z2 = [0 0 1] (3.13)
    for i in (0, 1, 2):
        assert sym_equal(sym.z(i), sp.Matrix([0, 0, 1]))


def test_ex3_1_reduced_planar_3_15():
    J = cl.reduce(cl.robots.planar_3r().symbolic().jacobian(), "planar")
    assert sym_equal(J, chapter_J_3_14().extract([0, 1, 5], [0, 1, 2]))


# --------------------------------------------------------------------------- In-class exercise 3.1
def test_exercise_3_1_rrp_A_matrices_and_0T3_with_corrected_entry():
    sym = cl.robots.rrp_spherical().symbolic()
    assert cl.robots.rrp_spherical().joint_types == "RRP"
    assert list(sym.q) == [th1, th2, d3]
    c1, s1, c2, s2 = C(th1), Sn(th1), C(th2), Sn(th2)
    A1 = sp.Matrix([[c1, 0, -s1, 0], [s1, 0, c1, 0], [0, -1, 0, 0], [0, 0, 0, 1]])
    A2 = sp.Matrix([[c2, 0, s2, 0], [s2, 0, -c2, 0], [0, 1, 0, 0], [0, 0, 0, 1]])
    A3 = sp.Matrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, d3], [0, 0, 0, 1]])
    assert sym_equal(sym.A(1), A1)
    assert sym_equal(sym.A(2), A2)
    assert sym_equal(sym.A(3), A3)
    T = sp.Matrix(
        [
            [c1 * c2, -s1, c1 * s2, d3 * c1 * s2],
            [s1 * c2, c1, s1 * s2, d3 * s1 * s2],
            [-s2, 0, c2, d3 * c2],  # errata 2: -S2, not S2
            [0, 0, 0, 1],
        ]
    )
    T_lib = sym.fkine()
    assert sym_equal(T_lib, T)
    # and the simplified form is the textbook one: entry (3,1) is literally -sin(theta2)
    assert sp.simplify(T_lib[2, 0] + s2) == 0
    R = T_lib[:3, :3]
    assert sym_equal(R.T * R, sp.eye(3))


def test_exercise_3_1_rrp_jacobian():
    J = rrp_book_jacobian()
    assert sym_equal(cl.robots.rrp_spherical().symbolic().jacobian(), J)


# --------------------------------------------------------------------------- Example 3.2(a)
E = 0.1 * DEG
Q32 = np.array([0.0, 116.6 * DEG, 0.0])
CHAPTER_ORDER = [list(s) for s in itertools.product([1, -1], repeat=3)]


@pytest.fixture(scope="module")
def J32():
    return cl.reduce(cl.robots.planar_3r(0.5, 0.5, 0.1).jacobian(Q32), "planar")


def test_ex3_2a_jacobian_3_17_errata_values(J32):
    expected = np.array([[-0.5365, -0.5365, -0.0894], [0.2313, -0.2687, -0.0448], [1, 1, 1]])
    np.testing.assert_allclose(np.round(J32, 4), expected, atol=1e-9)


def test_ex3_2a_all_eight_sign_combinations_in_chapter_order(J32):
    rep = cl.repeatability(J32, [E, E, E])
    signs = np.asarray(rep.signs)
    assert signs.shape == (8, 3)
    np.testing.assert_array_equal(signs, CHAPTER_ORDER)  # includes the missing [-e1, -e2, e3]
    table = np.asarray(rep.table)
    assert table.shape == (8, 3)
    np.testing.assert_allclose(table, (J32 @ (signs * E).T).T, atol=1e-15)
    chapter_rows = [
        [-0.0020, -0.0001, 0.0052],
        [-0.0017, 0.0000, 0.0017],
        [-0.0002, 0.0008, 0.0017],
        [0.0002, 0.0010, -0.0017],
        [-0.0002, -0.0010, 0.0017],  # errata 3: the 5th vector's first entry is negative
        [0.0002, -0.0008, -0.0017],
        [0.0017, -0.0000, -0.0017],  # the 7th row, [-e1, -e2, e3], missing in the chapter's list
        [0.0020, 0.0001, -0.0052],
    ]
    np.testing.assert_allclose(np.round(table, 4), chapter_rows, atol=1e-12)
    # the 7th combination's label really is (-e1, -e2, +e3)
    np.testing.assert_array_equal(signs[6], [-1, -1, 1])
    np.testing.assert_array_equal(signs[4], [-1, 1, 1])


def test_ex3_2a_bounds_and_closed_form(J32):
    rep = cl.repeatability(J32, [E, E, E])
    bound = np.asarray(rep.bound, dtype=float)
    assert bound.shape == (3,)
    np.testing.assert_allclose(bound, [0.00202877, 0.000950808, 0.00523599], atol=1e-8)
    closed = np.asarray(rep.closed_form() if callable(rep.closed_form) else rep.closed_form, dtype=float)
    np.testing.assert_allclose(closed, bound, rtol=1e-12)
    np.testing.assert_allclose(bound, np.abs(np.asarray(rep.table)).max(axis=0), rtol=1e-12)
    np.testing.assert_allclose(bound, np.abs(J32) @ np.full(3, E), rtol=1e-12)
    assert bound[2] == pytest.approx(3 * E)  # e_rz = 0.3 deg


def test_repeatability_closed_form_equals_enumeration_unequal_errors_and_prismatic():
    rng = np.random.default_rng(7)
    arm = cl.robots.rrp_spherical()
    sarm = cl.SerialArm.from_dh(
        [
            {"joint": "R", "d": 0.0, "a": 0.0, "alpha": -np.pi / 2},
            {"joint": "R", "d": 0.0, "a": 0.0, "alpha": np.pi / 2},
            {"joint": "P", "theta": 0.0, "a": 0.0, "alpha": 0.0},
        ]
    )
    for _ in range(5):
        q = np.array([rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(0.2, 1.5)])
        J = arm.jacobian(q)
        np.testing.assert_allclose(J, sarm.jacobian(q), atol=1e-12)
        e = np.array([0.002, 0.001, 0.0005])  # rad, rad, metres
        rep = cl.repeatability(J, e)
        table = np.asarray(rep.table)
        assert table.shape == (8, 6)
        brute = np.array([J @ (np.array(s) * e) for s in CHAPTER_ORDER])
        np.testing.assert_allclose(table, brute, atol=1e-15)
        np.testing.assert_allclose(np.asarray(rep.bound), np.abs(J) @ e, rtol=1e-12, atol=1e-15)


# --------------------------------------------------------------------------- Example 3.2(b)
def _ik(x, y, phi, elbow):
    return np.asarray(cl.ik_planar_3r(x, y, phi, 0.5, 0.5, 0.1, elbow=elbow), dtype=float)


def _map(x, y, elbow):
    arm = cl.robots.planar_3r(0.5, 0.5, 0.1)
    m = cl.repeatability_map(arm, x, y, np.pi / 2, [E, E, E], elbow=elbow)
    return np.asarray(m.ex, dtype=float), np.asarray(m.ey, dtype=float)


def _reachable_points(rng, n, phi=None):
    """Tool points whose wrist (x - a3 cos phi, y - a3 sin phi) lies well inside reach a1 + a2 = 1."""
    phi = np.full(n, np.pi / 2) if phi is None else np.asarray(phi)
    pts = []
    while len(pts) < n:
        x, y = rng.uniform(-1.1, 1.1), rng.uniform(-1.1, 1.1)
        f = phi[len(pts)]
        r = np.hypot(x - 0.1 * np.cos(f), y - 0.1 * np.sin(f))
        if 0.05 < r < 0.98:
            pts.append((x, y))
    return np.array(pts)


@pytest.mark.parametrize("elbow", ["down", "up"])
def test_ik_planar_3r_round_trip_and_branch(elbow):
    rng = np.random.default_rng(3)
    phi = rng.uniform(-np.pi, np.pi, size=40)
    P = _reachable_points(rng, 40, phi)
    q = _ik(P[:, 0], P[:, 1], phi, elbow)
    assert q.shape == (len(P), 3)
    arm = cl.robots.planar_3r(0.5, 0.5, 0.1)
    T = arm.fkine(q)
    np.testing.assert_allclose(T[:, 0, 3], P[:, 0], atol=1e-10)
    np.testing.assert_allclose(T[:, 1, 3], P[:, 1], atol=1e-10)
    heading = np.arctan2(T[:, 1, 0], T[:, 0, 0])
    np.testing.assert_allclose(np.angle(np.exp(1j * (heading - phi))), 0.0, atol=1e-10)
    if elbow == "down":
        assert np.all(q[:, 1] > 0)  # elbow down = theta2 > 0
    else:
        assert np.all(q[:, 1] < 0)


def test_ik_planar_3r_unreachable_is_nan():
    q = _ik(np.array([0.0, 5.0]), np.array([0.6, 5.0]), np.pi / 2, "down")
    assert np.all(np.isfinite(q[0]))
    assert np.all(np.isnan(q[1]))


@pytest.mark.parametrize("elbow", ["down", "up"])
def test_ex3_2b_map_equals_errata_closed_form(elbow):
    rng = np.random.default_rng(11)
    P = _reachable_points(rng, 60)
    x, y = P[:, 0], P[:, 1]
    ex, ey = _map(x, y, elbow)
    t1 = _ik(x, y, np.full_like(x, np.pi / 2), elbow)[:, 0]
    a1_ = 0.5
    np.testing.assert_allclose(ex, E * (np.abs(y) + np.abs(y - a1_ * np.sin(t1)) + 0.1), rtol=1e-9, atol=1e-14)
    np.testing.assert_allclose(ey, E * (np.abs(x) + np.abs(x - a1_ * np.cos(t1))), rtol=1e-9, atol=1e-14)


def test_ex3_2b_map_on_a_grid_mirror_symmetry_and_nan_outside():
    xs = np.linspace(-1.2, 1.2, 25)
    X, Y = np.meshgrid(xs, xs + 0.1)
    exd, eyd = _map(X, Y, "down")
    exu, eyu = _map(-X, Y, "up")
    assert exd.shape == X.shape
    r = np.hypot(X, Y - 0.1)  # phi = 90 deg: the wrist is at (x, y - a3), reach a1 + a2 = 1
    inside = (r < 0.99) & (r > 1e-3)  # r = 0 leaves theta1 free
    outside = r > 1.01
    assert np.all(np.isfinite(exd[inside])) and np.all(np.isnan(exd[outside]))
    np.testing.assert_allclose(exu[inside], exd[inside], rtol=1e-9)
    np.testing.assert_allclose(eyu[inside], eyd[inside], rtol=1e-9)
    # the branches differ somewhere: the mirror is a real statement
    exu_same, _ = _map(X, Y, "up")
    assert np.nanmax(np.abs(exu_same - exd)) > 1e-4


# --------------------------------------------------------------------------- Example 3.3
def test_ex3_3_symbolic_tool_frame_jacobian():
    J3 = cl.reduce(cl.robots.planar_3r().symbolic().jacobian(frame="tool"), "planar")
    expected = sp.Matrix(
        [
            [a2 * Sn(th3) + a1 * Sn(th2 + th3), a2 * Sn(th3), 0],
            [a3 + a2 * C(th3) + a1 * C(th2 + th3), a3 + a2 * C(th3), a3],
            [1, 1, 1],
        ]
    )
    assert sym_equal(J3, expected)
    # simplified: theta1 has disappeared from the tool-frame Jacobian
    assert th1 not in J3.free_symbols


def test_ex3_3_tool_velocity():
    arm = cl.robots.planar_3r(0.5, 0.5, 0.1)
    q = np.array([90, 0, 0]) * DEG
    qdot = np.array([-90, 180, 90]) * DEG  # errata 5: theta3dot is pi/2 rad/s, not 1
    J3 = cl.reduce(arm.jacobian(q, frame="tool"), "planar")
    np.testing.assert_allclose(J3, [[0, 0, 0], [1.1, 0.6, 0.1], [1, 1, 1]], atol=1e-12)
    v = J3 @ qdot
    np.testing.assert_allclose(np.round(v, 4), [0.0, 0.3142, 3.1416], atol=1e-12)
    assert v[0] == pytest.approx(0.0, abs=1e-12)
    assert v[2] == pytest.approx(np.pi)
    # (3.19): 0J = 0R3 3J
    R = arm.fkine(q)[:3, :3]
    np.testing.assert_allclose(cl.change_frame(arm.jacobian(q, frame="tool"), R), arm.jacobian(q), atol=1e-12)


# --------------------------------------------------------------------------- Example 3.4
def test_ex3_4_det_and_inverse_3_26_3_27():
    J = cl.reduce(cl.robots.planar_rr().symbolic().jacobian(), "xy")
    s1, c1, s12, c12 = Sn(th1), C(th1), Sn(th1 + th2), C(th1 + th2)
    assert sym_equal(J, sp.Matrix([[-a1 * s1 - a2 * s12, -a2 * s12], [a1 * c1 + a2 * c12, a2 * c12]]))
    det, factors = cl.det_factors(J)
    assert sym_equal(det, a1 * a2 * Sn(th2))
    assert any(sym_equal(f, Sn(th2)) or sym_equal(f, -Sn(th2)) for f in factors)
    inv = (1 / (a1 * a2 * Sn(th2))) * sp.Matrix([[a2 * c12, a2 * s12], [-a1 * c1 - a2 * c12, -a1 * s1 - a2 * s12]])
    assert sym_equal(inv * J, sp.eye(2))
    assert sym_equal(J * inv, sp.eye(2))


EX34 = [  # (theta1, theta2) deg; chapter's table (1 dp); errata's 5 dp where given
    ((45, -90), (-1.4, 2.8), (-1.41421, 2.82843)),
    ((30, -60), (-2.0, 4.0), None),
    ((15, -30), (-3.9, 7.7), None),
    ((10, -20), (-5.8, 11.5), None),
    ((5, -10), (-11.5, 22.9), None),
    ((1, -2), (-57.3, 114.6), (-57.29869, 114.59738)),
]


@pytest.mark.parametrize("angles,one_dp,five_dp", EX34, ids=[str(r[0]) for r in EX34])
def test_ex3_4_joint_velocity_table(angles, one_dp, five_dp):
    arm = cl.robots.planar_rr(0.5, 0.5)
    q = np.array(angles) * DEG
    J = cl.reduce(arm.jacobian(q), "xy")
    qdot = cl.joint_velocities(J, np.array([1.0, 0.0]))
    np.testing.assert_allclose(J @ qdot, [1.0, 0.0], atol=1e-10)
    np.testing.assert_allclose(np.round(qdot, 1), one_dp, atol=1e-9)
    if five_dp is not None:
        np.testing.assert_allclose(np.round(qdot, 5), five_dp, atol=1e-9)
    # the arm's own method picks the [vx, vy] rows for a 2-vector v
    np.testing.assert_allclose(arm.joint_velocities(q, [1.0, 0.0]), qdot, atol=1e-12)
    # the tool starts on the x0 axis
    assert arm.fkine(q)[1, 3] == pytest.approx(0.0, abs=1e-12)


# --------------------------------------------------------------------------- Example 3.5
def test_ex3_5_elbow_J11_3_33():
    sym = cl.robots.elbow().symbolic()
    J11 = sym.jacobian()[:3, :3]
    s1, c1, s2, c2, s23, c23 = Sn(th1), C(th1), Sn(th2), C(th2), Sn(th2 + th3), C(th2 + th3)
    expected = sp.Matrix(
        [
            [-a2 * s1 * c2 - a3 * s1 * c23, -a2 * c1 * s2 - a3 * c1 * s23, -a3 * c1 * s23],
            [a2 * c1 * c2 + a3 * c1 * c23, -a2 * s1 * s2 - a3 * s1 * s23, -a3 * s1 * s23],
            [0, a2 * c2 + a3 * c23, a3 * c23],
        ]
    )
    assert sym_equal(J11, expected)
    # (3.32): the wrist-centre position
    p = sym.fkine()[:3, 3]
    assert sym_equal(p, sp.Matrix([c1 * (a2 * c2 + a3 * c23), s1 * (a2 * c2 + a3 * c23), a2 * s2 + a3 * s23]))


def _has_factor(factors, g):
    return any(sym_equal(f, g) or sym_equal(f, -g) for f in factors)


def test_ex3_5_det_J11_factors_errata_sign():
    J11 = cl.robots.elbow().symbolic().jacobian()[:3, :3]
    det, factors = cl.det_factors(J11)
    expected = -a2 * a3 * Sn(th3) * (a2 * C(th2) + a3 * C(th2 + th3))  # errata 7
    assert sym_equal(det, expected)
    assert not sym_equal(det, -expected)
    assert _has_factor(factors, Sn(th3))
    assert _has_factor(factors, a2 * C(th2) + a3 * C(th2 + th3))
    # every factor divides the determinant: their product is +-det up to constant factors
    prod = sp.Mul(*factors)
    ratio = sp.simplify(det / prod)
    assert ratio.free_symbols <= {a2, a3}, ratio


def test_wrist_decoupling_elbow_spherical_wrist():
    dec = cl.wrist_decoupling(cl.robots.elbow_spherical_wrist().symbolic())
    for key in ("J11", "J12", "J21", "J22", "det_J11", "det_J22"):
        assert key in dec
    assert sym_equal(dec["J12"], sp.zeros(3, 3))
    assert sym_equal(dec["det_J22"], -Sn(th5))  # errata 8
    assert sym_equal(dec["det_J11"], -a2 * a3 * Sn(th3) * (a2 * C(th2) + a3 * C(th2 + th3)))
    # J21 = [z0 z1 z2] of the elbow
    z = cl.robots.elbow().symbolic()
    assert sym_equal(dec["J21"], sp.Matrix.hstack(z.z(0), z.z(1), z.z(2)))


def test_rrp_det_of_linear_block():
    Jv = cl.reduce(cl.robots.rrp_spherical().symbolic().jacobian(), "position")
    det, factors = cl.det_factors(Jv)
    assert sym_equal(det, -(d3**2) * Sn(th2))
    assert _has_factor(factors, Sn(th2))


def test_scara_det_of_vx_vy_vz_wz_block():
    J = cl.robots.scara().symbolic().jacobian()
    assert J.shape == (6, 4)
    M = J.extract([0, 1, 2, 5], [0, 1, 2, 3])
    det, factors = cl.det_factors(M)
    assert sym_equal(det, a1 * a2 * Sn(th2))
    assert _has_factor(factors, Sn(th2))


def test_spherical_wrist_det_J22_at_random_q():
    arm = cl.robots.elbow_spherical_wrist(0.4, 0.3, 0.1)
    rng = np.random.default_rng(5)
    for _ in range(10):
        q = rng.uniform(-np.pi, np.pi, 6)
        J = arm.jacobian(q, point=arm.wrist_centre)
        assert np.linalg.det(J[3:, 3:]) == pytest.approx(-np.sin(q[4]), abs=1e-12)
        a2_, a3_ = 0.4, 0.3
        d11 = -a2_ * a3_ * np.sin(q[2]) * (a2_ * np.cos(q[1]) + a3_ * np.cos(q[1] + q[2]))
        assert np.linalg.det(J[:3, :3]) == pytest.approx(d11, abs=1e-12)
        assert np.linalg.det(arm.jacobian(q)) == pytest.approx(d11 * -np.sin(q[4]), abs=1e-12)


# --------------------------------------------------------------------------- classify_singularity
def test_classify_rr_stretched_is_boundary():
    arm = cl.robots.planar_rr(1.0, 0.5)
    assert cl.classify_singularity(arm, [0.3, 0.0]) == "boundary"


def test_classify_rr_folded_depends_on_link_lengths():
    # errata 6: a1 = a2 folded puts the tool at the base, inside the workspace
    assert cl.classify_singularity(cl.robots.planar_rr(0.5, 0.5), [0.3, np.pi]) == "interior"
    assert cl.classify_singularity(cl.robots.planar_rr(1.0, 0.5), [0.3, np.pi]) == "boundary"
    assert cl.classify_singularity(cl.robots.planar_rr(1.0, 0.5), [0.3, -np.pi]) == "boundary"


def test_classify_elbow():
    arm = cl.robots.elbow(1.0, 1.0)
    assert cl.classify_singularity(arm, [0.2, 0.5, 0.0]) == "boundary"
    # wrist centre on z0: a2 C2 + a3 C23 = 0 with theta3 != 0
    q = [0.2, 60 * DEG, 60 * DEG]
    assert np.hypot(*arm.fkine(q)[:2, 3]) == pytest.approx(0.0, abs=1e-12)
    assert cl.classify_singularity(arm, q) == "interior"


@pytest.mark.parametrize(
    "arm,q,expected",
    [
        (cl.robots.elbow(1.0, 1.0), [0.2, 0.5, np.pi], "interior"),  # wrist centre at the shoulder
        (cl.robots.elbow(1.0, 0.5), [0.2, 0.5, np.pi], "boundary"),  # inner sphere r = a2 - a3
        (cl.robots.elbow_spherical_wrist(0.4, 0.3, 0.1), [0.2, 0.5, 1.0, 0.3, 0.0, 0.4], "interior"),
        (cl.robots.elbow_spherical_wrist(0.4, 0.3, 0.1), [0.2, 0.5, 0.0, 0.3, 0.7, 0.4], "boundary"),
        (cl.robots.puma560(), [0.2, -0.5, 0.4, 0.3, 0.0, 0.4], "interior"),  # theta5 = 0
        (cl.robots.planar_3r(0.5, 0.5, 0.1), [0.2, 0.0, 0.4], "boundary"),
        (cl.robots.rrp_spherical(), [0.2, 0.0, 0.7], "interior"),  # tool on z0
        (cl.robots.rrp_spherical(), [0.2, 0.5, 0.0], "interior"),  # d3 = 0: tool at the base
        (cl.robots.scara(0.5, 0.4), [0.2, 0.0, 0.1, 0.3], "boundary"),
        (cl.robots.scara(0.5, 0.5), [0.2, np.pi, 0.1, 0.3], "interior"),
    ],
    ids=["elbow-folded-equal", "elbow-folded", "wrist-theta5", "wrist-arm-stretched", "puma-theta5",
         "3r-stretched", "rrp-on-z0", "rrp-d3-zero", "scara-stretched", "scara-folded-equal"],
)
def test_classify_more_catalogue_cases(arm, q, expected):
    assert cl.classify_singularity(arm, q) == expected


@pytest.mark.parametrize(
    "arm,q",
    [
        (cl.robots.planar_rr(1.0, 0.5), [0.3, 1.0]),
        (cl.robots.planar_rr(0.5, 0.5), [0.3, -2.0]),
        (cl.robots.elbow(1.0, 0.8), [0.2, 0.5, 1.0]),
    ],
    ids=["rr", "rr-equal", "elbow"],
)
def test_classify_nonsingular_is_none(arm, q):
    assert cl.classify_singularity(arm, q) is None


@FAST
@given(
    st.floats(0.2, 1.0), st.floats(0.2, 1.0), st.floats(0.0, 0.3),
    st.floats(0.05, 0.95), st.floats(-np.pi, np.pi), st.floats(-np.pi, np.pi),
    st.sampled_from(["down", "up"]),
)
def test_ik_planar_3r_random_lengths_round_trip(a1_, a2_, a3_, frac, psi, phi, elbow):
    """Wrist points on a circle between the inner and outer reach, any tool angle."""
    lo, hi = abs(a1_ - a2_), a1_ + a2_
    r = lo + frac * (hi - lo)
    x = r * np.cos(psi) + a3_ * np.cos(phi)
    y = r * np.sin(psi) + a3_ * np.sin(phi)
    q = np.asarray(cl.ik_planar_3r(x, y, phi, a1_, a2_, a3_, elbow=elbow))
    assert q.shape == (3,)
    T = cl.robots.planar_3r(a1_, a2_, a3_).fkine(q)
    assert T[0, 3] == pytest.approx(x, abs=1e-9) and T[1, 3] == pytest.approx(y, abs=1e-9)
    assert np.angle(np.exp(1j * (np.arctan2(T[1, 0], T[0, 0]) - phi))) == pytest.approx(0.0, abs=1e-9)
    assert (q[1] > 0) if elbow == "down" else (q[1] < 0)
    # outside the annulus: NaN
    for rr in (hi * 1.01 + 1e-3, lo * 0.99 - 1e-3):
        if rr <= 0:
            continue
        qq = cl.ik_planar_3r(rr * np.cos(psi) + a3_ * np.cos(phi), rr * np.sin(psi) + a3_ * np.sin(phi), phi,
                             a1_, a2_, a3_, elbow=elbow)
        assert np.all(np.isnan(qq))


@FAST
@given(st.floats(-np.pi, np.pi), st.floats(0.05, 0.95), st.floats(-np.pi, np.pi),
       st.tuples(st.floats(0, 0.01), st.floats(0, 0.01), st.floats(0, 0.01)))
def test_repeatability_map_unequal_errors_closed_form(psi, frac, phi, errs):
    """Row by row: e_x = e1 |y| + e2 |y - a1 S1| + e3 a3 |S123|, e_y likewise with x and C."""
    arm = cl.robots.planar_3r(0.5, 0.4, 0.1)
    r = 0.1 + frac * 0.8
    x, y = r * np.cos(psi) + 0.1 * np.cos(phi), r * np.sin(psi) + 0.1 * np.sin(phi)
    m = cl.repeatability_map(arm, np.array([x]), np.array([y]), phi, list(errs), elbow="down")
    t1 = cl.ik_planar_3r(x, y, phi, 0.5, 0.4, 0.1)[0]
    e1, e2, e3 = errs
    ex = e1 * abs(y) + e2 * abs(y - 0.5 * np.sin(t1)) + e3 * 0.1 * abs(np.sin(phi))
    ey = e1 * abs(x) + e2 * abs(x - 0.5 * np.cos(t1)) + e3 * 0.1 * abs(np.cos(phi))
    assert np.asarray(m.ex)[0] == pytest.approx(ex, rel=1e-9, abs=1e-15)
    assert np.asarray(m.ey)[0] == pytest.approx(ey, rel=1e-9, abs=1e-15)
    assert np.asarray(m.erz)[0] == pytest.approx(e1 + e2 + e3, rel=1e-12, abs=1e-15)


def test_ex3_3_planar_frame_change_3_19():
    """3J = 3R0 0J on the reduced [vx, vy, wz] Jacobian, as the chapter computes it."""
    arm = cl.robots.planar_3r(0.5, 0.5, 0.1)
    rng = np.random.default_rng(8)
    for _ in range(5):
        q = rng.uniform(-np.pi, np.pi, 3)
        R03 = arm.fkine(q)[:3, :3]
        J0 = cl.reduce(arm.jacobian(q), "planar")
        J3 = cl.reduce(arm.jacobian(q, frame="tool"), "planar")
        np.testing.assert_allclose(cl.change_frame(J0, R03.T), J3, atol=1e-12)
        np.testing.assert_allclose(cl.change_frame(J0, R03[:2, :2].T), J3, atol=1e-12)
    # symbolic, with the chapter's 3R0
    sym = cl.robots.planar_3r().symbolic()
    c, s = C(th1 + th2 + th3), Sn(th1 + th2 + th3)
    R30 = sp.Matrix([[c, s, 0], [-s, c, 0], [0, 0, 1]])
    J3s = cl.change_frame(cl.reduce(sym.jacobian(), "planar"), R30)
    assert sym_equal(J3s, cl.reduce(sym.jacobian(frame="tool"), "planar"))


def test_det_factors_keep_prismatic_joint_variables():
    """d3 = 0 (the tool at the base) is a singular configuration of the RRP and Stanford arms,
    once det_factors is told which symbols are joints."""
    rrp = cl.robots.rrp_spherical().symbolic()
    det, factors = cl.det_factors(cl.reduce(rrp.jacobian(), "position"), joints=rrp)
    assert sym_equal(det, -(d3**2) * Sn(th2))
    assert any(f.has(d3) and not f.has(th2) for f in factors), factors
    stanford = cl.robots.stanford().symbolic()
    det, factors = cl.det_factors(stanford.jacobian(point=3), joints=stanford.q)
    assert sym_equal(det, d3**2 * Sn(th2) * Sn(th5))
    assert _has_factor(factors, Sn(th2)) and _has_factor(factors, Sn(th5))
    assert any(f.has(d3) and not f.has(th2) for f in factors), factors
    # the Stanford arm's offset d2 is a length, not a configuration
    assert not any(f.free_symbols <= {sp.Symbol("d2")} for f in factors), factors
    # link lengths are not configurations: they are not listed
    _, factors = cl.det_factors(cl.reduce(cl.robots.planar_rr().symbolic().jacobian(), "xy"))
    assert not any(f.free_symbols <= {a1, a2} for f in factors), factors


def test_det_factors_has_no_memory_of_earlier_arms():
    """What counts as a joint depends on the call alone, not on which arms were built before."""
    M = sp.Matrix([[d3, 0], [0, Sn(th2)]])
    before = cl.det_factors(M)
    for arm in (cl.robots.rrp_spherical(), cl.robots.stanford(), cl.robots.scara()):
        arm.symbolic()
    assert cl.det_factors(M) == before
    assert before[1] == [Sn(th2)]                     # d3 is taken for a constant by default
    assert set(cl.det_factors(M, joints=[th2, d3])[1]) == {d3, Sn(th2)}


_FEW = settings(max_examples=8, deadline=None, derandomize=True, database=None)


@_FEW
@given(st.floats(0.2, 1.0), st.floats(0.2, 1.0), st.floats(-np.pi, np.pi), st.sampled_from([0.0, np.pi]))
def test_classify_rr_random_lengths(a1_, a2_, t1, t2):
    arm = cl.robots.planar_rr(a1_, a2_)
    expected = "interior" if (t2 == np.pi and abs(a1_ - a2_) < 1e-9) else "boundary"
    assert cl.classify_singularity(arm, [t1, t2]) == expected
    assert cl.classify_singularity(arm, [t1, t2 + 0.3]) is None


@_FEW
@given(st.floats(0.2, 1.0), st.floats(0.2, 1.0), st.floats(-np.pi, np.pi), st.floats(0.3, 2.8))
def test_classify_elbow_wrist_on_z0_is_interior(a2_, a3_, t1, t3):
    t2 = np.arctan2(a2_ + a3_ * np.cos(t3), a3_ * np.sin(t3))  # a2 C2 + a3 C23 = 0
    arm = cl.robots.elbow(a2_, a3_)
    assert np.hypot(*arm.fkine([t1, t2, t3])[:2, 3]) == pytest.approx(0.0, abs=1e-12)
    assert cl.classify_singularity(arm, [t1, t2, t3]) == "interior"
    assert cl.classify_singularity(arm, [t1, t2, 0.0]) == "boundary"
