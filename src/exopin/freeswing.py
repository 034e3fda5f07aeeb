r"""Free swing of the unpowered leg: forward dynamics, modes and the transparency map.

The unpowered leg (:math:`\tau = 0` in eq. 3) obeys

.. math::

    M(q)\,\ddot q + C(q,\dot q)\,\dot q + G(q) + b\,\dot q + F_c = 0,

with ``M`` including the reflected inertia ``Je`` (armature), viscous
friction ``b`` and Coulomb friction :math:`F_c` of eq. 2. Pinocchio's
``aba`` (which honours ``model.armature``) gives :math:`\ddot q` when every
joint slides.

**Coulomb friction and sticking (event-based, exact).** A sliding joint has
:math:`F_{c,j} = \tau_{c,j}\,\mathrm{sgn}(\dot q_j)` with the sign held as a
*mode* variable over a segment, never re-evaluated from a velocity near 0,
so nothing chatters. A joint whose velocity reaches zero (a terminal event
of the integrator) sticks if the friction torque needed to hold it,

.. math::

    F_{c,S} = -\bigl(M_{SF}\,\ddot q_F + h_S(q,\dot q)\bigr),\qquad
    M_{FF}\,\ddot q_F = -\bigl(h_F + b_F\dot q_F + \tau_{c,F}\,s_F\bigr),\qquad
    h = C\dot q + G,

stays within :math:`|F_{c,j}| \le \tau_{c,j}` (static = kinetic friction, no
Stribeck effect); otherwise it reverses. A stuck joint breaks away (another
event) when :math:`|F_{c,j}|` reaches :math:`\tau_{c,j}`, in the direction of
the net torque. When several joints are at rest at once, the stick/slip
combination is the unique one consistent with the friction law (the
accelerations minimise the strictly convex
:math:`\tfrac12\ddot q^\top M\ddot q + \ddot q^\top(h + b\dot q) + \sum_j \tau_{c,j}|\ddot q_j|`);
the 3^k combinations are enumerated. With every joint stuck the leg is at
rest for good and the integration stops.

**Integrator.** ``scipy.integrate.solve_ivp`` with the 8th-order
Dormand-Prince method ``DOP853`` (adaptive step), ``rtol = 1e-10``,
``atol = 1e-12`` by default, restarted at every stick/slip event; the
output is the dense-output interpolant resampled on a uniform grid of step
``dt`` (default 1 ms). The dissipated energy
:math:`W = \int b\dot q^2 + \tau_c|\dot q|\,dt` is integrated alongside, so
:math:`E + W` is constant (energy balance), with
:math:`E = \tfrac12\dot q^\top M(q)\dot q + V(q)`. With friction off the
swing conserves :math:`E` to ~1e-10 relative over 10 s (tests hold 1e-6).

**Modes.** Linearised about hanging straight down (:func:`linear_modes`):
:math:`M_0 = M(0)` with Je, :math:`K = \partial G/\partial q\,(0)`,
:math:`B = \mathrm{diag}(b)`. The undamped natural frequencies solve
:math:`\det(K - \omega^2 M_0) = 0` (eq. 22 generalised); with damping, the
eigenvalues :math:`\lambda = -\zeta\omega_n \pm i\,\omega_d` of
:math:`\begin{bmatrix}0 & I\\ -M_0^{-1}K & -M_0^{-1}B\end{bmatrix}` give
the damped frequency :math:`\omega_d`, the damping ratio :math:`\zeta` and
the logarithmic decrement :math:`\delta = 2\pi\zeta/\sqrt{1-\zeta^2}`.
:func:`measure_modes` projects a simulated swing on the undamped mode shapes
:math:`\eta = \Phi^{-1} q` and measures each modal coordinate's damped
frequency (from the spacing of its extrema) and decrement (from the decay of
their magnitudes). For a single pendulum this is eq. 22 of the paper,
:math:`\omega_n = \sqrt{mgl/(ml^2 + J)}`, :math:`2\zeta\omega_n = b/(ml^2+J)`
(the paper prints :math:`m\dot\theta^2` for :math:`ml^2`, a typo).

Mass scaling alone leaves the natural frequencies unchanged only when
``Je = 0`` (then ``M`` and ``K`` scale together); with Je it is the ratio
``Je / (m l^2)`` that sets them, so scaling mass and Je together (the paper's
Fig. 10 cases) keeps them, and doubling Je alone lowers them.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from .design import EXOROBOWALKER, LegDesign
from .exceptions import ExopinError
from .model import LegModel, load_model

if TYPE_CHECKING:
    import matplotlib.figure
    import pandas as pd

RELEASES = ("hip", "knee", "mode1", "mode2")
"""Release shapes: hip raised with the knee straight; knee flexed with the thigh vertical;
the first or second linearised mode shape (largest joint angle = the release angle)."""
DEFAULT_DT = 1e-3
DEFAULT_RTOL = 1e-10
DEFAULT_ATOL = 1e-12
DEFAULT_METHOD = "DOP853"
MAX_DURATION = 3600.0
MAX_OUTPUT_SAMPLES = 5_000_000
MAX_SPACING_CHANGE = 0.25
"""Largest change of a half period (relative) within the run of extrema a mode is measured on."""
STICK_TOL = 1e-10
"""Relative slack of the stick test ``|F_c| <= tau_c (1 + STICK_TOL)``."""


class SimulationError(ExopinError, ValueError):
    """A free-swing parameter is out of range, or the integration failed."""


def _check(value, *, param: str, unit: str, low: float, high: float, low_open: bool = True) -> float:
    lo = "(" if low_open else "["
    accepted = f"a finite number in {lo}{low:g}, {high:g}] {unit}".rstrip()
    if isinstance(value, bool):
        raise SimulationError(f"{param}: must be {accepted}, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise SimulationError(f"{param}: must be {accepted}, got {value!r}") from None
    ok = math.isfinite(x) and x <= high and (x > low if low_open else x >= low)
    if not ok:
        raise SimulationError(f"{param}: must be {accepted}, got {value!r}")
    return x


def _as_leg(source) -> LegModel:
    if isinstance(source, LegModel):
        return source
    return load_model(EXOROBOWALKER if source is None else source)


# -- linearised modes --------------------------------------------------------------------

def linearise(leg: LegModel, q0=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""``(M, K, B)`` about ``q0`` (default hanging, ``q = 0``).

    ``M = M(q0)`` including Je, :math:`K = \partial G/\partial q` (Pinocchio's
    ``computeGeneralizedGravityDerivatives``, symmetrised), ``B = diag(b)``.
    """
    model = leg.model
    data = model.createData()
    q = np.zeros(model.nq) if q0 is None else np.asarray(q0, dtype=float)
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    K = np.array(pin.computeGeneralizedGravityDerivatives(model, data, q))
    K = 0.5 * (K + K.T)
    B = np.diag(np.asarray(model.damping, dtype=float))
    return M, K, B


@dataclass(frozen=True)
class LinearModes:
    r"""Modes of the leg linearised about hanging (see the module docstring).

    Attributes:
        omega_n: undamped natural frequencies [rad/s], ascending, from :math:`\det(K-\omega^2M)=0`.
        shapes: mode shapes as columns (M-orthonormal), ``q = shapes @ eta``.
        eigenvalues: the two eigenvalues of the damped state matrix belonging to each mode
            (a conjugate pair, or two reals when overdamped), shape (n_modes, 2).
        omega_d: damped frequency ``|Im lambda|`` [rad/s] (0 when overdamped).
        zeta: damping ratio (``-(l1 + l2) / (2 sqrt(l1 l2))``; >= 1 when overdamped).
        decrement: logarithmic decrement per period ``2 pi zeta / sqrt(1 - zeta^2)`` (inf if
            overdamped).
        M, K, B: the linearised matrices.
        left: per mode, the left eigenvector (row) of the state matrix for the first
            eigenvalue of its pair: ``z = left @ [q; qd]`` is that mode's complex modal
            coordinate, decoupled from the other modes in the linear regime even when the
            damping is not proportional.
    """

    omega_n: np.ndarray
    shapes: np.ndarray
    eigenvalues: np.ndarray
    omega_d: np.ndarray
    zeta: np.ndarray
    decrement: np.ndarray
    M: np.ndarray
    K: np.ndarray
    B: np.ndarray
    left: np.ndarray = field(default_factory=lambda: np.zeros((0, 0), dtype=complex))

    @property
    def oscillatory(self) -> np.ndarray:
        """Whether each mode oscillates (``zeta < 1``)."""
        return self.zeta < 1.0

    @property
    def damped_natural(self) -> np.ndarray:
        """``|lambda|`` of each mode's pair (``sqrt(l1 l2)``) [rad/s]."""
        return np.sqrt(np.real(self.eigenvalues[:, 0] * self.eigenvalues[:, 1]))


def _pair_eigenvalues(ev: np.ndarray, vecs: np.ndarray, shapes: np.ndarray, M: np.ndarray
                      ) -> list[tuple[int, int]]:
    """Group the 2n state eigenvalues into n index pairs, one per undamped mode.

    A complex eigenvalue pairs with its conjugate; real ones (overdamped) pair among
    themselves. Each eigenvector's position part ``u`` is expanded on the M-orthonormal
    undamped shapes (``c = Phi^T M u``); of all admissible pairings and assignments to
    modes, the one with the largest total share ``|c_i|^2 / |c|^2`` of each pair in its
    mode is kept, so a mode keeps its label (its shape) as damping grows. Pairs are
    returned in mode order, the eigenvalue with positive imaginary part first.
    """
    ev = np.asarray(ev, dtype=complex)
    n = shapes.shape[1]
    nv = M.shape[0]
    c = shapes.T @ M @ vecs[:nv]  # (modes, eigen)
    share = np.abs(c) ** 2
    share = share / np.maximum(share.sum(axis=0, keepdims=True), 1e-300)

    def pairings(items):
        if not items:
            yield []
            return
        a = items[0]
        for k in range(1, len(items)):
            rest = items[1:k] + items[k + 1:]
            for p in pairings(rest):
                yield [(a, items[k])] + p

    def is_cplx(x):
        return abs(x.imag) > 1e-12 * max(abs(x), 1.0)

    best, best_score = None, -math.inf
    for p in pairings(list(range(len(ev)))):
        if any((is_cplx(ev[a]) or is_cplx(ev[b])) and abs(ev[a] - np.conj(ev[b])) > 1e-8 * max(abs(ev[a]), 1.0)
               for a, b in p):
            continue
        for perm in itertools.permutations(range(n)):
            score = sum(share[m, a] + share[m, b] for (a, b), m in zip(p, perm))
            if score > best_score + 1e-12:
                best_score = score
                best = [None] * n
                for pair, m in zip(p, perm):
                    best[m] = pair
    if best is None:  # not reachable for real matrices
        raise SimulationError("linear modes: cannot pair the state-matrix eigenvalues")
    return [(a, b) if ev[a].imag >= ev[b].imag else (b, a) for a, b in best]


def linear_modes(leg: LegModel | LegDesign | str | None = None, *, damping: bool = True,
                 armature: bool = True) -> LinearModes:
    """Natural frequencies, damped frequencies, damping ratios and decrements about hanging.

    The linearisation is about ``q = 0``, the hanging rest of an exopin leg. For a URDF
    whose ``q = 0`` is not a stable equilibrium (e.g. example-robot-data's upright
    ``double_pendulum_simple``) ``K`` is not positive definite: ``omega_n`` is clipped to 0
    and the modes come out non-oscillatory (``zeta = inf``).

    Args:
        leg: a LegModel, a design, a URDF path/text, or None (standard design).
        damping: include the viscous ``b`` (otherwise ``omega_d = omega_n``, ``zeta = 0``).
        armature: include Je in ``M``.
    """
    import scipy.linalg

    leg = _as_leg(leg)
    M, K, B = linearise(leg)
    if not armature:
        M = M - np.diag(np.asarray(leg.model.armature, dtype=float))
    if not damping:
        B = np.zeros_like(B)
    return _modes_from_matrices(M, K, B, scipy_linalg=scipy.linalg)


def _modes_from_matrices(M, K, B, *, scipy_linalg=None) -> LinearModes:
    if scipy_linalg is None:
        import scipy.linalg as scipy_linalg
    w2, shapes = scipy_linalg.eigh(K, M)
    omega_n = np.sqrt(np.clip(w2, 0.0, None))
    nv = M.shape[0]
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((nv, nv)), np.eye(nv)], [-Minv @ K, -Minv @ B]])
    ev, V = np.linalg.eig(A)
    idx = _pair_eigenvalues(ev, V, shapes, M)
    pairs = np.array([[ev[a], ev[b]] for a, b in idx])
    left = np.linalg.inv(V)[[a for a, _ in idx]]
    prod = np.real(pairs[:, 0] * pairs[:, 1])
    wn_d = np.sqrt(np.clip(prod, 0.0, None))
    with np.errstate(divide="ignore", invalid="ignore"):
        zeta = np.where(wn_d > 0, -np.real(pairs[:, 0] + pairs[:, 1]) / (2 * wn_d), np.inf)
    zeta = np.where(np.abs(zeta) < 1e-14, 0.0, zeta)
    omega_d = np.abs(np.imag(pairs[:, 0]))
    omega_d = np.where(zeta < 1.0, omega_d, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        dec = np.where(zeta < 1.0, 2 * np.pi * zeta / np.sqrt(np.clip(1 - zeta**2, 0, None)), np.inf)
    # sign convention of the shapes: largest hip component positive (or first non-zero)
    for i in range(shapes.shape[1]):
        k = int(np.argmax(np.abs(shapes[:, i]) > 1e-12 * np.abs(shapes[:, i]).max()))
        if shapes[k, i] < 0:
            shapes[:, i] *= -1
    return LinearModes(omega_n, shapes, pairs, omega_d, zeta, dec, M, K, B, left)


# -- release ---------------------------------------------------------------------------------

def release_state(leg: LegModel, release_deg: float = 20.0, release: str = "hip") -> np.ndarray:
    """Joint angles [rad] the leg is released from (at rest).

    Args:
        leg: the model (two joints, hip then knee).
        release_deg: release angle [deg], in (0, 90].
        release: one of :data:`RELEASES`: ``"hip"`` (hip at the angle, knee straight),
            ``"knee"`` (thigh vertical, knee flexed by the angle), ``"mode1"``/``"mode2"``
            (a linearised mode shape whose largest joint angle is the release angle).
    """
    r = math.radians(_check(release_deg, param="release_deg", unit="deg", low=0.0, high=90.0))
    leg.require_leg()
    if release == "hip":
        return np.array([r, 0.0])
    if release == "knee":
        return np.array([0.0, r])
    if release in ("mode1", "mode2"):
        phi = linear_modes(leg, damping=False).shapes[:, int(release[-1]) - 1]
        return r * phi / np.abs(phi).max()
    raise SimulationError(f"release: must be one of {', '.join(RELEASES)}, got {release!r}")


# -- simulation ------------------------------------------------------------------------------

@dataclass(frozen=True)
class SwingEvent:
    """A stick/slip event: ``kind`` is ``"stick"``, ``"reverse"`` (velocity zero, no stick)
    or ``"breakaway"``; ``joint`` is the joint name."""

    t: float
    joint: str
    kind: str


@dataclass(frozen=True)
class FreeSwing:
    """A simulated free swing on a uniform time grid.

    Attributes:
        t: time [s], (n,).
        q, qd: joint angles [rad] and velocities [rad/s], (n, nv).
        energy: ``E = 1/2 qd' M qd + V`` [J] (V from Pinocchio, zero at the base height).
        dissipated: energy lost to friction since release [J].
        stuck: whether each joint is stuck by Coulomb friction, (n, nv).
        events: the stick/slip events.
        joint_names: joint names.
        name: model name.
        rest_time: time [s] from which every joint is stuck (None if never).
        settings: the integrator and friction settings used.
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    energy: np.ndarray
    dissipated: np.ndarray
    stuck: np.ndarray
    events: tuple[SwingEvent, ...]
    joint_names: tuple[str, ...]
    name: str
    rest_time: float | None
    settings: dict[str, Any] = field(default_factory=dict)

    @property
    def rest_energy(self) -> float:
        """Potential energy of the hanging rest state (``q = 0``) [J]."""
        return float(self.settings.get("rest_energy", 0.0))

    def energy_drift(self) -> float:
        r"""Largest :math:`|E(t) + W(t) - E(0)| / (E(0) - V(0))` (energy balance, relative to
        the initial energy above the hanging rest state)."""
        e0 = self.energy[0]
        scale = e0 - self.rest_energy
        bal = self.energy + self.dissipated - e0
        return float(np.max(np.abs(bal)) / scale) if scale > 0 else float(np.max(np.abs(bal)))

    @property
    def moved(self) -> bool:
        """Whether the leg left its release position at all."""
        return bool(np.any(np.abs(self.q - self.q[0]) > 1e-12))

    def frame(self) -> pd.DataFrame:
        """``t, q_<joint>..., qd_<joint>...`` [s, rad, rad/s] (``exopin freeswing`` CSV)."""
        import pandas as pd

        cols: dict[str, Any] = {"t": self.t}
        for i, n in enumerate(self.joint_names):
            cols[f"q_{n}"] = self.q[:, i]
        for i, n in enumerate(self.joint_names):
            cols[f"qd_{n}"] = self.qd[:, i]
        return pd.DataFrame(cols)


class _Dynamics:
    """Right-hand sides and mode logic of the free swing (one model)."""

    def __init__(self, leg: LegModel, coulomb: bool, viscous: bool):
        self.model = leg.model
        self.data = self.model.createData()
        self.nv = self.model.nv
        self.b = np.asarray(self.model.damping, dtype=float) * (1.0 if viscous else 0.0)
        self.tc = np.asarray(self.model.friction, dtype=float) * (1.0 if coulomb else 0.0)
        self.has_c = self.tc > 0

    def mass(self, q):
        M = pin.crba(self.model, self.data, q)
        return np.triu(M) + np.triu(M, 1).T

    def accel(self, q, qd, stuck, sign):
        """``(qdd, F_c)`` for a mode: ``stuck`` mask, ``sign`` of sliding Coulomb joints."""
        fc = np.where(stuck, 0.0, self.tc * sign)
        if not stuck.any():
            tau = -self.b * qd - fc
            return pin.aba(self.model, self.data, q, qd, tau), fc
        M = self.mass(q)
        h = pin.nonLinearEffects(self.model, self.data, q, qd)
        F = ~stuck
        qdd = np.zeros(self.nv)
        if F.any():
            rhs = -(h[F] + self.b[F] * qd[F] + fc[F])
            qdd[F] = np.linalg.solve(M[np.ix_(F, F)], rhs)
        fc = fc.copy()
        fc[stuck] = -(M[stuck] @ qdd + h[stuck])
        return qdd, fc

    def rhs(self, stuck, sign):
        def f(_t, y):
            nv = self.nv
            q, qd = y[:nv], y[nv:2 * nv]
            qdd, fc = self.accel(q, qd, stuck, sign)
            power = float(np.dot(self.b * qd, qd) + np.dot(np.where(stuck, 0.0, fc), qd))
            return np.concatenate([qd, qdd, [power]])
        return f

    def modes_at(self, q, qd, fixed_sign, forbid_stick=()):
        """Consistent stick/slip mode at a state where some Coulomb joints are at rest."""
        rest = [j for j in range(self.nv) if self.has_c[j] and qd[j] == 0.0]
        base_sign = np.where(fixed_sign != 0, fixed_sign, np.sign(qd))
        best, best_v = None, math.inf
        choices = []
        for j in rest:
            choices.append((1.0, -1.0) if j in forbid_stick else (0.0, 1.0, -1.0))
        for combo in itertools.product(*choices):
            stuck = np.zeros(self.nv, dtype=bool)
            sign = base_sign.copy()
            for j, c in zip(rest, combo):
                if c == 0.0:
                    stuck[j] = True
                    sign[j] = 0.0
                else:
                    sign[j] = c
            qdd, fc = self.accel(q, qd, stuck, sign)
            viol = 0.0
            for j, c in zip(rest, combo):
                if c == 0.0:
                    viol += max(0.0, abs(fc[j]) - self.tc[j] * (1 + STICK_TOL))
                else:
                    viol += max(0.0, -c * qdd[j])
            if viol == 0.0:
                return stuck, sign
            if viol < best_v:
                best, best_v = (stuck, sign), viol
        return best

    def events(self, stuck, sign):
        evs, meta = [], []
        nv = self.nv
        for j in range(nv):
            if not self.has_c[j]:
                continue
            if stuck[j]:
                for s in (1.0, -1.0):
                    def g(_t, y, j=j, s=s):
                        q, qd = y[:nv], y[nv:2 * nv]
                        _, fc = self.accel(q, qd, stuck, sign)
                        return self.tc[j] - s * fc[j]
                    g.terminal, g.direction = True, -1
                    evs.append(g)
                    meta.append((j, "breakaway", s))
            else:
                def g(_t, y, j=j):
                    return sign[j] * y[nv + j]
                g.terminal, g.direction = True, -1
                evs.append(g)
                meta.append((j, "zero", sign[j]))
        return evs, meta

    def energy(self, q, qd):
        M = self.mass(q)
        return 0.5 * float(qd @ M @ qd) + float(pin.computePotentialEnergy(self.model, self.data, q))


def simulate(leg: LegModel | LegDesign | str | None, q0=None, qd0=None, *, duration: float = 10.0,
             dt: float = DEFAULT_DT, coulomb: bool = True, viscous: bool = True,
             method: str = DEFAULT_METHOD, rtol: float = DEFAULT_RTOL, atol: float = DEFAULT_ATOL,
             max_events: int = 10_000) -> FreeSwing:
    """Forward dynamics of the unpowered leg from a release state.

    Args:
        leg: a LegModel, design, URDF path/text, or None (standard design).
        q0: release angles [rad] (default: :func:`release_state` with 20 deg at the hip).
        qd0: release velocities [rad/s] (default 0).
        duration: simulated time [s], in (0, 3600].
        dt: output step [s], in (0, 0.1]; the integrator's own steps are adaptive.
        coulomb, viscous: include the Coulomb / viscous friction of the model.
        method: a ``solve_ivp`` method (default ``"DOP853"``).
        rtol, atol: integrator tolerances.
        max_events: bound on stick/slip events (guards against Zeno behaviour).

    Returns:
        a :class:`FreeSwing`.

    Raises:
        SimulationError: for parameters out of range or a failed integration.
    """
    from scipy.integrate import solve_ivp

    leg = _as_leg(leg)
    duration = _check(duration, param="duration", unit="s", low=0.0, high=MAX_DURATION)
    dt = _check(dt, param="dt", unit="s", low=0.0, high=0.1)
    if duration / dt > MAX_OUTPUT_SAMPLES:
        raise SimulationError(f"dt: duration/dt must be at most {MAX_OUTPUT_SAMPLES} samples, "
                              f"got {duration / dt:.0f}")
    rtol = _check(rtol, param="rtol", unit="", low=0.0, high=1e-2)
    atol = _check(atol, param="atol", unit="", low=0.0, high=1e-2)
    nv = leg.model.nv
    q0 = release_state(leg) if q0 is None else np.asarray(q0, dtype=float).reshape(-1)
    qd0 = np.zeros(nv) if qd0 is None else np.asarray(qd0, dtype=float).reshape(-1)
    if q0.shape != (nv,) or qd0.shape != (nv,) or not (np.all(np.isfinite(q0)) and np.all(np.isfinite(qd0))):
        raise SimulationError(f"q0, qd0: must be {nv} finite numbers each [rad, rad/s]")

    dyn = _Dynamics(leg, coulomb, viscous)
    n_out = math.floor(duration / dt + 1e-9) + 1
    t_out = np.arange(n_out) * dt
    Y = np.empty((n_out, 2 * nv + 1))
    stuck_out = np.zeros((n_out, nv), dtype=bool)
    events: list[SwingEvent] = []
    names = leg.joint_names

    y = np.concatenate([q0, qd0, [0.0]])
    t = 0.0
    sign = np.where(dyn.has_c, np.sign(qd0), 0.0)
    stuck, sign = dyn.modes_at(y[:nv], y[nv:2 * nv], sign)
    k = 0  # next output index to fill
    rest_time = None
    n_ev = 0
    while k < n_out:
        if stuck.all():
            rest_time = t
            Y[k:] = y
            Y[k:, nv:2 * nv] = 0.0
            stuck_out[k:] = True
            break
        evs, meta = dyn.events(stuck, sign)
        sol = solve_ivp(dyn.rhs(stuck.copy(), sign.copy()), (t, duration), y, method=method,
                        rtol=rtol, atol=atol, events=evs or None, dense_output=True)
        if sol.status < 0:
            raise SimulationError(f"integration failed at t = {t:.6g} s: {sol.message}")
        t_end = float(sol.t[-1])
        j_out = int(np.searchsorted(t_out, t_end, side="right"))
        if j_out > k:
            Y[k:j_out] = sol.sol(t_out[k:j_out]).T
            stuck_out[k:j_out] = stuck
            k = j_out
        if sol.status == 0 or t_end >= duration:
            break
        # terminal event: which one fired first
        fired = [(float(te[0]), i) for i, te in enumerate(sol.t_events) if len(te)]
        _, i_ev = min(fired)
        j, kind, _s = meta[i_ev]
        y = sol.y_events[i_ev][0].copy()
        t = float(sol.t_events[i_ev][0])
        fixed = sign.copy()
        forbid: tuple[int, ...] = ()
        if kind == "zero":
            y[nv + j] = 0.0
            fixed[j] = 0.0
        else:  # breakaway
            forbid = (j,)
            fixed[j] = 0.0
        for i in range(nv):  # stuck joints stay exactly at rest
            if stuck[i]:
                y[nv + i] = 0.0
                fixed[i] = 0.0
        new_stuck, new_sign = dyn.modes_at(y[:nv], y[nv:2 * nv], fixed, forbid)
        if kind == "zero":
            events.append(SwingEvent(t, names[j], "stick" if new_stuck[j] else "reverse"))
        else:
            events.append(SwingEvent(t, names[j], "breakaway"))
        stuck, sign = new_stuck, new_sign
        n_ev += 1
        if n_ev > max_events:
            raise SimulationError(f"max_events: more than {max_events} stick/slip events before "
                                  f"t = {t:.6g} s (raise max_events or shorten duration)")
    q = Y[:, :nv]
    qd = Y[:, nv:2 * nv]
    W = Y[:, 2 * nv]
    E = np.array([dyn.energy(q[i], qd[i]) for i in range(n_out)])
    rest = dyn.energy(np.zeros(nv), np.zeros(nv))
    settings = {"method": method, "rtol": rtol, "atol": atol, "dt": dt, "duration": duration,
                "coulomb": coulomb, "viscous": viscous, "rest_energy": rest,
                "q0": q0.tolist(), "qd0": qd0.tolist()}
    return FreeSwing(t_out, q, qd, E, W, stuck_out, tuple(events), tuple(names), leg.name,
                     rest_time, settings)


def free_swing(leg: LegModel | LegDesign | str | None = None, release_deg: float = 20.0, *,
               release: str = "hip", duration: float = 10.0, dt: float = DEFAULT_DT,
               coulomb: bool = True, viscous: bool = True, **kw) -> FreeSwing:
    """``exopin freeswing``: release the leg at rest from ``release_deg`` and let it swing.

    See :func:`simulate` (integrator, friction treatment) and :func:`release_state`.
    """
    leg = _as_leg(leg)
    q0 = release_state(leg, release_deg, release)
    return simulate(leg, q0, duration=duration, dt=dt, coulomb=coulomb, viscous=viscous, **kw)


# -- measured modes --------------------------------------------------------------------------

@dataclass(frozen=True)
class ModeMeasurement:
    """What a simulated swing shows of one linearised mode.

    Attributes:
        mode: 1 or 2.
        omega_d: damped frequency [rad/s], ``pi / (mean spacing of the extrema)``
            (nan with fewer than 3 extrema).
        decrement: logarithmic decrement per period from a least-squares fit of
            ``ln|Re z_k|`` against ``t_k`` over the extrema (nan with fewer than 3).
        zeta: ``delta / sqrt(4 pi^2 + delta^2)``.
        extrema: number of extrema used.
        amplitude: ``|Re z|`` of the first extremum (modal units).
        loss_per_cycle: median drop of ``|Re z|`` per period (modal units; a constant drop is
            the mark of Coulomb friction, a constant ratio that of viscous friction).
        spacing_spread: standard deviation / mean of the half periods used (0 for a clean
            linear mode; large when a strongly damped mode is measured at a large amplitude,
            where the other mode's nonlinear leakage dominates after a few extrema).
    """

    mode: int
    omega_d: float
    decrement: float
    zeta: float
    extrema: int
    amplitude: float
    loss_per_cycle: float
    spacing_spread: float = math.nan

    @property
    def regular(self) -> bool:
        """Extrema evenly spaced (spread of the half periods below 5%): a clean measurement."""
        return bool(self.spacing_spread < 0.05)


def _extrema(t, x, moving, min_gap):
    """Times and values of the extrema of ``x`` (sign changes of its central difference)."""
    xd = np.gradient(x, t)
    sgn = np.sign(xd)
    idx = np.nonzero((sgn[:-1] * sgn[1:] < 0) & moving[:-1] & moving[1:])[0]
    tc = t[idx] - xd[idx] * (t[idx + 1] - t[idx]) / (xd[idx + 1] - xd[idx])
    # the value at the crossing: the parabola through three samples around it
    ec = np.empty(len(idx))
    for m, i in enumerate(idx):
        i0 = min(max(i - 1, 0), len(t) - 3)
        c = np.polyfit(t[i0:i0 + 3] - t[i], x[i0:i0 + 3], 2)
        ec[m] = np.polyval(c, tc[m] - t[i])
    keep_t, keep_e = [], []
    i = 0
    while i < len(tc):  # drop pairs of crossings closer than min_gap (wiggles)
        if i + 1 < len(tc) and tc[i + 1] - tc[i] < min_gap:
            i += 2
            continue
        keep_t.append(tc[i])
        keep_e.append(ec[i])
        i += 1
    return np.array(keep_t), np.array(keep_e)


def measure_modes(swing: FreeSwing, leg: LegModel | LegDesign | str | None = None,
                  modes: LinearModes | None = None, *, min_relative_amplitude: float = 1e-3
                  ) -> list[ModeMeasurement]:
    r"""Measure each mode's damped frequency and logarithmic decrement in a simulated swing.

    The simulated state :math:`x = [q;\ \dot q]` is projected on each mode's left
    eigenvector of the linearised state matrix, :math:`z_i = u_i^\top x` (exactly the
    mode's own coordinate in the linear regime, whatever the damping); the extrema of
    :math:`\mathrm{Re}\,z_i` (sign changes of its central difference, located by linear
    interpolation, values by a local parabola) are spaced by half a damped period and
    decay by :math:`e^{-\delta/2}` per half period. So ``omega_d = pi / spacing`` (a
    least-squares fit of the extremum times) and ``decrement`` from a least-squares fit of
    ``ln|Re z|`` at the extrema. Extrema below ``min_relative_amplitude`` times the first,
    or while the whole leg is stuck, are ignored, and so is everything after the first
    half period that departs by more than :data:`MAX_SPACING_CHANGE` from the earlier ones;
    an overdamped mode has no extrema (nan). For a strongly damped mode, release in its
    shape at a small angle (:func:`mode_table`) for a clean measurement.

    Args:
        swing: the simulated swing.
        leg: the model it was simulated with, unless ``modes`` is given.
        modes: linearised modes (default ``linear_modes(leg)``).
    """
    if modes is None:
        modes = linear_modes(_as_leg(leg))
    x = np.hstack([swing.q, swing.qd])
    moving = ~swing.stuck.all(axis=1)
    out = []
    for i in range(len(modes.omega_n)):
        if not modes.oscillatory[i]:
            out.append(ModeMeasurement(i + 1, math.nan, math.nan, math.nan, 0, 0.0, math.nan))
            continue
        z = x @ modes.left[i]
        xr = np.real(z) if np.abs(np.real(z)).max() >= np.abs(np.imag(z)).max() * 1e-3 else np.imag(z)
        w_ref = modes.omega_d[i]
        min_gap = 0.3 * math.pi / w_ref if w_ref > 0 else 0.0
        tk, ek = _extrema(swing.t, xr, moving, min_gap)
        a = np.abs(ek)
        if len(a):
            good = a >= min_relative_amplitude * a.max()
            tk, ek, a = tk[good], ek[good], a[good]
        # keep the regular run of extrema: stop where a half-period departs by more than
        # MAX_SPACING_CHANGE from the median of those before (the mode has decayed into
        # the other mode's nonlinear leakage)
        d = np.diff(tk)
        stop = len(tk)
        for k in range(1, len(d)):
            if abs(d[k] / np.median(d[:k]) - 1.0) > MAX_SPACING_CHANGE:
                stop = k + 1
                break
        tk, ek, a = tk[:stop], ek[:stop], a[:stop]
        amp0 = float(a[0]) if len(a) else 0.0
        if len(tk) < 3:
            out.append(ModeMeasurement(i + 1, math.nan, math.nan, math.nan, len(tk), amp0, math.nan))
            continue
        d = np.diff(tk)
        spread = float(np.std(d) / np.mean(d))
        kk = np.arange(len(tk))
        half = float(np.polyfit(kk, tk, 1)[0])
        wd = math.pi / half
        slope = float(np.polyfit(tk, np.log(a), 1)[0])
        dec = -slope * 2 * half
        zeta = dec / math.sqrt(4 * math.pi**2 + dec**2)
        loss = float(np.median(a[:-2] - a[2:])) if len(a) > 2 else math.nan
        out.append(ModeMeasurement(i + 1, wd, dec, zeta, len(tk), amp0, loss, spread))
    return out


def mode_table(leg: LegModel | LegDesign | str | None = None, *, release_deg: float = 1.0,
               release: str = "modes", duration: float = 10.0, coulomb: bool = False,
               label: str | None = None, **kw) -> pd.DataFrame:
    """Simulated against linearised modes for one leg, one row per mode.

    Columns: ``design, mode, omega_n`` (undamped, with Je), ``omega_d_lin, zeta_lin,
    decrement_lin`` (linearised, with b), ``omega_d_sim, decrement_sim, zeta_sim,
    extrema`` (measured), ``freq_rel_err = omega_d_sim / omega_d_lin - 1``,
    ``decrement_rel_err``.

    With ``release="modes"`` (default) each mode is measured in its own run, released
    in its mode shape (largest joint angle ``release_deg``), so a strongly damped mode
    is not buried under the other one; any other :data:`RELEASES` value measures both
    modes in one run. By default a small release (1 deg) without Coulomb friction,
    where the linearised model applies (Coulomb friction stops a small swing at once).
    """
    import pandas as pd

    leg = _as_leg(leg)
    lin = linear_modes(leg, damping=kw.get("viscous", True))
    nmodes = len(lin.omega_n)
    if release == "modes":
        meas = []
        for i in range(nmodes):
            if not lin.oscillatory[i]:
                meas.append(ModeMeasurement(i + 1, math.nan, math.nan, math.nan, 0, 0.0, math.nan))
                continue
            sw = free_swing(leg, release_deg, release=f"mode{i + 1}", duration=duration,
                            coulomb=coulomb, **kw)
            meas.append(measure_modes(sw, modes=lin)[i])
    else:
        sw = free_swing(leg, release_deg, release=release, duration=duration, coulomb=coulomb, **kw)
        meas = measure_modes(sw, modes=lin)
    rows = []
    for i, m in enumerate(meas):
        wl = float(lin.omega_d[i])
        dl = float(lin.decrement[i])
        rows.append({
            "design": label or leg.name, "mode": i + 1, "je_hip": float(leg.armature[0]),
            "ratio": float(leg.ratio[0]),
            "b_hip": float(leg.viscous[0]), "omega_n": float(lin.omega_n[i]),
            "omega_d_lin": wl, "zeta_lin": float(lin.zeta[i]), "decrement_lin": dl,
            "omega_d_sim": m.omega_d, "decrement_sim": m.decrement, "zeta_sim": m.zeta,
            "extrema": m.extrema,
            "freq_rel_err": (m.omega_d / wl - 1.0) if wl > 0 and math.isfinite(m.omega_d) else math.nan,
            "decrement_rel_err": ((m.decrement / dl - 1.0) if dl > 0 and math.isfinite(m.decrement)
                                  else math.nan),
        })
    return pd.DataFrame(rows)


def compare_designs(designs: dict[str, LegDesign] | None = None, *, release_deg: float = 1.0,
                    duration: float = 10.0, coulomb: bool = False, **kw) -> pd.DataFrame:
    """:func:`mode_table` for several designs (default: Je x {0, 0.5, 1, 2} at N = 50, 100, 160)."""
    import pandas as pd

    if designs is None:
        designs = default_comparison_designs()
    frames = [mode_table(d, release_deg=release_deg, duration=duration, coulomb=coulomb,
                         label=k, **kw) for k, d in designs.items()]
    return pd.concat(frames, ignore_index=True)


def default_comparison_designs(base: LegDesign = EXOROBOWALKER) -> dict[str, LegDesign]:
    """Je x {0, 0.5, 1, 2} of the standard Je at N = 50, 100, 160 (N sets b; Je set directly)."""
    je0 = base.je[0]
    out = {}
    for n in (50, 100, 160):
        for r in (0.0, 0.5, 1.0, 2.0):
            out[f"N={n}, Je={r:g}x"] = base.with_ratio(n).with_inertia(je0 * r)
    return out


# -- transparency map ------------------------------------------------------------------------

def breakaway_angle(leg: LegModel, tau_c, release: str = "hip") -> float:
    """Smallest release angle [deg] at which the leg leaves its release position at all.

    At rest, the leg stays put if gravity does not overcome static friction at any joint:
    ``|G_j(q0)| <= tau_c,j`` for all j (then "all stuck" is the unique consistent mode).
    Bisection on the release angle in (0, 90] deg; ``inf`` if it never moves there.
    """
    model = leg.model
    data = model.createData()
    tc = np.asarray(tau_c, dtype=float)

    def moves(deg):
        q = release_state(leg, deg, release)
        g = pin.computeGeneralizedGravity(model, data, q)
        return bool(np.any(np.abs(g) > tc))

    if not moves(90.0):
        return math.inf
    lo, hi = 0.0, 90.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if mid <= 0 or not moves(mid):
            lo = mid
        else:
            hi = mid
    return hi


def transparency_map(leg: LegModel | LegDesign | str | None = None, je=None, ratios=None, *,
                     release_deg: float = 20.0) -> pd.DataFrame:
    r"""Linearised natural frequencies over a grid of reflected inertia Je and gear ratio N.

    Je (both joints) is set directly and N sets the friction of eq. 2 (``b(N)``,
    ``tau_c(N)``), so the two are varied independently as in the paper's Figs. 5 and 10;
    the eq. 1 relation ``Je = (J_m + J_HD + J_F) N^2`` is one curve of the map
    (column ``je_eq1``). The rigid-body ``M`` and ``K`` come from ``leg`` once; the
    design's friction law is used (CSD-20 for a URDF without an exopin design).

    Columns: ``je, ratio, b, tau_c, je_eq1``, per mode ``omega_n{i}, omega_d{i}, zeta{i}``,
    and ``breakaway_deg`` (smallest hip release that moves the leg at all, from
    ``tau_c(N)``) and ``moves`` (whether a ``release_deg`` hip release moves it).
    """
    import pandas as pd

    from .friction import CSD20

    leg = _as_leg(leg)
    leg.require_leg()
    design = leg.design
    law = design.hip.law if design is not None else CSD20
    rotor = design.hip.rotor_inertia if design is not None else (1.81e-5 + 9e-6 + 2e-6)
    je = np.linspace(0.0, 1.5, 61) if je is None else np.asarray(je, dtype=float)
    ratios = np.linspace(30.0, 200.0, 69) if ratios is None else np.asarray(ratios, dtype=float)
    for n in ratios:
        law.check_ratio(float(n), param="ratio")
    if np.any(~np.isfinite(je)) or np.any(je < 0):
        raise SimulationError("je: must be finite numbers >= 0 kg m^2")
    M, K, _ = linearise(leg)
    M0 = M - np.diag(np.asarray(leg.model.armature, dtype=float))
    rows = []
    brk = {}
    for n in ratios:
        tc = law.coulomb(float(n))
        brk[float(n)] = breakaway_angle(leg, np.full(leg.nv, tc))
    for n in ratios:
        b = law.viscous(float(n))
        tc = law.coulomb(float(n))
        for J in je:
            lm = _modes_from_matrices(M0 + np.eye(leg.nv) * J, K, np.eye(leg.nv) * b)
            row = {"je": float(J), "ratio": float(n), "b": b, "tau_c": tc,
                   "je_eq1": rotor * float(n) ** 2}
            for i in range(leg.nv):
                row[f"omega_n{i + 1}"] = float(lm.omega_n[i])
                row[f"omega_d{i + 1}"] = float(lm.omega_d[i])
                row[f"zeta{i + 1}"] = float(lm.zeta[i])
            row["breakaway_deg"] = brk[float(n)]
            row["moves"] = bool(release_deg > brk[float(n)])
            rows.append(row)
    return pd.DataFrame(rows)


def plot_transparency_map(table: pd.DataFrame, *, design: LegDesign | None = EXOROBOWALKER,
                          simulated: pd.DataFrame | None = None) -> matplotlib.figure.Figure:
    """The transparency map: damped natural frequency of each mode over (N, Je).

    Panels (a), (b): filled contours of ``omega_d`` of modes 1 and 2 (grey where the
    mode is overdamped and does not oscillate), the eq. 1 curve ``Je = J_rot N^2``
    and the standard design. Modes are numbered by undamped frequency; near
    ``Je ~ 0.27 kg m^2`` (standard masses and lengths) the two undamped modes veer
    and exchange shapes (hip-dominant and knee-dominant), and since the knee-dominant
    one is the more damped, the overdamped region jumps from mode 2 to mode 1 there. Panel (c): undamped ``omega_n`` vs Je (independent of N),
    with simulated points if ``simulated`` (a :func:`compare_designs` table) is given.
    Panel (d): the smallest hip release angle that moves the unpowered leg at all
    (static Coulomb friction ``tau_c(N)`` against gravity).
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    je = np.sort(table["je"].unique())
    nn = np.sort(table["ratio"].unique())
    t = table.set_index(["je", "ratio"]).sort_index()
    fig, axes = plt.subplots(2, 2, figsize=(11, 8.5), constrained_layout=True)
    first_n = t.xs(nn[0], level="ratio")
    for i, axp in enumerate(axes[0]):
        Z = np.array([[t.loc[(j, n), f"omega_d{i + 1}"] for n in nn] for j in je])
        Zm = np.ma.masked_where(Z <= 0, Z)
        axp.set_facecolor("0.85")
        cs = axp.contourf(nn, je, Zm, levels=16, cmap="viridis")
        cl = axp.contour(nn, je, Zm, levels=cs.levels[::3], colors="k", linewidths=0.5)
        axp.clabel(cl, fmt="%.1f", fontsize=7)
        fig.colorbar(cs, ax=axp, label=f"mode {i + 1} damped frequency $\\omega_d$ [rad/s]")
        if "je_eq1" in table:
            eq1 = table.groupby("ratio")["je_eq1"].first().reindex(nn)
            ok = eq1.values <= je.max()
            axp.plot(nn[ok], eq1.values[ok], "w--", lw=1.5, label="eq. 1: $J_e = J_{rot} N^2$")
        gap = (first_n["omega_n2"] - first_n["omega_n1"]).to_numpy()
        j_veer = je[int(np.argmin(gap))]
        if 0 < j_veer < je.max():
            axp.axhline(j_veer, color="w", ls=":", lw=1, label=f"modes veer (Je = {j_veer:.2g})")
        if design is not None:
            axp.plot(design.hip.ratio, design.je[0], "r*", ms=12, label=design.name)
        axp.set_xlabel("gear ratio N (sets b(N), tau_c(N) of eq. 2)")
        axp.set_ylabel("reflected inertia $J_e$ [kg m$^2$]")
        axp.set_title(f"({'ab'[i]}) mode {i + 1} (by undamped frequency); grey: overdamped",
                      fontsize=10)
        axp.legend(loc="upper left", fontsize=8)
    ax3 = axes[1, 0]
    first = t.xs(nn[0], level="ratio")
    for i, style in enumerate(("-", "--")):
        ax3.plot(je, first.loc[je, f"omega_n{i + 1}"], style, color="k", lw=0.8,
                 label=f"mode {i + 1} undamped $\\omega_n$")
    show_n = (sorted(simulated["ratio"].unique()) if simulated is not None and "ratio" in simulated
              else [50.0, 100.0, 160.0])
    for c_i, n_show in enumerate(show_n):
        n_near = nn[np.argmin(np.abs(nn - n_show))]
        sub = t.xs(n_near, level="ratio")
        for i, style in enumerate(("-", "--")):
            wd = sub.loc[je, f"omega_d{i + 1}"].to_numpy()
            ax3.plot(je, np.where(wd > 0, wd, np.nan), style, color=f"C{c_i}",
                     label=f"N = {n_near:g}: $\\omega_d$ linearised" if i == 0 else None)
        if simulated is not None and len(simulated):
            sim = simulated[np.isclose(simulated["ratio"], n_show)]
            for i in (1, 2):
                si = sim[sim["mode"] == i]
                ax3.plot(si["je_hip"], si["omega_d_sim"], "o" if i == 1 else "s", mfc="none",
                         color=f"C{c_i}", label=f"N = {n_show:g}: simulated" if i == 1 else None)
    ax3.set_xlabel("reflected inertia $J_e$ [kg m$^2$]")
    ax3.set_ylabel("natural frequency [rad/s]")
    ax3.set_title("(c) solid: mode 1, dashed: mode 2; markers: free swing", fontsize=10)
    ax3.grid(alpha=0.3)
    ax3.legend(fontsize=7, ncol=2)
    ax4 = axes[1, 1]
    bk = table.groupby("ratio")["breakaway_deg"].first().reindex(nn)
    ax4.plot(nn, bk.values, "k-")
    ax4.set_xlabel("gear ratio N (hip raised, knee straight, released at rest)")
    ax4.set_ylabel("smallest hip release that moves the leg [deg]")
    ax4.set_title("(d) static Coulomb friction tau_c(N) against gravity", fontsize=10)
    ax4.grid(alpha=0.3)
    return fig


def plot_swing(swing: FreeSwing, modes: LinearModes | None = None, *, title: str | None = None
               ) -> matplotlib.figure.Figure:
    """Time response of a free swing: angles, velocities, and the energy balance."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True, constrained_layout=True)
    for i, n in enumerate(swing.joint_names):
        axes[0].plot(swing.t, np.degrees(swing.q[:, i]), label=n)
        axes[1].plot(swing.t, swing.qd[:, i], label=n)
        st = swing.stuck[:, i]
        if st.any():
            axes[0].fill_between(swing.t, 0, 1, where=st, transform=axes[0].get_xaxis_transform(),
                                 color=f"C{i}", alpha=0.12, lw=0, label=f"{n} stuck")
    axes[0].set_ylabel("angle [deg]")
    axes[1].set_ylabel("velocity [rad/s]")
    axes[2].plot(swing.t, swing.energy - swing.rest_energy, label="E (above hanging rest)")
    axes[2].plot(swing.t, swing.dissipated, label="dissipated W")
    axes[2].plot(swing.t, swing.energy + swing.dissipated - swing.rest_energy, "k:",
                 label=f"E + W (drift {swing.energy_drift():.1e})")
    axes[2].set_ylabel("energy [J]")
    axes[2].set_xlabel("time [s]")
    for a in axes:
        a.grid(alpha=0.3)
        a.legend(fontsize=8, loc="upper right")
    s = swing.settings
    fric = ", ".join(x for x, on in (("Coulomb", s.get("coulomb")), ("viscous", s.get("viscous"))) if on)
    head = title or f"Free swing of {swing.name}"
    sub = f"release {np.degrees(np.array(s.get('q0', [0, 0]))).round(2).tolist()} deg; friction: {fric or 'off'}"
    if modes is not None:
        sub += "; linearised omega_d = " + ", ".join(f"{w:.3g}" for w in modes.omega_d) + " rad/s"
    fig.suptitle(f"{head}\n{sub}", fontsize=10)
    return fig


# -- report section and viewer ---------------------------------------------------------------

def animation_frames(swing: FreeSwing, fps: float = 30.0) -> tuple[np.ndarray, np.ndarray]:
    """``(t, q)`` of a free swing resampled at ``fps`` frames per second, for the viewer."""
    fps = _check(fps, param="fps", unit="1/s", low=0.0, high=1000.0)
    t = np.arange(0.0, swing.t[-1] + 1e-12, 1.0 / fps)
    q = np.column_stack([np.interp(t, swing.t, swing.q[:, i]) for i in range(swing.q.shape[1])])
    return t, q


def freeswing_frames(leg: LegModel | LegDesign | str | None = None, release_deg: float = 20.0, *,
                     fps: float = 30.0, **kw) -> tuple[np.ndarray, np.ndarray]:
    """Simulate a free swing (:func:`free_swing`) and return ``(t, q)`` for the meshcat viewer."""
    return animation_frames(free_swing(leg, release_deg, **kw), fps)


@dataclass(frozen=True)
class ReportSection:
    """A report section: markdown, its main figure, every figure by name, and the tables.

    Attributes:
        markdown: the section text (markdown, starts with a ``##`` heading).
        figure: the main figure (Figs. 5 and 7 trends).
        tables: DataFrames behind it (``trends``; ``modes`` and ``map`` with ``transparency``).
        figures: every figure by name (``trends``, ``transparency_map``, ``release``).
    """

    markdown: str
    figure: Any
    tables: dict[str, Any]
    figures: dict[str, Any] = field(default_factory=dict)


def _trend_rows(cases: dict[str, LegDesign], release_deg: float, duration: float):
    rows = []
    for label, d in cases.items():
        mt = mode_table(d, release_deg=release_deg, duration=duration, label=label)
        row: dict[str, Any] = {"case": label}
        for _, r in mt.iterrows():
            i = int(r["mode"])
            row[f"omega_n{i}"] = r["omega_n"]
            row[f"omega_d{i}_lin"] = r["omega_d_lin"]
            row[f"omega_d{i}_sim"] = r["omega_d_sim"]
            row[f"zeta{i}_lin"] = r["zeta_lin"]
        rows.append(row)
    return rows


def _same(table, a: str, b: str) -> bool:
    ga = table[table["variable"] == a].sort_values("R")
    gb = table[table["variable"] == b].sort_values("R")
    if len(ga) != len(gb) or not len(ga):
        return False
    cols = [c for c in table.columns if c.endswith("_lin")]
    return bool(np.allclose(ga[cols].to_numpy(dtype=float), gb[cols].to_numpy(dtype=float),
                            rtol=1e-9, atol=1e-12, equal_nan=True))


def freeswing_report_section(base: LegDesign = EXOROBOWALKER, *,
                             factors=(0.5, 0.7071, 1.0, 1.4142, 2.0),
                             release_deg: float = 1.0, duration: float = 10.0,
                             transparency: bool = True) -> ReportSection:
    """The free-swing section of ``exopin reproduce``: simulated natural frequencies against
    the trends of the paper's Figs. 5 and 7.

    For each variable of Fig. 7 scaled by R (Je, friction through N = 100R with Je = 0,
    thigh, shank, both lengths; Je and lengths without friction, as the paper's
    isolated cases) the small-amplitude free swing (each mode released in its shape,
    :func:`mode_table`; Coulomb off: it would stop a small swing at once; viscous on
    where the case has friction) is simulated and its measured damped frequency compared
    with the linearised one. Fig. 5 is the Je row at R = 0.5, 1, 2.

    With ``transparency`` (default) the section also carries the transparency map
    (:func:`transparency_map`, :func:`plot_transparency_map`), the simulated-vs-linearised
    table over Je x {0, 0.5, 1, 2} and N = 50, 100, 160 (:func:`compare_designs`), and the
    20 deg release of ``base`` and of its N = 50 variant with every friction on.

    Returns:
        a :class:`ReportSection`.
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    import pandas as pd

    nf, ideal = base.without_friction(), base.ideal()
    variables = {
        "Je": lambda r: nf.scaled(inertia=r),
        "N = 100R": lambda r: base.with_ratio(100 * r).without_inertia(),
        "l_Thigh": lambda r: ideal.scaled(thigh=r),
        "l_Shank": lambda r: ideal.scaled(shank=r),
        "l_Thigh and l_Shank": lambda r: ideal.scaled(length=r),
    }
    rows = []
    for var, make in variables.items():
        for r in factors:
            for row in _trend_rows({f"{var} R={r:g}": make(r)}, release_deg, duration):
                row.update({"variable": var, "R": float(r)})
                rows.append(row)
    table = pd.DataFrame(rows)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    markers = {"Je": "o", "N = 100R": "d", "l_Thigh": "x", "l_Shank": "*", "l_Thigh and l_Shank": "s"}
    for i, ax in enumerate(axes):
        for var, g in table.groupby("variable", sort=False):
            lin_ = g[f"omega_d{i + 1}_lin"].to_numpy(dtype=float)
            ax.plot(g["R"], np.where(lin_ > 0, lin_, np.nan), "-", lw=1, color="0.6")
            ax.plot(g["R"], g[f"omega_d{i + 1}_sim"], markers[var], ls="none", label=var, ms=7)
        ax.set_xscale("log", base=2)
        ax.set_xlabel("factor R of the variable")
        ax.set_ylabel(f"mode {i + 1} damped natural frequency [rad/s]")
        ax.set_title(f"({'ab'[i]}) free swing, mode {i + 1} (markers: simulated; lines: linearised)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)

    def trend(var, col):
        g = table[table["variable"] == var].sort_values("R")
        v = g[col].to_numpy()
        v = v[np.isfinite(v)]
        if len(v) < 2:
            return "no oscillation"
        return "decreases" if np.all(np.diff(v) < 0) else ("increases" if np.all(np.diff(v) > 0) else "mixed")

    lm = linear_modes(load_model(base))
    li = linear_modes(load_model(ideal))
    errs = []
    for i in (1, 2):
        s, l_ = table[f"omega_d{i}_sim"], table[f"omega_d{i}_lin"]
        ok = np.isfinite(s) & (l_ > 0)
        errs.append(float(np.max(np.abs(s[ok] / l_[ok] - 1))) if ok.any() else math.nan)
    md = [
        "## Free swing: natural frequencies (Figs. 5 and 7 trends)",
        "",
        "The unpowered leg released at rest (forward dynamics, Pinocchio `aba` with Je as "
        "armature; `exopin freeswing`). Linearised about hanging: ideal pendulum "
        f"omega_n = {li.omega_n[0]:.3f}, {li.omega_n[1]:.3f} rad/s; with the standard Je "
        f"({base.je[0]:.4g} kg m^2) omega_n = {lm.omega_n[0]:.3f}, {lm.omega_n[1]:.3f} rad/s; "
        f"with b(N = {base.hip.ratio:g}) = {base.viscous[0]:.4g} N m s/rad the damping ratios are "
        f"{lm.zeta[0]:.2f}, {lm.zeta[1]:.2f} (" + ", ".join(
            "overdamped" if z >= 1 else f"omega_d = {w:.3f} rad/s" for z, w in zip(lm.zeta, lm.omega_d))
        + ").",
        "",
        (f"Small release (each mode released in its own shape, {release_deg:g} deg, {duration:g} s, "
        "Coulomb off, viscous as in each case): the measured damped frequency of each mode "
        "against the linearised one; "
        f"largest relative difference {errs[0]:.1e} (mode 1), {errs[1]:.1e} (mode 2)."),
        "",
        "| variable | R | mode 1 sim [rad/s] | mode 1 lin | mode 2 sim | mode 2 lin |",
        "|---|---|---|---|---|---|",
    ]
    for _, r in table.iterrows():
        cells = []
        for i in (1, 2):
            lin_, sim_ = r[f"omega_d{i}_lin"], r[f"omega_d{i}_sim"]
            if not lin_ > 0:
                cells += ["overdamped", "overdamped"]
            else:
                cells += [f"{sim_:.4f}" if math.isfinite(sim_) else "-", f"{lin_:.4f}"]
        md.append(f"| {r['variable']} | {r['R']:g} | " + " | ".join(cells) + " |")
    md += [
        "",
        "Trends (mode 1 / mode 2) against the paper:",
        (f"- Fig. 5 / Fig. 7 Je: natural frequency {trend('Je', 'omega_d1_sim')} / "
        f"{trend('Je', 'omega_d2_sim')} with Je (paper: \"the natural oscillation frequency of the "
        "system decreases as the joint apparent inertia increases\")."),
        (f"- Fig. 7 lengths: {trend('l_Thigh and l_Shank', 'omega_d1_sim')} / "
        f"{trend('l_Thigh and l_Shank', 'omega_d2_sim')} with both lengths, "
        f"{trend('l_Thigh', 'omega_d1_sim')} / {trend('l_Thigh', 'omega_d2_sim')} with the thigh, "
        f"{trend('l_Shank', 'omega_d1_sim')} / {trend('l_Shank', 'omega_d2_sim')} with the shank "
        "(paper: longer links lower the resonant frequency)."),
        (f"- Fig. 7 friction (N = 100R, Je = 0): the damped frequency {trend('N = 100R', 'omega_d1_sim')} / "
        f"{trend('N = 100R', 'omega_d2_sim')} with N: friction only damps the swing (viscous b(N) "
        "lowers omega_d = omega_n sqrt(1 - zeta^2); Coulomb tau_c(N) stops it). The paper's rising "
        "knee minimum-torque frequency with N is therefore not a resonance shift, as the paper "
        "itself argues (friction braking the thigh's inertial and Coriolis effect on the shank)."),
        *([] if not _same(table, "l_Thigh", "l_Shank") else [
            ("- Thigh and shank give the *same* natural frequencies: for point masses, the trace "
            "and determinant of M^-1 K, (m1 + m2) g (l1 + l2) / (m1 l1 l2) and "
            "(m1 + m2) g^2 / (m1 l1 l2), are symmetric in l1 and l2. The different thigh and "
            "shank curves of the paper's Fig. 7 (frequency of minimum torque) therefore come "
            "from the forced swing, not from a resonance shift.")]),
        (f"- The simulated frequencies differ from the linearised ones by the pendulum's "
        f"amplitude-dependent softening (it scales with the amplitude squared and does not "
        f"change with the output step): at {release_deg:g} deg, {errs[0]:.1e} / {errs[1]:.1e}."),
        ("- Mass alone (Je = 0, no friction) leaves the frequencies unchanged (M and K scale "
        "together); with Je it is Je/(m l^2) that counts, so the paper's heavy actuator "
        "(2m, 2Je) has the standard design's natural frequencies."),
    ]
    tables: dict[str, Any] = {"trends": table}
    figures: dict[str, Any] = {"trends": fig}
    if transparency:
        md += _transparency_markdown(base, tables, figures, release_deg, duration)
    return ReportSection("\n".join(md) + "\n", fig, tables, figures)


def _first_overdamped_ratio(leg: LegModel, tmap: pd.DataFrame) -> float | None:
    """Smallest N of the map at which a mode is overdamped with Je from eq. 1."""
    M, K, _ = linearise(leg)
    M0 = M - np.diag(np.asarray(leg.model.armature, dtype=float))
    for n, row in tmap.groupby("ratio").first().sort_index().iterrows():
        lm = _modes_from_matrices(M0 + np.eye(leg.nv) * row["je_eq1"], K, np.eye(leg.nv) * row["b"])
        if not lm.oscillatory.all():
            return float(n)
    return None


def _transparency_markdown(base: LegDesign, tables: dict, figures: dict, release_deg: float,
                           duration: float) -> list[str]:
    leg = load_model(base)
    modes = compare_designs(default_comparison_designs(base), release_deg=release_deg,
                            duration=duration)
    tmap = transparency_map(leg)
    tables["modes"], tables["map"] = modes, tmap
    figures["transparency_map"] = plot_transparency_map(tmap, design=base, simulated=modes)
    ok = modes["freq_rel_err"].notna()
    md = [
        "",
        "### Transparency map: natural frequency vs Je and N",
        "",
        ("Linearised damped natural frequency of each mode over reflected inertia Je (set "
         "directly) and gear ratio N (which sets b(N) and tau_c(N) of eq. 2); the eq. 1 curve "
         "Je = (J_m + J_HD + J_F) N^2 is where a real CSD-20 actuator sits. Free-swing check over "
         "Je x {0, 0.5, 1, 2} and N = 50, 100, 160 (each mode released in its shape, "
         f"{release_deg:g} deg, Coulomb off): {int(ok.sum())} oscillating modes measured, largest "
         f"frequency difference {np.nanmax(np.abs(modes['freq_rel_err'])):.1e}, largest decrement "
         f"difference {np.nanmax(np.abs(modes['decrement_rel_err'])):.1e} (relative); "
         f"{int((~ok).sum())} modes are overdamped in both."),
        "",
    ]
    rel_rows = []
    for label, d in (("standard", base), ("N = 50 (Je from eq. 1)", base.with_ratio(50))):
        lg = load_model(d)
        sw = free_swing(lg, 20.0, duration=duration)
        brk = breakaway_angle(lg, lg.coulomb)
        moved = np.degrees(np.abs(sw.q - sw.q[0]).max())
        reversals = sum(e.kind == "reverse" for e in sw.events)
        rest = f"at rest after {sw.rest_time:.2f} s" if sw.rest_time is not None else "still moving"
        rel_rows.append(f"- {label}: tau_c = {lg.coulomb[0]:.3g} N m; a hip release moves the leg "
                        f"only above {brk:.1f} deg; released at 20 deg it travels {moved:.1f} deg, "
                        f"reverses {reversals} time(s) and is {rest}.")
        if label == "standard":
            figures["release"] = plot_swing(sw, linear_modes(lg), title=f"Free swing of {base.name}, "
                                            "all friction on")
    md += ["With Coulomb friction on, the unpowered leg hardly swings at all:", ""] + rel_rows
    brk = tmap.groupby("ratio")["breakaway_deg"].first()
    n_od = _first_overdamped_ratio(leg, tmap)
    od_txt = (f"on the eq. 1 curve at least one mode is overdamped from N = {n_od:g} up"
              if n_od is not None else "no mode is overdamped on the eq. 1 curve")
    md += ["", ("So with this friction law the unpowered exoskeleton is far from transparent: "
                f"static friction alone holds the leg still for any hip release below "
                f"{brk.min():.1f}-{brk.max():.1f} deg (N = {brk.index.min():g}-{brk.index.max():g}), "
                f"{od_txt}, and only the reflected inertia Je moves the frequency of the "
                "oscillation that remains.")]
    return md
