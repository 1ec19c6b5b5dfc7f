"""Measured wind profiles and ensembles from CSV files.

Profile file format (one sounding per file, lvctl's CSV conventions)::

    # Jimsphere sounding, Cape Kennedy        <- optional free text and
    # time: 1965-03-14T12:00Z                 <- "key: value" metadata
    altitude_m,speed_m_s,direction_deg
    2000,11.2,265
    2025,11.5,266
    ...

``direction_deg`` is meteorological (the direction the wind blows *from*,
clockwise from north). Instead of speed and direction a file may give the air
velocity components ``east_m_s,north_m_s``; a file with ``wind_m_s`` is an
already-projected in-plane profile (positive uprange, a headwind). Altitudes
must increase strictly; speeds must lie in ``[0, MAX_SPEED_M_S]``.

A real Jimsphere ensemble is a folder of such files (one per sounding, any
names ending in ``.csv``, all spanning the altitude band to be analysed); read
it with :func:`read_ensemble_dir`.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from lvctl.env.wind.ensemble import WindEnsemble
from lvctl.env.wind.profile import (
    MAX_WIND_M_S,
    VectorWindProfile,
    WindProfile,
    east_north_from_speed_direction,
    uniform_grid,
)
from lvctl.errors import InputError
from lvctl.io.table import Table, read_table, write_table

__all__ = [
    "MAX_SPEED_M_S",
    "read_vector_profile",
    "read_profile",
    "write_profile",
    "read_ensemble_dir",
]

#: Largest credible horizontal wind speed (:data:`lvctl.env.wind.profile.MAX_WIND_M_S`).
MAX_SPEED_M_S = MAX_WIND_M_S
_ALT_RANGE_M = (-500.0, 100_000.0)

_VECTOR_GROUPS = (("speed_m_s", "direction_deg"), ("east_m_s", "north_m_s"))


def _read(path, groups) -> Table:
    t = read_table(path, required=("altitude_m",), one_of=groups, min_rows=2)
    t.require_range("altitude_m", *_ALT_RANGE_M)
    t.require_increasing("altitude_m")
    return t


def _vector_from_table(t: Table) -> VectorWindProfile:
    if "speed_m_s" in t and "direction_deg" in t:
        t.require_range("speed_m_s", 0.0, MAX_SPEED_M_S)
        t.require_range("direction_deg", 0.0, 360.0)
        u, v = east_north_from_speed_direction(t["speed_m_s"], t["direction_deg"])
    else:
        t.require_range("east_m_s", -MAX_SPEED_M_S, MAX_SPEED_M_S)
        t.require_range("north_m_s", -MAX_SPEED_M_S, MAX_SPEED_M_S)
        u, v = t["east_m_s"], t["north_m_s"]
        speed = np.hypot(u, v)
        bad = np.nonzero(speed > MAX_SPEED_M_S)[0]
        if bad.size:
            r = int(bad[0])
            raise InputError(
                f"{t.path}, line {int(t.lines[r])}: wind speed from east_m_s, north_m_s is "
                f"{speed[r]:.6g} m/s, above {MAX_SPEED_M_S} m/s"
            )
    label = t.meta.get("label", Path(t.path).stem)
    return VectorWindProfile(t["altitude_m"], u, v, label=label, meta=dict(t.meta))


def read_vector_profile(path: str | os.PathLike) -> VectorWindProfile:
    """Read a measured profile (speed/direction or east/north) as wind vectors.

    Parameters
    ----------
    path : str or os.PathLike
        CSV with ``altitude_m`` and ``speed_m_s, direction_deg`` or ``east_m_s, north_m_s``.

    Raises
    ------
    InputError
        Missing columns, a non-numeric cell (unit strings included), NaN,
        non-increasing altitude, a speed outside ``[0, MAX_SPEED_M_S]`` or a
        direction outside ``[0, 360]``; the message names file, column and line.
    """
    return _vector_from_table(_read(path, _VECTOR_GROUPS))


def read_profile(
    path: str | os.PathLike,
    *,
    azimuth_deg: float | None = None,
    step_m: float | None = None,
) -> WindProfile:
    """Read a wind profile and return its in-plane component.

    Parameters
    ----------
    path : path-like
        CSV with ``altitude_m`` and one of ``wind_m_s`` (already in-plane),
        ``speed_m_s,direction_deg`` or ``east_m_s,north_m_s``.
    azimuth_deg : float, optional
        Launch azimuth (clockwise from north) of the flight plane; required for
        vector files, rejected for in-plane files.
    step_m : float, optional
        Resample onto a uniform grid of this step (linear interpolation).

    Returns
    -------
    WindProfile
        ``wind_m_s`` positive uprange (a headwind); see :mod:`lvctl.env.wind.profile`.
    """
    t = _read(path, (("wind_m_s",),) + _VECTOR_GROUPS)
    if "wind_m_s" in t:
        if azimuth_deg is not None:
            raise InputError(
                f"{t.path}: column 'wind_m_s' is already in-plane; do not give an azimuth"
            )
        t.require_range("wind_m_s", -MAX_SPEED_M_S, MAX_SPEED_M_S)
        label = t.meta.get("label", Path(t.path).stem)
        prof = WindProfile(t["altitude_m"], t["wind_m_s"], label=label, meta=dict(t.meta))
    else:
        if azimuth_deg is None:
            raise InputError(
                f"{t.path}: a vector wind file needs the launch azimuth (azimuth_deg) to "
                "project it on the flight plane"
            )
        prof = _vector_from_table(t).in_plane(azimuth_deg)
    return prof.resample(step_m=step_m) if step_m is not None else prof


def write_profile(path: str | os.PathLike, profile: WindProfile, *, extra=None) -> Path:
    """Write a :class:`WindProfile` atomically as ``altitude_m,wind_m_s[,extra...]``.

    Parameters
    ----------
    path : str or os.PathLike
        Destination CSV.
    profile : WindProfile
        The profile to write.
    extra : dict of str to array_like, optional
        Further columns, one value per altitude.
    """
    cols = profile.columns()
    if extra:
        cols.update(extra)
    meta = {str(k): v for k, v in profile.meta.items()}
    return write_table(path, cols, meta=meta, comment=profile.label or None)


def read_ensemble_dir(
    folder: str | os.PathLike,
    *,
    azimuth_deg: float | None = None,
    bottom_m: float | None = None,
    top_m: float | None = None,
    step_m: float = 25.0,
    pattern: str = "*.csv",
) -> WindEnsemble:
    """Read every ``*.csv`` profile in ``folder`` onto one uniform altitude grid.

    Parameters
    ----------
    folder : path-like
        A folder of profile files (see the module docstring).
    azimuth_deg : float, optional
        Launch azimuth for vector files.
    bottom_m, top_m : float, optional
        The common band; default the band shared by all files.
    step_m : float
        Grid step (25 m suits Jimsphere data, 25-50 m resolution).
    pattern : str
        Glob of the profile files in ``folder``.

    Returns
    -------
    WindEnsemble
        Every profile resampled onto the common grid; files are read in name order.
    """
    d = Path(folder)
    if not d.is_dir():
        raise InputError(f"{d}: not a folder")
    files = sorted(p for p in d.glob(pattern) if p.is_file())
    if not files:
        raise InputError(f"{d}: no profile files matching {pattern!r}")
    profs = [read_profile(p, azimuth_deg=azimuth_deg) for p in files]
    lo = max(p.altitude_m[0] for p in profs) if bottom_m is None else bottom_m
    hi = min(p.altitude_m[-1] for p in profs) if top_m is None else top_m
    grid = uniform_grid(lo, hi, step_m)
    for f, p in zip(files, profs, strict=True):
        if grid[0] < p.altitude_m[0] or grid[-1] > p.altitude_m[-1]:
            raise InputError(
                f"{f}: spans [{p.altitude_m[0]}, {p.altitude_m[-1]}] m, the ensemble band is "
                f"[{grid[0]}, {grid[-1]}] m"
            )
    w = np.vstack([p(grid) for p in profs])
    return WindEnsemble(grid, w, labels=tuple(f.stem for f in files), label=str(d))
