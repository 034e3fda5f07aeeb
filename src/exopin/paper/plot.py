"""One plotter for every figure of the paper (PNG at :data:`PNG_DPI` and SVG, deterministic bytes).

The figure's title is the report's heading, so the plot carries none; the
cases' legend sits below the panels, where it covers no curve.
"""

from __future__ import annotations

import io

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from exopin.paper.figures import FigureSpec
from exopin.paper.study import FigureData, StudyConfig

LABELS = {
    "magnitude_db": "Magnitude torque [dB]",
    "torque_rms": "Joint torque, RMS [N m]",
    "torque_peak": "Joint torque, peak |tau| [N m]",
    "torque_p2p": "Joint torque, peak-to-peak [N m]",
    "power_rms": "Mechanical power, RMS [W]",
    "power_peak": "Mechanical power, peak |P| [W]",
    "power_mean_abs": "Mechanical power, mean |P| [W]",
    "power_mean": "Mechanical power, mean P [W]",
}
JOINT_TITLES = {"hip": "hip", "knee": "knee"}
SAVE_METADATA = {"png": {"Software": None}, "svg": {"Date": None, "Creator": None}}
PNG_DPI = 160
"""Resolution of the PNG figures [dpi]."""
FIG7_REFERENCE_BAND = 0.05
"""Fig. 7's length curves leave out factors with |R - 1| <= this: at R = 1 the case is the dB
reference itself (0 dB at every frequency), so its "frequency of minimum" is not defined."""
LENGTH_VARIABLES = ("l_Thigh", "l_Shank", "l_Thigh and l_Shank")


def _style() -> dict:
    return {"svg.hashsalt": "exopin", "figure.dpi": 100, "font.size": 9, "axes.grid": True,
            "grid.alpha": 0.3, "svg.fonttype": "none"}


def draw(data: FigureData, config: StudyConfig) -> plt.Figure:
    """Draw a figure in the paper's panel layout."""
    spec: FigureSpec = data.spec
    with plt.rc_context(_style()):
        if spec.kind == "minfreq":
            return _draw_minfreq(data)
        rows = len(spec.panels) // 2
        # a Figure outside pyplot: no backend is chosen or switched (a notebook keeps its own)
        fig = Figure(figsize=(10, 3.3 * rows + 0.6))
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
        # one legend for the figure, below the panels: the cases, then both markers
        handles, labels = axes.flat[0].get_legend_handles_labels()
        h2, l2 = axes.flat[1].get_legend_handles_labels()
        handles, labels = handles + h2[-1:], labels + l2[-1:]
        ncol = min(len(labels), 4)
        legend_rows = -(-len(labels) // ncol)
        fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=8, frameon=False)
        fig.tight_layout(rect=(0, 0.045 * legend_rows / rows + 0.02, 1, 1))
        return fig


def _draw_minfreq(data: FigureData) -> plt.Figure:
    spec = data.spec
    fig = Figure(figsize=(10, 4.0))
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
            keep = ~np.isnan(y)
            ax.plot(r[keep], y[keep], ls="-", lw=0.8, marker=case.marker, color=case.color, label=case.label)
        sym = r"$\hat\omega_{1n}$" if j == 0 else r"$\hat\omega_{2n}$"
        ax.axhline(data.markers[j], color="0.35", ls="--", lw=1.0, label=f"{sym} = {data.markers[j]:.2f} rad/s")
        ax.set_xlabel("factor R")
        ax.set_ylabel(r"$\omega$ of minimum magnitude torque [rad/s]")
        ax.set_title(f"({'ab'[j]}) {joint}", loc="left")
        ax.legend(fontsize=7.5)
    fig.tight_layout()
    return fig


def figure_bytes(fig: plt.Figure, fmt: str) -> bytes:
    """Render to PNG or SVG bytes with fixed metadata (same data -> same bytes)."""
    buf = io.BytesIO()
    with plt.rc_context(_style()):
        fig.savefig(buf, format=fmt, metadata=SAVE_METADATA[fmt], **({"dpi": PNG_DPI} if fmt == "png" else {}))
    return buf.getvalue()
