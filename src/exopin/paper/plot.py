"""One plotter for every figure of the paper (PNG at :data:`PNG_DPI` and SVG, deterministic bytes).

The figure's title is the report's heading, so the plot carries none; the
cases' legend sits below the panels, where it covers no curve.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from exopin.plots import style
from exopin.plots.style import METRIC_LABELS, SAVE_METADATA

if TYPE_CHECKING:  # matplotlib is imported where a figure is drawn (a worker, not the main process)
    from matplotlib.figure import Figure

__all__ = ["LABELS", "JOINT_TITLES", "SAVE_METADATA", "draw", "figure_bytes"]

from exopin.paper.figures import FigureSpec
from exopin.paper.study import FigureData, StudyConfig

LABELS = METRIC_LABELS
"""Axis label of each metric (:data:`exopin.plots.style.METRIC_LABELS`)."""
JOINT_TITLES = {"hip": "hip", "knee": "knee"}
PNG_DPI = 160
"""Resolution of the report's PNG figures [dpi]."""
FIG7_REFERENCE_BAND = 0.05
"""Fig. 7's length curves leave out factors with |R - 1| <= this: at R = 1 the case is the dB
reference itself (0 dB at every frequency), so its "frequency of minimum" is not defined."""
LENGTH_VARIABLES = ("l_Thigh", "l_Shank", "l_Thigh and l_Shank")
OMEGA_LABEL = "\u03c9 [rad/s]"
"""The frequency axis label. It and :data:`MARKER_SYMBOLS` are plain text in the font's own
Greek letters, combining hat and subscripts, not mathtext: mathtext parses and lays out each
label glyph by glyph at each resolution, a sixth of the time a figure took to draw."""
MARKER_SYMBOLS = ("\u03c9\u0302\u2081\u2099", "\u03c9\u0302\u2082\u2099")
"""The markers' symbols in the legends: omega-hat 1n (hip) and 2n (knee) of the paper."""
LEGEND_ROW_INCHES = 0.2
"""Height of one row of the figure legend below the panels [in]."""


def _agg_figure(**kwargs) -> Figure:
    """A figure outside pyplot (:func:`exopin.plots.style.new_figure`) on its own Agg canvas:
    its layout pass and its PNG share one renderer (and its text-metrics cache) instead of a
    throw-away draw to find a renderer; the bytes are the same."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = style.new_figure(**kwargs)
    FigureCanvasAgg(fig)
    return fig


def draw(data: FigureData, config: StudyConfig) -> Figure:
    """Draw a figure in the paper's panel layout."""
    spec: FigureSpec = data.spec
    with style.context():
        if spec.kind == "minfreq":
            return _draw_minfreq(data)
        rows = len(spec.panels) // 2
        # a Figure outside pyplot: no backend is chosen or switched (a notebook keeps its own)
        fig = _agg_figure(figsize=(10, 3.3 * rows + 0.6))
        axes = fig.subplots(rows, 2, squeeze=False)
        w = data.result.omegas
        for ax, panel in zip(axes.flat, spec.panels):
            metric = config.metric_of(panel.quantity)
            for i, case in enumerate(spec.cases):
                ax.plot(w, data.curve(i, metric, panel.joint), color=case.color, lw=1.6, label=case.label)
            jm = 0 if panel.joint == "hip" else 1
            sym = MARKER_SYMBOLS[jm]
            ax.axvline(data.markers[jm], color="0.35", ls="--", lw=1.0,
                       label=f"{sym} = {data.markers[jm]:.2f} rad/s")
            ax.set_xlabel(OMEGA_LABEL)
            ax.set_ylabel(LABELS[metric])
            ax.set_title(f"({panel.letter}) {JOINT_TITLES[panel.joint]}", loc="left")
            ax.set_xlim(w[0], w[-1])
            style.value_ticks(ax.yaxis)
            if panel.quantity == "db":
                ax.axhline(0.0, color="0.6", lw=0.8)
        # one legend for the figure, below the panels: the cases, then both markers
        handles, labels = axes.flat[0].get_legend_handles_labels()
        h2, l2 = axes.flat[1].get_legend_handles_labels()
        handles, labels = handles + h2[-1:], labels + l2[-1:]
        ncol = min(len(labels), 4)
        legend_rows = -(-len(labels) // ncol)
        fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=8, frameon=False)
        style.fixed_layout(fig, rows, 2, bottom=0.55 + LEGEND_ROW_INCHES * legend_rows)
        return fig


def _draw_minfreq(data: FigureData) -> Figure:
    spec = data.spec
    fig = _agg_figure(figsize=(10, 4.0))
    axes = fig.subplots(1, 2)
    r = np.asarray(spec.factors)
    near_reference = np.abs(r - 1.0) <= FIG7_REFERENCE_BAND
    for j, (ax, joint) in enumerate(zip(axes, ("hip", "knee"))):
        for case in spec.cases:
            y = data.minfreq[case.label][:, j].copy()
            if case.label in LENGTH_VARIABLES:
                y[near_reference] = np.nan  # the reference itself: 0 dB everywhere, no minimum
            if np.all(np.isnan(y)):
                continue  # no minimum in the band: not shown (the paper omits N on the hip)
            # NaN breaks the line: a left-out point is a gap, not a straight line across it
            ax.plot(r, y, ls="-", lw=0.8, marker=case.marker, color=case.color, label=case.label)
        sym = MARKER_SYMBOLS[j]
        ax.axhline(data.markers[j], color="0.35", ls="--", lw=1.0, label=f"{sym} = {data.markers[j]:.2f} rad/s")
        ax.set_xlabel("factor R")
        ax.set_ylabel("\u03c9 of minimum magnitude torque [rad/s]")
        ax.set_title(f"({'ab'[j]}) {joint}", loc="left")
        style.value_ticks(ax.yaxis)
        ax.legend(fontsize=7.5, loc="upper right")  # not "best": its search costs more than the plot
    style.fixed_layout(fig, 1, 2)
    return fig


def render(data: FigureData, config: StudyConfig) -> tuple[bytes, bytes]:
    """Draw a figure once and render it to ``(png, svg)`` bytes (what a worker of
    :func:`render_pool` returns; the same bytes in any process)."""
    fig = draw(data, config)
    return figure_bytes(fig, "png"), figure_bytes(fig, "svg")


def warm_up() -> None:
    """Import matplotlib's Agg backend and load the figures' font (what
    :func:`render` needs first): what a worker of ``reproduce`` does as it starts, while the
    main process computes the study."""
    with style.context():
        fig = _agg_figure(figsize=(1, 1))
        fig.text(0.5, 0.5, OMEGA_LABEL + " 0")
        fig.canvas.draw()


def figure_bytes(fig: Figure, fmt: str) -> bytes:
    """Render to PNG (at :data:`PNG_DPI`) or SVG bytes with fixed metadata (:func:`exopin.plots.style.figure_bytes`)."""
    return style.figure_bytes(fig, fmt, dpi=PNG_DPI if fmt == "png" else None)
