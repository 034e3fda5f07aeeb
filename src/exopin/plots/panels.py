"""Panel figures described in plain numbers, drawn by a process that has loaded nothing else.

A :class:`Plot` is what a figure of the report shows: its panels, each with its lines
(``x``, ``y`` and the keyword arguments of ``Axes.plot``), its rules (a marker frequency, the
0 dB line), labels and legend. It holds NumPy arrays, strings and numbers only, so it travels
to a worker process cheaply, and :func:`draw` needs only NumPy and matplotlib: ``reproduce``'s
workers load this module (:func:`warm_up`), not the study that made the numbers.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from exopin.plots import style

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["Line", "Rule", "Panel", "Plot", "draw", "render", "warm_up"]


@dataclass(frozen=True)
class Line:
    """One line of a panel: ``ax.plot(x, y, fmt, **kwargs)``."""

    x: np.ndarray
    y: np.ndarray
    kwargs: dict[str, Any] = field(default_factory=dict)
    fmt: str = ""


@dataclass(frozen=True)
class Rule:
    """A vertical (``ax.axvline``) or horizontal (``ax.axhline``) line at ``at``."""

    at: float
    vertical: bool
    kwargs: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Panel:
    """One panel: its lines, then its rules (in that order, which is the legend's order);
    ``xticks``: the x ticks and their labels (no minor ticks)."""

    title: str
    xlabel: str
    ylabel: str
    lines: tuple[Line, ...] = ()
    rules: tuple[Rule, ...] = ()
    title_kwargs: dict[str, Any] = field(default_factory=dict)
    xlim: tuple[float, float] | None = None
    xscale: tuple[str, dict[str, Any]] | None = None
    xticks: tuple[tuple[float, ...], tuple[str, ...]] | None = None
    value_ticks: bool = True
    grid: dict[str, Any] | None = None
    legend: dict[str, Any] | None = None


@dataclass(frozen=True)
class Plot:
    """A figure of ``rows x cols`` panels placed by :func:`exopin.plots.style.fixed_layout` (``layout``
    its keyword arguments). ``legend_below``: the keyword arguments of one legend for the figure,
    below the panels: the first panel's labelled lines and rules, then the second panel's last.
    ``shared_x``: every panel has the same x axis, labelled on the bottom row only (each label
    and tick label drawn is a text laid out at each resolution)."""

    size: tuple[float, float]
    rows: int
    cols: int
    panels: tuple[Panel, ...]
    layout: dict[str, Any] = field(default_factory=dict)
    legend_below: dict[str, Any] | None = None
    shared_x: bool = False


def _agg_figure(size: tuple[float, float]) -> Figure:
    """A figure outside pyplot (:func:`exopin.plots.style.new_figure`) on its own Agg canvas: its
    PNG and any measuring share one renderer and its text-metrics cache."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = style.new_figure(figsize=size)
    FigureCanvasAgg(fig)
    return fig


def draw(plot: Plot) -> Figure:
    """Draw ``plot`` (a figure outside pyplot: no backend is chosen or switched)."""
    with style.context():
        fig = _agg_figure(plot.size)
        axes = fig.subplots(plot.rows, plot.cols, squeeze=False).flat
        for k, (ax, panel) in enumerate(zip(axes, plot.panels)):
            inner = plot.shared_x and k < (plot.rows - 1) * plot.cols
            for line in panel.lines:
                ax.plot(line.x, line.y, *((line.fmt,) if line.fmt else ()), **line.kwargs)
            for rule in panel.rules:
                (ax.axvline if rule.vertical else ax.axhline)(rule.at, **rule.kwargs)
            if panel.xscale is not None:
                ax.set_xscale(panel.xscale[0], **panel.xscale[1])
            if panel.xticks is not None:  # these ticks only, labelled as given
                ax.set_xticks(panel.xticks[0], panel.xticks[1])
                ax.minorticks_off()
            if inner:
                ax.tick_params(labelbottom=False)
            else:
                ax.set_xlabel(panel.xlabel)
            ax.set_ylabel(panel.ylabel)
            ax.set_title(panel.title, **panel.title_kwargs)
            if panel.xlim is not None:
                ax.set_xlim(*panel.xlim)
            if panel.value_ticks:
                style.value_ticks(ax.yaxis)
            if panel.grid is not None:
                ax.grid(**panel.grid)
            if panel.legend is not None:
                ax.legend(**panel.legend)
        if plot.legend_below is not None:
            first, second = fig.axes[0], fig.axes[1]
            handles, labels = first.get_legend_handles_labels()
            h2, l2 = second.get_legend_handles_labels()
            fig.legend(handles + h2[-1:], labels + l2[-1:], loc="lower center", **plot.legend_below)
        style.fixed_layout(fig, plot.rows, plot.cols, **plot.layout)
        return fig


def render(plot: Plot, formats: tuple[str, ...], dpi: float) -> tuple[bytes, ...]:
    """Draw ``plot`` once and render it in each of ``formats`` (PNG at ``dpi``; the same bytes in
    any process): a job for a worker that has loaded this module only."""
    fig = draw(plot)
    return tuple(style.figure_bytes(fig, fmt, dpi=dpi if fmt == "png" else None) for fmt in formats)


def warm_up() -> None:
    """Import matplotlib's Agg backend and load the figures' font (what :func:`render` needs
    first): what a worker of ``reproduce`` does as it starts, while the main process loads
    and computes the study."""
    with style.context():
        fig = _agg_figure((1, 1))
        fig.text(0.5, 0.5, "\u03c9\u0302\u2081\u2099 [rad/s] 0")
        fig.canvas.draw()
