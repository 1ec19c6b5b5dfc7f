"""Generalized harmonic analysis: output variances of a linear system for an input PSD.

For a stationary Gaussian input with one-sided PSD ``S_in(f)`` the output PSD of a
stable linear system is ``S_x = |T_x(j 2 pi f)|^2 S_in`` (Ryan eq. 11) and its variance
the integral of ``S_x`` (Ryan eq. 8, written here for one-sided spectra in Hz):
``sigma_x^2 = integral_0^inf |T_x(j 2 pi f)|^2 S_in(f) df``. Valid with frozen
coefficients over an altitude band: applied to the turbulence part of the wind.

References
----------
.. [1] Ryan & Scoggins (1966), section III, eq. 8-11.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvctl.errors import InputError

__all__ = ["spectral_response", "SpectralLoads", "spectral_loads", "alpha_w_psd",
           "frequency_response"]


def frequency_response(A, B, C, D, freq_hz) -> np.ndarray:
    """``C (j 2 pi f I - A)^-1 B + D`` for one input, shape ``(n_f, n_y)``.

    States that feed no state (a zero column of ``A``, such as the drift ``z``) are pure
    integrators of the others; they are split off so that the rest stays regular at
    ``f = 0``, and outputs that see them are ``inf`` there.

    Parameters
    ----------
    A, B, C, D : ndarray
        State-space matrices (one input: ``B`` and ``D`` one column).
    freq_hz : array_like
        Frequencies.
    """
    f = np.asarray(freq_hz, dtype=float)
    s = 2j * np.pi * f
    integ = np.flatnonzero(np.all(A == 0.0, axis=0))
    rest = np.setdiff1d(np.arange(A.shape[0]), integ)
    Ar = A[np.ix_(rest, rest)]
    nx = rest.size
    M = s[:, None, None] * np.eye(nx)[None] - Ar[None]
    X = np.linalg.solve(M, np.broadcast_to(B[rest, :1], (f.size, nx, 1)))[..., 0]
    H = X @ C[:, rest].T + D[:, 0][None, :]
    if integ.size:
        num = X @ A[np.ix_(integ, rest)].T + B[integ, 0][None, :]  # (n_f, n_i)
        with np.errstate(divide="ignore", invalid="ignore"):
            xi = np.where(np.abs(num) > 0, num / s[:, None], 0.0)
            xi = np.where((s[:, None] == 0) & (np.abs(num) > 0), np.inf, xi)
            for i, col in enumerate(integ):
                c = C[:, col]
                nz = c != 0
                H[:, nz] += xi[:, i:i + 1] * c[nz][None, :]
    return H


def _grid_psd(freq_hz, psd):
    f = np.asarray(freq_hz, dtype=float)
    if f.ndim != 1 or f.size < 2 or np.any(np.diff(f) <= 0) or f[0] < 0:
        raise InputError("freq_hz must be a strictly increasing 1-D grid of >= 2 points >= 0")
    p = np.asarray(psd(f) if callable(psd) else psd, dtype=float)
    if p.shape != f.shape or not np.all(np.isfinite(p)) or np.any(p < 0):
        raise InputError(f"psd must be finite, non-negative, with the shape of freq_hz {f.shape}")
    return f, p


def spectral_response(sys, freq_hz, psd, *, input: str | None = None) -> dict[str, float]:  # noqa: A002
    """Variance of every output of ``sys`` for an input of one-sided PSD ``psd``.

    Parameters
    ----------
    sys : control.StateSpace or control.TransferFunction
        Stable continuous system (named outputs are used as keys).
    freq_hz : array_like
        Integration grid (trapezoidal rule); it must resolve the resonances.
    psd : array_like or callable
        One-sided input PSD (units^2/Hz) on ``freq_hz`` or ``psd(freq_hz)``.
    input : str, optional
        Input name for a multi-input system (default the only input).

    Returns
    -------
    dict
        ``{output name: integral |T(j 2 pi f)|^2 psd(f) df}``.

    References
    ----------
    Ryan & Scoggins (1966), eq. 8-11.
    """
    import control

    ss = control.ss(sys)
    if ss.isdtime(strict=True):
        raise InputError("spectral_response needs a continuous-time system")
    names_in = list(ss.input_labels)
    if input is None:
        if ss.ninputs != 1:
            raise InputError(f"sys has inputs {names_in}; name one with input=")
        j = 0
    elif input in names_in:
        j = names_in.index(input)
    else:
        raise InputError(f"input {input!r} is not one of {names_in}")
    f, p = _grid_psd(freq_hz, psd)
    A, B, C, D = (np.asarray(m, dtype=float) for m in (ss.A, ss.B, ss.C, ss.D))
    H = frequency_response(A, B[:, j:j + 1], C, D[:, j:j + 1], f)
    var = np.trapezoid(np.abs(H) ** 2 * p[:, None], f, axis=0)
    return {name: float(v) for name, v in zip(ss.output_labels, var, strict=True)}


@dataclass(frozen=True)
class SpectralLoads:
    """Rms and 3-sigma of every load output at frozen times.

    Attributes
    ----------
    t_s : ndarray, shape (n_t,)
    output_names : tuple of str
    variance, rms, three_sigma : ndarray, shape (n_t, n_outputs)
    """

    t_s: np.ndarray
    output_names: tuple[str, ...]
    variance: np.ndarray
    rms: np.ndarray
    three_sigma: np.ndarray

    def of(self, name: str) -> np.ndarray:
        """3-sigma of one output at every time."""
        return self.three_sigma[:, self.output_names.index(name)]


def spectral_loads(model, t_s, freq_hz, psd) -> SpectralLoads:
    """Generalized harmonic analysis of a :class:`~lvctl.loads.LoadModel` at frozen times.

    Parameters
    ----------
    model : LoadModel
    t_s : array_like
        Flight times; each uses the slice holding it.
    freq_hz : array_like
        Integration grid.
    psd : callable or array_like
        ``psd(freq_hz)`` of ``alpha_w`` (rad^2/Hz), or ``psd(freq_hz, t)`` for a time
        dependent spectrum (e.g. :func:`alpha_w_psd` at each time's speed); an array is
        used at every time.

    Returns
    -------
    SpectralLoads
        Outputs with a pole at the origin (the drift ``z``) have no stationary variance:
        ``inf`` (or ``nan``) when the grid includes ``f = 0``.
    """
    t = np.atleast_1d(np.asarray(t_s, dtype=float))
    ends = model.slice_start + model.slice_steps
    var = []
    for tk in t:
        if model.frozen_at_s is not None:
            s = 0
        else:
            k = int(np.clip(np.searchsorted(model.t_s, tk) - 1, 0, model.t_s.size - 2))
            s = int(np.clip(np.searchsorted(ends, k, side="right"), 0, ends.size - 1))
        if callable(psd):
            try:
                pk = psd(np.asarray(freq_hz, dtype=float), float(tk))
            except TypeError:
                pk = psd(np.asarray(freq_hz, dtype=float))
        else:
            pk = psd
        f, p = _grid_psd(freq_hz, pk)
        H = frequency_response(model.A[s], model.B[s], model.C[s], model.D[s], f)
        v = np.trapezoid(np.abs(H) ** 2 * p[:, None], f, axis=0)
        ev = np.linalg.eigvals(model.A[s])
        if np.any(ev.real > 1e-9):
            raise InputError(f"closed loop unstable at t = {tk} s: no stationary variance")
        var.append(v)
    var = np.array(var)
    rms = np.sqrt(var)
    return SpectralLoads(t_s=t, output_names=model.output_names, variance=var, rms=rms,
                         three_sigma=3.0 * rms)


def alpha_w_psd(spectrum, freq_hz, *, speed_m_s: float, climb_rate_m_s: float,
                sin_gamma: float = 1.0) -> np.ndarray:
    """One-sided PSD of ``alpha_w`` in flight-time frequency from a wavenumber spectrum.

    A frozen wind field crossed at climb rate ``hdot`` maps wavenumber ``k`` to
    ``f = k hdot``: ``S_w(f) = S(f / hdot) / hdot``; ``alpha_w = w sin(gamma) / V``.

    Parameters
    ----------
    spectrum : callable
        ``S(k_cyc_m)`` in (m/s)^2 per cycle/m (e.g. a ``VonKarmanSpectrum``).
    freq_hz : array_like
    speed_m_s, climb_rate_m_s : float
        Air speed ``V`` and climb rate ``hdot``.
    sin_gamma : float
        Sine of the flight-path angle (1: vertical).

    Returns
    -------
    ndarray
        rad^2/Hz.
    """
    if not (speed_m_s > 0 and climb_rate_m_s > 0):
        raise InputError(f"speed {speed_m_s!r} and climb rate {climb_rate_m_s!r} must be > 0")
    f = np.asarray(freq_hz, dtype=float)
    return spectrum(f / climb_rate_m_s) / climb_rate_m_s * (sin_gamma / speed_m_s) ** 2
