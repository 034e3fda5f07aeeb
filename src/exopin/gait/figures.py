"""Figures along the gait cycle: angles with the data's SD band, torques per kind and joint, power,
the stance/swing boundary; and a design sweep (peak / RMS torque and work per stride)."""

from __future__ import annotations

import numpy as np

from exopin.gait.torques import KINDS
from exopin.plots.style import figure_bytes, fixed_layout, new_figure, styled

KIND_LABEL = {"interaction": "interaction (exo alone)", "air": "in air (exo + passive leg)",
              "walking": "walking (approx.: exo + assist x moment)"}


def png(fig) -> bytes:
    """PNG bytes in exopin's one style, without time stamps (deterministic)."""
    return figure_bytes(fig, "png", dpi=90)


def _figure(rows: int, cols: int, w: float = 4.0, h: float = 2.6):
    """A ``rows x cols`` figure laid out by fixed margins (room for the suptitle above the panels):
    no layout pass at draw time (:func:`exopin.plots.style.fixed_layout`)."""
    fig = new_figure(figsize=(w * cols, h * rows), dpi=90)
    fixed_layout(fig, rows, cols, left=0.7, right=0.12, top=0.55, bottom=0.45, wgap=0.8, hgap=0.85)
    return fig


def _foot_off(ax, foot_off, first: bool) -> None:
    if foot_off is not None:
        ax.axvline(100 * foot_off, color="0.4", ls=":", lw=1.0, label="foot off (stance | swing)" if first else None)


@styled()
def angles_figure(results, title: str = ""):
    """One panel per joint: the fitted angle [deg] per stride, the fitted samples and their SD band."""
    joints = results[0].trajectory.joints
    fig = _figure(1, len(joints))
    axes = fig.subplots(1, len(joints), squeeze=False)[0]
    for i, j in enumerate(joints):
        ax = axes[i]
        for k, r in enumerate(results):
            tr = r.trajectory
            x = np.linspace(0, 1, 201)
            line, = ax.plot(100 * x, tr.angles_deg(x)[:, i], lw=1.5, label=r.speed)
            c = line.get_color()
            ax.plot(100 * tr.cycle, tr.data_deg[:, i], ".", ms=3, color=c)
            if tr.sd_deg is not None:
                ax.fill_between(100 * tr.cycle, tr.data_deg[:, i] - tr.sd_deg[:, i], tr.data_deg[:, i] + tr.sd_deg[:, i],
                                color=c, alpha=0.15, lw=0)
            _foot_off(ax, tr.foot_off, k == 0 and i == 0)
        ref = " (to the vertical)" if (j == "hip" and results[0].trajectory.hip_reference == "vertical") else ""
        ax.set_title(f"{j}{ref}", fontsize=10)
        ax.set_xlabel("gait cycle [%]")
        ax.set_ylabel("angle [deg]")
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=7, loc="best")
    fig.suptitle(title or "joint angles: fit (line), data (dots) and +-1 SD band", fontsize=10)
    return fig


@styled()
def _kind_grid(results, quantity: str, unit: str, title: str):
    joints = results[0].joints
    fig = _figure(len(joints), len(KINDS))
    axes = fig.subplots(len(joints), len(KINDS), squeeze=False)
    for i, j in enumerate(joints):
        for c, kind in enumerate(KINDS):
            ax = axes[i][c]
            for k, r in enumerate(results):
                y = r.tau[kind][:, i] if quantity == "torque" else r.power(kind)[:, i]
                ax.plot(100 * r.cycle, y, lw=1.4, label=r.speed)
                _foot_off(ax, r.trajectory.foot_off, k == 0 and i == 0 and c == 0)
            ax.axhline(0.0, color="k", lw=0.5)
            ax.set_title(f"{j}: {KIND_LABEL[kind]}", fontsize=9)
            ax.set_xlabel("gait cycle [%]")
            ax.set_ylabel(f"{quantity} [{unit}]")
            ax.grid(True, alpha=0.3)
    axes[0][0].legend(fontsize=7, loc="best")
    fig.suptitle(title, fontsize=10)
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
    axes = fig.subplots(1, len(metrics), squeeze=False)[0]
    for a, (m, label) in zip(axes, metrics):
        for (joint, kind), g in table.groupby(["joint", "kind"], sort=False):
            if kind == "air":
                continue
            a.plot(g["value"], g[m], marker="o", ms=3, ls="-" if kind == "walking" else "--",
                   label=f"{joint} {kind}")
        a.set_xlabel(param)
        a.set_ylabel(label)
        a.grid(True, alpha=0.3)
    axes[0].legend(fontsize=7, loc="best")
    fig.suptitle(f"design sweep: {param}", fontsize=10)
    return fig
