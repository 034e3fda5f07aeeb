"""The paper's figures as data: their cases (designs) and panels.

Every figure of Andrade & Bonato (2021), Section III, is a :class:`FigureSpec`
built from a base design (default the standard ExoRoboWalker), so changing
an assumption (e.g. the masses) changes every figure consistently. One
plotter (:mod:`exopin.paper.plot`) draws them all.

The magnitude torque of every figure divides by the *base* design's ideal
pendulum (Je = 0, no friction, standard masses and lengths): with each case's
own ideal pendulum as reference, Fig. 6 and the length curves of Fig. 7 would
be identically 0 dB, and Fig. 8 would show lighter actuators with the larger
magnitude torque, contrary to the paper's text. See docs/conventions.md and the report.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from exopin.leg.design import EXOROBOWALKER, LegDesign

# MATLAB's default colour order, which the paper's figures use
BLUE, RED, YELLOW, PURPLE, GREEN, CYAN, DARKRED = (
    "#0072BD", "#D95319", "#EDB120", "#7E2F8E", "#77AC30", "#4DBEEE", "#A2142F")


@dataclass(frozen=True)
class Case:
    """One curve of a figure: a label, a design and a colour."""

    label: str
    design: LegDesign
    color: str = BLUE
    marker: str = ""


@dataclass(frozen=True)
class Panel:
    """One panel: a quantity (``db``, ``torque`` or ``power``) at a joint."""

    letter: str
    quantity: str
    joint: str


DB_PANELS = (Panel("a", "db", "hip"), Panel("b", "db", "knee"))
SIX_PANELS = (Panel("a", "db", "hip"), Panel("b", "db", "knee"), Panel("c", "torque", "hip"),
              Panel("d", "torque", "knee"), Panel("e", "power", "hip"), Panel("f", "power", "knee"))


@dataclass(frozen=True)
class FigureSpec:
    """A figure of the paper.

    Attributes:
        number: the paper's figure number.
        title: short title.
        caption: the paper's caption (abridged).
        cases: the curves (for ``kind="curves"``) or the varied quantities (``"minfreq"``).
        panels: the panels in the paper's layout.
        kind: ``"curves"`` (metric vs omega) or ``"minfreq"`` (Fig. 7: frequency of
            minimum magnitude torque vs the factor R).
        factors: the factors R of a ``"minfreq"`` figure, per case.
    """

    number: int
    title: str
    caption: str
    cases: tuple[Case, ...]
    panels: tuple[Panel, ...] = DB_PANELS
    kind: str = "curves"
    factors: tuple[float, ...] = ()
    variants: dict[str, tuple[LegDesign, ...]] = field(default_factory=dict)

    @property
    def key(self) -> str:
        """File stem, e.g. ``fig4``."""
        return f"fig{self.number}"


FIG4_RATIOS = (30, 50, 80, 100, 130, 160)
FIG9_RATIOS = (30, 50, 80, 100, 160)
FIG7_FACTORS = tuple(float(x) for x in np.round(np.geomspace(0.3, 2.0, 15), 6))
"""Factors R of Fig. 7: 0.3 ... 2, so that N = 100R spans the paper's ratios 30 ... 200."""


def fig4(base: LegDesign = EXOROBOWALKER) -> FigureSpec:
    """Fig. 4: friction alone, N = 30...160, Je = 0."""
    colors = (BLUE, RED, YELLOW, PURPLE, GREEN, CYAN)
    cases = tuple(Case(f"N = {n}", base.with_ratio(n).without_inertia().renamed(f"fig4_N{n}"), c)
                  for n, c in zip(FIG4_RATIOS, colors))
    return FigureSpec(4, "Isolated effect of friction (N)",
                      "Isolated effect of the actuator friction as a function of the motor-reducer "
                      "transmission ratio on the magnitude torque (dB); Je1 = Je2 = 0.", cases)


def fig5(base: LegDesign = EXOROBOWALKER) -> FigureSpec:
    """Fig. 5: Je x0.5 / x1 / x2, no friction."""
    nf = base.without_friction()
    cases = (Case("Je/2", nf.scaled(inertia=0.5).renamed("fig5_Je_half"), BLUE),
             Case("Je", nf.renamed("fig5_Je"), RED),
             Case("2 Je", nf.scaled(inertia=2.0).renamed("fig5_Je_double"), YELLOW))
    return FigureSpec(5, "Isolated effect of the apparent inertia (Je)",
                      "Isolated effect of the joint apparent inertia (Je) on the magnitude torque "
                      "(dB); tau_f = 0.", cases)


def fig6(base: LegDesign = EXOROBOWALKER) -> FigureSpec:
    """Fig. 6: the six link-length cases, no friction, Je = 0."""
    b = base.ideal()
    cases = (Case("l1 = lT/2", b.scaled(thigh=0.5).renamed("fig6_thigh_half"), BLUE),
             Case("l1 = 2 lT", b.scaled(thigh=2.0).renamed("fig6_thigh_double"), RED),
             Case("l2 = lS/2", b.scaled(shank=0.5).renamed("fig6_shank_half"), YELLOW),
             Case("l2 = 2 lS", b.scaled(shank=2.0).renamed("fig6_shank_double"), PURPLE),
             Case("l1 = lT/2, l2 = lS/2", b.scaled(length=0.5).renamed("fig6_both_half"), GREEN),
             Case("l1 = 2 lT, l2 = 2 lS", b.scaled(length=2.0).renamed("fig6_both_double"), CYAN))
    return FigureSpec(6, "Isolated effect of the link lengths",
                      "Isolated effect of the exoskeleton's link length on the magnitude torque (dB); "
                      "tau_f = 0, Je1 = Je2 = 0.", cases)


def fig7(base: LegDesign = EXOROBOWALKER, factors: tuple[float, ...] = FIG7_FACTORS) -> FigureSpec:
    """Fig. 7: frequency of minimum magnitude torque vs the factor R of each variable."""
    nf, ideal = base.without_friction(), base.ideal()
    variants = {
        "Je": tuple(nf.scaled(inertia=r).renamed(f"fig7_Je_R{r:g}") for r in factors),
        "N = 100R": tuple(base.with_ratio(100 * r).without_inertia().renamed(f"fig7_N_R{r:g}")
                          for r in factors),
        "l_Thigh": tuple(ideal.scaled(thigh=r).renamed(f"fig7_thigh_R{r:g}") for r in factors),
        "l_Shank": tuple(ideal.scaled(shank=r).renamed(f"fig7_shank_R{r:g}") for r in factors),
        "l_Thigh and l_Shank": tuple(ideal.scaled(length=r).renamed(f"fig7_both_R{r:g}") for r in factors),
    }
    style = {"Je": (BLUE, "o"), "N = 100R": (RED, "d"), "l_Thigh": ("#FF00FF", "x"),
             "l_Shank": ("#000000", "*"), "l_Thigh and l_Shank": (GREEN, "s")}
    cases = tuple(Case(k, v[0], style[k][0], style[k][1]) for k, v in variants.items())
    return FigureSpec(7, "Frequency of minimum magnitude torque",
                      "Variation in oscillation frequency for the minimum value of joint torque as a "
                      "function of the isolated effects of apparent inertia (Je), friction due to "
                      "gearhead ratio (N = 100R) and links length (l1, l2); (a) hip, (b) knee.",
                      cases, kind="minfreq", factors=tuple(factors), variants=variants)


def fig8(base: LegDesign = EXOROBOWALKER) -> FigureSpec:
    """Fig. 8: masses x0.5 / x1 / x2 at N = 160 and standard Je."""
    cases = (Case("m/2", base.scaled(mass=0.5).renamed("fig8_mass_half"), BLUE),
             Case("m (standard)", base.renamed("fig8_mass_standard"), RED),
             Case("2m", base.scaled(mass=2.0).renamed("fig8_mass_double"), YELLOW))
    return FigureSpec(8, "Effect of the actuator mass",
                      "The effect of the actuator's mass on the driving torques and mechanical power; "
                      "N = 160 and Je = Je_joint are kept.", cases, SIX_PANELS)


def fig9(base: LegDesign = EXOROBOWALKER) -> FigureSpec:
    """Fig. 9: N = 30, 50, 80, 100, 160 with Je(N) and friction(N)."""
    colors = (BLUE, RED, YELLOW, PURPLE, GREEN)
    cases = tuple(Case(f"N = {n}", base.with_ratio(n).renamed(f"fig9_N{n}"), c)
                  for n, c in zip(FIG9_RATIOS, colors))
    return FigureSpec(9, "Combined effect of the transmission ratio",
                      "Combined effect of friction and apparent inertia due to the motor-reducer "
                      "transmission ratio; masses kept at m_Knee and m_Ankle.", cases, SIX_PANELS)


FIG10_ACTUATORS = (("light", 0.5, 200, BLUE), ("standard", 1.0, 100, RED), ("heavy", 2.0, 50, YELLOW))
"""The three actuators of Fig. 10 (the paper, Sec. III-B): (name, scale of m and Je, N, colour).
The one definition the report, the notebooks and :func:`fig10_cases` use."""


def fig10_cases(base: LegDesign = EXOROBOWALKER) -> tuple[Case, ...]:
    """Fig. 10's designs: m and Je scaled by k (Je kept from ``base``, not eq. 1) at ratio N,
    for (k, N) = (1/2, 200), (1, 100), (2, 50); named ``fig10_<name>_N<N>``."""
    out = []
    for name, k, n, color in FIG10_ACTUATORS:
        d = base.with_ratio(n, keep_inertia=True)
        if k != 1.0:
            d = d.scaled(mass=k, inertia=k)
        sym = {0.5: "m/2, Je/2", 1.0: "m, Je", 2.0: "2m, 2Je"}.get(k, f"{k:g}m, {k:g}Je")
        out.append(Case(f"{sym}, N = {n}", d.renamed(f"fig10_{name}_N{n}"), color))
    return tuple(out)


def fig10(base: LegDesign = EXOROBOWALKER) -> FigureSpec:
    """Fig. 10: (m/2, Je/2, N = 200), (m, Je, N = 100), (2m, 2Je, N = 50) (:data:`FIG10_ACTUATORS`)."""
    cases = fig10_cases(base)
    return FigureSpec(10, "Combined effect of mass, inertia and friction",
                      "Combined effect of mass, apparent inertia and friction on the driving torques "
                      "and mechanical power.", cases, SIX_PANELS)


FIGURES = (fig4, fig5, fig6, fig7, fig8, fig9, fig10)
"""Builders of the paper's Figs. 4-10, each ``builder(base) -> FigureSpec``."""


def all_figures(base: LegDesign = EXOROBOWALKER) -> tuple[FigureSpec, ...]:
    """The seven figures for a base design."""
    return tuple(f(base) for f in FIGURES)


def study_designs(base: LegDesign = EXOROBOWALKER) -> list[LegDesign]:
    """Every design the study evaluates (for benchmarks)."""
    out: list[LegDesign] = []
    for spec in all_figures(base):
        if spec.kind == "minfreq":
            for ds in spec.variants.values():
                out.extend(ds)
        else:
            out.extend(c.design for c in spec.cases)
    return out
