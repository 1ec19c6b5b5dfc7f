"""Split a detailed profile into filtered (quasi-steady) and turbulence parts.

Ryan & Scoggins (1966), section I.B: the filtered profile is the detailed
(Jimsphere) profile passed through a filter whose response, a function of
wavelength, approximates the rawinsonde (GMD-1B) system with its standard
data reduction (their Fig. 1, after Scoggins 1965); the turbulence is the
difference, so the two parts sum back to the profile.

The response curve of Fig. 1 is not in the seed text. lvctl models it from
the one number the text gives, rawinsonde winds are "obtained by averaging
over approximately 600 meters in altitude":

* ``"running-mean"`` (default): a centred running mean over ``L = 600 m``,
  ``H(lambda) = sin(pi L / lambda) / (pi L / lambda)``; half amplitude at
  ``lambda = L / 0.6034 = 994 m``, zero at ``lambda = L, L/2, ...``,
  slightly negative in between (the side lobes of a moving average).
* ``"gaussian"``: the smooth ``H = exp(-ln 2 (lambda_half / lambda)^2)`` with
  the same half-amplitude wavelength ``lambda_half = L / 0.6034``.

Both are real and even in wavenumber (zero phase), as a symmetric smoothing
of a reduced sounding is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from lvctl.env.wind.profile import WindProfile
from lvctl.errors import InputError

__all__ = ["RawinsondeResponse", "SplitProfile", "split_profile", "split_ensemble"]

# x with sin(pi x)/(pi x) = 1/2: the half-amplitude point of a running mean.
_SINC_HALF = brentq(lambda x: np.sinc(x) - 0.5, 0.1, 0.99)


@dataclass(frozen=True)
class RawinsondeResponse:
    """Rawinsonde-like response as a function of wavelength.

    Parameters
    ----------
    averaging_m : float
        The altitude averaging length ``L`` (Ryan & Scoggins: about 600 m).
    shape : {"running-mean", "gaussian"}
        See the module docstring.

    References
    ----------
    Ryan & Scoggins (1966), section I.A.1 and Fig. 1; Scoggins (1965).
    """

    averaging_m: float = 600.0
    shape: str = "running-mean"

    def __post_init__(self):
        if not (self.averaging_m > 0 and math.isfinite(self.averaging_m)):
            raise InputError(f"averaging_m must be positive, got {self.averaging_m!r}")
        if self.shape not in ("running-mean", "gaussian"):
            raise InputError(f"shape must be 'running-mean' or 'gaussian', got {self.shape!r}")

    @property
    def half_amplitude_wavelength_m(self) -> float:
        """Wavelength at which ``H = 1/2`` (994 m for ``L = 600 m``)."""
        return self.averaging_m / _SINC_HALF

    def of_wavenumber(self, k_cyc_m) -> np.ndarray:
        """``H`` at wavenumber ``k = 1 / lambda`` (cycles/m); ``H(0) = 1``."""
        k = np.abs(np.asarray(k_cyc_m, dtype=float))
        if self.shape == "running-mean":
            return np.sinc(self.averaging_m * k)
        lam_half = self.half_amplitude_wavelength_m
        return np.exp(-math.log(2.0) * (lam_half * k) ** 2)

    def __call__(self, wavelength_m) -> np.ndarray:
        """``H`` at wavelength ``lambda`` (m); infinite wavelength gives 1."""
        lam = np.asarray(wavelength_m, dtype=float)
        with np.errstate(divide="ignore"):
            return self.of_wavenumber(1.0 / lam)


@dataclass(frozen=True)
class SplitProfile:
    """A detailed profile split into filtered and turbulence parts.

    Attributes
    ----------
    unfiltered, filtered, turbulence : WindProfile
        ``unfiltered = filtered + turbulence`` (the turbulence is defined as
        the difference, so the sum is exact to rounding).
    response : RawinsondeResponse
        The filter used.
    """

    unfiltered: WindProfile
    filtered: WindProfile
    turbulence: WindProfile
    response: RawinsondeResponse


def _filter_even(x: np.ndarray, step_m: float, response: RawinsondeResponse) -> np.ndarray:
    """Zero-phase filtering of the rows of ``x`` through an even (mirror) extension.

    The mirror extension ``x0..x_{n-1}, x_{n-2}..x1`` is periodic and
    continuous, so the FFT sees no jump at the ends; a real even response keeps
    the result symmetric, and its first ``n`` points are returned.
    """
    n = x.shape[-1]
    ext = np.concatenate([x, x[..., -2:0:-1]], axis=-1)
    m = ext.shape[-1]
    H = response.of_wavenumber(np.fft.rfftfreq(m, d=step_m))
    return np.fft.irfft(np.fft.rfft(ext, axis=-1) * H, n=m, axis=-1)[..., :n]


def split_profile(
    profile: WindProfile,
    *,
    response: RawinsondeResponse | None = None,
    step_m: float | None = None,
) -> SplitProfile:
    """Split a detailed profile with a rawinsonde-like response (Ryan & Scoggins 1966).

    Parameters
    ----------
    profile : WindProfile
        A detailed (e.g. Jimsphere) in-plane profile. It must be on a uniform
        grid unless ``step_m`` is given, in which case it is first resampled.
    response : RawinsondeResponse, optional
        Default: 600 m running mean.
    step_m : float, optional
        Resample onto this uniform step first.

    Returns
    -------
    SplitProfile
        On the (uniform) grid of the profile.

    Notes
    -----
    Ends are handled by mirror extension; a cosine ``cos(2 pi (h - h0) / lambda)``
    with a whole number of half-wavelengths over the record is filtered to
    exactly ``H(lambda)`` times itself.

    References
    ----------
    Ryan & Scoggins (1966), section I.B, Figs. 1-3.
    """
    resp = RawinsondeResponse() if response is None else response
    prof = profile.resample(step_m=step_m) if step_m is not None else profile
    dz = prof.step_m
    if dz is None:
        raise InputError(
            f"wind profile {prof.label!r}: split needs a uniform altitude grid; give step_m"
        )
    if prof.altitude_m.size < 3:
        raise InputError(f"wind profile {prof.label!r}: split needs at least 3 points")
    filt = _filter_even(prof.wind_m_s, dz, resp)
    turb = prof.wind_m_s - filt
    lab = prof.label or "profile"
    meta = {"rawinsonde_averaging_m": resp.averaging_m, "rawinsonde_shape": resp.shape}
    return SplitProfile(
        unfiltered=prof,
        filtered=WindProfile(prof.altitude_m, filt, label=f"{lab} filtered", meta=meta),
        turbulence=WindProfile(prof.altitude_m, turb, label=f"{lab} turbulence", meta=meta),
        response=resp,
    )


def split_ensemble(wind_m_s, *, step_m: float, response: RawinsondeResponse | None = None):
    """Vectorised split of profiles ``(n_profiles, n_altitudes)``: ``(filtered, turbulence)``.

    Parameters
    ----------
    wind_m_s : ndarray, shape (n_profiles, n_altitudes)
        Profiles on a uniform altitude grid.
    step_m : float
        Altitude step of the grid.
    response : RawinsondeResponse, optional
        Averaging response of the rawinsonde (default: :class:`RawinsondeResponse`).
    """
    x = np.atleast_2d(np.asarray(wind_m_s, dtype=float))
    filt = _filter_even(x, step_m, RawinsondeResponse() if response is None else response)
    return filt, x - filt

