"""Multirate guidance + control loop of saturn_v_class against a brute-force hybrid simulation."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from lvctl import examples
from lvctl.autopilot import design_schedule, rigid_coefficients
from lvctl.filters import low_pass_2, notch
from lvctl.models import linearize
from lvctl.signoff.guidance import (
    DriftGuidance,
    guidance_law,
    guidance_signoff,
    inner_controller,
)

T_C = 0.025


@pytest.fixture(scope="module")
def case():
    v = examples.load("saturn_v_class")
    t = np.array([135.0, 148.0])
    c = rigid_coefficients(v, v.nominal, t)
    sched = design_schedule(c, omega_c=0.8, zeta_c=0.5, law="drift-minimum",
                            accelerometer_station_m=v.sensors.accelerometer_m, fit=None)
    lm = linearize(v, t, n_modes=1, slosh=False)
    return sched, lm


def _hybrid(plant, inner, kz, kv, N, x0, xi0, n_slow):
    """Integrate the plant exactly between control samples; guidance every N samples."""
    A = np.asarray(plant.A)
    ib = list(plant.input_labels).index("beta_cmd")
    B = np.asarray(plant.B)[:, ib:ib + 1]
    n = A.shape[0]
    M = np.zeros((n + 1, n + 1))
    M[:n, :n], M[:n, n:] = A * T_C, B * T_C
    E = scipy.linalg.expm(M)
    Phi, Gam = E[:n, :n], E[:n, n:]
    outs = list(plant.output_labels)
    C = np.asarray(plant.C)
    cz, cv = C[outs.index("z")], C[outs.index("z_dot")]
    meas = [C[outs.index(m)] for m in ("theta_gyro", "q_gyro", "a_acc", "alpha")]
    Ai, Bi, Ci, Di = (np.asarray(m) for m in (inner.A, inner.B, inner.C, inner.D))
    x, xi = x0.copy(), xi0.copy()
    theta_c = 0.0
    for j in range(n_slow * N):
        if j % N == 0:  # guidance first, the control loop uses it in the same step
            theta_c = -(kz * (cz @ x) + kv * (cv @ x))
        y = np.array([theta_c] + [m @ x for m in meas])
        u = Ci @ xi + Di @ y
        xi = Ai @ xi + Bi @ y
        x = Phi @ x + Gam[:, 0] * u[0]
    return np.concatenate([x, xi])


@pytest.mark.parametrize("N", [1, 4, 20])
def test_lifted_loop_equals_hybrid_simulation(case, N):
    sched, lm = case
    g = sched.at(lm.t_s)
    gains = np.array([g.a0[0], g.a1_s[0], g.g2_s2_per_m[0], g.b0[0]])
    F = notch(freq_hz=1.3, depth_db=-20.0, width_hz=0.6)
    H = {"a_acc": low_pass_2(freq_hz=0.3, damping=0.7)}
    guid = DriftGuidance(n_ratio=N)
    res = guidance_signoff(lm, gains[None, :].repeat(2, 0), guidance=guid, filter=F,
                           channel_filters=H)[0].result
    plant = lm.statespace(0)
    inner = inner_controller(gains, sample_time_s=T_C, filter=F, channel_filters=H)
    _, kz, kv = guidance_law(lm.slices.axial_accel_m_s2[0], guid, N * T_C)
    rng = np.random.default_rng(3)
    x0 = rng.normal(size=plant.nstates) * 1e-2
    xi0 = rng.normal(size=inner.nstates) * 1e-2
    n_slow = 6
    sim = _hybrid(plant, inner, kz, kv, N, x0, xi0, n_slow)
    lifted = np.linalg.matrix_power(res.lifted, n_slow) @ np.concatenate([x0, xi0])
    err = np.max(np.abs(sim - lifted)) / np.max(np.abs(sim))
    assert err < 1e-9, f"lifted map differs from the hybrid simulation by {err:.1e}"
    assert res.N == N and abs(res.T_g - N * T_C) < 1e-15


def test_guidance_gains_place_the_drift_pair(case):
    _, lm = case
    ax = lm.slices.axial_accel_m_s2[0]
    guid = DriftGuidance(omega_rad_s=0.12, damping=0.6)
    _, kz, kv = guidance_law(ax, guid, 0.5)
    # z'' = a_x theta_c = -a_x (k_z z + k_v z') -> s^2 + a_x k_v s + a_x k_z
    roots = np.roots([1.0, ax * kv, ax * kz])
    assert np.allclose(np.abs(roots), 0.12, rtol=1e-12)
    assert np.allclose(-roots.real / np.abs(roots), 0.6, rtol=1e-12)


def test_inner_controller_dc_gain_from_attitude_command(case):
    sched, _ = case
    gains = np.array([0.3, 0.4, 0.01, 0.0])
    K = inner_controller(gains, sample_time_s=T_C, filter=low_pass_2(freq_hz=2.0, damping=0.7),
                         channel_filters={"a_acc": low_pass_2(freq_hz=0.3, damping=0.7)})
    A, B, C, D = (np.asarray(m) for m in (K.A, K.B, K.C, K.D))
    dc = C @ np.linalg.solve(np.eye(A.shape[0]) - A, B) + D  # z = 1
    # beta_c = -F [a0 (theta - theta_c) + a1 q + g2 H a]; unity-DC filters
    assert np.allclose(dc, [[0.3, -0.3, -0.4, -0.01, 0.0]], atol=1e-12)


def test_upper_atmosphere_guidance_loop_is_stable_with_margins(case):
    sched, lm = case
    v = examples.load("saturn_v_class")
    rigid = linearize(v, lm.t_s, n_modes=0, slosh=False)  # the guidance loop's own margins
    res = guidance_signoff(rigid, sched,
                           channel_filters={"a_acc": low_pass_2(freq_hz=0.3, damping=0.7)})
    for g in res:
        assert g.stable and g.spectral_radius < 1
        # guidance crossover near omega_g = 0.1 rad/s: 0.016 Hz; its margins
        assert g.min_abs_gm_db > 6 and g.min_pm_deg > 30, (g.t_s, g.gm_db, g.pm_deg)
