"""Gain schedules: design at every slice, fit smoothly, export to CSV.

References
----------
.. [1] Mori, H., "Control system design of flexible-body launch vehicles",
   Control Engineering Practice 7 (1999), section 5, Fig. 6.
.. [2] Sleeper, R. K., "Piloted launch-vehicle loads", NASA TN D-3631 (1966):
   gains linear in flight time.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from lvctl.autopilot.closed_loop import closed_loop_roots
from lvctl.autopilot.coefficients import RigidCoefficients
from lvctl.autopilot.design import LAWS, Law, design_gains
from lvctl.autopilot.fit import FitOptions, fit_gains
from lvctl.autopilot.law import Gains
from lvctl.errors import InputError
from lvctl.io import read_table, write_table

__all__ = ["GainSchedule", "design_schedule", "CSV_COLUMNS", "AXIS_COLUMNS", "DEFAULT_FIT"]

#: CSV column of each :class:`GainSchedule` array field, in file order.
CSV_COLUMNS = {
    "t_s": "time_s",
    "a0": "a0",
    "a1_s": "a1_s",
    "g2_s2_per_m": "g2_s2_per_m",
    "b0": "b0",
    "omega_c_rad_s": "omega_c_rad_s",
    "zeta_c": "zeta_c",
    "omega_rad_s": "omega_rad_s",
    "zeta": "zeta",
    "drift_root_rad_s": "drift_root_rad_s",
}
DEFAULT_FIT = FitOptions()
#: CSV columns of the yaw and roll gains (optional: a pitch-only schedule has none), and
#: the pitch-plane gain each stands for in its axis.
AXIS_COLUMNS = {
    "yaw": {"a0_yaw": "a0", "a1_yaw_s": "a1_s", "g2_yaw_s2_per_m": "g2_s2_per_m",
            "b0_yaw": "b0"},
    "roll": {"a0_roll": "a0", "a1_roll_s": "a1_s"},
}

#: Plausible range of each column of a schedule CSV (the reader refuses values outside):
#: a flight lasts less than 10^4 s; a gain above 10^3 (1 mrad of attitude error giving
#: 1 rad of deflection, or the like for the rate and accelerometer gains) or a root
#: faster than 10^4 rad/s is not a schedule but a corrupted or mistyped file.
CSV_LIMITS = {
    "time_s": (0.0, 1.0e4),
    "a0": (-1.0e3, 1.0e3),
    "a1_s": (-1.0e3, 1.0e3),
    "g2_s2_per_m": (-1.0e3, 1.0e3),
    "b0": (-1.0e3, 1.0e3),
    "omega_c_rad_s": (math.ulp(0.0), 1.0e4),
    "zeta_c": (math.ulp(0.0), 1.0 - 1e-16),
    "omega_rad_s": (0.0, 1.0e4),
    "zeta": (-1.0e3, 1.0e3),
    "drift_root_rad_s": (-1.0e4, 1.0e4),
    **{c: (-1.0e3, 1.0e3) for cols in AXIS_COLUMNS.values() for c in cols},
}
_FMT = "{:.17g}"  # 17 significant digits: every double reads back bit for bit


@dataclass(frozen=True, eq=False)
class GainSchedule:
    """A gain schedule over flight time with its targets and achieved roots.

    Attributes
    ----------
    t_s : ndarray
        Schedule times (s), strictly increasing.
    a0, a1_s, g2_s2_per_m, b0 : ndarray
        Scheduled gains.
    omega_c_rad_s, zeta_c : ndarray
        Design targets of the rigid pair.
    omega_rad_s, zeta, drift_root_rad_s : ndarray
        Closed-loop pair and real root that the scheduled gains give.
    law : str
        Design law.
    accelerometer_station_m : float or None
        Accelerometer station of the design.
    fit : str
        Description of the fit ("none" when the slice designs are used as is).
    slice_design : Gains or None
        The unfitted per-slice designs (not written to CSV).
    axes : dict, optional
        Yaw and roll gains, ``{"yaw": {"a0_yaw": array, ...}, "roll": {...}}`` with the
        columns of ``AXIS_COLUMNS`` (:meth:`for_axis` reads them as a schedule).

    References
    ----------
    Mori (1999), Fig. 6.
    """

    t_s: np.ndarray
    a0: np.ndarray
    a1_s: np.ndarray
    g2_s2_per_m: np.ndarray
    b0: np.ndarray
    omega_c_rad_s: np.ndarray
    zeta_c: np.ndarray
    omega_rad_s: np.ndarray
    zeta: np.ndarray
    drift_root_rad_s: np.ndarray
    law: str = "custom"
    accelerometer_station_m: float | None = None
    fit: str = "none"
    slice_design: Gains | None = None
    axes: dict | None = None

    def __post_init__(self) -> None:
        n = None
        for name in CSV_COLUMNS:
            a = np.atleast_1d(np.asarray(getattr(self, name), dtype=float)).copy()
            if a.ndim != 1 or (n is not None and a.size != n):
                raise InputError(f"GainSchedule: {name} has shape {a.shape}, expected ({n},)")
            n = a.size
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        if n == 0 or np.any(np.diff(self.t_s) <= 0):
            raise InputError("GainSchedule: t_s must be non-empty and increase strictly")
        axes = {}
        for axis, cols in (self.axes or {}).items():
            if axis not in AXIS_COLUMNS or set(cols) - set(AXIS_COLUMNS[axis]):
                raise InputError(f"GainSchedule: axes {axis!r}: {sorted(cols)} are not the "
                                 f"columns {list(AXIS_COLUMNS.get(axis, {}))}")
            axes[axis] = {}
            for c in AXIS_COLUMNS[axis]:
                a = np.atleast_1d(np.asarray(cols.get(c, np.zeros(n)), dtype=float)).copy()
                if a.shape != (n,) or not np.all(np.isfinite(a)):
                    raise InputError(f"GainSchedule: {c} must be {n} finite values")
                a.setflags(write=False)
                axes[axis][c] = a
        object.__setattr__(self, "axes", axes)

    def has_axis(self, axis: str) -> bool:
        """Tell whether the schedule holds gains for ``axis`` (pitch always)."""
        return axis == "pitch" or axis in self.axes

    def for_axis(self, axis: str) -> GainSchedule:
        """The gains of one axis as a pitch-form schedule (``a0``, ``a1_s``, ...).

        Parameters
        ----------
        axis : {"pitch", "yaw", "roll"}

        Returns
        -------
        GainSchedule
            For yaw, ``a0 = a0_yaw`` ...; for roll, ``a0 = a0_roll``, ``a1_s = a1_roll_s``
            and no accelerometer or angle-of-attack gain. Targets and roots are those of
            the pitch design and are not carried over.

        Raises
        ------
        InputError
            The schedule has no gains for ``axis``.
        """
        if axis == "pitch":
            return self
        if axis not in self.axes:
            have = ", ".join(["pitch"] + sorted(self.axes))
            cols = ", ".join(AXIS_COLUMNS.get(axis, {}))
            raise InputError(f"the gain schedule has no {axis} gains (columns {cols}; it "
                             f"holds: {have}); lvctl schedule --axes all writes them")
        nan = np.full(len(self), np.nan)
        kw = dict.fromkeys(("a0", "a1_s", "g2_s2_per_m", "b0"), np.zeros(len(self)))
        kw.update({AXIS_COLUMNS[axis][c]: v for c, v in self.axes[axis].items()})
        return GainSchedule(t_s=self.t_s, **kw, omega_c_rad_s=nan, zeta_c=nan,
                            omega_rad_s=nan, zeta=nan, drift_root_rad_s=nan,
                            law=self.law if axis == "yaw" else "attitude",
                            accelerometer_station_m=(self.accelerometer_station_m
                                                     if axis == "yaw" else None),
                            fit=self.fit)

    def __len__(self) -> int:
        """Return the number of schedule points."""
        return int(self.t_s.size)

    def at(self, t_s: float | np.ndarray) -> Gains:
        """Return the gains at ``t_s``, interpolated linearly and clamped at the ends.

        Parameters
        ----------
        t_s : float or array-like
            Flight time(s) (s).

        Returns
        -------
        Gains
            Roots are not set (they depend on the coefficients at ``t_s``).
        """
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        if not np.all(np.isfinite(t)):
            raise InputError(f"GainSchedule.at: t_s = {t_s!r} is not finite")

        def f(v):
            return np.interp(t, self.t_s, v)

        return Gains(
            a0=f(self.a0),
            a1_s=f(self.a1_s),
            g2_s2_per_m=f(self.g2_s2_per_m),
            b0=f(self.b0),
            t_s=t,
            law=self.law,
            accelerometer_station_m=self.accelerometer_station_m,
            omega_c_rad_s=f(self.omega_c_rad_s) if self._has_targets else None,
            zeta_c=f(self.zeta_c) if self._has_targets else None,
        )

    @property
    def _has_targets(self) -> bool:
        finite = np.isfinite(self.omega_c_rad_s) & np.isfinite(self.zeta_c)
        return bool(np.all(finite))

    def require_covers(self, t0: float, t1: float, where) -> None:
        """Raise :class:`InputError` unless the schedule has two rows and covers ``[t0, t1]``.

        Parameters
        ----------
        t0, t1 : float
            First and last slice asked for, s.
        where : str or path-like
            The schedule's file (named in the message).
        """
        ts = [float(x) for x in self.t_s]
        if len(ts) < 2:
            raise InputError(f"{where}: a gain schedule needs at least 2 rows, got {len(ts)}")
        tol = 1e-9 * max(1.0, abs(ts[-1]))
        if t0 < ts[0] - tol or t1 > ts[-1] + tol:
            raise InputError(f"{where}: the gain schedule covers {ts[0]:g}-{ts[-1]:g} s, not "
                             f"the slices asked for, {t0:g}-{t1:g} s (--t-start / --t-end)")

    def deviations(self) -> dict[str, float]:
        """Return the largest deviations of the achieved roots from the targets.

        Returns
        -------
        dict
            ``omega_rel`` (relative), ``zeta`` (absolute), ``drift_root_max_rad_s``
            (largest real root: > 0 means a slow divergence somewhere).
        """
        return {
            "omega_rel": float(
                np.max(np.abs(self.omega_rad_s - self.omega_c_rad_s) / self.omega_c_rad_s)
            ),
            "zeta": float(np.max(np.abs(self.zeta - self.zeta_c))),
            "drift_root_max_rad_s": float(np.max(self.drift_root_rad_s)),
        }

    def to_csv(self, path: str | os.PathLike) -> Path:
        """Write the schedule atomically with a units header, exactly (17 digits).

        Parameters
        ----------
        path : path-like

        Returns
        -------
        pathlib.Path
        """
        st = self.accelerometer_station_m
        meta = {
            "law": self.law,
            "accelerometer_station_m": "cg" if st is None else repr(float(st)),
            "fit": self.fit,
        }
        cols = {
            col: getattr(self, name)
            for name, col in CSV_COLUMNS.items()
            if not np.all(np.isnan(getattr(self, name)))
        }
        for axis in AXIS_COLUMNS:
            cols.update(self.axes.get(axis, {}))
        return write_table(path, cols, meta=meta, comment="lvctl gain schedule", fmt=_FMT)

    @classmethod
    def from_csv(cls, path: str | os.PathLike) -> GainSchedule:
        """Read a schedule written by :meth:`to_csv` (or by hand).

        Only ``time_s, a0, a1_s, g2_s2_per_m`` are required (a hand-written
        table); ``b0`` defaults to 0, missing target and root columns to ``nan``
        (and are then left out by :meth:`to_csv`).

        Parameters
        ----------
        path : path-like

        Returns
        -------
        GainSchedule

        Raises
        ------
        InputError
            Missing column, a non-numeric or non-finite cell, time not increasing,
            a value outside its plausible range (``CSV_LIMITS``: times beyond
            10^4 s, gains beyond 10^3, ...), or bad metadata; the message names the
            file, line (row), column and value.
        """
        tab = read_table(path, required=["time_s", "a0", "a1_s", "g2_s2_per_m"])
        tab.require_increasing("time_s")
        for col, (lo, hi) in CSV_LIMITS.items():
            if col in tab:
                tab.require_range(col, lo=lo, hi=hi)
        law = tab.meta.get("law", "custom")
        if law not in LAWS + ("custom",):
            raise InputError(f"{tab.path}: metadata 'law: {law}' is not one of {list(LAWS)}")
        st_text = tab.meta.get("accelerometer_station_m", "cg")
        if st_text == "cg":
            st = None
        else:
            try:
                st = float(st_text)
            except ValueError:
                st = math.nan
            if not math.isfinite(st):
                raise InputError(
                    f"{tab.path}: metadata 'accelerometer_station_m: {st_text}' is not a "
                    "number (or 'cg')"
                )
        kw = {}
        for name, col in CSV_COLUMNS.items():
            fill = 0.0 if name == "b0" else math.nan
            kw[name] = tab[col] if col in tab else np.full(tab.n_rows, fill)
        axes = {}
        for axis, cols in AXIS_COLUMNS.items():
            need = [c for c in cols if c != "b0_yaw"]
            given = [c for c in cols if c in tab]
            if given and set(need) - set(given):
                raise InputError(f"{tab.path}: {axis} gains need the columns "
                                 f"{', '.join(need)}; missing: "
                                 f"{', '.join(sorted(set(need) - set(given)))}")
            if given:
                axes[axis] = {c: tab[c] for c in given}
                for c in ("a0_roll", "a1_roll_s") if axis == "roll" else ():
                    bad = np.flatnonzero(np.asarray(tab[c]) <= 0)
                    if bad.size:
                        raise InputError(tab.rows_message(
                            bad, lambda r, c=c: f"column {c!r} = {float(tab[c][r])!r} must be "
                            "> 0 (the roll law beta_roll = -(a0_roll phi + a1_roll_s p) needs "
                            "positive gains: zero leaves roll uncontrolled)"))
        return cls(**kw, law=law, accelerometer_station_m=st, fit=tab.meta.get("fit", "none"),
                   axes=axes)

    def same_as(self, other: GainSchedule) -> bool:
        """Tell whether two schedules agree exactly (every array bit for bit, and metadata)."""
        same_axes = self.axes.keys() == other.axes.keys() and all(
            self.axes[a].keys() == other.axes[a].keys()
            and all(np.array_equal(v, other.axes[a][c]) for c, v in self.axes[a].items())
            for a in self.axes)
        return same_axes and all(
            np.array_equal(getattr(self, k), getattr(other, k), equal_nan=True) for k in CSV_COLUMNS
        ) and (self.law, self.accelerometer_station_m, self.fit) == (
            other.law,
            other.accelerometer_station_m,
            other.fit,
        )


def _describe(opt: FitOptions | None) -> str:
    if opt is None:
        return "none"
    size = f"{opt.n_knots} knots" if opt.basis == "pwl" else f"degree {opt.degree}"
    parts = [f"{opt.basis} {size}"]
    for f in fields(opt):
        v = getattr(opt, f.name)
        if f.name in ("max_slope", "max_curvature", "monotone") and v:
            parts.append(f"{f.name}=" + ";".join(f"{k}={x}" for k, x in v.items()))
    if opt.weights is not None:
        parts.append("weighted")
    return " ".join(parts)


def design_schedule(
    coeffs: RigidCoefficients,
    *,
    omega_c: object,
    zeta_c: object,
    law: Law,
    fit: FitOptions | None = DEFAULT_FIT,
    accelerometer_station_m: float | None = None,
    blend: float | None = None,
    b0: object | None = None,
) -> GainSchedule:
    """Design gains at every slice, fit smooth schedules and evaluate their roots.

    Parameters
    ----------
    coeffs : RigidCoefficients
        One entry per time slice (at least two for a fit).
    omega_c, zeta_c : float, array-like or callable
        Targets per slice, or rules ``f(t_s)``; a table ``(t, values)`` can be
        given as ``lambda t: np.interp(t, t_tab, v_tab)``.
    law : {"attitude", "drift-minimum", "load-relief", "alpha"}
    fit : FitOptions or None
        Smoothing; ``None`` keeps the slice designs.
    accelerometer_station_m, blend, b0 :
        As for :func:`design_gains`.

    Returns
    -------
    GainSchedule
        At the slice times, with the roots of the *fitted* gains.

    References
    ----------
    Mori (1999), section 5 and Fig. 6.
    """
    g = design_gains(
        coeffs,
        omega_c=omega_c,
        zeta_c=zeta_c,
        law=law,
        accelerometer_station_m=accelerometer_station_m,
        blend=blend,
        b0=b0,
    )
    names = ("a0", "a1_s", "g2_s2_per_m", "b0")
    if fit is None:
        vals = {k: getattr(g, k) for k in names}
    else:
        if len(coeffs) < 2:
            raise InputError("a schedule fit needs at least two slices")
        vals = fit_gains(coeffs.t_s, {k: getattr(g, k) for k in names}, fit)
    gf = Gains(**vals, t_s=coeffs.t_s, law=law, accelerometer_station_m=accelerometer_station_m)
    r = closed_loop_roots(coeffs, gf)
    gr = Gains(**vals, roots=r)
    return GainSchedule(
        t_s=coeffs.t_s,
        **vals,
        omega_c_rad_s=g.omega_c_rad_s,
        zeta_c=g.zeta_c,
        omega_rad_s=gr.omega_rad_s,
        zeta=gr.zeta,
        drift_root_rad_s=gr.drift_root_rad_s,
        law=law,
        accelerometer_station_m=accelerometer_station_m,
        fit=_describe(fit),
        slice_design=g,
    )
