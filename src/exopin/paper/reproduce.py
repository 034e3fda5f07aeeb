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
from exopin.io import atomic_write, check_output_dir, remove_stale_temps, table_bytes, verify_digest
from exopin.dynamics.trajectory import PaperSwing
from exopin.leg.urdf import render_urdf
from exopin.paper import report as rp
from exopin.paper.claims import claims_table, fig8_claims, fig10_claims
from exopin.paper.figures import all_figures, fig8, fig10
from exopin.paper.plot import draw, figure_bytes
from exopin.paper.study import FigureData, StudyConfig, compute_figure, frequencies_table, study_markers

MANIFEST = ".exopin-manifest.json"
MIN_OMEGAS = 5
"""Fewest frequencies of the study grid: minima and bands need neighbours."""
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
        data = json.loads((folder / MANIFEST).read_text())
    except (OSError, ValueError):
        return {}
    if not isinstance(data, dict):
        return {}
    return {k: v for k, v in data.items() if isinstance(v, dict)}  # an older manifest (bare digests) is redone


def planned_files(folder: Path, cfg: StudyConfig, *, sensitivity: bool = True,
                  freeswing: bool = False) -> list[Path]:
    """Every file :func:`reproduce` writes into ``folder`` (checked before any work)."""
    specs = all_figures(cfg.base)
    names = [f"{spec.key}.{x}" for spec in specs for x in ("csv", "png", "svg")]
    names += ["claims.csv", "frequencies.csv", "report.md", "report.html", MANIFEST]
    if sensitivity:
        names += ["sensitivity_masses.csv", "sensitivity_phase.csv"]
    if freeswing:
        names += ["freeswing.png", "freeswing_trends.csv"]
    cases = {case.design.name for spec in specs for case in (spec.cases if spec.kind == "curves" else ())}
    return [folder / n for n in names] + [folder / "urdf" / f"{c}.urdf" for c in sorted(cases)]


def check_planned(folder: Path, cfg: StudyConfig, *, sensitivity: bool = True, freeswing: bool = False) -> None:
    """Refuse before any work if an output of :func:`reproduce` cannot be written (a folder in its
    place, ``urdf`` being a file, a name too long)."""
    from exopin.exceptions import OutputError
    from exopin.io import check_output_path

    urdf_dir = folder / "urdf"
    if urdf_dir.exists() and not urdf_dir.is_dir():
        raise OutputError(f"outdir: {str(urdf_dir)!r} is a file, expected the folder of the case URDFs")
    for path in planned_files(folder, cfg, sensitivity=sensitivity, freeswing=freeswing):
        if path.parent == urdf_dir and not urdf_dir.exists():
            continue
        check_output_path(path, param="outdir")


def _verified(entry: object, digest: str, *paths: Path) -> bool:
    """True if a figure's manifest entry is for ``digest`` and records each of ``paths`` with its current
    size and hash (a missing, truncated or changed figure is redrawn)."""
    if not isinstance(entry, dict) or entry.get("data") != digest:
        return False
    files = entry.get("files", {})
    return isinstance(files, dict) and all(verify_digest(p, files.get(p.name)) for p in paths)


def reproduce(outdir: str | os.PathLike[str], *, base: LegDesign = EXOROBOWALKER, config: StudyConfig | None = None,
              sensitivity: bool = True, freeswing: bool = False,
              progress: bool | None = None) -> dict[str, Path]:
    """Regenerate the paper's Figs. 4-10, their CSVs, the claims table and the report.

    Args:
        outdir: folder to write into (created if missing; its parent must exist).
        base: the standard design (ignored when ``config`` is given).
        config: the study's assumptions (default: :class:`StudyConfig` of ``base``).
        sensitivity: compute the mass and phase sensitivity tables.
        freeswing: add the free-swing section (simulated natural frequencies against
            the Figs. 5 and 7 trends; ~15 s).
        progress: progress bar (None: only on a terminal).

    Returns:
        Output name -> path.
    """
    cfg = config or StudyConfig(base=base)
    if not isinstance(cfg, StudyConfig):
        from exopin.exceptions import ParameterError

        raise ParameterError(f"config: must be a StudyConfig, got {type(cfg).__name__}")
    if len(cfg.omegas) < MIN_OMEGAS:
        from exopin.exceptions import ParameterError

        raise ParameterError(f"config.omegas: needs at least {MIN_OMEGAS} frequencies, got {len(cfg.omegas)}")
    from exopin.exceptions import DesignError

    try:
        all_figures(cfg.base)
    except DesignError as e:
        raise DesignError(f"design: the study varies the given design and one of its cases is out of range "
                          f"({e}); give a value nearer the standard design") from None
    folder = check_output_dir(outdir, create=False)
    if folder.exists():
        check_planned(folder, cfg, sensitivity=sensitivity, freeswing=freeswing)
    folder = check_output_dir(outdir)
    remove_stale_temps(folder)
    manifest = _manifest(folder)
    paths: dict[str, Path] = {}
    disable = (not progress) if progress is not None else None
    specs = all_figures(cfg.base)
    markers = study_markers(cfg)
    figures: dict[int, FigureData] = {}
    bar = tqdm(total=len(specs) + 3 + (2 if sensitivity else 0), desc="reproduce", unit="step", disable=disable)
    for spec in specs:
        data = compute_figure(spec, cfg, markers)
        figures[spec.number] = data
        csv = table_bytes(data.frame(), allow_nan=True)
        # the plot depends on the panel statistics and the markers too, not only on the CSV
        plotted = f"{cfg.torque_metric}|{cfg.power_metric}|{markers.tolist()!r}".encode()
        digest = hashlib.sha256(csv + b"\0" + plotted).hexdigest()
        csv_path, png_path, svg_path = (folder / f"{spec.key}.{x}" for x in ("csv", "png", "svg"))
        entry = manifest.get(spec.key)
        if not _verified(entry, digest, png_path, svg_path):
            fig = draw(data, cfg)
            entry = {"data": digest, "files": {}}
            for path, fmt in ((png_path, "png"), (svg_path, "svg")):
                raw = figure_bytes(fig, fmt)
                atomic_write(path, raw)
                entry["files"][path.name] = {"size": len(raw), "sha256": hashlib.sha256(raw).hexdigest()}
        _write_if_changed(csv_path, csv)
        manifest[spec.key] = entry
        atomic_write(folder / MANIFEST, json.dumps(manifest, indent=1, sort_keys=True) + "\n")
        paths.update({f"{spec.key}.csv": csv_path, f"{spec.key}.png": png_path, f"{spec.key}.svg": svg_path})
        bar.update(1)

    urdf_dir = folder / "urdf"
    urdf_dir.mkdir(exist_ok=True)
    remove_stale_temps(urdf_dir)
    for spec in specs:
        for case in spec.cases if spec.kind == "curves" else ():
            _write_if_changed(urdf_dir / f"{case.design.name}.urdf", render_urdf(case.design).encode())
    bar.update(1)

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
        _write_if_changed(folder / name, table_bytes(df, allow_nan=True))
        paths[name] = folder / name

    title, blocks = report_blocks(cfg, figures, tables)
    if freeswing:
        from exopin.paper.freeswing import freeswing_report_section

        section = freeswing_report_section(base=cfg.base, transparency=False)
        _write_if_changed(folder / "freeswing.png", figure_bytes(section.figure, "png"))
        for name, df in section.tables.items():
            _write_if_changed(folder / f"freeswing_{name}.csv", table_bytes(df, allow_nan=True))
        blocks += [rp.Block("markdown", section.markdown),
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
