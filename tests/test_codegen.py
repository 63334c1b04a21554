"""The generated fast paths (course_lib._codegen) agree with the generic chain they are traced from.

The generic path is reached by switching the fast path off (monkeypatching ``_codegen._run``),
so both run in the same process on the same inputs.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import course_lib as cl
from course_lib import _codegen

ARMS = {
    "planar_rr": lambda: cl.robots.planar_rr(0.5, 0.3),
    "planar_3r": lambda: cl.robots.planar_3r(0.5, 0.5, 0.1),
    "rrp": cl.robots.rrp_spherical,
    "elbow": lambda: cl.robots.elbow(0.4, 0.3, d1=0.2),
    "elbow_wrist": lambda: cl.robots.elbow_spherical_wrist(0.4, 0.3, 0.1, d1=0.2),
    "scara": lambda: cl.robots.scara(0.4, 0.3, 0.2, 0.05),
    "stanford": lambda: cl.robots.stanford(0.15, 0.1),
    "puma560": cl.robots.puma560,
    "prismatic_only": lambda: cl.SerialArm.from_dh([{"joint": "P", "theta": 0.0, "a": 0.0, "alpha": 0.0}]),
    "offsets": lambda: cl.SerialArm.from_dh([
        {"joint": "R", "d": 0.1, "a": 0.2, "alpha": 0.3, "offset": 0.7},
        {"joint": "P", "theta": 0.4, "a": -0.1, "alpha": -math.pi / 2, "offset": 0.05},
        {"joint": "R", "d": -0.2, "a": 0.3, "alpha": math.pi},
    ]),
}


def _generic(monkeypatch, fn, *args, **kw):
    with monkeypatch.context() as m:
        m.setattr(_codegen, "_run", lambda *a, **k: None)
        return fn(*args, **kw)


def _configs(arm, rng):
    """Random configurations plus the 'nice' ones where the generic path snaps to 0/+-1."""
    n = arm.n
    prismatic = np.array([t == "P" for t in arm.joint_types])
    Q = rng.uniform(-math.pi, math.pi, (30, n))
    Q[:, prismatic] = rng.uniform(-1, 1, (30, prismatic.sum()))
    nice = rng.choice([0.0, math.pi / 2, -math.pi / 2, math.pi, 1.0, -1.0], (30, n))
    nice[:, prismatic] = rng.choice([0.0, 0.5, 1.0], (30, prismatic.sum()))
    return np.vstack([Q, nice, np.zeros((1, n))])


def _same(a, b):
    """Equal values, and both zero-signs positive where the generic result is +0.0."""
    assert a.shape == b.shape
    assert np.array_equal(a, b)


@pytest.mark.parametrize("name", sorted(ARMS))
def test_single_configuration_matches_generic_path(name, monkeypatch):
    arm = ARMS[name]()
    rng = np.random.default_rng(7)
    n = arm.n
    for q in _configs(arm, rng):
        for frame, point in [("base", None), ("tool", None), (1, max(0, n - 1)), ("base", 0)]:
            fast = arm.jacobian(q, frame=frame, point=point)
            slow = _generic(monkeypatch, arm.jacobian, q, frame=frame, point=point)
            _same(fast, slow)
            assert not np.signbit(fast[fast == 0]).any(), "zeros are +0.0 like the generic path"
        _same(arm.fkine(q), _generic(monkeypatch, arm.fkine, q))
        _same(arm.transforms(q), _generic(monkeypatch, arm.transforms, q))
        # a list input takes the same fast path
        _same(arm.jacobian(q.tolist()), _generic(monkeypatch, arm.jacobian, q.tolist()))


@pytest.mark.parametrize("name", sorted(ARMS))
def test_batch_is_bit_identical_to_generic_path(name, monkeypatch):
    arm = ARMS[name]()
    Q = _configs(arm, np.random.default_rng(3))
    Q = np.vstack([Q] * 80)  # more than one chunk
    assert Q.shape[0] > _codegen.CHUNK
    for frame, point in [("base", None), ("tool", None), (1, 0)]:
        fast = arm.jacobian(Q, frame=frame, point=point)
        slow = _generic(monkeypatch, arm.jacobian, Q, frame=frame, point=point)
        np.testing.assert_allclose(fast, slow, rtol=0, atol=0)
        assert np.array_equal(np.abs(fast), np.abs(slow))
    np.testing.assert_array_equal(arm.transforms(Q), _generic(monkeypatch, arm.transforms, Q))
    np.testing.assert_array_equal(arm.fkine(Q), _generic(monkeypatch, arm.fkine, Q))


def test_batch_agrees_with_single_configurations():
    arm = cl.robots.puma560()
    Q = np.random.default_rng(5).uniform(-3, 3, (50, 6))
    batch = arm.jacobian(Q)
    for q, J in zip(Q, batch):
        np.testing.assert_allclose(arm.jacobian(q), J, rtol=0, atol=1e-15)


@pytest.mark.parametrize(
    "q, message",
    [
        ([0.1, 0.2], "wrong joint count"),
        ([0.1, float("nan"), 0.3, 0.0, 0.0, 0.0], "NaN"),
        ([0.1, float("inf"), 0.3, 0.0, 0.0, 0.0], "infinite"),
        ([0.0, 90.0, 0.0, 0.0, 0.0, 0.0], "did you pass degrees"),
        (np.array([0.0, 0.0, 45.0, 0.0, 0.0, 0.0]), "did you pass degrees"),
        (np.array([[0.0, 0.0, 45.0, 0.0, 0.0, 0.0]]), "did you pass degrees"),
        (np.full((3, 5), 0.1), "wrong joint count"),
    ],
)
def test_bad_input_still_gets_the_generic_messages(q, message):
    arm = cl.robots.puma560()
    for fn in (arm.jacobian, arm.fkine, arm.transforms):
        with pytest.raises(ValueError, match=message):
            fn(q)


def test_symbolic_lengths_still_refused():
    arm = cl.robots.planar_rr()
    with pytest.raises(ValueError, match="symbolic link parameters"):
        arm.jacobian([0.1, 0.2])
    with pytest.raises(ValueError, match="symbolic link parameters"):
        arm.jacobian(np.zeros((4, 2)))


def test_generated_code_is_the_traced_chain():
    """The generated source is straight-line code: no loops, no calls but sin/cos/_snap."""
    src = _codegen.source(cl.robots.puma560(), "jacobian", 6, 0, "single")
    assert "for " not in src and "while " not in src
    called = {tok.split("(")[0].split()[-1] for tok in src.split("=")[1:] if "(" in tok}
    assert called <= {"_sin", "_cos", "_snap", ""}


# --------------------------------------------------------------------------- symbolic shortcuts
def _old_entry(e):
    """The frame-change simplification before course_lib._trigfast: trigsimp on every entry."""
    import sympy as sp

    if e.atoms(sp.Float):
        return sp.expand(e)
    return sp.factor_terms(sp.trigsimp(sp.expand(e)))


@pytest.mark.parametrize("robot, frame", [("planar_rr", "tool"), ("planar_3r", 1), ("rrp_spherical", 1)])
def test_frame_change_shortcut_gives_trigsimps_form(robot, frame):
    import sympy as sp

    sym = getattr(cl.robots, robot)().symbolic()
    R = sym.R(sym.arm._frame(frame))
    raw = sp.diag(R.T, R.T) * sym.jacobian(simplify=False)
    assert sym.jacobian(frame=frame) == raw.applyfunc(_old_entry)


def test_planar_3r_tool_frame_in_textbook_form():
    import sympy as sp

    a1, a2, a3, t2, t3 = sp.symbols("a1 a2 a3 theta2 theta3")
    J = cl.robots.planar_3r().symbolic().jacobian(frame="tool")
    assert J[:2, :] == sp.Matrix([[a1 * sp.sin(t2 + t3) + a2 * sp.sin(t3), a2 * sp.sin(t3), 0],
                                  [a1 * sp.cos(t2 + t3) + a2 * sp.cos(t3) + a3, a2 * sp.cos(t3) + a3, a3]])


def test_trigfast_leaves_what_it_cannot_finish_to_trigsimp():
    import sympy as sp

    from course_lib._trigfast import compact

    t1, t2 = sp.symbols("theta1 theta2")
    assert compact(sp.sin(t1) * sp.cos(t2)) is None  # a genuine product: not the shortcut's job
    assert compact(sp.tan(t1) * sp.cos(t1)) is None
    assert compact(2 * sp.sin(t1) ** 2 + sp.cos(t1) ** 2) is None  # squares that do not cancel
    assert compact(sp.sin(t1) ** 2 + sp.cos(t1) ** 2) == 1


@pytest.mark.parametrize("robot, point", [("elbow", 3), ("elbow_spherical_wrist", 3), ("stanford", 3)])
def test_det_factors_shortcut_gives_trigsimps_form(robot, point, monkeypatch):
    from course_lib import singularities

    J = getattr(cl.robots, robot)().symbolic().jacobian(point=point)
    blocks = [J[:3, :3]] + ([J[3:, 3:]] if J.cols == 6 else [])
    for M in blocks:
        fast = cl.det_factors(M)
        with monkeypatch.context() as m:
            m.setattr(singularities, "_known_trigsimp", lambda f: None)
            slow = cl.det_factors(M)
        assert fast == slow and str(fast) == str(slow)
