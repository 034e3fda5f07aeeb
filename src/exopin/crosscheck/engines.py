"""``exopin validate --engine``: the same leg in every engine, against Pinocchio.

=========  ==================================================================
engine     comparisons
=========  ==================================================================
mujoco     MuJoCo from exopin's MJCF and from the URDF + exopin's armature
           (inverse dynamics, part by part), and the free swing in MuJoCo
           from the MJCF against exopin's integrator
drake      Drake from the URDF with the root welded (inverse dynamics)
all        both
=========  ==================================================================

Each inverse-dynamics comparison runs the leg and (by default) example-robot-
data's ``double_pendulum_simple`` through the paper's swing; see
:mod:`exopin.crosscheck.mujoco`, :mod:`exopin.crosscheck.drake` and
:mod:`exopin.crosscheck.freeswing`. The markdown is
:mod:`exopin.crosscheck.report`'s.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from exopin.crosscheck.compare import DEFAULT_OMEGAS, DEFAULT_TOLERANCE, Comparison
from exopin.exceptions import ValidationError
from exopin.leg.model import LegModel, as_leg

ENGINE_CHOICES = ("mujoco", "drake", "all")
SWING_TOLERANCE = 1e-6
"""Largest accepted angle difference [rad] of the free swings."""


def check_engine(engine: str) -> tuple[str, ...]:
    """The engines an ``--engine`` value runs (``"all"``: MuJoCo and Drake), importing each.

    Raises:
        ValidationError: an unknown value, or a needed engine is not installed (the message
            says how to install it).
    """
    if engine not in ENGINE_CHOICES:
        raise ValidationError(f"engine: must be one of {', '.join(ENGINE_CHOICES)}, got {engine!r}")
    names = ("mujoco", "drake") if engine == "all" else (engine,)
    for name in names:
        if name == "mujoco":
            from exopin.crosscheck.mujoco import import_mujoco

            import_mujoco()
        else:
            from exopin.crosscheck.drake import import_drake

            import_drake()
    return names


@dataclass(frozen=True)
class EngineReport:
    """The comparisons of ``exopin validate --engine``.

    Attributes:
        comparisons: inverse dynamics, one per (model, engine).
        freeswings: free swings (MuJoCo from the MJCF against exopin).
        tol: accepted relative difference of the exact parts.
        swing_tol: accepted angle difference of the free swings [rad].
    """

    comparisons: tuple[Comparison, ...]
    freeswings: tuple = field(default_factory=tuple)
    tol: float = DEFAULT_TOLERANCE
    swing_tol: float = SWING_TOLERANCE

    def failures(self) -> list[str]:
        """One short phrase per failed check (empty when everything agrees)."""
        out = [f"{c.label} on {c.name} (exact parts {c.max_exact_rel():.3g} relative)"
               for c in self.comparisons if not c.passed(self.tol)]
        out += [f"the free swing of {f.name} in MuJoCo ({f.max_angle_diff:.3g} rad)"
                for f in self.freeswings if not f.max_angle_diff <= self.swing_tol]
        return out

    @property
    def passed(self) -> bool:
        """Every comparison within its tolerance."""
        return not self.failures()

    def to_markdown(self) -> str:
        """The report :func:`exopin.crosscheck.report.report` formats."""
        from exopin.crosscheck.report import report

        return report(list(self.comparisons), self.tol, list(self.freeswings), self.swing_tol)

    def table(self):
        """Every comparison's rows with an ``engine`` column (the ``-o`` CSV)."""
        import pandas as pd

        frames = []
        for c in self.comparisons:
            t = c.table.copy()
            t.insert(0, "engine", c.engine)
            frames.append(t)
        return pd.concat(frames, ignore_index=True)


def validate_engines(source=None, engine: str = "mujoco", omegas=DEFAULT_OMEGAS, n: int = 256, *,
                     reference: bool = True, freeswing: bool = True, solref=None, solimp=None,
                     tol: float = DEFAULT_TOLERANCE, swing_tol: float = SWING_TOLERANCE,
                     swing_duration: float = 5.0) -> EngineReport:
    """Run the leg through the engines ``engine`` names (see the module docstring).

    Args:
        source: anything :func:`exopin.leg.model.as_leg` accepts (None: the standard design).
        engine: ``"mujoco"``, ``"drake"`` or ``"all"``.
        omegas, n: the paper's swing frequencies [rad/s] and samples per period.
        reference: also run example-robot-data's ``double_pendulum_simple``.
        freeswing: also compare the free swing in MuJoCo (with a MuJoCo engine).
        solref, solimp: MuJoCo friction-loss constraint parameters of the leg.
        tol, swing_tol: accepted relative difference and free-swing angle difference [rad].
        swing_duration: free-swing length [s].
    """
    names = check_engine(engine)
    leg = source if isinstance(source, LegModel) else as_leg(source)
    models = [leg]
    if reference:
        from exopin.crosscheck.compare import reference_leg

        models.append(reference_leg())
    comps: list[Comparison] = []
    swings = []
    for i, m in enumerate(models):
        kw = {"solref": solref, "solimp": solimp} if i == 0 else {}
        if "mujoco" in names:
            from exopin.crosscheck.mujoco import compare_swing

            comps.append(compare_swing(m, omegas, n, source="mjcf", **kw))
            comps.append(compare_swing(m, omegas, n, source="urdf", **kw))
        if "drake" in names:
            from exopin.crosscheck.drake import compare_drake

            comps.append(compare_drake(m, omegas, n))
    if freeswing and "mujoco" in names:
        from exopin.crosscheck.freeswing import compare_free_swing

        swings.append(compare_free_swing(leg, duration=swing_duration))
    return EngineReport(tuple(comps), tuple(swings), tol, swing_tol)
