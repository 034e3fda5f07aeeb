"""The shipped Schwartz 2008 data: loading, speeds, events, signs, Hof scaling."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from exopin.exceptions import GaitError
from exopin.gait import (JOINTS, SPEEDS, gait_events, gait_speeds, hof_stride_period, leg_length, normative_gait,
                         normative_trajectory, stride_period)
from exopin.gait.normative import data_dir


def test_data_ship_with_the_package_and_its_licence():
    d = data_dir()
    for f in ("angles.csv", "moments.csv", "powers.csv", "events.csv", "parameters.csv", "grf.csv", "README.md"):
        assert (d / f).is_file(), f
    text = (d / "README.md").read_text()
    assert "doi:10.1016/j.jbiomech.2008.03.015" in text and "CC-BY-SA" in text


def test_speeds_and_curves():
    assert gait_speeds() == SPEEDS == ("very_slow", "slow", "free", "fast", "very_fast")
    for s in SPEEDS:
        g = normative_gait(s)
        assert np.allclose(g.cycle, np.linspace(0, 1, 51))
        for j in JOINTS:
            for table in (g.angles, g.moments, g.powers):
                c = table[j]
                assert c.mean.shape == c.sd.shape == (51,)
                assert np.all(np.isfinite(c.mean)) and np.all(c.sd >= 0)
        assert 0.5 < g.foot_off < 0.7


def test_curves_are_the_files_numbers():
    raw = pd.read_csv(data_dir() / "angles.csv")
    d = raw[(raw.quantity == "Knee Flex/Extension") & (raw.speed == "fast")]
    assert np.array_equal(normative_gait("fast").angles["knee"].mean, d["mean"].to_numpy())


def test_faster_is_shorter_stance_and_higher_cadence():
    gs = [normative_gait(s) for s in SPEEDS]
    assert all(a.cadence_hat < b.cadence_hat for a, b in zip(gs, gs[1:]))
    assert all(a.speed_hat < b.speed_hat for a, b in zip(gs, gs[1:]))
    assert all(a.foot_off >= b.foot_off for a, b in zip(gs, gs[1:]))
    # v_hat = s_hat * c_hat (Hof), to the table's rounding
    for g in gs:
        assert g.speed_hat == pytest.approx(g.step_hat * g.cadence_hat, rel=0.03)


def test_events():
    ev = gait_events("free")
    assert ev["foot_off"] == 0.59 and ev["opposite_foot_contact"] == 0.5
    with pytest.raises(GaitError, match="speed"):
        gait_events("jog")


def test_unknown_speed_class_one_line():
    with pytest.raises(GaitError) as e:
        normative_gait("run")
    assert "very_slow" in str(e.value) and "\n" not in str(e.value)


@pytest.mark.parametrize("joint", JOINTS)
def test_moment_sign_from_the_powers(joint):
    """exopin's torque is -M of the data: then P = tau * qdot has the data's power sign (each joint).

    qdot is the finite-difference rate of the data's own angle per cycle (any positive stride period
    keeps the sign), checked where the power is large.
    """
    g = normative_gait("free")
    q = np.radians(g.angles[joint].mean)
    dq = np.gradient(q, g.cycle)
    tau = g.moments[joint].mean  # already -M
    p = g.powers[joint].mean
    big = np.abs(p) > 0.3 * np.max(np.abs(p))
    agree = np.sign(tau[big] * dq[big]) == np.sign(p[big])
    assert agree.mean() > 0.9
    # and the implied stride period, P = tau dq/dcycle / T, is a child's (0.7 ... 1.4 s)
    T = np.sum(tau[big] * dq[big] * p[big]) / np.sum(p[big] ** 2)
    assert 0.6 < T < 1.5


def test_moment_signs_match_the_readme_peaks():
    g = normative_gait("free")
    assert -g.moments["hip"].mean[1] == pytest.approx(0.73, abs=0.01)  # 2%: hip extensor moment
    assert -g.moments["knee"].mean[6] == pytest.approx(0.37, abs=0.01)  # 12%: knee extensor
    assert -g.moments["ankle"].mean[24] == pytest.approx(1.23, abs=0.01)  # 48%: plantarflexor
    assert g.powers["ankle"].mean[27] == pytest.approx(2.80, abs=0.01)


def test_knee_moment_is_the_sagittal_block():
    """moments.csv has two 'Knee Ext/Flexion' blocks; the first is sagittal (its stance peak is the table's
    'Max Knee Ext Mom (stance)'), the second is frontal (the table's 'Max Knee Valg Mom')."""
    raw = pd.read_csv(data_dir() / "parameters.csv")
    m = pd.read_csv(data_dir() / "moments.csv")
    for s in SPEEDS:
        ext = raw[(raw.parameter.str.startswith("Max Knee Ext Mom")) & (raw.speed == s)]["mean"].iloc[0]
        blocks = m[(m.quantity == "Knee Ext/Flexion") & (m.speed == s)]["mean"].to_numpy()
        assert blocks.size == 102
        loaded = -normative_gait(s).moments["knee"].mean
        assert np.array_equal(loaded, blocks[:51])
        assert abs(np.max(-loaded[:30]) - ext) < abs(np.max(blocks[51:81]) - ext)


def test_hof_scaling():
    for ell in (0.45, 0.6095, 0.9):
        for c in (0.337, 0.5648, 0.7575):
            assert hof_stride_period(ell, c) == pytest.approx(2.0 * math.sqrt(ell / 9.81) / c, rel=1e-15)
    # the README's example: l = 0.60 m at free speed: 0.876 s, 7.17 rad/s
    T = hof_stride_period(0.60, 0.5648)
    assert T == pytest.approx(0.876, abs=5e-4) and 2 * math.pi / T == pytest.approx(7.17, abs=5e-3)
    tr = normative_trajectory("free", stature=1.15)
    assert tr.period.period == pytest.approx(2.0 * math.sqrt(0.530 * 1.15 / 9.81) / normative_gait("free").cadence_hat)
    assert tr.period.source == "hof"


def test_leg_length():
    assert leg_length(1.15) == pytest.approx(0.530 * 1.15)
    assert leg_length(1.15, thigh=0.3, shank=0.28) == pytest.approx(0.3 + 0.28 + 0.039 * 1.15)
    assert leg_length(thigh=0.3, shank=0.28, ankle_height=0.05) == pytest.approx(0.63)
    with pytest.raises(GaitError, match="stature"):
        leg_length()


def test_stride_period_choices():
    assert stride_period(stride_time=0.9).period == 0.9
    assert stride_period(cadence=150).period == pytest.approx(0.8)
    with pytest.raises(GaitError, match="stride"):
        stride_period()
    with pytest.raises(GaitError, match="either"):
        stride_period(stride_time=1, cadence=100)
    with pytest.raises(GaitError, match="stride_time"):
        stride_period(stride_time=-1)


def test_speed_in_metres_per_second_interpolates_between_classes():
    ell = 0.6
    gf, gx = normative_gait("free"), normative_gait("fast")
    v = 0.5 * (gf.speed_hat + gx.speed_hat) * math.sqrt(9.81 * ell)
    g = normative_gait(v, leg_length=ell)
    assert g.classes == (("free", pytest.approx(0.5)), ("fast", pytest.approx(0.5)))
    assert np.allclose(g.angles["knee"].mean, 0.5 * (gf.angles["knee"].mean + gx.angles["knee"].mean))
    assert g.cadence_hat == pytest.approx(0.5 * (gf.cadence_hat + gx.cadence_hat))
    # exactly at a class mean: that class
    g2 = normative_gait(gf.speed_hat * math.sqrt(9.81 * ell), leg_length=ell)
    assert np.allclose(g2.angles["hip"].mean, gf.angles["hip"].mean)
    with pytest.raises(GaitError, match="within the data's classes"):
        normative_gait(3.0, leg_length=ell)
    with pytest.raises(GaitError, match="leg"):
        normative_gait(1.0)


def test_hip_to_vertical_is_hip_minus_tilt():
    g = normative_gait("free")
    v = g.angle("hip", "vertical").mean
    assert np.allclose(v, g.angles["hip"].mean - g.angles["pelvic_tilt"].mean)
    assert 8 < np.mean(g.angles["pelvic_tilt"].mean) < 16
    with pytest.raises(GaitError, match="hip_reference"):
        g.angle("hip", "room")
