"""Equivalent mechanical model of lateral slosh in a cylindrical tank.

Used to build the slosh tables of vehicle files from tank geometry, fill level
and axial acceleration.

References
----------
.. [1] Abramson, H. N. (ed.), "The dynamic behavior of liquids in moving
   containers", NASA SP-106 (1966), chapter 6: first antisymmetric mode of a
   flat-bottomed upright circular cylinder, ``xi_1 = 1.8412`` (first zero of J1');
   spherical and spheroidal tanks: the first-mode frequency parameter
   ``omega^2 R / a`` tends to 1 as a spherical tank empties.
.. [2] McIver, P. (1989), "Sloshing frequencies for cylindrical and spherical
   containers filled to an arbitrary depth", J. Fluid Mech. 201: the nearly empty
   sphere's limit ``omega^2 = a / R`` (the liquid as a particle in the bowl).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from lvctl.errors import InputError

__all__ = ["CylinderSlosh", "cylinder_first_mode", "domed_cylinder_first_mode",
           "with_slosh_damping", "XI_1"]

XI_1 = 1.8411837813406593  # first zero of the derivative of the Bessel function J1


@dataclass(frozen=True)
class CylinderSlosh:
    """First slosh mode of a cylindrical tank.

    Attributes
    ----------
    omega_rad_s : ndarray
        ``sqrt(xi a / R tanh(xi h / R))``.
    mass_fraction : ndarray
        Slosh mass over liquid mass, ``2 R tanh(xi h / R) / (xi (xi^2 - 1) h)``.
    height_above_bottom_m : ndarray
        Height of the slosh mass above the tank bottom,
        ``h/2 + h/2 - (2R/xi) tanh(xi h / 2R)`` (centroid plus Abramson's offset).
    """

    omega_rad_s: np.ndarray
    mass_fraction: np.ndarray
    height_above_bottom_m: np.ndarray

    @property
    def freq_hz(self) -> np.ndarray:
        """Slosh frequency in Hz."""
        return self.omega_rad_s / (2 * np.pi)


def cylinder_first_mode(
    radius_m: float, fill_height_m: np.ndarray, axial_accel_m_s2: np.ndarray
) -> CylinderSlosh:
    """First lateral slosh mode of liquid of depth ``h`` in a cylinder of radius ``R``.

    Parameters
    ----------
    radius_m : float
        Tank radius ``R``.
    fill_height_m : array_like
        Liquid depth ``h`` (> 0).
    axial_accel_m_s2 : array_like
        Axial acceleration ``a`` (> 0) that plays the part of gravity.

    Returns
    -------
    CylinderSlosh

    References
    ----------
    Abramson (1966), NASA SP-106, ch. 6, flat-bottomed cylinder, first mode.
    """
    R = float(radius_m)
    h = np.asarray(fill_height_m, dtype=float)
    a = np.asarray(axial_accel_m_s2, dtype=float)
    th = np.tanh(XI_1 * h / R)
    omega = np.sqrt(XI_1 * a / R * th)
    frac = 2 * R * th / (XI_1 * (XI_1**2 - 1) * h)
    height = h - (2 * R / XI_1) * np.tanh(XI_1 * h / (2 * R))
    return CylinderSlosh(omega_rad_s=omega, mass_fraction=frac, height_above_bottom_m=height)


def domed_cylinder_first_mode(
    radius_m: float, fill_height_m: np.ndarray, axial_accel_m_s2: np.ndarray, *,
    bulkhead_ratio: float,
) -> CylinderSlosh:
    """First slosh mode of a cylinder with an ellipsoidal bottom bulkhead.

    The liquid is described by its volume-equivalent depth ``h`` (volume over
    ``pi R^2``). While the free surface is in the cylinder the flat-bottomed
    result at depth ``h`` holds (:func:`cylinder_first_mode`). As the tank empties
    into the bulkhead the flat-bottomed frequency would fall to zero (shallow
    water), but liquid in a bowl does not: it tends to the particle-in-a-bowl
    limit ``omega^2 = a / R_c`` with ``R_c = R / bulkhead_ratio`` the bulkhead's
    radius of curvature at its apex (semi-axes ``R`` and ``b = bulkhead_ratio R``:
    ``R_c = R^2 / b``). The frequency parameter is floored there:

        omega^2 = (a / R) max(xi tanh(xi h / R), R / R_c)

    Mass fraction and height above the apex are the flat-bottomed ones at ``h``.

    Parameters
    ----------
    radius_m : float
        Tank radius ``R``.
    fill_height_m : array_like
        Volume-equivalent liquid depth ``h`` (> 0).
    axial_accel_m_s2 : array_like
        Axial acceleration ``a`` (> 0).
    bulkhead_ratio : float
        Bulkhead height over radius, ``b / R`` in (0, 1] (1: hemispherical,
        ``1/sqrt(2)``: the common ellipsoidal bulkhead).

    Returns
    -------
    CylinderSlosh

    References
    ----------
    Abramson (1966), NASA SP-106, ch. 6 (flat-bottomed cylinder; spherical tank
    frequency parameter tending to 1 when nearly empty); McIver (1989), J. Fluid
    Mech. 201 (sphere, the ``a / R`` limit).
    """
    k = float(bulkhead_ratio)
    if not (np.isfinite(k) and 0.0 < k <= 1.0):
        raise InputError(f"domed_cylinder_first_mode: bulkhead_ratio={bulkhead_ratio!r} must be "
                         "in (0, 1]")
    flat = cylinder_first_mode(radius_m, fill_height_m, axial_accel_m_s2)
    R = float(radius_m)
    a = np.asarray(axial_accel_m_s2, dtype=float)
    lam = np.maximum(flat.omega_rad_s**2 * R / a, k)  # R / R_c = b / R
    return CylinderSlosh(omega_rad_s=np.sqrt(lam * a / R), mass_fraction=flat.mass_fraction,
                         height_above_bottom_m=flat.height_above_bottom_m)


def with_slosh_damping(vehicle, damping: float, *, tanks=None):
    """Copy of ``vehicle`` whose slosh damping ratio is ``damping`` at every time.

    This is how a slosh-damping requirement is analysed: the tanks' baffles must give
    the damping a control design needs, and the design is signed off at that value
    (``lvctl stability --slosh-damping``).

    Parameters
    ----------
    vehicle : lvctl.Vehicle
    damping : float
        Viscous damping ratio of the slosh masses, in ``(0, 1)`` (Sleeper's
        unbaffled Saturn V tanks: 0.005).
    tanks : sequence of str, optional
        Tank names to change (default: every tank).

    Returns
    -------
    lvctl.Vehicle

    Raises
    ------
    lvctl.errors.InputError
        ``damping`` outside ``(0, 1)``, an unknown tank name, or a vehicle without
        slosh masses.

    References
    ----------
    Sleeper (1966), NASA TN D-3631, p. 17 (slosh damping 0.005); Abramson (1966),
    NASA SP-106, chapter 4 (damping of liquid motions, ring baffles).
    """
    d = float(damping)
    if not (math.isfinite(d) and 0.0 < d < 1.0):
        raise InputError(f"slosh damping = {damping!r}: must lie in (0, 1)")
    if not vehicle.slosh:
        raise InputError(f"vehicle {vehicle.name!r} has no slosh masses to damp")
    names = [s.name for s in vehicle.slosh]
    want = names if tanks is None else list(tanks)
    unknown = sorted(set(want) - set(names))
    if unknown:
        raise InputError(f"slosh tanks {unknown} are not in vehicle {vehicle.name!r} "
                         f"(tanks: {names})")
    slosh = tuple(dataclasses.replace(s, damping=(d,) * len(s.t_s)) if s.name in want else s
                  for s in vehicle.slosh)
    return dataclasses.replace(vehicle, slosh=slosh)
