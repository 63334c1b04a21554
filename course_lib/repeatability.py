"""Predicting a robot's repeatability from its joint errors (eqs. 3.16-3.18).

>>> import numpy as np, course_lib as cl
>>> arm = cl.robots.planar_3r(0.5, 0.5, 0.1)
>>> J = cl.reduce(arm.jacobian(np.radians([0, 116.6, 0])), "planar")
>>> r = cl.repeatability(J, np.radians(0.1))
>>> r.bound.round(6)
array([0.002029, 0.000951, 0.005236])
>>> r.table.shape, r.signs[1].tolist()
((8, 3), [1, 1, -1])
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from ._validate import as_float_array, check_finite, matrix

__all__ = ["repeatability", "Repeatability", "sign_combinations"]


def sign_combinations(n: int) -> np.ndarray:
    """All 2^n sign vectors in the chapter's order: [+,+,+], [+,+,-], [+,-,+], ..., [-,-,-]
    (the last joint changes fastest). Shape (2^n, n), entries +1/-1."""
    if n < 1:
        raise ValueError("need at least one joint")
    if n > 20:
        raise ValueError(f"2^{n} sign combinations is too many to enumerate; use the closed form")
    return np.array(list(itertools.product((1, -1), repeat=n)), dtype=int)


@dataclass(frozen=True)
class Repeatability:
    """Result of :func:`repeatability`.

    Attributes
    ----------
    signs : (2^n, n) int array, the sign combination of each row of ``table``
    errors : (n,) joint errors used (absolute values)
    table : (2^n, rows) predicted tool errors J (signs * errors), eq. (3.16) applied 2^n times
    bound : (rows,) the worst case per row, max |table| (3.18)
    closed_form : (rows,) sum_j |J_kj| |e_j|, which equals ``bound`` exactly (errata item 4)
    worst : (rows,) index into ``table`` of a combination reaching the bound of each row
    """

    J: np.ndarray
    errors: np.ndarray
    signs: np.ndarray
    table: np.ndarray
    bound: np.ndarray
    closed_form: np.ndarray
    worst: np.ndarray


def repeatability(J, joint_errors) -> Repeatability:
    """The chapter's 2^n enumeration and the exact closed form, for a numeric J (rows, n).

    ``joint_errors`` is one value for every joint or one per joint (radians for revolute
    joints, metres for prismatic ones); the sign does not matter.
    """
    J = matrix(J, "J")
    m, n = J.shape
    e = as_float_array(joint_errors, "joint_errors")
    if e.ndim == 0:
        e = np.full(n, float(e))
    if e.ndim != 1 or e.shape[0] != n:
        raise ValueError(
            f"joint_errors must be one value or one per joint: J has {n} columns (joints), got shape {e.shape}"
        )
    check_finite(e, "joint_errors")
    e = np.abs(e)
    signs = sign_combinations(n)
    table = (signs * e) @ J.T
    bound = np.abs(table).max(axis=0)
    closed = np.abs(J) @ e
    worst = np.abs(table).argmax(axis=0)
    return Repeatability(J=J, errors=e, signs=signs, table=table, bound=bound, closed_form=closed, worst=worst)
