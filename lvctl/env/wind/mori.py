"""Mori's synthetic design wind: 95 % winds in 500 m bands joined by 95 % shears.

Mori (1999), section 3 and Fig. 7: measured winds are taken as independent
over 500 m altitude bands. In each band the horizontal wind vector is
bivariate normal; a 95 % wind is one on the 2.45-sigma probability ellipse
*in the flight direction*, which gives two 95 % levels per band, high and
low. The wind shear of a measurement is the altitude derivative of the wind
and the 95 % shear is defined alike. The synthetic wind peaking at ``h_p``
connects 95 % shears along successive 500 m bands so that the peak wind occurs
at ``h_p``.

The probability inside the ``k``-sigma ellipse of a bivariate normal is
``1 - exp(-k^2 / 2)``; ``k = 2.45`` gives 0.9502, and in general
``k = sqrt(-2 ln(1 - p))`` (:func:`ellipse_radius`).

lvctl's reading of the construction (the figure is not in the seed):
``w(h_p) = high(h_p)`` and, stepping band by band away from the peak,
``w_next = clip(w - s95, low, high)`` with ``s95`` the 95 % shear magnitude
times the band spacing; so every point lies on the high envelope, on the low
envelope, or exactly one 95 % shear step from its neighbour nearer the peak.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lvctl.env.wind.profile import WindProfile
from lvctl.errors import InputError

__all__ = ["ellipse_radius", "BandStatistics", "band_statistics", "mori_profile"]


def ellipse_radius(probability: float) -> float:
    """Radius ``k`` (in sigmas) of the bivariate-normal ellipse holding ``probability``.

    ``k = sqrt(-2 ln(1 - p))``: 2.4477 for 0.95 (Mori's "2.45 sigma").

    Parameters
    ----------
    probability : float
        Probability ``p`` in (0, 1) held by the ellipse.

    References
    ----------
    Mori (1999), section 3.
    """
    p = float(probability)
    if not 0 < p < 1:
        raise InputError(f"probability must lie in (0, 1), got {probability!r}")
    return math.sqrt(-2.0 * math.log1p(-p))


@dataclass(frozen=True)
class BandStatistics:
    """Per-band statistics of an ensemble of vector wind profiles.

    Attributes
    ----------
    altitude_m : ndarray, shape (n_bands,)
        Band centres ``h0, h0 + band_m, ...`` from the lowest altitude of the
        data; each band holds the samples nearest its centre (the end bands are
        half bands), so a 2-16 km grid gives centres on whole 500 m steps.
    band_m : float
        Band thickness.
    mean_east_m_s, mean_north_m_s : ndarray
        Mean air-velocity components of the band-averaged wind.
    cov_m2_s2 : ndarray, shape (n_bands, 2, 2)
        Covariance of (east, north).
    shear_abs_m_s : ndarray, shape (n_bands - 1,)
        Samples' percentile of ``|dw|`` between successive bands of the
        in-plane component (speed change over ``band_m``), at ``shear_percentile``.
    shear_percentile : float
        Percent.
    azimuth_deg : float
        Launch azimuth used for the in-plane shears.
    n_profiles : int
        Ensemble size.
    label : str
        Source of the data.
    """

    altitude_m: np.ndarray
    band_m: float
    mean_east_m_s: np.ndarray
    mean_north_m_s: np.ndarray
    cov_m2_s2: np.ndarray
    shear_abs_m_s: np.ndarray
    shear_percentile: float
    azimuth_deg: float
    n_profiles: int
    label: str = ""

    def in_plane_levels(self, probability: float = 0.95, *, method: str = "intersection"):
        """High and low in-plane (headwind-positive) wind levels of each band.

        Parameters
        ----------
        probability : float
            Ellipse probability (0.95: Mori's 2.45-sigma ellipse).
        method : {"intersection", "support"}
            ``"intersection"``: the points where the line through the mean along
            the flight direction meets the ellipse, ``m +/- k / sqrt(a' C^-1 a)``
            (Mori's "on the ellipse in the flight direction");
            ``"support"``: the extreme projections ``m +/- k sqrt(a' C a)``.
            Equal when the flight direction is a principal axis.

        Returns
        -------
        mean, high, low : ndarray
            In-plane mean and the two 95 % levels.
        """
        k = ellipse_radius(probability)
        a = np.deg2rad(self.azimuth_deg)
        up = np.array([-math.sin(a), -math.cos(a)])  # uprange unit vector (east, north)
        m = self.mean_east_m_s * up[0] + self.mean_north_m_s * up[1]
        if method == "support":
            r = k * np.sqrt(np.einsum("i,nij,j->n", up, self.cov_m2_s2, up))
        elif method == "intersection":
            inv = np.linalg.inv(self.cov_m2_s2)
            r = k / np.sqrt(np.einsum("i,nij,j->n", up, inv, up))
        else:
            raise InputError(f"method must be 'intersection' or 'support', got {method!r}")
        return m, m + r, m - r


def band_statistics(
    altitude_m,
    east_m_s,
    north_m_s,
    *,
    azimuth_deg: float,
    band_m: float = 500.0,
    shear_percentile: float = 95.0,
    label: str = "",
) -> BandStatistics:
    """Band-average an ensemble of vector profiles and form Mori's statistics.

    Parameters
    ----------
    altitude_m : array-like, shape (n_altitudes,)
        Common uniform grid.
    east_m_s, north_m_s : array-like, shape (n_profiles, n_altitudes)
        Air-velocity components of each profile.
    azimuth_deg : float
        Launch azimuth (for the in-plane shears).
    band_m : float
        Band thickness (Mori: 500 m).
    shear_percentile : float
        Percentile of the in-plane speed change between successive bands.
    label : str
        Data source.

    Returns
    -------
    BandStatistics

    References
    ----------
    Mori (1999), section 3.
    """
    h = np.asarray(altitude_m, dtype=float)
    u = np.atleast_2d(np.asarray(east_m_s, dtype=float))
    v = np.atleast_2d(np.asarray(north_m_s, dtype=float))
    if u.shape != v.shape or u.shape[1] != h.size:
        raise InputError(f"east/north shapes {u.shape}, {v.shape} do not match {h.size} altitudes")
    if u.shape[0] < 3:
        raise InputError(f"band statistics need >= 3 profiles, got {u.shape[0]}")
    if not (band_m > 0):
        raise InputError(f"band_m must be positive, got {band_m!r}")
    nodes = np.arange(h[0], h[-1] + 1e-9 * band_m, band_m)
    if nodes.size < 3:
        raise InputError(f"the profiles span less than two {band_m} m bands")
    nb = nodes.size
    idx = np.clip(np.rint((h - h[0]) / band_m).astype(int), 0, nb - 1)
    cnt = np.bincount(idx, minlength=nb).astype(float)
    if np.any(cnt == 0):
        raise InputError(f"some {band_m} m bands hold no altitude sample; use a finer grid")
    P = np.zeros((nb, h.size))
    P[idx, np.arange(h.size)] = 1.0
    P /= cnt[:, None]
    ub, vb = u @ P.T, v @ P.T  # (n_profiles, n_bands) band averages
    mu, mv = ub.mean(axis=0), vb.mean(axis=0)
    du, dv = ub - mu, vb - mv
    n = u.shape[0]
    cov = np.empty((nb, 2, 2))
    cov[:, 0, 0] = (du * du).sum(axis=0) / (n - 1)
    cov[:, 1, 1] = (dv * dv).sum(axis=0) / (n - 1)
    cov[:, 0, 1] = cov[:, 1, 0] = (du * dv).sum(axis=0) / (n - 1)
    a = np.deg2rad(float(azimuth_deg))
    w = -(ub * math.sin(a) + vb * math.cos(a))
    shear = np.percentile(np.abs(np.diff(w, axis=1)), shear_percentile, axis=0)
    return BandStatistics(
        altitude_m=nodes,
        band_m=float(band_m),
        mean_east_m_s=mu,
        mean_north_m_s=mv,
        cov_m2_s2=cov,
        shear_abs_m_s=shear,
        shear_percentile=float(shear_percentile),
        azimuth_deg=float(azimuth_deg),
        n_profiles=int(n),
        label=label,
    )


def mori_profile(
    stats: BandStatistics,
    *,
    peak_altitude_m: float,
    probability: float = 0.95,
    method: str = "intersection",
    side: str = "high",
) -> WindProfile:
    """Mori's synthetic wind peaking at ``peak_altitude_m`` (nearest band centre).

    Parameters
    ----------
    stats : BandStatistics
        Band statistics of the site and month (:func:`band_statistics`).
    peak_altitude_m : float
        Requested peak altitude; the nearest band centre is used.
    probability : float
        Ellipse probability (0.95: 2.45 sigma).
    method : {"intersection", "support"}
        See :meth:`BandStatistics.in_plane_levels`.
    side : {"high", "low"}
        ``"high"`` builds the peak on the high (headwind) 95 % level, shears
        reducing the wind away from it; ``"low"`` mirrors the construction onto
        the low level (strongest tailwind), shears raising it away from the peak.

    Returns
    -------
    WindProfile
        On the band centres, with ``meta`` holding the envelopes' use; the
        high/low levels are in :meth:`BandStatistics.in_plane_levels`.

    References
    ----------
    Mori (1999), section 3, Fig. 7 (peak at 9 km; peaks from 2 to 15 km used).
    """
    _, high, low = stats.in_plane_levels(probability, method=method)
    if side == "low":
        high, low = -low, -high
    elif side != "high":
        raise InputError(f"side must be 'high' or 'low', got {side!r}")
    h = stats.altitude_m
    if not (h[0] - stats.band_m / 2 <= peak_altitude_m <= h[-1] + stats.band_m / 2):
        raise InputError(
            f"peak altitude {peak_altitude_m!r} m lies outside the bands "
            f"[{h[0] - stats.band_m / 2}, {h[-1] + stats.band_m / 2}] m"
        )
    j = int(np.argmin(np.abs(h - peak_altitude_m)))
    w = np.empty_like(high)
    w[j] = high[j]
    for i in range(j + 1, h.size):
        w[i] = np.clip(w[i - 1] - stats.shear_abs_m_s[i - 1], low[i], high[i])
    for i in range(j - 1, -1, -1):
        w[i] = np.clip(w[i + 1] - stats.shear_abs_m_s[i], low[i], high[i])
    if side == "low":
        w = -w
    meta = {
        "construction": "Mori (1999) section 3: 95% winds joined by 95% shears in 500 m bands",
        "side": side,
        "peak_altitude_m": float(h[j]),
        "probability": probability,
        "ellipse_sigma": round(ellipse_radius(probability), 6),
        "band_m": stats.band_m,
        "azimuth_deg": stats.azimuth_deg,
        "data": stats.label,
    }
    return WindProfile(h, w, label=f"SYNTHETIC Mori design profile, peak {h[j] / 1000:g} km",
                       meta=meta)
