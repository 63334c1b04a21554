"""Cheap trigonometric tidying for the symbolic arm, used before falling back to trigsimp.

sympy's ``trigsimp`` searches over many rewrite rules and costs 0.05-0.5 s an entry on this
machine. The entries of a Jacobian expressed in another frame (``R^T J``, eq. 3.20) need only
two exact identities, applied here directly:

* Pythagoras: ``A sin(x)**2 + A cos(x)**2 + C`` -> ``A + C`` (only when the squares cancel
  completely, so nothing is rewritten half-way);
* angle sums, the inverse of ``expand_trig``: ``sin(u) cos(v) - cos(u) sin(v)`` ->
  ``sin(u - v)`` and so on (sympy's TR10i), which turns ``S_123 C_1 - C_123 S_1`` into the
  chapter's ``S_23``.

:func:`compact` returns the tidied form only when every term is left with at most one
sine or cosine (the chapter's form, which trigsimp itself would not change further); otherwise
None, and the caller keeps its trigsimp path.

>>> import sympy as sp
>>> t1, t2, t3, a1 = sp.symbols("theta1 theta2 theta3 a1")
>>> e = a1*sp.sin(t1 + t2 + t3)*sp.cos(t1) - a1*sp.sin(t1)*sp.cos(t1 + t2 + t3)
>>> compact(e)
a1*sin(theta2 + theta3)
>>> compact(sp.sin(t1)**2 + sp.cos(t1)**2 + a1)
a1 + 1
>>> compact(sp.sin(t1)*sp.cos(t2)) is None
True
"""
from __future__ import annotations

import sympy as sp

__all__ = ["compact", "is_trig_product", "pythagoras"]


def is_trig_product(term):
    """True for a product with two or more sin/cos factors, or a power of one (S1 C2, S1**2)."""
    count = 0
    for factor in sp.Mul.make_args(term):
        base, exp = factor.as_base_exp()
        if isinstance(base, (sp.sin, sp.cos)):
            if exp != 1:
                return True
            count += 1
    return count > 1


def pythagoras(g):
    """``sin(x)**2 + cos(x)**2 -> 1`` wherever the two squares carry the same coefficient."""
    for s in sorted(g.atoms(sp.sin), key=sp.default_sort_key):
        c = sp.cos(*s.args)
        if not (g.has(s ** 2) and g.has(c ** 2)):
            continue
        h = sp.expand(g.subs(s ** 2, 1 - c ** 2))
        if not h.has(c ** 2) and not h.has(s ** 2):
            g = h
    return g


def compact(e):
    """``e`` with the two identities applied, if that leaves one sin/cos per term; else None."""
    from sympy.simplify.fu import TR10i

    g = sp.expand(e)
    if not g.has(sp.sin, sp.cos):
        return g
    if g.has(sp.tan, sp.cot, sp.sec, sp.csc):
        return None
    g = pythagoras(g)
    if any(is_trig_product(t) for t in sp.Add.make_args(g)):
        g = TR10i(g)
    if any(is_trig_product(t) for t in sp.Add.make_args(g)):
        return None
    return g
