r"""Batched inverse dynamics through the joint-torque regressor.

Inverse dynamics is linear in the dynamic parameters :math:`\pi` (10 per
body: mass, first moments, rotational inertia), the armature :math:`J_e`
and the friction coefficients:

.. math:: \tau = Y(q,\dot q,\ddot q)\,\pi + J_e \ddot q + \tau_c\,\mathrm{sgn}(\dot q) + b\,\dot q .

Along a phase-periodic trajectory (:mod:`exopin.trajectory`) the joint state
at frequency :math:`\omega` is :math:`(q_k, \omega s_{1,k}, \omega^2 s_{2,k})`
and the regressor splits exactly as

.. math:: Y(q_k, \omega s_1, \omega^2 s_2) = \omega^2\,[Y_M + Y_C]_k + [Y_G]_k,

with :math:`Y_G = Y(q,0,0)`, :math:`Y_M = Y(q,0,s_2) - Y_G` (inertial) and
:math:`Y_C = Y(q,s_1,0) - Y_G` (Coriolis/centrifugal). Pinocchio's
``computeJointTorqueRegressor`` is therefore called three times per phase
sample, once per kinematics, and every frequency and every mass / Je /
friction variant follows from one tensor product, evaluated in chunks to
bound memory. The per-sample RNEA of :mod:`exopin.dynamics` is the reference;
the two agree to rounding (tests check 1e-9 relative).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from .design import LegDesign
from .model import LegModel, load_model
from .trajectory import PhaseSamples

CHUNK_ELEMENTS = 4_000_000
"""Largest (designs x frequencies x samples x joints) block evaluated at once."""


@dataclass(frozen=True)
class Params:
    """Dynamic parameters of variants on one kinematics (leading axis: variants).

    Attributes:
        inertial: body parameters, shape (D, 10*nbodies), Pinocchio's ordering
            ``[m, mc_x, mc_y, mc_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]`` per body.
        armature: Je per joint, (D, nv).
        coulomb: tau_c per joint, (D, nv).
        viscous: b per joint, (D, nv).
    """

    inertial: np.ndarray
    armature: np.ndarray
    coulomb: np.ndarray
    viscous: np.ndarray

    @property
    def count(self) -> int:
        """Number of variants D."""
        return self.inertial.shape[0]

    @staticmethod
    def stack(items: list[Params]) -> Params:
        """Concatenate variants."""
        return Params(*(np.concatenate([getattr(p, f) for p in items], axis=0)
                        for f in ("inertial", "armature", "coulomb", "viscous")))


def model_params(leg: LegModel) -> Params:
    """The parameters of a loaded model (one variant)."""
    m = leg.model
    pi = np.concatenate([m.inertias[j].toDynamicParameters() for j in range(1, m.njoints)])
    return Params(pi[None], leg.armature[None], leg.coulomb[None], leg.viscous[None])


def design_params(design: LegDesign) -> Params:
    """The parameters of a design, for the kinematics of its lengths.

    Body 1 (thigh) carries the knee actuator's point mass at ``(0, 0, -l1)``,
    body 2 (shank) the ankle actuator's at ``(0, 0, -l2)``, as in the URDF
    template; :class:`Basis` checks this against the loaded model.
    """
    pis = []
    for mass, length in ((design.m1, design.thigh), (design.m2, design.shank)):
        inertia = pin.Inertia(mass, np.array([0.0, 0.0, -length]), np.zeros((3, 3)))
        pis.append(inertia.toDynamicParameters())
    return Params(np.concatenate(pis)[None], np.array([design.je]),
                  np.array([design.coulomb]), np.array([design.viscous]))


def kinematics_key(design: LegDesign) -> tuple[float, float, float]:
    """Designs with equal keys share a regressor basis."""
    return (design.thigh, design.shank, design.gravity)


@dataclass(frozen=True)
class Batch:
    """Torques of D variants at W frequencies over n samples, (D, W, n, nv) arrays."""

    omegas: np.ndarray
    total: np.ndarray
    ideal: np.ndarray
    qd: np.ndarray


@dataclass
class Basis:
    """Regressor basis of one kinematics along one phase-sampled trajectory.

    Attributes:
        leg: the model giving the kinematics.
        phase: the trajectory's phase samples.
        ym, yc, yg: inertial, Coriolis and gravity regressors, (n, nv, p).
    """

    leg: LegModel
    phase: PhaseSamples
    ym: np.ndarray = field(init=False)
    yc: np.ndarray = field(init=False)
    yg: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        model = self.leg.model
        data = model.createData()
        q, s1, s2 = self.phase.q, self.phase.s1, self.phase.s2
        n, nv = q.shape
        p = 10 * (model.njoints - 1)
        zero = np.zeros(nv)
        ym = np.empty((n, nv, p))
        yc = np.empty((n, nv, p))
        yg = np.empty((n, nv, p))
        reg = pin.computeJointTorqueRegressor
        for k in range(n):
            yg[k] = reg(model, data, q[k], zero, zero)
            ym[k] = reg(model, data, q[k], zero, s2[k])
            yc[k] = reg(model, data, q[k], s1[k], zero)
        ym -= yg
        yc -= yg
        self.ym, self.yc, self.yg = ym, yc, yg

    @classmethod
    def for_design(cls, design: LegDesign, phase: PhaseSamples) -> Basis:
        """Basis for a design's kinematics (checks :func:`design_params` against the URDF)."""
        leg = load_model(design)
        got = model_params(leg)
        want = design_params(design)
        if not np.allclose(got.inertial, want.inertial, rtol=1e-12, atol=1e-12):
            raise AssertionError("URDF template and engine.design_params disagree on body parameters")
        return cls(leg, phase)

    def parts(self, params: Params) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per-variant unit-frequency inertial, Coriolis and gravity torques, each (D, n, nv)."""
        pi = params.inertial
        inertial = np.einsum("knp,dp->dkn", self.ym, pi) + params.armature[:, None, :] * self.phase.s2
        coriolis = np.einsum("knp,dp->dkn", self.yc, pi)
        gravity = np.einsum("knp,dp->dkn", self.yg, pi)
        return inertial, coriolis, gravity

    def evaluate(self, params: Params, omegas) -> Batch:
        """Total and ideal torques of every variant at every frequency (no chunking)."""
        w = np.asarray(omegas, dtype=float)
        inertial, coriolis, gravity = self.parts(params)
        return evaluate_parts(self.phase, params, inertial, coriolis, gravity, w)

    def chunks(self, params: Params, omegas, max_elements: int = CHUNK_ELEMENTS):
        """Yield ``(slice, Batch)`` over variants so each block has at most ``max_elements``."""
        w = np.asarray(omegas, dtype=float)
        n, nv = self.phase.q.shape
        per_variant = max(1, len(w) * n * nv)
        step = max(1, max_elements // per_variant)
        for start in range(0, params.count, step):
            sl = slice(start, min(start + step, params.count))
            sub = Params(params.inertial[sl], params.armature[sl], params.coulomb[sl], params.viscous[sl])
            yield sl, self.evaluate(sub, w)


def evaluate_parts(phase: PhaseSamples, params: Params, inertial, coriolis, gravity, w) -> Batch:
    """Assemble torques at frequencies ``w`` from unit-frequency parts (D, n, nv)."""
    w2 = (w * w)[None, :, None, None]
    dyn = inertial + coriolis
    sgn = np.sign(phase.s1)
    qd = w[:, None, None] * phase.s1[None]  # (W, n, nv)
    total = (w2 * dyn[:, None] + gravity[:, None]
             + params.coulomb[:, None, None, :] * sgn
             + params.viscous[:, None, None, :] * qd[None])
    ideal_dyn = dyn - params.armature[:, None, :] * phase.s2
    ideal = w2 * ideal_dyn[:, None] + gravity[:, None]
    return Batch(w, total, ideal, np.broadcast_to(qd[None], total.shape))
