"""Sleeper's linear gains on saturn_v_class, and rigid_coefficients from a vehicle."""

import numpy as np
import pytest

from lvctl import examples
from lvctl.autopilot import Gains, close_loop, rigid_coefficients, rigid_plant
from lvctl.filters import low_pass_1, sleeper_lag_filter
from lvctl.models import slice_data


@pytest.fixture(scope="module")
def saturn():
    return examples.load("saturn_v_class")


def test_rigid_coefficients_follow_the_conventions(saturn):
    t = np.array([10.0, 75.0, 140.0])
    c = rigid_coefficients(saturn, t_s=t)
    sd = slice_data(saturn, t, n_modes=0, slosh=False)
    for k in range(t.size):
        st = saturn.at(t[k])
        # REFERENCE.md section 1: Z_beta = -T_c/m, mu_beta = T_c (x_cg - x_g)/I
        tc = 0.8 * float(st.thrust_N(sd.flight.pressure_Pa[k]))
        assert c.Z_beta[k] == pytest.approx(-tc / st.mass_kg, rel=1e-12)
        assert c.mu_beta[k] == pytest.approx(tc * st.x_cg_m / st.pitch_inertia_kg_m2, rel=1e-12)
        cn, xcp, _ = saturn.aero_at(sd.flight.mach[k])
        qs = sd.flight.q_Pa[k] * saturn.geometry.reference_area_m2
        assert c.Z_alpha[k] == pytest.approx(qs * cn / st.mass_kg, rel=1e-12)
        assert c.mu_alpha[k] == pytest.approx(qs * cn * (xcp - st.x_cg_m)
                                              / st.pitch_inertia_kg_m2, rel=1e-12)
    assert np.all(c.mu_alpha > 0), "saturn_v_class is aerodynamically unstable"


def test_sleeper_gains_give_about_his_rigid_control_frequency(saturn):
    # Sleeper (1966) p. 14 and appendix: a0 = 0.501 - 0.002014 t, a1 = 1.039 - 0.00449 t s,
    # with his 0.239 Hz lag filter and the 0.05 s engine lag in the loop; his text gives a
    # rigid control frequency of about 0.12 Hz (0.75-0.98 rad/s) at 0.29-0.44 damping.
    t = np.array([5.0, 20.0, 30.0, 45.0, 75.0, 90.0, 120.0, 140.0])
    c = rigid_coefficients(saturn, t_s=t)
    fwd = sleeper_lag_filter() * low_pass_1(corner_hz=20.0 / (2 * np.pi))
    freq, damp = [], []
    for i, tk in enumerate(t):
        g = Gains(a0=[0.501 - 0.002014 * tk], a1_s=[1.039 - 0.00449 * tk])
        cl = close_loop(rigid_plant(c, index=i), g.control_law(0, forward_filter=fwd))
        ev = np.linalg.eigvals(cl.A)
        osc = ev[(ev.imag > 1e-6) & (np.abs(ev) < 3.0)]  # the rigid pair, not the engine
        pair = osc[np.argmax(np.abs(osc))]
        freq.append(abs(pair) / (2 * np.pi))
        damp.append(-pair.real / abs(pair))
    freq, damp = np.array(freq), np.array(damp)
    assert np.all(np.linalg.eigvals(cl.A).real < 0)
    # ours: 0.146 Hz / 0.35 near lift-off, 0.11-0.12 Hz / 0.5-0.55 around max q, 0.17 Hz at
    # 140 s: 'about 0.12 Hz at 0.35' within the spread of a reconstructed inertia and aero
    assert np.all((freq > 0.10) & (freq < 0.18)), f"pair frequency {freq} Hz (Sleeper ~0.12)"
    assert 0.28 < damp.min() and damp.max() < 0.6, f"damping {damp} (Sleeper 0.29-0.44)"
    assert abs(np.median(freq) - 0.12) < 0.03, f"median {np.median(freq):.3f} Hz vs 0.12"
