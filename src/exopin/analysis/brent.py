r"""Many bounded scalar minimisations at once: Brent's method stepped in lock step.

Brent's bounded minimiser (golden-section search with parabolic interpolation;
Brent 1973, ch. 5, in the form of Forsythe, Malcolm & Moler 1977, ``FMIN``) keeps,
per problem, the bracket ``[a, b]``, the best point ``x``, the two next best ``w``
and ``v``, and the last two steps ``d`` and ``e``. Every problem here runs exactly
the scalar algorithm; the problems only share the function calls: each round
evaluates ``f`` once, at one new point of every problem still running. Minimum
searches along frequency (Figs. 7 and the markers) thus cost one NumPy call per
round instead of one Python call per point.

The tolerance is absolute in ``x``: ``tol1 = sqrt(2.2e-16) |x| + xatol / 3``, and a
problem stops when ``|x - (a + b) / 2| <= 2 tol1 - (b - a) / 2`` or after ``maxfun``
calls. The tests check, point for point, the same sequence as SciPy's
``minimize_scalar(method="bounded")``.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

GOLDEN = 0.5 * (3.0 - math.sqrt(5.0))
"""The golden-section fraction ``(3 - sqrt 5) / 2``."""
SQRT_EPS = math.sqrt(2.2e-16)
"""Relative part of the tolerance on ``x``."""

__all__ = ["GOLDEN", "SQRT_EPS", "minimize_bounded"]


def minimize_bounded(f: Callable[[np.ndarray, np.ndarray], np.ndarray], lo, hi, *,
                     xatol: float = 1e-5, maxfun: int = 500) -> tuple[np.ndarray, np.ndarray]:
    """Minimise ``P`` scalar functions, function ``k`` on ``[lo[k], hi[k]]``.

    Args:
        f: ``f(idx, x)`` -> the values of the functions ``idx`` (integer array) at the
            points ``x`` (same length); called once per round with every running problem.
        lo, hi: the bounds, each of shape ``(P,)``, ``lo <= hi``.
        xatol: absolute tolerance on ``x``.
        maxfun: most calls of each function.

    Returns:
        ``(x, fx)``: the best point of each problem and its value.
    """
    a = np.array(lo, dtype=float).reshape(-1)
    b = np.array(hi, dtype=float).reshape(-1)
    if a.shape != b.shape:
        raise ValueError("minimize_bounded: lo and hi must have the same length")
    third = xatol / 3.0
    x = a + GOLDEN * (b - a)
    fx = np.asarray(f(np.arange(len(a)), x), dtype=float).copy()
    w, v, fw, fv = x.copy(), x.copy(), fx.copy(), fx.copy()
    d = np.zeros_like(x)  # the last step
    e = np.zeros_like(x)  # the step before it
    calls = np.ones(len(a), dtype=int)

    def running(i: np.ndarray) -> np.ndarray:
        tol1 = SQRT_EPS * np.abs(x[i]) + third
        return (np.abs(x[i] - 0.5 * (a[i] + b[i])) > 2.0 * tol1 - 0.5 * (b[i] - a[i])) & (calls[i] < maxfun)

    idx = np.flatnonzero(running(np.arange(len(a))))
    while idx.size:
        A, B, X, W, V = a[idx], b[idx], x[idx], w[idx], v[idx]
        FX, FW, FV, D, E = fx[idx], fw[idx], fv[idx], d[idx], e[idx]
        tol1 = SQRT_EPS * np.abs(X) + third
        tol2 = 2.0 * tol1
        xm = 0.5 * (A + B)
        # the parabola through (v, fv), (w, fw), (x, fx): its step p / q from x
        try_parabola = np.abs(E) > tol1
        r = (X - W) * (FX - FV)
        q = (X - V) * (FX - FW)
        p = (X - V) * q - (X - W) * r
        q = 2.0 * (q - r)
        p = np.where(q > 0.0, -p, p)
        q = np.abs(q)
        accept = try_parabola & (np.abs(p) < np.abs(0.5 * q * E)) & (p > q * (A - X)) & (p < q * (B - X))
        with np.errstate(divide="ignore", invalid="ignore"):
            step = (p + 0.0) / q
        u = X + step
        toward_middle = np.sign(xm - X) + ((xm - X) == 0)
        step = np.where(((u - A) < tol2) | ((B - u) < tol2), tol1 * toward_middle, step)
        # otherwise a golden-section step into the larger part of the bracket
        into = np.where(X >= xm, A - X, B - X)
        new_e = np.where(accept, D, into)
        new_d = np.where(accept, step, GOLDEN * into)
        sgn = np.sign(new_d) + (new_d == 0)
        U = X + sgn * np.maximum(np.abs(new_d), tol1)
        FU = np.asarray(f(idx, U), dtype=float)
        calls[idx] += 1
        better = FU <= FX
        a[idx] = np.where(better, np.where(U >= X, X, A), np.where(U < X, U, A))
        b[idx] = np.where(better, np.where(U >= X, B, X), np.where(U < X, B, U))
        second = ~better & ((FU <= FW) | (W == X))  # u becomes the second best
        third_ = ~better & ~second & ((FU <= FV) | (V == X) | (V == W))  # u becomes the third
        v[idx] = np.where(better | second, W, np.where(third_, U, V))
        fv[idx] = np.where(better | second, FW, np.where(third_, FU, FV))
        w[idx] = np.where(better, X, np.where(second, U, W))
        fw[idx] = np.where(better, FX, np.where(second, FU, FW))
        x[idx] = np.where(better, U, X)
        fx[idx] = np.where(better, FU, FX)
        d[idx], e[idx] = new_d, new_e
        idx = idx[running(idx)]
    return x, fx
