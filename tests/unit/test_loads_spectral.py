"""Generalized harmonic analysis: closed form, and 3-sigma against a Monte Carlo."""

import control
import numpy as np
import pytest

from lvctl import examples
from lvctl.env.wind import VonKarmanSpectrum
from lvctl.errors import InputError
from lvctl.loads import (
    alpha_w_psd,
    load_model,
    simulate_batch,
    sleeper_autopilot,
    spectral_loads,
    spectral_response,
)


def test_first_order_lag_through_white_noise_closed_form():
    tau, s0 = 0.3, 2.0
    sys = control.ss(control.tf([1.0], [tau, 1.0]), outputs=["y"], inputs=["u"])
    f = np.linspace(0.0, 2000.0, 400001)
    var = spectral_response(sys, f, np.full(f.size, s0))["y"]
    # integral_0^inf s0 / (1 + (2 pi f tau)^2) df = s0 / (4 tau); the tail beyond 2 kHz
    # is s0 / (4 pi^2 tau^2 f_max) = 7e-4 of it
    exact = s0 / (4 * tau) - s0 / (4 * np.pi**2 * tau**2 * 2000.0)
    assert var == pytest.approx(exact, rel=1e-6)


def _gaussian(psd, n_t, dt, n, seed):
    """Independent series with one-sided PSD psd(f) (random Fourier coefficients)."""
    nfft = 2 * n_t
    f = np.fft.rfftfreq(nfft, d=dt)
    amp = np.sqrt(psd(f) * (1.0 / (nfft * dt)))
    amp[0] = 0.0
    rng = np.random.default_rng(seed)
    z = rng.standard_normal((n, f.size)) + 1j * rng.standard_normal((n, f.size))
    return np.fft.irfft(nfft / 2.0 * amp * z, n=nfft, axis=1)[:, :n_t]


def test_spectral_three_sigma_agrees_with_monte_carlo():
    v = examples.load("saturn_v_class")
    gains, filters = sleeper_autopilot()
    m = load_model(v, gains=gains, filters=filters, t_span=(40.0, 100.0), dt_s=0.01,
                   frozen_at_s=70.0).select(["alpha", "beta", "M_sta120", "M_sta231", "a_acc"])
    spec = VonKarmanSpectrum(sigma_m_s=1.5, length_m=300.0)
    V, hdot = 470.0, 300.0

    def psd(f):
        return alpha_w_psd(spec, f, speed_m_s=V, climb_rate_m_s=hdot)

    f = np.linspace(0.0, 50.0, 50001)
    sl = spectral_loads(m, [70.0], f, psd)
    aw = _gaussian(psd, m.t_s.size, m.dt_s, 150, seed=3)
    r = simulate_batch(m, aw, histories=list(m.output_names))
    keep = m.t_s >= m.t_s[0] + 15.0  # past the start transient
    for name in m.output_names:
        mc = 3.0 * r.histories[name][:, keep].std()
        sp = sl.of(name)[0]
        # Ryan section III compares the spectral 3-sigma with the ensemble; here the same
        # spectrum drives both, so they must agree within the Monte Carlo scatter (5 %)
        assert abs(mc / sp - 1.0) < 0.05, f"{name}: Monte Carlo {mc:.4g}, spectral {sp:.4g}"


def test_spectral_inputs_checked():
    sys = control.ss(control.tf([1.0], [1.0, 1.0]))
    with pytest.raises(InputError, match="increasing"):
        spectral_response(sys, [1.0, 0.5], [1.0, 1.0])
    with pytest.raises(InputError, match="non-negative"):
        spectral_response(sys, [0.0, 1.0], [1.0, -1.0])
    two = control.ss(np.eye(1) * -1, np.ones((1, 2)), np.ones((1, 1)), np.zeros((1, 2)))
    with pytest.raises(InputError, match="input="):
        spectral_response(two, [0.0, 1.0], [1.0, 1.0])
