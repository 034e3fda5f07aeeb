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
import pinocchio as pin

from exopin.leg.model import LegModel

METRICS = ("magnitude_db", "torque_rms", "torque_peak", "torque_p2p", "power_rms",
           "power_peak", "power_mean_abs", "power_mean")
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


def period_metrics(tau: np.ndarray, tau_hat: np.ndarray, qd: np.ndarray, axis: int = -2) -> dict[str, np.ndarray]:
    """All :data:`METRICS` of torques ``tau`` (reference ``tau_hat``, velocities ``qd``)."""
    power = tau * qd
    abs_tau = np.abs(tau)
    abs_p = np.abs(power)
    return {
        "magnitude_db": magnitude_db(tau, tau_hat, axis),
        "torque_rms": np.sqrt(np.mean(tau * tau, axis=axis)),
        "torque_peak": np.max(abs_tau, axis=axis),
        "torque_p2p": p2p(tau, axis),
        "power_rms": np.sqrt(np.mean(power * power, axis=axis)),
        "power_peak": np.max(abs_p, axis=axis),
        "power_mean_abs": np.mean(abs_p, axis=axis),
        "power_mean": np.mean(power, axis=axis),
    }


def linearised_matrices(leg: LegModel, *, armature: bool = True, q0=None) -> tuple[np.ndarray, np.ndarray]:
    """Mass matrix ``M(q0)`` (with or without Je) and stiffness ``K = dG/dq`` at ``q0`` (default hanging)."""
    from exopin.checks import check_type
    from exopin.leg.model import LegModel

    check_type(leg, LegModel, param="leg", what="a LegModel (exopin.load_model(...))")
    model = leg.model
    data = model.createData()
    q = np.zeros(model.nq) if q0 is None else np.asarray(q0, dtype=float)
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    if not armature:
        M = M - np.diag(model.armature)
    K = pin.computeGeneralizedGravityDerivatives(model, data, q)
    return M, np.array(K)


def natural_frequencies(leg: LegModel, *, armature: bool = True) -> np.ndarray:
    r"""Modal natural frequencies [rad/s] of the leg linearised about hanging.

    Solves :math:`\det(K - \omega^2 M) = 0` with :math:`K = \partial G/\partial q`
    at ``q = 0`` and ``M = M(0)`` (with ``Je`` on the diagonal when ``armature``).
    This is eq. 22 generalised to the double pendulum; friction is left out.
    """
    import scipy.linalg

    M, K = linearised_matrices(leg, armature=armature)
    Ks = 0.5 * (K + K.T)
    ev = scipy.linalg.eigh(Ks, M, eigvals_only=True)
    return np.sqrt(np.clip(np.sort(ev), 0.0, None))


def refine_minimum(f, grid: np.ndarray, values: np.ndarray) -> float:
    """Minimise ``f`` near the smallest of ``values`` on ``grid`` (bounded Brent in log omega)."""
    from scipy.optimize import minimize_scalar

    i = int(np.nanargmin(values))
    lo = grid[max(i - 1, 0)]
    hi = grid[min(i + 1, len(grid) - 1)]
    if lo == hi:
        return float(grid[i])
    res = minimize_scalar(lambda x: f(math.exp(x)), bounds=(math.log(lo), math.log(hi)),
                          method="bounded", options={"xatol": 1e-10})
    x = float(math.exp(res.x))
    return x if f(x) <= values[i] else float(grid[i])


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
