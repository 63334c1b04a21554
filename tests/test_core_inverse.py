"""Inverse velocity (3.23)-(3.28), errata 9: square solve, least squares, SingularityError, damping."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import course_lib as cl
from core_helpers import FAST


def _well_conditioned(rng, m, n):
    U, _ = np.linalg.qr(rng.normal(size=(m, m)))
    V, _ = np.linalg.qr(rng.normal(size=(n, n)))
    k = min(m, n)
    s = rng.uniform(0.2, 3.0, size=k)
    Sig = np.zeros((m, n))
    Sig[:k, :k] = np.diag(s)
    return U @ Sig @ V.T


@FAST
@given(st.integers(1, 6), st.integers(0, 2**31 - 1))
def test_square_solve(n, seed):
    rng = np.random.default_rng(seed)
    J = _well_conditioned(rng, n, n)
    v = rng.normal(size=n)
    qdot = cl.joint_velocities(J, v)
    assert np.shape(qdot) == (n,)
    np.testing.assert_allclose(J @ qdot, v, atol=1e-10)
    np.testing.assert_allclose(qdot, np.linalg.solve(J, v), atol=1e-10)


@FAST
@given(st.integers(2, 6), st.integers(1, 5), st.integers(0, 2**31 - 1))
def test_tall_least_squares(m, n, seed):
    if n >= m:
        n = m - 1
    rng = np.random.default_rng(seed)
    J = _well_conditioned(rng, m, n)
    v = rng.normal(size=m)
    qdot = cl.joint_velocities(J, v)
    np.testing.assert_allclose(qdot, np.linalg.lstsq(J, v, rcond=None)[0], atol=1e-9)


@FAST
@given(st.integers(1, 5), st.integers(1, 4), st.integers(0, 2**31 - 1))
def test_wide_minimum_norm(m, extra, seed):
    rng = np.random.default_rng(seed)
    n = m + extra
    J = _well_conditioned(rng, m, n)
    v = rng.normal(size=m)
    qdot = cl.joint_velocities(J, v)
    np.testing.assert_allclose(J @ qdot, v, atol=1e-9)
    np.testing.assert_allclose(qdot, np.linalg.pinv(J) @ v, atol=1e-9)


def test_planar_3r_position_only_is_minimum_norm():
    arm = cl.robots.planar_3r(0.5, 0.5, 0.1)
    q = np.array([0.2, 0.9, -0.4])
    J = cl.reduce(arm.jacobian(q), "xy")
    v = np.array([0.3, -0.1])
    np.testing.assert_allclose(cl.joint_velocities(J, v), np.linalg.pinv(J) @ v, atol=1e-10)


def _rr_J(t2, a1=0.5, a2=0.5, t1=0.3):
    return cl.reduce(cl.robots.planar_rr(a1, a2).jacobian([t1, t2]), "xy")


@pytest.mark.parametrize("t2", [0.0, 1e-9, -1e-9, np.pi])
def test_singularity_error_at_and_near_theta2_zero(t2):
    J = _rr_J(t2)
    q = np.array([0.3, t2])
    with pytest.raises(cl.SingularityError) as info:
        cl.joint_velocities(J, np.array([1.0, 0.0]), q=q)
    err = info.value
    assert isinstance(err, ValueError)  # SingularityError is a ValueError
    msg = str(err).lower()
    assert "det" in msg or "condition" in msg, msg
    assert err.cond is None or err.cond > 1e6 or not np.isfinite(err.cond)
    if err.det is not None:
        assert abs(err.det) < 1e-6
    assert err.q is not None
    np.testing.assert_allclose(err.q, q)


def test_singularity_error_without_q_still_informative():
    with pytest.raises(cl.SingularityError, match="(?i)det|condition"):
        cl.joint_velocities(_rr_J(0.0), [1.0, 0.0])


@pytest.mark.parametrize("damping", [1e-3, 1e-2, 0.1])
@pytest.mark.parametrize("t2", [0.0, 1e-9])
def test_damping_gives_a_finite_bounded_answer(t2, damping):
    J = _rr_J(t2)
    v = np.array([1.0, 0.0])
    qdot = cl.joint_velocities(J, v, damping=damping)
    assert np.all(np.isfinite(qdot))
    # damped least squares: every singular value s maps to s / (s^2 + lambda^2) <= 1 / (2 lambda);
    # accept damping meaning lambda or lambda^2
    bound = np.linalg.norm(v) * max(1 / (2 * damping), 1 / (2 * np.sqrt(damping)))
    assert np.linalg.norm(qdot) <= bound * (1 + 1e-9)
    # the achievable part of v (along the column space of J) is still mostly produced
    u = np.linalg.svd(J)[0][:, 0]
    assert (J @ qdot) @ u == pytest.approx(v @ u, rel=0.1)


def test_small_damping_matches_exact_away_from_singularity():
    J = _rr_J(1.2)
    v = np.array([0.4, -0.7])
    exact = cl.joint_velocities(J, v)
    damped = cl.joint_velocities(J, v, damping=1e-6)
    np.testing.assert_allclose(damped, exact, rtol=1e-4, atol=1e-8)
    # and damping shrinks the answer
    assert np.linalg.norm(cl.joint_velocities(J, v, damping=0.5)) < np.linalg.norm(exact)


def test_velocities_grow_like_1_over_sin_theta2_towards_the_singularity():
    prev = 0.0
    for deg in (90, 60, 30, 20, 10, 2):
        t = np.radians(deg)
        qdot = cl.joint_velocities(
            cl.reduce(cl.robots.planar_rr(0.5, 0.5).jacobian([t / 2, -t]), "xy"), [1.0, 0.0]
        )
        assert np.linalg.norm(qdot) > prev
        prev = np.linalg.norm(qdot)


def test_arm_method_square_and_singular():
    arm = cl.robots.puma560()
    q = np.array([0.1, -0.6, 0.4, 0.3, 0.8, -0.2])
    v = np.array([0.1, -0.05, 0.02, 0.0, 0.3, -0.1])
    qdot = arm.joint_velocities(q, v)
    np.testing.assert_allclose(arm.jacobian(q) @ qdot, v, atol=1e-9)
    q_sing = q.copy()
    q_sing[4] = 0.0  # theta5 = 0: wrist singularity
    with pytest.raises(cl.SingularityError) as info:
        arm.joint_velocities(q_sing, v)
    np.testing.assert_allclose(info.value.q, q_sing)
    qd = arm.joint_velocities(q_sing, v, damping=0.05)
    assert np.all(np.isfinite(qd))


def test_resolved_rate_follows_a_straight_line():
    arm = cl.robots.planar_rr(0.5, 0.5)
    q0 = np.radians([45.0, -90.0])
    v = np.array([0.1, 0.0, 0.0, 0.0, 0.0, 0.0])
    traj = cl.resolved_rate(arm, q0, v, dt=1e-3, steps=500, rows="xy")
    x = np.asarray(traj.x)
    p0 = arm.fkine(q0)[:3, 3]
    p_end = arm.fkine(np.asarray(traj.q)[-1])[:3, 3]
    T = np.asarray(traj.t)[-1] - np.asarray(traj.t)[0]
    assert T == pytest.approx(0.5, rel=1e-2)
    np.testing.assert_allclose(p_end - p0, [0.1 * T, 0.0, 0.0], atol=2e-3)
    assert x.shape[0] == np.asarray(traj.q).shape[0]


def test_ikine_round_trip():
    arm = cl.robots.puma560()
    q_true = np.array([0.3, -0.5, 0.6, 0.2, 0.9, -0.4])
    target = arm.fkine(q_true)
    res = arm.ikine(target, q0=q_true + 0.1)
    assert res.success
    np.testing.assert_allclose(arm.fkine(res.q), target, atol=1e-8)
    assert res.residual < 1e-8
    # a planar target [x, y, phi] on the planar 3R arm
    arm3 = cl.robots.planar_3r(0.5, 0.5, 0.1)
    res = arm3.ikine(np.array([0.4, 0.5, 0.3]), q0=np.array([0.1, 0.5, 0.1]))
    assert res.success
    T = arm3.fkine(res.q)
    np.testing.assert_allclose(T[:2, 3], [0.4, 0.5], atol=1e-8)
    assert np.arctan2(T[1, 0], T[0, 0]) == pytest.approx(0.3, abs=1e-8)


def test_resolved_rate_more_than_one_turn():
    """Joint values beyond 2*pi produced by the integration itself are not 'degrees'."""
    arm = cl.robots.planar_rr(0.5, 0.5)

    def v(t, q):  # the tool circles the base at 1 rad/s
        p = arm.fkine(cl.wrap_angle(q))[:3, 3]
        return np.array([-p[1], p[0]])

    traj = cl.resolved_rate(arm, [0.0, 1.0], v, dt=0.01, steps=800, rows="xy")
    q_end = np.asarray(traj.q)[-1]
    # 8 s at 1 rad/s: q1 = 8 rad (possibly reported wrapped), elbow unchanged
    assert np.angle(np.exp(1j * (q_end[0] - 8.0))) == pytest.approx(0.0, abs=0.05)
    assert q_end[1] == pytest.approx(1.0, abs=0.05)


def test_resolved_rate_through_the_singularity_is_a_singularity_error():
    """Example 3.4 driven straight on: the stretched pose is reached at x = 1 m."""
    arm = cl.robots.planar_rr(0.5, 0.5)
    with pytest.raises(cl.SingularityError):
        cl.resolved_rate(arm, np.radians([45.0, -90.0]), [1.0, 0.0], dt=0.01, steps=100, rows="xy")


@pytest.mark.parametrize(
    "factory",
    [lambda: cl.robots.puma560(), lambda: cl.robots.elbow_spherical_wrist(0.4, 0.3, 0.1),
     lambda: cl.robots.stanford(0.154, 0.263)],
    ids=["puma560", "elbow+wrist", "stanford"],
)
def test_ikine_reaches_random_poses_from_the_default_start(factory):
    arm = factory()
    rng = np.random.default_rng(21)
    for _ in range(6):
        q = rng.uniform(-np.pi, np.pi, arm.n)
        if arm.joint_types[2] == "P":
            q[2] = rng.uniform(0.1, 1.0)
        T = arm.fkine(q)
        res = arm.ikine(T)
        assert res.success, (q, res)
        np.testing.assert_allclose(arm.fkine(res.q), T, atol=1e-7)
