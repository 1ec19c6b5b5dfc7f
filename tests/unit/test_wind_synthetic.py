"""Synthetic design profiles: Ryan/MSFC envelope construction, Mori, Baron reversal."""

import math

import numpy as np
import pytest
from scipy import stats

from lvctl.env.wind import (
    BandStatistics,
    band_statistics,
    ellipse_radius,
    envelope_profile,
    load_shear_envelope,
    load_speed_envelope,
    mori_profile,
    one_minus_cosine_gust,
    shear_reversal,
)
from lvctl.errors import InputError


def test_shipped_envelopes_carry_their_source():
    env, she = load_speed_envelope(), load_shear_envelope()
    for e in (env, she):
        assert "Ryan & Scoggins (1966)" in e.source and "TM X-53328" in e.source
        assert "RECONSTRUCTED" in e.source
    assert env.percentile == 95.0 and she.percentile == 99.0
    # sub-km shears follow Fichtl's (1972) Delta_h^0.7 law from the 1 km value (file comment)
    d = np.array([100.0, 200.0, 400.0, 600.0, 800.0])
    np.testing.assert_allclose(she(d), 27.6 * (d / 1000.0) ** 0.7, atol=0.006)
    # no extrapolation of the table: held at the 5 km value beyond it, zero at zero scale
    np.testing.assert_allclose(she([0.0, 5000.0, 8000.0]), [0.0, 61.72, 61.72])


@pytest.mark.parametrize("peak_km", [4.0, 9.0, 12.0, 14.0])
def test_envelope_profile_peaks_and_lies_on_envelopes(peak_km):
    env, she = load_speed_envelope(), load_shear_envelope()
    hp = peak_km * 1000.0
    p = envelope_profile(hp)
    i = int(np.argmax(p.wind_m_s))
    assert p.altitude_m[i] == pytest.approx(hp, abs=1e-9), "peak at the requested altitude"
    assert p.wind_m_s[i] == pytest.approx(float(env(hp)), abs=1e-12), "peak on the 95% envelope"
    w, h = p.wind_m_s, p.altitude_m
    on_speed = np.isclose(w, env(h), atol=1e-9)
    on_shear = np.isclose(w, env(hp) - she(h - hp), atol=1e-9)
    floor = np.isclose(w, 0.0, atol=1e-12)
    assert np.all(on_speed | on_shear | floor), "every point lies on an envelope"
    assert np.all(w <= env(h) + 1e-9)
    # the build-up over each tabulated scale below the peak equals the 99% speed change
    for d, du in zip(she.scale_m, she.speed_change_m_s, strict=True):
        if hp - d >= h[0] and env(hp) - du > 0:
            assert env(hp) - p(hp - d) == pytest.approx(du, abs=1e-9)


def test_gust_adds_a_one_minus_cosine_at_the_peak():
    p0 = envelope_profile(9000.0)
    p1 = envelope_profile(9000.0, gust=True, gust_amplitude_m_s=9.0, gust_length_m=300.0)
    d = p1.wind_m_s - p0.wind_m_s
    h = p0.altitude_m
    expect = np.where(np.abs(h - 9000.0) <= 150.0,
                      4.5 * (1.0 - np.cos(2 * math.pi * (h - 8850.0) / 300.0)), 0.0)
    np.testing.assert_allclose(d, expect, atol=1e-12)
    assert d.max() == pytest.approx(9.0)
    g = one_minus_cosine_gust([0.0, 50.0, 100.0], center_m=50.0, length_m=100.0, amplitude_m_s=2)
    np.testing.assert_allclose(g, [0.0, 2.0, 0.0], atol=1e-15)


def test_envelope_percentile_guard():
    with pytest.raises(InputError, match="95"):
        envelope_profile(9000.0, percentile=99.0)
    with pytest.raises(InputError, match="outside"):
        envelope_profile(40000.0)


def test_ellipse_radius_and_coverage():
    # P(inside k-sigma ellipse) = 1 - exp(-k^2/2): Mori's 2.45 sigma holds 95.02 %
    assert 1 - math.exp(-(2.45**2) / 2) == pytest.approx(0.9502, abs=1e-4)
    assert ellipse_radius(0.95) == pytest.approx(2.4477, abs=1e-4)
    rng = np.random.default_rng(5)
    x = rng.multivariate_normal([3.0, -1.0], [[4.0, 1.5], [1.5, 2.0]], size=200_000)
    d = x - [3.0, -1.0]
    m2 = np.einsum("ni,ij,nj->n", d, np.linalg.inv([[4.0, 1.5], [1.5, 2.0]]), d)
    frac = np.mean(m2 <= ellipse_radius(0.95) ** 2)
    assert frac == pytest.approx(0.95, abs=0.002), "binomial sd 0.0005 for 2e5 draws"


def _stats(high_only=False):
    h = np.arange(2000.0, 8001.0, 500.0)
    n = h.size
    # launch azimuth 90: in-plane headwind = -east; means built so headwind m(h) peaks at 6 km
    m = 20.0 + 10.0 * np.exp(-(((h - 6000.0) / 1500.0) ** 2))
    cov = np.zeros((n, 2, 2))
    cov[:, 0, 0] = 16.0
    cov[:, 1, 1] = 9.0
    return BandStatistics(h, 500.0, -m, np.zeros(n), cov, np.full(n - 1, 6.0), 95.0, 90.0, 100)


def test_mori_levels_for_principal_axis():
    st = _stats()
    m, hi, lo = st.in_plane_levels(0.95)
    k = ellipse_radius(0.95)
    np.testing.assert_allclose(hi - m, k * 4.0, rtol=1e-12)  # sigma along flight axis = 4
    _, hi2, _ = st.in_plane_levels(0.95, method="support")
    np.testing.assert_allclose(hi2, hi, rtol=1e-12)


@pytest.mark.parametrize("peak_m", [3000.0, 6000.0, 7500.0])
def test_mori_profile_peak_and_envelopes(peak_m):
    st = _stats()
    _, hi, lo = st.in_plane_levels(0.95)
    p = mori_profile(st, peak_altitude_m=peak_m)
    w = p.wind_m_s
    j = int(np.argmin(np.abs(st.altitude_m - peak_m)))
    assert w[j] == pytest.approx(hi[j]) and int(np.argmax(w)) == j
    assert np.all(w <= hi + 1e-12) and np.all(w >= lo - 1e-12)
    # away from the peak each step is one 95% shear, unless it sits on an envelope
    for i in range(w.size):
        if i == j:
            continue
        nb = i - 1 if i > j else i + 1
        step = abs(w[nb] - w[i])
        assert (np.isclose(step, 6.0) or np.isclose(w[i], hi[i]) or np.isclose(w[i], lo[i]))
    low = mori_profile(st, peak_altitude_m=peak_m, side="low")
    assert low.wind_m_s[j] == pytest.approx(lo[j]) and int(np.argmin(low.wind_m_s)) == j


def test_band_statistics_recover_gaussian_parameters():
    rng = np.random.default_rng(11)
    h = np.arange(0.0, 3000.0 + 1, 50.0)
    n = 4000
    # band-constant winds: each band's east wind ~ N(10, 3^2), north ~ N(0, 2^2), independent
    nodes = np.arange(0.0, 3001.0, 500.0)
    ub = 10.0 + 3.0 * rng.standard_normal((n, nodes.size))
    vb = 2.0 * rng.standard_normal((n, nodes.size))
    idx = np.rint(h / 500.0).astype(int)
    st = band_statistics(h, ub[:, idx], vb[:, idx], azimuth_deg=0.0)
    np.testing.assert_allclose(st.mean_east_m_s, 10.0, atol=0.15)  # 3/sqrt(4000)=0.05
    np.testing.assert_allclose(st.cov_m2_s2[:, 0, 0], 9.0, rtol=0.08)  # sd of var ~ 2.2 %
    # azimuth 0: in-plane = -north; |difference| of two N(0, 4) is half-normal with sd 2 sqrt 2
    q = stats.halfnorm.ppf(0.95, scale=2.0 * math.sqrt(2.0))
    np.testing.assert_allclose(st.shear_abs_m_s, q, rtol=0.06)


def test_baron_reversal_closed_form():
    ft = 0.3048
    h = np.array([29000.0, 30000.0, 32500.0, 35000.0, 37500.0, 40000.0, 41000.0]) * ft
    p = shear_reversal(h)
    # Baron (1961): 0 at 30,000 ft, 100 ft/s at 35,000 ft, 0 at 40,000 ft (Lambda = 10,000 ft)
    np.testing.assert_allclose(p.wind_m_s / ft, [0, 0, 50, 100, 50, 0, 0], atol=1e-9)
