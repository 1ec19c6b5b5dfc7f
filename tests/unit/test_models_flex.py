"""The CasADi flexible model: Jacobians, conventions, loads, linearisation."""

import dataclasses
import control
import numpy as np
import pytest

from lvctl import examples
from lvctl.models.flex import pack_parameters
from lvctl.models.linearize import flex_model_for, linear_models, linearize
from lvctl.models.simulate import simulate_flex
from lvctl.models.slices import slice_data
from lvctl.vehicle.equipment import LoadStation


@pytest.fixture(scope="module")
def saturn():
    return examples.load("saturn_v_class")


def _fd_jacobian(fun, x0, h=1e-6):
    f0 = fun(x0)
    J = np.zeros((f0.size, x0.size))
    for k in range(x0.size):
        e = np.zeros_like(x0)
        e[k] = h * max(1.0, abs(x0[k]))
        J[:, k] = (fun(x0 + e) - fun(x0 - e)) / (2 * e[k])
    return J


def test_jacobians_match_finite_differences(saturn):
    sd = slice_data(saturn, [75.0])
    fm = flex_model_for(sd)
    p = pack_parameters(sd)[:, 0]
    rng = np.random.default_rng(0)
    nx = len(fm.state_names)
    x0 = 1e-2 * rng.standard_normal(nx)
    u0 = np.array([0.01, 0.02])
    import casadi as ca

    xs, us = ca.SX.sym("x", nx), ca.SX.sym("u", 2)
    jac = ca.Function("j", [xs, us], [ca.jacobian(fm.f(xs, us, p), xs),
                                      ca.jacobian(fm.h(xs, us, p), ca.vertcat(xs, us))])
    Jf, Jh = (np.asarray(m) for m in jac(x0, u0))

    def f(x):
        return np.asarray(fm.f(x, u0, p)).ravel()

    def h(xu):
        return np.asarray(fm.h(xu[:nx], xu[nx:], p)).ravel()

    Jf_fd = _fd_jacobian(f, x0)
    Jh_fd = _fd_jacobian(h, np.concatenate([x0, u0]))
    scale_f = np.abs(Jf).max(axis=1, keepdims=True) + 1e-30
    scale_h = np.abs(Jh).max(axis=1, keepdims=True) + 1e-30
    assert np.abs((Jf - Jf_fd) / scale_f).max() < 1e-6, "CasADi Jacobian of f vs central FD"
    assert np.abs((Jh - Jh_fd) / scale_h).max() < 1e-6, "CasADi Jacobian of h vs central FD"


def _rigid_vehicle(v):
    st = dataclasses.replace(v.stages[0], engine_mass_kg=0.0, engine_inertia_kg_m2=0.0)
    return dataclasses.replace(v, stages=(st,))


def test_rigid_rows_follow_reference_conventions(saturn):
    v = _rigid_vehicle(saturn)
    sd = slice_data(v, [75.0], n_modes=0, slosh=False)
    lm = linear_models(sd)
    A, B = lm.A[0], lm.B[0]
    ix = {n: i for i, n in enumerate(lm.state_names)}
    m, inertia, xcg = sd.mass_kg[0], sd.inertia_kg_m2[0], sd.x_cg_m[0]
    V = sd.flight.speed_m_s[0]
    Z_alpha = sd.normal_force_slope_N[0] / m
    mu_alpha = sd.normal_force_slope_N[0] * (sd.x_cp_m[0] - xcg) / inertia
    mu_beta = sd.control_thrust_N[0] * (xcg - 0.0) / inertia
    Z_beta = -sd.control_thrust_N[0] / m
    Z_theta = (sd.thrust_N[0] - sd.axial_force_N[0]) / m
    # REFERENCE.md section 1: theta'' = mu_alpha alpha + mu_beta beta,
    # z'' = Z_theta theta + Z_alpha alpha + Z_beta beta, alpha = theta - z'/V + alpha_w
    r_th, r_z = ix["theta_dot"], ix["z_dot"]
    expect = {
        (r_th, ix["theta"]): mu_alpha, (r_th, ix["z_dot"]): -mu_alpha / V,
        (r_th, ix["beta"]): mu_beta,
        (r_z, ix["theta"]): Z_theta + Z_alpha, (r_z, ix["z_dot"]): -Z_alpha / V,
        (r_z, ix["beta"]): Z_beta,
    }
    for (r, c), val in expect.items():
        assert A[r, c] == pytest.approx(val, rel=1e-9), (lm.state_names[r], lm.state_names[c])
    assert B[r_th, 1] == pytest.approx(mu_alpha, rel=1e-9)
    assert B[r_z, 1] == pytest.approx(Z_alpha, rel=1e-9)
    # signs fixed by the conventions
    assert Z_beta < 0 < mu_beta and mu_alpha > 0 and Z_alpha > 0
    # accelerometer at the cg reads Z_alpha alpha + Z_beta beta (no Z_theta theta term)
    C = lm.C[0]
    iy = lm.output_names.index("a_acc")
    xa = sd.sensors_m[0]
    assert C[iy, ix["beta"]] == pytest.approx(Z_beta + (xa - xcg) * mu_beta, rel=1e-9)
    assert C[iy, ix["theta"]] == pytest.approx(Z_alpha + (xa - xcg) * mu_alpha, rel=1e-9)


def test_rigid_divergence_root_is_the_cubic(saturn):
    v = _rigid_vehicle(saturn)
    sd = slice_data(v, [75.0], n_modes=0, slosh=False)
    lm = linear_models(sd)
    m, inertia, xcg, V = sd.mass_kg[0], sd.inertia_kg_m2[0], sd.x_cg_m[0], sd.flight.speed_m_s[0]
    Za = sd.normal_force_slope_N[0] / m
    mua = sd.normal_force_slope_N[0] * (sd.x_cp_m[0] - xcg) / inertia
    Zt = (sd.thrust_N[0] - sd.axial_force_N[0]) / m
    # (s^2 - mu_a)(s + Z_a/V) + mu_a (Z_t + Z_a)/V = 0 (beta held at zero)
    cubic = np.roots([1.0, Za / V, -mua, -mua * Za / V + mua * (Zt + Za) / V])
    keep = [lm.state_names.index(n) for n in ("theta", "theta_dot", "z_dot")]
    ev = np.linalg.eigvals(lm.A[0][np.ix_(keep, keep)])
    assert np.sort_complex(ev) == pytest.approx(np.sort_complex(cubic), rel=1e-9)
    div = max(ev.real)
    assert div == pytest.approx(np.sqrt(mua), rel=0.1), "divergence root near +sqrt(mu_alpha)"


def test_saturn_max_q_modes(saturn):
    sys = linearize(saturn, 75.0)
    ev = np.linalg.eigvals(sys.A)
    osc = ev[ev.imag > 1e-6]
    f = np.sort(np.abs(osc) / (2 * np.pi))
    # Sleeper (1966) p. 17: first bending mode 1.2 Hz (coupled), slosh near 0.4 Hz
    bending = f[(f > 0.9) & (f < 2.0)]
    assert bending.size == 1 and bending[0] == pytest.approx(1.2, rel=0.1), f
    slosh = f[(f > 0.3) & (f < 0.7)]
    assert slosh.size == 2 and np.all(np.abs(slosh - 0.45) < 0.1), f


def test_bending_moment_vanishes_at_both_ends(saturn):
    L = saturn.geometry.length_m
    stations = (LoadStation("aft", 0.0), LoadStation("mid", 36.6), LoadStation("nose", L))
    v = dataclasses.replace(saturn, load_stations=stations)
    lm = linearize(v, np.array([30.0, 75.0, 120.0]))
    names = lm.output_names
    mid = names.index("M_mid")
    for k in range(len(lm)):
        scale = np.abs(np.concatenate([lm.C[k][mid], lm.D[k][mid]])).max()
        for end in ("M_aft", "M_nose"):
            r = names.index(end)
            row = np.concatenate([lm.C[k][r], lm.D[k][r]])
            assert np.abs(row).max() < 1e-9 * scale, (end, lm.t_s[k], np.abs(row).max() / scale)


def test_vectorised_equals_per_slice(saturn):
    times = np.array([20.0, 75.0, 140.0])
    lm = linearize(saturn, times)
    for k, t in enumerate(times):
        one = linearize(saturn, float(t))
        np.testing.assert_allclose(lm.A[k], one.A, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(lm.C[k], one.C, rtol=1e-12, atol=1e-9)
    sys = lm.statespace(1)
    assert sys.input_labels == ["beta_cmd", "alpha_w"]
    assert "M_sta120" in sys.output_labels and sys.state_labels[0] == "theta"


def test_agrees_with_python_control_numerical_linearize(saturn):
    sd = slice_data(saturn, [75.0])
    fm = flex_model_for(sd)
    p = pack_parameters(sd)[:, 0]
    nx = len(fm.state_names)
    nl = control.nlsys(
        lambda t, x, u, params: np.asarray(fm.f(x, u, p)).ravel(),
        lambda t, x, u, params: np.asarray(fm.h(x, u, p)).ravel(),
        states=nx, inputs=2, outputs=len(fm.output_names))
    ref = control.linearize(nl, np.zeros(nx), np.zeros(2))
    ours = linear_models(sd)
    scale = np.abs(ours.A[0]).max(axis=1, keepdims=True) + 1e-30
    assert np.abs((ref.A - ours.A[0]) / scale).max() < 1e-4, "python-control FD linearisation"


def _close(sys, K):
    """Vehicle with a dynamic controller beta_cmd = K(y), closed by hand."""
    iy = [sys.output_labels.index(n) for n in K.input_labels]
    nk = K.nstates
    A = np.block([[sys.A, sys.B[:, [0]] @ K.C], [K.B @ sys.C[iy], K.A]])
    B = np.vstack([sys.B, np.zeros((nk, 2))])
    C = np.hstack([sys.C, np.zeros((sys.noutputs, nk))])
    return control.ss(A, B, C, sys.D)


def test_simulation_matches_frozen_linear_model(saturn):
    # small wind step, coefficients frozen at 75 s, attitude and rate through a 1 rad/s
    # lag (stable with the bending modes): the nonlinear simulation equals the linear model
    t = np.arange(0.0, 12.0, 0.005)
    aw = np.where(t > 0.5, 1e-4, 0.0)
    K = control.ss(-np.eye(2), np.eye(2), [[-0.8, -1.0]], np.zeros((1, 2)),
                   inputs=["theta_gyro", "q_gyro"], outputs=["beta_cmd"])
    r = simulate_flex(saturn, t, alpha_w=aw, controller=K, frozen_at_s=75.0,
                      limits=False)
    sys = linearize(saturn, 75.0)
    cl = _close(sys, K)
    assert np.all(np.linalg.eigvals(cl.A).real < 1e-9), "test loop must be stable"
    lin = control.forced_response(cl, T=t, U=np.vstack([np.zeros_like(t), aw]))
    for name in ("alpha", "beta", "a_acc", "M_sta120"):
        ref = lin.outputs[sys.output_labels.index(name)]
        err = np.abs(r.outputs[name] - ref).max() / np.abs(ref).max()
        assert err < 1e-3, f"nonlinear vs linear {name}: relative {err:.2e} (RK4 at 5 ms)"


def test_time_varying_simulation_runs_with_limits(saturn):
    t = np.arange(60.0, 64.0, 0.01)
    K = control.ss(-np.eye(2), np.eye(2), [[-0.8, -1.0]], np.zeros((1, 2)),
                   inputs=["theta_gyro", "q_gyro"], outputs=["beta_cmd"])
    big = np.where(t > 60.5, 0.2, 0.0)  # a wind angle large enough to saturate the gimbal
    r = simulate_flex(saturn, t, alpha_w=big, controller=K, n_modes=1)
    lim = saturn.actuator.position_limit_rad
    assert np.abs(r.outputs["beta_cmd"]).max() <= lim + 1e-12, "command saturates at the limit"
    rate = np.diff(r.outputs["beta"]) / 0.01
    assert np.abs(rate).max() <= saturn.actuator.rate_limit_rad_s * 1.001, "rate limit"


def test_cvodes_integrator_agrees_with_rk4(saturn):
    # the same nonlinear model through casadi.integrator (CVODES) and the compiled RK4
    t = np.arange(0.0, 4.0, 0.01)
    aw = np.where(t > 0.5, 1e-3, 0.0)
    K = control.ss(-np.eye(2), np.eye(2), [[-0.8, -1.0]], np.zeros((1, 2)),
                   inputs=["theta_gyro", "q_gyro"], outputs=["beta_cmd"])
    kw = dict(alpha_w=aw, controller=K, frozen_at_s=75.0, n_modes=1)
    a = simulate_flex(saturn, t, method="rk4", **kw)
    b = simulate_flex(saturn, t, method="cvodes", **kw)
    for name in ("alpha", "beta", "M_sta120"):
        ref = a.outputs[name]
        err = np.abs(b.outputs[name] - ref).max() / np.abs(ref).max()
        # the step inputs are held at step midpoints by CVODES, linear by RK4: 1e-3
        assert err < 1e-3, f"{name}: CVODES vs RK4 relative {err:.2e}"


def test_modal_table_vehicle_matches_the_beam_it_was_tabulated_from(saturn):
    # a vehicle with [[structure.modes]] tables (the other structure form) built from the
    # beam's own modes at a few times: its linear model equals the beam vehicle's at them
    from lvctl.models import structural_modes_at
    from lvctl.vehicle.schema import ModeTable, Structure

    times = (40.0, 75.0, 110.0)
    x = np.linspace(0.0, saturn.geometry.length_m, 97)
    ms = [structural_modes_at(saturn, t).modeset for t in times]
    tables = tuple(
        ModeTable(name=f"bending{i + 1}", t_s=times,
                  freq_hz=tuple(float(m.frequencies_hz[i]) for m in ms),
                  generalized_mass_kg=tuple(float(m.generalized_mass_kg[i]) for m in ms),
                  damping=(0.01,) * 3, x_m=tuple(x),
                  shape=tuple(tuple(m.shape(x)[i]) for m in ms),
                  slope_per_m=tuple(tuple(m.slope(x)[i]) for m in ms))
        for i in range(3))
    tab = dataclasses.replace(saturn, structure=Structure(modes=tables))
    for t in times:
        a = linearize(saturn, t, loads=False)
        b = linearize(tab, t, loads=False)
        ea, eb = (np.sort_complex(np.linalg.eigvals(s.A)) for s in (a, b))
        # shapes interpolated linearly on a 1 m grid: eigenvalues agree to 1e-3
        np.testing.assert_allclose(eb, ea, rtol=1e-3, atol=1e-6)
