"""Figures of the free swing: the transparency map and a swing with its modes."""

from __future__ import annotations

from functools import partial
from typing import TYPE_CHECKING

import numpy as np

from exopin.exceptions import SimulationError
from exopin.leg.design import EXOROBOWALKER, LegDesign
from exopin.checks import check_number
from exopin.dynamics.forward import FreeSwing
from exopin.dynamics.linear import LinearModes
from exopin.plots import style

_check = partial(check_number, error=SimulationError)

if TYPE_CHECKING:
    import matplotlib.figure
    import pandas as pd

@style.styled()
def plot_transparency_map(table: pd.DataFrame, *, design: LegDesign | None = EXOROBOWALKER,
                          simulated: pd.DataFrame | None = None) -> matplotlib.figure.Figure:
    """The transparency map: damped natural frequency of each mode over (N, Je).

    Panels (a), (b): filled contours of ``omega_d`` of modes 1 and 2 (grey where the
    mode is overdamped and does not oscillate), the eq. 1 curve ``Je = J_rot N^2``
    and the standard design. Modes are numbered by undamped frequency; near
    ``Je ~ 0.27 kg m^2`` (standard masses and lengths) the two undamped modes veer
    and exchange shapes (hip-dominant and knee-dominant), and since the knee-dominant
    one is the more damped, the overdamped region jumps from mode 2 to mode 1 there. Panel (c): undamped ``omega_n`` vs Je (independent of N),
    with simulated points if ``simulated`` (a :func:`compare_designs` table) is given.
    Panel (d): the smallest hip release angle that moves the unpowered leg at all
    (static Coulomb friction ``tau_c(N)`` against gravity).
    """
    je = np.sort(table["je"].unique())
    nn = np.sort(table["ratio"].unique())
    t = table.set_index(["je", "ratio"]).sort_index()
    fig = style.new_figure(figsize=(11, 8.5))
    axes = fig.subplots(2, 2)
    # fixed margins, no layout pass: the gaps hold the colour bars' labels and the panel titles
    style.fixed_layout(fig, 2, 2, left=0.75, right=0.75, top=0.3, bottom=0.5, wgap=1.55, hgap=0.85)
    first_n = t.xs(nn[0], level="ratio")
    for i, axp in enumerate(axes[0]):
        Z = t[f"omega_d{i + 1}"].unstack("ratio").reindex(index=je, columns=nn).to_numpy(dtype=float)
        Zm = np.ma.masked_where(Z <= 0, Z)
        axp.set_facecolor("0.85")
        cs = axp.contourf(nn, je, Zm, levels=16, cmap="viridis")
        cl = axp.contour(nn, je, Zm, levels=cs.levels[::3], colors="k", linewidths=0.5)
        axp.clabel(cl, fmt="%.1f", fontsize=7)
        fig.colorbar(cs, ax=axp, label=f"mode {i + 1} damped frequency $\\omega_d$ [rad/s]")
        if "je_eq1" in table:
            eq1 = table.groupby("ratio")["je_eq1"].first().reindex(nn)
            ok = eq1.values <= je.max()
            axp.plot(nn[ok], eq1.values[ok], "w--", lw=1.5, label="eq. 1: $J_e = J_{rot} N^2$")
        gap = (first_n["omega_n2"] - first_n["omega_n1"]).to_numpy()
        j_veer = je[int(np.argmin(gap))]
        if 0 < j_veer < je.max():
            axp.axhline(j_veer, color="w", ls=":", lw=1, label=f"modes veer (Je = {j_veer:.2g})")
        if design is not None:
            axp.plot(design.hip.ratio, design.je[0], "r*", ms=12, label=design.name)
        axp.set_xlabel("gear ratio N (sets b(N), tau_c(N) of eq. 2)")
        axp.set_ylabel("reflected inertia $J_e$ [kg m$^2$]")
        axp.set_title(f"({'ab'[i]}) mode {i + 1} (by undamped frequency); grey: overdamped",
                      fontsize=10)
        axp.legend(loc="upper left", fontsize=8)
    ax3 = axes[1, 0]
    first = t.xs(nn[0], level="ratio")
    for i, ls in enumerate(("-", "--")):
        ax3.plot(je, first.loc[je, f"omega_n{i + 1}"], ls, color="k", lw=0.8,
                 label=f"mode {i + 1} undamped $\\omega_n$")
    show_n = (sorted(simulated["ratio"].unique()) if simulated is not None and "ratio" in simulated
              else [50.0, 100.0, 160.0])
    for c_i, n_show in enumerate(show_n):
        n_near = nn[np.argmin(np.abs(nn - n_show))]
        sub = t.xs(n_near, level="ratio")
        for i, ls in enumerate(("-", "--")):
            wd = sub.loc[je, f"omega_d{i + 1}"].to_numpy()
            ax3.plot(je, np.where(wd > 0, wd, np.nan), ls, color=f"C{c_i}",
                     label=f"N = {n_near:g}: $\\omega_d$ linearised" if i == 0 else None)
        if simulated is not None and len(simulated):
            sim = simulated[np.isclose(simulated["ratio"], n_show)]
            for i in (1, 2):
                si = sim[sim["mode"] == i]
                ax3.plot(si["je_hip"], si["omega_d_sim"], "o" if i == 1 else "s", mfc="none",
                         color=f"C{c_i}", label=f"N = {n_show:g}: simulated" if i == 1 else None)
    ax3.set_xlabel("reflected inertia $J_e$ [kg m$^2$]")
    ax3.set_ylabel("natural frequency [rad/s]")
    ax3.set_title("(c) solid: mode 1, dashed: mode 2; markers: free swing", fontsize=10)
    ax3.grid(alpha=0.3)
    ax3.legend(fontsize=7, ncol=2)
    ax4 = axes[1, 1]
    bk = table.groupby("ratio")["breakaway_deg"].first().reindex(nn)
    ax4.plot(nn, bk.values, "k-")
    ax4.set_xlabel("gear ratio N (hip raised, knee straight, released at rest)")
    ax4.set_ylabel("smallest hip release that moves the leg [deg]")
    ax4.set_title("(d) static Coulomb friction tau_c(N) against gravity", fontsize=10)
    ax4.grid(alpha=0.3)
    return fig


@style.styled()
def plot_swing(swing: FreeSwing, modes: LinearModes | None = None, *, title: str | None = None
               ) -> matplotlib.figure.Figure:
    """Time response of a free swing: angles, velocities, and the energy balance."""
    fig = style.new_figure(figsize=(9, 8))
    axes = fig.subplots(3, 1, sharex=True)
    style.fixed_layout(fig, 3, 1, left=0.85, right=0.15, top=0.6, bottom=0.5, hgap=0.15)  # no layout pass
    for i, n in enumerate(swing.joint_names):
        axes[0].plot(swing.t, np.degrees(swing.q[:, i]), label=n)
        axes[1].plot(swing.t, swing.qd[:, i], label=n)
        st = swing.stuck[:, i]
        if st.any():
            axes[0].fill_between(swing.t, 0, 1, where=st, transform=axes[0].get_xaxis_transform(),
                                 color=f"C{i}", alpha=0.12, lw=0, label=f"{n} stuck")
    axes[0].set_ylabel("angle [deg]")
    axes[1].set_ylabel("velocity [rad/s]")
    axes[2].plot(swing.t, swing.energy - swing.rest_energy, label="E (above hanging rest)")
    axes[2].plot(swing.t, swing.dissipated, label="dissipated W")
    axes[2].plot(swing.t, swing.energy + swing.dissipated - swing.rest_energy, "k:",
                 label=f"E + W (drift {swing.energy_drift():.1e})")
    axes[2].set_ylabel("energy [J]")
    axes[2].set_xlabel("time [s]")
    for a in axes:
        a.grid(alpha=0.3)
        a.legend(fontsize=8, loc="upper right")
    s = swing.settings
    fric = ", ".join(x for x, on in (("Coulomb", s.get("coulomb")), ("viscous", s.get("viscous"))) if on)
    head = title or f"Free swing of {swing.name}"
    sub = f"release {np.degrees(np.array(s.get('q0', [0, 0]))).round(2).tolist()} deg; friction: {fric or 'off'}"
    if modes is not None:
        sub += "; linearised omega_d = " + ", ".join(f"{w:.3g}" for w in modes.omega_d) + " rad/s"
    fig.suptitle(f"{head}\n{sub}", fontsize=10, y=1.0 - 0.08 / fig.get_figheight(), va="top")
    return fig


def plot_frequency_trends(table: pd.DataFrame) -> matplotlib.figure.Figure:
    """Simulated (markers) against linearised (lines) damped natural frequency of each mode
    over the factor R of each variable (the report's Figs. 5 and 7 trends; columns
    ``variable, R, omega_d<i>_lin, omega_d<i>_sim``): :func:`trends_plot`, drawn."""
    from exopin.plots import panels

    return panels.draw(trends_plot(table))


def trends_plot(table: pd.DataFrame):
    """:func:`plot_frequency_trends` as plain numbers (:class:`exopin.plots.panels.Plot`)."""
    from exopin.plots.panels import Line, Panel, Plot

    markers = {"Je": "o", "N = 100R": "d", "l_Thigh": "x", "l_Shank": "*", "l_Thigh and l_Shank": "s"}
    factors = tuple(sorted({float(r) for r in table["R"]}))
    ticks = (factors, tuple(f"{r:.3g}" for r in factors))  # the factors themselves, not powers of 2
    shown = []
    for i in range(2):
        lines = []
        for var, g in table.groupby("variable", sort=False):
            r = g["R"].to_numpy(dtype=float)
            lin_ = g[f"omega_d{i + 1}_lin"].to_numpy(dtype=float)
            lines.append(Line(r, np.where(lin_ > 0, lin_, np.nan), {"lw": 1, "color": "0.6"}, "-"))
            lines.append(Line(r, g[f"omega_d{i + 1}_sim"].to_numpy(dtype=float),
                              {"ls": "none", "label": var, "ms": 7}, markers[var]))
        shown.append(Panel(f"({'ab'[i]}) mode {i + 1}: markers simulated, lines linearised",
                           "factor R of the variable", f"mode {i + 1} damped natural frequency [rad/s]",
                           tuple(lines), title_kwargs={"fontsize": 10}, xscale=("log", {"base": 2}), xticks=ticks,
                           value_ticks=False, grid={"alpha": 0.3}, legend={"fontsize": 8, "loc": "upper right"}))
    return Plot((11, 4.2), 1, 2, tuple(shown), layout={"left": 0.6, "wgap": 0.7})
