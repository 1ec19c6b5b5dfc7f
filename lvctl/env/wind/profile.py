"""Wind profiles: the in-plane component along altitude, and horizontal wind vectors.

Sign convention (fixed for all of :mod:`lvctl.env.wind`)
---------------------------------------------------------
The flight plane is the vertical plane containing the launch azimuth ``A``
(degrees clockwise from north). A vehicle pitching over downrange toward ``A``
with flight-path angle ``gamma`` (from the local horizontal) has the lateral axis
``+z`` of docs/conventions.md pointing *up and back*: ``theta > 0`` turns the
nose toward ``+z``, and ``theta`` is measured from the local horizontal, so
``+z = (-sin gamma, cos gamma)`` in (downrange, up) coordinates. The horizontal
projection of ``+z`` therefore points **uprange**, opposite the launch azimuth.

``WindProfile.wind_m_s`` is the horizontal wind component in the flight plane,
positive when the air moves uprange (a **headwind**). Its component along
``+z`` is ``wind_m_s * sin(gamma)`` (exactly ``wind_m_s`` for vertical flight,
the classical approximation ``alpha_w = v_w / V`` of Ryan & Scoggins and Baron);
a headwind raises the angle of attack (``alpha_w > 0``). From a measured
speed ``W`` and meteorological direction ``d`` (the direction the wind blows
*from*), the in-plane component is ``W cos(d - A)``, the crosswind
``W sin(A - d)`` (positive toward the right of the flight direction, from the
vehicle's left). With east/north components ``(u, v)`` of the air velocity,
``wind = -(u sin A + v cos A)``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lvctl.errors import InputError

__all__ = [
    "WindProfile",
    "VectorWindProfile",
    "in_plane_from_east_north",
    "east_north_from_speed_direction",
    "uniform_grid",
]


def _as_1d(name: str, values, *, where: str) -> np.ndarray:
    a = np.asarray(values, dtype=float)
    if a.ndim != 1:
        raise InputError(f"{where}: {name} must be one-dimensional, got shape {a.shape}")
    bad = np.nonzero(~np.isfinite(a))[0]
    if bad.size:
        raise InputError(f"{where}: {name}[{int(bad[0])}] is {a[bad[0]]!r}")
    return a


def _check_altitude(alt: np.ndarray, *, where: str) -> None:
    if alt.size < 2:
        raise InputError(f"{where}: at least 2 altitudes needed, got {alt.size}")
    bad = np.nonzero(np.diff(alt) <= 0)[0]
    if bad.size:
        i = int(bad[0]) + 1
        raise InputError(
            f"{where}: altitude_m must increase strictly, got {alt[i]!r} at index {i} "
            f"after {alt[i - 1]!r}"
        )


def uniform_grid(bottom_m: float, top_m: float, step_m: float) -> np.ndarray:
    """Return altitudes ``bottom_m, bottom_m + step_m, ...`` up to ``top_m`` inclusive.

    Raises
    ------
    InputError
        Non-positive step or ``top_m <= bottom_m``.
    """
    if not (step_m > 0 and np.isfinite(step_m)):
        raise InputError(f"step_m must be positive, got {step_m!r}")
    if not top_m > bottom_m:
        raise InputError(f"top altitude {top_m!r} m must exceed bottom {bottom_m!r} m")
    n = int(np.floor((top_m - bottom_m) / step_m + 1e-9)) + 1
    return bottom_m + step_m * np.arange(n)


#: Largest credible horizontal wind speed, m/s: the strongest jet-stream winds measured
#: are about 110-130 m/s, so a larger value is a unit or data error.
MAX_WIND_M_S = 200.0


@dataclass(frozen=True)
class WindProfile:
    """In-plane horizontal wind along altitude (positive uprange: a headwind).

    Attributes
    ----------
    altitude_m : ndarray
        Strictly increasing altitudes.
    wind_m_s : ndarray
        In-plane horizontal component, positive toward uprange (see the module
        docstring for the sign and its relation to ``+z``).
    label : str
        Free text (source, construction) carried into written files.
    meta : dict
        Extra ``key: value`` pairs written as CSV comments.
    """

    altitude_m: np.ndarray
    wind_m_s: np.ndarray
    label: str = ""
    meta: dict = field(default_factory=dict)

    def __post_init__(self):
        where = f"wind profile {self.label!r}" if self.label else "wind profile"
        alt = _as_1d("altitude_m", self.altitude_m, where=where)
        w = _as_1d("wind_m_s", self.wind_m_s, where=where)
        if alt.shape != w.shape:
            raise InputError(f"{where}: altitude_m has {alt.size} values, wind_m_s {w.size}")
        _check_altitude(alt, where=where)
        k = int(np.argmax(np.abs(w))) if w.size else 0
        if w.size and abs(w[k]) > MAX_WIND_M_S:
            raise InputError(f"{where}: wind_m_s = {w[k]:g} at {alt[k]:g} m exceeds "
                             f"{MAX_WIND_M_S:g} m/s (the strongest jet streams measured are "
                             "about 130 m/s)")
        object.__setattr__(self, "altitude_m", alt)
        object.__setattr__(self, "wind_m_s", w)

    @property
    def step_m(self) -> float | None:
        """The altitude step if the grid is uniform (to 1e-6 relative), else ``None``."""
        d = np.diff(self.altitude_m)
        return float(d.mean()) if np.allclose(d, d[0], rtol=1e-6, atol=0) else None

    def __call__(self, altitude_m, *, extrapolate: bool = False) -> np.ndarray:
        """Interpolate the wind linearly at ``altitude_m``.

        Parameters
        ----------
        altitude_m : array-like
            Altitudes to evaluate.
        extrapolate : bool
            Hold the end values outside the profile; otherwise such altitudes
            raise :class:`InputError`.
        """
        h = np.asarray(altitude_m, dtype=float)
        lo, hi = self.altitude_m[0], self.altitude_m[-1]
        if not extrapolate:
            flat = np.atleast_1d(h)
            out = np.nonzero((flat < lo) | (flat > hi) | ~np.isfinite(flat))[0]
            if out.size:
                val = float(flat[int(out[0])])
                raise InputError(
                    f"altitude {val!r} m lies outside the wind profile [{lo}, {hi}] m"
                )
        return np.interp(h, self.altitude_m, self.wind_m_s)

    def shear(self, altitude_m=None) -> np.ndarray:
        """Return the shear ``dw/dh`` in 1/s.

        Without ``altitude_m``: the slope of each segment (length ``n - 1``).
        With it: the slope of the segment containing each altitude (the
        derivative of the piecewise-linear interpolant; the upper segment at a
        node).
        """
        slope = np.diff(self.wind_m_s) / np.diff(self.altitude_m)
        if altitude_m is None:
            return slope
        h = np.asarray(altitude_m, dtype=float)
        i = np.clip(np.searchsorted(self.altitude_m, h, side="right") - 1, 0, slope.size - 1)
        return slope[i]

    def resample(self, altitude_m=None, *, step_m: float | None = None) -> WindProfile:
        """Interpolate linearly onto ``altitude_m`` or a uniform grid of ``step_m``.

        The new grid must lie inside the profile (no extrapolation).
        """
        if (altitude_m is None) == (step_m is None):
            raise InputError("resample needs exactly one of altitude_m or step_m")
        if altitude_m is None:
            altitude_m = uniform_grid(self.altitude_m[0], self.altitude_m[-1], step_m)
        h = np.asarray(altitude_m, dtype=float)
        return WindProfile(h, self(h), label=self.label, meta=dict(self.meta))

    def columns(self) -> dict[str, np.ndarray]:
        """Columns for :func:`lvctl.io.write_table`."""
        return {"altitude_m": self.altitude_m, "wind_m_s": self.wind_m_s}


def east_north_from_speed_direction(speed_m_s, direction_deg) -> tuple[np.ndarray, np.ndarray]:
    """East and north air velocity from speed and meteorological direction (blowing *from*)."""
    d = np.deg2rad(np.asarray(direction_deg, dtype=float))
    s = np.asarray(speed_m_s, dtype=float)
    return -s * np.sin(d), -s * np.cos(d)


def in_plane_from_east_north(
    east_m_s, north_m_s, azimuth_deg: float
) -> tuple[np.ndarray, np.ndarray]:
    """Project the air velocity on the flight plane of launch azimuth ``azimuth_deg``.

    Parameters
    ----------
    east_m_s, north_m_s : array_like
        Wind velocity components toward east and north (``u``, ``v``).
    azimuth_deg : float
        Launch azimuth ``A``, clockwise from north.

    Returns
    -------
    wind_m_s : ndarray
        In-plane component, positive uprange (headwind): ``-(u sin A + v cos A)``.
    cross_m_s : ndarray
        Crosswind, positive toward azimuth ``A + 90 deg`` (the right of the
        flight direction): ``u cos A - v sin A``.
    """
    if not np.isfinite(azimuth_deg):
        raise InputError(f"launch azimuth must be finite, got {azimuth_deg!r} deg")
    a = np.deg2rad(float(azimuth_deg))
    u = np.asarray(east_m_s, dtype=float)
    v = np.asarray(north_m_s, dtype=float)
    return -(u * np.sin(a) + v * np.cos(a)), u * np.cos(a) - v * np.sin(a)


@dataclass(frozen=True)
class VectorWindProfile:
    """Horizontal wind vector along altitude (east/north air velocity components).

    Attributes
    ----------
    altitude_m : ndarray
        Strictly increasing altitudes.
    east_m_s, north_m_s : ndarray
        Components of the air velocity (the direction the air moves *toward*).
    label : str
        Free text.
    meta : dict
        Extra metadata.
    """

    altitude_m: np.ndarray
    east_m_s: np.ndarray
    north_m_s: np.ndarray
    label: str = ""
    meta: dict = field(default_factory=dict)

    def __post_init__(self):
        where = f"wind profile {self.label!r}" if self.label else "wind profile"
        alt = _as_1d("altitude_m", self.altitude_m, where=where)
        u = _as_1d("east_m_s", self.east_m_s, where=where)
        v = _as_1d("north_m_s", self.north_m_s, where=where)
        if not (alt.shape == u.shape == v.shape):
            raise InputError(f"{where}: altitude_m, east_m_s, north_m_s differ in length")
        _check_altitude(alt, where=where)
        sp = np.hypot(u, v)
        k = int(np.argmax(sp)) if sp.size else 0
        if sp.size and sp[k] > MAX_WIND_M_S:
            raise InputError(f"{where}: wind speed {sp[k]:g} m/s at {alt[k]:g} m exceeds "
                             f"{MAX_WIND_M_S:g} m/s (the strongest jet streams measured are "
                             "about 130 m/s)")
        object.__setattr__(self, "altitude_m", alt)
        object.__setattr__(self, "east_m_s", u)
        object.__setattr__(self, "north_m_s", v)

    @property
    def speed_m_s(self) -> np.ndarray:
        """Scalar wind speed."""
        return np.hypot(self.east_m_s, self.north_m_s)

    @property
    def direction_deg(self) -> np.ndarray:
        """Meteorological direction (blowing from), degrees clockwise from north in [0, 360)."""
        return np.mod(np.rad2deg(np.arctan2(-self.east_m_s, -self.north_m_s)), 360.0)

    def in_plane(self, azimuth_deg: float) -> WindProfile:
        """Return the in-plane (headwind-positive) :class:`WindProfile` for a launch azimuth."""
        w, _ = in_plane_from_east_north(self.east_m_s, self.north_m_s, azimuth_deg)
        meta = dict(self.meta, azimuth_deg=float(azimuth_deg))
        return WindProfile(self.altitude_m, w, label=self.label, meta=meta)

    def crosswind(self, azimuth_deg: float) -> WindProfile:
        """Return the out-of-plane component (positive to the right of the flight direction)."""
        _, c = in_plane_from_east_north(self.east_m_s, self.north_m_s, azimuth_deg)
        return WindProfile(self.altitude_m, c, label=self.label, meta=dict(self.meta))

    def resample(self, altitude_m=None, *, step_m: float | None = None) -> VectorWindProfile:
        """Interpolate both components linearly onto a new grid inside the profile."""
        if (altitude_m is None) == (step_m is None):
            raise InputError("resample needs exactly one of altitude_m or step_m")
        if altitude_m is None:
            altitude_m = uniform_grid(self.altitude_m[0], self.altitude_m[-1], step_m)
        h = np.asarray(altitude_m, dtype=float)
        lo, hi = self.altitude_m[0], self.altitude_m[-1]
        if h.size and (h.min() < lo or h.max() > hi):
            raise InputError(
                f"resample grid [{h.min()}, {h.max()}] m leaves the profile [{lo}, {hi}] m"
            )
        return VectorWindProfile(
            h,
            np.interp(h, self.altitude_m, self.east_m_s),
            np.interp(h, self.altitude_m, self.north_m_s),
            label=self.label,
            meta=dict(self.meta),
        )
