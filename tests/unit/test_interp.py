"""Tests of lvctl.core.interp: smooth CasADi table interpolants."""

import casadi as ca
import numpy as np
import pytest
from scipy.optimize import brentq

from lvctl.errors import InputError
from lvctl.core.interp import evaluate_table, smooth_table, table_ppoly

# A Mach table shaped like a launch vehicle's C_N_alpha (per rad): flat subsonic,
# transonic peak near M = 1.1, decay supersonic. Plausible values, not from a paper;
# used only to exercise the interpolant.
MACH = np.array([0.0, 0.4, 0.6, 0.8, 0.9, 1.0, 1.1, 1.2, 1.4, 1.6, 2.0, 2.5, 3.0, 4.0, 6.0])
CNA = np.array([2.0, 2.02, 2.06, 2.2, 2.35, 2.6, 2.75, 2.7, 2.5, 2.35, 2.2, 2.1, 2.05, 2.0, 1.95])

IPOPT_QUIET = {"print_time": False, "ipopt.print_level": 0, "ipopt.sb": "yes"}


def _derivs(f):
    x = ca.SX.sym("x")
    y = f(x)
    d1 = ca.Function("d1", [x], [ca.jacobian(y, x)])
    d2 = ca.Function("d2", [x], [ca.jacobian(ca.jacobian(y, x), x)])
    return d1, d2


@pytest.mark.parametrize("method", ["cubic", "pchip", "makima"])
def test_matches_scipy_piecewise_cubic_and_its_derivatives(method):
    f = smooth_table("cna", MACH, CNA, method=method)
    pp = table_ppoly("cna", MACH, CNA, method=method)
    rng = np.random.default_rng(1)
    xq = np.concatenate([MACH, rng.uniform(MACH[0], MACH[-1], 200)])
    # exact algebra: the same polynomial pieces, evaluated in local coordinates
    assert np.allclose(evaluate_table(f, xq), pp(xq), rtol=0, atol=1e-12)
    assert np.allclose(evaluate_table(f, MACH), CNA, rtol=0, atol=1e-12), "interpolates the rows"
    d1, d2 = _derivs(f)
    xi = rng.uniform(MACH[0], MACH[-1], 50)
    g = np.array([float(d1(v)) for v in xi])
    h = np.array([float(d2(v)) for v in xi])
    assert np.allclose(g, pp.derivative()(xi), atol=1e-10), "AD gradient = analytic spline slope"
    assert np.allclose(h, pp.derivative(2)(xi), atol=1e-8), "AD Hessian = analytic curvature"
    # central finite differences, truncation error O(eps^2 * y''') ~ 1e-9
    eps = 1e-5
    fd = (evaluate_table(f, xi + eps) - evaluate_table(f, xi - eps)) / (2 * eps)
    assert np.allclose(g, fd, atol=1e-6), "AD gradient = central finite difference"


def test_cubic_is_c2_and_pchip_c1_across_knots():
    d1c, d2c = _derivs(smooth_table("c", MACH, CNA, method="cubic"))
    d1p, _ = _derivs(smooth_table("p", MACH, CNA, method="pchip"))
    e = 1e-9
    for xk in MACH[1:-1]:
        # at a knot the left and right pieces must agree in slope (both) and curvature (cubic)
        assert abs(float(d1c(xk - e)) - float(d1c(xk + e))) < 1e-6
        assert abs(float(d2c(xk - e)) - float(d2c(xk + e))) < 1e-5
        assert abs(float(d1p(xk - e)) - float(d1p(xk + e))) < 1e-6


def test_pchip_does_not_overshoot_the_transonic_peak():
    xq = np.linspace(MACH[0], MACH[-1], 3001)
    yp = evaluate_table(smooth_table("p", MACH, CNA, method="pchip"), xq)
    assert yp.max() <= CNA.max() + 1e-12 and yp.min() >= CNA.min() - 1e-12


def test_extrapolation_modes():
    pp = table_ppoly("c", MACH, CNA)
    slope_hi = float(pp.derivative()(MACH[-1]))
    slope_lo = float(pp.derivative()(MACH[0]))
    lin = smooth_table("lin", MACH, CNA, extrapolate="linear")
    const = smooth_table("const", MACH, CNA, extrapolate="constant")
    cub = smooth_table("cub", MACH, CNA, extrapolate="cubic")
    for dx in (0.5, 3.0):
        assert np.isclose(float(lin(MACH[-1] + dx)), CNA[-1] + slope_hi * dx, atol=1e-12)
        assert np.isclose(float(lin(MACH[0] - dx)), CNA[0] - slope_lo * dx, atol=1e-12)
        assert np.isclose(float(const(MACH[-1] + dx)), CNA[-1], atol=1e-12)
        assert np.isclose(float(cub(MACH[-1] + dx)), float(pp(MACH[-1] + dx)), atol=1e-10)
    d1, _ = _derivs(lin)
    # linear extrapolation is C1 at the table ends
    assert np.isclose(float(d1(MACH[-1] + 1e-9)), slope_hi, atol=1e-7)
    assert np.isclose(float(d1(MACH[-1] - 1e-9)), slope_hi, atol=1e-7)
    # casadi's own bspline interpolant returns 0 beyond the grid (the pitfall we avoid);
    # ours returns the tangent continuation, far from zero
    assert float(lin(MACH[-1] + 0.5)) > 1.0


def test_natural_bc_with_linear_extrapolation_is_globally_c2():
    f = smooth_table("n", MACH, CNA, bc="natural", extrapolate="linear")
    _, d2 = _derivs(f)
    for xe in (MACH[0], MACH[-1]):
        assert abs(float(d2(xe - 1e-9))) < 1e-6 and abs(float(d2(xe + 1e-9))) < 1e-6


def test_vector_table_sx_mx_and_numeric_agree():
    y = np.column_stack([CNA, 0.5 * MACH + 10.0, np.cos(MACH)])
    f = smooth_table("aero", MACH, y)
    assert f.size1_out(0) == 3
    xs, xm = ca.SX.sym("x"), ca.MX.sym("x")
    fs = ca.Function("fs", [xs], [f(xs), ca.jacobian(f(xs), xs)])
    fm = ca.Function("fm", [xm], [f(xm), ca.jacobian(f(xm), xm)])
    for v in (0.3, 1.05, 7.0):
        a, b = fs(v), fm(v)
        assert np.allclose(np.asarray(a[0]), np.asarray(b[0]), atol=1e-13)
        assert np.allclose(np.asarray(a[1]), np.asarray(b[1]), atol=1e-13)
    vals = evaluate_table(f, np.array([[0.3, 1.05], [2.0, 7.0]]))
    assert vals.shape == (2, 2, 3)
    assert np.isclose(vals[1, 0, 1], 0.5 * 2.0 + 10.0, atol=1e-12), "linear column reproduced"


def test_opti_maximum_of_table_is_where_the_spline_slope_vanishes():
    # table of sin(x) on a coarse grid: the optimiser must find the stationary point of
    # the interpolant itself (root of the analytic spline derivative), which is near pi/2
    xg = np.linspace(0.0, 3.0, 13)
    f = smooth_table("s", xg, np.sin(xg))
    pp = table_ppoly("s", xg, np.sin(xg))
    x_star = brentq(pp.derivative(), 1.0, 2.0, xtol=1e-14)
    opti = ca.Opti()
    x = opti.variable()
    opti.minimize(-f(x))
    opti.subject_to(opti.bounded(0.0, x, 3.0))
    opti.set_initial(x, 0.4)
    opti.solver("ipopt", IPOPT_QUIET)
    sol = opti.solve()
    assert abs(sol.value(x) - x_star) < 1e-7, "optimum at the spline's own stationary point"
    assert abs(sol.value(x) - np.pi / 2) < 2e-3, "and close to the true maximum of sin"


def test_opti_solution_in_the_extrapolated_range():
    # target value beyond the table: the linear continuation gives the closed-form answer
    f = smooth_table("c", MACH, CNA)
    pp = table_ppoly("c", MACH, CNA)
    s = float(pp.derivative()(MACH[-1]))
    target = CNA[-1] + s * 2.0  # reached at M = 8
    opti = ca.Opti()
    m = opti.variable()
    opti.minimize((f(m) - target) ** 2)
    opti.subject_to(opti.bounded(4.5, m, 20.0))
    opti.set_initial(m, 5.0)
    opti.solver("ipopt", IPOPT_QUIET)
    sol = opti.solve()
    assert abs(sol.value(m) - (MACH[-1] + 2.0)) < 1e-4


@pytest.mark.parametrize(
    ("x", "y", "match"),
    [
        ([0.0, 1.0, 1.0, 2.0], [1, 2, 3, 4], "strictly increasing; row 2"),
        ([0.0, 1.0, np.nan], [1, 2, 3], "x row 2"),
        ([0.0, 1.0, 2.0], [1, np.inf, 3], "y row 1"),
        ([0.0, 1.0, 2.0], [1, 2], "shape"),
        ([0.0], [1.0], "at least 2 rows"),
    ],
)
def test_bad_tables_raise_input_error_naming_the_row(x, y, match):
    with pytest.raises(InputError, match=match):
        smooth_table("cna_table", x, y)


def test_bad_options_raise():
    with pytest.raises(InputError, match="extrapolate"):
        smooth_table("t", MACH, CNA, extrapolate="zero")
    with pytest.raises(InputError, match="method"):
        smooth_table("t", MACH, CNA, method="quintic")
