"""Split into filtered + turbulence with a rawinsonde-like response (Ryan & Scoggins 1966)."""

import numpy as np
import pytest

from lvctl.env.wind import (
    RawinsondeResponse,
    VonKarmanSpectrum,
    WindProfile,
    estimate_psd,
    generate_ensemble,
    split_ensemble,
    split_profile,
)
from lvctl.env.wind.profile import uniform_grid
from lvctl.env.wind.spectrum import band_average
from lvctl.errors import InputError


def test_parts_sum_exactly_to_the_profile():
    h = uniform_grid(2000.0, 16000.0, 25.0)
    e = generate_ensemble(3, spectrum=VonKarmanSpectrum(5.0, 800.0), altitude_m=h, seed=9)
    for i in range(3):
        s = split_profile(e.profile(i))
        err = s.filtered.wind_m_s + s.turbulence.wind_m_s - s.unfiltered.wind_m_s
        assert np.max(np.abs(err)) <= 1e-12, "turbulence is defined as the difference"
    f, t = split_ensemble(e.wind_m_s, step_m=25.0)
    np.testing.assert_allclose(f, np.vstack([split_profile(e.profile(i)).filtered.wind_m_s
                                             for i in range(3)]), atol=1e-12)


@pytest.mark.parametrize("shape", ["running-mean", "gaussian"])
def test_filtered_part_is_the_response_times_each_wavelength(shape):
    # cosines with whole half-wavelengths over the record are exact eigenfunctions of the
    # mirror-extended zero-phase filter: filtered = H(lambda) * input, for every lambda
    h0, n, dz = 1000.0, 561, 25.0
    h = h0 + dz * np.arange(n)
    T = dz * (n - 1)
    resp = RawinsondeResponse(600.0, shape)
    total = np.zeros(n)
    expect = np.zeros(n)
    for m in (1, 3, 10, 24, 30, 47, 70, 140, 280):
        lam = 2 * T / m
        c = np.cos(2 * np.pi * (h - h0) / lam)
        total += c
        expect += float(resp(lam)) * c
    s = split_profile(WindProfile(h, total), response=resp)
    np.testing.assert_allclose(s.filtered.wind_m_s, expect, atol=1e-9)


def test_running_mean_response_shape_and_direct_convolution():
    r = RawinsondeResponse()
    # sinc: zero at lambda = L (600 m), half amplitude at L / 0.6034 = 994 m (module docstring)
    assert float(r(600.0)) == pytest.approx(0.0, abs=1e-15)
    assert r.half_amplitude_wavelength_m == pytest.approx(994.44, abs=0.01)
    assert float(r(r.half_amplitude_wavelength_m)) == pytest.approx(0.5, abs=1e-12)
    g = RawinsondeResponse(600.0, "gaussian")
    assert float(g(r.half_amplitude_wavelength_m)) == pytest.approx(0.5, abs=1e-12)
    assert float(r(1e12)) == pytest.approx(1.0) and float(g(1e12)) == pytest.approx(1.0)
    # independent check: a centred 600 m running mean by direct (trapezoid) convolution on a
    # fine grid agrees with the FFT filter away from the ends (the boxcar reaches only 300 m)
    dz = 5.0
    h = np.arange(0.0, 12000.0 + dz / 2, dz)
    rng = np.random.default_rng(3)
    x = np.zeros_like(h)
    for lam in rng.uniform(300.0, 5000.0, size=12):
        x += rng.normal() * np.cos(2 * np.pi * h / lam + rng.uniform(0, 2 * np.pi))
    s = split_profile(WindProfile(h, x))
    m = int(round(300.0 / dz))
    kern = np.ones(2 * m + 1)
    kern[[0, -1]] = 0.5
    kern /= kern.sum()
    direct = np.convolve(x, kern, mode="same")
    inner = slice(2 * m, h.size - 2 * m)
    err = np.max(np.abs(direct[inner] - s.filtered.wind_m_s[inner])) / np.max(np.abs(x))
    assert err < 3e-3, f"trapezoid discretisation error O((2 pi dz/lambda)^2/12) ~ 1e-3: {err}"


def test_split_needs_uniform_grid_or_step():
    p = WindProfile([0.0, 10.0, 30.0, 35.0], [1.0, 2.0, 3.0, 4.0])
    with pytest.raises(InputError, match="uniform"):
        split_profile(p)
    s = split_profile(p, step_m=5.0)
    assert s.filtered.altitude_m.size == 8


def test_turbulence_spectrum_is_one_minus_response_squared_times_input():
    # generalized harmonic analysis (Ryan & Scoggins eq. 11): S_turb = |1 - H|^2 S_in. 1000
    # profiles, bands of >= 4 bins (Hann): relative sd <= sqrt(1.5/4000) = 1.9 %; 10 % is 5 sd.
    # Only bands where (1 - H)^2 > 0.05 are compared (the ratio is ill-conditioned below).
    h = uniform_grid(2000.0, 16000.0, 25.0)
    s = VonKarmanSpectrum(5.0, 1000.0)
    e = generate_ensemble(1000, spectrum=s, altitude_m=h, seed=21)
    resp = RawinsondeResponse()
    _, turb = split_ensemble(e.wind_m_s, step_m=25.0, response=resp)
    est = estimate_psd(turb, step_m=25.0)
    g = (1.0 - resp.of_wavenumber(est.k_cyc_m)) ** 2
    target = g * s(est.k_cyc_m)
    edges = np.geomspace(10 * est.k_cyc_m[0], est.k_cyc_m[-1], 12)
    k, r, cnt = band_average(est.k_cyc_m, est.psd / target, edges)
    kg, gm, _ = band_average(est.k_cyc_m, g, edges)
    keep = gm > 0.05
    assert cnt.min() >= 4 and keep.sum() >= 6
    assert np.all(np.abs(r[keep] - 1.0) < 0.10), f"ratio {np.round(r, 3)}"
