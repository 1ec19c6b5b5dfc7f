"""Exact frequency response of a SISO loop, continuous or discrete, with a pure delay.

Used by :mod:`lvctl.stability.margins`; the loop convention is the same (closed by
negative feedback, ``L / (1 + L)``).

References
----------
Mori, H. (1999), section 5 (time-slice frequency responses).
"""

from __future__ import annotations

import math

import control
import numpy as np

from lvctl.errors import InputError

__all__ = ["LoopEvaluator", "loop_response"]

_TWO_PI = 2.0 * np.pi


class LoopEvaluator:
    """Exact frequency response ``L(j omega) exp(-j omega tau)`` of a SISO loop.

    Parameters
    ----------
    loop : control.StateSpace or control.TransferFunction
        SISO, continuous (``dt = 0``) or discrete (``dt > 0``).
    delay_s : float
        Pure delay applied exactly in the frequency domain (no Pade).
    """

    def __init__(self, loop, delay_s: float = 0.0):
        if not isinstance(loop, (control.StateSpace, control.TransferFunction)):
            raise InputError(f"margins: loop must be a control.StateSpace or TransferFunction,"
                             f" got {type(loop).__name__}")
        if loop.ninputs != 1 or loop.noutputs != 1:
            raise InputError(f"margins: loop must be SISO, got {loop.ninputs} inputs and "
                             f"{loop.noutputs} outputs")
        dt = loop.dt
        if dt is True or (dt is not None and dt is not False and dt < 0):
            raise InputError(f"margins: loop.dt={dt!r}; give a sampling period in s")
        self.dt = float(dt) if dt else 0.0
        if not (math.isfinite(delay_s) and delay_s >= 0):
            raise InputError(f"margins: delay_s={delay_s!r} must be finite and >= 0")
        self.delay_s = float(delay_s)
        self.loop = loop
        if isinstance(loop, control.TransferFunction):
            self._num = np.atleast_1d(np.asarray(loop.num[0][0], dtype=float))
            self._den = np.atleast_1d(np.asarray(loop.den[0][0], dtype=float))
            self._ss = None
        else:
            self._ss = tuple(np.asarray(m, dtype=float) for m in (loop.A, loop.B, loop.C, loop.D))

    @property
    def discrete(self) -> bool:
        """True for a sampled loop."""
        return self.dt > 0

    def rational(self, omega_rad_s) -> np.ndarray:
        """Delay-free response at ``omega_rad_s`` (array)."""
        w = np.asarray(omega_rad_s, dtype=float)
        x = np.exp(1j * w * self.dt) if self.discrete else 1j * w
        if self._ss is None:
            with np.errstate(divide="ignore", invalid="ignore"):
                return np.polyval(self._num, x) / np.polyval(self._den, x)
        A, B, C, D = self._ss
        n = A.shape[0]
        flat = x.ravel()
        out = np.empty(flat.shape, dtype=complex)
        eye = np.eye(n)
        for k in range(0, flat.size, 256):
            xs = flat[k : k + 256]
            M = xs[:, None, None] * eye - A
            try:
                sol = np.linalg.solve(M, np.broadcast_to(B, (xs.size, n, 1)))
            except np.linalg.LinAlgError:
                sol = np.stack([_solve_or_inf(Mi, B) for Mi in M])
            out[k : k + 256] = (C @ sol)[:, 0, 0] + D[0, 0]
        return out.reshape(x.shape)

    def __call__(self, omega_rad_s) -> np.ndarray:
        """Response including the delay."""
        w = np.asarray(omega_rad_s, dtype=float)
        return self.rational(w) * np.exp(-1j * w * self.delay_s)

    def at_infinity(self) -> complex:
        """Delay-free ``L`` at infinite frequency (continuous loops)."""
        if self._ss is not None:
            return complex(self._ss[3][0, 0])
        num, den = np.trim_zeros(self._num, "f"), np.trim_zeros(self._den, "f")
        return complex(num[0] / den[0]) if num.size == den.size else 0.0

    def closed_loop_poles(self) -> np.ndarray:
        """Roots of the delay-free closed loop ``L / (1 + L)``."""
        if self._ss is None:
            char = np.trim_zeros(np.polyadd(self._den, self._num), "f")
            if char.size < max(self._den.size, self._num.size):
                raise InputError("margins: 1 + L(inf) = 0: the closed loop is ill-posed")
            return np.roots(char)
        A, B, C, D = self._ss
        if abs(1.0 + D[0, 0]) < 1e-12:
            raise InputError(f"margins: 1 + D = {1 + D[0, 0]:g}: the closed loop is ill-posed")
        return np.linalg.eigvals(A - B @ C / (1.0 + D[0, 0]))

    def unstable_count(self, roots: np.ndarray) -> tuple[int, bool]:
        """Count roots outside the stability region; flag marginal ones."""
        r = np.asarray(roots, dtype=complex)
        d = np.abs(r) - 1.0 if self.discrete else r.real / np.maximum(1.0, np.abs(r))
        return int(np.sum(d > 1e-9)), bool(np.any(np.abs(d) <= 1e-9))


def _solve_or_inf(M, B):
    try:
        return np.linalg.solve(M, B)
    except np.linalg.LinAlgError:  # s exactly at an open-loop pole
        return np.full(B.shape, np.inf + 0j)


def loop_response(loop, freq_hz, *, delay_s: float = 0.0) -> np.ndarray:
    """Complex frequency response of a SISO loop at ``freq_hz``, delay applied exactly.

    Parameters
    ----------
    loop : control.StateSpace or control.TransferFunction
        SISO loop, continuous or discrete.
    freq_hz : array_like
        Frequencies in Hz.
    delay_s : float
        Pure delay ``exp(-j 2 pi f tau)``.

    Returns
    -------
    ndarray of complex
        ``L(j 2 pi f) exp(-j 2 pi f tau)``.
    """
    return LoopEvaluator(loop, delay_s)(_TWO_PI * np.asarray(freq_hz, dtype=float))
