"""Turbulence spectra: a parametric model and estimates from profile ensembles.

Conventions. Wavenumber ``k`` is in cycles per metre (``k = 1/lambda``); a
spectrum ``S(k)`` is one-sided, so the variance is ``integral_0^inf S(k) dk``
and its unit is (m/s)^2 per (cycle/m). A vehicle rising at ``V`` m/s meets
wavelength ``lambda`` at the flight-time frequency ``f = V / lambda = V k`` Hz,
so ``S_f(f) = S(f / V) / V`` keeps the variance (Ryan & Scoggins 1966,
section I.C: spectra "transformed from wave numbers to frequency in vehicle
flight time near the maximum dynamic pressure region").
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.special import gamma as _gamma

from lvctl.errors import InputError

__all__ = [
    "VonKarmanSpectrum",
    "SpectrumEstimate",
    "estimate_psd",
    "psd_in_flight_frequency",
    "band_average",
]

#: von Karman constant c with integral_0^inf dk / (1 + (2 pi c L k)^2)^(5/6) = 1/(4L):
#: c = Gamma(1/3) / (sqrt(pi) Gamma(5/6)) = 1.33898 (the textbook 1.339).
VON_KARMAN_C = _gamma(1.0 / 3.0) / (math.sqrt(math.pi) * _gamma(5.0 / 6.0))


@dataclass(frozen=True)
class VonKarmanSpectrum:
    """One-sided wavenumber spectrum of horizontal wind along altitude.

    ``shape="von-karman"``: ``S(k) = 4 L sigma^2 / (1 + (2 pi c L k)^2)^(5/6)``
    with ``c = 1.33898`` (:data:`VON_KARMAN_C`), so the variance is exactly
    ``sigma^2`` and the high-wavenumber slope is the inertial ``k^(-5/3)``.
    ``shape="dryden"``: ``S(k) = 4 L sigma^2 / (1 + (2 pi L k)^2)`` (variance
    ``sigma^2``, slope ``k^-2``): the exponential correlation ``exp(-|dz|/L)``.

    Parameters
    ----------
    sigma_m_s : float
        Standard deviation of the process.
    length_m : float
        Integral scale ``L``.
    shape : {"von-karman", "dryden"}
        Spectral form.

    Notes
    -----
    These are the aeronautical turbulence forms (e.g. MIL-F-8785C) applied to
    the vertical structure of the horizontal wind, a modelling choice: Ryan &
    Scoggins (1966) show the measured Jimsphere turbulence spectrum only as a
    figure (Fig. 4, absent from the seed), so no fitted ``sigma``, ``L`` are
    claimed here; fit them to measured profiles with :func:`estimate_psd`.

    References
    ----------
    Ryan & Scoggins (1966), section I.C and Fig. 4; von Karman (1948).
    """

    sigma_m_s: float
    length_m: float
    shape: str = "von-karman"

    def __post_init__(self):
        if not (self.sigma_m_s >= 0 and math.isfinite(self.sigma_m_s)):
            raise InputError(f"sigma_m_s must be >= 0, got {self.sigma_m_s!r}")
        if not (self.length_m > 0 and math.isfinite(self.length_m)):
            raise InputError(f"length_m must be positive, got {self.length_m!r}")
        if self.shape not in ("von-karman", "dryden"):
            raise InputError(f"shape must be 'von-karman' or 'dryden', got {self.shape!r}")

    @property
    def variance(self) -> float:
        """``sigma_m_s ** 2``, the integral of the spectrum over ``k >= 0``."""
        return self.sigma_m_s**2

    def __call__(self, k_cyc_m) -> np.ndarray:
        """Evaluate ``S(k)`` in (m/s)^2 / (cycle/m) at ``k_cyc_m >= 0``."""
        k = np.abs(np.asarray(k_cyc_m, dtype=float))
        L = self.length_m
        if self.shape == "dryden":
            return 4.0 * L * self.variance / (1.0 + (2.0 * math.pi * L * k) ** 2)
        x = 2.0 * math.pi * VON_KARMAN_C * L * k
        return 4.0 * L * self.variance / (1.0 + x * x) ** (5.0 / 6.0)

    def in_flight_frequency(self, freq_hz, *, ascent_speed_m_s: float) -> np.ndarray:
        """Evaluate the spectrum in flight-time frequency: ``S(f / V) / V``, (m/s)^2 / Hz."""
        return self(np.asarray(freq_hz, dtype=float) / ascent_speed_m_s) / ascent_speed_m_s


@dataclass(frozen=True)
class SpectrumEstimate:
    """An averaged one-sided PSD estimate.

    Attributes
    ----------
    k_cyc_m : ndarray
        Wavenumbers (cycles/m), zero excluded.
    psd : ndarray
        Ensemble-averaged PSD, (m/s)^2 / (cycle/m).
    n_averages : int
        Number of periodograms averaged (profiles times segments).
    step_m : float
        Altitude step of the data.
    """

    k_cyc_m: np.ndarray
    psd: np.ndarray
    n_averages: int
    step_m: float

    def in_flight_frequency(self, ascent_speed_m_s: float) -> tuple[np.ndarray, np.ndarray]:
        """Return ``(freq_hz, psd_per_hz)`` for a vehicle rising at ``ascent_speed_m_s``."""
        return psd_in_flight_frequency(self.k_cyc_m, self.psd, ascent_speed_m_s=ascent_speed_m_s)


def psd_in_flight_frequency(k_cyc_m, psd, *, ascent_speed_m_s: float):
    """Map a wavenumber PSD to flight-time frequency: ``f = V k``, ``S_f = S_k / V``.

    Parameters
    ----------
    k_cyc_m : array_like
        Wavenumbers [cycles/m].
    psd : array_like
        PSD per wavenumber [(m/s)^2 per cycle/m].
    ascent_speed_m_s : float
        Vertical speed ``V`` of the vehicle through the layer (> 0).

    Raises
    ------
    InputError
        Non-positive ascent speed.
    """
    V = float(ascent_speed_m_s)
    if not (V > 0 and math.isfinite(V)):
        raise InputError(f"ascent speed must be positive, got {ascent_speed_m_s!r} m/s")
    return np.asarray(k_cyc_m, dtype=float) * V, np.asarray(psd, dtype=float) / V


def estimate_psd(
    wind_m_s,
    *,
    step_m: float,
    window: str = "hann",
    detrend: str = "linear",
    segment_n: int | None = None,
) -> SpectrumEstimate:
    """Average periodograms over an ensemble of profiles (vectorised FFT).

    Parameters
    ----------
    wind_m_s : array-like, shape (n_profiles, n_altitudes) or (n_altitudes,)
        Profiles on a uniform altitude grid.
    step_m : float
        Grid step.
    window : {"hann", "none"}
        Taper of each segment; the PSD is normalised by the window power, so a
        white process gives its variance per unit bandwidth either way. Use
        ``"none"`` only for periodic records (leakage otherwise).
    detrend : {"linear", "mean", "none"}
        Removed from each segment before the transform.
    segment_n : int, optional
        Welch segments of this many points, half overlapping; default one
        segment per profile.

    Returns
    -------
    SpectrumEstimate
        One-sided PSD at ``k_m = m / (N step)``, ``m = 1 .. N/2``.

    References
    ----------
    Ryan & Scoggins (1966), section I.C (average spectrum of 407 profiles);
    Welch (1967).
    """
    x = np.atleast_2d(np.asarray(wind_m_s, dtype=float))
    if x.ndim != 2:
        raise InputError(f"profiles must be a 2-D array, got shape {x.shape}")
    if not np.all(np.isfinite(x)):
        raise InputError("profiles contain NaN or infinite values")
    if not (step_m > 0):
        raise InputError(f"step_m must be positive, got {step_m!r}")
    n = x.shape[1] if segment_n is None else int(segment_n)
    if n < 8 or n > x.shape[1]:
        raise InputError(f"segment of {n} points for profiles of {x.shape[1]} points")
    hop = n if segment_n is None else max(n // 2, 1)
    starts = np.arange(0, x.shape[1] - n + 1, hop)
    seg = np.stack([x[:, s : s + n] for s in starts], axis=1).reshape(-1, n)
    if detrend == "linear":
        t = np.arange(n) - (n - 1) / 2.0
        slope = seg @ t / (t @ t)
        seg = seg - seg.mean(axis=1, keepdims=True) - slope[:, None] * t
    elif detrend == "mean":
        seg = seg - seg.mean(axis=1, keepdims=True)
    elif detrend != "none":
        raise InputError(f"detrend must be 'linear', 'mean' or 'none', got {detrend!r}")
    if window == "hann":
        w = np.hanning(n + 1)[:n] if n > 1 else np.ones(1)
    elif window == "none":
        w = np.ones(n)
    else:
        raise InputError(f"window must be 'hann' or 'none', got {window!r}")
    X = np.fft.rfft(seg * w, axis=1)
    p = (np.abs(X) ** 2).mean(axis=0) * step_m / np.sum(w * w)
    p[1:] *= 2.0
    if n % 2 == 0:
        p[-1] /= 2.0  # the Nyquist bin is not doubled
    k = np.fft.rfftfreq(n, d=step_m)
    return SpectrumEstimate(k[1:], p[1:], int(seg.shape[0]), float(step_m))


def band_average(k_cyc_m, psd, edges) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Average a PSD over bands ``[edges[i], edges[i+1])``.

    Returns
    -------
    k_centre : ndarray
        Geometric band centres.
    psd_mean : ndarray
        Mean PSD of the bins in each band.
    count : ndarray of int
        Bins per band (bands with none are dropped).
    """
    k = np.asarray(k_cyc_m, dtype=float)
    p = np.asarray(psd, dtype=float)
    e = np.asarray(edges, dtype=float)
    idx = np.searchsorted(e, k, side="right") - 1
    ok = (idx >= 0) & (idx < e.size - 1)
    cnt = np.bincount(idx[ok], minlength=e.size - 1)
    tot = np.bincount(idx[ok], weights=p[ok], minlength=e.size - 1)
    keep = cnt > 0
    centre = np.sqrt(e[:-1] * e[1:])
    return centre[keep], tot[keep] / cnt[keep], cnt[keep]
