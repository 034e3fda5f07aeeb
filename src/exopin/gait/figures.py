"""Figures along the gait cycle: angles with the data's SD band, torques per kind and joint, power,
the stance/swing boundary; and a design sweep (peak / RMS torque and work per stride).

The panels of a figure share what they have in common, so that each text is drawn once: every
panel along the cycle shares the x axis (0...100 % of the cycle); in the torque and power grids the
panels of one joint share the y axis (one unit, one scale across the kinds), the kind heads its
column and the joint labels its row, and only the outer panels carry tick labels; one legend per
figure sits under the title, outside the data (no search for a free corner).
"""

from __future__ import annotations

import numpy as np

from exopin.gait.torques import KINDS
from exopin.plots.style import figure_bytes, fixed_layout, new_figure, styled, value_ticks

KIND_LABEL = {"interaction": "interaction (exo alone)", "air": "in air (exo + passive leg)",
              "walking": "walking (approx.: exo + assist x moment)"}
CYCLE_TICKS = (0, 25, 50, 75, 100)
"""Ticks of the gait-cycle axis [%]: foot contact, the quarters, the next contact."""
LEGEND_ROOM = 0.3
"""Height [in] of the one-row legend between the figure's title and the panels."""


def png(fig) -> bytes:
    """PNG bytes in exopin's one style, without time stamps (deterministic)."""
    return figure_bytes(fig, "png", dpi=90)


def _figure(rows: int, cols: int, w: float = 4.0, h: float = 2.6, *, wgap: float = 0.8, hgap: float = 0.85):
    """A ``rows x cols`` figure laid out by fixed margins (room for the suptitle and the legend above
    the panels): no layout pass at draw time (:func:`exopin.plots.style.fixed_layout`); ``wgap`` /
    ``hgap``: the gaps between panels [in] (smaller where the inner panels carry no tick labels)."""
    fig = new_figure(figsize=(w * cols, h * rows + LEGEND_ROOM), dpi=90)
    fixed_layout(fig, rows, cols, left=0.7, right=0.12, top=0.55 + LEGEND_ROOM, bottom=0.45, wgap=wgap, hgap=hgap)
    return fig


def _head(fig, ax, title: str) -> None:
    """The figure's title and, under it in one row, the legend of ``ax``'s labelled artists; value axes
    ticked by :func:`exopin.plots.style.value_ticks`."""
    height = fig.get_figheight()
    fig.suptitle(title, fontsize=10, y=1.0 - 0.1 / height, va="top")
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="center", ncols=max(len(labels), 1), fontsize=7, frameon=False,
               bbox_to_anchor=(0.5, 1.0 - (0.3 + LEGEND_ROOM / 2) / height))
    for a in fig.axes:
        value_ticks(a.yaxis)


def _foot_off(ax, results, label: bool) -> None:
    """One dotted vertical line per distinct foot-off instant of ``results`` [% of the cycle], drawn as
    one artist; labelled for the legend if ``label``."""
    offs = sorted({100 * r.trajectory.foot_off for r in results if r.trajectory.foot_off is not None})
    if offs:
        ax.vlines(offs, 0.0, 1.0, transform=ax.get_xaxis_transform(), colors="0.4", linestyles=":", lw=1.0,
                  label="foot off (stance | swing)" if label else None)


def _cycle_axis(ax) -> None:
    """The gait-cycle x axis: 0...100 % with :data:`CYCLE_TICKS`."""
    ax.set_xticks(CYCLE_TICKS)
    ax.set_xlim(-5, 105)


@styled()
def angles_figure(results, title: str = ""):
    """One panel per joint: the fitted angle [deg] per stride, the fitted samples and their SD band."""
    joints = results[0].trajectory.joints
    fig = _figure(1, len(joints), wgap=0.65)
    axes = fig.subplots(1, len(joints), squeeze=False, sharex=True)[0]
    x = np.linspace(0, 1, 201)
    for i, j in enumerate(joints):
        ax = axes[i]
        for r in results:
            tr = r.trajectory
            line, = ax.plot(100 * x, tr.angles_deg(x)[:, i], lw=1.5, label=r.speed)
            c = line.get_color()
            ax.plot(100 * tr.cycle, tr.data_deg[:, i], ".", ms=3, color=c)
            if tr.sd_deg is not None:
                ax.fill_between(100 * tr.cycle, tr.data_deg[:, i] - tr.sd_deg[:, i], tr.data_deg[:, i] + tr.sd_deg[:, i],
                                color=c, alpha=0.15, lw=0)
        _foot_off(ax, results, i == 0)
        ref = " (to the vertical)" if (j == "hip" and results[0].trajectory.hip_reference == "vertical") else ""
        ax.set_title(f"{j}{ref}", fontsize=10)
        ax.set_xlabel("gait cycle [%]")
    _cycle_axis(axes[0])
    axes[0].set_ylabel("angle [deg]")
    _head(fig, axes[0], title or "joint angles: fit (line), data (dots) and +-1 SD band")
    return fig


@styled()
def _kind_grid(results, quantity: str, unit: str, title: str):
    """Rows: joints; columns: :data:`KINDS`; ``quantity`` (``"torque"`` or ``"power"``) along the cycle, one
    line per stride; the x axis shared by all panels, the y axis by the panels of a row (a joint)."""
    joints = results[0].joints
    fig = _figure(len(joints), len(KINDS), h=2.3, wgap=0.25, hgap=0.2)
    axes = fig.subplots(len(joints), len(KINDS), squeeze=False, sharex=True, sharey="row")
    for i, j in enumerate(joints):
        for c, kind in enumerate(KINDS):
            ax = axes[i][c]
            for r in results:
                y = r.tau[kind][:, i] if quantity == "torque" else r.power(kind)[:, i]
                ax.plot(100 * r.cycle, y, lw=1.4, label=r.speed)
            _foot_off(ax, results, i == 0 and c == 0)
            ax.axhline(0.0, color="k", lw=0.5)
        axes[i][0].set_ylabel(f"{j} {quantity} [{unit}]")
    for c, kind in enumerate(KINDS):
        axes[0][c].set_title(KIND_LABEL[kind], fontsize=9)
        axes[-1][c].set_xlabel("gait cycle [%]")
    _cycle_axis(axes[0][0])
    for ax in axes.flat:
        ax.label_outer()
    _head(fig, axes[0][0], title)
    return fig


def torques_figure(results):
    """Rows: joints; columns: interaction, in-air and walking torque [N m] along the cycle."""
    return _kind_grid(results, "torque", "N m", "joint torques along the gait cycle (positive: flexion / dorsiflexion)")


def power_figure(results):
    """Rows: joints; columns: the power [W] of each torque kind along the cycle."""
    return _kind_grid(results, "power", "W", "joint power P = tau qd along the gait cycle (positive: the device "
                                             "does work on the leg)")


@styled()
def vary_figure(table, param: str):
    """Peak and RMS torque and work per stride [J] against a design parameter, per joint and kind."""
    metrics = (("torque_peak", "peak |torque| [N m]"), ("torque_rms", "RMS torque [N m]"),
               ("work_positive", "positive work per stride [J]"), ("work_negative", "negative work per stride [J]"))
    fig = _figure(1, len(metrics), 3.6, 3.0)
    axes = fig.subplots(1, len(metrics), squeeze=False, sharex=True)[0]
    groups = [(joint, kind, g) for (joint, kind), g in table.groupby(["joint", "kind"], sort=False) if kind != "air"]
    for a, (m, label) in zip(axes, metrics):
        for joint, kind, g in groups:
            a.plot(g["value"].to_numpy(), g[m].to_numpy(), marker="o", ms=3, ls="-" if kind == "walking" else "--",
                   label=f"{joint} {kind}")
        a.set_xlabel(param)
        a.set_ylabel(label)
    _head(fig, axes[0], f"design sweep: {param}")
    return fig
