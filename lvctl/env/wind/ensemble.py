"""Ensembles of in-plane wind profiles: seeded generation and statistical checks.

Generation follows Ryan & Scoggins (1966), section III and Fig. 16: random
profiles are a monthly-mean profile plus a zero-mean Gaussian process with a
prescribed spectrum (their analog computer filtered white noise to "satisfy
the statistics of the daily variance and turbulence"). Here the process is
synthesised in one vectorised inverse FFT for all profiles.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy import stats

from lvctl.env.wind.profile import WindProfile, _check_altitude
from lvctl.env.wind.spectrum import SpectrumEstimate, estimate_psd
from lvctl.errors import InputError
from lvctl.io.table import read_table, write_table

__all__ = [
    "WindEnsemble",
    "generate_ensemble",
    "NormalityCheck",
    "StationarityCheck",
    "check_normality",
    "check_stationarity",
    "write_ensemble",
    "read_ensemble",
]


@dataclass(frozen=True)
class WindEnsemble:
    """In-plane wind profiles sharing one uniform altitude grid.

    Attributes
    ----------
    altitude_m : ndarray, shape (n_altitudes,)
        Uniform, strictly increasing grid.
    wind_m_s : ndarray, shape (n_profiles, n_altitudes)
        In-plane winds (positive uprange, a headwind).
    labels : tuple of str
        One label per profile (may be empty).
    label : str
        Description of the ensemble (source; "SYNTHETIC" where it is).
    meta : dict
        Extra metadata written with the ensemble.
    """

    altitude_m: np.ndarray
    wind_m_s: np.ndarray
    labels: tuple = ()
    label: str = ""
    meta: dict = field(default_factory=dict)

    def __post_init__(self):
        alt = np.asarray(self.altitude_m, dtype=float)
        w = np.atleast_2d(np.asarray(self.wind_m_s, dtype=float))
        where = f"wind ensemble {self.label!r}"
        if alt.ndim != 1 or w.ndim != 2 or w.shape[1] != alt.size:
            raise InputError(
                f"{where}: wind_m_s shape {w.shape} does not match {alt.size} altitudes"
            )
        if not (np.all(np.isfinite(alt)) and np.all(np.isfinite(w))):
            raise InputError(f"{where}: NaN or infinite values")
        _check_altitude(alt, where=where)
        d = np.diff(alt)
        if not np.allclose(d, d[0], rtol=1e-6, atol=0):
            raise InputError(f"{where}: the altitude grid must be uniform")
        if self.labels and len(self.labels) != w.shape[0]:
            raise InputError(f"{where}: {len(self.labels)} labels for {w.shape[0]} profiles")
        object.__setattr__(self, "altitude_m", alt)
        object.__setattr__(self, "wind_m_s", w)

    @property
    def n_profiles(self) -> int:
        """Number of profiles."""
        return int(self.wind_m_s.shape[0])

    @property
    def step_m(self) -> float:
        """Altitude step."""
        return float(self.altitude_m[1] - self.altitude_m[0])

    def profile(self, i: int) -> WindProfile:
        """Profile ``i`` as a :class:`WindProfile`."""
        lab = self.labels[i] if self.labels else f"{self.label} #{i}"
        return WindProfile(self.altitude_m, self.wind_m_s[i], label=lab)

    def mean(self) -> WindProfile:
        """Return the ensemble-mean profile (e.g. a monthly mean)."""
        mean = self.wind_m_s.mean(axis=0)
        return WindProfile(self.altitude_m, mean, label=f"mean of {self.label}")

    def psd(self, *, remove_mean: bool = True, **kw) -> SpectrumEstimate:
        """Averaged PSD (:func:`estimate_psd`), optionally about the ensemble mean."""
        x = self.wind_m_s - (self.wind_m_s.mean(axis=0) if remove_mean else 0.0)
        return estimate_psd(x, step_m=self.step_m, **kw)


def generate_ensemble(
    n_profiles: int,
    *,
    spectrum: Callable[[np.ndarray], np.ndarray],
    altitude_m,
    mean: WindProfile | None = None,
    seed: int | None = None,
    pad_factor: int = 2,
    label: str = "SYNTHETIC random ensemble",
) -> WindEnsemble:
    """Draw seeded Gaussian wind profiles with a target spectrum about a mean profile.

    Each profile is ``mean(h) + x(h)`` with ``x`` a zero-mean stationary
    Gaussian process whose one-sided PSD is ``spectrum(k)`` ((m/s)^2 per
    cycle/m). ``x`` is built on a periodic record of ``pad_factor * n``
    points from independent Gaussian Fourier coefficients,
    ``X_m = (N/2) sqrt(S(k_m) dk) (a + i b)``, and truncated to ``n`` points:
    with ``pad_factor=1`` the record is periodic and the expected periodogram
    equals ``S(k_m)`` exactly; padding removes the wrap-around correlation of
    top and bottom. All profiles come from one ``irfft`` call.

    Parameters
    ----------
    n_profiles : int
        Number of profiles.
    spectrum : callable
        ``S(k_cyc_m)``, e.g. a :class:`~lvctl.env.wind.spectrum.VonKarmanSpectrum`.
    altitude_m : array-like
        Uniform grid.
    mean : WindProfile, optional
        Monthly-mean profile added to every draw (interpolated on the grid).
    seed : int, optional
        Seed of :func:`numpy.random.default_rng`; the same seed gives the same ensemble.
    pad_factor : int
        Length of the synthesis record relative to the grid (>= 1).
    label : str
        Ensemble description.

    Returns
    -------
    WindEnsemble

    References
    ----------
    Ryan & Scoggins (1966), section III, Fig. 16; Shinozuka & Deodatis (1991)
    (spectral representation of Gaussian processes).
    """
    n_profiles = int(n_profiles)
    if n_profiles < 1:
        raise InputError(f"n_profiles must be >= 1, got {n_profiles}")
    if int(pad_factor) < 1:
        raise InputError(f"pad_factor must be >= 1, got {pad_factor!r}")
    h = np.asarray(altitude_m, dtype=float)
    _check_altitude(h, where="generate_ensemble")
    dz = float(h[1] - h[0])
    if not np.allclose(np.diff(h), dz, rtol=1e-6, atol=0):
        raise InputError("generate_ensemble: the altitude grid must be uniform")
    n = h.size
    nfft = int(pad_factor) * n
    k = np.fft.rfftfreq(nfft, d=dz)
    dk = 1.0 / (nfft * dz)
    s = np.asarray(spectrum(k), dtype=float)
    if s.shape != k.shape or not np.all(np.isfinite(s)) or np.any(s < 0):
        raise InputError("spectrum(k) must return finite, non-negative values of the shape of k")
    amp = np.sqrt(s * dk)
    amp[0] = 0.0
    rng = np.random.default_rng(seed)
    z = rng.standard_normal((n_profiles, k.size)) + 1j * rng.standard_normal((n_profiles, k.size))
    X = (nfft / 2.0) * amp * z
    if nfft % 2 == 0:
        X[:, -1] = nfft * amp[-1] * z[:, -1].real  # Nyquist: one real term
    x = np.fft.irfft(X, n=nfft, axis=1)[:, :n]
    if mean is not None:
        x = x + mean(h)
    meta = {"seed": seed, "pad_factor": int(pad_factor)}
    return WindEnsemble(h, x, label=label, meta=meta)


@dataclass(frozen=True)
class NormalityCheck:
    """Normality of an ensemble about its mean profile.

    Attributes
    ----------
    skewness, excess_kurtosis : float
        Of all deviations pooled (0 and 0 for a Gaussian).
    fraction_rejected : float
        Fraction of altitudes where D'Agostino-Pearson rejects normality of the
        across-profile sample at level ``alpha`` (about ``alpha`` if Gaussian).
    alpha : float
        Test level.
    passed : bool
        ``fraction_rejected <= 3 alpha`` (neighbouring altitudes are correlated,
        so the rejection count scatters more than a binomial).
    """

    skewness: float
    excess_kurtosis: float
    fraction_rejected: float
    alpha: float
    passed: bool


def check_normality(ens: WindEnsemble, *, alpha: float = 0.05) -> NormalityCheck:
    """Test that deviations from the mean profile are Gaussian (Ryan: "approximately Gaussian").

    Profiles are independent, so the across-profile sample at one altitude is
    an independent sample; ``scipy.stats.normaltest`` runs vectorised over
    altitudes. Needs at least 20 profiles.

    Parameters
    ----------
    ens : WindEnsemble
        The ensemble (at least 20 profiles).
    alpha : float
        Significance level of the test.
    """
    if ens.n_profiles < 20:
        raise InputError(f"normality check needs >= 20 profiles, got {ens.n_profiles}")
    d = ens.wind_m_s - ens.wind_m_s.mean(axis=0)
    p = stats.normaltest(d, axis=0).pvalue
    frac = float(np.mean(p < alpha))
    flat = d.ravel()
    return NormalityCheck(
        skewness=float(stats.skew(flat)),
        excess_kurtosis=float(stats.kurtosis(flat)),
        fraction_rejected=frac,
        alpha=float(alpha),
        passed=frac <= 3 * alpha,
    )


@dataclass(frozen=True)
class StationarityCheck:
    """Stationarity in altitude of an ensemble's deviations from its mean.

    Attributes
    ----------
    bottom_m, top_m : ndarray
        Segment bounds.
    variance_m2_s2 : ndarray
        Ensemble variance averaged over each segment.
    bartlett_p : float
        Bartlett test p-value for equal variances of the segment-centre samples.
    passed : bool
        ``bartlett_p > alpha``.
    """

    bottom_m: np.ndarray
    top_m: np.ndarray
    variance_m2_s2: np.ndarray
    bartlett_p: float
    passed: bool


def check_stationarity(
    ens: WindEnsemble, *, n_segments: int = 4, alpha: float = 0.01
) -> StationarityCheck:
    """Compare the ensemble variance of altitude segments (Ryan: stationarity of gusts).

    The deviations from the mean profile at each segment's central altitude
    are independent samples across profiles; Bartlett's test compares their
    variances.

    Parameters
    ----------
    ens : WindEnsemble
        The ensemble.
    n_segments : int
        Altitude segments compared.
    alpha : float
        Significance level of Bartlett's test.
    """
    n_seg = int(n_segments)
    if n_seg < 2 or ens.altitude_m.size < 2 * n_seg:
        raise InputError(f"n_segments={n_segments!r} does not fit {ens.altitude_m.size} altitudes")
    if ens.n_profiles < 3:
        raise InputError(f"stationarity check needs >= 3 profiles, got {ens.n_profiles}")
    d = ens.wind_m_s - ens.wind_m_s.mean(axis=0)
    idx = np.array_split(np.arange(ens.altitude_m.size), n_seg)
    var = np.array([d[:, i].var(axis=0, ddof=1).mean() for i in idx])
    samples = [d[:, i[i.size // 2]] for i in idx]
    p = float(stats.bartlett(*samples).pvalue)
    return StationarityCheck(
        bottom_m=np.array([ens.altitude_m[i[0]] for i in idx]),
        top_m=np.array([ens.altitude_m[i[-1]] for i in idx]),
        variance_m2_s2=var,
        bartlett_p=p,
        passed=p > alpha,
    )


def write_ensemble(path: str | os.PathLike, ens: WindEnsemble, *, fmt: str = "{:.6g}") -> Path:
    """Write an ensemble as one CSV: ``altitude_m`` then ``p0000_m_s, p0001_m_s, ...``.

    Parameters
    ----------
    path : str or os.PathLike
        Destination CSV (written atomically).
    ens : WindEnsemble
        The ensemble.
    fmt : str
        Format of each value.
    """
    width = max(4, int(math.log10(max(ens.n_profiles, 1))) + 1)
    cols = {"altitude_m": ens.altitude_m}
    for i in range(ens.n_profiles):
        cols[f"p{i:0{width}d}_m_s"] = ens.wind_m_s[i]
    meta = {"profiles": ens.n_profiles, **{str(k): v for k, v in ens.meta.items()}}
    return write_table(path, cols, meta=meta, comment=ens.label or None, fmt=fmt)


def read_ensemble(path: str | os.PathLike) -> WindEnsemble:
    """Read a file written by :func:`write_ensemble` (the ``p*_m_s`` columns).

    Parameters
    ----------
    path : str or os.PathLike
        A CSV written by :func:`write_ensemble`.
    """
    t = read_table(path, required=("altitude_m",), min_rows=2)
    t.require_increasing("altitude_m")
    names = [c for c in t.columns if c != "altitude_m"]
    bad = [c for c in names if not (c.startswith("p") and c.endswith("_m_s"))]
    if bad or not names:
        raise InputError(f"{t.path}: expected profile columns p<i>_m_s, got {bad or 'none'}")
    w = np.vstack([t[c] for c in names])
    return WindEnsemble(t["altitude_m"], w, labels=tuple(names), label=t.path, meta=dict(t.meta))
