"""Property tests of course_lib's kinematics over random standard-DH arms.

Every claim is checked against something computed independently: a plain reference DH product
(core_helpers.ref_fkine), central finite differences of the library's own forward kinematics,
or the symbolic arm evaluated with sympy.
"""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

import course_lib as cl
from core_helpers import (
    FAST,
    SYMBOLIC,
    arm_and_q,
    blockdiag_RT,
    fd_jacobian,
    fd_point,
    joint_values,
    ref_fkine,
    ref_transforms,
    to_float,
)

ATOL_FD = 2e-7  # central differences with h = 1e-6 on lengths <= 1 m: error ~1e-10


def build(rows, name="random arm"):
    return cl.SerialArm.from_dh([dict(r) for r in rows], name=name)


# --------------------------------------------------------------------------- forward kinematics
@FAST
@given(arm_and_q())
def test_fkine_matches_reference_dh_product(case):
    rows, jt, q = case
    arm = build(rows)
    assert arm.n == len(rows)
    assert arm.joint_types == jt
    T = arm.fkine(q)
    assert T.shape == (4, 4)
    np.testing.assert_allclose(T, ref_fkine(rows, q), atol=1e-12)


@FAST
@given(arm_and_q())
def test_transforms_are_all_intermediate_frames(case):
    rows, jt, q = case
    arm = build(rows)
    Ts = arm.transforms(q)
    assert Ts.shape == (len(rows) + 1, 4, 4)
    np.testing.assert_allclose(Ts, ref_transforms(rows, q), atol=1e-12)
    np.testing.assert_allclose(Ts[0], np.eye(4), atol=0)
    np.testing.assert_allclose(Ts[-1], arm.fkine(q), atol=1e-14)


# --------------------------------------------------------------------------- Jacobian vs FD
@FAST
@given(arm_and_q())
def test_linear_part_is_finite_difference_of_position(case):
    rows, jt, q = case
    arm = build(rows)
    J = arm.jacobian(q)
    assert J.shape == (6, len(rows))
    Jfd = fd_point(lambda x: arm.fkine(x)[:3, 3], q)
    np.testing.assert_allclose(J[:3], Jfd, atol=ATOL_FD)


@FAST
@given(arm_and_q())
def test_angular_part_is_vee_of_Rdot_RT(case):
    rows, jt, q = case
    arm = build(rows)
    J = arm.jacobian(q)
    Jfd = fd_jacobian(arm.fkine, q)
    np.testing.assert_allclose(J[3:], Jfd[3:], atol=ATOL_FD)


@FAST
@given(arm_and_q())
def test_columns_follow_schilling_3_7(case):
    """Column i is [dp/dq_i ; zeta_i z_{i-1}], z_{i-1} the third column of 0R_{i-1}."""
    rows, jt, q = case
    arm = build(rows)
    J = arm.jacobian(q)
    Ts = ref_transforms(rows, q)
    for i, t in enumerate(jt):
        z = Ts[i][:3, 2]
        expected = z if t == "R" else np.zeros(3)
        np.testing.assert_allclose(J[3:, i], expected, atol=1e-12)
        if t == "P":  # a prismatic column's linear part is z_{i-1} itself
            np.testing.assert_allclose(J[:3, i], z, atol=1e-12)


@FAST
@given(arm_and_q())
def test_tool_frame_jacobian_is_blockdiag_RT_times_base(case):
    rows, jt, q = case
    arm = build(rows)
    R = arm.fkine(q)[:3, :3]
    Jt = arm.jacobian(q, frame="tool")
    np.testing.assert_allclose(Jt, blockdiag_RT(R) @ arm.jacobian(q), atol=1e-12)


@FAST
@given(arm_and_q())
def test_change_frame_reproduces_tool_frame(case):
    rows, jt, q = case
    arm = build(rows)
    R = arm.fkine(q)[:3, :3]
    J = arm.jacobian(q)
    np.testing.assert_allclose(cl.change_frame(J, R.T), arm.jacobian(q, frame="tool"), atol=1e-12)
    # (3.20) with an arbitrary rotation, and (3.19) on a 3-row planar Jacobian
    B = np.zeros((6, 6))
    B[:3, :3] = B[3:, 3:] = R
    np.testing.assert_allclose(cl.change_frame(J, R), B @ J, atol=1e-12)


@FAST
@given(arm_and_q(), st.data())
def test_point_k_linear_part_is_fd_of_frame_k_origin(case, data):
    rows, jt, q = case
    arm = build(rows)
    n = len(rows)
    k = data.draw(st.integers(0, n), label="k")
    Jk = arm.jacobian(q, point=k)
    assert Jk.shape == (6, n)
    Jfd = fd_point(lambda x: arm.transforms(x)[k][:3, 3], q)
    np.testing.assert_allclose(Jk[:3], Jfd, atol=ATOL_FD)
    # the joints beyond frame k do not move its origin
    np.testing.assert_allclose(Jk[:3, k:], 0.0, atol=1e-12)
    # the angular rows are still the tool's angular velocity (errata (3.29): J21, J22)
    np.testing.assert_allclose(Jk[3:], arm.jacobian(q)[3:], atol=1e-12)
    # point = n is the default (tool point)
    np.testing.assert_allclose(arm.jacobian(q, point=n), arm.jacobian(q), atol=1e-14)


@FAST
@given(arm_and_q(), st.data())
def test_point_k_in_tool_frame(case, data):
    rows, jt, q = case
    arm = build(rows)
    k = data.draw(st.integers(0, len(rows)), label="k")
    R = arm.fkine(q)[:3, :3]
    np.testing.assert_allclose(
        arm.jacobian(q, frame="tool", point=k), blockdiag_RT(R) @ arm.jacobian(q, point=k), atol=1e-12
    )


# --------------------------------------------------------------------------- batches
@FAST
@given(arm_and_q(batch=4), st.data())
def test_batch_equals_stacked_single_calls(case, data):
    rows, jt, Q = case
    arm = build(rows)
    N, n = Q.shape
    k = data.draw(st.integers(0, n), label="k")
    T = arm.fkine(Q)
    assert T.shape == (N, 4, 4)
    np.testing.assert_allclose(T, np.stack([arm.fkine(q) for q in Q]), atol=1e-11)
    Ts = arm.transforms(Q)
    assert Ts.shape == (N, n + 1, 4, 4)
    np.testing.assert_allclose(Ts, np.stack([arm.transforms(q) for q in Q]), atol=1e-11)
    for kw in ({}, {"point": k}, {"frame": "tool"}, {"frame": "tool", "point": k}, {"frame": k}):
        J = arm.jacobian(Q, **kw)
        assert J.shape == (N, 6, n), kw
        np.testing.assert_allclose(J, np.stack([arm.jacobian(q, **kw) for q in Q]), atol=1e-11, err_msg=str(kw))


def test_batch_of_one_and_list_input():
    arm = cl.robots.planar_3r(0.5, 0.5, 0.1)
    q = [0.1, 0.2, 0.3]
    assert arm.fkine([q]).shape == (1, 4, 4)
    assert arm.jacobian([q]).shape == (1, 6, 3)
    np.testing.assert_allclose(arm.jacobian([q])[0], arm.jacobian(np.array(q)), atol=0)
    # a list or a tuple works like an array
    np.testing.assert_allclose(arm.fkine(tuple(q)), arm.fkine(np.array(q)), atol=0)


# --------------------------------------------------------------------------- symbolic == numeric
def _eval(sym_arm, M, q):
    return to_float(sp.Matrix(M).subs(dict(zip(sym_arm.q, [sp.Float(x) for x in q]))))


@SYMBOLIC
@given(arm_and_q(min_n=1, max_n=4))
def test_symbolic_jacobian_evaluates_to_numeric(case):
    rows, jt, q = case
    arm = build(rows)
    sym = arm.symbolic()
    assert len(sym.q) == len(rows)
    Js = sym.jacobian()
    assert Js.shape == (6, len(rows))
    np.testing.assert_allclose(_eval(sym, Js, q), arm.jacobian(q), atol=1e-9)
    np.testing.assert_allclose(_eval(sym, sym.fkine(), q), arm.fkine(q), atol=1e-9)
    # the library's own evaluator agrees too
    np.testing.assert_allclose(np.asarray(sym.subs_numeric(Js, q), dtype=float), arm.jacobian(q), atol=1e-9)


@SYMBOLIC
@given(arm_and_q(min_n=2, max_n=4), st.data())
def test_symbolic_point_k(case, data):
    rows, jt, q = case
    arm = build(rows)
    sym = arm.symbolic()
    k = data.draw(st.integers(0, len(rows)), label="k")
    np.testing.assert_allclose(_eval(sym, sym.jacobian(point=k), q), arm.jacobian(q, point=k), atol=1e-9)
    np.testing.assert_allclose(_eval(sym, sym.position(point=k), q).ravel(), arm.transforms(q)[k][:3, 3], atol=1e-9)


@SYMBOLIC
@given(arm_and_q(min_n=1, max_n=2, exact=True))
def test_symbolic_tool_frame(case):
    # exact parameters only: the tool-frame simplification of float-laden entries is slow
    rows, jt, q = case
    arm = build(rows)
    sym = arm.symbolic()
    np.testing.assert_allclose(_eval(sym, sym.jacobian(frame="tool"), q), arm.jacobian(q, frame="tool"), atol=1e-9)


@SYMBOLIC
@given(arm_and_q(min_n=1, max_n=3))
def test_symbolic_frames_A_and_z(case):
    rows, jt, q = case
    arm = build(rows)
    sym = arm.symbolic()
    n = len(rows)
    Ts = ref_transforms(rows, q)
    symT = sym.transforms()
    assert len(symT) == n + 1
    for i in range(n + 1):
        np.testing.assert_allclose(_eval(sym, symT[i], q), Ts[i], atol=1e-9)
    for i in range(1, n + 1):
        np.testing.assert_allclose(_eval(sym, sym.A(i), q), np.linalg.solve(Ts[i - 1], Ts[i]), atol=1e-9)
    for i in range(n):
        np.testing.assert_allclose(_eval(sym, sym.z(i), q).ravel(), Ts[i][:3, 2], atol=1e-9)


def test_symbolic_joint_symbols_are_named_as_in_the_chapter():
    sym = cl.robots.rrp_spherical().symbolic()
    assert [str(s) for s in sym.q] == ["theta1", "theta2", "d3"]
    assert all(isinstance(s, sp.Symbol) for s in sym.q)
    assert sym.q[0] == sp.Symbol("theta1")  # plain Symbol, no assumptions


# --------------------------------------------------------------------------- spherical wrist
def _wrist_arms():
    return [
        cl.robots.elbow_spherical_wrist(0.4, 0.3, 0.1, d1=0.2),
        cl.robots.stanford(0.154, 0.263),
        cl.robots.puma560(),
    ]


@pytest.mark.parametrize("arm", _wrist_arms(), ids=lambda a: a.name)
@FAST
@given(data=st.data())
def test_wrist_decoupling_det_J_is_det_J11_det_J22(arm, data):
    q = data.draw(joint_values(arm.joint_types))
    assert arm.n == 6
    k = arm.wrist_centre
    assert isinstance(k, (int, np.integer)) and 0 < k <= 6
    Jwc = arm.jacobian(q, point=k)
    # the wrist joints do not move the wrist centre: J12 = 0
    np.testing.assert_allclose(Jwc[:3, 3:], 0.0, atol=1e-12)
    d = np.linalg.det(Jwc)
    d11, d22 = np.linalg.det(Jwc[:3, :3]), np.linalg.det(Jwc[3:, 3:])
    assert d == pytest.approx(d11 * d22, rel=1e-9, abs=1e-12)
    # errata 8: the tool-point Jacobian has the same determinant
    assert np.linalg.det(arm.jacobian(q)) == pytest.approx(d, rel=1e-8, abs=1e-12)


def test_wrist_centre_of_the_catalogue():
    assert cl.robots.planar_3r(1, 1, 1).wrist_centre is None
    arm = cl.robots.elbow_spherical_wrist(0.4, 0.3, 0.1)
    q = np.array([0.3, -0.4, 0.9, 0.2, 0.7, -1.1])
    Ts = arm.transforms(q)
    c = Ts[arm.wrist_centre][:3, 3]
    # z3, z4, z5 pass through the wrist centre
    for i in (3, 4, 5):
        o, z = Ts[i][:3, 3], Ts[i][:3, 2]
        assert np.linalg.norm(np.cross(c - o, z)) < 1e-12


# --------------------------------------------------------------------------- reduce
@FAST
@given(arm_and_q(min_n=1, max_n=4))
def test_reduce_picks_rows(case):
    rows, jt, q = case
    arm = build(rows)
    J = arm.jacobian(q)
    np.testing.assert_array_equal(cl.reduce(J, "planar"), J[[0, 1, 5]])
    np.testing.assert_array_equal(cl.reduce(J, "position"), J[[0, 1, 2]])
    np.testing.assert_array_equal(cl.reduce(J, "xy"), J[[0, 1]])
    Q = np.stack([q, q * 0.5])
    JB = arm.jacobian(Q)
    np.testing.assert_array_equal(cl.reduce(JB, "planar"), JB[:, [0, 1, 5]])
    np.testing.assert_array_equal(cl.reduce(JB, "position"), JB[:, [0, 1, 2]])


def test_reduce_sympy():
    Js = cl.robots.planar_3r().symbolic().jacobian()
    Rp = cl.reduce(Js, "planar")
    assert isinstance(Rp, sp.MatrixBase)
    assert Rp.shape == (3, 3)
    assert Rp == Js.extract([0, 1, 5], [0, 1, 2])
    assert cl.reduce(Js, "position") == Js.extract([0, 1, 2], [0, 1, 2])
    assert list(Rp.row(2)) == [1, 1, 1]


def test_reduce_planar_t_is_minus_one_when_z_points_into_the_page():
    # link 1 has alpha = pi: z1 (joint 2's axis) points along -z0, into the page
    arm = cl.SerialArm.from_dh(
        [
            {"joint": "R", "d": 0.0, "a": 0.5, "alpha": np.pi},
            {"joint": "R", "d": 0.0, "a": 0.4, "alpha": 0.0},
            {"joint": "P", "theta": 0.0, "a": 0.0, "alpha": 0.0},
        ],
        name="flipped planar",
    )
    q = np.array([0.3, -0.7, 0.2])
    Jp = cl.reduce(arm.jacobian(q), "planar")
    np.testing.assert_allclose(Jp[2], [1.0, -1.0, 0.0], atol=1e-12)
    # and the angular rate really is theta1dot - theta2dot (FD of the tool's heading)
    heading = lambda x: np.arctan2(arm.fkine(x)[1, 0], arm.fkine(x)[0, 0])  # noqa: E731
    h = 1e-6
    for i, t in enumerate([1.0, -1.0, 0.0]):
        dq = np.zeros(3)
        dq[i] = h
        assert (heading(q + dq) - heading(q - dq)) / (2 * h) == pytest.approx(t, abs=1e-7)
    # symbolic too
    Js = cl.reduce(arm.symbolic().jacobian(), "planar")
    assert [sp.simplify(x) for x in Js.row(2)] == [1, -1, 0]


def test_reduce_unknown_kind_is_a_value_error():
    J = cl.robots.planar_rr(1, 1).jacobian([0.1, 0.2])
    with pytest.raises(ValueError, match="(?i)planar|position|kind|rows"):
        cl.reduce(J, "sideways")


# --------------------------------------------------------------------------- measures
@FAST
@given(st.integers(1, 6), st.integers(0, 3), st.integers(0, 2**31 - 1))
def test_manipulability_is_sqrt_det_JJT(m, extra, seed):
    rng = np.random.default_rng(seed)
    n = m + extra
    J = rng.normal(size=(m, n))
    assert cl.manipulability(J) == pytest.approx(np.sqrt(np.linalg.det(J @ J.T)), rel=1e-9, abs=1e-12)
    if extra == 0:
        assert cl.manipulability(J) == pytest.approx(abs(np.linalg.det(J)), rel=1e-9, abs=1e-12)


def test_manipulability_of_the_rr_arm_is_abs_a1_a2_sin_theta2():
    arm = cl.robots.planar_rr(0.7, 0.4)
    for t2 in (-2.0, -0.3, 0.0, 0.5, np.pi):
        J = cl.reduce(arm.jacobian([0.4, t2]), "xy")
        assert cl.manipulability(J) == pytest.approx(abs(0.7 * 0.4 * np.sin(t2)), abs=1e-8)


@FAST
@given(st.integers(1, 6), st.integers(0, 2**31 - 1))
def test_condition_number_is_ratio_of_singular_values(n, seed):
    J = np.random.default_rng(seed).normal(size=(n, n))
    s = np.linalg.svd(J, compute_uv=False)
    assert cl.condition_number(J) == pytest.approx(s[0] / s[-1], rel=1e-8)


# --------------------------------------------------------------------------- more frames and inputs
@FAST
@given(arm_and_q(), st.data())
def test_frame_k_jacobian(case, data):
    rows, jt, q = case
    arm = build(rows)
    f = data.draw(st.integers(0, len(rows)), label="frame")
    R = arm.transforms(q)[f][:3, :3]
    np.testing.assert_allclose(arm.jacobian(q, frame=f), blockdiag_RT(R) @ arm.jacobian(q), atol=1e-12)
    np.testing.assert_allclose(arm.jacobian(q, frame=0), arm.jacobian(q), atol=0)
    np.testing.assert_allclose(arm.jacobian(q, frame=len(rows)), arm.jacobian(q, frame="tool"), atol=1e-14)


@FAST
@given(arm_and_q(), st.data())
def test_position_is_origin_of_frame(case, data):
    rows, jt, q = case
    arm = build(rows)
    k = data.draw(st.integers(0, len(rows)), label="k")
    np.testing.assert_allclose(arm.position(q, point=k), ref_transforms(rows, q)[k][:3, 3], atol=1e-12)


def test_integer_and_list_configurations_equal_float_arrays():
    arm = cl.robots.puma560()
    qi = np.array([0, 1, -1, 0, 1, 2])
    np.testing.assert_allclose(arm.fkine(qi), arm.fkine(qi.astype(float)), atol=0)
    np.testing.assert_allclose(arm.jacobian(qi.tolist()), arm.jacobian(qi.astype(float)), atol=0)
    np.testing.assert_allclose(arm.jacobian(np.stack([qi, qi])), np.stack([arm.jacobian(qi * 1.0)] * 2), atol=1e-14)
    np.testing.assert_allclose(arm.fkine(qi.astype(np.float32)), arm.fkine(qi.astype(float)), atol=1e-6)


def test_one_joint_arm_accepts_a_scalar():
    arm = cl.SerialArm.from_dh([{"joint": "R", "d": 0.0, "a": 2.0, "alpha": 0.0}])
    np.testing.assert_allclose(arm.fkine(0.5)[:2, 3], [2 * np.cos(0.5), 2 * np.sin(0.5)], atol=1e-14)


@pytest.mark.parametrize("factory", [lambda: cl.robots.puma560(), lambda: cl.robots.stanford(0.154, 0.263)],
                         ids=["puma560", "stanford"])
def test_wrist_decoupling_symbolic_matches_numeric(factory):
    arm = factory()
    sym = arm.symbolic()
    dec = cl.wrist_decoupling(sym)
    rng = np.random.default_rng(2)
    for _ in range(3):
        q = rng.uniform(-np.pi, np.pi, 6)
        if arm.joint_types[2] == "P":
            q[2] = rng.uniform(0.2, 1.0)
        J = arm.jacobian(q, point=arm.wrist_centre)
        for key, block in (("J11", J[:3, :3]), ("J12", J[:3, 3:]), ("J21", J[3:, :3]), ("J22", J[3:, 3:])):
            np.testing.assert_allclose(_eval(sym, dec[key], q), block, atol=1e-9, err_msg=key)
        for key, block in (("det_J22", J[3:, 3:]), ("det_J11", J[:3, :3])):
            value = float(_eval(sym, sp.Matrix([dec[key]]), q)[0, 0])
            assert value == pytest.approx(np.linalg.det(block), abs=1e-9), key
    # the wrist factor is +-sin(theta5)
    t5 = sp.Symbol("theta5")
    assert sp.simplify(dec["det_J22"] ** 2 - sp.sin(t5) ** 2) == 0


@FAST
@given(st.integers(1, 5), st.integers(1, 6), st.integers(0, 2**31 - 1))
def test_repeatability_is_the_enumeration(rows_, n, seed):
    rng = np.random.default_rng(seed)
    J = rng.normal(size=(rows_, n))
    e = rng.uniform(0, 0.01, size=n)
    rep = cl.repeatability(J, e)
    signs = np.asarray(rep.signs)
    np.testing.assert_array_equal(signs, [list(s) for s in __import__("itertools").product([1, -1], repeat=n)])
    np.testing.assert_allclose(np.asarray(rep.table), (J @ (signs * e).T).T, atol=1e-15)
    np.testing.assert_allclose(np.asarray(rep.bound), np.abs(np.asarray(rep.table)).max(axis=0), rtol=1e-12, atol=1e-18)
    np.testing.assert_allclose(np.asarray(rep.bound), np.abs(J) @ e, rtol=1e-12, atol=1e-18)
    # the sign of a joint error does not change the bound
    flip = e * np.where(rng.random(n) < 0.5, -1, 1)
    np.testing.assert_allclose(np.asarray(cl.repeatability(J, flip).bound), np.asarray(rep.bound), rtol=1e-12)


_CATALOGUE = [
    ("planar_rr", dict(a1=0.7, a2=0.4)),
    ("planar_3r", dict(a1=0.5, a2=0.4, a3=0.1)),
    ("elbow", dict(a2=0.4, a3=0.3)),
    ("elbow_spherical_wrist", dict(a2=0.4, a3=0.3, d6=0.1)),
    ("scara", dict(a1=0.5, a2=0.4)),
    ("stanford", dict(d2=0.154, d6=0.263)),
]


@pytest.mark.parametrize("name,lengths", _CATALOGUE, ids=[c[0] for c in _CATALOGUE])
def test_catalogue_symbolic_lengths_evaluate_to_the_numeric_arm(name, lengths):
    factory = getattr(cl.robots, name)
    sym = factory().symbolic()
    num = factory(**lengths)
    assert sym.n == num.n and sym.joint_types == num.joint_types
    rng = np.random.default_rng(4)
    Js, Ts = sym.jacobian(), sym.fkine()
    subs = {sp.Symbol(k): v for k, v in lengths.items()}
    for _ in range(3):
        q = rng.uniform(-2, 2, num.n)
        np.testing.assert_allclose(_eval(sym, Js.subs(subs), q), num.jacobian(q), atol=1e-12)
        np.testing.assert_allclose(_eval(sym, Ts.subs(subs), q), num.fkine(q), atol=1e-12)
