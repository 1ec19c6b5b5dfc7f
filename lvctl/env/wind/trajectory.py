"""Wind angle of attack along a trajectory: ``alpha_w(t) = w(h(t)) / V(t)`` and its rate."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvctl.env.wind.profile import WindProfile
from lvctl.errors import InputError

__all__ = ["WindAlongTrajectory", "wind_angle_of_attack"]


@dataclass(frozen=True)
class WindAlongTrajectory:
    """The wind seen along a trajectory.

    Attributes
    ----------
    t_s : ndarray
        Times.
    w_m_s : ndarray
        Wind component along ``+z`` (docs/conventions.md).
    alpha_w_rad : ndarray
        ``w / V``.
    alpha_w_dot_rad_s : ndarray
        ``d alpha_w / dt``.
    """

    t_s: np.ndarray
    w_m_s: np.ndarray
    alpha_w_rad: np.ndarray
    alpha_w_dot_rad_s: np.ndarray


def _arr(name, x, n=None):
    a = np.asarray(x, dtype=float)
    if a.ndim != 1:
        raise InputError(f"trajectory: {name} must be one-dimensional, got shape {a.shape}")
    if n is not None and a.size != n:
        raise InputError(f"trajectory: {name} has {a.size} values, t_s has {n}")
    bad = np.nonzero(~np.isfinite(a))[0]
    if bad.size:
        raise InputError(f"trajectory: {name}[{int(bad[0])}] is {a[bad[0]]!r}")
    return a


def wind_angle_of_attack(
    t_s,
    altitude_m,
    speed_m_s,
    profile: WindProfile,
    *,
    gamma_rad=None,
    extrapolate: bool = False,
) -> WindAlongTrajectory:
    """Wind angle of attack ``alpha_w = w / V`` and its rate along a trajectory.

    Parameters
    ----------
    t_s, altitude_m, speed_m_s : array-like
        The trajectory: strictly increasing times, altitude, speed ``V > 0``.
    profile : WindProfile
        In-plane wind, positive uprange (a headwind).
    gamma_rad : array-like or float, optional
        Flight-path angle from the local horizontal. The component of a
        horizontal uprange wind along ``+z = (-sin gamma, cos gamma)`` is
        ``w = wind * sin(gamma)``; omitted, ``w = wind`` (vertical flight,
        the classical ``alpha_w = v_w / V`` of Ryan & Scoggins eq. 12c and Baron).
    extrapolate : bool
        Hold the profile's end values outside its altitude band; otherwise
        such times raise :class:`InputError`.

    Returns
    -------
    WindAlongTrajectory
        ``alpha_w_dot = (w'(h) hdot + dw_gamma) / V - w Vdot / V^2`` with ``hdot``,
        ``Vdot`` (and ``d sin(gamma)/dt``) from second-order finite differences
        of the given arrays and ``w'(h)`` the profile's shear (chain rule).

    References
    ----------
    Ryan & Scoggins (1966), eq. 12c; Mori (1999), eq. 17.
    """
    t = _arr("t_s", t_s)
    if t.size < 2:
        raise InputError("trajectory: at least 2 times needed")
    bad = np.nonzero(np.diff(t) <= 0)[0]
    if bad.size:
        i = int(bad[0]) + 1
        raise InputError(f"trajectory: t_s must increase strictly, t_s[{i}] = {t[i]!r}")
    h = _arr("altitude_m", altitude_m, t.size)
    V = _arr("speed_m_s", speed_m_s, t.size)
    low = np.nonzero(V <= 0)[0]
    if low.size:
        i = int(low[0])
        raise InputError(f"trajectory: speed_m_s must be positive, speed_m_s[{i}] = {V[i]!r}")
    if not extrapolate:
        lo, hi = profile.altitude_m[0], profile.altitude_m[-1]
        out = np.nonzero((h < lo) | (h > hi))[0]
        if out.size:
            i = int(out[0])
            raise InputError(
                f"trajectory: altitude_m[{i}] = {h[i]!r} at t = {t[i]!r} s lies outside the "
                f"wind profile [{lo}, {hi}] m (pass extrapolate=True to hold end values)"
            )
    wind = profile(h, extrapolate=True)
    shear = profile.shear(h)
    if extrapolate:
        shear = np.where((h < profile.altitude_m[0]) | (h > profile.altitude_m[-1]), 0.0, shear)
    edge = 2 if t.size > 2 else 1
    hdot = np.gradient(h, t, edge_order=edge)
    Vdot = np.gradient(V, t, edge_order=edge)
    if gamma_rad is None:
        sg = np.ones_like(t)
    else:
        g = np.broadcast_to(np.asarray(gamma_rad, dtype=float), t.shape)
        g = _arr("gamma_rad", g, t.size)
        sg = np.sin(g)
    sgdot = np.gradient(sg, t, edge_order=edge)
    w = wind * sg
    wdot = shear * hdot * sg + wind * sgdot
    return WindAlongTrajectory(t, w, w / V, wdot / V - w * Vdot / V**2)
