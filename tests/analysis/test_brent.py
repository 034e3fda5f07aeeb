"""exopin.analysis.brent and the batched minimum searches: the same steps as one search at a time.

The oracle is SciPy's own bounded Brent (``minimize_scalar(method="bounded")``), run one
problem at a time on the same functions: the lock-step version must give the same
points to the last bit, so the figures' minima do not depend on how they are batched.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from conftest import random_design
from exopin.analysis.brent import minimize_bounded
from exopin.leg.design import EXOROBOWALKER


def _problems(rng, count):
    """Smooth, kinked and flat functions on random intervals (some of zero width)."""
    c = rng.normal(size=(count, 5))
    lo = rng.uniform(-3.0, 0.0, count)
    hi = lo + rng.uniform(0.0, 4.0, count)
    hi[:3] = lo[:3]
    kind = np.arange(count) % 3

    def f(k, x):
        if kind[k] == 0:
            return c[k, 0] * math.cos(3.0 * c[k, 1] * x) + c[k, 2] * x * x
        if kind[k] == 1:
            return abs(x - c[k, 4]) + 0.1 * c[k, 3] * x
        return 1.0  # flat: every point is a minimum
    return f, lo, hi


@pytest.mark.parametrize("xatol", [1e-10, 1e-5, 0.3])
def test_lock_step_equals_one_search_at_a_time(xatol):
    f, lo, hi = _problems(np.random.default_rng(11), 120)
    calls = []

    def batch(idx, x):
        calls.append(len(idx))
        return np.array([f(k, v) for k, v in zip(idx, x)])

    x, fx = minimize_bounded(batch, lo, hi, xatol=xatol)
    for k in range(len(lo)):
        ref = minimize_scalar(lambda v: f(k, v), bounds=(lo[k], hi[k]), method="bounded",
                              options={"xatol": xatol})
        assert x[k] == ref.x and fx[k] == ref.fun, k
    assert calls[0] == len(lo) and all(b <= a for a, b in zip(calls, calls[1:]))  # finished ones drop out


def test_maxfun_stops_every_problem():
    f, lo, hi = _problems(np.random.default_rng(12), 30)
    count = np.zeros(30, int)

    def batch(idx, x):
        count[idx] += 1
        return np.array([f(k, v) for k, v in zip(idx, x)])

    minimize_bounded(batch, lo, hi, xatol=1e-14, maxfun=4)
    assert count.max() == 4


def test_mismatched_bounds_are_refused():
    with pytest.raises(ValueError, match="same length"):
        minimize_bounded(lambda i, x: x, [0.0, 1.0], [1.0])


def test_metric_curves_equal_single_curves_to_the_last_bit():
    """MetricCurves.at(idx, w)[k] is curve idx[k] called alone at w[k], for every metric."""
    from exopin.analysis.metrics import METRICS
    from exopin.dynamics.regressor import IDEAL_P2P, Basis, MetricCurve, MetricCurves, design_params
    from exopin.dynamics.trajectory import PaperSwing

    rng = np.random.default_rng(5)
    phase = PaperSwing().phase_samples(64, "analytic")
    designs = [random_design(rng, f"m{i}") for i in range(4)]
    ref = (Basis.for_design(EXOROBOWALKER.ideal(), phase), design_params(EXOROBOWALKER.ideal()))
    idx = rng.integers(0, len(designs), 25)
    w = rng.uniform(0.1, 10.0, 25)
    for metric in METRICS + (IDEAL_P2P,):
        curves = [MetricCurve(Basis.for_design(d, phase), design_params(d), metric,
                              reference=ref if metric == "magnitude_db" else None) for d in designs]
        got = MetricCurves(curves).at(idx, w)
        want = np.array([curves[i]([v])[0] for i, v in zip(idx, w)])
        np.testing.assert_array_equal(got, want, err_msg=metric)


def test_minimum_frequencies_equal_the_scalar_search():
    """One batch of designs gives, per design and joint, the point of a SciPy search on that
    design's curve alone (grid minimum, then bounded Brent in log omega)."""
    from exopin.analysis.sweep import minimum_frequencies, omega_grid
    from exopin.dynamics.regressor import Basis, MetricCurve, design_params
    from exopin.dynamics.trajectory import PaperSwing

    rng = np.random.default_rng(8)
    designs = [EXOROBOWALKER, EXOROBOWALKER.with_inertia(0.0)] + [random_design(rng, f"b{i}") for i in range(8)]
    grid = omega_grid(0.1, 10.0, 60, spacing="log")
    got = minimum_frequencies(designs, grid=grid, samples=64, db_reference=EXOROBOWALKER)
    phase = PaperSwing().phase_samples(64, "analytic")
    ideal = EXOROBOWALKER.ideal()
    ref = (Basis.for_design(ideal, phase), design_params(ideal))
    found = 0
    for d, row in zip(designs, got):
        curve = MetricCurve(Basis.for_design(d, phase), design_params(d), "magnitude_db", reference=ref)
        table = curve(grid)
        for j in range(2):
            i = int(np.nanargmin(table[:, j]))
            if i in (0, len(grid) - 1):
                assert np.isnan(row[j])
                continue
            f = lambda u: float(curve([math.exp(u)])[0, j])  # noqa: E731
            res = minimize_scalar(f, bounds=(math.log(grid[i - 1]), math.log(grid[i + 1])),
                                  method="bounded", options={"xatol": 1e-10})
            x = math.exp(res.x)
            want = x if curve([x])[0, j] <= table[i, j] else grid[i]
            assert row[j] == want
            found += 1
    assert found >= 4
