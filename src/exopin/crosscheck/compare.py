r"""Engine-neutral pieces of the cross-checks: the parts of eq. 3, their differences, one record.

Each engine (:mod:`exopin.crosscheck.mujoco`, :mod:`exopin.crosscheck.drake`)
evaluates the parts of eq. 3 at the same joint states as
:func:`pinocchio_parts` (exopin's own pipeline) and turns the two into a
:class:`Comparison`: one row per ``(omega, part, joint)`` with the largest
difference and its size relative to the part (:func:`relative_difference`).
The markdown of a comparison lives in :mod:`exopin.crosscheck.report`.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from exopin.exceptions import ValidationError
from exopin.leg.model import LegModel, load_model

if TYPE_CHECKING:
    import pandas as pd

EXACT_PARTS = ("inertial", "armature", "coriolis", "gravity", "viscous", "rigid_total")
"""Parts that must agree to rounding (``rigid_total`` = their sum without Coulomb)."""
ALL_PARTS = EXACT_PARTS + ("coulomb", "total")
DEFAULT_OMEGAS = (0.5, 1.0, 2.0, 3.5, 5.0, 7.5, 10.0)
"""Swing frequencies [rad/s] of the default check."""
SCALE_FLOOR = 1e-6
"""A part is measured against at least this fraction of the joint's largest rigid-body torque."""
DEFAULT_TOLERANCE = 1e-8
"""Largest accepted relative difference of the exact parts."""
REFERENCE_ROBOT = "double_pendulum_simple"
ENGINES = ("mujoco-mjcf", "mujoco-urdf", "drake")
"""Engine keys of :class:`Comparison` (MuJoCo from exopin's MJCF, MuJoCo from the URDF with
exopin's armature set after loading, Drake from the URDF with the root welded)."""
ENGINE_LABELS = {"mujoco-mjcf": "MuJoCo (MJCF)", "mujoco-urdf": "MuJoCo (URDF + armature)",
                 "drake": "Drake (URDF)"}


def pinocchio_parts(leg: LegModel, samples) -> dict[str, np.ndarray]:
    """The same parts from :func:`exopin.dynamics.inverse.inverse_dynamics` (the project's pipeline).

    ``armature`` is ``inertial + coriolis + gravity - ideal`` (= ``Je qdd``), so
    the ideal reference of eq. 14 is exercised too.
    """
    from exopin.dynamics.inverse import inverse_dynamics

    tr = inverse_dynamics(leg, samples)
    rigid = tr.inertial + tr.coriolis + tr.gravity + tr.viscous
    return {"inertial": tr.inertial, "armature": tr.inertial + tr.coriolis + tr.gravity - tr.ideal,
            "coriolis": tr.coriolis, "gravity": tr.gravity, "viscous": tr.viscous,
            "rigid_total": rigid, "coulomb": tr.coulomb, "total": tr.total}


def relative_difference(a: np.ndarray, b: np.ndarray, axis: int = 0, floor=0.0
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""Largest difference along ``axis`` and its size relative to the part.

    .. math:: r_j = \frac{\max_k |a_{kj} - b_{kj}|}
                        {\max(\max_k |a_{kj}|,\ \max_k |b_{kj}|,\ f_j)}

    with a floor :math:`f_j` (:func:`compare_swing` uses
    :data:`SCALE_FLOOR` times the joint's largest rigid-body torque, so that a
    part that is zero in exact arithmetic, e.g. the armature of a model
    without Je, is not measured against its own rounding noise). 0 when the
    denominator is 0 and the difference too.

    Returns:
        ``(max_abs_diff, scale, rel)`` per joint (``scale`` is the denominator).
    """
    diff = np.max(np.abs(a - b), axis=axis)
    scale = np.maximum(np.max(np.abs(a), axis=axis), np.max(np.abs(b), axis=axis))
    scale = np.maximum(scale, floor)
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.where(scale > 0, diff / np.where(scale > 0, scale, 1.0), np.where(diff > 0, np.inf, 0.0))
    return diff, scale, rel


def part_rows(name: str, omega: float, engine_parts: dict, pin_parts: dict, joints, parts) -> list[dict]:
    """Table rows ``(model, omega, part, joint, max_abs_diff, scale, rel)`` of one sampled trajectory.

    The floor of :func:`relative_difference` is :data:`SCALE_FLOOR` times each joint's
    largest rigid-body torque (Pinocchio's ``rigid_total``).
    """
    floor = SCALE_FLOOR * np.max(np.abs(pin_parts["rigid_total"]), axis=0)
    rows = []
    for part in parts:
        diff, scale, rel = relative_difference(engine_parts[part], pin_parts[part], floor=floor)
        for i, jn in enumerate(joints):
            rows.append({"model": name, "omega": omega, "part": part, "joint": jn,
                         "max_abs_diff": float(diff[i]), "scale": float(scale[i]), "rel": float(rel[i])})
    return rows


@dataclass(frozen=True)
class Comparison:
    """One engine against Pinocchio for one model along the paper's swing.

    Attributes:
        name: model name.
        joints: joint names (Pinocchio order).
        table: one row per ``(omega, part, joint)`` with ``max_abs_diff`` [N m], ``scale``
            (largest ``|part|`` [N m]) and ``rel`` = max_abs_diff / scale.
        coulomb: per-frequency Coulomb check (MuJoCo's :class:`~exopin.crosscheck.mujoco.CoulombCheck`);
            empty for an engine without joint Coulomb friction (Drake).
        read_damping_agrees, read_friction_agrees: the engine read the model's viscous and
            Coulomb coefficients as Pinocchio did (``read_friction_agrees`` is True for an
            engine that has no Coulomb friction to read).
        kinematic_error: largest body-position difference [m] between the engines.
        tau_c: Coulomb torque per joint [N m].
        mujoco_warnings: the engine's load warnings (collected, not printed).
        engine: one of :data:`ENGINES`.
        read_armature_agrees: the engine's reflected inertia equals exopin's Je.
        notes: one-line remarks for the report (what the engine does not model).
    """

    name: str
    joints: tuple[str, ...]
    table: pd.DataFrame
    coulomb: dict[float, Any]
    read_damping_agrees: bool
    read_friction_agrees: bool
    kinematic_error: float
    tau_c: np.ndarray = field(default_factory=lambda: np.zeros(0))
    mujoco_warnings: tuple[str, ...] = ()
    engine: str = "mujoco-urdf"
    read_armature_agrees: bool = True
    notes: tuple[str, ...] = ()

    @property
    def label(self) -> str:
        """Readable engine name (:data:`ENGINE_LABELS`)."""
        return ENGINE_LABELS.get(self.engine, self.engine)

    @property
    def warnings(self) -> tuple[str, ...]:
        """The engine's load warnings."""
        return self.mujoco_warnings

    def summary(self) -> pd.DataFrame:
        """Largest difference per part and joint over all frequencies (wide: one row per part)."""
        import pandas as pd

        g = self.table.groupby(["part", "joint"], sort=False)
        agg = g.agg(max_abs_diff=("max_abs_diff", "max"), rel=("rel", "max")).reset_index()
        rows = []
        for part in ALL_PARTS:
            sub = agg[agg["part"] == part]
            if sub.empty:
                continue
            row: dict[str, Any] = {"part": part, "exact": part in EXACT_PARTS}
            for _, r in sub.iterrows():
                row[f"abs_{r['joint']}"] = r["max_abs_diff"]
                row[f"rel_{r['joint']}"] = r["rel"]
            rows.append(row)
        return pd.DataFrame(rows)

    def max_exact_rel(self) -> float:
        """Largest relative difference of the :data:`EXACT_PARTS` (the pass/fail figure)."""
        t = self.table
        return float(t.loc[t["part"].isin(EXACT_PARTS), "rel"].max())

    def passed(self, tol: float = DEFAULT_TOLERANCE) -> bool:
        """Exact parts agree within ``tol`` relative and the URDF was read the same way."""
        return (self.max_exact_rel() <= tol and self.read_damping_agrees and self.read_friction_agrees
                and self.read_armature_agrees)

    def by_frequency(self) -> pd.DataFrame:
        """Per frequency and joint: largest relative difference of the exact parts, and the
        Coulomb difference (max abs [N m] and share of samples touched)."""
        import pandas as pd

        t = self.table
        rows = []
        for w in sorted(t["omega"].unique()):
            row: dict[str, Any] = {"omega": w}
            sub = t[(t["omega"] == w) & t["part"].isin(EXACT_PARTS)]
            for i, n in enumerate(self.joints):
                row[f"exact_rel_{n}"] = float(sub.loc[sub["joint"] == n, "rel"].max())
            c = self.coulomb.get(w)
            for i, n in enumerate(self.joints):
                if c is None:
                    continue
                row[f"coulomb_abs_{n}"] = float(c.max_abs_diff[i])
                row[f"coulomb_share_{n}"] = float(c.fraction[i])
            rows.append(row)
        return pd.DataFrame(rows)

    def coulomb_summary(self) -> dict[str, np.ndarray]:
        """Coulomb figures aggregated over frequencies (max, except ``fraction``: mean)."""
        cs = list(self.coulomb.values())
        if not cs:
            return {}
        return {
            "max_abs_diff": np.max([c.max_abs_diff for c in cs], axis=0),
            "fraction": np.mean([c.fraction for c in cs], axis=0),
            "outside_band": np.max([c.outside_band for c in cs], axis=0),
            "model_residual": np.max([c.model_residual for c in cs], axis=0),
            "lead_time": np.max([c.lead_time for c in cs], axis=0),
            "band": np.max([c.band for c in cs], axis=0),
        }

    def to_markdown(self, tol: float = DEFAULT_TOLERANCE) -> str:
        """A readable report (:func:`exopin.crosscheck.report.comparison_markdown`)."""
        from exopin.crosscheck.report import comparison_markdown

        return comparison_markdown(self, tol)


def reference_urdf_path(name: str = REFERENCE_ROBOT) -> Path:
    """Path of an example-robot-data URDF (default ``double_pendulum_simple``).

    Raises:
        ValidationError: if example-robot-data does not know the robot.
    """
    try:
        from example_robot_data.robots_loader import ROBOTS
    except ImportError:
        raise ValidationError("validate: the reference robot needs example-robot-data") from None
    if name not in ROBOTS:
        raise ValidationError(f"reference: unknown example-robot-data robot {name!r}")
    loader = ROBOTS[name]
    path = None
    try:  # from the loader's class attributes, without building the robot
        from example_robot_data import getModelPath

        rel = os.path.join(loader.path, loader.urdf_subpath, loader.urdf_filename)
        path = Path(getModelPath(rel)) / rel
    except (ImportError, AttributeError, OSError, TypeError, ValueError, RuntimeError):
        path = None
    if path is None or not path.is_file():
        path = Path(loader(verbose=False).df_path)
    return Path(os.path.realpath(path))


def reference_leg(name: str = REFERENCE_ROBOT) -> LegModel:
    """The example-robot-data reference model through :func:`exopin.leg.model.load_model`."""
    return load_model(reference_urdf_path(name), name=name)


def moving_joints(model):
    """``(velocity index, name)`` of every moving joint of a Pinocchio ``model``, in tree order.

    Raises:
        ValidationError: a joint with more than one degree of freedom (only revolute legs are checked).
    """
    from exopin.exceptions import ValidationError

    out = []
    for jid in range(1, model.njoints):
        j = model.joints[jid]
        if j.nv == 0:
            continue
        name = model.names[jid]
        if j.nv != 1 or j.nq != 1:
            raise ValidationError(f"urdf: joint {name!r} is not 1-DoF; only revolute legs are checked")
        out.append((j.idx_v, name))
    return out
