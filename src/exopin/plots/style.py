"""The one plotting style of exopin's figures, and their deterministic bytes.

Every figure is a :class:`matplotlib.figure.Figure` made outside pyplot
(:func:`new_figure`): no backend is chosen or switched, so a notebook keeps its
own, and no pyplot state (current figure, figure manager) is touched. Figures are
drawn and saved inside :func:`context` (:data:`STYLE` plus a figure kind's few
overrides) and rendered by :func:`figure_bytes` with :data:`SAVE_METADATA`, so the
same data gives the same bytes.
"""

from __future__ import annotations

import contextlib
import io
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from matplotlib.figure import Figure

STYLE: dict[str, Any] = {"svg.hashsalt": "exopin", "figure.dpi": 100, "font.size": 9, "axes.grid": True,
                         "grid.alpha": 0.3, "svg.fonttype": "none", "axes.titley": 1.0}
"""Matplotlib rc parameters of every figure (fixed SVG ids, text kept as text, light grid; panel
titles at a fixed height above the axes: their automatic placement measures the tick labels
first, the costliest part of drawing a panel)."""
SAVE_METADATA = {"png": {"Software": None}, "svg": {"Date": None, "Creator": None}}
"""Fixed metadata: no date or software version in the files."""
FORMATS = ("png", "svg")
"""Formats :func:`figure_bytes` writes."""
METRIC_LABELS = {
    "magnitude_db": "Magnitude torque [dB]",
    "torque_rms": "Joint torque, RMS [N m]",
    "torque_peak": "Joint torque, peak |tau| [N m]",
    "torque_p2p": "Joint torque, peak-to-peak [N m]",
    "power_rms": "Mechanical power, RMS [W]",
    "power_peak": "Mechanical power, peak |P| [W]",
    "power_mean_abs": "Mechanical power, mean |P| [W]",
    "power_mean": "Mechanical power, mean P [W]",
}
"""Axis label of each metric of :data:`exopin.analysis.metrics.METRICS`."""


def metric_label(metric: str, *, capital: bool = True) -> str:
    """The axis label of ``metric`` (the name itself if unknown); ``capital=False`` for a phrase."""
    label = METRIC_LABELS.get(metric, metric)
    return label if capital else label[:1].lower() + label[1:]


@contextlib.contextmanager
def context(**overrides: Any) -> Iterator[None]:
    """Draw (and save) inside this: :data:`STYLE` with a figure kind's ``overrides``
    (rc names with ``_`` for ``.``, e.g. ``font_size=8``)."""
    import matplotlib

    rc = {**STYLE, **{k.replace("_", "."): v for k, v in overrides.items()}}
    with matplotlib.rc_context(rc):
        yield


def styled(**overrides: Any):
    """Decorator: run a drawing function inside :func:`context` (``overrides`` as there)."""
    import functools

    def wrap(draw):
        @functools.wraps(draw)
        def run(*args: Any, **kwargs: Any):
            with context(**overrides):
                return draw(*args, **kwargs)
        return run
    return wrap


def new_figure(**kwargs: Any) -> Figure:
    """A figure outside pyplot (``Figure(**kwargs)``): no backend, no global state."""
    from matplotlib.figure import Figure

    return Figure(**kwargs)


VALUE_TICKS = 5
"""Most intervals between the value (y) ticks of a panel: its tick labels and grid lines are
the costliest artists to draw, and more than five add nothing to a curve's reading."""


def value_ticks(axis, nbins: int = VALUE_TICKS) -> None:
    """Put at most ``nbins`` + 1 round ticks (steps of 1, 2, 2.5 or 5 times a power of ten) on
    ``axis`` (e.g. ``ax.yaxis``)."""
    from matplotlib.ticker import MaxNLocator

    axis.set_major_locator(MaxNLocator(nbins=nbins, steps=[1, 2, 2.5, 5, 10]))


def fixed_layout(fig: Figure, rows: int, cols: int, *, left: float = 0.75, right: float = 0.15,
                 top: float = 0.3, bottom: float = 0.5, wgap: float = 0.85, hgap: float = 0.8) -> None:
    """Place ``fig``'s ``rows x cols`` grid of axes by margins and gaps in inches.

    The alternative, ``tight_layout``, measures every text of the figure in an extra
    layout pass, which costs more than drawing it; these margins fit the tick
    labels, axis labels and panel titles of exopin's figures at :data:`STYLE`'s font size.
    """
    width, height = fig.get_size_inches()
    axis_w = (width - left - right - (cols - 1) * wgap) / cols
    axis_h = (height - top - bottom - (rows - 1) * hgap) / rows
    fig.subplots_adjust(left=left / width, right=1.0 - right / width, bottom=bottom / height,
                        top=1.0 - top / height, wspace=wgap / axis_w, hspace=hgap / axis_h)


PNG_COMPRESSION = 3
"""zlib level of the PNGs: a third of the default level's encoding time for 15 % more bytes."""


def figure_bytes(fig: Figure, fmt: str = "png", *, dpi: float | None = None, **overrides: Any) -> bytes:
    """Render ``fig`` to PNG (zlib level :data:`PNG_COMPRESSION`) or SVG bytes with
    :data:`SAVE_METADATA` (same data -> same bytes)."""
    buf = io.BytesIO()
    with context(**overrides):
        kw: dict[str, Any] = {} if dpi is None else {"dpi": dpi}
        if fmt == "png":
            kw["pil_kwargs"] = {"compress_level": PNG_COMPRESSION}
        fig.savefig(buf, format=fmt, metadata=SAVE_METADATA[fmt], **kw)
    return buf.getvalue()


def png_bytes(fig: Figure, dpi: float = 110) -> bytes:
    """:func:`figure_bytes` as PNG at ``dpi`` (the CLI's figures)."""
    return figure_bytes(fig, "png", dpi=dpi)
