"""ZOH discretisation with computation delay vs c2d, aliasing sums and closed forms."""

import control
import numpy as np
import pytest

from lvctl.errors import InputError
from lvctl.stability.margins import margins
from lvctl.stability.sampled import (
    aliased_response,
    sampled_loop,
    zoh_approximation,
    zoh_discretise,
)

T = 0.025  # H-I control period, Mori (1999) section 5


def rigid_plant():
    """Unstable rigid body with attitude and rate outputs, 1 %-damped mode on the rate."""
    wb = 2 * np.pi * 6.0
    A = np.array(
        [[0, 1, 0, 0], [1.0, 0, 0, 0], [0, 0, 0, 1], [0, 0, -(wb**2), -2 * 0.01 * wb]]
    )
    B = np.array([[0.0], [2.0], [0.0], [30.0]])
    C = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0.2]])
    return control.ss(
        A, B, C, 0, inputs=["beta"], outputs=["theta", "q"], states=["th", "thd", "eta", "etad"]
    )


def _fr(sys, f):
    z = np.exp(2j * np.pi * np.asarray(f) * sys.dt)
    return np.stack(
        [np.asarray(sys(zi)).reshape(sys.noutputs, sys.ninputs) for zi in z], axis=-1
    )


def test_no_delay_equals_control_c2d():
    P = rigid_plant()
    Pd, ref = zoh_discretise(P, T), control.c2d(P, T, "zoh")
    for a, b in [(Pd.A, ref.A), (Pd.B, ref.B), (Pd.C, ref.C), (Pd.D, ref.D)]:
        assert np.allclose(a, b, atol=1e-12, rtol=1e-12)
    assert list(Pd.output_labels) == ["theta", "q"] and list(Pd.input_labels) == ["beta"]


@pytest.mark.parametrize("d", [1, 3])
def test_whole_sample_delay_is_z_power(d):
    P = rigid_plant()
    f = np.linspace(0.1, 19.0, 13)
    ref = _fr(control.c2d(P, T, "zoh"), f) * np.exp(-2j * np.pi * f * T * d)
    got = _fr(zoh_discretise(P, T, delay_s=d * T), f)
    assert np.allclose(got, ref, rtol=1e-10, atol=1e-12)
    # a fractional delay just below d samples tends to it continuously
    near = _fr(zoh_discretise(P, T, delay_s=d * T * (1 - 1e-9)), f)
    assert np.allclose(near, ref, rtol=1e-6, atol=1e-9)


def test_fractional_delay_step_response_closed_form():
    """First-order lag 1/(s+a), step applied at k=0 and delayed by tau = 1.4 T."""
    a, tau = 7.0, 1.4 * T
    Pd = zoh_discretise(control.ss(-a, 1, 1, 0), T, delay_s=tau)
    k = np.arange(40)
    y = control.forced_response(Pd, T=k * T, U=np.ones(k.size)).outputs
    t = k * T - tau
    exact = np.where(t > 0, (1 - np.exp(-a * np.clip(t, 0, None))) / a, 0.0)
    assert np.allclose(y, exact, atol=1e-13)


def test_discrete_response_equals_aliased_sum_and_converges():
    P, tau = rigid_plant(), 0.6 * T  # fractional computation delay
    f = np.array([0.3, 2.0, 6.0, 12.0, 19.5])  # Nyquist 20 Hz
    exact = _fr(zoh_discretise(P, T, delay_s=tau), f)
    errs = [
        np.max(np.abs(aliased_response(P, T, f, delay_s=tau, n_images=n) - exact))
        for n in (3, 30, 300, 3000)
    ]
    # truncated image sums converge to the discretised plant (error ~ 1/n)
    assert all(e1 > 5 * e2 for e1, e2 in zip(errs, errs[1:], strict=False)), errs
    assert errs[-1] < 1e-9 * np.max(np.abs(exact)), "3000 images: 1.5e-10 relative seen"


def test_zoh_approximation_fails_near_nyquist():
    P = rigid_plant()
    exact = _fr(zoh_discretise(P, T), [0.2, 18.0])
    approx = zoh_approximation(P, T, [0.2, 18.0])
    rel = np.abs(approx - exact) / np.abs(exact)
    assert rel[0, 0, 0] < 0.01, "well below Nyquist the approximation holds"
    assert rel[0, 0, 1] > 0.3, "near Nyquist the folded images dominate the attitude path"


def test_sampled_loop_matches_names_and_margins():
    P = rigid_plant()
    K = control.ss([], [], [], [[-3.0, -1.2]], T, inputs=["q", "theta"], outputs=["beta"])
    L = sampled_loop(P, K, delay_s=0.4 * T)
    # by hand: L = -K P_d with the rows in the controller's order
    Pd = zoh_discretise(P, T, delay_s=0.4 * T)
    f = np.array([0.05, 0.5, 3.0])
    by_hand = -(-3.0 * _fr(Pd, f)[1, 0] - 1.2 * _fr(Pd, f)[0, 0])
    assert np.allclose(_fr(L, f)[0, 0], by_hand, rtol=1e-10)
    m = margins(L)
    cl = control.poles(control.feedback(L, 1))
    assert m.stable == bool(np.all(np.abs(cl) < 1))
    # extra whole-sample delay == computation delay of one more sample
    L2 = sampled_loop(P, K, delay_s=1.4 * T)
    m2 = margins(L, delay_s=T)
    assert np.allclose(m2.phase_margins_deg, margins(L2).phase_margins_deg, rtol=1e-7)


def test_bad_inputs():
    P = rigid_plant()
    K = control.ss([], [], [], [[-3.0]], T, inputs=["alpha"], outputs=["beta"])
    with pytest.raises(InputError, match="alpha"):
        sampled_loop(P, K)
    with pytest.raises(InputError, match="continuous"):
        zoh_discretise(control.c2d(P, T), T)
    with pytest.raises(InputError, match="sample_time_s"):
        zoh_discretise(P, 0.0)
    with pytest.raises(InputError, match="delay_s"):
        zoh_discretise(P, T, delay_s=-0.1)
