"""Quadratic pencil roots vs closed forms and an independently built state-space form."""

import numpy as np
import pytest

from lvctl.errors import InputError
from lvctl.stability.pencil import quadratic_eigen


def _same_set(a, b, tol):
    a, b = list(a), list(b)
    assert len(a) == len(b), (a, b)
    for x in a:
        j = int(np.argmin([abs(x - y) for y in b]))
        assert abs(x - b[j]) < tol * max(1.0, abs(x)), (x, b[j])
        b.pop(j)


@pytest.mark.parametrize(("f_hz", "zeta"), [(1.2, 0.01), (8.14, 0.02), (0.4, 0.005), (3.0, -0.05)])
def test_one_dof_closed_form(f_hz, zeta):
    """m x'' + c x' + k x = 0: s = -zeta wn +/- j wn sqrt(1 - zeta^2)."""
    m = 7.3
    wn = 2 * np.pi * f_hz
    modes = quadratic_eigen([[m]], [[2 * zeta * wn * m]], [[wn**2 * m]], names=["q"])
    assert modes.eigenvalues.shape == (1,)
    s = modes.eigenvalues[0]
    assert abs(s - complex(-zeta * wn, wn * np.sqrt(1 - zeta**2))) < 1e-9 * wn
    assert abs(modes.frequencies_hz[0] - f_hz) < 1e-12 * f_hz
    assert abs(modes.damping[0] - zeta) < 1e-12
    assert modes.stable == (zeta > 0)


def test_overdamped_and_rigid_roots():
    modes = quadratic_eigen([[1.0]], [[5.0]], [[4.0]])  # s = -1, -4, both kept
    assert np.allclose(np.sort(modes.eigenvalues.real), [-4.0, -1.0], atol=1e-12)
    rigid = quadratic_eigen([[2.0]], [[0.0]], [[0.0]])  # double root at s = 0
    assert np.all(np.isnan(rigid.damping)) and not rigid.stable


def test_random_unsymmetric_against_first_order_form():
    """Against eig of [[0, I], [-M^-1 K, -M^-1 D]] (explicit inverse, numpy eigvals)."""
    rng = np.random.default_rng(7)
    n = 6
    M = np.eye(n) + 0.1 * rng.normal(size=(n, n))
    D = 0.2 * rng.normal(size=(n, n))
    K = np.diag(rng.uniform(1, 50, n)) + rng.normal(size=(n, n))  # feedback: unsymmetric
    modes = quadratic_eigen(M, D, K)
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ D]])
    ref = np.linalg.eigvals(A)
    ref = ref[ref.imag >= -1e-12]
    _same_set(modes.eigenvalues, ref, 1e-9)
    assert np.all(np.diff(modes.frequencies_hz) >= 0), "sorted by frequency"


def test_singular_mass_first_order_actuator():
    """x'' + kp x = g a, actuator tau a' + a = -kd x' (no inertia): a cubic."""
    kp, g, tau, kd = 4.0, 2.0, 0.05, 1.5
    M = np.diag([1.0, 0.0])
    D = np.array([[0.0, 0.0], [kd, tau]])
    K = np.array([[kp, -g], [0.0, 1.0]])
    modes = quadratic_eigen(M, D, K, names=["x", "a"])
    # characteristic polynomial (tau s + 1)(s^2 + kp) + g kd s
    ref = np.roots([tau, 1.0, kp * tau + g * kd, kp])
    ref = ref[ref.imag >= -1e-12]
    _same_set(modes.eigenvalues, ref, 1e-9)


def test_participation_identifies_coordinates():
    # uncoupled: each root lives entirely in its own coordinate
    K = np.diag([1.0, 100.0, 10000.0])
    modes = quadratic_eigen(np.eye(3), 0.01 * np.eye(3), K, names=["rigid", "slosh", "bend"])
    assert np.allclose(modes.participation, np.eye(3), atol=1e-12)
    # weak coupling: the dominant root of each coordinate is the nearby one, rows sum to 1
    Kc = K + 0.5 * (np.ones((3, 3)) - np.eye(3))
    mc = quadratic_eigen(np.eye(3), 0.01 * np.eye(3), Kc, names=["rigid", "slosh", "bend"])
    assert np.allclose(mc.participation.sum(axis=1), 1.0, atol=1e-12)
    for name, f in [("rigid", 1.0), ("slosh", 10.0), ("bend", 100.0)]:
        i = mc.dominant(name)
        assert abs(mc.frequencies_hz[i] * 2 * np.pi / f - 1) < 0.01
        assert mc.participation[i, mc.names.index(name)] > 0.99
    # participation equals |v_j|^2 / sum |v|^2 of the eigenvector, checked by hand
    for i, s in enumerate(mc.eigenvalues):
        P = s**2 * np.eye(3) + s * 0.01 * np.eye(3) + Kc
        _, _, vh = np.linalg.svd(P)
        v = vh[-1].conj()
        share = np.abs(v) ** 2 / np.sum(np.abs(v) ** 2)
        assert np.allclose(share, mc.participation[i], atol=1e-8)


def test_bad_input():
    with pytest.raises(InputError, match="shape"):
        quadratic_eigen(np.eye(2), np.eye(3), np.eye(2))
    with pytest.raises(InputError, match="non-finite"):
        quadratic_eigen(np.eye(2), np.eye(2), np.array([[1.0, np.nan], [0, 1]]))
    with pytest.raises(InputError, match="names"):
        quadratic_eigen(np.eye(2), np.eye(2), np.eye(2), names=["a"])
