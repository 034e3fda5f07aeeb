"""Computing the paper's figures: every number of every figure, from the library.

:func:`compute_figure` evaluates one :class:`~exopin.paper.figures.FigureSpec`
with the sweep API (regressor engine by default) and returns a
:class:`FigureData` whose :meth:`FigureData.frame` is the figure's tidy CSV.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from exopin.leg.design import EXOROBOWALKER, LegDesign
from exopin.exceptions import ParameterError
from exopin.analysis.metrics import METRICS, POWER_STATISTICS, TORQUE_STATISTICS
from exopin.dynamics.regressor import kinematic_model
from exopin.analysis.metrics import natural_frequencies
from exopin.analysis.sweep import SweepResult, evaluate, frequency_markers, minimum_frequencies, omega_grid
from exopin.dynamics.trajectory import DEFAULT_SAMPLES, PaperSwing
from exopin.paper.figures import FigureSpec

FIG7_GRID = (0.1, 10.0, 200)
"""Log-spaced grid on which Fig. 7's minima are bracketed before refinement."""


@dataclass(frozen=True)
class StudyConfig:
    """The assumptions of a reproduction (each one a parameter).

    Attributes:
        base: the standard design the figures vary (masses are an assumption: docs/conventions.md).
        trajectory: the swing (default: docs/conventions.md's, hip phase 180 deg, knee cosine form).
        samples: samples per period n.
        omegas: the frequency grid [rad/s] of the curves.
        derivative: ``"analytic"`` or ``"backward"`` (eqs. 19-20).
        torque_metric: the torque statistic the torque panels plot (``torque_rms``).
        power_metric: the power statistic the power panels plot (``power_rms``).
        engine: ``"regressor"`` or ``"reference"``.
    """

    base: LegDesign = EXOROBOWALKER
    trajectory: object = field(default_factory=PaperSwing)
    samples: int = DEFAULT_SAMPLES
    omegas: np.ndarray = field(default_factory=lambda: omega_grid(0.1, 10.0, 200))
    derivative: str = "analytic"
    torque_metric: str = "torque_rms"
    power_metric: str = "power_rms"
    engine: str = "regressor"

    def __post_init__(self) -> None:
        if self.torque_metric not in TORQUE_STATISTICS:
            raise ParameterError(f"torque statistic: must be one of {', '.join(TORQUE_STATISTICS)}, "
                                  f"got {self.torque_metric!r}")
        if self.power_metric not in POWER_STATISTICS:
            raise ParameterError(f"power statistic: must be one of {', '.join(POWER_STATISTICS)}, "
                                  f"got {self.power_metric!r}")

    def metric_of(self, quantity: str) -> str:
        """The metric a panel quantity (``db``, ``torque``, ``power``) plots."""
        return {"db": "magnitude_db", "torque": self.torque_metric, "power": self.power_metric}[quantity]

    def sweep_kwargs(self) -> dict:
        """Keyword arguments of :func:`exopin.analysis.sweep.evaluate` for this configuration."""
        return {"trajectory": self.trajectory, "samples": self.samples, "derivative": self.derivative,
                "engine": self.engine, "db_reference": self.base, "progress": False}

    def describe(self) -> dict[str, str]:
        """The assumptions as text, for the report."""
        b = self.base
        return {
            "standard design": f"l1 = {b.thigh:g} m, l2 = {b.shank:g} m, m_knee = {b.m1:g} kg, "
                               f"m_ankle = {b.m2:g} kg, N = {b.hip.ratio:g} (hip), {b.knee.ratio:g} (knee), "
                               f"Je = {b.je[0]:.5g} / {b.je[1]:.5g} kg m^2 (eq. 1)",
            "masses": "m_knee and m_ankle are not stated in the paper; the defaults were fitted to its four "
                      "Fig. 10 maxima (docs/conventions.md); see the mass sensitivity table",
            "trajectory": getattr(self.trajectory, "label", str(self.trajectory)),
            "samples per period": f"{self.samples} (t_k = k T/n, end point excluded)",
            "derivative rule": self.derivative + (" (exact)" if self.derivative == "analytic"
                                                  else " differences, eqs. 19-20"),
            "frequency grid": f"{self.omegas[0]:g} ... {self.omegas[-1]:g} rad/s, {len(self.omegas)} points",
            "torque panels": f"{self.torque_metric} over one period",
            "power panels": f"{self.power_metric} over one period (P = tau * qd)",
            "dB reference": "eq. 18 divides by the ideal pendulum (Je = 0, no friction) of the standard "
                            "design in every figure",
            "engine": self.engine,
        }


@dataclass
class FigureData:
    """The computed data of one figure.

    Attributes:
        spec: the figure.
        result: the sweep of its cases (curve figures).
        minfreq: Fig. 7: variable -> (len(factors), 2) frequencies of minimum magnitude torque
            [rad/s], NaN where the minimum lies on the grid's edge (no interior minimum).
        markers: w_hat_1n, w_hat_2n [rad/s] of the standard design.
    """

    spec: FigureSpec
    markers: np.ndarray
    result: SweepResult | None = None
    minfreq: dict[str, np.ndarray] = field(default_factory=dict)

    def curve(self, case_index: int, metric: str, joint: str) -> np.ndarray:
        """One curve of a curve figure."""
        assert self.result is not None
        return self.result.values[metric][case_index, :, self.result.joints.index(joint)]

    def frame(self) -> pd.DataFrame:
        """The figure's tidy table (its CSV)."""
        if self.spec.kind == "minfreq":
            rows = []
            for var, arr in self.minfreq.items():
                for i, r in enumerate(self.spec.factors):
                    for j, joint in enumerate(("hip", "knee")):
                        rows.append({"figure": self.spec.key, "variable": var, "factor": r,
                                     "design": self.spec.variants[var][i].name, "joint": joint,
                                     "omega_min": arr[i, j]})
            return pd.DataFrame(rows)
        df = self.result.frame()
        labels = {c.design.name: c.label for c in self.spec.cases}
        df.insert(0, "case", df["design"].map(labels))
        df.insert(0, "figure", self.spec.key)
        return df


def compute_figure(spec: FigureSpec, config: StudyConfig, markers: np.ndarray | None = None) -> FigureData:
    """Evaluate one figure under ``config``."""
    if markers is None:
        markers = study_markers(config)
    if spec.kind == "minfreq":
        grid = omega_grid(*FIG7_GRID, spacing="log")
        designs = [d for var in spec.variants.values() for d in var]  # every variant in one batch
        f = minimum_frequencies(designs, trajectory=config.trajectory, samples=config.samples,
                                derivative=config.derivative, grid=grid, db_reference=config.base)
        f = np.where((f <= grid[0]) | (f >= grid[-1]), np.nan, f)  # no interior minimum
        out, start = {}, 0
        for var, group in spec.variants.items():
            out[var], start = f[start:start + len(group)], start + len(group)
        return FigureData(spec, markers, minfreq=out)
    res = evaluate({c.design.name: c.design for c in spec.cases}, config.omegas, **config.sweep_kwargs())
    return FigureData(spec, markers, result=res)


def study_markers(config: StudyConfig) -> np.ndarray:
    """w_hat_1n, w_hat_2n of the base design (minimum torque amplitude of its ideal pendulum)."""
    return frequency_markers(config.base, trajectory=config.trajectory, samples=config.samples,
                             derivative=config.derivative)


def frequencies_table(config: StudyConfig) -> pd.DataFrame:
    """Natural frequencies of the base design: ideal, with Je; and the figure markers."""
    leg = kinematic_model(config.base)  # the design's model without rendering its URDF (same bits)
    ideal = natural_frequencies(leg, armature=False)
    with_je = natural_frequencies(leg, armature=True)
    markers = study_markers(config)
    return pd.DataFrame({
        "quantity": ["modal natural frequency 1 (ideal)", "modal natural frequency 2 (ideal)",
                     "modal natural frequency 1 (with Je)", "modal natural frequency 2 (with Je)",
                     "w_hat_1n (hip marker: min ideal torque amplitude)",
                     "w_hat_2n (knee marker: min ideal torque amplitude)"],
        "omega_rad_s": [ideal[0], ideal[1], with_je[0], with_je[1], markers[0], markers[1]],
    })


__all__ = ["StudyConfig", "FigureData", "compute_figure", "study_markers", "frequencies_table", "METRICS"]
