"""Planar point-mass ascent over a spherical, optionally rotating Earth (CasADi).

States ``x = [h_m, s_m, V_m_s, gamma_rad, m_kg]``: altitude, downrange (ground arc
length), Earth-relative speed, Earth-relative flight-path angle from the local
horizontal, mass. Control: pitch attitude ``theta_rad`` from the local horizontal.
Propulsion input ``prop = [thrust_vac_N, thrust_sl_N, mass_flow_kg_s, lock]`` (throttle
applied; ``lock = 1`` holds ``gamma`` fixed, the vertical rise on the pad and tower).
Wind input ``w_m_s``: horizontal in-plane wind, positive when the air moves **uprange**
(a headwind), the sign convention of :mod:`lvctl.env.wind`.

Forces. Thrust ``T = T_vac - (T_vac - T_sl) p / p_sl`` along the body axis; axial
force ``q S C_A`` against it; normal force ``q S C_N_alpha alpha`` along the body normal
``(-sin theta, cos theta)``. The angle of attack is taken exactly from the air-relative
velocity ``v_a = (V cos gamma + w, V sin gamma)`` (downrange, up):
``alpha = theta - gamma_a`` with ``gamma_a = atan2(V sin gamma, V cos gamma + w)``, and
``alpha_w = gamma - gamma_a`` (so that ``alpha = theta - gamma + alpha_w``, and the zero-lift
turn is ``theta = gamma - alpha_w``, Mori (1999) eq. 17). A headwind gives ``alpha_w > 0``.

Rotation (approximation stated). The trajectory lies in the vertical plane of the
launch azimuth, i.e. on the great circle through the launch site. Coriolis and
centrifugal accelerations are projected on that plane and evaluated at the local
latitude of the great circle at downrange ``s`` (exact for the in-plane components:
by Clairaut's relation ``cos(lat) sin(azimuth)`` is constant along a great circle); their
out-of-plane components, which a real vehicle cancels with a little yaw steering, are
neglected. The inertial velocity adds ``Omega x r`` (in-plane and cross-plane parts),
which is what the orbit outputs (perigee, apogee) use.

References
----------
Mori, H. (1999), section 3, eq. 17 (zero-lift turn). Vinh, N. X., Busemann, A. and
Culp, R. D., *Hypersonic and Planetary Entry Flight Mechanics* (1980), ch. 2 (point-mass
equations over a rotating spherical Earth).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from lvctl.errors import InputError
from lvctl.models.ascent_core import (
    CONSTANT_NAMES,
    P_SL_PA,
    AscentFunctions,
    atmosphere_bspline,
)
from lvctl.core.tables import HermiteTable, hermite_table

__all__ = [
    "Planet",
    "EARTH",
    "AscentModel",
    "ascent_model",
    "wind_function",
    "wind_table",
    "AscentFunctions",
    "CONSTANT_NAMES",
    "atmosphere_bspline",
    "STATE_NAMES",
    "OUTPUT_NAMES",
    "P_SL_PA",
]

STATE_NAMES = ("h_m", "s_m", "V_m_s", "gamma_rad", "m_kg")
OUTPUT_NAMES = (
    "q_Pa",
    "mach",
    "alpha_rad",
    "alpha_w_rad",
    "q_alpha_Pa_rad",
    "axial_accel_m_s2",
    "gamma_air_rad",
    "airspeed_m_s",
    "thrust_N",
)


@dataclass(frozen=True)
class Planet:
    """Spherical planet constants (WGS-84 values for the Earth by default).

    Attributes
    ----------
    mu_m3_s2 : float
        Gravitational parameter.
    radius_m : float
        Radius of the sphere.
    omega_rad_s : float
        Rotation rate (0 for a non-rotating Earth).
    """

    mu_m3_s2: float = 3.986004418e14
    radius_m: float = 6_378_137.0
    omega_rad_s: float = 7.2921159e-5


EARTH = Planet()


def wind_table(altitude_m=None, wind_m_s=None, *, name: str = "wind") -> HermiteTable:
    """The in-plane wind profile as a :class:`~lvctl.core.tables.HermiteTable`.

    Parameters
    ----------
    altitude_m, wind_m_s : array_like, optional
        Profile (altitude strictly increasing; wind positive uprange, a headwind).
        Interpolated by a shape-preserving cubic (pchip), held constant outside.
        None: calm (a two-row table of zeros).
    name : str
        Table name.

    Returns
    -------
    HermiteTable
    """
    if altitude_m is None:
        return hermite_table(name, [0.0, 1.0], [0.0, 0.0], method="pchip")
    return hermite_table(name, altitude_m, wind_m_s, method="pchip")


def wind_function(altitude_m=None, wind_m_s=None, *, name: str = "wind") -> ca.Function:
    """Smooth in-plane wind ``w(h)`` as a CasADi function (zero without a profile).

    Parameters
    ----------
    altitude_m, wind_m_s : array_like, optional
        Profile (altitude strictly increasing; wind positive uprange, a headwind).
        Interpolated by a shape-preserving cubic (pchip), held constant outside.
    name : str
        Function name.

    Returns
    -------
    casadi.Function
        ``h_m -> w_m_s``.
    """
    tab = wind_table(altitude_m, wind_m_s, name=name + "_table")
    h = ca.MX.sym("h_m")
    return ca.Function(name, [h], [tab.function()(h)], ["h_m"], ["w_m_s"])


@dataclass(frozen=True, eq=False)
class AscentModel:
    """CasADi functions of the planar ascent (one copy, used by optimiser and simulator).

    Attributes
    ----------
    dynamics : casadi.Function
        ``(x[5], theta, prop[4], w) -> xdot[5]`` with ``w`` the in-plane wind.
    outputs : casadi.Function
        ``(x, theta, prop, w) -> y`` with ``y`` ordered as :data:`OUTPUT_NAMES`.
    gamma_air : casadi.Function
        ``(x, w) -> gamma_a``: the zero-lift attitude ``gamma - alpha_w``.
    orbit : casadi.Function
        ``x -> [r_m, v_inertial_m_s, energy_J_kg, h2_m4_s2, perigee_m, apogee_m]``
        (altitudes of perigee and apogee above the sphere).
    wind : casadi.Function
        ``h_m -> w_m_s``.
    planet : Planet
        Constants used.
    latitude_rad, azimuth_rad : float
        Launch latitude and azimuth (clockwise from north).
    reference_area_m2 : float
        Aerodynamic reference area.
    atmosphere : str
        ``"bspline"`` or ``"smooth"`` (:func:`ascent_model`).
    constants : ndarray
        The scalar run-time inputs, ordered as :data:`CONSTANT_NAMES`.
    wind_table : HermiteTable or casadi.Function
        The wind profile (a fixed function when one was given).
    aero_table : HermiteTable
        ``[C_A, C_N_alpha]`` versus Mach.
    """

    dynamics: ca.Function
    outputs: ca.Function
    gamma_air: ca.Function
    orbit: ca.Function
    wind: ca.Function
    planet: Planet
    latitude_rad: float
    azimuth_rad: float
    reference_area_m2: float
    atmosphere: str = "bspline"
    constants: np.ndarray | None = None
    wind_table: HermiteTable | ca.Function | None = None
    aero_table: HermiteTable | None = None
    _maps: dict = field(default_factory=dict, repr=False, compare=False)

    @classmethod
    def build(cls, *, atmosphere, constants, wind_table, aero_table, planet, latitude_rad,
              azimuth_rad) -> AscentModel:
        """Bind the run-time inputs into numeric functions (see :func:`ascent_model`)."""
        fixed = isinstance(wind_table, ca.Function)
        fn = AscentFunctions(atmosphere, ca.DM(constants),
                             wind_table if fixed else tuple(ca.DM(v) for v in
                                                            wind_table.inputs()),
                             tuple(ca.DM(v) for v in aero_table.inputs()))
        x = ca.MX.sym("x", 5)
        theta = ca.MX.sym("theta")
        prop = ca.MX.sym("prop", 4)
        w = ca.MX.sym("w")
        h = ca.MX.sym("h_m")
        args, names = [x, theta, prop, w], ["x", "theta", "prop", "w"]
        dyn = ca.Function("ascent_dynamics", args, [fn.dynamics(*args)], names, ["xdot"])
        outs = ca.Function("ascent_outputs", args, [fn.outputs(*args)], names, ["y"])
        orbit = ca.Function("ascent_orbit", [x], [fn.orbit(x)], ["x"], ["orbit"])
        wind = ca.Function("wind", [h], [fn.wind(h)], ["h_m"], ["w_m_s"])
        return cls(dynamics=dyn, outputs=outs, gamma_air=fn.gamma_air, orbit=orbit, wind=wind,
                   planet=planet, latitude_rad=latitude_rad, azimuth_rad=azimuth_rad,
                   reference_area_m2=float(constants[0]), atmosphere=atmosphere,
                   constants=np.asarray(constants, dtype=float), wind_table=wind_table,
                   aero_table=aero_table)

    @property
    def radius_m(self) -> float:
        """Planet radius."""
        return self.planet.radius_m

    @property
    def mu_m3_s2(self) -> float:
        """Gravitational parameter."""
        return self.planet.mu_m3_s2

    def rhs(self, x, theta, prop):
        """Dynamics with the model's wind profile composed: ``xdot(x, theta, prop)``."""
        return self.dynamics(x, theta, prop, self.wind(x[0]))

    def out(self, x, theta, prop):
        """Outputs with the model's wind profile composed."""
        return self.outputs(x, theta, prop, self.wind(x[0]))

    def evaluate_outputs(self, x: np.ndarray, theta: np.ndarray,
                         prop: np.ndarray) -> dict[str, np.ndarray]:
        """Outputs along a trajectory (numpy, columns = samples).

        Parameters
        ----------
        x : ndarray, shape (5, n)
            States.
        theta : ndarray, shape (n,)
            Pitch attitude.
        prop : ndarray, shape (4, n)
            Propulsion inputs.

        Returns
        -------
        dict of str to ndarray
            Keyed by :data:`OUTPUT_NAMES`.
        """
        x = np.atleast_2d(np.asarray(x, dtype=float))
        n = x.shape[1]
        if n not in self._maps:
            if len(self._maps) > 32:
                self._maps.clear()
            self._maps[n] = (self.wind.map(n), self.outputs.map(n))
        wind_n, out_n = self._maps[n]
        w = np.asarray(wind_n(x[0:1, :])).reshape(1, n)
        y = np.asarray(out_n(x, np.reshape(theta, (1, n)), np.reshape(prop, (4, n)), w))
        return {k: y[i] for i, k in enumerate(OUTPUT_NAMES)}


def ascent_model(
    vehicle,
    *,
    wind=None,
    planet: Planet = EARTH,
    rotating: bool = True,
    latitude_rad: float | None = None,
    azimuth_rad: float | None = None,
    atmosphere: str = "bspline",
) -> AscentModel:
    """Build the ascent model's CasADi functions for a vehicle.

    Parameters
    ----------
    vehicle : lvctl.vehicle.Vehicle
        Supplies the reference area, the Mach tables of ``C_A`` and ``C_N_alpha``
        (smooth pchip interpolants, constant beyond the table) and, when not given,
        the launch latitude and azimuth from ``vehicle.mission``.
    wind : lvctl.env.wind.WindProfile or tuple of (altitude_m, wind_m_s), optional
        Mean in-plane wind, positive uprange (headwind). None: calm.
    planet : Planet
        Gravity and radius (spherical Earth).
    rotating : bool
        Include Earth rotation (Coriolis, centrifugal, inertial velocity).
    latitude_rad, azimuth_rad : float, optional
        Launch latitude and azimuth (clockwise from north); default from the mission,
        else equator and due east.
    atmosphere : {"bspline", "smooth"}
        US76 as :func:`atmosphere_bspline` (fast, default) or as
        :func:`lvctl.env.atmosphere.atmosphere_function` (``if_else`` spline chain).

    Returns
    -------
    AscentModel
        Its tables and constants are run-time inputs of one set of functions
        (:attr:`AscentModel.constants`, ``wind_table``, ``aero_table``): the compiled
        optimiser kernels do not change with the vehicle or the wind.

    References
    ----------
    Mori, H. (1999), section 3, eq. 17. Vinh et al. (1980), ch. 2.
    """
    mission = vehicle.mission
    lat0 = latitude_rad if latitude_rad is not None else (
        mission.launch_latitude_rad if mission is not None else 0.0)
    az0 = azimuth_rad if azimuth_rad is not None else (
        mission.launch_azimuth_rad if mission is not None else 0.5 * np.pi)
    omega = planet.omega_rad_s if rotating else 0.0
    planet_used = Planet(planet.mu_m3_s2, planet.radius_m, omega)
    if atmosphere not in ("bspline", "smooth"):
        raise InputError(f"atmosphere must be 'bspline' or 'smooth', got {atmosphere!r}")
    cn_alpha, _ = vehicle.aero.totals
    aero = hermite_table(f"{vehicle.name}_aero", np.asarray(vehicle.aero.mach),
                         np.column_stack([vehicle.aero.ca, cn_alpha]), method="pchip")
    S = float(vehicle.geometry.reference_area_m2)
    consts = np.array([S, omega, planet_used.mu_m3_s2, planet_used.radius_m, np.sin(lat0),
                       np.cos(lat0), np.sin(az0), np.cos(az0)])
    wind_tab = _wind_from(wind)
    return AscentModel.build(atmosphere=atmosphere, constants=consts, wind_table=wind_tab,
                             aero_table=aero, planet=planet_used, latitude_rad=float(lat0),
                             azimuth_rad=float(az0))


def _wind_from(wind) -> HermiteTable | ca.Function:
    if wind is None:
        return wind_table()
    if isinstance(wind, ca.Function):
        return wind
    if hasattr(wind, "altitude_m") and hasattr(wind, "wind_m_s"):
        return wind_table(np.asarray(wind.altitude_m), np.asarray(wind.wind_m_s))
    try:
        alt, spd = wind
    except (TypeError, ValueError):
        raise InputError(
            "wind must be a WindProfile, a casadi.Function h -> w or a pair "
            f"(altitude_m, wind_m_s); got {type(wind).__name__}") from None
    return wind_table(np.asarray(alt, dtype=float), np.asarray(spd, dtype=float))
