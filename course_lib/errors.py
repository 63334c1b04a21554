"""Errors raised by course_lib.

Every problem with the input is a :class:`ValueError` whose message names the problem, so that a
student sees "joint 2 of 3 ..." rather than a traceback from deep inside numpy or sympy.
"""
from __future__ import annotations

import numpy as np

__all__ = ["SingularityError"]


class SingularityError(ValueError):
    """J is singular, or so close to singular that inverting it is meaningless.

    Attributes
    ----------
    det : float or None
        det J (square J only).
    cond : float
        The condition number of J (ratio of largest to smallest singular value).
    q : ndarray or None
        The configuration, when it was known.
    """

    def __init__(self, message, det=None, cond=None, q=None):
        super().__init__(message)
        self.det = det
        self.cond = cond
        self.q = None if q is None else np.asarray(q, dtype=float)
