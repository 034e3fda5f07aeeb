"""Markdown of the cross-checks (formatting only: the physics is in the engine modules).

* :func:`comparison_markdown`: one engine on one model, part by part, with the
  per-frequency table and, for MuJoCo, the soft-Coulomb explanation.
* :func:`agreement_table` / :func:`agreement_markdown`: the largest relative
  difference per part and engine (the README's three-engine table).
* :func:`freeswing_markdown`: MuJoCo's free swing against exopin's.
* :func:`report`: all of it, in the order ``exopin validate`` prints it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from exopin.crosscheck.compare import ALL_PARTS, DEFAULT_TOLERANCE, ENGINE_LABELS, ENGINES, EXACT_PARTS

if TYPE_CHECKING:
    import pandas as pd

    from exopin.crosscheck.compare import Comparison
    from exopin.crosscheck.freeswing import SwingComparison

METHOD = {
    "mujoco-mjcf": "`mj_inverse` on exopin's MJCF (armature, damping, frictionloss from the file)",
    "mujoco-urdf": "`mj_inverse` on the URDF, armature/damping/frictionloss set from exopin's model",
    "drake": "`CalcInverseDynamics` + force elements on the URDF, root welded",
}
DRAKE_COULOMB = ("Drake has no joint Coulomb friction (MultibodyPlant ignores `<dynamics friction>`): "
                 "the Coulomb part is not compared; the total is compared without it.")


def comparison_markdown(c: Comparison, tol: float = DEFAULT_TOLERANCE) -> str:
    """A readable report of one comparison: the per-part table and the Coulomb explanation."""
    j = c.joints
    lines = [(f"### {c.name}: {c.label} vs Pinocchio "
              f"({'PASS' if c.passed(tol) else 'FAIL'} at {tol:g} relative)"), ""]
    if c.engine in METHOD:
        lines += [f"Engine: {METHOD[c.engine]}.", ""]
    omegas = sorted(c.table["omega"].unique())
    lines.append("Paper's swing at omega = " + ", ".join(f"{w:g}" for w in omegas)
                 + " rad/s; largest difference over all samples and frequencies.")
    lines.append("")
    head = "| part | " + " | ".join(f"{n} max abs [N m] | {n} rel" for n in j) + " |"
    lines += [head, "|" + "---|" * (1 + 2 * len(j))]
    s = c.summary()
    for _, r in s.iterrows():
        cells = []
        for n in j:
            cells.append(f"{r[f'abs_{n}']:.3g}")
            cells.append(f"{r[f'rel_{n}']:.3g}")
        tag = "" if r["exact"] else " (soft in MuJoCo)" if c.coulomb else ""
        lines.append(f"| {r['part']}{tag} | " + " | ".join(cells) + " |")
    lines.append("")
    has_c = bool(c.coulomb)
    lines.append("Per frequency (exact parts: largest relative difference of inertial, armature, "
                 "Coriolis, gravity, viscous and their sum"
                 + ("; Coulomb: max |diff| [N m] and share of samples that differ):" if has_c else "):"))
    lines.append("")
    bf = c.by_frequency()
    head = "| omega [rad/s] | " + " | ".join(f"{n} exact rel" for n in j)
    if has_c:
        head += " | " + " | ".join(f"{n} Coulomb [N m] (share)" for n in j)
    lines += [head + " |", "|" + "---|" * (1 + (2 if has_c else 1) * len(j))]
    for _, r in bf.iterrows():
        cells = [f"{r[f'exact_rel_{n}']:.2g}" for n in j]
        if has_c:
            cells += [f"{r[f'coulomb_abs_{n}']:.3g} ({100 * r[f'coulomb_share_{n}']:.1f}%)" for n in j]
        lines.append(f"| {r['omega']:g} | " + " | ".join(cells) + " |")
    lines.append("")
    yes = {True: "yes", False: "NO"}
    friction = f", friction {yes[c.read_friction_agrees]}" if c.engine != "drake" else ""
    lines.append(f"Damping read as exopin's model: {yes[c.read_damping_agrees]}{friction}; "
                 f"reflected inertia (armature) equal to Je: {yes[c.read_armature_agrees]}; bodies "
                 f"coincide to {c.kinematic_error:.2g} m (same joint order and signs).")
    for w in c.warnings:
        lines.append(f"{c.label.split(' ')[0]} load warning: {w.rstrip('.')}.")
    for note in c.notes:
        lines.append(note)
    cs = c.coulomb_summary()
    if cs and np.any(c.tau_c > 0):
        lines.append("")
        lines.append("Coulomb: MuJoCo's `frictionloss` is a soft constraint, "
                     "`clip((qdd + B qd)/R, -tau_c, tau_c)`, not `tau_c sgn(qd)`; it switches "
                     "about 1/B early and ramps over a velocity band, so the difference "
                     "(up to 2 tau_c) sits at the samples next to each velocity reversal.")
        for i, n in enumerate(j):
            if c.tau_c[i] <= 0:
                continue
            lines.append(
                f"- {n}: tau_c = {c.tau_c[i]:.4g} N m; max |diff| {cs['max_abs_diff'][i]:.3g} N m on "
                f"{100 * cs['fraction'][i]:.1f}% of samples; outside the switching band "
                f"{cs['outside_band'][i]:.2g} N m; lead 1/B = {1e3 * cs['lead_time'][i]:.3g} ms, "
                f"ramp half-width R tau_c/B = {cs['band'][i]:.3g} rad/s; MuJoCo vs the soft law "
                f"{cs['model_residual'][i]:.2g} N m.")
    return "\n".join(lines)


def agreement_table(comparisons: list[Comparison], name: str | None = None) -> pd.DataFrame:
    """Largest relative difference per part (rows) and engine (columns), over joints,
    frequencies and the comparisons of each engine (of the model ``name`` only, if given).

    The Coulomb row of MuJoCo holds the largest absolute difference relative to
    ``tau_c`` (the soft constraint: up to 2 near reversals, explained in the report);
    Drake's Coulomb entry is NaN (not modelled).
    """
    import pandas as pd

    if name is not None:
        comparisons = [c for c in comparisons if c.name == name]
    engines = [e for e in ENGINES if any(c.engine == e for c in comparisons)]
    data: dict[str, list[float]] = {}
    for e in engines:
        col = []
        cs = [c for c in comparisons if c.engine == e]
        for part in ALL_PARTS:
            vals = []
            for c in cs:
                t = c.table[c.table["part"] == part]
                if t.empty:
                    continue
                if part == "coulomb":
                    tau = {n: c.tau_c[i] for i, n in enumerate(c.joints)}
                    per = [r["max_abs_diff"] / tau[r["joint"]] for _, r in t.iterrows() if tau[r["joint"]] > 0]
                    vals += per
                else:
                    vals.append(float(t["rel"].max()))
            col.append(max(vals) if vals else float("nan"))
        data[ENGINE_LABELS[e]] = col
    return pd.DataFrame(data, index=list(ALL_PARTS)).rename_axis("part")


def agreement_markdown(comparisons: list[Comparison], name: str | None = None) -> str:
    """The three-engine table as markdown (one row per part)."""
    t = agreement_table(comparisons, name)
    cols = list(t.columns)
    lines = ["| part | " + " | ".join(cols) + " |", "|" + "---|" * (1 + len(cols))]
    for part, r in t.iterrows():
        cells = []
        for col in cols:
            v = r[col]
            if part == "coulomb":
                cells.append("not modelled" if col.startswith("Drake") else
                             "none in the model" if not np.isfinite(v) else f"{v:.2g} tau_c (soft, near reversals)")
            else:
                cells.append("n/a" if not np.isfinite(v) else f"{v:.1e}")
        label = {"rigid_total": "sum without Coulomb", "total": "total (with Coulomb)"}.get(part, part)
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def freeswing_markdown(fs: SwingComparison, tol: float) -> str:
    """MuJoCo's free swing (from the MJCF) against exopin's integrator."""
    ok = fs.max_angle_diff <= tol
    lines = [f"### {fs.name}: free swing, MuJoCo (MJCF) vs exopin ({'PASS' if ok else 'FAIL'} at "
             f"{tol:g} rad)", "",
             f"Released at rest from q0 = [{', '.join(f'{v:.4g}' for v in fs.q0)}] rad, Coulomb friction "
             f"off, viscous damping on, {fs.duration:g} s. MuJoCo: `{fs.integrator}` integrator, "
             f"timestep {fs.timestep:g} s, `frictionloss` disabled; exopin: "
             f"`simulate` ({fs.method}, rtol {fs.rtol:g}).", "",
             "| joint | max abs(q_MuJoCo - q_exopin) [rad] | max abs(qd_MuJoCo - qd_exopin) [rad/s] | amplitude [rad] |",
             "|---|---|---|---|"]
    for i, n in enumerate(fs.joints):
        lines.append(f"| {n} | {fs.angle_diff[i]:.2g} | {fs.velocity_diff[i]:.2g} | {fs.amplitude[i]:.3g} |")
    return "\n".join(lines)


def report(comparisons: list[Comparison], tol: float = DEFAULT_TOLERANCE,
           freeswings: list[SwingComparison] | tuple = (), swing_tol: float = 1e-6) -> str:
    """Markdown of the cross-checks: the agreement table (when several engines ran), each
    comparison, then the free swings."""
    parts = []
    if len({c.engine for c in comparisons}) > 1:
        for name in dict.fromkeys(c.name for c in comparisons):
            parts.append(f"## {name}: agreement with Pinocchio, largest relative difference per part "
                         "and engine\n\n" + agreement_markdown(comparisons, name))
        if any(c.engine == "drake" for c in comparisons):
            parts.append(DRAKE_COULOMB)
    parts += [c.to_markdown(tol) for c in comparisons]
    parts += [freeswing_markdown(f, swing_tol) for f in freeswings]
    return "\n\n".join(parts) + "\n"


__all__ = ["comparison_markdown", "agreement_table", "agreement_markdown", "freeswing_markdown",
           "report", "EXACT_PARTS"]
