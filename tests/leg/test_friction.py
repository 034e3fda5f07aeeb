"""exopin.leg.friction: eq. 2 and its validity domain."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import oracle as cf
from exopin.leg.design import Actuator
from exopin.exceptions import ExopinWarning, FrictionError
from exopin.leg.friction import CSD20, PAPER_RATIO_RANGE, FrictionLaw, coulomb, friction_torque, viscous


@pytest.mark.parametrize("n", cf.PAPER_RATIOS)
def test_eq2_at_the_papers_ratios(n, no_warnings):
    """tau_c(N) = 2.67 + 0.0167 N and b(N) = 0.0003 N^2 - 0.0064 N - 0.0079 at N = 30 ... 200."""
    assert coulomb(n) == pytest.approx(float(cf.tau_c_eq2(n)), rel=1e-14)
    assert viscous(n) == pytest.approx(float(cf.b_eq2(n)), rel=1e-13)
    a = Actuator(ratio=n)
    assert a.coulomb == pytest.approx(float(cf.tau_c_eq2(n)), rel=1e-14)
    assert a.viscous == pytest.approx(float(cf.b_eq2(n)), rel=1e-13)
    assert a.viscous > 0


def test_eq2_at_random_ratios(rng):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ExopinWarning)
        for n in rng.uniform(22.6, 5000, 200):
            assert CSD20.coulomb(n) == pytest.approx(float(cf.tau_c_eq2(n)), rel=1e-13)
            assert CSD20.viscous(n) == pytest.approx(float(cf.b_eq2(n)), rel=1e-12)
            assert viscous(float(n)) > 0


def test_paper_range():
    assert PAPER_RATIO_RANGE == (30.0, 200.0)


def test_min_ratio_is_root_of_b():
    assert CSD20.min_ratio == pytest.approx(cf.b_root(), rel=1e-12)
    assert abs(CSD20.viscous(CSD20.min_ratio)) < 1e-15


@pytest.mark.parametrize("bad", [22.5, 22.0, 5.0, 0.0, -1.0, math.nan, math.inf, -math.inf])
def test_check_ratio_refuses(bad):
    with pytest.raises(FrictionError, match="ratio"):
        CSD20.check_ratio(bad)
    with pytest.raises(FrictionError):
        coulomb(bad)
    with pytest.raises(FrictionError):
        viscous(bad)


def test_check_ratio_message_names_param():
    with pytest.raises(FrictionError, match=r"^knee_ratio: .*22\.50"):
        CSD20.check_ratio(20.0, param="knee_ratio")


@pytest.mark.parametrize("n", [23.0, 29.0, 201.0, 1000.0])
def test_warning_outside_30_200(n):
    with pytest.warns(ExopinWarning, match="outside 30...200"):
        assert CSD20.check_ratio(n) == n


@pytest.mark.parametrize("n", [30.0, 30.5, 100.0, 199.9, 200.0])
def test_no_warning_inside(n, no_warnings):
    assert CSD20.check_ratio(n) == n


def test_friction_torque_is_eq13(rng):
    v = rng.uniform(-10, 10, (64, 2))
    v[::7] = 0.0
    tc = rng.uniform(0, 6, 2)
    b = rng.uniform(0, 9, 2)
    leg = cf.Leg(1, 1, 1, 1, tc1=tc[0], tc2=tc[1], b1=b[0], b2=b[1])
    np.testing.assert_allclose(friction_torque(v, tc, b), cf.F_eq13(leg, v), rtol=1e-15, atol=0)


def test_sgn_zero_is_zero():
    """docs/conventions.md: sgn(0) = 0, so a joint at rest has no Coulomb torque."""
    assert float(friction_torque(0.0, 5.0, 2.0)) == 0.0
    assert float(friction_torque(-0.0, 5.0, 2.0)) == 0.0
    assert float(friction_torque(1e-300, 5.0, 0.0)) == 5.0
    assert float(friction_torque(-1e-300, 5.0, 0.0)) == -5.0


def test_friction_is_dissipative(rng):
    """tau_f * qd >= 0 whenever tau_c, b >= 0 (friction only takes energy out)."""
    v = rng.uniform(-10, 10, 1000)
    assert np.all(friction_torque(v, 3.0, 2.0) * v >= 0)


def test_custom_law_min_ratio():
    linear = FrictionLaw(c0=1.0, c1=0.0, b2=0.0, b1=0.01, b0=-0.5, name="linear")
    assert linear.min_ratio == pytest.approx(50.0)
    with pytest.raises(FrictionError):
        linear.check_ratio(50.0)
    always = FrictionLaw(c0=1.0, c1=0.0, b2=0.0, b1=0.0, b0=0.1, name="constant")
    assert always.min_ratio == 0.0
    no_root = FrictionLaw(b2=1.0, b1=0.0, b0=1.0)
    assert no_root.min_ratio == 0.0


def test_custom_law_flows_into_actuator(no_warnings):
    law = FrictionLaw(c0=1.0, c1=0.01, b2=0.0, b1=0.02, b0=0.0, name="mine")
    a = Actuator(ratio=100, law=law)
    assert a.coulomb == pytest.approx(2.0) and a.viscous == pytest.approx(2.0)
