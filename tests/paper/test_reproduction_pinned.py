"""The reproduction's outcome, pinned: which claims hold, the tolerances, and the paper's cases.

Three things a wrong paper would change and a self-consistent suite would miss:

* the outcome: per claim id, whether it holds (30 of 31; the one failure is Fig. 9's
  "power grows with N" at the knee, where N = 30 and N = 50 nearly tie);
* the tolerances that decide "holds" (a range end within 20%, a value within 5%);
* the cases of every figure, built here from the paper's own words (Section III, the
  figure captions) without :mod:`exopin.paper.figures`, and compared with what it builds.

And a deliberately altered case must make the right claims fail.
"""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest

import oracle as cf
from exopin.analysis.sweep import omega_grid
from exopin.paper import claims as claims_mod
from exopin.paper.claims import claims_table, fig10_claims
from exopin.paper.figures import FigureSpec, all_figures, fig10
from exopin.paper.study import StudyConfig, compute_figure

# -- the standard ExoRoboWalker, as docs/conventions.md states it ---------------------------------
L_THIGH = L_SHANK = 0.42           # link lengths [m] (the paper's Table I)
M_KNEE, M_ANKLE = 1.0, 1.5         # fitted to the four Fig. 10 maxima (docs/conventions.md)
N_STD = 160                        # the ExoRoboWalker's harmonic drive
JE_STD = float(cf.je_eq1(N_STD))   # eq. 1, 0.745 kg m^2

HOLDS = {
    "fig4-grows-with-N": True, "fig4-knee-more-sensitive": True, "fig4-knee-friction-brakes": True,
    "fig5-no-effect-low": True, "fig6-shank-matters-more": True, "fig6-longer-more-torque": True,
    "fig5-7-je-lowers": True, "fig6-7-longer-lowers": True, "fig7-friction-knee-only": True,
    "fig7-hip-both-lengths": True, "fig8-heavier-knee-torque": True, "fig8-heavier-knee-power": True,
    "fig8-db-positive": True, "fig8-db-no-minimum": True, "fig8-db-grows-with-mass": True,
    "fig8-db-near-resonance": True, "fig9-grows-magnitude_db": True, "fig9-grows-torque_rms": True,
    "fig9-grows-power_rms": False, "fig9-u-shape": True, "fig9-knee-valley-above": True,
    "fig10-power-range-hip": True, "fig10-power-max-hip": True, "fig10-torque-max-hip": True,
    "fig10-valley-hip": True, "fig10-power-range-knee": True, "fig10-power-max-knee": True,
    "fig10-torque-max-knee": True, "fig10-valley-knee": True, "mass-no-frequency-shift": True,
    "je-lowers-resonance": True,
}
"""Per claim id: whether it holds. Fig. 9's power claim fails at the knee (a near-tie of N = 30, 50)."""


@pytest.fixture(scope="module")
def study():
    cfg = StudyConfig()
    figures = {spec.number: compute_figure(spec, cfg) for spec in all_figures()}
    return cfg, figures, claims_table(figures, cfg)


@pytest.mark.slow
def test_each_claim_holds_as_pinned(study):
    table = study[2].set_index("id")
    assert set(table.index) == set(HOLDS), "claims were added or removed: pin them here"
    got = {i: bool(table.loc[i, "holds"]) for i in HOLDS}
    wrong = {i: got[i] for i in HOLDS if got[i] != HOLDS[i]}
    assert not wrong, f"claims whose outcome changed: {wrong}"
    assert sum(HOLDS.values()) == 30


def test_the_tolerances_are_pinned(study):
    assert claims_mod.RANGE_TOLERANCE == 0.2
    assert claims_mod.VALUE_TOLERANCE == 0.05
    table = study[2].set_index("id")
    ranged = ("fig8-heavier-knee-torque", "fig10-power-range-hip", "fig10-power-range-knee")
    valued = ("fig10-power-max-hip", "fig10-power-max-knee", "fig10-torque-max-hip", "fig10-torque-max-knee")
    for i in ranged:
        assert table.loc[i, "tolerance"] == "each end within 20% of the paper's", i
    for i in valued:
        assert table.loc[i, "tolerance"] == "within 5% of the paper's", i
    assert table["tolerance"].astype(str).str.len().gt(0).all()
    # the margin says how far inside (>= 0) or outside (< 0) the tolerance a claim is
    np.testing.assert_array_equal(table["holds"].astype(bool), table["margin"].astype(float) >= 0)


def test_fitted_claims_are_the_four_fig10_maxima(study):
    table = study[2]
    fitted = set(table.loc[table["fitted"].astype(bool), "id"])
    assert fitted == {"fig10-power-max-hip", "fig10-power-max-knee",
                      "fig10-torque-max-hip", "fig10-torque-max-knee"}


# -- the paper's cases, from its text ---------------------------------------------------------------

def case(l1=L_THIGH, l2=L_SHANK, m1=M_KNEE, m2=M_ANKLE, n=N_STD, je=None, friction=True):
    """A case as the paper describes it: lengths, masses, ratio, Je (None: eq. 1 at n) and friction."""
    je = float(cf.je_eq1(n)) if je is None else je
    return {"l1": l1, "l2": l2, "m1": m1, "m2": m2, "n": n, "je": (je, je),
            "tau_c": (float(cf.tau_c_eq2(n)),) * 2 if friction else (0.0, 0.0),
            "b": (float(cf.b_eq2(n)),) * 2 if friction else (0.0, 0.0)}


def paper_cases() -> dict[int, list[dict]]:
    """Figs. 4-6 and 8-10 from Section III's text."""
    return {
        # Fig. 4: "N = 30 to N = 160, Je1 = Je2 = 0, m1 = m_Knee, m2 = m_Ankle, l1 = l_Thigh, l2 = l_Shank"
        4: [case(n=n, je=0.0) for n in (30, 50, 80, 100, 130, 160)],
        # Fig. 5: "tau_f = 0 ... Je1 = Je_Hip (red), half (blue), double (yellow)"
        5: [case(je=JE_STD * k, friction=False) for k in (0.5, 1.0, 2.0)],
        # Fig. 6: "tau_f = 0, Je1 = Je2 = 0": l1 x1/2, x2; l2 x1/2, x2; both x1/2, x2
        6: [case(l1=L_THIGH * a, l2=L_SHANK * b, je=0.0, friction=False)
            for a, b in ((0.5, 1), (2, 1), (1, 0.5), (1, 2), (0.5, 0.5), (2, 2))],
        # Fig. 8: "N = 160 and Je = Je_joint ... m/2 (blue), m (red), 2m (yellow)"
        8: [case(m1=M_KNEE * k, m2=M_ANKLE * k) for k in (0.5, 1.0, 2.0)],
        # Fig. 9: "standard mass and lengths, N ranges from 30 to 160" (Je and friction follow N)
        9: [case(n=n) for n in (30, 50, 80, 100, 160)],
        # Fig. 10: "(m/2, Je_Hip/2, N = 200)", "standard mass and apparent inertia, N = 100",
        #          "(2m, 2Je, N = 50)"; friction follows each N
        10: [case(m1=M_KNEE / 2, m2=M_ANKLE / 2, n=200, je=JE_STD / 2),
             case(n=100, je=JE_STD),
             case(m1=2 * M_KNEE, m2=2 * M_ANKLE, n=50, je=2 * JE_STD)],
    }


def built(design) -> dict:
    p = __import__("conftest").leg_params(design)  # inputs read, Je/tau_c/b computed from eqs. 1-2
    return {"l1": p.l1, "l2": p.l2, "m1": p.m1, "m2": p.m2, "n": design.hip.ratio,
            "je": (p.je1, p.je2), "tau_c": (p.tc1, p.tc2), "b": (p.b1, p.b2)}


def same(a: dict, b: dict) -> bool:
    return all(np.allclose(np.atleast_1d(a[k]), np.atleast_1d(b[k]), rtol=1e-12, atol=1e-15) for k in a)


@pytest.mark.parametrize("number", [4, 5, 6, 8, 9, 10])
def test_figures_build_the_papers_cases(number):
    spec = next(s for s in all_figures() if s.number == number)
    want = paper_cases()[number]
    got = [built(c.design) for c in spec.cases]
    assert len(got) == len(want)
    for i, (g, w) in enumerate(zip(got, want)):
        assert same(g, w), f"Fig. {number}, case {i} ({spec.cases[i].label}): built {g}, the paper says {w}"
        assert spec.cases[i].design.knee.ratio == w["n"]


def test_fig7_varies_one_quantity_at_a_time():
    spec = next(s for s in all_figures() if s.number == 7)
    r = np.asarray(spec.factors)
    assert r.min() == pytest.approx(0.3) and r.max() == pytest.approx(2.0)  # N = 100R spans 30...200
    for key, designs in spec.variants.items():
        for f, d in zip(r, designs):
            g = built(d)
            if key == "Je":
                w = case(je=JE_STD * f, friction=False)
            elif key == "N = 100R":
                w = case(n=100 * f, je=0.0)
            else:
                a = f if "Thigh" in key else 1.0
                b = f if "Shank" in key else 1.0
                w = case(l1=L_THIGH * a, l2=L_SHANK * b, je=0.0, friction=False)
            g["n"] = w["n"] = 0  # the ratio matters only through Je and friction here
            assert same(g, w), f"Fig. 7 {key} at R = {f}"


def test_a_wrong_spec_is_caught_by_the_case_check():
    """Fig. 10's heavy case with Je instead of 2 Je (a realistic slip) differs from the paper's words."""
    spec = fig10()
    heavy = spec.cases[2].design
    wrong = heavy.scaled(inertia=0.5)
    assert not same(built(wrong), paper_cases()[10][2])


# -- an altered design makes the right claims fail -----------------------------------------------

@pytest.fixture(scope="module")
def cfg_quick():
    return StudyConfig(omegas=omega_grid(0.1, 10.0, 120))


def test_heavy_case_with_single_je_breaks_fig10_claims(cfg_quick):
    spec = fig10()
    cases = list(spec.cases)
    cases[2] = dataclasses.replace(cases[2], design=cases[2].design.scaled(inertia=0.5))
    altered = dataclasses.replace(spec, cases=tuple(cases))
    good = {c.id: c.holds for c in fig10_claims(compute_figure(spec, cfg_quick), cfg_quick)}
    bad = {c.id: c.holds for c in fig10_claims(compute_figure(altered, cfg_quick), cfg_quick)}
    assert all(good[i] for i in ("fig10-power-max-knee", "fig10-torque-max-knee", "fig10-power-max-hip"))
    broken = {i for i in bad if good[i] and not bad[i]}
    assert {"fig10-power-max-knee", "fig10-power-max-hip"} <= broken, broken


def _altered(number, change):
    spec = next(s for s in all_figures() if s.number == number)
    return spec, dataclasses.replace(spec, cases=tuple(
        dataclasses.replace(c, design=change(i, c.design)) for i, c in enumerate(spec.cases)))


ALTERATIONS = {
    # a trend claim: the ratios in reverse order under the same labels
    "fig9 reversed": (9, lambda i, d: d.with_ratio((160, 100, 80, 50, 30)[i]),
                      {"fig9-grows-magnitude_db", "fig9-grows-torque_rms"}),
    # a range claim: the masses in reverse order under the same labels
    "fig8 masses reversed": (8, lambda i, d: d.scaled(mass=(2.0, 1.0, 0.5)[i]),
                            {"fig8-heavier-knee-torque", "fig8-heavier-knee-power"}),
    # a shape claim: friction switched off in Fig. 4
    "fig4 no friction": (4, lambda i, d: d.without_friction(), {"fig4-grows-with-N"}),
}


@pytest.mark.parametrize("name", sorted(ALTERATIONS))
def test_an_altered_figure_breaks_its_claims(name, cfg_quick):
    number, change, must_fail = ALTERATIONS[name]
    spec, altered = _altered(number, change)
    check = claims_mod.CHECKS[number]
    good = {c.id: c.holds for c in check(compute_figure(spec, cfg_quick), cfg_quick)}
    bad = {c.id: c.holds for c in check(compute_figure(altered, cfg_quick), cfg_quick)}
    assert all(good[i] for i in must_fail)
    assert not any(bad[i] for i in must_fail), {i: bad[i] for i in must_fail}


@pytest.mark.parametrize("kind", ["range", "value"])
def test_tolerance_rules_fail_outside(kind):
    """The range rule: each end within 20%; the value rule: within 5% (both must be able to fail)."""
    if kind == "range":
        want = (0.5, 9.0)
        assert claims_mod._range_ok((0.55, 8.0), want)
        assert not claims_mod._range_ok((0.5, 6.0), want)
        assert not claims_mod._range_ok((0.65, 9.0), want)
        assert not claims_mod._range_ok(None, want)
    else:
        tol = claims_mod.VALUE_TOLERANCE
        assert abs(41.1 - 41.6) <= tol * 41.6
        assert not abs(43.9 - 41.6) <= tol * 41.6
