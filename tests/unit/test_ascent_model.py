"""Planar ascent model: derivatives, atmosphere, angle-of-attack identities, rotation.

References: Mori (1999) eq. 17 (zero-lift attitude); U.S. Standard Atmosphere 1976.
"""

import math

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from lvctl.env.atmosphere import atmosphere_function, us76
from lvctl.env.wind import WindProfile, wind_angle_of_attack
from lvctl.models.ascent import OUTPUT_NAMES, Planet, ascent_model, atmosphere_bspline
from lvctl.trajectory.phases import rk4_step
from lvctl.trajectory.segments import vehicle_segments
from lvctl.vehicle import load_vehicle

WIND = ([0.0, 3000.0, 8000.0, 11000.0, 14000.0, 20000.0], [0.0, 8.0, 30.0, 45.0, 25.0, 5.0])


@pytest.fixture(scope="module")
def h1():
    return load_vehicle("h1_class")


@pytest.fixture(scope="module")
def model(h1):
    return ascent_model(h1, wind=WIND)


POINTS = [  # (x, theta, prop): low-speed kick, max-q region, upper atmosphere
    (np.array([300.0, 1.0, 60.0, 1.5, 1.3e5]), 1.48, np.array([2.4e6, 2.1e6, 900.0, 0.0])),
    (np.array([9000.0, 3000.0, 420.0, 1.0, 1.0e5]), 1.02, np.array([1.6e6, 1.4e6, 600.0, 0.0])),
    (np.array([60e3, 1e5, 2000.0, 0.4, 5e4]), 0.35, np.array([8.6e5, 7.6e5, 300.0, 0.0])),
]


def _fd_check(fun, w0, n_in, rel_step=1e-6, steps=None):
    """Central differences of fun(w) against its CasADi Jacobian, per-row scaled."""
    w = ca.MX.sym("w", n_in)  # the model's tables read their inputs by MX indexing
    J = ca.Function("J", [w], [ca.jacobian(fun(w), w)])
    Ja = np.asarray(J(w0))
    Jn = np.zeros_like(Ja)
    for k in range(n_in):
        h = rel_step * max(1.0, abs(w0[k])) if steps is None else steps[k]
        wp, wm = w0.copy(), w0.copy()
        wp[k] += h
        wm[k] -= h
        Jn[:, k] = (np.asarray(fun(wp)).ravel() - np.asarray(fun(wm)).ravel()) / (2 * h)
    scale = np.abs(Jn).max(axis=1, keepdims=True) + 1e-300
    err = np.abs(Ja - Jn) / scale
    return float(err.max())


@pytest.mark.parametrize("i", range(len(POINTS)))
def test_dynamics_and_outputs_jacobian_match_finite_differences(model, i):
    x0, th0, p0 = POINTS[i]

    def f(w):
        x, th = w[0:5], w[5]
        return ca.vertcat(model.rhs(x, th, p0), model.out(x, th, p0))

    err = _fd_check(f, np.append(x0, th0), 6)
    assert err < 1e-5, f"Jacobian vs central differences: {err:.2e} (row-scaled)"


def test_rk4_step_jacobian_matches_finite_differences(h1, model):
    F = rk4_step(model, h1.liftoff_mass_kg)
    par = np.array([1.0, 0.0, 37.0, 1.64e6, 1.463e6, 611.2, 0.0])
    z0 = np.array([0.9, 0.03, 0.42, 1.0, 0.71, 1.02])

    def f(w):
        return F(w[0:6], w[6], 40.0, w[7], par)

    err = _fd_check(f, np.append(z0, [math.radians(-0.4), 1.3]), 8)
    assert err < 1e-6, f"RK4-step Jacobian vs central differences: {err:.2e}"


def test_bspline_atmosphere_matches_us76():
    h = np.linspace(0.0, 86_000.0, 17_201)
    ref = us76(h)
    out = atmosphere_bspline().map(h.size)(h.reshape(1, -1))
    names = ("p_Pa", "rho_kg_m3", "a_m_s")
    for k, name in zip((1, 2, 3), names, strict=True):
        dev = np.max(np.abs(np.asarray(out[k]).ravel() / getattr(ref, name) - 1.0))
        assert dev < 1e-4, f"{name}: B-spline US76 deviates {dev * 100:.4f} % (limit 0.01 %)"
    smooth = atmosphere_function().map(h.size)(h.reshape(1, -1))
    dp = np.max(np.abs(np.asarray(out[1]).ravel() / np.asarray(smooth[1]).ravel() - 1.0))
    assert dp < 2e-4, f"B-spline vs the if_else spline of lvctl.env: pressure differs {dp:.2e}"


def test_angle_of_attack_identities(model):
    # alpha = theta - gamma + alpha_w (develop.md), zero-lift attitude gives alpha = 0
    for x0, th0, p0 in POINTS[:2]:
        y = dict(zip(OUTPUT_NAMES, np.asarray(model.out(x0, th0, p0)).ravel(), strict=True))
        assert y["alpha_rad"] == pytest.approx(th0 - x0[3] + y["alpha_w_rad"], abs=1e-12)
        th_zl = float(model.gamma_air(x0, float(model.wind(x0[0]))))
        y0 = np.asarray(model.out(x0, th_zl, p0)).ravel()
        assert abs(y0[2]) < 1e-12, "theta = gamma - alpha_w must give zero angle of attack"
        # equal but for the 1e-6 m/s airspeed floor along the body axis (alpha at lift-off)
        assert th_zl == pytest.approx(x0[3] - y["alpha_w_rad"], abs=1e-8)


def test_alpha_w_sign_and_small_angle_limit_agree_with_wind_module(model):
    # headwind (positive uprange, lvctl.env.wind) raises alpha; first order w sin(gamma) / V
    t = np.linspace(0.0, 10.0, 11)
    h = np.linspace(9000.0, 11000.0, 11)
    V = np.full(11, 800.0)
    g = np.full(11, 0.9)
    w = np.asarray(model.wind.map(11)(h.reshape(1, -1))).ravel()
    prof = WindProfile(altitude_m=np.asarray(WIND[0]), wind_m_s=np.asarray(WIND[1]))
    ref = wind_angle_of_attack(t, h, V, prof, gamma_rad=g).alpha_w_rad
    x = np.vstack([h, np.zeros(11), V, g, np.full(11, 1e5)])
    out = model.evaluate_outputs(x, g, np.zeros((4, 11)))
    assert np.all(out["alpha_w_rad"] > 0), "a headwind must give alpha_w > 0"
    # exact - first order = O((w/V)^2): here w/V < 0.06, so within 6 % of the value
    np.testing.assert_allclose(out["alpha_w_rad"], ref, rtol=0.06)
    exact = g - np.arctan2(V * np.sin(g), V * np.cos(g) + w)
    np.testing.assert_allclose(out["alpha_w_rad"], exact, rtol=1e-6)


def test_equatorial_coast_conserves_inertial_energy_and_momentum(h1):
    # due east on the equator the planar model is exact: a vacuum coast on a rotating
    # Earth must keep the inertial energy and angular momentum of model.orbit
    m = ascent_model(h1, latitude_rad=0.0, azimuth_rad=0.5 * math.pi, rotating=True)
    prop = np.zeros(4)

    def rhs(t, x):
        return np.asarray(m.dynamics(x, x[3], prop, 0.0)).ravel()

    x0 = np.array([400e3, 0.0, 7000.0, 0.05, 1000.0])
    sol = solve_ivp(rhs, (0.0, 1500.0), x0, method="DOP853", rtol=1e-12, atol=1e-9)
    o0 = np.asarray(m.orbit(x0)).ravel()
    o1 = np.asarray(m.orbit(sol.y[:, -1])).ravel()
    assert o1[2] == pytest.approx(o0[2], rel=1e-8), "inertial energy drifts"
    assert o1[3] == pytest.approx(o0[3], rel=1e-8), "inertial angular momentum drifts"


def test_nonrotating_circular_orbit_stays_circular(h1):
    pl = Planet()
    m = ascent_model(h1, rotating=False)
    r = pl.radius_m + 500e3
    v = math.sqrt(pl.mu_m3_s2 / r)
    x = np.array([500e3, 0.0, v, 0.0, 1000.0])
    xd = np.asarray(m.dynamics(x, 0.0, np.zeros(4), 0.0)).ravel()
    assert abs(xd[2]) < 1e-9 and abs(xd[3]) < 1e-12, "circular orbit: V and gamma constant"
    o = np.asarray(m.orbit(x)).ravel()
    assert o[4] == pytest.approx(500e3, abs=1e-3) and o[5] == pytest.approx(500e3, abs=1e-3)


@pytest.mark.parametrize("name", ["saturn_v_class", "h1_class"])
def test_segments_reproduce_mass_tables(name):
    v = load_vehicle(name)
    m = v.liftoff_mass_kg
    for seg in vehicle_segments(v):
        m -= seg.drop_kg
        dt = seg.t1_s - seg.t0_s
        m -= (seg.throttle0 + 0.5 * seg.throttle_rate_per_s * dt) * seg.mass_flow_kg_s * dt
        st = v.stages[seg.stage]
        # at each segment end, before the next drop, the table holds the same mass
        table = np.interp(seg.t1_s - 1e-9, st.mass.t_s, st.mass.mass_kg)
        assert m == pytest.approx(table, rel=2e-4), f"{name}: mass at {seg.t1_s} s"
