"""Gait trajectories: the Fourier fit of the 51 samples, periodicity, derivatives."""

from __future__ import annotations

import math

import numpy as np
import pytest

from exopin.dynamics.trajectory import HarmonicTrajectory
from exopin.exceptions import GaitError
from exopin.gait import SPEEDS, derivative_peaks, fit_fourier, normative_gait, normative_trajectory

TOL_RMS_DEG = 0.5


@pytest.mark.parametrize("speed", SPEEDS)
@pytest.mark.parametrize("hip_reference", ["pelvis", "vertical"])
def test_fit_reproduces_the_mean_curves(speed, hip_reference):
    tr = normative_trajectory(speed, stature=1.15, hip_reference=hip_reference)
    g = normative_gait(speed)
    for i, j in enumerate(tr.joints):
        data = g.angle(j, hip_reference).mean
        fit = tr.angles_deg(g.cycle)[:, i]
        rms = math.sqrt(np.mean((fit - data) ** 2))
        assert rms < TOL_RMS_DEG, (speed, j, rms)
        assert rms == pytest.approx(tr.residual_rms_deg()[j], rel=1e-9)
        # the trajectory's own samples (radians, phase form) are the same curve
        s = tr.phase_samples(50)
        assert np.allclose(np.degrees(s.q[:, i]), data[:-1], atol=5 * TOL_RMS_DEG)


def test_more_harmonics_fit_closer():
    r = [normative_trajectory("free", stature=1.2, harmonics=h).residual_rms_deg()["ankle"] for h in (2, 4, 8, 16)]
    assert all(a > b for a, b in zip(r, r[1:]))


def test_periodic_to_machine_precision():
    tr = normative_trajectory("fast", stature=1.3)
    for f in tr.fits:
        for x in (0.0, 0.137, 0.5):
            assert f(np.array([x + 1.0]))[0] == pytest.approx(f(np.array([x]))[0], abs=1e-12)
    # the phase form: one more sample after a full stride equals the first, q and derivatives
    h = tr.harmonic
    for jm in h.joints:
        q0, d0, dd0 = jm.evaluate(np.array([0.0]))
        q1, d1, dd1 = jm.evaluate(np.array([2 * math.pi]))
        assert abs(q1 - q0)[0] < 1e-13 and abs(d1 - d0)[0] < 1e-12 and abs(dd1 - dd0)[0] < 1e-10


def test_derivatives_equal_finite_differences_of_the_fit():
    tr = normative_trajectory("free", stature=1.15)
    T = tr.period.period
    n = 400
    s = tr.sample(n=n)
    assert s.omega == pytest.approx(2 * math.pi / T)
    assert s.t[-1] == pytest.approx(T * (n - 1) / n)
    h = 1e-5  # s
    def q_at(t):
        return np.radians(tr.angles_deg(np.asarray(t) / T))
    qd_fd = (q_at(s.t + h) - q_at(s.t - h)) / (2 * h)
    qdd_fd = (q_at(s.t + h) - 2 * q_at(s.t) + q_at(s.t - h)) / h**2
    assert np.allclose(s.q, q_at(s.t), atol=1e-12)
    assert np.max(np.abs(s.qd - qd_fd)) < 1e-6 * np.max(np.abs(s.qd))
    assert np.max(np.abs(s.qdd - qdd_fd)) < 1e-3 * np.max(np.abs(s.qdd))


def test_it_is_a_harmonic_trajectory():
    tr = normative_trajectory("slow", stature=1.0, joints=("hip", "knee"))
    assert isinstance(tr.harmonic, HarmonicTrajectory) and tr.nv == 2
    a = tr.sample(n=64)
    b = tr.harmonic.sample(tr.omega, 64)
    assert np.array_equal(a.q, b.q) and np.array_equal(a.qdd, b.qdd)


def test_fourier_recovers_a_known_series_exactly():
    x = np.linspace(0, 1, 51)
    y = 3 + 20 * np.sin(2 * math.pi * x + math.pi) + 5 * np.cos(6 * math.pi * x)
    f = fit_fourier(x, y, 4)
    assert f.rms_deg < 1e-12
    m = f.motion
    assert m.offset_deg == pytest.approx(3)
    assert m.harmonics[0][0] == pytest.approx(20) and m.harmonics[2][0] == pytest.approx(5)


def test_derivative_rule_on_the_peaks():
    tr = normative_trajectory("free", stature=1.15)
    rows = derivative_peaks(tr, 64)
    for r in rows:
        # backward differences flatten the acceleration peaks at a coarse grid, and converge with n
        assert r["qdd_peak_backward"] < r["qdd_peak_analytic"]
    fine = derivative_peaks(tr, 4096)
    for r in fine:
        assert r["qd_peak_backward"] == pytest.approx(r["qd_peak_analytic"], rel=1e-2)


def test_bad_options():
    with pytest.raises(GaitError, match="harmonics"):
        normative_trajectory("free", stature=1.15, harmonics=30)
    with pytest.raises(GaitError, match="harmonics"):
        normative_trajectory("free", stature=1.15, harmonics=0)
    with pytest.raises(GaitError, match="joints"):
        normative_trajectory("free", stature=1.15, joints=("knee",))
    with pytest.raises(GaitError, match="stature"):
        normative_trajectory("free")
