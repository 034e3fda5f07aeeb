"""One plotter for every figure of the paper (PNG and SVG, deterministic bytes)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from exopin.plots import style
from exopin.plots.style import METRIC_LABELS, SAVE_METADATA

__all__ = ["LABELS", "JOINT_TITLES", "SAVE_METADATA", "draw", "figure_bytes"]

from exopin.paper.figures import FigureSpec
from exopin.paper.study import FigureData, StudyConfig

LABELS = METRIC_LABELS
"""Axis label of each metric (:data:`exopin.plots.style.METRIC_LABELS`)."""
JOINT_TITLES = {"hip": "hip", "knee": "knee"}


def draw(data: FigureData, config: StudyConfig) -> Figure:
    """Draw a figure in the paper's panel layout."""
    spec: FigureSpec = data.spec
    with style.context():
        if spec.kind == "minfreq":
            return _draw_minfreq(data)
        rows = len(spec.panels) // 2
        # a Figure outside pyplot: no backend is chosen or switched (a notebook keeps its own)
        fig = style.new_figure(figsize=(10, 3.3 * rows + 0.6))
        axes = fig.subplots(rows, 2, squeeze=False)
        w = data.result.omegas
        for ax, panel in zip(axes.flat, spec.panels):
            metric = config.metric_of(panel.quantity)
            for i, case in enumerate(spec.cases):
                ax.plot(w, data.curve(i, metric, panel.joint), color=case.color, lw=1.6, label=case.label)
            jm = 0 if panel.joint == "hip" else 1
            sym = r"$\hat\omega_{1n}$" if jm == 0 else r"$\hat\omega_{2n}$"
            ax.axvline(data.markers[jm], color="0.35", ls="--", lw=1.0,
                       label=f"{sym} = {data.markers[jm]:.2f} rad/s")
            ax.set_xlabel(r"$\omega$ [rad/s]")
            ax.set_ylabel(LABELS[metric])
            ax.set_title(f"({panel.letter}) {JOINT_TITLES[panel.joint]}", loc="left")
            ax.set_xlim(w[0], w[-1])
            if panel.quantity == "db":
                ax.axhline(0.0, color="0.6", lw=0.8)
        axes.flat[0].legend(fontsize=7.5, loc="best")
        if len(spec.panels) > 2:
            axes.flat[1].legend(fontsize=7.5, loc="best")
        fig.suptitle(f"Fig. {spec.number}. {spec.title}", fontsize=11)
        fig.tight_layout()
        return fig


def _draw_minfreq(data: FigureData) -> Figure:
    spec = data.spec
    fig = style.new_figure(figsize=(10, 4.0))
    axes = fig.subplots(1, 2)
    r = np.asarray(spec.factors)
    for j, (ax, joint) in enumerate(zip(axes, ("hip", "knee"))):
        for case in spec.cases:
            y = data.minfreq[case.label][:, j]
            if np.all(np.isnan(y)):
                continue  # no minimum in the band: not shown (the paper omits N on the hip)
            ax.plot(r, y, ls="-", lw=0.8, marker=case.marker, color=case.color, label=case.label)
        sym = r"$\hat\omega_{1n}$" if j == 0 else r"$\hat\omega_{2n}$"
        ax.axhline(data.markers[j], color="0.35", ls="--", lw=1.0, label=f"{sym} = {data.markers[j]:.2f} rad/s")
        ax.set_xlabel("factor R")
        ax.set_ylabel(r"$\omega$ of minimum magnitude torque [rad/s]")
        ax.set_title(f"({'ab'[j]}) {joint}", loc="left")
        ax.legend(fontsize=7.5)
    fig.suptitle(f"Fig. {spec.number}. {spec.title}", fontsize=11)
    fig.tight_layout()
    return fig


def figure_bytes(fig: Figure, fmt: str) -> bytes:
    """Render to PNG or SVG bytes with fixed metadata (:func:`exopin.plots.style.figure_bytes`)."""
    return style.figure_bytes(fig, fmt)
