r"""Metrics over one period, natural frequencies and frequency markers.

Per joint, over the samples of one period (axis ``-2`` of ``(..., n, nv)``
arrays):

* magnitude torque, eq. 18:
  :math:`\tau_{dB} = 20\log_{10}\frac{\max\tau - \min\tau}{\max\hat\tau - \min\hat\tau}`;
* ``torque_rms``, ``torque_peak = max|tau|``, ``torque_p2p = max tau - min tau``;
* with :math:`P = \tau\dot\theta`: ``power_rms``, ``power_peak = max|P|``,
  ``power_mean_abs = mean|P|``, ``power_mean = mean P`` (the net power; summed
  over the joints it equals the mean power lost to friction, while each joint's
  own value also carries the energy the two joints exchange through the coupling).

The paper does not say which statistic its torque and power panels show;
the RMS reproduces its numbers (docs/conventions.md), so it is :data:`DEFAULT_STATISTIC`.
"""

from __future__ import annotations

import math

import numpy as np

from exopin.choices import METRICS  # the command line's choices, in a module that loads nothing
from exopin.leg.model import LegModel


TORQUE_STATISTICS = ("torque_rms", "torque_peak", "torque_p2p")
POWER_STATISTICS = ("power_rms", "power_peak", "power_mean_abs", "power_mean")
DEFAULT_STATISTIC = "rms"


def p2p(x: np.ndarray, axis: int = -2) -> np.ndarray:
    """Peak-to-peak ``max - min`` along ``axis``."""
    return np.max(x, axis=axis) - np.min(x, axis=axis)


def magnitude_db(tau: np.ndarray, tau_hat: np.ndarray, axis: int = -2) -> np.ndarray:
    """Eq. 18: ``20 log10(p2p(tau) / p2p(tau_hat))`` [dB] along ``axis``."""
    num = p2p(tau, axis)
    den = p2p(tau_hat, axis)
    with np.errstate(divide="ignore", invalid="ignore"):
        return 20.0 * np.log10(num / den)


def reduce_period(t: np.ndarray, s1: np.ndarray, ww, ideal_p2p: np.ndarray,
                  metrics=METRICS) -> dict[str, np.ndarray]:
    r"""The one reduction of torque samples to :data:`METRICS` (samples on the last axis).

    Every path that computes a metric comes here: :func:`period_metrics` (the reference
    and parallel engines), the regressor engine's fused blocks
    (:meth:`exopin.dynamics.regressor.Basis.metric_chunks`) and its one-curve minimum
    search (:class:`exopin.dynamics.regressor.MetricCurve`).

    Args:
        t: torques, shape (..., n) with the n samples of one period last; **overwritten**
            (it holds :math:`|P|/\omega` on return).
        s1: the velocity factor, broadcast against ``t``: :math:`P = \omega\,(\tau s_1)`
            (``dq/dphi`` with ``ww = omega``, or ``qd`` itself with ``ww = 1``).
        ww: the frequencies, broadcast against ``t``'s leading axes (``t.shape[:-1]``).
        ideal_p2p: the reference's peak-to-peak torque, the denominator of eq. 18
            (``t.shape[:-1]``; only read for ``magnitude_db``).
        metrics: the metrics to compute (default all).

    Returns:
        metric -> array of shape ``t.shape[:-1]``.
    """
    n = t.shape[-1]
    want = set(metrics)
    res: dict[str, np.ndarray] = {}
    tmax, tmin = t.max(axis=-1), t.min(axis=-1)
    if "magnitude_db" in want:
        with np.errstate(divide="ignore", invalid="ignore"):
            res["magnitude_db"] = 20.0 * np.log10((tmax - tmin) / ideal_p2p)
    if "torque_rms" in want:
        res["torque_rms"] = np.sqrt(np.einsum("...k,...k->...", t, t) / n)
    if "torque_peak" in want:
        res["torque_peak"] = np.maximum(tmax, -tmin)
    if "torque_p2p" in want:
        res["torque_p2p"] = tmax - tmin
    if want & set(POWER_STATISTICS):
        np.multiply(t, s1, out=t)  # P / omega
        if "power_mean" in want:
            res["power_mean"] = ww * (t.sum(axis=-1) / n)
        if "power_rms" in want:
            res["power_rms"] = ww * np.sqrt(np.einsum("...k,...k->...", t, t) / n)
        np.abs(t, out=t)
        if "power_peak" in want:
            res["power_peak"] = ww * t.max(axis=-1)
        if "power_mean_abs" in want:
            res["power_mean_abs"] = ww * (t.sum(axis=-1) / n)
    return {m: res[m] for m in METRICS if m in want}


def period_metrics(tau: np.ndarray, tau_hat: np.ndarray, qd: np.ndarray, axis: int = -2) -> dict[str, np.ndarray]:
    """All :data:`METRICS` of torques ``tau`` (reference ``tau_hat``, velocities ``qd``).

    The samples lie along ``axis``; :func:`reduce_period` does the reduction."""
    t = np.moveaxis(np.array(tau, dtype=float), axis, -1)
    qd = np.moveaxis(np.broadcast_to(qd, np.shape(tau)), axis, -1)
    return reduce_period(t, qd, 1.0, p2p(tau_hat, axis))


def linearised_matrices(leg: LegModel, *, armature: bool = True, q0=None) -> tuple[np.ndarray, np.ndarray]:
    """Mass matrix ``M(q0)`` (with or without Je) and stiffness ``K = dG/dq`` at ``q0`` (default hanging).

    :func:`exopin.dynamics.linear.linearise` without the damping (``K`` symmetrised there)."""
    from exopin.checks import check_type
    from exopin.dynamics.linear import linearise
    from exopin.leg.model import LegModel

    check_type(leg, LegModel, param="leg", what="a LegModel (exopin.load_model(...))")

    M, K, _ = linearise(leg, q0)
    if not armature:
        M = M - np.diag(leg.model.armature)
    return M, K


def natural_frequencies(leg: LegModel, *, armature: bool = True) -> np.ndarray:
    r"""Modal natural frequencies [rad/s] of the leg linearised about hanging.

    Solves :math:`\det(K - \omega^2 M) = 0` with :math:`K = \partial G/\partial q`
    at ``q = 0`` and ``M = M(0)`` (with ``Je`` on the diagonal when ``armature``).
    This is eq. 22 generalised to the double pendulum; friction is left out.
    """
    import scipy.linalg

    M, K = linearised_matrices(leg, armature=armature)
    ev = scipy.linalg.eigh(K, M, eigvals_only=True)
    return np.sqrt(np.clip(np.sort(ev), 0.0, None))


REFINE_XATOL = 1e-10
"""Absolute tolerance in log omega of the minimum refinements (:func:`refine_minima`)."""


def refine_minima(f, grid: np.ndarray, at, best) -> np.ndarray:
    """Refine several grid minima at once: problem ``k`` minimises ``f`` between the neighbours of
    ``grid[at[k]]`` (the grid's edge at an end), where the grid's value is ``best[k]``, by bounded
    Brent in log omega (:func:`exopin.analysis.brent.minimize_bounded`, every problem in lock
    step); the grid's point where the refined one is no better.

    Args:
        f: ``f(k, omegas)`` -> the values of problems ``k`` (integer array) at ``omegas``.
        grid: the increasing grid [rad/s].
        at, best: per problem, the index of its smallest grid value and that value.

    Returns:
        The refined frequency of each problem [rad/s].
    """
    from exopin.analysis.brent import minimize_bounded

    at = np.asarray(at, dtype=int).reshape(-1)
    best = np.asarray(best, dtype=float).reshape(-1)
    out = np.asarray(grid, dtype=float)[at].copy()
    lo = grid[np.maximum(at - 1, 0)]
    hi = grid[np.minimum(at + 1, len(grid) - 1)]
    k = np.flatnonzero(lo != hi)  # a one-point grid has nothing to refine
    if not k.size:
        return out

    def exp(x) -> np.ndarray:  # math.exp, element by element: the same bits as a scalar search
        return np.array([math.exp(v) for v in x])

    x, _ = minimize_bounded(lambda i, u: f(k[i], exp(u)), [math.log(v) for v in lo[k]],
                            [math.log(v) for v in hi[k]], xatol=REFINE_XATOL)
    w = exp(x)
    out[k] = np.where(f(k, w) <= best[k], w, out[k])
    return out


def refine_minimum(f, grid: np.ndarray, values: np.ndarray) -> float:
    """Minimise ``f`` near the smallest of ``values`` on ``grid`` (:func:`refine_minima` of one
    problem: ``f(omega)`` -> a number)."""
    i = int(np.nanargmin(values))
    return float(refine_minima(lambda _, w: np.array([f(float(v)) for v in w]), np.asarray(grid, dtype=float),
                               [i], [values[i]])[0])


def grid_minimum(x: np.ndarray, y: np.ndarray, *, log: bool = True) -> np.ndarray:
    """Abscissa of the smallest value of each curve, refined by a parabola through 3 points.

    Args:
        x: grid, shape (W,), increasing (e.g. frequencies).
        y: values, shape (..., W, nv) with the grid on axis -2.
        log: fit the parabola in ``log x`` (for log-spaced grids).

    Returns:
        Array (..., nv); NaN where the minimum lies on the grid's edge (no interior minimum).
    """
    y = np.asarray(y, dtype=float)
    u = np.log(x) if log else np.asarray(x, dtype=float)
    i = np.nanargmin(np.where(np.isnan(y), np.inf, y), axis=-2)
    inner = (i > 0) & (i < len(x) - 1)
    ic = np.clip(i, 1, len(x) - 2)
    take = lambda k: np.take_along_axis(y, (ic + k)[..., None, :], axis=-2)[..., 0, :]  # noqa: E731
    y0, y1, y2 = take(-1), take(0), take(1)
    u0, u1, u2 = u[ic - 1], u[ic], u[ic + 1]
    den = (u1 - u0) * (y1 - y2) - (u1 - u2) * (y1 - y0)
    num = (u1 - u0) ** 2 * (y1 - y2) - (u1 - u2) ** 2 * (y1 - y0)
    with np.errstate(divide="ignore", invalid="ignore"):
        um = u1 - 0.5 * num / den
    um = np.where(np.isfinite(um) & (um >= u0) & (um <= u2), um, u1)
    out = np.exp(um) if log else um
    return np.where(inner, out, np.nan)
