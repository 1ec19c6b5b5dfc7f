"""U.S. Standard Atmosphere 1976 (0-86 km), vectorised and as a smooth CasADi expression.

Two forms:

* :func:`us76` evaluates the standard exactly (its seven geopotential layers with
  linear molecular-scale temperature, the hydrostatic pressure law, and the Table 8
  molecular-weight ratio between 80 and 86 km) for numpy arrays of geometric altitude.
* :func:`atmosphere_casadi` is a C2-smooth CasADi expression for optimisers: cubic
  splines (``lvctl.core.interp.smooth_table``) of kinetic temperature, molecular-scale
  temperature and ``ln p`` through the exact values on a grid refined near the layer
  boundaries, with density and speed of sound from the gas law. It removes the
  temperature kinks at the layer boundaries (which make ``drho/dh`` jump and can stall
  IPOPT) at a cost of less than :data:`SMOOTH_MAX_DEVIATION_PCT` percent in any
  quantity over 0-86 km.

Above 86 km the 1976 standard is no longer hydrostatic with constant molecular weight.
With ``extrapolate=True`` (numpy) and always in the CasADi form, the atmosphere is
continued isothermally and hydrostatically from 86 km: an approximation, good enough for
the dynamic pressure of an ascent (a few per cent of a pascal-level value at 100 km).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from lvctl.errors import InputError

__all__ = [
    "AtmosphereState",
    "us76",
    "atmosphere_casadi",
    "atmosphere_function",
    "SMOOTH_MAX_DEVIATION_PCT",
    "H_MIN_M",
    "H_MAX_M",
]

# --- constants of the standard (U.S. Standard Atmosphere 1976, Tables 2-4, 8) ---
G0 = 9.80665  # m/s^2, standard gravity (also the geopotential metre's g)
R_EARTH = 6_356_766.0  # m, effective Earth radius r0
R_STAR = 8314.32  # J/(kmol K), universal gas constant as adopted by the standard
M0 = 28.9644  # kg/kmol, sea-level mean molecular weight
GAMMA = 1.40
R_AIR = R_STAR / M0  # J/(kg K)
T0 = 288.15  # K
P0 = 101_325.0  # Pa
# Layer base geopotential heights (m') and molecular-scale temperature gradients (K/m')
_HB = np.array([0.0, 11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0])
_LB = np.array([-6.5, 0.0, 1.0, 2.8, 0.0, -2.8, -2.0]) * 1e-3
_H_TOP = 84_852.0  # m', geopotential height of 86 km geometric
# Table 8: M/M0 at 80.0, 80.5, ..., 86.0 km geometric
_RATIO_Z = np.arange(80_000.0, 86_000.0 + 1.0, 500.0)
_RATIO = np.array(
    [
        1.000000, 0.999996, 0.999989, 0.999971, 0.999941, 0.999909, 0.999870,
        0.999829, 0.999786, 0.999741, 0.999694, 0.999641, 0.999579,
    ]
)

H_MIN_M = -5_000.0  # geometric; the standard starts at -5 km geopotential (-4.996 km)
H_MAX_M = 86_000.0


def _layer_bases() -> tuple[np.ndarray, np.ndarray]:
    tb = np.empty_like(_HB)
    pb = np.empty_like(_HB)
    tb[0], pb[0] = T0, P0
    for i in range(1, _HB.size):
        dh = _HB[i] - _HB[i - 1]
        tb[i] = tb[i - 1] + _LB[i - 1] * dh
        if _LB[i - 1] == 0.0:
            pb[i] = pb[i - 1] * np.exp(-G0 * M0 * dh / (R_STAR * tb[i - 1]))
        else:
            pb[i] = pb[i - 1] * (tb[i - 1] / tb[i]) ** (G0 * M0 / (R_STAR * _LB[i - 1]))
    return tb, pb


_TB, _PB = _layer_bases()


@dataclass(frozen=True)
class AtmosphereState:
    """Atmospheric properties at the requested altitudes.

    Attributes
    ----------
    h_m : array or casadi expression
        Geometric altitude.
    T_K : array or casadi expression
        Kinetic temperature.
    p_Pa : array or casadi expression
        Pressure.
    rho_kg_m3 : array or casadi expression
        Density.
    a_m_s : array or casadi expression
        Speed of sound.
    """

    h_m: Any
    T_K: Any
    p_Pa: Any
    rho_kg_m3: Any
    a_m_s: Any


def _geopotential(h_m: np.ndarray) -> np.ndarray:
    return R_EARTH * h_m / (R_EARTH + h_m)


def _exact(h_m: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Kinetic T, molecular-scale T_M and p; isothermal continuation above 86 km."""
    hg = _geopotential(np.minimum(h_m, H_MAX_M))
    i = np.clip(np.searchsorted(_HB, hg, side="right") - 1, 0, _HB.size - 1)
    lb, tb, pb, hb = _LB[i], _TB[i], _PB[i], _HB[i]
    tm = tb + lb * (hg - hb)
    expo = G0 * M0 / (R_STAR * np.where(lb == 0.0, 1.0, lb))
    with np.errstate(divide="ignore", invalid="ignore"):
        p_grad = pb * (tb / tm) ** expo
    p_iso = pb * np.exp(-G0 * M0 * (hg - hb) / (R_STAR * tb))
    p = np.where(lb == 0.0, p_iso, p_grad)
    ratio = np.interp(np.minimum(h_m, H_MAX_M), _RATIO_Z, _RATIO, left=1.0, right=_RATIO[-1])
    above = h_m > H_MAX_M
    if np.any(above):
        dh = _geopotential(h_m[above]) - _H_TOP
        p[above] = p[above] * np.exp(-G0 * M0 * dh / (R_STAR * tm[above]))
    return tm * ratio, tm, p


def us76(h_m: np.ndarray | float, *, extrapolate: bool = False) -> AtmosphereState:
    """Evaluate the U.S. Standard Atmosphere 1976 at geometric altitudes.

    Parameters
    ----------
    h_m : array_like
        Geometric altitude above mean sea level, any shape, from -5 km to 86 km.
    extrapolate : bool
        Above 86 km continue isothermally (T = 186.87 K) and hydrostatically instead
        of raising. This is an approximation, not the standard's upper atmosphere.

    Returns
    -------
    AtmosphereState
        Arrays of the shape of ``h_m``.

    Raises
    ------
    lvctl.InputError
        For non-finite altitudes, altitudes below -5 km, or above 86 km without
        ``extrapolate``.

    References
    ----------
    U.S. Standard Atmosphere, 1976, NOAA-S/T 76-1562 (NASA TM-X-74335), eq. 18, 23,
    33a-b, 42, 50 and Tables 2-4, 8.
    """
    h = np.asarray(h_m, dtype=float)
    flat = np.atleast_1d(h).ravel()
    bad = np.flatnonzero(~np.isfinite(flat))
    if bad.size:
        raise InputError(f"altitude h_m[{bad[0]}] = {flat[bad[0]]!r} is not finite")
    low = np.flatnonzero(flat < H_MIN_M)
    if low.size:
        raise InputError(
            f"altitude h_m[{low[0]}] = {flat[low[0]]!r} m is below the standard's -5000 m"
        )
    if not extrapolate:
        high = np.flatnonzero(flat > H_MAX_M)
        if high.size:
            raise InputError(
                f"altitude h_m[{high[0]}] = {flat[high[0]]!r} m is above 86000 m, where the "
                "1976 standard's hydrostatic part ends; pass extrapolate=True for an "
                "isothermal continuation"
            )
    t, tm, p = _exact(flat)
    rho = p * M0 / (R_STAR * tm)
    a = np.sqrt(GAMMA * R_STAR * tm / M0)
    shape = h.shape
    return AtmosphereState(
        h_m=h,
        T_K=t.reshape(shape),
        p_Pa=p.reshape(shape),
        rho_kg_m3=rho.reshape(shape),
        a_m_s=a.reshape(shape),
    )


# --- smooth CasADi form -------------------------------------------------------------
# Layer boundaries in geometric altitude, plus 80 km where M/M0 starts to vary.
_Z_KINKS = np.concatenate([R_EARTH * _HB[1:] / (R_EARTH - _HB[1:]), [80_000.0, H_MAX_M]])
_GRID_TOP_M = 130_000.0
#: Largest deviation (percent) of :func:`atmosphere_casadi` from :func:`us76` over 0-86 km
#: in T, p, rho or a, measured every 5 m (tests/unit/test_atmosphere.py re-measures it).
SMOOTH_MAX_DEVIATION_PCT = 0.01


def _smooth_grid() -> np.ndarray:
    """Fitting grid: 2 km spacing, refined to 25 m within 900 m of each layer boundary."""
    base = np.arange(-5_000.0, _GRID_TOP_M + 1.0, 2_000.0)
    offsets = np.array([25.0, 75.0, 150.0, 250.0, 400.0, 600.0, 900.0])
    near = (_Z_KINKS[:, None] + np.concatenate([-offsets, [0.0], offsets])[None, :]).ravel()
    # base points inside a refined cluster's reach would crowd it: keep the grid graded
    far = np.min(np.abs(base[:, None] - _Z_KINKS[None, :]), axis=1) >= 1_300.0
    return np.unique(np.concatenate([base[far], near]))


@functools.lru_cache(maxsize=1)
def atmosphere_function() -> ca.Function:
    """Return the compiled-once CasADi function ``h_m -> [T_K, p_Pa, rho_kg_m3, a_m_s]``.

    Returns
    -------
    casadi.Function
        Scalar input ``"h_m"``; outputs ``"T_K"``, ``"p_Pa"``, ``"rho_kg_m3"``,
        ``"a_m_s"``. C2 in ``h_m`` everywhere (linear continuation of the splines of
        ``T``, ``T_M`` and ``ln p`` outside -5 ... 130 km).

    References
    ----------
    U.S. Standard Atmosphere, 1976, NOAA-S/T 76-1562 (the data fitted).
    """
    from lvctl.core.interp import smooth_table

    z = _smooth_grid()
    t, tm, p = _exact(z)
    table = smooth_table(
        "us76_table", z, np.column_stack([t, tm, np.log(p)]), bc="natural", extrapolate="linear"
    )
    h = ca.SX.sym("h_m")
    v = table(h)
    temp, temp_m, p_pa = v[0], v[1], ca.exp(v[2])
    rho = p_pa * M0 / (R_STAR * temp_m)
    a = ca.sqrt(GAMMA * R_STAR * temp_m / M0)
    return ca.Function(
        "us76_smooth",
        [h],
        [temp, p_pa, rho, a],
        ["h_m"],
        ["T_K", "p_Pa", "rho_kg_m3", "a_m_s"],
    )


def atmosphere_casadi(h_m: Any) -> AtmosphereState:
    """Smooth (C2) U.S. Standard Atmosphere 1976 as CasADi expressions.

    Parameters
    ----------
    h_m : casadi.SX, casadi.MX, float or 1 x N row
        Geometric altitude. Scalars (or ``1 x N`` rows, evaluated column-wise).

    Returns
    -------
    AtmosphereState
        Fields are CasADi expressions (or ``DM`` for numeric input) of ``h_m``.

    Notes
    -----
    Deviation from :func:`us76` is below :data:`SMOOTH_MAX_DEVIATION_PCT` percent in
    temperature, pressure, density and speed of sound over 0-86 km. Above 86 km it
    follows the isothermal continuation; far outside -5 ... 130 km it is a linear
    continuation of the splines (``ln p`` linear: an exponential atmosphere).

    References
    ----------
    U.S. Standard Atmosphere, 1976, NOAA-S/T 76-1562.
    """
    t, p, rho, a = atmosphere_function()(h_m)
    return AtmosphereState(h_m=h_m, T_K=t, p_Pa=p, rho_kg_m3=rho, a_m_s=a)
