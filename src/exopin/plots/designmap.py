"""Figures of a design map (:func:`exopin.analysis.designmap.design_map`): heat maps with the optimum."""

from __future__ import annotations

import numpy as np
import pandas as pd

from exopin.analysis.designmap import map_columns, optimum_table
from exopin.exceptions import OutputError, ParameterError
from exopin.plots import style

LABELS = {m: style.metric_label(m, capital=False) for m in style.METRIC_LABELS}
"""Label of each metric in a map's title."""
SAVE_METADATA = style.SAVE_METADATA
PLOT_FORMATS = style.FORMATS
MAP_STYLE = {"font_size": 8, "axes_grid": False}
"""The map's departures from :data:`exopin.plots.style.STYLE`: smaller text (many panels), no grid
over the heat maps."""


def _pick_omegas(w: np.ndarray, show) -> np.ndarray:
    if show is None:
        k = min(4, len(w))
        return w[np.unique(np.round(np.linspace(0, len(w) - 1, k)).astype(int))]
    req = np.atleast_1d(np.asarray(show, dtype=float))
    if req.size == 0 or req.size > 12 or not np.all(np.isfinite(req)):
        raise ParameterError("plot omegas: give 1 to 12 finite frequencies")
    return w[np.unique([int(np.argmin(np.abs(w - r))) for r in req])]  # nearest grid frequencies


def _edges(v: np.ndarray, log: bool) -> np.ndarray:
    if len(v) == 1:
        return np.array([v[0] * 0.9, v[0] * 1.1]) if log else np.array([v[0] - 0.5, v[0] + 0.5])
    u = np.log(v) if log else v
    mid = 0.5 * (u[1:] + u[:-1])
    e = np.concatenate([[u[0] - (mid[0] - u[0])], mid, [u[-1] + (u[-1] - mid[-1])]])
    return np.exp(e) if log else e


def _is_log(v: np.ndarray) -> bool:
    """Geometric spacing (and positive): plot on a log axis."""
    if len(v) < 3 or np.any(v <= 0):
        return False
    r = v[1:] / v[:-1]
    d = np.diff(v)
    return bool(np.allclose(r, r[0], rtol=1e-6) and not np.allclose(d, d[0], rtol=1e-6))


def draw_design_map(df: pd.DataFrame, *, omegas=None, x: str | None = None, y: str | None = None,
                    metric: str | None = None, title: str | None = None):
    """A matplotlib figure: per joint (rows), heat maps of the metric over ``x, y`` at a few
    frequencies (default: up to 4 spread over the grid; ``omegas`` picks the nearest grid
    frequencies) with the optimum marked, and a last panel with the optimum at *every*
    frequency (points coloured by omega)."""
    x, y, metric = map_columns(df, x, y, metric)
    xv, yv, wv_all = (df[c].to_numpy(float) for c in (x, y, "omega"))
    jv = df["joint"].astype(str).to_numpy()
    xs, ix = np.unique(xv, return_inverse=True)
    ys, iy = np.unique(yv, return_inverse=True)
    w_all, iw = np.unique(wv_all, return_inverse=True)
    ij, uniq_joints = pd.factorize(jv)  # codes in order of appearance
    joints = [str(j) for j in uniq_joints]
    cube = np.full((len(joints), len(w_all), len(ys), len(xs)), np.nan)  # the table as an array
    cube[ij, iw, iy, ix] = df[metric].to_numpy(float)
    show = _pick_omegas(w_all, omegas)
    opt = optimum_table(df, x=x, y=y, metric=metric)
    opt_joint = opt["joint"].astype(str).to_numpy()
    lx, ly = _is_log(xs), _is_log(ys)
    ex, ey = _edges(xs, lx), _edges(ys, ly)
    label = LABELS.get(metric, metric)
    ncol = len(show) + 1
    with style.context(**MAP_STYLE):
        fig = style.new_figure(figsize=(3.3 * ncol, 2.9 * len(joints) + 0.5))
        axes = fig.subplots(len(joints), ncol, squeeze=False)
        # fixed margins (no tight_layout pass at draw time); each colorbar then takes its panel's right edge
        style.fixed_layout(fig, len(joints), ncol, left=0.8, right=0.3, top=0.9, bottom=0.5, wgap=1.1,
                           hgap=1.0)
        for r, joint in enumerate(joints):
            for c, wv in enumerate(show):
                ax = axes[r, c]
                Z = cube[r, int(np.searchsorted(w_all, wv))]
                mesh = ax.pcolormesh(ex, ey, np.ma.masked_invalid(Z), cmap="viridis", shading="flat",
                                     rasterized=True)
                cb = fig.colorbar(mesh, ax=ax, pad=0.02)
                cb.ax.tick_params(labelsize=7)
                o = opt[(opt_joint == joint) & (opt["omega"].to_numpy(float) == wv)]
                if len(o):
                    ax.plot(o[x].to_numpy(float), o[y].to_numpy(float), marker="*", ms=13, color="white",
                            mec="black", mew=0.8, ls="none", clip_on=False, label="optimum")
                    ax.set_title(f"{joint}, $\\omega$ = {wv:.3g} rad/s\noptimum {metric} = "
                                 f"{float(o[metric].iloc[0]):.4g}", fontsize=8)
                ax.set_xscale("log" if lx else "linear")
                ax.set_yscale("log" if ly else "linear")
                ax.set_xlabel(x)
                ax.set_ylabel(y)
            ax = axes[r, -1]
            o = opt[opt_joint == joint]
            ox, oy, ow = (o[c].to_numpy(float) for c in (x, y, "omega"))
            ax.plot(ox, oy, color="0.6", lw=0.7, zorder=1)
            sc = ax.scatter(ox, oy, c=ow, cmap="plasma", s=14, zorder=2, clip_on=False)
            cb = fig.colorbar(sc, ax=ax, pad=0.02)
            cb.set_label(r"$\omega$ [rad/s]", fontsize=7)
            cb.ax.tick_params(labelsize=7)
            ax.set_xlim(ex[0], ex[-1])
            ax.set_ylim(ey[0], ey[-1])
            ax.set_xscale("log" if lx else "linear")
            ax.set_yscale("log" if ly else "linear")
            ax.set_xlabel(x)
            ax.set_ylabel(y)
            ax.set_title(f"{joint}: optimum at every $\\omega$", fontsize=8)
        best = df.attrs.get("best", "min")
        fig.suptitle(title or f"{label} over {x} x {y} ({'lowest' if best == 'min' else 'highest'} "
                              f"marked with a star)", fontsize=10)
    return fig


def plot_design_map(df: pd.DataFrame, path, *, omegas=None, x: str | None = None, y: str | None = None,
                    metric: str | None = None, title: str | None = None):
    """Write :func:`draw_design_map` as PNG or SVG (by the suffix of ``path``), atomically.

    Returns:
        The path written.

    Raises:
        OutputError: for another suffix or an unwritable path.
    """
    from pathlib import Path

    from exopin.io import atomic_write, check_output_path

    p = check_output_path(path, param="plot")
    fmt = p.suffix.lower().lstrip(".")
    if fmt not in style.FORMATS:
        raise OutputError(f"plot: must end in .png or .svg, got {str(path)!r}")
    return Path(atomic_write(p, design_map_figure_bytes(df, fmt, omegas=omegas, x=x, y=y, metric=metric,
                                                        title=title)))


def design_map_figure_bytes(df: pd.DataFrame, fmt: str = "png", *, omegas=None, x: str | None = None,
                            y: str | None = None, metric: str | None = None, title: str | None = None) -> bytes:
    """:func:`draw_design_map` rendered to PNG or SVG bytes (deterministic), for a command that
    renders all its outputs before it writes the first."""
    if fmt not in style.FORMATS:
        raise OutputError(f"plot: format must be png or svg, got {fmt!r}")
    import matplotlib.pyplot as plt

    fig = draw_design_map(df, omegas=omegas, x=x, y=y, metric=metric, title=title)
    try:
        return style.figure_bytes(fig, fmt, dpi=110, **MAP_STYLE)
    finally:
        plt.close(fig)
