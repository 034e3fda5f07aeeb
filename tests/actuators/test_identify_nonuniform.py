"""identify's derivatives on jittered (non-uniform) timestamps, against analytic derivatives.

The docs promise that logs need not be evenly sampled. The three-point rule on steps
h0 (before) and h1 (after) a sample has the leading error terms (Taylor expansion)

    qd:  -h0 h1 / 6 * q'''           (second order)
    qdd:  (h1 - h0) / 3 * q''' + (h0^2 - h0 h1 + h1^2) / 12 * q''''   (first order when h0 != h1)

so on q = A sin(w t + p) the error at each sample is bounded by those terms with
|q'''| <= A w^3 and |q''''| <= A w^4; a rule with h0 and h1 swapped misses the bound
by far (its leading qdd error is of order (h1 - h0) q'' / h).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from exopin.actuators.identify import differentiate, read_log


def _jittered(rng, n=4000, dt=1e-3, jitter=0.3):
    steps = dt * (1.0 + rng.uniform(-jitter, jitter, n - 1))
    return np.concatenate([[0.0], np.cumsum(steps)])


def _motion(t):
    a = np.array([0.35, 0.57])
    w = np.array([4.0, 6.5])
    p = np.array([0.3, -1.1])
    arg = w * t[:, None] + p
    return a, w, a * np.sin(arg), a * w * np.cos(arg), -a * w**2 * np.sin(arg)


def test_central_rule_meets_its_taylor_bound_on_jittered_steps(rng):
    t = _jittered(rng)
    a, w, q, qd_true, qdd_true = _motion(t)
    qd, qdd, valid = differentiate(t, q, np.zeros(len(t), int), "central")
    h0 = np.diff(t)[:-1][:, None]
    h1 = np.diff(t)[1:][:, None]
    bound_qd = h0 * h1 / 6 * a * w**3 * 1.01 + 1e-12
    bound_qdd = (np.abs(h1 - h0) / 3 * a * w**3 + (h0**2 - h0 * h1 + h1**2) / 12 * a * w**4) * 1.01 + 1e-9
    inner = slice(1, -1)
    assert valid[inner].all() and not valid[0] and not valid[-1]
    err_qd = np.abs(qd[inner] - qd_true[inner])
    err_qdd = np.abs(qdd[inner] - qdd_true[inner])
    assert np.all(err_qd <= bound_qd)
    assert np.all(err_qdd <= bound_qdd)
    # the jitter matters: the first-order term dominates, the errors are not those of even steps
    assert np.max(err_qdd) > 10 * np.max((h0**2 + h1**2) / 12 * a * w**4)


def test_central_rule_converges_on_jittered_steps(rng):
    """Halving every step (same relative jitter) halves the qdd error (first order) at least."""
    errs = []
    for dt in (2e-3, 1e-3, 5e-4):
        t = _jittered(np.random.default_rng(7), n=int(4.0 / dt), dt=dt)
        _, _, q, _, qdd_true = _motion(t)
        _, qdd, valid = differentiate(t, q, np.zeros(len(t), int), "central")
        errs.append(np.sqrt(np.mean((qdd[valid] - qdd_true[valid]) ** 2)))
    assert errs[1] < 0.6 * errs[0] and errs[2] < 0.6 * errs[1]


def test_read_log_uses_the_jittered_times(rng, tmp_path):
    """A log read from CSV with jittered timestamps gives the analytic derivatives (same bound)."""
    t = _jittered(rng, n=3000)
    a, w, q, qd_true, qdd_true = _motion(t)
    df = pd.DataFrame({"t": t, "q_hip": q[:, 0], "q_knee": q[:, 1], "tau_hip": 0.0 * t, "tau_knee": 0.0 * t})
    path = tmp_path / "log.csv"
    df.to_csv(path, index=False)
    log = read_log(path)
    qd = np.asarray(log.qd)
    qdd = np.asarray(log.qdd)
    ok = np.asarray(log.use)
    h = np.diff(t)
    hmax = float(h.max())
    assert np.max(np.abs(qd[ok] - qd_true[ok])) <= hmax**2 / 6 * np.max(a * w**3) * 1.01
    assert np.max(np.abs(qdd[ok] - qdd_true[ok])) <= (0.6 * hmax / 3 * np.max(a * w**3)
                                                     + hmax**2 / 4 * np.max(a * w**4)) * 1.01


@pytest.mark.parametrize("rule", ["central", "spline"])
@pytest.mark.slow
def test_both_rules_accept_uneven_logs(rule, rng):
    t = _jittered(rng, n=1500, dt=2e-3)
    _, _, q, qd_true, _ = _motion(t)
    qd, _, valid = differentiate(t, q, np.zeros(len(t), int), rule)
    assert np.max(np.abs(qd[valid] - qd_true[valid])) < 1e-2 * np.max(np.abs(qd_true))
