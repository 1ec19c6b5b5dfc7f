"""Radau collocation nodes and matrices against closed forms and numpy polynomials."""

import numpy as np
import pytest
from numpy.polynomial import legendre, polynomial

from lvctl.errors import InputError
from lvctl.trajectory.collocation import lagrange_matrices, lgr_nodes, radau_grid


def test_lgr_closed_forms():
    # Closed forms: n = 2 -> {-1, 1/3}, w = {1/2, 3/2}; n = 3 -> {-1, (1 -+ sqrt 6)/5},
    # w = {2/9, (16 + sqrt 6)/18, (16 - sqrt 6)/18} (Abramowitz and Stegun 25.4.31).
    tau, w = lgr_nodes(2)
    np.testing.assert_allclose(tau, [-1.0, 1.0 / 3.0], atol=1e-14)
    np.testing.assert_allclose(w, [0.5, 1.5], atol=1e-14)
    r6 = np.sqrt(6.0)
    tau, w = lgr_nodes(3)
    np.testing.assert_allclose(tau, [-1.0, (1 - r6) / 5, (1 + r6) / 5], atol=1e-14)
    np.testing.assert_allclose(w, [2 / 9, (16 + r6) / 18, (16 - r6) / 18], atol=1e-14)


@pytest.mark.parametrize("n", [1, 2, 4, 7, 12])
def test_lgr_roots_and_quadrature_exactness(n):
    tau, w = lgr_nodes(n)
    c = np.zeros(n + 1)
    c[n - 1] = c[n] = 1.0
    assert np.max(np.abs(legendre.legval(tau, c))) < 1e-12, "nodes are roots of P_n-1 + P_n"
    assert tau[0] == -1.0 and np.all(np.diff(tau) > 0) and tau[-1] < 1.0
    for k in range(2 * n - 1):  # exact to degree 2n - 2
        exact = (1.0 - (-1.0) ** (k + 1)) / (k + 1)
        assert abs(w @ tau**k - exact) < 1e-12, f"degree {k} integrated exactly"
    if 1 < n <= 4:  # and not beyond: degree 2n - 1 is not exact (error shrinks with n)
        k = 2 * n - 1
        assert abs(w @ tau**k - (1.0 - (-1.0) ** (k + 1)) / (k + 1)) > 1e-6


def test_lagrange_matrices_reproduce_polynomials():
    rng = np.random.default_rng(3)
    nodes = np.append(lgr_nodes(4)[0], 1.0)
    pts = np.concatenate([nodes, rng.uniform(-1.3, 1.3, 9)])
    coef = rng.normal(size=nodes.size)  # degree 4 through 5 nodes: exact
    L, D = lagrange_matrices(nodes, pts)
    y = polynomial.polyval(nodes, coef)
    np.testing.assert_allclose(L @ y, polynomial.polyval(pts, coef), atol=1e-12)
    np.testing.assert_allclose(D @ y, polynomial.polyval(pts, polynomial.polyder(coef)),
                               atol=1e-11)
    np.testing.assert_allclose(L[: nodes.size], np.eye(nodes.size), atol=1e-14)
    np.testing.assert_allclose(D.sum(axis=1), 0.0, atol=1e-12)  # constants have no slope


def test_radau_grid_collocation_is_exact_for_polynomial_states():
    # x(t) = t**3 on [0, T]: cubic, so order-3 collocation reproduces dx/dt = 3 t**2 exactly
    g = radau_grid(4, 3)
    T = 7.0
    t = g.fraction * T
    assert g.n_nodes == 13 and t[0] == 0.0 and t[-1] == T
    x = t**3
    for k in range(g.n_segments):
        cols = g.segment_columns(k)
        lhs = g.state_diff @ x[cols]
        rhs = g.dt_dtau_per_duration * T * 3.0 * t[cols][:-1] ** 2
        np.testing.assert_allclose(lhs, rhs, rtol=1e-12, atol=1e-10)
        # control of degree order-1 = 2: u = t**2 at the LGR nodes, extrapolated to the end
        u = t[cols][:-1] ** 2
        np.testing.assert_allclose(g.control_interp @ u, t[cols] ** 2, rtol=1e-12)
        np.testing.assert_allclose(g.control_diff @ u / (g.dt_dtau_per_duration * T),
                                   2.0 * t[cols], rtol=1e-11, atol=1e-12)


def test_bad_input_raises_input_error():
    with pytest.raises(InputError, match="n must be"):
        lgr_nodes(0)
    with pytest.raises(InputError, match="distinct"):
        lagrange_matrices([0.0, 0.0], [0.5])
    with pytest.raises(InputError, match="order"):
        radau_grid(3, 0)


def _collocate_decay(n_segments, order):
    """x' = -x, x(0) = 1 on [0, 1] by compressed Radau collocation: x(1)."""
    g = radau_grid(n_segments, order)
    h = g.dt_dtau_per_duration * 1.0
    A = np.zeros((g.n_nodes - 1, g.n_nodes))
    for k in range(n_segments):
        cols = g.segment_columns(k)
        rows = slice(k * order, (k + 1) * order)
        A[rows, cols] += g.state_diff
        A[rows, cols.start:cols.start + order] += h * np.eye(order)  # - h * f, f = -x
    x = np.linalg.solve(A[:, 1:], -A[:, 0])
    return x[-1]


@pytest.mark.parametrize("order", [2, 3])
def test_radau_collocation_has_order_2s_minus_1_at_segment_ends(order):
    # Radau IIA with s stages is of order 2 s - 1 (Hairer & Wanner, Solving ODEs II,
    # section IV.5): halving the step divides the end-point error by 2**(2 s - 1).
    err = [abs(_collocate_decay(n, order) - np.exp(-1.0)) for n in (4, 8)]
    ratio = err[0] / err[1]
    expected = 2.0 ** (2 * order - 1)
    assert abs(np.log2(ratio) - np.log2(expected)) < 0.15, (
        f"error ratio {ratio:.2f} on halving, expected about {expected:.0f}")
