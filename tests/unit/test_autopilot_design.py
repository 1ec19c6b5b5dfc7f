"""Closed-form gain design: targets met, drift minimum, load relief, Ryan's eq. 13-17."""

import control
import numpy as np
import pytest

from lvctl.autopilot import (
    InfeasibleDesignError,
    RigidCoefficients,
    close_loop,
    design_gains,
    effective_gains,
    rigid_closed_loop,
    rigid_plant,
    stationary_values,
    wind_response,
)
from lvctl.errors import InputError

# A Saturn-V-like ascent (magnitudes reconstructed from Sleeper appendix B; not published
# coefficients): five slices around max q.
SAT = dict(
    t_s=[40.0, 60.0, 80.0, 100.0, 120.0],
    Z_alpha=[2.5, 4.0, 5.2, 3.5, 1.2],
    Z_beta=[-12.0, -15.0, -17.0, -20.0, -24.0],
    Z_theta=[14.0, 18.0, 20.0, 24.0, 30.0],
    mu_alpha=[0.15, 0.30, 0.40, 0.30, 0.10],
    mu_beta=[0.45, 0.50, 0.57, 0.65, 0.80],
    V_m_s=[200.0, 350.0, 480.0, 700.0, 1000.0],
    q_Pa=[15e3, 28e3, 32e3, 22e3, 8e3],
    x_cg_m=[28.0, 29.0, 29.7, 30.5, 31.0],
)
W, Z = 1.2, 0.6
PAIR = np.array([-Z * W + 1j * W * np.sqrt(1 - Z**2), -Z * W - 1j * W * np.sqrt(1 - Z**2)])

LAW_CASES = [
    ("attitude", {}),
    ("drift-minimum", {}),
    ("drift-minimum", {"accelerometer_station_m": 42.0}),
    ("load-relief", {}),
    ("load-relief", {"blend": 0.4}),
    ("alpha", {"b0": 0.5}),
]


@pytest.fixture
def sat():
    return RigidCoefficients(**SAT)


def _pair_error(poles):
    poles = np.sort_complex(np.asarray(poles))
    cplx = poles[np.abs(poles.imag) > 1e-9]
    assert cplx.size == 2, poles
    return np.max(np.abs(np.sort_complex(cplx) - np.sort_complex(PAIR)))


@pytest.mark.parametrize("law,kw", LAW_CASES)
def test_pair_at_targets_via_control_poles(sat, law, kw):
    g = design_gains(sat, omega_c=W, zeta_c=Z, law=law, **kw)
    for i in range(len(sat)):
        sys = rigid_closed_loop(sat, g, index=i)
        err = _pair_error(control.poles(sys))
        assert err < 1e-6 * W, f"{law} slice {i}: pair off target by {err}"


@pytest.mark.parametrize("law,kw", LAW_CASES)
def test_pair_at_targets_via_independent_interconnection(sat, law, kw):
    # route 2: open-loop plant + ControlLaw.state_space() closed by control.feedback
    g = design_gains(sat, omega_c=W, zeta_c=Z, law=law, **kw)
    st = kw.get("accelerometer_station_m")
    for i in range(len(sat)):
        cl = close_loop(rigid_plant(sat, accelerometer_station_m=st, index=i), g.control_law(i))
        assert _pair_error(np.linalg.eigvals(cl.A)) < 1e-6 * W, f"{law} slice {i}"
        real = np.linalg.eigvals(cl.A)
        real = real[np.abs(real.imag) < 1e-9].real
        assert abs(real[0] - g.drift_root_rad_s[i]) < 1e-9, "stored drift root = system's"


@pytest.mark.parametrize("station", [None, 42.0, 20.0])
def test_drift_minimum_root_at_zero(sat, station):
    g = design_gains(sat, omega_c=W, zeta_c=Z, law="drift-minimum", accelerometer_station_m=station)
    for i in range(len(sat)):
        ev = np.linalg.eigvals(rigid_closed_loop(sat, g, index=i).A)
        assert np.min(np.abs(ev)) < 1e-8 * W, f"drift root {ev} not at 0 (slice {i})"
    # Mori eq. 21 in lvctl's signs: (a0 - g2 Z_theta) Lambda + Z_theta mu_alpha = 0
    b0_cond = (g.a0 - g.g2_s2_per_m * sat.Z_theta) * sat.Lambda + sat.Z_theta * sat.mu_alpha
    scale = np.abs(g.a0 * sat.Lambda) + np.abs(sat.Z_theta * sat.mu_alpha)
    assert np.all(np.abs(b0_cond) < 1e-9 * scale), "Mori eq. 21 (our signs) holds"
    _, zb = sat.accelerometer_sensitivity(station)
    assert np.all(g.g2_s2_per_m > 0) and np.all(1 + g.g2_s2_per_m * zb > 0)


def test_attitude_has_no_accelerometer_and_stable_drift_root(sat):
    g = design_gains(sat, omega_c=W, zeta_c=Z, law="attitude")
    assert np.all(g.g2_s2_per_m == 0) and np.all(g.b0 == 0)
    # Ryan section V.A: gyro control leaves a small negative drift root
    assert np.all(g.drift_root_rad_s < 0) and np.all(g.drift_root_rad_s > -0.2)


def _ryan_A1(c, w, z, b0):
    """Ryan & Scoggins (1966) eq. 16-17 in his signs: c1=-mu_alpha, c2=mu_beta,
    K1=-Z_theta, K2=-Z_alpha, K3=Z_beta (mapping derived in docs/autopilot.md)."""
    c1, c2 = -c.mu_alpha, c.mu_beta
    K1, K2, K3, v = -c.Z_theta, -c.Z_alpha, c.Z_beta, c.V_m_s
    B1 = 2 * z * w + (K2 + b0 * K3) / v
    B2 = -c1 + w**2 - c2 * b0
    B3 = -K1 / v * (c1 + b0 * c2)
    lam = (c2 * K2 - c1 * K3) / v
    # the OCR prints c2*w**2 in the denominator: dimensionally inconsistent (1/s^4 beside
    # 1/s^6 terms); re-deriving eq. 16 from eq. 13 and 15 gives c2**2 * w**2
    return (lam * c2 * B2 + B1 * lam**2 + c2**2 * B3) / (
        2 * lam * c2 * z * w + lam**2 + c2**2 * w**2
    )


@pytest.mark.parametrize("b0", [0.0, 0.3, 0.8, 1.5])
def test_alpha_law_drift_root_matches_ryan_eq16(sat, b0):
    g = design_gains(sat, omega_c=W, zeta_c=Z, law="alpha", b0=b0)
    ryan = _ryan_A1(sat, W, Z, b0)
    np.testing.assert_allclose(g.drift_root_rad_s, ryan, rtol=1e-9, atol=1e-12)


def test_characteristic_polynomial_matches_ryan_eq13(sat):
    g = design_gains(sat, omega_c=W, zeta_c=Z, law="alpha", b0=0.7)
    c1, c2, K1, K2, K3, v = (
        -sat.mu_alpha,
        sat.mu_beta,
        -sat.Z_theta,
        -sat.Z_alpha,
        sat.Z_beta,
        sat.V_m_s,
    )
    a0, a1, b0 = g.a0, g.a1_s, g.b0
    p2 = a1 * c2 - b0 * K3 / v - K2 / v
    p1 = c2 * (a0 + b0) + c1 - a1 / v * (c2 * K2 - c1 * K3)
    p0 = -1 / v * (-c1 * K1 + a0 * (c2 * K2 - c1 * K3) - b0 * c2 * K1)
    for i in range(len(sat)):
        ours = np.poly(rigid_closed_loop(sat, g, index=i).A)
        np.testing.assert_allclose(ours, [1, p2[i], p1[i], p0[i]], rtol=1e-9, atol=1e-12)


def test_drift_minimum_equals_alpha_law_at_its_equivalent_b0(sat):
    dm = design_gains(sat, omega_c=W, zeta_c=Z, law="drift-minimum")
    b = effective_gains(sat, dm).b
    al = design_gains(sat, omega_c=W, zeta_c=Z, law="alpha", b0=b)
    assert np.all(np.abs(al.drift_root_rad_s) < 1e-8 * W)
    # Ryan: A1 = 0 is the largest b0 before A1 goes unstable
    more = design_gains(sat, omega_c=W, zeta_c=Z, law="alpha", b0=b * 1.1)
    assert np.all(more.drift_root_rad_s > 0)


def test_load_relief_limits(sat):
    att = design_gains(sat, omega_c=W, zeta_c=Z, law="attitude")
    lr0 = design_gains(sat, omega_c=W, zeta_c=Z, law="load-relief", blend=0.0)
    np.testing.assert_allclose(lr0.a0, att.a0, rtol=1e-9)
    np.testing.assert_allclose(lr0.a1_s, att.a1_s, rtol=1e-9)
    assert np.all(np.abs(lr0.g2_s2_per_m) < 1e-12)
    lr = design_gains(sat, omega_c=W, zeta_c=Z, law="load-relief")
    assert np.all(lr.a0 == 0)
    # the price of a0 = 0 at this bandwidth: the drift root goes unstable (Ryan: beyond
    # the drift-minimum b0, A1 > 0)
    assert np.all(lr.drift_root_rad_s > 0)


# a strongly coupled slice where full load relief keeps every root stable
LR = dict(
    t_s=[0.0],
    Z_alpha=30.0,
    Z_beta=-25.0,
    Z_theta=30.0,
    mu_alpha=2.0,
    mu_beta=4.0,
    V_m_s=100.0,
    q_Pa=30e3,
)


def test_load_relief_ramp_wind_final_value_and_simulation():
    c = RigidCoefficients(**LR)
    g = design_gains(c, omega_c=0.2, zeta_c=0.7, law="load-relief")
    assert np.all(g.roots.real < 0), f"precondition: stable loop, roots {g.roots}"
    fv = stationary_values(c, g, kind="ramp")
    assert abs(fv["alpha"][0]) < 1e-12 and abs(fv["beta"][0]) < 1e-12
    assert abs(fv["z_ddot_over_V"][0] - 1.0) < 1e-9, "z''/V follows alpha_w' (Mori eq. 20)"
    t = np.linspace(0.0, 300.0, 6001)
    r = wind_response(c, g, kind="ramp", t_s=t, amplitude=1e-3)
    peak = np.max(np.abs(r.alpha))
    assert peak > 1e-4, "the shear does excite alpha on the way"
    assert abs(r.alpha[-1]) < 1e-6 * peak, "alpha returns to zero under a steady shear"
    assert abs(r.beta[-1]) < 1e-6 * np.max(np.abs(r.beta)), "so does the gimbal angle"
    # attitude hold instead leaves a stationary alpha = mu_beta a0 / B0 per unit alpha_w'
    att = design_gains(c, omega_c=0.2, zeta_c=0.7, law="attitude")
    fa = stationary_values(c, att, kind="ramp")["alpha"][0]
    ra = wind_response(c, att, kind="ramp", t_s=t, amplitude=1e-3)
    assert abs(fa) > 0.01
    assert abs(ra.alpha[-1] - 1e-3 * fa) < 1e-6 * abs(1e-3 * fa)


def test_step_wind_leaves_no_stationary_alpha(sat):
    g = design_gains(sat, omega_c=W, zeta_c=Z, law="attitude")
    fv = stationary_values(sat, g, kind="step")
    assert np.all(fv["alpha"] == 0) and np.all(fv["beta"] == 0)


def test_infeasible_accelerometer_loop_sign_change():
    # a strongly stable (finned) vehicle at low bandwidth would need b < -Z_alpha/|Z_beta|
    c = RigidCoefficients(
        t_s=[10.0, 55.5],
        Z_alpha=5.0,
        Z_beta=-17.0,
        Z_theta=20.0,
        mu_alpha=[0.3, -3.0],
        mu_beta=0.5,
        V_m_s=400.0,
        q_Pa=30e3,
    )
    with pytest.raises(InfeasibleDesignError, match=r"t = 55\.5 s.*1 \+ g2\*Z_beta"):
        design_gains(c, omega_c=0.5, zeta_c=0.6, law="drift-minimum")
    assert issubclass(InfeasibleDesignError, InputError)


def test_infeasible_blind_accelerometer(sat):
    # at l = -Z_alpha/mu_alpha from the cg the accelerometer does not sense alpha
    one = sat.slice(2)
    station = float(one.x_cg_m[0] - one.Z_alpha[0] / one.mu_alpha[0])
    with pytest.raises(InfeasibleDesignError, match=r"t = 80\.0 s.*senses"):
        design_gains(one, omega_c=W, zeta_c=Z, law="drift-minimum", accelerometer_station_m=station)


def test_bad_options_and_targets(sat):
    with pytest.raises(InputError, match="law"):
        design_gains(sat, omega_c=W, zeta_c=Z, law="pid")
    with pytest.raises(InputError, match="blend"):
        design_gains(sat, omega_c=W, zeta_c=Z, law="attitude", blend=0.5)
    with pytest.raises(InputError, match="b0"):
        design_gains(sat, omega_c=W, zeta_c=Z, law="alpha")
    with pytest.raises(InputError, match=r"t = 80\.0 s: zeta_c"):
        design_gains(sat, omega_c=W, zeta_c=[0.6, 0.6, 1.2, 0.6, 0.6], law="attitude")
    with pytest.raises(InputError, match="omega_c"):
        design_gains(sat, omega_c=lambda t: 1.2 - t / 100, zeta_c=Z, law="attitude")
    with pytest.raises(InputError, match="x_cg_m"):
        c = RigidCoefficients(**{k: v for k, v in SAT.items() if k != "x_cg_m"})
        design_gains(c, omega_c=W, zeta_c=Z, law="drift-minimum", accelerometer_station_m=40.0)


def test_coefficient_validation_names_field_and_time():
    bad = dict(SAT, V_m_s=[200.0, 350.0, -1.0, 700.0, 1000.0])
    with pytest.raises(InputError, match=r"V_m_s = -1\.0 at t = 80\.0 s"):
        RigidCoefficients(**bad)
    with pytest.raises(InputError, match=r"mu_beta .* t = 40\.0"):
        RigidCoefficients(**dict(SAT, mu_beta=[-0.1, 0.5, 0.5, 0.5, 0.5]))
    with pytest.raises(InputError, match="Z_beta"):
        RigidCoefficients(**dict(SAT, Z_beta=12.0))
    with pytest.raises(InputError, match="not finite"):
        RigidCoefficients(**dict(SAT, Z_alpha=[1.0, np.nan, 1.0, 1.0, 1.0]))
    with pytest.raises(InputError, match="shape"):
        RigidCoefficients(**dict(SAT, Z_alpha=[1.0, 2.0]))
    with pytest.raises(InputError, match="increase"):
        RigidCoefficients(**dict(SAT, t_s=[40.0, 60.0, 60.0, 100.0, 120.0]))


def test_vectorised_design_equals_slice_by_slice(sat):
    g = design_gains(sat, omega_c=W, zeta_c=Z, law="drift-minimum")
    for i in range(len(sat)):
        gi = design_gains(sat.slice(i), omega_c=W, zeta_c=Z, law="drift-minimum")
        np.testing.assert_allclose(
            [gi.a0[0], gi.a1_s[0], gi.g2_s2_per_m[0]],
            [g.a0[i], g.a1_s[i], g.g2_s2_per_m[i]],
            rtol=1e-12,
        )
