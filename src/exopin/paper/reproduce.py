"""``reproduce``: regenerate the paper's study into a folder.

Writes, for each of Figs. 4-10, ``figN.png``, ``figN.svg`` and ``figN.csv``;
the claims table ``claims.csv``; the sensitivity tables
``sensitivity_masses.csv`` and ``sensitivity_phase.csv``; ``frequencies.csv``;
the URDF of every case under ``urdf/``; and ``report.md`` / ``report.html``.
Every file is written atomically; a rerun keeps the files whose content is
already right and skips re-plotting figures whose data did not change.
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import replace
from pathlib import Path

import pandas as pd
from tqdm.auto import tqdm

from exopin.leg.design import EXOROBOWALKER, LegDesign
from exopin.io import atomic_write, check_output_dir, remove_stale_temps, table_bytes
from exopin.dynamics.trajectory import PaperSwing
from exopin.leg.urdf import render_urdf
from exopin.paper import report as rp
from exopin.paper.claims import claims_table, fig8_claims, fig10_claims
from exopin.paper.figures import all_figures, fig8, fig10
from exopin.paper.plot import figure_bytes, render, render_pool, stop_pool
from exopin.paper.study import FigureData, StudyConfig, compute_figure, frequencies_table, study_markers

MANIFEST = ".exopin-manifest.json"
SENSITIVITY_MASSES = (0.5, 1.0, 1.5, 2.0)
SENSITIVITY_PHASES = (0.0, 90.0, 180.0, 270.0)
HEADLINE_IDS = ("fig10-power-max-hip", "fig10-power-max-knee", "fig10-torque-max-hip", "fig10-torque-max-knee",
                "fig10-power-range-hip", "fig10-power-range-knee", "fig8-heavier-knee-torque")


def _write_if_changed(path: Path, data: bytes) -> bool:
    """Write ``data`` atomically unless ``path`` already holds it. True if written."""
    if path.is_file() and path.read_bytes() == data:
        return False
    atomic_write(path, data)
    return True


def headline(cfg: StudyConfig) -> dict[str, object]:
    """The headline claims (Fig. 10 maxima and ranges, Fig. 8 band) under ``cfg``: ours and holds."""
    markers = study_markers(cfg)
    claims = fig10_claims(compute_figure(fig10(cfg.base), cfg, markers), cfg)
    claims += fig8_claims(compute_figure(fig8(cfg.base), cfg, markers), cfg)
    by_id = {c.id: c for c in claims}
    row: dict[str, object] = {}
    for cid in HEADLINE_IDS:
        c = by_id[cid]
        row[cid] = c.ours
        row[cid + " holds"] = c.holds
    return row


def sensitivity_masses(cfg: StudyConfig, masses=SENSITIVITY_MASSES) -> pd.DataFrame:
    """Headline numbers for assumed (m_knee, m_ankle) in ``masses`` x ``masses``."""
    rows = []
    for mk in masses:
        for ma in masses:
            c = replace(cfg, base=cfg.base.with_masses(knee=mk, ankle=ma))
            rows.append({"m_knee_kg": mk, "m_ankle_kg": ma, **headline(c)})
    return pd.DataFrame(rows)


def sensitivity_phase(cfg: StudyConfig, phases=SENSITIVITY_PHASES) -> pd.DataFrame:
    """Headline numbers for hip phases ``phases`` [deg] and both knee forms."""
    rows = []
    for form in ("cosine", "sine"):
        for ph in phases:
            c = replace(cfg, trajectory=PaperSwing(hip_phase_deg=ph, knee_form=form))
            rows.append({"hip_phase_deg": ph, "knee_form": form, **headline(c)})
    return pd.DataFrame(rows)


def _manifest(folder: Path) -> dict:
    try:
        return json.loads((folder / MANIFEST).read_text())
    except (OSError, ValueError):
        return {}


class _Done:
    """An already computed result with the interface of a future."""

    def __init__(self, value):
        self.value = value

    def result(self):
        return self.value

    def done(self) -> bool:
        return True


def _submit(pool, fn, *args):
    return _Done(fn(*args)) if pool is None else pool.submit(fn, *args)


def freeswing_job(base: LegDesign) -> tuple[str, dict[str, bytes], bytes]:
    """The free-swing section of the report: ``(markdown, {csv name: bytes}, png bytes)``
    (a job for a worker process: only bytes travel back)."""
    from exopin.paper.freeswing import freeswing_report_section

    section = freeswing_report_section(base=base, transparency=False)
    png = figure_bytes(section.figure, "png")
    tables = {f"freeswing_{name}.csv": table_bytes(df) for name, df in section.tables.items()}
    return section.markdown, tables, png


def reproduce(outdir: str | os.PathLike[str], *, base: LegDesign = EXOROBOWALKER, config: StudyConfig | None = None,
              sensitivity: bool = True, freeswing: bool = False,
              progress: bool | None = None, workers: int | None = None) -> dict[str, Path]:
    """Regenerate the paper's Figs. 4-10, their CSVs, the claims table and the report.

    Args:
        outdir: folder to write into (created if missing; its parent must exist).
        base: the standard design (ignored when ``config`` is given).
        config: the study's assumptions (default: :class:`StudyConfig` of ``base``).
        sensitivity: compute the mass and phase sensitivity tables.
        freeswing: add the free-swing section (simulated natural frequencies against
            the Figs. 5 and 7 trends; ~15 s).
        progress: progress bar (None: only on a terminal).
        workers: processes that render the figures and compute the free-swing section while
            this one computes the study (None: the CPUs this process may use; 1: all here).
            The files are the same bytes whatever the number.

    Returns:
        Output name -> path.
    """
    folder = check_output_dir(outdir)
    remove_stale_temps(folder)
    cfg = config or StudyConfig(base=base)
    pool = render_pool(workers)
    try:
        paths = _reproduce(folder, cfg, sensitivity, freeswing, progress, pool)
    except BaseException:
        stop_pool(pool, kill=True)  # interrupted or failed: no worker outlives the run
        raise
    stop_pool(pool, kill=False)
    return paths


def _reproduce(folder: Path, cfg: StudyConfig, sensitivity: bool, freeswing: bool, progress, pool) -> dict[str, Path]:
    manifest = _manifest(folder)
    paths: dict[str, Path] = {}
    disable = (not progress) if progress is not None else None
    # the free swing (the longest job) starts first, in a worker, while the study is computed here
    swing_job = _submit(pool, freeswing_job, cfg.base) if freeswing and pool is not None else None
    specs = all_figures(cfg.base)
    markers = study_markers(cfg)
    figures: dict[int, FigureData] = {}
    bar = tqdm(total=len(specs) + 3 + (2 if sensitivity else 0), desc="reproduce", unit="step", disable=disable)
    pending: list = []

    def flush(block: bool) -> None:
        """Write the rendered figures, in figure order, as far as they are done."""
        while pending and (block or pending[0][3] is None or pending[0][3].done()):
            spec, digest, csv, job = pending.pop(0)
            if job is not None:
                png, svg = job.result()
                atomic_write(folder / f"{spec.key}.png", png)
                atomic_write(folder / f"{spec.key}.svg", svg)
            _write_if_changed(folder / f"{spec.key}.csv", csv)
            manifest[spec.key] = digest
            atomic_write(folder / MANIFEST, json.dumps(manifest, indent=1, sort_keys=True) + "\n")
            bar.update(1)

    for spec in specs:
        data = compute_figure(spec, cfg, markers)
        figures[spec.number] = data
        csv = table_bytes(data.frame())
        # the plot depends on the panel statistics and the markers too, not only on the CSV
        plotted = f"{cfg.torque_metric}|{cfg.power_metric}|{markers.tolist()!r}".encode()
        digest = hashlib.sha256(csv + b"\0" + plotted).hexdigest()
        csv_path, png_path, svg_path = (folder / f"{spec.key}.{x}" for x in ("csv", "png", "svg"))
        done = manifest.get(spec.key) == digest and png_path.is_file() and svg_path.is_file()
        job = None if done else _submit(pool, render, data, cfg)
        pending.append((spec, digest, csv, job))
        paths.update({f"{spec.key}.csv": csv_path, f"{spec.key}.png": png_path, f"{spec.key}.svg": svg_path})
        flush(block=False)

    urdf_dir = folder / "urdf"
    urdf_dir.mkdir(exist_ok=True)
    remove_stale_temps(urdf_dir)
    for spec in specs:
        for case in spec.cases if spec.kind == "curves" else ():
            _write_if_changed(urdf_dir / f"{case.design.name}.urdf", render_urdf(case.design).encode())
    bar.update(1)
    flush(block=False)

    claims = claims_table(figures, cfg)
    freqs = frequencies_table(cfg)
    tables = {"claims.csv": claims, "frequencies.csv": freqs}
    bar.update(1)
    if sensitivity:
        tables["sensitivity_masses.csv"] = sensitivity_masses(cfg)
        bar.update(1)
        tables["sensitivity_phase.csv"] = sensitivity_phase(cfg)
        bar.update(1)
    for name, df in tables.items():
        _write_if_changed(folder / name, table_bytes(df))
        paths[name] = folder / name

    flush(block=True)  # the figures the workers were still rendering

    title, blocks = report_blocks(cfg, figures, tables)
    if freeswing:
        markdown, swing_tables, png = (swing_job or _Done(freeswing_job(cfg.base))).result()
        _write_if_changed(folder / "freeswing.png", png)
        for name, data in swing_tables.items():
            _write_if_changed(folder / name, data)
        blocks += [rp.Block("markdown", markdown),
                   rp.Block("figure", "freeswing.png", caption="Simulated vs linearised natural frequencies "
                                                              "of the unpowered leg (Figs. 5 and 7 trends).")]
        paths["freeswing.png"] = folder / "freeswing.png"
    _write_if_changed(folder / "report.md", rp.to_markdown(title, blocks).encode())
    _write_if_changed(folder / "report.html", rp.to_html(title, blocks).encode())
    paths["report.md"], paths["report.html"] = folder / "report.md", folder / "report.html"
    bar.update(1)
    bar.close()
    return paths


def report_blocks(cfg: StudyConfig, figures: dict[int, FigureData], tables: dict[str, pd.DataFrame]):
    """The report's title and blocks."""
    B = rp.Block
    claims = tables["claims.csv"]
    n_hold = int(claims["holds"].sum())
    blocks = [
        B("text", "Andrade & Bonato, 'The Role Played by Mass, Friction, and Inertia on the Driving Torques of "
                  "Lower-Limb Gait Training Exoskeletons', IEEE T-MRB 2021, regenerated by exopin from its "
                  "equations (1)-(3), (6)-(20). Every number below is computed; none is typed in."),
        B("heading", "Assumptions"),
        B("table", pd.DataFrame({"assumption": list(cfg.describe()), "value": list(cfg.describe().values())})),
        B("text", "Where the paper is silent the choices above are exopin's, each a parameter. In particular the "
                  "magnitude torque (eq. 18) of every figure divides by the standard design's ideal pendulum: "
                  "with each case's own ideal as reference, Fig. 6 and the length curves of Fig. 7 would be "
                  "0 dB everywhere and Fig. 8 would rank the masses the other way round, contrary to the text."),
        B("heading", "Claims of Section III"),
        B("text", f"{n_hold} of {len(claims)} claims hold. 'fitted' marks the four Fig. 10 maxima used to fit "
                  "the two masses (docs/conventions.md); the other rows test the reproduction."),
        B("table", claims[["figure", "claim", "paper", "ours", "holds"]].assign(
            used_in_fit=claims["fitted"].map({True: "fitted", False: ""}))),
        B("heading", "Frequencies"),
        B("table", tables["frequencies.csv"]),
    ]
    for num in sorted(figures):
        spec = figures[num].spec
        stat = (f" Torque panels: {cfg.torque_metric}; power panels: {cfg.power_metric}."
                if len(spec.panels) > 2 else "")
        blocks += [B("heading", f"Fig. {num}. {spec.title}"),
                   B("figure", f"{spec.key}.png", caption=f"Fig. {num}. {spec.caption}{stat} "
                                                          f"Data: {spec.key}.csv.")]
    if "sensitivity_masses.csv" in tables:
        blocks += [
            B("heading", "Sensitivity to the assumed masses"),
            B("text", "The headline numbers for each assumed pair (m_knee, m_ankle); the paper does not state "
                      "the masses. Columns ending in 'holds' apply the claims table's tolerances."),
            B("table", tables["sensitivity_masses.csv"]),
            B("heading", "Sensitivity to the trajectory phase"),
            B("text", "The same numbers for hip phases 0, 90, 180, 270 deg and both readings of the knee "
                      "motion (cosine: 32.5(1 - cos wt), the default; sine: 32.5(1 + sin wt))."),
            B("table", tables["sensitivity_phase.csv"]),
        ]
    return "exopin: reproduction of the ExoRoboWalker study", blocks
