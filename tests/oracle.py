r"""The paper's closed form, written independently from the paper, and the tests of Pinocchio against it.

This module is the ORACLE of the suite (tests import it as ``import oracle as cf``). It imports nothing of exopin's
physics: every formula below is typed from Andrade & Bonato (2021),

* eq. 1:  Je = (J_m + J_HD + J_F) N^2,
* eq. 2:  tau_c(N) = 2.67 + 0.0167 N,  b(N) = 0.0003 N^2 - 0.0064 N - 0.0079,
* eq. 6-7: kinetic and potential energy T, V,
* eq. 10-13: M(q) (with Je on the diagonal), C(q, qd), G(q), F(N, qd),
* eq. 3:  tau = M qdd + C qd + G + F,
* eq. 14-17: the ideal reference tau_hat = M_hat qdd + C qd + G (Je = 0, no friction),

and docs/conventions.md's swing, theta1 = 20 deg sin(wt + 180 deg),
theta2 = 32.5 deg (1 - cos wt), with its analytic derivatives.

The oracle itself is checked two independent ways: against Newton's second
law for the two point masses (geometry of Fig. 2 / eq. 7, derived here) and
against Lagrange's equations (eq. 4) applied numerically to the paper's own
T and V (eqs. 6-7). Then Pinocchio's M(q), C(q, qd) qd and G(q) for the
generated URDF must equal eqs. 10-12 at 1,000 random states of random designs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# -- eq. 1 and eq. 2 (the paper's numbers) -------------------------------------------------

J_M = 1.81e-5
J_HD = 9.00e-6
J_F = 2.0e-6
GRAVITY = 9.81
PAPER_RATIOS = (30, 50, 80, 100, 160, 200)
JE_160 = 0.74496  # docs/conventions.md: Je(160); the paper rounds it to 0.745 kg m^2


def je_eq1(n, j_m=J_M, j_hd=J_HD, j_f=J_F):
    """Eq. 1: reflected inertia [kg m^2]."""
    return (j_m + j_hd + j_f) * np.asarray(n, float) ** 2


def tau_c_eq2(n):
    """Eq. 2: Coulomb friction torque [N m]."""
    return 2.67 + 0.0167 * np.asarray(n, float)


def b_eq2(n):
    """Eq. 2: viscous coefficient [N m s/rad]."""
    n = np.asarray(n, float)
    return 0.0003 * n**2 - 0.0064 * n - 0.0079


def b_root():
    """The positive root of b(N) = 0 (quadratic formula on eq. 2's coefficients)."""
    a, b, c = 0.0003, -0.0064, -0.0079
    return (-b + math.sqrt(b * b - 4 * a * c)) / (2 * a)


# -- the leg ---------------------------------------------------------------------------------

@dataclass(frozen=True)
class Leg:
    """Parameters of the paper's model (Fig. 2): l1 = thigh, l2 = shank, m1 = m_knee, m2 = m_ankle."""

    l1: float
    l2: float
    m1: float
    m2: float
    je1: float = 0.0
    je2: float = 0.0
    tc1: float = 0.0
    tc2: float = 0.0
    b1: float = 0.0
    b2: float = 0.0
    g: float = GRAVITY

    def ideal(self) -> Leg:
        """Eqs. 14-17: same masses and lengths, Je = 0, no friction."""
        return Leg(self.l1, self.l2, self.m1, self.m2, g=self.g)


def _split(x):
    x = np.asarray(x, float)
    return x[..., 0], x[..., 1]


def M_eq10(leg: Leg, q):
    """Eq. 10, shape (..., 2, 2)."""
    _, t2 = _split(q)
    c2 = np.cos(t2)
    m1, m2, l1, l2 = leg.m1, leg.m2, leg.l1, leg.l2
    M = np.empty(np.shape(t2) + (2, 2))
    M[..., 0, 0] = (m1 + m2) * l1**2 + leg.je1 + m2 * (2 * l1 * l2 * c2 + l2**2)
    M[..., 0, 1] = -m2 * (l1 * l2 * c2 + l2**2)
    M[..., 1, 0] = -m2 * (l1 * l2 * c2 + l2**2)
    M[..., 1, 1] = m2 * l2**2 + leg.je2
    return M


def M_hat_eq17(leg: Leg, q):
    """Eq. 17: the ideal mass matrix (eq. 10 without Je)."""
    return M_eq10(leg.ideal(), q)


def C_eq11(leg: Leg, q, qd):
    """Eq. 11, shape (..., 2, 2)."""
    _, t2 = _split(q)
    d1, d2 = _split(qd)
    h = leg.m2 * leg.l1 * leg.l2 * np.sin(t2)
    C = np.empty(np.shape(t2) + (2, 2))
    C[..., 0, 0] = -2 * h * d2
    C[..., 0, 1] = h * d2
    C[..., 1, 0] = h * d1
    C[..., 1, 1] = 0.0
    return C


def G_eq12(leg: Leg, q):
    """Eq. 12, shape (..., 2)."""
    t1, t2 = _split(q)
    g, m1, m2, l1, l2 = leg.g, leg.m1, leg.m2, leg.l1, leg.l2
    return np.stack([(m1 + m2) * l1 * g * np.sin(t1) + m2 * l2 * g * np.sin(t1 - t2),
                     -m2 * l2 * g * np.sin(t1 - t2)], axis=-1)


def F_eq13(leg: Leg, qd):
    """Eq. 13 (with eq. 2's law already evaluated into tc, b), sgn(0) = 0."""
    d1, d2 = _split(qd)
    return np.stack([leg.tc1 * np.sign(d1) + leg.b1 * d1,
                     leg.tc2 * np.sign(d2) + leg.b2 * d2], axis=-1)


def matvec(A, x):
    return np.einsum("...ij,...j->...i", A, np.asarray(x, float))


def parts_eq3(leg: Leg, q, qd, qdd) -> dict[str, np.ndarray]:
    """The terms of eq. 3: inertial M qdd, coriolis C qd, gravity G, viscous b qd, coulomb tau_c sgn(qd)."""
    d1, d2 = _split(qd)
    return {
        "inertial": matvec(M_eq10(leg, q), qdd),
        "coriolis": matvec(C_eq11(leg, q, qd), qd),
        "gravity": G_eq12(leg, q),
        "viscous": np.stack([leg.b1 * d1, leg.b2 * d2], axis=-1),
        "coulomb": np.stack([leg.tc1 * np.sign(d1), leg.tc2 * np.sign(d2)], axis=-1),
    }


def tau_eq3(leg: Leg, q, qd, qdd):
    """Eq. 3: driving torque."""
    return (matvec(M_eq10(leg, q), qdd) + matvec(C_eq11(leg, q, qd), qd) + G_eq12(leg, q)
            + F_eq13(leg, qd))


def tau_hat_eq14(leg: Leg, q, qd, qdd):
    """Eq. 14: the ideal double pendulum's torque."""
    return (matvec(M_hat_eq17(leg, q), qdd) + matvec(C_eq11(leg, q, qd), qd) + G_eq12(leg, q))


def K_eq12(leg: Leg):
    """dG/dq of eq. 12 at q = 0 (differentiated by hand: d sin(x)/dx = 1 at 0)."""
    g, m1, m2, l1, l2 = leg.g, leg.m1, leg.m2, leg.l1, leg.l2
    return np.array([[(m1 + m2) * l1 * g + m2 * l2 * g, -m2 * l2 * g],
                     [-m2 * l2 * g, m2 * l2 * g]])


def natural_frequencies(leg: Leg, armature: bool = True):
    """Roots of det(K - w^2 M(0)) = 0 by the 2x2 characteristic polynomial (no scipy)."""
    M = M_eq10(leg if armature else leg.ideal(), np.zeros(2))
    K = K_eq12(leg)
    # det(K - x M) = a x^2 + b x + c with x = w^2
    a = M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0]
    b = -(K[0, 0] * M[1, 1] + K[1, 1] * M[0, 0] - K[0, 1] * M[1, 0] - K[1, 0] * M[0, 1])
    c = K[0, 0] * K[1, 1] - K[0, 1] * K[1, 0]
    disc = math.sqrt(b * b - 4 * a * c)
    x = sorted(((-b - disc) / (2 * a), (-b + disc) / (2 * a)))
    return np.sqrt(np.array(x))


def T_eq6(leg: Leg, q, qd):
    """Eq. 6: kinetic energy with the decoupled apparent inertia."""
    _, t2 = _split(q)
    d1, d2 = _split(qd)
    c2 = np.cos(t2)
    m1, m2, l1, l2 = leg.m1, leg.m2, leg.l1, leg.l2
    return (0.5 * (m1 * l1**2 + leg.je1) * d1**2 + 0.5 * (m2 * l2**2 + leg.je2) * d2**2
            + 0.5 * m2 * ((l1**2 + 2 * l1 * l2 * c2 + l2**2) * d1**2
                          - 2 * (l1 * l2 * c2 + l2**2) * d1 * d2))


def V_eq7(leg: Leg, q):
    """Eq. 7: potential energy."""
    t1, t2 = _split(q)
    return (-(leg.m1 + leg.m2) * leg.g * leg.l1 * np.cos(t1)
            - leg.m2 * leg.g * leg.l2 * np.cos(t1 - t2))


def ankle_position(leg: Leg, q):
    """Ankle position (x forward, z up) of the geometry behind eq. 7: shank angle theta1 - theta2."""
    t1, t2 = _split(q)
    x = leg.l1 * np.sin(t1) + leg.l2 * np.sin(t1 - t2)
    z = -leg.l1 * np.cos(t1) - leg.l2 * np.cos(t1 - t2)
    return np.stack([x, z], axis=-1)


def newton_torque(leg: Leg, q, qd, qdd):
    """Joint torques from Newton's law on the two point masses (virtual work), plus Je qdd.

    tau_i = sum_k m_k (a_k + g e_z) . dp_k/dq_i + Je_i qdd_i, with p_k from the
    Fig. 2 geometry. Friction is not included.
    """
    t1, t2 = _split(q)
    d1, d2 = _split(qd)
    a1_, a2_ = _split(qdd)
    ph, phd, phdd = t1 - t2, d1 - d2, a1_ - a2_
    l1, l2 = leg.l1, leg.l2
    acc1 = np.stack([l1 * (np.cos(t1) * a1_ - np.sin(t1) * d1**2),
                     l1 * (np.sin(t1) * a1_ + np.cos(t1) * d1**2)], -1)
    acc2 = acc1 + np.stack([l2 * (np.cos(ph) * phdd - np.sin(ph) * phd**2),
                            l2 * (np.sin(ph) * phdd + np.cos(ph) * phd**2)], -1)
    dp1_dt1 = np.stack([l1 * np.cos(t1), l1 * np.sin(t1)], -1)
    dp2_dt1 = dp1_dt1 + np.stack([l2 * np.cos(ph), l2 * np.sin(ph)], -1)
    dp2_dt2 = -np.stack([l2 * np.cos(ph), l2 * np.sin(ph)], -1)
    gz = np.array([0.0, leg.g])
    f1 = leg.m1 * (acc1 + gz)
    f2 = leg.m2 * (acc2 + gz)
    tau1 = np.sum(f1 * dp1_dt1, -1) + np.sum(f2 * dp2_dt1, -1) + leg.je1 * a1_
    tau2 = np.sum(f2 * dp2_dt2, -1) + leg.je2 * a2_
    return np.stack([tau1, tau2], -1)


# -- the swing (docs/conventions.md) --------------------------------------------------------------------

A1 = math.radians(20.0)
PHI = math.radians(180.0)
A2 = math.radians(32.5)


def swing(t, w):
    """q, qd, qdd of theta1 = A1 sin(wt + phi), theta2 = A2 (1 - cos wt), each (n, 2)."""
    t = np.asarray(t, float)
    x = w * t
    q = np.stack([A1 * np.sin(x + PHI), A2 * (1 - np.cos(x))], -1)
    qd = np.stack([A1 * w * np.cos(x + PHI), A2 * w * np.sin(x)], -1)
    qdd = np.stack([-A1 * w**2 * np.sin(x + PHI), A2 * w**2 * np.cos(x)], -1)
    return q, qd, qdd


def sample_times(w, n):
    """t_k = k T / n, k = 0 ... n-1 (end point excluded)."""
    return (2 * math.pi / w) * np.arange(n) / n


def swing_samples(w, n):
    """The swing at t_k = k T / n with the exact zeros of the velocities (so sgn(0) = 0 holds there).

    qd_knee ~ sin(2 pi k / n) vanishes exactly when 2k/n is an integer; qd_hip ~ cos(2 pi k / n + pi)
    when 4k/n is an odd integer. Floating-point sin/cos leave ~1e-16 there instead.
    """
    k = np.arange(n)
    q, qd, qdd = swing(sample_times(w, n), w)
    qd[(2 * k) % n == 0, 1] = 0.0
    qd[((4 * k) % n == 0) & ((4 * k // n) % 2 == 1), 0] = 0.0
    return q, qd, qdd


def random_leg(rng, friction=True) -> Leg:
    """A random parameter set for the oracle's self-tests."""
    n1, n2 = rng.uniform(30, 200, 2)
    return Leg(l1=rng.uniform(0.2, 0.8), l2=rng.uniform(0.2, 0.8), m1=rng.uniform(0.2, 5),
               m2=rng.uniform(0.2, 5), je1=rng.uniform(0, 2), je2=rng.uniform(0, 2),
               tc1=float(tau_c_eq2(n1)) if friction else 0.0, tc2=float(tau_c_eq2(n2)) if friction else 0.0,
               b1=float(b_eq2(n1)) if friction else 0.0, b2=float(b_eq2(n2)) if friction else 0.0,
               g=GRAVITY)


def state_rel(got, want):
    """Largest per-state relative error: max_k max|got_k - want_k| / max|want_k|."""
    got, want = np.asarray(got, float), np.asarray(want, float)
    axes = tuple(range(1, want.ndim))
    return float(np.max(np.max(np.abs(got - want), axis=axes) / np.max(np.abs(want), axis=axes)))
