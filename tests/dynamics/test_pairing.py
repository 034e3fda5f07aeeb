"""Pairing the state eigenvalues with the undamped modes (exopin.dynamics.linear.pair_modes)."""

from __future__ import annotations

import numpy as np
import scipy.linalg

from exopin.dynamics.linear import modes_from_matrices, pair_modes


def _problem(b: float, coupling: float = 0.3):
    """A 2-DoF oscillator with distinct modes; viscous damping b on both joints."""
    M = np.array([[2.0, coupling], [coupling, 1.0]])
    K = np.array([[30.0, 0.0], [0.0, 40.0]])
    B = np.eye(2) * b
    w2, shapes = scipy.linalg.eigh(K, M)
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(M, K), -np.linalg.solve(M, B)]])
    ev, V = np.linalg.eig(A)
    return M, K, B, np.sqrt(w2), shapes, ev.astype(complex), V.astype(complex)


def test_light_damping_pairs_conjugates_in_the_mode_order_of_their_frequencies():
    M, K, B, wn, shapes, ev, V = _problem(0.05)
    for order in (np.arange(4), np.argsort(-np.abs(ev) - 1e-3 * ev.imag)):  # eig's order, and the high mode first
        e, v = ev[order], V[:, order]
        chosen = pair_modes(e[None], v[None], shapes[None], M[None])[0]
        for m, (a, b) in enumerate(chosen):
            assert np.isclose(e[a], np.conj(e[b]))  # a conjugate pair
            assert np.isclose(abs(e[a]), wn[m], rtol=1e-3)  # near the undamped frequency of its mode


def test_overdamped_real_eigenvalues_pair_among_themselves():
    M, K, B, wn, shapes, ev, V = _problem(80.0)
    assert np.all(np.abs(ev.imag) < 1e-9)  # every mode overdamped
    chosen = pair_modes(ev[None], V[None], shapes[None], M[None])[0]
    assert sorted(chosen.ravel().tolist()) == [0, 1, 2, 3]
    lm = modes_from_matrices(M, K, B)
    assert np.all(lm.zeta >= 1.0) and np.all(lm.omega_d == 0.0)
    # the pairs' products multiply to det(M^-1 K), the product of the undamped omega_n^2
    np.testing.assert_allclose(np.prod(np.real(lm.eigenvalues[:, 0] * lm.eigenvalues[:, 1])), np.prod(wn**2),
                               rtol=1e-9)


def test_a_stack_pairs_as_each_problem_alone_and_damping_keeps_the_labels():
    problems = [_problem(b) for b in (0.0, 0.5, 3.0, 80.0)]
    stack = [np.stack([p[i] for p in problems]) for i in (5, 6, 4, 0)]  # ev, V, shapes, M
    chosen = pair_modes(*stack)
    for k, p in enumerate(problems):
        alone = pair_modes(p[5][None], p[6][None], p[4][None], p[0][None])[0]
        np.testing.assert_array_equal(chosen[k], alone)
    # the mode labels follow the shapes: the damped frequencies stay ordered like the undamped ones
    wd = [modes_from_matrices(p[0], p[1], p[2]).omega_d for p in problems[:3]]
    assert all(w[0] < w[1] for w in wd)
    assert wd[0][0] > wd[1][0] > wd[2][0]  # damping lowers each mode's damped frequency
