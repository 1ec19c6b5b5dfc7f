"""Piecewise-cubic tables whose numbers are run-time inputs of CasADi functions.

:func:`lvctl.core.interp.smooth_table` writes a table into the expression graph: one
``if_else`` piece per interval, the coefficients as constants. Generated as C, that
code grows with the table (a 281-point wind made 12.9 MB of C) and changes with every
number, so every new wind or vehicle compiled again. A :class:`HermiteTable` holds
the same piecewise cubic in Hermite form (values ``y_j`` and slopes ``d_j`` at the
breakpoints, exactly the piecewise cubic of :func:`~lvctl.core.interp.table_ppoly`)
and :func:`hermite_eval` evaluates it from *inputs*: the breakpoints, the Hermite
data and the table's ends, padded to a fixed capacity. The evaluator's code does not
depend on the numbers nor on the table's length (up to its capacity): finding the
interval is a bisection by parametric indexing (``grid[j]`` with a symbolic ``j``, read
in place by generated code; :func:`hermite_locate`), and the cubic of that interval is
``h00 y_j + h10 h d_j + h01 y_j+1 + h11 h d_j+1`` in ``t = (x - x_j) / h``
(:func:`hermite_local`, SX or MX).

Derivatives are those of the active piece (the interval index is built from
comparisons and ``floor``, whose derivatives are zero), so the gradient and Hessian
agree with :func:`smooth_table` to rounding (tested to 1e-12).

References
----------
de Boor, C., *A Practical Guide to Splines* (2001), ch. IV (piecewise cubic Hermite
interpolation). Fritsch, F. N. and Carlson, R. E. (1980), SIAM J. Numer. Anal. 17,
238-246 (pchip). Andersson, J. A. E. et al. (2019), "CasADi", Math. Prog. Comp. 11,
1-36 (parametric indexing, code generation).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from lvctl.errors import InputError
from lvctl.core.interp import table_ppoly

__all__ = ["HermiteTable", "hermite_table", "hermite_eval", "hermite_locate", "hermite_local",
           "capacity_for"]

_MIN_CAPACITY = 64
_EXTRAPOLATE = ("constant", "linear")


def capacity_for(n: int, minimum: int = _MIN_CAPACITY) -> int:
    """Smallest power of two ``>= max(n, minimum)``: the padded table length."""
    cap = int(minimum)
    while cap < n:
        cap *= 2
    return cap


@dataclass(frozen=True, eq=False)
class HermiteTable:
    """A piecewise cubic ``y(x)`` by values and slopes at strictly increasing breakpoints.

    Attributes
    ----------
    name : str
        Used in messages and function names.
    x : ndarray, shape (n,)
        Breakpoints, strictly increasing.
    y, d : ndarray, shape (n, k)
        Values and slopes ``dy/dx`` at the breakpoints.
    extrapolate : {"constant", "linear"}
        Outside ``[x[0], x[-1]]``: hold the end value, or continue along the end slope.
    """

    name: str
    x: np.ndarray
    y: np.ndarray
    d: np.ndarray
    extrapolate: str = "constant"

    @property
    def n(self) -> int:
        """Number of breakpoints."""
        return int(self.x.size)

    @property
    def k(self) -> int:
        """Number of columns."""
        return int(self.y.shape[1])

    def inputs(self, capacity: int | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The evaluator's inputs ``(grid, data, ends)`` padded to ``capacity``.

        ``grid`` (capacity,): the breakpoints, continued beyond the end with unit steps
        (never reached: the argument is clamped to the table); ``data`` (capacity *
        2k,): row ``j`` holds ``[y_j (k), d_j (k)]``; ``ends = [x_0, x_n-1, n - 2]``.
        """
        cap = self.n if capacity is None else int(capacity)
        if cap < self.n:
            raise InputError(f"table {self.name!r}: {self.n} rows exceed the capacity {cap}")
        grid = np.empty(cap)
        grid[: self.n] = self.x
        grid[self.n:] = self.x[-1] + np.arange(1, cap - self.n + 1)
        data = np.zeros((cap, 2 * self.k))
        data[: self.n, : self.k] = self.y
        data[: self.n, self.k:] = self.d
        data[self.n:, : self.k] = self.y[-1]
        ends = np.array([self.x[0], self.x[-1], float(self.n - 2)])
        return grid, data.ravel(), ends

    def function(self) -> ca.Function:
        """``x -> y`` with the numbers embedded (exact length, no padding)."""
        xs = ca.MX.sym("x")
        y = hermite_eval(xs, *self.inputs(), k=self.k, extrapolate=self.extrapolate)
        return ca.Function(self.name, [xs], [y], ["x"], ["y"])


def hermite_table(name: str, x, y, *, method: str = "pchip", bc: str = "not-a-knot",
                  extrapolate: str = "constant") -> HermiteTable:
    """The piecewise cubic of :func:`lvctl.core.interp.table_ppoly` in Hermite form.

    Parameters
    ----------
    name : str
        Table name (messages).
    x : array_like, shape (n,)
        Strictly increasing breakpoints (at least 2).
    y : array_like, shape (n,) or (n, k)
        Values.
    method : {"cubic", "pchip", "makima"}
        As :func:`~lvctl.core.interp.table_ppoly`.
    bc : str
        End condition of ``"cubic"``.
    extrapolate : {"constant", "linear"}
        Outside the table.

    Returns
    -------
    HermiteTable
    """
    if extrapolate not in _EXTRAPOLATE:
        raise InputError(
            f"table {name!r}: extrapolate must be one of {_EXTRAPOLATE}, got {extrapolate!r}")
    pp = table_ppoly(name, x, y, method=method, bc=bc)
    xs = np.asarray(pp.x, dtype=float)
    vals = np.asarray(pp(xs), dtype=float).reshape(xs.size, -1)
    slopes = np.asarray(pp.derivative()(xs), dtype=float).reshape(xs.size, -1)
    return HermiteTable(name=name, x=xs, y=vals, d=slopes, extrapolate=extrapolate)


def hermite_locate(x, grid, data, ends, *, k: int = 1):
    """The data of the interval holding ``x``: ``[lo, hi, x_j, h, y_j, d_j, y_j+1, d_j+1]``.

    Parameters
    ----------
    x : casadi.MX
        Scalar argument.
    grid, data, ends : casadi.MX or DM
        :meth:`HermiteTable.inputs` (any capacity).
    k : int
        Columns of the table.

    Returns
    -------
    casadi.MX
        ``(4 + 4k) x 1``: the table's ends ``lo, hi``, the interval's start and length,
        then its end values and slopes. Piecewise constant in ``x``: a value, not to be
        differentiated (:func:`hermite_local` gives the derivatives).

    Notes
    -----
    The interval is found by bisection on ``grid`` (``ceil(log2(capacity))`` steps of
    parametric indexing, which generated code reads in place), its Hermite data by
    parametric indexing of ``data``.
    """
    grid, data, ends = (ca.MX(v) if isinstance(v, ca.DM | np.ndarray) else v
                        for v in (grid, data, ends))
    cap = grid.numel()
    xc = ca.fmin(ca.fmax(x, ends[0]), ends[1])
    lo, hi = ca.MX(0.0), ca.MX(float(cap - 1))
    for _ in range(max(1, int(np.ceil(np.log2(max(cap - 1, 2)))))):
        mid = ca.floor(0.5 * (lo + hi))
        go = grid[mid] <= xc
        lo = ca.if_else(go, mid, lo)
        hi = ca.if_else(go, hi, mid)
    j = ca.fmin(lo, ends[2])
    cols = ca.DM(np.arange(2 * k, dtype=float))
    x0 = grid[j]
    return ca.vertcat(ends[0], ends[1], x0, grid[j + 1] - x0, data[2 * k * j + cols],
                      data[2 * k * (j + 1) + cols])


def hermite_local(x, loc, *, k: int = 1, extrapolate: str = "constant"):
    """The cubic of one interval from its local data (:func:`hermite_locate`).

    Works with SX, MX and numbers; its derivatives in ``x`` are those of the table
    (the local data are constant on the interval).
    """
    if extrapolate not in _EXTRAPOLATE:
        raise InputError(f"extrapolate must be one of {_EXTRAPOLATE}, got {extrapolate!r}")
    lo, hi, x0, h = loc[0], loc[1], loc[2], loc[3]
    y0, d0 = loc[4:4 + k], loc[4 + k:4 + 2 * k]
    y1, d1 = loc[4 + 2 * k:4 + 3 * k], loc[4 + 3 * k:4 + 4 * k]
    xc = ca.fmin(ca.fmax(x, lo), hi)
    t = (xc - x0) / h
    t2 = t * t
    t3 = t2 * t
    y = ((2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + t) * h * d0
         + (3 * t2 - 2 * t3) * y1 + (t3 - t2) * h * d1)
    if extrapolate == "linear":  # the end slopes (of the end intervals, where x is)
        y = y + ca.fmin(x - lo, 0.0) * d0 + ca.fmax(x - hi, 0.0) * d1
    return y


def hermite_eval(x, grid, data, ends, *, k: int = 1, extrapolate: str = "constant"):
    """Evaluate a Hermite table from its inputs as an MX expression (inlined, no call).

    ``hermite_local(x, hermite_locate(x, grid, data, ends))``; see both.
    """
    return hermite_local(x, hermite_locate(x, grid, data, ends, k=k), k=k,
                         extrapolate=extrapolate)
