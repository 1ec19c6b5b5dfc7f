"""Closed-loop models: Mori eq. 20/22 coefficients against python-control and scipy."""

import control
import numpy as np
import pytest
import scipy.signal

from lvctl.autopilot import (
    ControlLaw,
    Gains,
    RigidCoefficients,
    close_loop,
    closed_loop_roots,
    design_gains,
    mori_polynomials,
    rigid_closed_loop,
    rigid_plant,
    wind_response,
)
from lvctl.errors import InputError

from test_autopilot_design import LAW_CASES, SAT, W, Z  # noqa: E402


@pytest.fixture
def sat():
    return RigidCoefficients(**SAT)


def _close(a, b, tol=1e-9):
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = max(np.max(np.abs(a)), np.max(np.abs(b)), 1e-300)
    return np.max(np.abs(a - b)) <= tol * scale


@pytest.mark.parametrize("law,kw", LAW_CASES)
def test_mori_polynomials_match_ss2tf(sat, law, kw):
    g = design_gains(sat, omega_c=W, zeta_c=Z, law=law, **kw)
    p = mori_polynomials(sat, g)
    for i in range(len(sat)):
        tf = control.ss2tf(rigid_closed_loop(sat, g, index=i))
        for j, name in enumerate(("z_ddot_over_V", "alpha", "beta")):
            num = np.trim_zeros(np.asarray(tf.num[j][0], float), "f")
            den = np.asarray(tf.den[j][0], float)
            num, den = num / den[0], den / den[0]
            assert _close(den, p.den[i]), f"{law} {name} den {den} vs {p.den[i]}"
            # per unit alpha_w the transfer function is s * (Mori's per unit alpha_w')
            want = np.append(getattr(p, name)[i], 0.0)
            got = np.zeros(4)
            got[4 - num.size :] = num
            assert _close(got, want), f"{law} {name}: num {got} vs {want}"


def test_alpha_zeros_and_poles_match_control(sat):
    g = design_gains(sat, omega_c=W, zeta_c=Z, law="drift-minimum")
    p = mori_polynomials(sat, g)
    for i in range(len(sat)):
        sys = rigid_closed_loop(sat, g, index=i)
        zs = np.sort_complex(control.zeros(sys[1, 0]))
        want = np.sort_complex(np.append(np.roots(p.alpha[i]), 0.0))
        assert np.max(np.abs(zs - want)) < 1e-9
        poles = np.sort_complex(control.poles(sys))
        ours = np.sort_complex(closed_loop_roots(sat, g)[i])
        assert np.max(np.abs(poles - ours)) < 1e-9


def test_drift_minimum_B0_and_mori_constant_terms(sat):
    g = design_gains(sat, omega_c=W, zeta_c=Z, law="drift-minimum")
    p = mori_polynomials(sat, g)
    assert np.all(np.abs(p.den[:, 3]) < 1e-12), "B0 = 0 (Mori eq. 21)"
    np.testing.assert_array_equal(p.z_ddot_over_V[:, 2], p.den[:, 3])
    lr = design_gains(sat, omega_c=W, zeta_c=Z, law="load-relief")
    q = mori_polynomials(sat, lr)
    assert np.all(q.alpha[:, 2] == 0) and np.all(q.beta[:, 2] == 0), "A0 = 0 for a0 = 0"


def test_step_wind_matches_scipy_step_of_mori_tf(sat):
    g = design_gains(sat, omega_c=W, zeta_c=Z, law="attitude")
    p = mori_polynomials(sat, g)
    t = np.linspace(0, 30, 1501)
    r = wind_response(sat, g, kind="step", t_s=t, amplitude=0.05, index=2)
    for name in ("alpha", "beta", "z_ddot_over_V"):
        num = np.trim_zeros(np.append(getattr(p, name)[2], 0.0), "f")  # per unit alpha_w
        _, y = scipy.signal.step((num, p.den[2]), T=t)
        assert np.max(np.abs(getattr(r, name) - 0.05 * y)) < 1e-6 * np.max(np.abs(0.05 * y))
    # Ryan eq. 18a at t = 0+: alpha jumps by the full wind angle K
    assert abs(r.alpha[0] - 0.05) < 1e-12


def test_ramp_is_integral_of_step(sat):
    g = design_gains(sat, omega_c=W, zeta_c=Z, law="drift-minimum")
    t = np.linspace(0, 20, 4001)
    s = wind_response(sat, g, kind="step", t_s=t, index=1)
    r = wind_response(sat, g, kind="ramp", t_s=t, index=1)
    integ = np.concatenate([[0], np.cumsum(0.5 * (s.alpha[1:] + s.alpha[:-1]) * np.diff(t))])
    assert np.max(np.abs(r.alpha - integ)) < 1e-5 * np.max(np.abs(r.alpha))


def test_law_state_space_signals_and_filters():
    law = ControlLaw(a0=0.8, a1_s=1.1, g2_s2_per_m=0.03, b0=0.2)
    ss = law.state_space()
    assert list(ss.input_labels) == ["theta_err", "q", "a_acc", "alpha"]
    assert list(ss.output_labels) == ["beta_c"]
    np.testing.assert_allclose(ss.D, [[-0.8, -1.1, -0.03, -0.2]])
    lag = control.tf([1.0], [1 / (2 * np.pi * 0.239), 1.0])  # Sleeper's 0.239 Hz lag filter
    rate = control.tf([0.1, 1.0], [0.02, 1.0])
    fl = ControlLaw(a0=0.8, a1_s=1.1, g2_s2_per_m=0.03, rate_filter=rate, forward_filter=lag)
    assert fl.has_filters
    sys = fl.state_space()
    for j, want in enumerate([-0.8 * lag, -1.1 * rate * lag, -0.03 * lag]):
        w = np.logspace(-2, 2, 13)
        got = control.frequency_response(sys[0, j], w).complex
        ref = control.frequency_response(want, w).complex
        assert np.max(np.abs(got - ref)) < 1e-12 * np.max(np.abs(ref))
    with pytest.raises(InputError, match="SISO"):
        ControlLaw(
            a0=1, a1_s=1, rate_filter=control.ss(np.eye(2), np.eye(2), np.eye(2), 0)
        ).state_space()


def test_filtered_loop_reduces_to_rigid_loop_for_unity_filters(sat):
    g = design_gains(sat, omega_c=W, zeta_c=Z, law="drift-minimum")
    fast = control.tf([1.0], [1e-6, 1.0])  # a nearly unity actuator
    cl = close_loop(rigid_plant(sat, index=2), g.control_law(2, forward_filter=fast))
    assert cl.nstates == 4
    ev = np.linalg.eigvals(cl.A)
    slow = np.sort_complex(ev[np.abs(ev) < 100])
    assert np.max(np.abs(slow - np.sort_complex(closed_loop_roots(sat, g)[2]))) < 1e-4


def test_rigid_closed_loop_names_and_index(sat):
    g = design_gains(sat, omega_c=W, zeta_c=Z, law="attitude")
    with pytest.raises(InputError, match="index"):
        rigid_closed_loop(sat, g)
    sys = rigid_closed_loop(sat, g, index=-1)
    assert list(sys.state_labels) == ["theta", "theta_dot", "z_dot"]
    assert list(sys.input_labels) == ["alpha_w"]
    assert list(sys.output_labels) == ["z_ddot_over_V", "alpha", "beta"]
    one = Gains(a0=1.0, a1_s=1.0, g2_s2_per_m=1 / 17.0)
    with pytest.raises(InputError, match="singular"):
        rigid_closed_loop(sat.slice(2), one)
