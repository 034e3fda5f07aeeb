"""The claims of the paper's Section III, each checked against the computed curves.

Every row of :func:`claims_table` is computed by code from the
:class:`~exopin.paper.study.FigureData` of the figures: the paper's words
(``paper_value``, quoted verbatim from its text, :data:`PAPER_QUOTES`), our
value, the tolerance that decides ``holds``, the ``margin`` (how far inside,
> 0, or outside, < 0, the tolerance the result lies, in ``margin_unit``), and
whether the claim still holds when the unknown knee mass takes any value of
:data:`KNEE_MASS_RANGE` (``holds_for_mass_range``). The four Fig. 10 maxima were
used to fit the two masses of the standard design (docs/conventions.md); the
table marks them ``fitted``, the others are the real test of the reproduction.
"""

from __future__ import annotations

import math

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from exopin.leg.design import LegDesign
from exopin.analysis.metrics import natural_frequencies
from exopin.dynamics import kinematic_model
from exopin.paper.study import FigureData, StudyConfig

RANGE_TOLERANCE = 0.2
"""A frequency range holds if each end is within 20% of the paper's."""
VALUE_TOLERANCE = 0.05
"""A number holds if within 5% of the paper's."""


KNEE_MASS_RANGE = (0.6, 0.8, 1.0, 1.2, 1.4, 1.6)
"""m_knee values [kg] the fit of Fig. 10 cannot tell apart (m_ankle is pinned, m_knee only loosely)."""

RANGE_RULE = "each end within 20% of the paper's"
VALUE_RULE = "within 5% of the paper's"

PAPER_QUOTES: dict[str, tuple[str, str]] = {
    "fig4-grows-with-N": ("Sec. III-A, Fig. 4", "The magnitude torque is greater as N increases"),
    "fig4-knee-more-sensitive": ("Sec. III-A, Fig. 4", "so that the magnitude torques of the knee joint are "
                                 "greater than the hip ones"),
    "fig4-knee-friction-brakes": ("Sec. III-A, Fig. 7", "for high frequencies ($\\omega > 6$ rad/s), the increased "
                                  "joint friction helps to brake"),
    "fig5-no-effect-low": ("Sec. III-A, Fig. 5", "No significant variation in the magnitude torques is observed "
                           "when the oscillation frequency is below 0.6 rad/s"),
    "fig6-shank-matters-more": ("Sec. III-A, Fig. 6", "changing the length of the shank plays a more important "
                                "role on the hip and knee torques than varying the thigh length"),
    "fig6-longer-more-torque": ("Sec. III-A, Fig. 6", "As expected, increased links length requires greater "
                                "torque on the joints"),
    "fig5-7-je-lowers": ("Sec. III-A, Fig. 5", "the natural oscillation frequency of the system decreases as "
                         "the joint apparent inertia increases"),
    "fig6-7-longer-lowers": ("Sec. III-A, Fig. 7", "Introducing joint inertia or increasing the links length "
                             "reduces the system’s resonant frequency, thereby determining a minimum magnitude "
                             "torque in a frequency below $\\hat{\\omega}_n$"),
    "fig7-friction-knee-only": ("Sec. III-A, Fig. 7", "The friction effect (shown as $N = 100R$) produces a "
                                "minimum magnitude torque just on the knee joint"),
    "fig7-hip-both-lengths": ("Sec. IV, Fig. 7", "varies more with the associated variation of l_{Thigh} and "
                              "l_{Shank} (green squares) than with ... changes of l_{Shank} (black stars), "
                              "l_{Thigh} (magenta x-marks) or actuator's inertia (blue circles)"),
    "fig8-heavier-knee-torque": ("Sec. III-B, Fig. 8", "for $\\omega = 4$ to 8 rad/s on the knee joint, a greater "
                                 "actuator's mass required less torque than the lighter one"),
    "fig8-heavier-knee-power": ("Sec. III-B, Fig. 8", "The same effect is observed on the joint mechanical power"),
    "fig8-db-positive": ("Sec. III-B, Fig. 8", "The magnitude torque is greater than zero for all frequency "
                         "ranges tested"),
    "fig8-db-no-minimum": ("Sec. III-B, Fig. 8", "No minimum magnitude torque is observed due to the high "
                           "friction of the actuator"),
    "fig8-db-grows-with-mass": ("Sec. III-B, Fig. 8", "Increased actuator's mass results in greater magnitude "
                                "torque, as expected"),
    "fig8-db-near-resonance": ("Sec. III-B, Fig. 8", "no significant difference is observed for the magnitude "
                               "torque for $\\omega \\sim \\hat{\\omega}_n$"),
    "fig9-grows-magnitude_db": ("Sec. III-B, Fig. 9", "by increasing N , the magnitude torque, torque, and "
                                "mechanical power increase accordingly"),
    "fig9-u-shape": ("Sec. III-B, Fig. 9", "produces an U-shaped torque and mechanical power curves for "
                     "$N = 30, 50$ and 80 ... For greater N , the friction effect is higher, and the U-shape "
                     "is not noticeable"),
    "fig9-knee-valley-above": ("Sec. III-B, Fig. 9", "the frequency of the torque valley on the knee joint is "
                               "greater than $\\hat{\\omega}_{2n}$"),
    "fig10-power-range-hip": ("Sec. III-B, Fig. 10", "the mechanical power (Fig. 10 (e) and (f)) to move the "
                              "joints is lower for an exoskeleton with bigger actuators and low reduction ratio "
                              "than for one with lightweight actuators and higher reduction ratio (0.7 to 6 "
                              "rad/s ... for the hip joint"),
    "fig10-power-range-knee": ("Sec. III-B, Fig. 10", "for the hip joint and 0.5 to 9 rad/s for the knee joint"),
    "fig10-power-max-hip": ("Sec. III-B, Fig. 10", "The difference in mechanical power can reach 9.5 W for the "
                            "hip joint"),
    "fig10-power-max-knee": ("Sec. III-B, Fig. 10", "The difference in mechanical power can reach 9.5 W for the "
                             "hip joint and 41.6 W for the knee joint"),
    "fig10-torque-max-hip": ("Sec. III-B, Fig. 10", "it can be lower than the reduced mass actuator by 6.9 N m "
                             "(hip)"),
    "fig10-torque-max-knee": ("Sec. III-B, Fig. 10", "it can be lower than the reduced mass actuator by 6.9 N m "
                              "(hip) and 11.6 N m (knee)"),
    "fig10-valley-hip": ("Sec. III-B, Fig. 10", "The increased mass actuator presents a valley of minimum torque "
                         "near the resonant frequency (Fig. 10 (c) and (d))"),
    "mass-no-frequency-shift": ("Sec. III-A", "no variation on the natural oscillation frequency is observed"),
    "je-lowers-resonance": ("Sec. III-B, Fig. 9", "The resonant frequencies of the joints of the exoskeleton's "
                            "model are lower than the ones of the ideal double-pendulum ($\\hat{\\omega}_{1n}$) "
                            "due to the increased actuator's apparent inertia"),
}
"""Claim id -> (where, the paper's words verbatim; ``...`` joins two passages of one sentence)."""
PAPER_QUOTES["fig10-valley-knee"] = PAPER_QUOTES["fig10-valley-hip"]
for _stat in ("torque_rms", "torque_peak", "torque_p2p", "power_rms", "power_peak", "power_mean_abs", "power_mean"):
    PAPER_QUOTES[f"fig9-grows-{_stat}"] = PAPER_QUOTES["fig9-grows-magnitude_db"]


@dataclass(frozen=True)
class Claim:
    """One checked claim.

    Attributes:
        paper: the paper's value in short (``9.5 W``, ``grows with N``).
        ours: our value.
        holds: whether ours agrees with the paper's under ``tolerance``.
        tolerance: the rule that decides ``holds``.
        margin: how far inside (> 0) or outside (< 0) the tolerance ours lies, in ``margin_unit``.
        fitted: a Fig. 10 maximum used to fit the masses (not a test of the reproduction).
    """

    id: str
    figure: str
    claim: str
    paper: str
    ours: str
    holds: bool
    fitted: bool = False
    tolerance: str = ""
    margin: float = float("nan")
    margin_unit: str = ""


def _rel_margin(got: float, want: float, tol: float) -> float:
    """tol - |got - want| / |want|: > 0 inside a relative tolerance."""
    return float(tol - abs(got - want) / abs(want))


def _range_margin(got: tuple[float, float] | None, want: tuple[float, float]) -> float:
    if got is None:
        return float("-inf")
    return min(_rel_margin(g, p, RANGE_TOLERANCE) for g, p in zip(got, want))


def _steps_margin(y: np.ndarray, axis: int = 0) -> float:
    """The smallest step of a sequence that must grow (> 0 when it grows everywhere)."""
    return float(np.min(np.diff(y, axis=axis)))

def _where(mask: np.ndarray, w: np.ndarray) -> tuple[float, float] | None:
    """The widest contiguous frequency range where ``mask`` holds, or None."""
    best, start = None, None
    for i, m in enumerate(list(mask) + [False]):
        if m and start is None:
            start = i
        if not m and start is not None:
            if best is None or (i - start) > (best[1] - best[0]):
                best = (start, i)
            start = None
    if best is None:
        return None
    return float(w[best[0]]), float(w[best[1] - 1])


def _range_ok(got: tuple[float, float] | None, want: tuple[float, float]) -> bool:
    if got is None:
        return False
    return all(abs(g - p) <= RANGE_TOLERANCE * p for g, p in zip(got, want))


def _fmt_range(r) -> str:
    return "none" if r is None else f"{r[0]:.2f} - {r[1]:.2f} rad/s"


def _interior_min(y: np.ndarray) -> bool:
    i = int(np.argmin(y))
    return 0 < i < len(y) - 1 and y[i] < y[0] - 1e-9 and y[i] < y[-1] - 1e-9


def _local_minima(y: np.ndarray) -> bool:
    """True if the curve has a strict interior local minimum (a valley)."""
    return _valley(y) is not None


def _valley(y: np.ndarray) -> int | None:
    """Index of the lowest strict interior local minimum of a curve, or None."""
    d = np.diff(y)
    idx = np.nonzero((d[:-1] < 0) & (d[1:] > 0))[0] + 1
    if len(idx) == 0:
        return None
    return int(idx[np.argmin(y[idx])])


def fig10_claims(d: FigureData, cfg: StudyConfig) -> list[Claim]:
    """The claims of Sec. III that rest on the three actuators of Fig. 10, each tested on the figure's data."""
    w = d.result.omegas
    light, heavy = 0, 2
    out = []
    tm, pm = cfg.torque_metric, cfg.power_metric
    for joint, rng, dp, dt in (("hip", (0.7, 6.0), 9.5, 6.9), ("knee", (0.5, 9.0), 41.6, 11.6)):
        pl, ph = d.curve(light, pm, joint), d.curve(heavy, pm, joint)
        r = _where(ph < pl, w)
        out.append(Claim(f"fig10-power-range-{joint}", "Fig. 10",
                         f"the heavy, low-ratio actuator (2m, 2Je, N=50) needs less power than the light, "
                         f"high-ratio one (m/2, Je/2, N=200) over a band ({joint})",
                         f"{rng[0]:g} - {rng[1]:g} rad/s", _fmt_range(r), _range_ok(r, rng),
                         tolerance=RANGE_RULE, margin=_range_margin(r, rng), margin_unit="fraction"))
        diff = float(np.max(pl - ph))
        out.append(Claim(f"fig10-power-max-{joint}", "Fig. 10", f"the power difference reaches ({joint})",
                         f"{dp:g} W", f"{diff:.2f} W", abs(diff - dp) <= VALUE_TOLERANCE * dp, fitted=True,
                         tolerance=VALUE_RULE, margin=_rel_margin(diff, dp, VALUE_TOLERANCE),
                         margin_unit="fraction"))
        tl, th = d.curve(light, tm, joint), d.curve(heavy, tm, joint)
        dtor = float(np.max(tl - th))
        out.append(Claim(f"fig10-torque-max-{joint}", "Fig. 10",
                         f"the heavy actuator's torque is lower by up to ({joint})",
                         f"{dt:g} N m", f"{dtor:.2f} N m", abs(dtor - dt) <= VALUE_TOLERANCE * dt, fitted=True,
                         tolerance=VALUE_RULE, margin=_rel_margin(dtor, dt, VALUE_TOLERANCE),
                         margin_unit="fraction"))
        iv = _valley(th)
        valley = iv is not None
        wv = float(w[iv]) if valley else float("nan")
        # the heavy design's own resonances: its natural frequencies with Je (eq. 22 generalised)
        fn = natural_frequencies(kinematic_model(d.spec.cases[heavy].design), armature=True)
        near = valley and fn[0] * (1 - RANGE_TOLERANCE) <= wv <= fn[-1] * (1 + RANGE_TOLERANCE)
        margin = (min(wv - fn[0] * (1 - RANGE_TOLERANCE), fn[-1] * (1 + RANGE_TOLERANCE) - wv) if valley
                  else float("-inf"))
        out.append(Claim(f"fig10-valley-{joint}", "Fig. 10",
                         f"the heavy actuator's torque has a valley near the resonant frequency ({joint})",
                         "a valley near the resonance",
                         (f"valley at {wv:.2f} rad/s" if valley else "no valley") +
                         f"; its natural frequencies with Je: {fn[0]:.2f}, {fn[1]:.2f} rad/s", bool(near),
                         tolerance="a strict local minimum within 20% below the first / above the second "
                                   "natural frequency", margin=float(margin), margin_unit="rad/s"))
    return out


def fig8_claims(d: FigureData, cfg: StudyConfig) -> list[Claim]:
    """The claims of Sec. III that rest on the mass cases of Fig. 8, each tested on the figure's data."""
    w = d.result.omegas
    half, std, double = 0, 1, 2
    out = []
    for metric, what in ((cfg.torque_metric, "torque"), (cfg.power_metric, "power")):
        r = _where(d.curve(double, metric, "knee") < d.curve(half, metric, "knee"), w)
        if what == "torque":
            ok = _range_ok(r, (4.0, 8.0))
            tol, margin, unit = RANGE_RULE, _range_margin(r, (4.0, 8.0)), "fraction"
        else:  # the paper: "the same effect is observed on the joint mechanical power"
            ok = r is not None and r[0] <= 4.0 * (1 + RANGE_TOLERANCE) and r[1] >= 8.0 * (1 - RANGE_TOLERANCE)
            tol, unit = "the band covers 4.8 - 6.4 rad/s (4 - 8 rad/s, each end 20% inward)", "rad/s"
            margin = (float("-inf") if r is None else
                      min(4.0 * (1 + RANGE_TOLERANCE) - r[0], r[1] - 8.0 * (1 - RANGE_TOLERANCE)))
        out.append(Claim(f"fig8-heavier-knee-{what}", "Fig. 8",
                         f"at the knee the heavier actuators (2m) need less {what} than the lighter (m/2)",
                         "4 - 8 rad/s" if what == "torque" else "the same effect (a band covering 4 - 8 rad/s)",
                         _fmt_range(r), ok, tolerance=tol, margin=float(margin), margin_unit=unit))
    db = [np.stack([d.curve(i, "magnitude_db", j) for j in ("hip", "knee")]) for i in (half, std, double)]
    pos = all(np.all(x > 0) for x in db)
    lowest = min(float(x.min()) for x in db)
    out.append(Claim("fig8-db-positive", "Fig. 8", "the magnitude torque is above 0 dB at every frequency",
                     "> 0 dB everywhere", f"min {lowest:.2f} dB", pos,
                     tolerance="strict: every point > 0 dB", margin=lowest, margin_unit="dB"))
    no_min = not any(_interior_min(x[j]) for x in db for j in range(2))
    depth = max(float(min(x[j][0], x[j][-1]) - np.min(x[j])) for x in db for j in range(2))
    out.append(Claim("fig8-db-no-minimum", "Fig. 8", "no minimum magnitude torque (high friction, N = 160)",
                     "no interior minimum", "none" if no_min else "an interior minimum", no_min,
                     tolerance="no interior point below both ends by more than 1e-9 dB",
                     margin=1e-9 - depth, margin_unit="dB"))
    ordered = (db[2] > db[1]) & (db[1] > db[0])  # (joint, W)
    away = (w < 2.0) | (w > 8.5)
    grows = bool(np.all(ordered[:, away]))
    flipped = _where(~ordered[1], w)
    gap = float(np.min(np.minimum(db[2] - db[1], db[1] - db[0])[:, away]))
    out.append(Claim("fig8-db-grows-with-mass", "Fig. 8",
                     "increased mass gives greater magnitude torque (checked below 2 and above 8.5 rad/s)",
                     "2m > m > m/2", ("2m > m > m/2" if grows else "not ordered") +
                     f"; at the knee the order flips over {_fmt_range(flipped)}, the band where the "
                     "heavier knee needs less torque", grows,
                     tolerance="strict order at every frequency below 2 and above 8.5 rad/s", margin=gap,
                     margin_unit="dB"))
    near = np.abs(w - d.markers[0]) <= 0.3
    spread = float(np.max(np.abs(db[2][:, near] - db[0][:, near]))) if near.any() else float("nan")
    total = float(np.max(np.abs(db[2] - db[0])))
    out.append(Claim("fig8-db-near-resonance", "Fig. 8",
                     "no significant mass effect on the magnitude torque near w_hat",
                     "small near w_hat", f"{spread:.2f} dB within 0.3 rad/s of w_hat (max {total:.2f} dB)",
                     spread < 0.25 * total, tolerance="spread within 0.3 rad/s of w_hat_1n < 25% of the "
                                                      "largest spread", margin=0.25 * total - spread,
                     margin_unit="dB"))
    return out


def fig4_claims(d: FigureData, cfg: StudyConfig) -> list[Claim]:
    """The claims of Sec. III that rest on the friction cases of Fig. 4, each tested on the figure's data."""
    db = np.stack([np.stack([d.curve(i, "magnitude_db", j) for j in ("hip", "knee")])
                   for i in range(len(d.spec.cases))])  # (cases, joint, W)
    mean = db.mean(axis=2)
    mono = bool(np.all(np.diff(mean, axis=0) > 0))
    spread = mean[-1] - mean[0]
    out = [Claim("fig4-grows-with-N", "Fig. 4", "the magnitude torque grows with N (friction)",
                 "grows with N", "mean dB increases with N at both joints" if mono else "not monotone", mono,
                 tolerance="strict: the mean over omega grows at every step of N, both joints",
                 margin=_steps_margin(mean), margin_unit="dB"),
           Claim("fig4-knee-more-sensitive", "Fig. 4", "the knee is more sensitive to friction than the hip",
                 "knee > hip", f"N=160 vs N=30: +{spread[1]:.2f} dB knee, +{spread[0]:.2f} dB hip",
                 bool(spread[1] > spread[0]), tolerance="strict: knee rise > hip rise",
                 margin=float(spread[1] - spread[0]), margin_unit="dB")]
    w = d.result.omegas
    hi = w > 6
    neg = bool(np.any(db[0, 1, hi] < 0))
    out.append(Claim("fig4-knee-friction-brakes", "Fig. 4",
                     "above 6 rad/s friction brakes the shank: knee torque below the ideal for low N",
                     "knee dB < 0 at high omega", f"N = {d.spec.cases[0].label[4:]}: min "
                     f"{float(db[0, 1, hi].min()):.2f} dB above 6 rad/s", neg,
                     tolerance="some point < 0 dB above 6 rad/s", margin=-float(db[0, 1, hi].min()),
                     margin_unit="dB"))
    return out


def fig5_claims(d: FigureData, cfg: StudyConfig) -> list[Claim]:
    """The claims of Sec. III that rest on the Je cases of Fig. 5, each tested on the figure's data."""
    w = d.result.omegas
    db = np.stack([np.stack([d.curve(i, "magnitude_db", j) for j in ("hip", "knee")]) for i in range(3)])
    low = w < 0.6
    spread = float(np.max(np.abs(db[:, :, low] - db[1:2, :, low])))
    return [Claim("fig5-no-effect-low", "Fig. 5", "no significant effect of Je below 0.6 rad/s",
                  "no effect below 0.6 rad/s", f"max |difference| {spread:.3f} dB", spread < 1.0,
                  tolerance="max |difference| < 1 dB", margin=1.0 - spread, margin_unit="dB")]


def fig7_claims(d: FigureData, cfg: StudyConfig) -> list[Claim]:
    """The claims of Sec. III that rest on the frequency of minimum magnitude torque against the factor R
    (Fig. 7), each tested on the figure's data."""
    r = np.asarray(d.spec.factors)
    out = []

    def decreasing(var: str, j: int, mask=None) -> bool:
        y = d.minfreq[var][:, j]
        m = ~np.isnan(y) if mask is None else (~np.isnan(y) & mask)
        return bool(m.sum() >= 2 and np.all(np.diff(y[m]) < 0))

    def fall(var: str, j: int, mask=None) -> float:
        """The smallest fall between successive factors (> 0 when decreasing)."""
        y = d.minfreq[var][:, j]
        m = ~np.isnan(y) if mask is None else (~np.isnan(y) & mask)
        return float(-np.max(np.diff(y[m]))) if m.sum() >= 2 else float("-inf")

    je_ok = decreasing("Je", 0) and decreasing("Je", 1)
    out.append(Claim("fig5-7-je-lowers", "Figs. 5, 7", "more Je lowers the frequency of minimum magnitude torque",
                     "decreasing in Je", "decreasing at hip and knee" if je_ok else "not decreasing", je_ok,
                     tolerance="strict: falls at every step of R, both joints",
                     margin=min(fall("Je", 0), fall("Je", 1)), margin_unit="rad/s"))
    lengths = ("l_Thigh", "l_Shank", "l_Thigh and l_Shank")
    long_ok = all(decreasing(v, j, r > 1.05) for v in lengths for j in (0, 1))
    below = all(np.nanmax(d.minfreq[v][r > 1.05, j]) < d.markers[j]
                for v in ("l_Shank", "l_Thigh and l_Shank") for j in (0, 1))
    margin = min(min(fall(v, j, r > 1.05) for v in lengths for j in (0, 1)),
                 min(float(d.markers[j] - np.nanmax(d.minfreq[v][r > 1.05, j]))
                     for v in ("l_Shank", "l_Thigh and l_Shank") for j in (0, 1)))
    out.append(Claim("fig6-7-longer-lowers", "Figs. 6, 7",
                     "longer links lower the frequency of minimum torque, below w_hat",
                     "decreasing, below w_hat for R > 1",
                     ("decreasing" if long_ok else "not decreasing") + (", below w_hat" if below else ""),
                     long_ok and below, tolerance="strict: falls at every step of R > 1 and stays below w_hat "
                                                  "(shank, both lengths)", margin=margin, margin_unit="rad/s"))
    hip_n = bool(np.all(np.isnan(d.minfreq["N = 100R"][:, 0])))
    knee_n = bool(np.any(~np.isnan(d.minfreq["N = 100R"][:, 1])))
    out.append(Claim("fig7-friction-knee-only", "Fig. 7",
                     "friction (N = 100R) produces a minimum magnitude torque only on the knee",
                     "knee only", f"hip: {'none' if hip_n else 'some'}; knee: "
                     f"{int(np.sum(~np.isnan(d.minfreq['N = 100R'][:, 1])))} of {len(r)} factors",
                     hip_n and knee_n, tolerance="no factor with a hip minimum, at least one with a knee minimum",
                     margin=min(float(np.sum(~np.isnan(d.minfreq["N = 100R"][:, 1]))) - 0.5,
                                0.5 - float(np.sum(~np.isnan(d.minfreq["N = 100R"][:, 0])))),
                     margin_unit="factors R"))
    spans = {v: float(np.nanmax(a[:, 0]) - np.nanmin(a[:, 0])) for v, a in d.minfreq.items()
             if not np.all(np.isnan(a[:, 0]))}
    both = spans.get("l_Thigh and l_Shank", 0.0)
    others = {k: v for k, v in spans.items() if k != "l_Thigh and l_Shank"}
    ok = all(both > v for v in others.values())
    out.append(Claim("fig7-hip-both-lengths", "Fig. 7",
                     "the hip's minimum-torque frequency varies more with both lengths than with one or with Je",
                     "both > shank, thigh, Je",
                     ", ".join(f"{k}: {v:.2f}" for k, v in spans.items()) + " rad/s span", ok,
                     tolerance="strict: larger span than each other variable",
                     margin=float(both - max(others.values())) if others else float("inf"), margin_unit="rad/s"))
    return out


def fig6_claims(d: FigureData, cfg: StudyConfig) -> list[Claim]:
    """The claims of Sec. III that rest on the link-length cases of Fig. 6, each tested on the figure's data."""
    db = {c.label: np.stack([d.curve(i, "magnitude_db", j) for j in ("hip", "knee")])
          for i, c in enumerate(d.spec.cases)}
    thigh = float(np.mean(np.abs(db["l1 = 2 lT"])) + np.mean(np.abs(db["l1 = lT/2"])))
    shank = float(np.mean(np.abs(db["l2 = 2 lS"])) + np.mean(np.abs(db["l2 = lS/2"])))
    longer = bool(np.mean(db["l1 = 2 lT, l2 = 2 lS"]) > np.mean(db["l1 = lT/2, l2 = lS/2"]))
    gap = float(np.mean(db["l1 = 2 lT, l2 = 2 lS"]) - np.mean(db["l1 = lT/2, l2 = lS/2"]))
    return [Claim("fig6-shank-matters-more", "Fig. 6", "changing the shank length matters more than the thigh",
                  "shank > thigh", f"mean |dB|: shank {shank:.2f}, thigh {thigh:.2f}", shank > thigh,
                  tolerance="strict: shank > thigh", margin=shank - thigh, margin_unit="dB"),
            Claim("fig6-longer-more-torque", "Fig. 6", "longer links require greater torque",
                  "longer > shorter", f"yes (mean {gap:+.2f} dB, 2l vs l/2)" if longer else
                  f"no (mean {gap:+.2f} dB, 2l vs l/2)", longer,
                  tolerance="strict: mean dB of 2l > mean dB of l/2", margin=gap, margin_unit="dB")]


def fig9_claims(d: FigureData, cfg: StudyConfig) -> list[Claim]:
    """The claims of Sec. III that rest on the gear ratios of Fig. 9, each tested on the figure's data."""
    w = d.result.omegas
    n = len(d.spec.cases)
    out = []
    for metric, what in (("magnitude_db", "magnitude torque"), (cfg.torque_metric, "torque"),
                         (cfg.power_metric, "power")):
        mean = np.array([[d.curve(i, metric, j).mean() for j in ("hip", "knee")] for i in range(n)])
        mono = bool(np.all(np.diff(mean, axis=0) > 0))
        vals = "; ".join(f"{j}: " + ", ".join(f"{v:.3g}" for v in mean[:, k]) for k, j in enumerate(("hip", "knee")))
        out.append(Claim(f"fig9-grows-{metric}", "Fig. 9", f"increasing N increases the {what}",
                         "grows with N", ("grows" if mono else "not monotone") +
                         f" (mean over omega for N = 30 ... 160: {vals})", mono,
                         tolerance="strict: the mean over omega grows at every step of N, both joints",
                         margin=_steps_margin(mean), margin_unit=UNITS.get(metric, "")))
    u = [[_local_minima(d.curve(i, cfg.torque_metric, j)) for j in ("hip", "knee")] for i in range(n)]
    low = all(any(u[i]) for i in range(3))
    high = not any(u[-1])
    out.append(Claim("fig9-u-shape", "Fig. 9", "U-shaped torque for N = 30, 50, 80, not for N = 160",
                     "U for 30/50/80, none at 160",
                     "; ".join(f"{c.label}: {'U' if any(x) else '-'}" for c, x in zip(d.spec.cases, u)), low and high,
                     tolerance="a strict interior local minimum at some joint for each of N = 30, 50, 80; none "
                               "at N = 160",
                     margin=min(sum(any(u[i]) for i in range(3)) - 2.5, 0.5 - sum(u[-1])), margin_unit="curves"))
    valleys = []
    for i in range(3):
        iv = _valley(d.curve(i, cfg.torque_metric, "knee"))
        valleys.append(float(w[iv]) if iv is not None else float("nan"))
    above = all(v > d.markers[1] for v in valleys if not np.isnan(v)) and not all(np.isnan(valleys))
    found = [v for v in valleys if not np.isnan(v)]
    out.append(Claim("fig9-knee-valley-above", "Fig. 9",
                     "the knee's torque valley lies above w_hat_2n (friction dominates inertia)",
                     f"> {d.markers[1]:.2f} rad/s",
                     ", ".join("-" if np.isnan(v) else f"{v:.2f}" for v in valleys) + " rad/s", above,
                     tolerance="strict: every valley of N = 30, 50, 80 above w_hat_2n",
                     margin=float(min(found) - d.markers[1]) if found else float("-inf"), margin_unit="rad/s"))
    return out


def general_claims(cfg: StudyConfig) -> list[Claim]:
    """The claims of the Discussion that need no figure (e.g. mass alone does not move the natural frequency).

    The models are :func:`~exopin.dynamics.kinematic_model` (no URDF rendered), the same to the
    last bit as the designs' loaded URDFs here."""
    base: LegDesign = cfg.base
    f = {s: natural_frequencies(kinematic_model(base.scaled(mass=s).without_inertia())) for s in (0.5, 1.0, 2.0)}
    spread = max(float(np.max(np.abs(f[s] - f[1.0]) / f[1.0])) for s in f)
    out = [Claim("mass-no-frequency-shift", "Discussion",
                 "mass alone does not move the natural frequency",
                 "unchanged", f"max relative change {spread:.1e}", spread < 1e-9,
                 tolerance="relative change < 1e-9 (masses x0.5, x2, Je = 0)", margin=1e-9 - spread,
                 margin_unit="relative")]
    ideal = natural_frequencies(kinematic_model(base), armature=False)
    with_je = natural_frequencies(kinematic_model(base), armature=True)
    out.append(Claim("je-lowers-resonance", "Fig. 9", "Je lowers the resonant frequencies below the ideal",
                     "lower", f"{with_je[0]:.2f}, {with_je[1]:.2f} vs {ideal[0]:.2f}, {ideal[1]:.2f} rad/s",
                     bool(np.all(with_je < ideal)), tolerance="strict: both modes lower",
                     margin=float(np.min(ideal - with_je)), margin_unit="rad/s"))
    return out


CHECKS: dict[int, Callable[[FigureData, StudyConfig], list[Claim]]] = {
    4: fig4_claims, 5: fig5_claims, 6: fig6_claims, 7: fig7_claims, 8: fig8_claims, 9: fig9_claims,
    10: fig10_claims,
}


UNITS = {"magnitude_db": "dB", "torque_rms": "N m", "torque_peak": "N m", "torque_p2p": "N m",
         "power_rms": "W", "power_peak": "W", "power_mean_abs": "W", "power_mean": "W"}

COLUMNS = ("id", "figure", "claim", "paper_value", "source", "paper", "ours", "tolerance", "margin",
           "margin_unit", "holds", "holds_for_mass_range", "mass_range_note", "fitted")
"""The columns of :func:`claims_table`, in order."""


def check_claims(figures: dict[int, FigureData], cfg: StudyConfig) -> list[Claim]:
    """Every claim the figures given can check, in the table's order."""
    rows: list[Claim] = []
    for num in sorted(CHECKS):
        if num in figures:
            rows.extend(CHECKS[num](figures[num], cfg))
    rows.extend(general_claims(cfg))
    return rows


def claims_at_masses(cfg: StudyConfig, knee_masses=KNEE_MASS_RANGE, figure_numbers=None,
                     own: dict[str, bool] | None = None) -> dict[float, dict[str, bool]]:
    """``holds`` of every claim with the standard design's m_knee set to each of ``knee_masses``.

    ``own``: the verdicts already known at the design's own m_knee (:func:`check_claims` of the
    same figures): that entry is taken from them instead of computed again (the same design,
    the same figures).
    """
    return {float(mk): own if own is not None and mk == cfg.base.knee.mass
            else claims_at_mass(cfg, mk, figure_numbers) for mk in knee_masses}


def claims_at_mass(cfg: StudyConfig, knee_mass: float, figure_numbers=None) -> dict[str, bool]:
    """``holds`` of every claim with the standard design's m_knee set to ``knee_mass`` [kg]
    (one entry of :func:`claims_at_masses`; a job of its own in ``reproduce``'s worker pool)."""
    from exopin.paper.figures import all_figures
    from exopin.paper.study import compute_figure, study_markers

    c = replace(cfg, base=cfg.base.with_masses(knee=knee_mass))
    markers = study_markers(c)
    figs = {s.number: compute_figure(s, c, markers) for s in all_figures(c.base)
            if figure_numbers is None or s.number in figure_numbers}
    return {x.id: bool(x.holds) for x in check_claims(figs, c)}


def _mass_note(by_mass: dict[float, dict[str, bool]], cid: str) -> tuple[bool | None, str]:
    got = {m: h[cid] for m, h in by_mass.items() if cid in h}
    if not got:
        return None, "not computed"
    lo, hi = min(got), max(got)
    fails = [m for m, ok in got.items() if not ok]
    if not fails:
        return True, f"holds at every m_knee in {lo:g} ... {hi:g} kg"
    if len(fails) == len(got):
        return False, f"fails at every m_knee in {lo:g} ... {hi:g} kg"
    return False, "fails at m_knee = " + ", ".join(f"{m:g}" for m in sorted(fails)) + " kg"


def claims_table(figures: dict[int, FigureData], cfg: StudyConfig, *,
                 mass_range: tuple[float, ...] | None = KNEE_MASS_RANGE,
                 by_mass: dict[float, dict[str, bool]] | None = None) -> pd.DataFrame:
    """Every checked claim as a table with the columns :data:`COLUMNS`.

    ``paper_value`` quotes the paper (:data:`PAPER_QUOTES`, ``source`` says where);
    ``margin`` > 0 means inside the tolerance; ``holds_for_mass_range`` repeats the
    check with m_knee at each value of ``mass_range`` (None: not computed, the
    column is empty). ``by_mass``: those checks already made
    (:func:`claims_at_masses` of ``mass_range`` and the figures given).
    """
    rows = check_claims(figures, cfg)
    if by_mass is None:
        own = {c.id: bool(c.holds) for c in rows}
        by_mass = claims_at_masses(cfg, mass_range, figure_numbers=set(figures), own=own) if mass_range else {}
    records = []
    for c in rows:
        where, quote = PAPER_QUOTES.get(c.id, ("", ""))
        in_range, note = _mass_note(by_mass, c.id) if by_mass else (None, "not computed")
        records.append({"id": c.id, "figure": c.figure, "claim": c.claim,
                        "paper_value": f"\u201c{quote}\u201d" if quote else "", "source": where,
                        "paper": c.paper, "ours": c.ours, "tolerance": c.tolerance,
                        # no finite margin (the quantity was not found at all): empty, and the claim fails
                        "margin": c.margin if math.isfinite(c.margin) else float("nan"),
                        "margin_unit": c.margin_unit, "holds": bool(c.holds),
                        "holds_for_mass_range": in_range, "mass_range_note": note, "fitted": c.fitted})
    return pd.DataFrame(records, columns=list(COLUMNS))


POWER_STATISTICS_CHECKED = ("power_rms", "power_peak", "power_mean_abs")


def fig9_power_statistics(d: FigureData, metrics=POWER_STATISTICS_CHECKED) -> pd.DataFrame:
    """Fig. 9's "power grows with N" under several power statistics (the failed claim's discussion).

    One row per statistic and joint: the mean over omega for each N, whether it
    grows at every step of N, and the smallest step (the claim's margin).
    """
    rows = []
    labels = [c.label for c in d.spec.cases]
    for metric in metrics:
        for joint in ("hip", "knee"):
            mean = np.array([d.curve(i, metric, joint).mean() for i in range(len(labels))])
            step = np.diff(mean)
            k = int(np.argmin(step))
            rows.append({"statistic": metric, "joint": joint,
                         **{lab: float(m) for lab, m in zip(labels, mean)},
                         "grows": bool(np.all(step > 0)), "smallest_step_W": float(step[k]),
                         "at": f"{labels[k]} -> {labels[k + 1]}"})
    return pd.DataFrame(rows)
