"""Envelope-built synthetic design profiles (Ryan & Scoggins 1966; MSFC criteria).

Construction (Ryan & Scoggins 1966, section I.D, Figs. 5-8): a quasi-steady
speed envelope not exceeded more than 5 % of the time (95 %, monthly
reference period), a wind build-up (speed change over a scale of distance
below a reference altitude) not exceeded more than 1 % of the time, and a
gust superimposed because the rawinsonde-based envelopes contain none.

lvctl's reading of the construction, for a peak at altitude ``h_p``:

* the peak speed is the envelope speed ``U_p = U95(h_p)``;
* at a distance ``d = |h - h_p|`` from the peak the speed is
  ``min(U95(h), U_p - dU99(d))``, floored at zero: the wind builds up to the
  peak (and backs off above it) at the 99 % speed change for that scale;
* an optional 1-cosine gust of amplitude ``A`` and length ``L_g`` is added,
  centred on the peak by default.

The envelope tables are files under ``lvctl/env/data/`` whose comment lines
name their source and say which values are reconstructed.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lvctl.data import bundled_folder
from lvctl.env.wind.profile import WindProfile, uniform_grid
from lvctl.core.options import resolve_options
from lvctl.errors import InputError
from lvctl.io.table import read_table

__all__ = [
    "DATA_DIR",
    "ScalarEnvelope",
    "ShearEnvelope",
    "load_speed_envelope",
    "load_shear_envelope",
    "one_minus_cosine_gust",
    "envelope_profile",
    "EnvelopeOptions",
    "shear_reversal",
    "MSFC_GUST_AMPLITUDE_M_S",
]

DATA_DIR = bundled_folder("wind")

#: Gust amplitude of the MSFC synthetic profile (recalled from the MSFC
#: criteria, NASA TM X-53328 family: a 9 m/s gust on the 95 % speed / 99 %
#: shear profile); Ryan & Scoggins (1966) show the gust only in Fig. 7.
MSFC_GUST_AMPLITUDE_M_S = 9.0


@dataclass(frozen=True)
class ScalarEnvelope:
    """Quasi-steady scalar speed envelope ``U(h)`` (piecewise linear).

    Attributes
    ----------
    altitude_m, speed_m_s : ndarray
        Break points.
    percentile : float
        Probability level (percent) of the envelope.
    source : str
        Provenance (the file's comment lines).
    """

    altitude_m: np.ndarray
    speed_m_s: np.ndarray
    percentile: float
    source: str = ""

    def __call__(self, altitude_m) -> np.ndarray:
        """Envelope speed at ``altitude_m`` (inside the tabulated band)."""
        h = np.asarray(altitude_m, dtype=float)
        if np.any(h < self.altitude_m[0]) or np.any(h > self.altitude_m[-1]):
            raise InputError(
                "altitude outside the speed envelope "
                f"[{self.altitude_m[0]}, {self.altitude_m[-1]}] m"
            )
        return np.interp(h, self.altitude_m, self.speed_m_s)


@dataclass(frozen=True)
class ShearEnvelope:
    """Speed change ``dU(d)`` over a scale of distance ``d`` (piecewise linear, ``dU(0) = 0``).

    Beyond the largest tabulated scale the speed change is held at its last
    value (no extrapolation of the table: the profile then follows
    ``U_p - dU_max`` or the speed envelope, whichever is lower).

    Attributes
    ----------
    scale_m, speed_change_m_s : ndarray
        Break points (``scale_m > 0`` increasing).
    percentile : float
        Probability level (percent).
    source : str
        Provenance.
    """

    scale_m: np.ndarray
    speed_change_m_s: np.ndarray
    percentile: float
    source: str = ""

    def __call__(self, scale_m) -> np.ndarray:
        """Speed change over ``scale_m >= 0``."""
        d = np.abs(np.asarray(scale_m, dtype=float))
        s = np.concatenate([[0.0], self.scale_m])
        u = np.concatenate([[0.0], self.speed_change_m_s])
        return np.interp(d, s, u)  # constant beyond the last scale


def _source(path: Path) -> str:
    lines = []
    for line in path.read_text(encoding="utf-8").splitlines():
        if not line.startswith("#"):
            break
        lines.append(line.lstrip("#").strip())
    return "\n".join(lines)


def _data_file(name: str | os.PathLike) -> Path:
    p = Path(name)
    return p if p.is_file() or p.is_absolute() else DATA_DIR / p


def load_speed_envelope(
    path: str | os.PathLike = "wind_msfc_95pct_scalar_envelope.csv",
) -> ScalarEnvelope:
    """Load a scalar speed envelope CSV (``altitude_m,speed_m_s``, ``# percentile:``).

    Parameters
    ----------
    path : str or os.PathLike
        Envelope CSV (default: the bundled MSFC 95 % scalar envelope).
    """
    p = _data_file(path)
    t = read_table(p, required=("altitude_m", "speed_m_s"), min_rows=2)
    t.require_increasing("altitude_m")
    t.require_range("speed_m_s", 0.0, 200.0)
    pct = float(t.meta.get("percentile", "nan"))
    if not 0 < pct < 100:
        raise InputError(f"{p}: needs a '# percentile: P' comment line with 0 < P < 100")
    return ScalarEnvelope(t["altitude_m"], t["speed_m_s"], pct, _source(p))


def load_shear_envelope(
    path: str | os.PathLike = "wind_msfc_99pct_shear_buildup.csv",
) -> ShearEnvelope:
    """Load a shear build-up envelope CSV (``scale_m,speed_change_m_s``).

    Parameters
    ----------
    path : str or os.PathLike
        Envelope CSV (default: the bundled MSFC 99 % shear build-up).
    """
    p = _data_file(path)
    t = read_table(p, required=("scale_m", "speed_change_m_s"), min_rows=1)
    t.require_range("scale_m", 1e-9)
    if t.n_rows > 1:
        t.require_increasing("scale_m")
    t.require_range("speed_change_m_s", 0.0, 200.0)
    pct = float(t.meta.get("percentile", "nan"))
    if not 0 < pct < 100:
        raise InputError(f"{p}: needs a '# percentile: P' comment line with 0 < P < 100")
    return ShearEnvelope(t["scale_m"], t["speed_change_m_s"], pct, _source(p))


def one_minus_cosine_gust(altitude_m, *, center_m: float, length_m: float, amplitude_m_s: float):
    """Return the 1-cosine gust ``(A/2)(1 - cos(2 pi (h - h0) / L))`` on ``[h0, h0 + L]``.

    ``h0 = center_m - length_m / 2``; the peak ``A`` is at ``center_m``.

    Parameters
    ----------
    altitude_m : array_like
        Altitudes where the gust is evaluated.
    center_m : float
        Altitude of the gust's peak.
    length_m : float
        Gust length ``L``.
    amplitude_m_s : float
        Peak speed ``A``.
    """
    if not (length_m > 0):
        raise InputError(f"gust length must be positive, got {length_m!r} m")
    h = np.asarray(altitude_m, dtype=float)
    x = (h - (center_m - length_m / 2.0)) / length_m
    g = 0.5 * amplitude_m_s * (1.0 - np.cos(2.0 * math.pi * x))
    return np.where((x >= 0.0) & (x <= 1.0), g, 0.0)


@dataclass(frozen=True)
class EnvelopeOptions:
    """Options of :func:`envelope_profile` (all keyword, all optional).

    Attributes
    ----------
    speed_envelope : ScalarEnvelope, optional
        Default: the shipped 95 % Cape Kennedy envelope (reconstructed, see its file).
    shear_envelope : ShearEnvelope, optional
        Default: the shipped 99 % build-up envelope (reconstructed, see its file).
    percentile : float
        Must equal the speed envelope's percentile (a guard against using an
        envelope for a level it does not represent).
    gust : bool
        Superimpose a 1-cosine gust.
    gust_amplitude_m_s, gust_length_m : float
        Gust amplitude (default 9 m/s, MSFC) and full length along altitude
        (default 300 m: a lvctl choice; Ryan's Fig. 7 is not in the seed).
    gust_center_m : float, optional
        Gust centre; default the peak altitude.
    bottom_m, top_m : float, optional
        Band of the output; default the envelope's band.
    step_m : float
        Output grid step.
    """

    speed_envelope: ScalarEnvelope | None = None
    shear_envelope: ShearEnvelope | None = None
    percentile: float = 95.0
    gust: bool = False
    gust_amplitude_m_s: float = MSFC_GUST_AMPLITUDE_M_S
    gust_length_m: float = 300.0
    gust_center_m: float | None = None
    bottom_m: float | None = None
    top_m: float | None = None
    step_m: float = 25.0


def envelope_profile(peak_altitude_m: float, *, options: EnvelopeOptions | None = None,
                     **changes) -> WindProfile:
    """Synthetic design profile from a speed envelope and a shear build-up envelope.

    Parameters
    ----------
    peak_altitude_m : float
        Altitude of the peak (inside the envelope's band).
    options : EnvelopeOptions, optional
        Envelopes, probability level, gust, band and grid step.
    **changes
        Fields of :class:`EnvelopeOptions` overriding ``options``.

    Returns
    -------
    WindProfile
        In-plane headwind, ``wind_m_s >= 0``, peak at ``peak_altitude_m``.

    References
    ----------
    Ryan & Scoggins (1966), section I.D, Figs. 5-8; Daniels et al., NASA TM X-53328 (1966).
    """
    o = resolve_options(EnvelopeOptions, options, changes, where="envelope_profile")
    speed_envelope, shear_envelope, percentile = o.speed_envelope, o.shear_envelope, o.percentile
    gust, gust_amplitude_m_s, gust_length_m = o.gust, o.gust_amplitude_m_s, o.gust_length_m
    gust_center_m, bottom_m, top_m, step_m = o.gust_center_m, o.bottom_m, o.top_m, o.step_m
    env = load_speed_envelope() if speed_envelope is None else speed_envelope
    she = load_shear_envelope() if shear_envelope is None else shear_envelope
    if abs(float(percentile) - env.percentile) > 1e-9:
        raise InputError(
            f"percentile {percentile!r}: the speed envelope is the {env.percentile:g} % one; "
            "give a speed_envelope for another level (or use the Mori construction)"
        )
    lo = env.altitude_m[0] if bottom_m is None else float(bottom_m)
    hi = env.altitude_m[-1] if top_m is None else float(top_m)
    hp = float(peak_altitude_m)
    if not (lo <= hp <= hi):
        raise InputError(f"peak altitude {hp!r} m lies outside [{lo}, {hi}] m")
    h = uniform_grid(lo, hi, step_m)
    if not np.any(np.isclose(h, hp, rtol=0, atol=1e-9)):
        h = np.sort(np.append(h, hp))
    up = float(env(hp))
    w = np.maximum(0.0, np.minimum(env(h), up - she(h - hp)))
    meta = {
        "construction": "Ryan & Scoggins (1966) envelope: U95 + dU99 build-up",
        "peak_altitude_m": hp,
        "percentile": env.percentile,
        "shear_percentile": she.percentile,
        "gust": bool(gust),
    }
    if gust:
        hc = hp if gust_center_m is None else float(gust_center_m)
        w = w + one_minus_cosine_gust(
            h, center_m=hc, length_m=gust_length_m, amplitude_m_s=gust_amplitude_m_s
        )
        meta.update(gust_amplitude_m_s=gust_amplitude_m_s, gust_length_m=gust_length_m,
                    gust_center_m=hc)
    label = f"SYNTHETIC envelope design profile, peak {hp / 1000:g} km"
    return WindProfile(h, w, label=label, meta=meta)


def shear_reversal(
    altitude_m,
    *,
    peak_altitude_m: float = 35_000 * 0.3048,
    wavelength_m: float = 10_000 * 0.3048,
    max_speed_m_s: float = 100 * 0.3048,
) -> WindProfile:
    """Baron's symmetric triangular wind shear reversal.

    The wind rises linearly from zero at ``h_p - Lambda/2`` to ``max_speed`` at
    ``h_p`` and falls back to zero at ``h_p + Lambda/2``; ``Lambda`` is "the
    total vertical distance over which the wind velocity persists".
    Defaults: Baron's case of 0 at 30,000 ft, 100 ft/s at 35,000 ft, 0 at
    40,000 ft (``Lambda`` = 10,000 ft); he also uses 40 and 80 ft/s.

    Parameters
    ----------
    altitude_m : array_like
        Altitudes of the profile.
    peak_altitude_m : float
        Altitude ``h_p`` of the peak.
    wavelength_m : float
        Total height ``Lambda`` over which the wind persists.
    max_speed_m_s : float
        Peak speed.

    References
    ----------
    Baron (1961), "Response to wind shear reversals" and Fig. 2.
    """
    if not (wavelength_m > 0):
        raise InputError(f"wavelength must be positive, got {wavelength_m!r} m")
    h = np.asarray(altitude_m, dtype=float)
    w = max_speed_m_s * np.clip(1.0 - np.abs(h - peak_altitude_m) / (wavelength_m / 2.0), 0.0, None)
    meta = {"construction": "Baron (1961) triangular shear reversal",
            "peak_altitude_m": peak_altitude_m, "wavelength_m": wavelength_m,
            "max_speed_m_s": max_speed_m_s}
    return WindProfile(h, w, label="SYNTHETIC shear reversal", meta=meta)
