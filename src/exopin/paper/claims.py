"""The claims of the paper's Section III, each checked against the computed curves.

Every row of :func:`claims_table` is computed by code from the
:class:`~exopin.paper.study.FigureData` of the figures: the paper's value
(from its text), ours, and whether the claim holds under a stated
tolerance. The four Fig. 10 maxima were used to fit the two masses of the
standard design (docs/conventions.md); the table marks them ``fitted``, the others
are the real test of the reproduction.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd

from exopin.leg.design import LegDesign
from exopin.analysis.metrics import natural_frequencies
from exopin.dynamics import kinematic_model
from exopin.leg.model import load_model
from exopin.paper.study import FigureData, StudyConfig

RANGE_TOLERANCE = 0.2
"""A frequency range holds if each end is within 20% of the paper's."""
VALUE_TOLERANCE = 0.05
"""A number holds if within 5% of the paper's."""


@dataclass(frozen=True)
class Claim:
    """One checked claim."""

    id: str
    figure: str
    claim: str
    paper: str
    ours: str
    holds: bool
    fitted: bool = False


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
                         f"{rng[0]:g} - {rng[1]:g} rad/s", _fmt_range(r), _range_ok(r, rng)))
        diff = float(np.max(pl - ph))
        out.append(Claim(f"fig10-power-max-{joint}", "Fig. 10", f"the power difference reaches ({joint})",
                         f"{dp:g} W", f"{diff:.2f} W", abs(diff - dp) <= VALUE_TOLERANCE * dp, fitted=True))
        tl, th = d.curve(light, tm, joint), d.curve(heavy, tm, joint)
        dtor = float(np.max(tl - th))
        out.append(Claim(f"fig10-torque-max-{joint}", "Fig. 10",
                         f"the heavy actuator's torque is lower by up to ({joint})",
                         f"{dt:g} N m", f"{dtor:.2f} N m", abs(dtor - dt) <= VALUE_TOLERANCE * dt, fitted=True))
        iv = _valley(th)
        valley = iv is not None
        wv = float(w[iv]) if valley else float("nan")
        # the heavy design's own resonances: its natural frequencies with Je (eq. 22 generalised)
        fn = natural_frequencies(kinematic_model(d.spec.cases[heavy].design), armature=True)
        near = valley and fn[0] * (1 - RANGE_TOLERANCE) <= wv <= fn[-1] * (1 + RANGE_TOLERANCE)
        out.append(Claim(f"fig10-valley-{joint}", "Fig. 10",
                         f"the heavy actuator's torque has a valley near the resonant frequency ({joint})",
                         "a valley near the resonance",
                         (f"valley at {wv:.2f} rad/s" if valley else "no valley") +
                         f"; its natural frequencies with Je: {fn[0]:.2f}, {fn[1]:.2f} rad/s", bool(near)))
    return out


def fig8_claims(d: FigureData, cfg: StudyConfig) -> list[Claim]:
    w = d.result.omegas
    half, std, double = 0, 1, 2
    out = []
    for metric, what in ((cfg.torque_metric, "torque"), (cfg.power_metric, "power")):
        r = _where(d.curve(double, metric, "knee") < d.curve(half, metric, "knee"), w)
        if what == "torque":
            ok = _range_ok(r, (4.0, 8.0))
        else:  # the paper: "the same effect is observed on the joint mechanical power"
            ok = r is not None and r[0] <= 4.0 * (1 + RANGE_TOLERANCE) and r[1] >= 8.0 * (1 - RANGE_TOLERANCE)
        out.append(Claim(f"fig8-heavier-knee-{what}", "Fig. 8",
                         f"at the knee the heavier actuators (2m) need less {what} than the lighter (m/2)",
                         "4 - 8 rad/s" if what == "torque" else "the same effect (a band covering 4 - 8 rad/s)",
                         _fmt_range(r), ok))
    db = [np.stack([d.curve(i, "magnitude_db", j) for j in ("hip", "knee")]) for i in (half, std, double)]
    pos = all(np.all(x > 0) for x in db)
    out.append(Claim("fig8-db-positive", "Fig. 8", "the magnitude torque is above 0 dB at every frequency",
                     "> 0 dB everywhere", f"min {min(float(x.min()) for x in db):.2f} dB", pos))
    no_min = not any(_interior_min(x[j]) for x in db for j in range(2))
    out.append(Claim("fig8-db-no-minimum", "Fig. 8", "no minimum magnitude torque (high friction, N = 160)",
                     "no interior minimum", "none" if no_min else "an interior minimum", no_min))
    ordered = (db[2] > db[1]) & (db[1] > db[0])  # (joint, W)
    away = (w < 2.0) | (w > 8.5)
    grows = bool(np.all(ordered[:, away]))
    flipped = _where(~ordered[1], w)
    out.append(Claim("fig8-db-grows-with-mass", "Fig. 8",
                     "increased mass gives greater magnitude torque (checked below 2 and above 8.5 rad/s)",
                     "2m > m > m/2", ("2m > m > m/2" if grows else "not ordered") +
                     f"; at the knee the order flips over {_fmt_range(flipped)}, the band where the "
                     "heavier knee needs less torque", grows))
    near = np.abs(w - d.markers[0]) <= 0.3
    spread = float(np.max(np.abs(db[2][:, near] - db[0][:, near]))) if near.any() else float("nan")
    total = float(np.max(np.abs(db[2] - db[0])))
    out.append(Claim("fig8-db-near-resonance", "Fig. 8",
                     "no significant mass effect on the magnitude torque near w_hat",
                     "small near w_hat", f"{spread:.2f} dB within 0.3 rad/s of w_hat (max {total:.2f} dB)",
                     spread < 0.25 * total))
    return out


def fig4_claims(d: FigureData, cfg: StudyConfig) -> list[Claim]:
    db = np.stack([np.stack([d.curve(i, "magnitude_db", j) for j in ("hip", "knee")])
                   for i in range(len(d.spec.cases))])  # (cases, joint, W)
    mean = db.mean(axis=2)
    mono = bool(np.all(np.diff(mean, axis=0) > 0))
    spread = mean[-1] - mean[0]
    out = [Claim("fig4-grows-with-N", "Fig. 4", "the magnitude torque grows with N (friction)",
                 "grows with N", "mean dB increases with N at both joints" if mono else "not monotone", mono),
           Claim("fig4-knee-more-sensitive", "Fig. 4", "the knee is more sensitive to friction than the hip",
                 "knee > hip", f"N=160 vs N=30: +{spread[1]:.2f} dB knee, +{spread[0]:.2f} dB hip",
                 bool(spread[1] > spread[0]))]
    w = d.result.omegas
    hi = w > 6
    neg = bool(np.any(db[0, 1, hi] < 0))
    out.append(Claim("fig4-knee-friction-brakes", "Fig. 4",
                     "above 6 rad/s friction brakes the shank: knee torque below the ideal for low N",
                     "knee dB < 0 at high omega", f"N = {d.spec.cases[0].label[4:]}: min "
                     f"{float(db[0, 1, hi].min()):.2f} dB above 6 rad/s", neg))
    return out


def fig5_claims(d: FigureData, cfg: StudyConfig) -> list[Claim]:
    w = d.result.omegas
    db = np.stack([np.stack([d.curve(i, "magnitude_db", j) for j in ("hip", "knee")]) for i in range(3)])
    low = w < 0.6
    spread = float(np.max(np.abs(db[:, :, low] - db[1:2, :, low])))
    return [Claim("fig5-no-effect-low", "Fig. 5", "no significant effect of Je below 0.6 rad/s",
                  "no effect below 0.6 rad/s", f"max |difference| {spread:.3f} dB", spread < 1.0)]


def fig7_claims(d: FigureData, cfg: StudyConfig) -> list[Claim]:
    r = np.asarray(d.spec.factors)
    out = []

    def decreasing(var: str, j: int, mask=None) -> bool:
        y = d.minfreq[var][:, j]
        m = ~np.isnan(y) if mask is None else (~np.isnan(y) & mask)
        return bool(m.sum() >= 2 and np.all(np.diff(y[m]) < 0))

    je_ok = decreasing("Je", 0) and decreasing("Je", 1)
    out.append(Claim("fig5-7-je-lowers", "Figs. 5, 7", "more Je lowers the frequency of minimum magnitude torque",
                     "decreasing in Je", "decreasing at hip and knee" if je_ok else "not decreasing", je_ok))
    long_ok = all(decreasing(v, j, r > 1.05) for v in ("l_Thigh", "l_Shank", "l_Thigh and l_Shank") for j in (0, 1))
    below = all(np.nanmax(d.minfreq[v][r > 1.05, j]) < d.markers[j]
                for v in ("l_Shank", "l_Thigh and l_Shank") for j in (0, 1))
    out.append(Claim("fig6-7-longer-lowers", "Figs. 6, 7",
                     "longer links lower the frequency of minimum torque, below w_hat",
                     "decreasing, below w_hat for R > 1",
                     ("decreasing" if long_ok else "not decreasing") + (", below w_hat" if below else ""),
                     long_ok and below))
    hip_n = bool(np.all(np.isnan(d.minfreq["N = 100R"][:, 0])))
    knee_n = bool(np.any(~np.isnan(d.minfreq["N = 100R"][:, 1])))
    out.append(Claim("fig7-friction-knee-only", "Fig. 7",
                     "friction (N = 100R) produces a minimum magnitude torque only on the knee",
                     "knee only", f"hip: {'none' if hip_n else 'some'}; knee: "
                     f"{int(np.sum(~np.isnan(d.minfreq['N = 100R'][:, 1])))} of {len(r)} factors",
                     hip_n and knee_n))
    spans = {v: float(np.nanmax(a[:, 0]) - np.nanmin(a[:, 0])) for v, a in d.minfreq.items()
             if not np.all(np.isnan(a[:, 0]))}
    both = spans.get("l_Thigh and l_Shank", 0.0)
    others = {k: v for k, v in spans.items() if k != "l_Thigh and l_Shank"}
    ok = all(both > v for v in others.values())
    out.append(Claim("fig7-hip-both-lengths", "Fig. 7",
                     "the hip's minimum-torque frequency varies more with both lengths than with one or with Je",
                     "both > shank, thigh, Je",
                     ", ".join(f"{k}: {v:.2f}" for k, v in spans.items()) + " rad/s span", ok))
    return out


def fig6_claims(d: FigureData, cfg: StudyConfig) -> list[Claim]:
    db = {c.label: np.stack([d.curve(i, "magnitude_db", j) for j in ("hip", "knee")])
          for i, c in enumerate(d.spec.cases)}
    thigh = float(np.mean(np.abs(db["l1 = 2 lT"])) + np.mean(np.abs(db["l1 = lT/2"])))
    shank = float(np.mean(np.abs(db["l2 = 2 lS"])) + np.mean(np.abs(db["l2 = lS/2"])))
    longer = bool(np.mean(db["l1 = 2 lT, l2 = 2 lS"]) > np.mean(db["l1 = lT/2, l2 = lS/2"]))
    return [Claim("fig6-shank-matters-more", "Fig. 6", "changing the shank length matters more than the thigh",
                  "shank > thigh", f"mean |dB|: shank {shank:.2f}, thigh {thigh:.2f}", shank > thigh),
            Claim("fig6-longer-more-torque", "Fig. 6", "longer links require greater torque",
                  "longer > shorter", "yes" if longer else "no", longer)]


def fig9_claims(d: FigureData, cfg: StudyConfig) -> list[Claim]:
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
                         f" (mean over omega for N = 30 ... 160: {vals})", mono))
    u = [[_local_minima(d.curve(i, cfg.torque_metric, j)) for j in ("hip", "knee")] for i in range(n)]
    low = all(any(u[i]) for i in range(3))
    high = not any(u[-1])
    out.append(Claim("fig9-u-shape", "Fig. 9", "U-shaped torque for N = 30, 50, 80, not for N = 160",
                     "U for 30/50/80, none at 160",
                     "; ".join(f"{c.label}: {'U' if any(x) else '-'}" for c, x in zip(d.spec.cases, u)), low and high))
    valleys = []
    for i in range(3):
        iv = _valley(d.curve(i, cfg.torque_metric, "knee"))
        valleys.append(float(w[iv]) if iv is not None else float("nan"))
    above = all(v > d.markers[1] for v in valleys if not np.isnan(v)) and not all(np.isnan(valleys))
    out.append(Claim("fig9-knee-valley-above", "Fig. 9",
                     "the knee's torque valley lies above w_hat_2n (friction dominates inertia)",
                     f"> {d.markers[1]:.2f} rad/s",
                     ", ".join("-" if np.isnan(v) else f"{v:.2f}" for v in valleys) + " rad/s", above))
    return out


def general_claims(cfg: StudyConfig) -> list[Claim]:
    base: LegDesign = cfg.base
    f = {s: natural_frequencies(load_model(base.scaled(mass=s).without_inertia())) for s in (0.5, 1.0, 2.0)}
    spread = max(float(np.max(np.abs(f[s] - f[1.0]) / f[1.0])) for s in f)
    out = [Claim("mass-no-frequency-shift", "Discussion",
                 "mass alone does not move the natural frequency",
                 "unchanged", f"max relative change {spread:.1e}", spread < 1e-9)]
    ideal = natural_frequencies(load_model(base), armature=False)
    with_je = natural_frequencies(load_model(base), armature=True)
    out.append(Claim("je-lowers-resonance", "Fig. 9", "Je lowers the resonant frequencies below the ideal",
                     "lower", f"{with_je[0]:.2f}, {with_je[1]:.2f} vs {ideal[0]:.2f}, {ideal[1]:.2f} rad/s",
                     bool(np.all(with_je < ideal))))
    return out


CHECKS: dict[int, Callable[[FigureData, StudyConfig], list[Claim]]] = {
    4: fig4_claims, 5: fig5_claims, 6: fig6_claims, 7: fig7_claims, 8: fig8_claims, 9: fig9_claims,
    10: fig10_claims,
}


def claims_table(figures: dict[int, FigureData], cfg: StudyConfig) -> pd.DataFrame:
    """Every checked claim as a table (columns id, figure, claim, paper, ours, holds, fitted)."""
    rows: list[Claim] = []
    for num in sorted(CHECKS):
        if num in figures:
            rows.extend(CHECKS[num](figures[num], cfg))
    rows.extend(general_claims(cfg))
    return pd.DataFrame([c.__dict__ for c in rows])
