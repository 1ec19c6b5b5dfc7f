"""Smooth CasADi interpolants of one-dimensional tables (Mach tables, atmosphere fits).

``casadi.interpolant`` has pitfalls inside ``casadi.Opti``/IPOPT that matter for
aerodynamic tables:

* ``'linear'`` is only C0: at every knot the derivative jumps and CasADi returns a
  one-sided derivative, which stalls or chatters IPOPT when an iterate sits at a knot;
* ``'bspline'`` silently returns **zero** outside the grid (checked with CasADi 3.8.2:
  no extrapolation, no error), so a Mach number slightly beyond the table end gives
  ``C_N_alpha = 0`` with a zero gradient;
* its fitting step returned NaN for some tables with the default linear solver in
  CasADi 3.5 (casadi issues #2547, #2801; not reproduced with 3.8.2), and
  piecewise-polynomial forms converted to ``Function.bspline`` show spikes at the knots
  for pchip/makima (issue #3643).

:func:`smooth_table` avoids all of them: it takes the exact piecewise-cubic
coefficients from SciPy (``CubicSpline``, ``PchipInterpolator`` or the modified
Akima interpolant) and writes the piecewise polynomial out as an SX expression,
one local Horner polynomial per interval selected by ``if_else``. The resulting
``casadi.Function`` is evaluated and differentiated exactly (algorithmic
differentiation of the polynomial pieces, no approximation), works with SX, MX
and numbers, and extrapolates as asked.
"""

from __future__ import annotations

from collections.abc import Sequence

import casadi as ca
import numpy as np
from scipy.interpolate import Akima1DInterpolator, CubicSpline, PchipInterpolator, PPoly

from lvctl.errors import InputError

__all__ = ["smooth_table", "table_ppoly", "evaluate_table"]

_METHODS = ("cubic", "pchip", "makima")
_EXTRAPOLATE = ("linear", "constant", "cubic")


def _validate(name: str, x, y) -> tuple[np.ndarray, np.ndarray]:
    try:
        xa = np.asarray(x, dtype=float)
        ya = np.asarray(y, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"table {name!r}: x and y must be numeric arrays ({exc})") from None
    if xa.ndim != 1:
        raise InputError(f"table {name!r}: x must be one-dimensional, got shape {xa.shape}")
    if ya.ndim not in (1, 2) or ya.shape[0] != xa.size:
        raise InputError(
            f"table {name!r}: y must have shape ({xa.size},) or ({xa.size}, k), got {ya.shape}"
        )
    if xa.size < 2:
        raise InputError(f"table {name!r}: needs at least 2 rows, got {xa.size}")
    bad = np.flatnonzero(~np.isfinite(xa))
    if bad.size:
        raise InputError(f"table {name!r}: x row {bad[0]} is {xa[bad[0]]!r} (not finite)")
    bad_rows = np.flatnonzero(~np.all(np.isfinite(ya.reshape(xa.size, -1)), axis=1))
    if bad_rows.size:
        r = bad_rows[0]
        raise InputError(f"table {name!r}: y row {r} is {ya[r]!r} (not finite)")
    step = np.diff(xa)
    if np.any(step <= 0):
        r = int(np.flatnonzero(step <= 0)[0]) + 1
        raise InputError(
            f"table {name!r}: x must be strictly increasing; row {r} has x = {xa[r]!r} "
            f"after {xa[r - 1]!r}"
        )
    return xa, ya


def table_ppoly(
    name: str,
    x: Sequence[float] | np.ndarray,
    y: Sequence[float] | np.ndarray,
    *,
    method: str = "cubic",
    bc: str = "not-a-knot",
) -> PPoly:
    """Return the SciPy piecewise cubic that :func:`smooth_table` evaluates.

    Parameters
    ----------
    name : str
        Table name used in error messages.
    x : array_like, shape (n,)
        Strictly increasing abscissae (e.g. Mach number).
    y : array_like, shape (n,) or (n, k)
        Table values; ``k`` columns give a vector-valued interpolant.
    method : {"cubic", "pchip", "makima"}
        ``"cubic"``: C2 interpolating cubic spline (``scipy.interpolate.CubicSpline``);
        ``"pchip"``: C1 shape-preserving (monotone between knots, no overshoot);
        ``"makima"``: C1 modified Akima (little overshoot, local).
    bc : str
        End condition for ``"cubic"`` (``"not-a-knot"``, ``"natural"``, ``"clamped"``).

    Returns
    -------
    scipy.interpolate.PPoly
        Coefficients ``c`` of shape ``(4, n - 1[, k])`` in local coordinates ``x - x_j``.
    """
    xa, ya = _validate(name, x, y)
    if method not in _METHODS:
        raise InputError(f"table {name!r}: method must be one of {_METHODS}, got {method!r}")
    if method == "cubic":
        try:
            return CubicSpline(xa, ya, bc_type=bc, axis=0, extrapolate=True)
        except ValueError as exc:
            raise InputError(f"table {name!r}: bc {bc!r} rejected ({exc})") from None
    if method == "pchip":
        return PchipInterpolator(xa, ya, axis=0, extrapolate=True)
    if xa.size < 3:
        raise InputError(f"table {name!r}: method 'makima' needs at least 3 rows")
    return Akima1DInterpolator(xa, ya, axis=0, method="makima", extrapolate=True)


def smooth_table(
    name: str,
    x: Sequence[float] | np.ndarray,
    y: Sequence[float] | np.ndarray,
    *,
    method: str = "cubic",
    bc: str = "not-a-knot",
    extrapolate: str = "linear",
) -> ca.Function:
    """Build a smooth CasADi interpolant ``y(x)`` of a one-dimensional table.

    Parameters
    ----------
    name : str
        Name of the returned ``casadi.Function`` (and of the table in error messages).
    x : array_like, shape (n,)
        Strictly increasing abscissae, e.g. Mach number.
    y : array_like, shape (n,) or (n, k)
        Values; with ``k`` columns the function returns a ``k x 1`` vector.
    method : {"cubic", "pchip", "makima"}
        Piecewise cubic used inside the table (see :func:`table_ppoly`). ``"cubic"``
        is C2 everywhere inside the table; ``"pchip"`` and ``"makima"`` are C1 but do
        not overshoot near the transonic peak of ``C_N_alpha``.
    bc : str
        End condition of the ``"cubic"`` spline. ``"natural"`` with
        ``extrapolate="linear"`` gives a globally C2 function.
    extrapolate : {"linear", "constant", "cubic"}
        Outside ``[x[0], x[-1]]``: continue along the end tangent (C1 at the ends,
        default), hold the end value (C0: the slope drops to zero), or continue the
        end polynomial (C-infinity, but grows cubically).

    Returns
    -------
    casadi.Function
        ``f(x) -> y`` with one scalar input ``"x"`` and one output ``"y"`` of size
        ``k x 1``. Call it with SX, MX, floats, or a ``1 x N`` row of values (CasADi
        then evaluates it column-wise and returns ``k x N``); see
        :func:`evaluate_table` for numpy arrays.

    Raises
    ------
    lvctl.InputError
        For non-increasing or non-finite abscissae, mismatched shapes or bad options.

    Notes
    -----
    Each interval ``[x_j, x_j+1)`` contributes ``if_else(x_j <= x < x_j+1, p_j(x - x_j), 0)``
    with ``p_j`` the interval's cubic in local coordinates (no cancellation, unlike a
    truncated-power basis). Comparisons have zero derivative, so the gradient and
    Hessian are exactly those of the active piece.

    References
    ----------
    de Boor, C., *A Practical Guide to Splines* (2001), ch. IV (cubic spline
    interpolation). Fritsch, F. N. and Carlson, R. E. (1980), "Monotone piecewise cubic
    interpolation", SIAM J. Numer. Anal. 17, 238-246.
    """
    if extrapolate not in _EXTRAPOLATE:
        raise InputError(
            f"table {name!r}: extrapolate must be one of {_EXTRAPOLATE}, got {extrapolate!r}"
        )
    pp = table_ppoly(name, x, y, method=method, bc=bc)
    knots = np.asarray(pp.x, dtype=float)
    coef = np.asarray(pp.c, dtype=float)
    if coef.ndim == 2:
        coef = coef[:, :, None]
    n_seg = coef.shape[1]
    xs = ca.SX.sym("x")

    def piece(j: int, t: ca.SX) -> ca.SX:
        c = coef[:, j, :]  # (4, k), highest power first
        return ((ca.DM(c[0]) * t + ca.DM(c[1])) * t + ca.DM(c[2])) * t + ca.DM(c[3])

    x_lo, x_hi = knots[0], knots[-1]
    out = 0
    for j in range(n_seg):
        lo, hi = knots[j], knots[j + 1]
        if j == n_seg - 1:
            cond = ca.logic_and(xs >= lo, xs <= hi)
        else:
            cond = ca.logic_and(xs >= lo, xs < hi)
        out = out + ca.if_else(cond, piece(j, xs - lo), 0)

    d_pp = pp.derivative()
    y_lo = np.atleast_1d(pp(x_lo))
    y_hi = np.atleast_1d(pp(x_hi))
    dy_lo = np.atleast_1d(d_pp(x_lo))
    dy_hi = np.atleast_1d(d_pp(x_hi))
    if extrapolate == "linear":
        left = ca.DM(y_lo) + ca.DM(dy_lo) * (xs - x_lo)
        right = ca.DM(y_hi) + ca.DM(dy_hi) * (xs - x_hi)
    elif extrapolate == "constant":
        left = ca.DM(y_lo) + 0 * xs
        right = ca.DM(y_hi) + 0 * xs
    else:
        left = piece(0, xs - x_lo)
        right = piece(n_seg - 1, xs - knots[-2])
    out = out + ca.if_else(xs < x_lo, left, 0) + ca.if_else(xs > x_hi, right, 0)
    return ca.Function(name, [xs], [out], ["x"], ["y"])


def evaluate_table(f: ca.Function, x: np.ndarray | Sequence[float] | float) -> np.ndarray:
    """Evaluate a :func:`smooth_table` function on a numpy array.

    Parameters
    ----------
    f : casadi.Function
        A function returned by :func:`smooth_table`.
    x : array_like
        Points, any shape.

    Returns
    -------
    numpy.ndarray
        Shape ``x.shape`` for a one-column table, ``x.shape + (k,)`` otherwise.
    """
    xa = np.asarray(x, dtype=float)
    flat = xa.reshape(1, -1)
    if flat.size == 0:
        k = f.size1_out(0)
        return np.zeros(xa.shape if k == 1 else xa.shape + (k,))
    val = np.asarray(f(flat)).reshape(f.size1_out(0), -1)
    if val.shape[0] == 1:
        return val[0].reshape(xa.shape)
    return val.T.reshape(xa.shape + (val.shape[0],))
