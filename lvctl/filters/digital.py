"""Digital implementation of continuous filters: bilinear map and difference equations.

The filters of the autopilot run in the flight computer at the control period
``T``. :func:`bilinear` maps ``s = k (z - 1)/(z + 1)`` with ``k = 2/T`` (Mori
eq. 26) or, prewarped at ``w_p``, ``k = w_p / tan(w_p T/2)`` so that the digital
response equals the continuous one exactly at ``w_p``. The map is done here on
the polynomial coefficients (no state-space round trip).

References
----------
Mori (1999), eq. 26 (bilinear transformation of the compensating filters).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np
import scipy.signal

from lvctl.errors import InputError

__all__ = [
    "bilinear",
    "tustin_polynomials",
    "DifferenceEquation",
    "difference_equation",
    "realise",
    "second_order_sections",
    "run_difference_equation",
    "run_second_order_sections",
]


def _dt(sample_time_s: float) -> float:
    try:
        dt = float(sample_time_s)
    except (TypeError, ValueError):
        raise InputError(f"sample_time_s must be a number, got {sample_time_s!r}") from None
    if not math.isfinite(dt) or dt <= 0:
        raise InputError(f"sample_time_s must be finite and > 0, got {sample_time_s!r}")
    return dt


def _tustin_k(dt: float, prewarp_hz: float | None) -> float:
    if prewarp_hz is None:
        return 2.0 / dt
    f = float(prewarp_hz)
    if not math.isfinite(f) or f <= 0 or f >= 0.5 / dt:
        raise InputError(
            f"prewarp_hz must satisfy 0 < prewarp_hz < Nyquist = {0.5 / dt:g} Hz,"
            f" got {prewarp_hz!r}"
        )
    w = 2.0 * math.pi * f
    return w / math.tan(w * dt / 2.0)


def _binomial_row(n: int, sign: float) -> np.ndarray:
    """Coefficients of ``(z + sign)^n`` in descending powers."""
    row = np.ones(1)
    for _ in range(n):
        row = np.convolve(row, [1.0, sign])
    return row


def _tustin_basis(n: int, k: float) -> list[np.ndarray]:
    """``k^i (z-1)^i (z+1)^(n-i)`` for ``i = 0..n`` (the image of ``s^i``)."""
    return [k**i * np.convolve(_binomial_row(i, -1.0), _binomial_row(n - i, 1.0))
            for i in range(n + 1)]


def tustin_polynomials(
    num, den, sample_time_s: float, *, prewarp_hz: float | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Bilinear map of ``num(s)/den(s)`` (descending powers) to ``numd(z)/dend(z)``.

    ``sum_i c_i s^i`` becomes ``sum_i c_i k^i (z-1)^i (z+1)^(n-i)`` with
    ``n = max(deg num, deg den)``; both results are scaled so that the leading
    coefficient of ``dend`` is 1.

    Parameters
    ----------
    num, den : array_like
        Continuous numerator and denominator, descending powers of ``s``.
    sample_time_s : float
        Sampling period, s.
    prewarp_hz : float, optional
        Frequency at which the digital response equals the continuous one.

    Returns
    -------
    numd, dend : ndarray
        Coefficients in descending powers of ``z``, both of length ``n + 1``.

    References
    ----------
    Mori (1999), eq. 26.
    """
    k = _tustin_k(_dt(sample_time_s), prewarp_hz)
    num = np.trim_zeros(np.atleast_1d(np.asarray(num, dtype=float)), "f")
    den = np.trim_zeros(np.atleast_1d(np.asarray(den, dtype=float)), "f")
    if den.size == 0:
        raise InputError("bilinear: the denominator is zero")
    if num.size == 0:
        num = np.zeros(1)
    n = max(num.size, den.size) - 1
    if num.size > den.size:
        raise InputError(f"bilinear: improper transfer function (numerator degree {num.size - 1} "
                         f"> denominator degree {den.size - 1})")
    basis = _tustin_basis(n, k)
    def _map(c: np.ndarray) -> np.ndarray:
        out = np.zeros(n + 1)
        for i, ci in enumerate(c[::-1]):
            out += ci * basis[i]
        return out

    numd, dend = _map(num), _map(den)
    if dend[0] == 0:
        raise InputError(
            "bilinear: the continuous system has a pole at s = k "
            "(the map is singular)"
        )
    return numd / dend[0], dend / dend[0]


def _ss_to_tf(sys: control.StateSpace) -> control.TransferFunction:
    """Entry-by-entry conversion (python-control needs Slycot for MIMO ``ss2tf``)."""
    nums, dens = [], []
    for i in range(sys.noutputs):
        nrow, drow = [], []
        for j in range(sys.ninputs):
            t = control.ss2tf(sys[i, j])
            nrow.append(t.num[0][0])
            drow.append(t.den[0][0])
        nums.append(nrow)
        dens.append(drow)
    return control.TransferFunction(
        nums, dens, sys.dt, inputs=sys.input_labels, outputs=sys.output_labels, name=sys.name
    )


def bilinear(sys, sample_time_s: float, *,
             prewarp_hz: float | None = None) -> control.TransferFunction:
    """Digital filter by the bilinear (Tustin) transformation, optionally prewarped.

    Parameters
    ----------
    sys : control.TransferFunction or control.StateSpace
        Continuous system (MIMO is mapped entry by entry).
    sample_time_s : float
        Sampling period ``T``, s.
    prewarp_hz : float, optional
        Prewarp frequency; the digital response equals the continuous one there.

    Returns
    -------
    control.TransferFunction
        Discrete, ``dt = sample_time_s``, with the signal names of ``sys``.

    References
    ----------
    Mori (1999), eq. 26: ``D(z) = D(s)`` at ``s = (2/T)(1 - z^-1)/(1 + z^-1)``.
    """
    if isinstance(sys, control.StateSpace):
        tf = _ss_to_tf(sys)
    elif isinstance(sys, control.TransferFunction):
        tf = sys
    else:
        raise InputError(
            f"bilinear: sys must be a control.TransferFunction or "
            f"StateSpace, got {sys!r}"
        )
    if not tf.isctime(strict=True):
        raise InputError(f"bilinear: sys must be continuous (dt = 0), got dt={tf.dt!r}")
    dt = _dt(sample_time_s)
    nums, dens = [], []
    for i in range(tf.noutputs):
        nrow, drow = [], []
        for j in range(tf.ninputs):
            nd, dd = tustin_polynomials(tf.num[i][j], tf.den[i][j], dt, prewarp_hz=prewarp_hz)
            nrow.append(nd)
            drow.append(dd)
        nums.append(nrow)
        dens.append(drow)
    return control.TransferFunction(
        nums, dens, dt, inputs=tf.input_labels, outputs=tf.output_labels, name=f"{tf.name}$digital"
    )


@dataclass(frozen=True)
class DifferenceEquation:
    """Coefficients of ``y[k] = sum_i b[i] u[k-i] - sum_{i>=1} a[i] y[k-i]``.

    Attributes
    ----------
    b : ndarray
        Feed-forward coefficients ``b[0..n]``.
    a : ndarray
        Feedback coefficients ``a[0..n]`` with ``a[0] = 1``.
    dt_s : float
        Sampling period, s.
    """

    b: np.ndarray
    a: np.ndarray
    dt_s: float

    @property
    def order(self) -> int:
        """Filter order ``n``."""
        return self.a.size - 1


def difference_equation(dsys: control.TransferFunction) -> DifferenceEquation:
    """Difference-equation coefficients of a discrete SISO transfer function.

    Parameters
    ----------
    dsys : control.TransferFunction
        Discrete, proper, SISO.

    Returns
    -------
    DifferenceEquation
        ``b`` and ``a`` in powers of ``z^-1``, same length, ``a[0] = 1``.

    References
    ----------
    Mori (1999), eq. 26 (the digital algorithm run by the flight computer).
    """
    if not isinstance(dsys, control.TransferFunction) or not dsys.issiso():
        raise InputError(f"difference_equation: need a SISO control.TransferFunction, got {dsys!r}")
    if not dsys.isdtime(strict=True) or dsys.dt is True:
        raise InputError(
            f"difference_equation: need a discrete system with numeric "
            f"dt, got dt={dsys.dt!r}"
        )
    num = np.trim_zeros(np.asarray(dsys.num[0][0], dtype=float), "f")
    den = np.trim_zeros(np.asarray(dsys.den[0][0], dtype=float), "f")
    if num.size > den.size:
        raise InputError("difference_equation: improper (non-causal) transfer function")
    num = np.concatenate([np.zeros(den.size - num.size), num]) if num.size else np.zeros(den.size)
    # descending powers of z with equal length are exactly ascending powers of z^-1
    return DifferenceEquation(b=num / den[0], a=den / den[0], dt_s=float(dsys.dt))


def realise(dsys: control.TransferFunction, *, name: str | None = None) -> control.StateSpace:
    """Transposed direct-form-II state-space realisation of a discrete SISO filter.

    States ``s_1..s_n``; per step ``y = b0 u + s_1``,
    ``s_i <- (b_i - a_i b0) u - a_i s_1 + s_(i+1)`` (``s_(n+1) = 0``), i.e.
    ``A`` is the companion matrix with ``-a_i`` in the first column.

    Parameters
    ----------
    dsys : control.TransferFunction
        Discrete SISO filter.
    name : str, optional
        System name (default: that of ``dsys``).

    Returns
    -------
    control.StateSpace
        Discrete, same ``dt`` and signal names.

    References
    ----------
    Mori (1999), eq. 26.
    """
    de = difference_equation(dsys)
    n = de.order
    A = np.zeros((n, n))
    if n:
        A[:, 0] = -de.a[1:]
        A[: n - 1, 1:] += np.eye(n - 1)
    B = (de.b[1:] - de.a[1:] * de.b[0]).reshape(n, 1)
    C = np.zeros((1, n))
    if n:
        C[0, 0] = 1.0
    D = np.array([[de.b[0]]])
    return control.StateSpace(
        A, B, C, D, de.dt_s, inputs=dsys.input_labels, outputs=dsys.output_labels,
        name=name or dsys.name,
    )


def second_order_sections(dsys: control.TransferFunction) -> np.ndarray:
    """Cascade of biquads ``[b0, b1, b2, 1, a1, a2]`` per row (scipy's ``sos`` layout).

    High-order filters are run as cascaded biquads to limit coefficient
    sensitivity in fixed word length.

    Parameters
    ----------
    dsys : control.TransferFunction
        Discrete SISO filter.

    Returns
    -------
    ndarray, shape (n_sections, 6)

    References
    ----------
    Mori (1999), eq. 26.
    """
    de = difference_equation(dsys)
    return scipy.signal.tf2sos(de.b, de.a)


def run_difference_equation(de: DifferenceEquation, u) -> np.ndarray:
    """Step the difference equation over an input sequence from rest (reference loop).

    A deliberately plain loop: it is the arithmetic the flight computer does.

    Parameters
    ----------
    de : DifferenceEquation
        Coefficients.
    u : array_like, shape (n_steps,)
        Input samples.

    Returns
    -------
    ndarray, shape (n_steps,)
        Output samples.

    References
    ----------
    Mori (1999), eq. 26.
    """
    u = np.asarray(u, dtype=float).ravel()
    n = de.order
    y = np.zeros_like(u)
    for k in range(u.size):
        acc = 0.0
        for i in range(n + 1):
            if k - i < 0:
                break
            acc += de.b[i] * u[k - i]
            if i:
                acc -= de.a[i] * y[k - i]
        y[k] = acc
    return y


def run_second_order_sections(sos: np.ndarray, u) -> np.ndarray:
    """Step a biquad cascade (transposed direct form II per section) from rest.

    Parameters
    ----------
    sos : ndarray, shape (n_sections, 6)
        Sections as returned by :func:`second_order_sections`.
    u : array_like, shape (n_steps,)
        Input samples.

    Returns
    -------
    ndarray, shape (n_steps,)

    References
    ----------
    Mori (1999), eq. 26.
    """
    x = np.asarray(u, dtype=float).ravel().copy()
    for b0, b1, b2, _a0, a1, a2 in np.asarray(sos, dtype=float):
        s1 = s2 = 0.0
        y = np.empty_like(x)
        for k, uk in enumerate(x):
            yk = b0 * uk + s1
            s1 = b1 * uk - a1 * yk + s2
            s2 = b2 * uk - a2 * yk
            y[k] = yk
        x = y
    return x
