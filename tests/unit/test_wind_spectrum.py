"""Turbulence spectra, PSD estimation and seeded ensembles with a target spectrum."""

import math

import numpy as np
import pytest
from scipy import integrate, signal

from lvctl.env.wind import (
    VonKarmanSpectrum,
    WindProfile,
    check_normality,
    check_stationarity,
    estimate_psd,
    generate_ensemble,
    psd_in_flight_frequency,
    read_ensemble,
    write_ensemble,
)
from lvctl.env.wind.profile import uniform_grid
from lvctl.env.wind.spectrum import band_average
from lvctl.errors import InputError

H = uniform_grid(2000.0, 16000.0, 25.0)


@pytest.mark.parametrize("shape", ["von-karman", "dryden"])
def test_parametric_spectrum_variance_is_sigma_squared(shape):
    s = VonKarmanSpectrum(2.5, 700.0, shape)
    # integrate in log k to cover the slow k^-5/3 tail accurately
    val, err = integrate.quad(lambda x: s(math.exp(x)) * math.exp(x), -40.0, 30.0, limit=1000)
    assert val == pytest.approx(6.25, rel=1e-7), "variance = sigma^2 by construction of c"


def test_von_karman_slopes_and_flight_frequency():
    s = VonKarmanSpectrum(1.0, 500.0)
    k = np.array([1.0, 2.0])
    slope = np.log(s(k[1]) / s(k[0])) / np.log(2.0)
    assert slope == pytest.approx(-5.0 / 3.0, abs=1e-4), "inertial range k^-5/3"
    assert s(0.0) == pytest.approx(4 * 500.0), "S(0) = 4 L sigma^2"
    f = np.array([0.5, 1.0, 2.0])
    np.testing.assert_allclose(s.in_flight_frequency(f, ascent_speed_m_s=500.0),
                               s(f / 500.0) / 500.0, rtol=1e-15)
    with pytest.raises(InputError):
        psd_in_flight_frequency([1.0], [1.0], ascent_speed_m_s=0.0)


def test_psd_estimator_matches_scipy_periodogram():
    rng = np.random.default_rng(4)
    x = rng.normal(size=(3, 512))
    est = estimate_psd(x, step_m=25.0, window="hann", detrend="mean")
    f, p = signal.periodogram(x, fs=1 / 25.0, window="hann", detrend="constant", axis=-1)
    np.testing.assert_allclose(est.k_cyc_m, f[1:], rtol=1e-12)
    np.testing.assert_allclose(est.psd, p.mean(axis=0)[1:], rtol=1e-10)
    w = estimate_psd(x, step_m=25.0, segment_n=128, detrend="linear")
    fw, pw = signal.welch(x, fs=1 / 25.0, window="hann", nperseg=128, noverlap=64,
                          detrend="linear", axis=-1)
    np.testing.assert_allclose(w.psd, pw.mean(axis=0)[1:], rtol=1e-10)


def test_periodic_generation_has_exactly_the_target_expectation():
    # pad_factor=1, no window: E[periodogram] = S(k_m) exactly; 2000 profiles, bands of >= 4
    # bins: relative sd <= 1/sqrt(2000*4) = 1.1 %, so 5 % is > 4 sd for every band.
    s = VonKarmanSpectrum(2.0, 500.0)
    ens = generate_ensemble(2000, spectrum=s, altitude_m=H, seed=7, pad_factor=1)
    est = estimate_psd(ens.wind_m_s, step_m=25.0, window="none", detrend="none")
    edges = np.geomspace(10 * est.k_cyc_m[0], est.k_cyc_m[-2], 12)
    k, r, cnt = band_average(est.k_cyc_m, est.psd / s(est.k_cyc_m), edges)
    assert cnt.min() >= 4
    np.testing.assert_allclose(r, 1.0, atol=0.05)
    # variance of the periodic record: the target summed over the grid's wavenumbers
    km = np.fft.rfftfreq(H.size, d=25.0)[1:]
    assert ens.wind_m_s.var() == pytest.approx(np.sum(s(km)) / (H.size * 25.0), rel=0.03)


def test_ensemble_matches_target_psd_within_10_percent_over_a_decade():
    # Default generation (padded, non-periodic record) estimated the way measured data are
    # (Hann window, linear detrend, about the ensemble mean). Each periodogram bin is chi^2
    # with 2 dof: relative sd 1/sqrt(n) per bin for n profiles; a band of m bins with Hann
    # (neighbour bins correlated, equivalent noise bandwidth 1.5 bins) has relative sd about
    # sqrt(1.5/(n m)). n = 1000, m >= 4: sd <= 1.9 %, so 10 % is >= 5 sd (family-wise false
    # failure over 11 bands < 1e-5). Bins >= 10 avoid the window's leakage bias at the
    # lowest wavenumbers. The band spans 10/14 km to 280/14 km: 1.45 decades.
    s = VonKarmanSpectrum(2.0, 500.0)
    mean = WindProfile(H, 30.0 * np.exp(-(((H - 11000.0) / 3000.0) ** 2)))
    ens = generate_ensemble(1000, spectrum=s, altitude_m=H, mean=mean, seed=1)
    np.testing.assert_allclose(ens.mean().wind_m_s, mean.wind_m_s, atol=0.25)  # 3 sd = 0.19
    est = ens.psd(remove_mean=True)
    edges = np.geomspace(10 * est.k_cyc_m[0], 280 * est.k_cyc_m[0], 12)
    assert edges[-1] / edges[0] >= 10.0
    k, r, cnt = band_average(est.k_cyc_m, est.psd / s(est.k_cyc_m), edges)
    assert cnt.min() >= 4
    assert np.all(np.abs(r - 1.0) < 0.10), f"PSD ratio to target {np.round(r, 3)}"


def test_seed_reproducible_and_normal_and_stationary():
    s = VonKarmanSpectrum(1.5, 300.0)
    a = generate_ensemble(200, spectrum=s, altitude_m=H, seed=3)
    b = generate_ensemble(200, spectrum=s, altitude_m=H, seed=3)
    c = generate_ensemble(200, spectrum=s, altitude_m=H, seed=4)
    np.testing.assert_array_equal(a.wind_m_s, b.wind_m_s)
    assert not np.allclose(a.wind_m_s, c.wind_m_s)
    nc = check_normality(a)
    assert nc.passed and abs(nc.skewness) < 0.1 and abs(nc.excess_kurtosis) < 0.2
    sc = check_stationarity(a)
    assert sc.passed
    # a process whose variance doubles with altitude is caught
    grow = a.wind_m_s * np.linspace(1.0, 2.0, H.size)
    bad = type(a)(H, grow)
    assert not check_stationarity(bad).passed
    # a strongly non-Gaussian ensemble is caught
    skewed = type(a)(H, np.exp(a.wind_m_s))
    assert not check_normality(skewed).passed


def test_ensemble_csv_round_trip(tmp_path):
    s = VonKarmanSpectrum(1.0, 300.0)
    e = generate_ensemble(5, spectrum=s, altitude_m=H[:40], seed=2)
    write_ensemble(tmp_path / "e.csv", e, fmt="{:.17g}")
    f = read_ensemble(tmp_path / "e.csv")
    np.testing.assert_array_equal(f.wind_m_s, e.wind_m_s)
    np.testing.assert_array_equal(f.altitude_m, e.altitude_m)
