"""Shared helpers for the core-library tests (test_core_*.py, test_chapter_*.py).

Nothing here uses course_lib's kinematics: the reference forward kinematics below is an
independent, deliberately plain implementation of standard DH,
A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i), used to check the library against.
"""
from __future__ import annotations

import numpy as np
import sympy as sp
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

#: settings for every property test: deterministic (CI), no deadline (sympy is slow), modest size
FAST = settings(
    max_examples=40,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
#: for the symbolic comparisons (sympy simplification per example costs ~0.1-1 s)
SYMBOLIC = settings(
    max_examples=6,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)

HALF_PI = np.pi / 2


# --------------------------------------------------------------------------- reference DH
def dh_matrix(theta, d, a, alpha):
    """Standard DH link transform Rz(theta) Tz(d) Tx(a) Rx(alpha) (numpy)."""
    ct, st_, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array(
        [
            [ct, -st_ * ca, st_ * sa, a * ct],
            [st_, ct * ca, -ct * sa, a * st_],
            [0.0, sa, ca, d],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


def ref_transforms(rows, q):
    """All 0T_i, i = 0..n, for DH rows in the dict form of docs/contract.md (reference code)."""
    T = np.eye(4)
    out = [T]
    for row, qi in zip(rows, q):
        off = row.get("offset", 0.0)
        if row["joint"] == "R":
            A = dh_matrix(qi + off, row["d"], row["a"], row["alpha"])
        else:
            A = dh_matrix(row["theta"], qi + off, row["a"], row["alpha"])
        T = T @ A
        out.append(T)
    return np.array(out)


def ref_fkine(rows, q):
    return ref_transforms(rows, q)[-1]


def vee(W):
    """so(3) -> R^3 (average the two copies of each entry to cancel FD asymmetry)."""
    return 0.5 * np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]])


def fd_jacobian(fk, q, h=1e-6):
    """Central finite-difference 6xn Jacobian of a pose function fk(q) -> 4x4.

    Linear rows: d p / d q_i. Angular rows: vee(dR/dq_i R^T).
    """
    q = np.asarray(q, dtype=float)
    n = q.size
    R = fk(q)[:3, :3]
    J = np.zeros((6, n))
    for i in range(n):
        dq = np.zeros(n)
        dq[i] = h
        Tp, Tm = fk(q + dq), fk(q - dq)
        J[:3, i] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        Rdot = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h)
        J[3:, i] = vee(Rdot @ R.T)
    return J


def fd_point(pos, q, h=1e-6):
    """Central finite-difference 3xn Jacobian of a position function pos(q) -> 3-vector."""
    q = np.asarray(q, dtype=float)
    n = q.size
    J = np.zeros((3, n))
    for i in range(n):
        dq = np.zeros(n)
        dq[i] = h
        J[:, i] = (pos(q + dq) - pos(q - dq)) / (2 * h)
    return J


def blockdiag_RT(R):
    B = np.zeros((6, 6))
    B[:3, :3] = R.T
    B[3:, 3:] = R.T
    return B


# --------------------------------------------------------------------------- strategies
def _exact_angle():
    return st.sampled_from([0.0, HALF_PI, -HALF_PI, np.pi])


def _exact_length():
    return st.sampled_from([0.0, 0.5, 1.0, -0.25])


def _angle():
    # a mix of exact multiples of pi/2 (the chapter's arms are made of them) and generic angles
    return st.one_of(
        st.sampled_from([0.0, HALF_PI, -HALF_PI, np.pi, -np.pi]),
        st.floats(-np.pi, np.pi, allow_nan=False, allow_infinity=False),
    )


def _length():
    return st.one_of(
        st.just(0.0),
        st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False),
    )


@st.composite
def dh_row(draw, joint=None, exact=False):
    angle, length = (_exact_angle, _exact_length) if exact else (_angle, _length)
    joint = draw(st.sampled_from("RP")) if joint is None else joint
    row = {"joint": joint, "a": draw(length()), "alpha": draw(angle())}
    if joint == "R":
        row["d"] = draw(length())
    else:
        row["theta"] = draw(angle())
    if draw(st.booleans()):
        row["offset"] = draw(angle()) if joint == "R" else draw(length())
    return row


@st.composite
def dh_arms(draw, min_n=1, max_n=6, exact=False):
    """Random standard-DH rows (the dict form of docs/contract.md), mixed R/P joints.

    ``exact``: parameters from a few exact values (multiples of pi/2, simple lengths), as in
    the textbook arms, so that symbolic simplification stays quick."""
    n = draw(st.integers(min_n, max_n))
    return [draw(dh_row(exact=exact)) for _ in range(n)]


@st.composite
def joint_values(draw, joint_types):
    """A configuration: revolute in [-pi, pi] rad, prismatic in [-1, 1] m."""
    vals = []
    for jt in joint_types:
        if jt == "R":
            vals.append(draw(st.floats(-np.pi, np.pi, allow_nan=False, allow_infinity=False)))
        else:
            vals.append(draw(st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False)))
    return np.array(vals)


@st.composite
def arm_and_q(draw, min_n=1, max_n=6, batch=None, exact=False):
    """(rows, joint_types, q) with q of shape (n,) or (batch, n)."""
    rows = draw(dh_arms(min_n, max_n, exact=exact))
    jt = "".join(r["joint"] for r in rows)
    if batch is None:
        q = draw(joint_values(jt))
    else:
        q = np.array([draw(joint_values(jt)) for _ in range(batch)])
    return rows, jt, q


# --------------------------------------------------------------------------- sympy helpers
def S(name):
    """A plain sympy Symbol (no assumptions), as the library uses."""
    return sp.Symbol(name)


def sym_equal(A, B):
    """True when A - B is identically zero (matrices or scalars).

    Decided exactly for trigonometric polynomials in the joint angles (the chapter's whole
    subject) by :func:`trig_zero`; anything else falls back to sympy's simplify.
    """
    if isinstance(A, sp.MatrixBase) or isinstance(B, sp.MatrixBase):
        A, B = sp.Matrix(A), sp.Matrix(B)
        if A.shape != B.shape:
            return False
        return all(_is_zero(x) for x in (A - B))
    return _is_zero(sp.sympify(A) - sp.sympify(B))


def trig_zero(x, tol=1e-10):
    """Is x identically zero? True/False, or None when x is not a rational function of sines
    and cosines of sums of symbols.

    Method: expand the trig functions of sums, clear denominators, write cos(t), sin(t) as
    c_t, s_t and reduce the numerator modulo c_t^2 + s_t^2 - 1 (a Groebner basis, so the
    remainder is zero exactly when the identity holds).
    """
    x = sp.expand_trig(sp.sympify(x))
    num, _ = sp.fraction(sp.together(x))
    num = sp.expand(num)
    if num == 0:
        return True
    funcs = num.atoms(sp.sin, sp.cos)
    args = {f.args[0] for f in funcs}
    if any(not a.is_Symbol for a in args):
        return None
    rep, gens, rels = {}, [], []
    for a in sorted(args, key=str):
        c, s_ = sp.Dummy("c_" + a.name), sp.Dummy("s_" + a.name)
        rep[sp.cos(a)], rep[sp.sin(a)] = c, s_
        gens += [c, s_]
        rels.append(c**2 + s_**2 - 1)
    p = num.xreplace(rep)
    if p.atoms(sp.Function):
        return None
    others = sorted(p.free_symbols - set(gens), key=str)
    if not p.is_polynomial(*gens, *others):
        return None
    if rels:
        _, r = sp.reduced(p, rels, *gens, *others, order="lex")
    else:
        r = p
    r = sp.expand(r)
    if r == 0:
        return True
    coeffs = sp.Poly(r, *gens, *others).coeffs() if (gens or others) else [r]
    return all(c.is_number and abs(complex(c)) < tol for c in coeffs)


def _is_zero(x):
    x = sp.sympify(x)
    if x == 0:
        return True
    verdict = trig_zero(x)
    if verdict is not None:
        return verdict
    return sp.simplify(x) == 0


def to_float(M):
    return np.array(sp.Matrix(M).evalf(), dtype=float)


def as_array(x):
    """An attribute that might be a property or a zero-argument method, as ndarray."""
    if callable(x):
        x = x()
    return np.asarray(x, dtype=float)


def rrp_book_jacobian():
    """The 6x3 Jacobian of in-class exercise 3.1 (RRP spherical arm), written out by hand."""
    th1, th2, d3 = sp.Symbol("theta1"), sp.Symbol("theta2"), sp.Symbol("d3")
    c1, s1, c2, s2 = sp.cos(th1), sp.sin(th1), sp.cos(th2), sp.sin(th2)
    return sp.Matrix([
        [-d3 * s1 * s2, d3 * c1 * c2, c1 * s2],
        [d3 * c1 * s2, d3 * s1 * c2, s1 * s2],
        [0, -d3 * s2, c2],
        [0, -s1, 0],
        [0, c1, 0],
        [1, 0, 0],
    ])
