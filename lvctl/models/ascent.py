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

import functools
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from lvctl.env.atmosphere import atmosphere_function, us76
from lvctl.errors import InputError
from lvctl.models.tables import HermiteTable, hermite_eval, hermite_table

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

P_SL_PA = 101_325.0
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
_V_EPS = 1e-6  # m/s airspeed floor along the body axis: removes the 0/0 at lift-off
_V_DEN = 1e-3  # m/s floor of V in 1/V terms (only reached while gamma is locked)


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
    """The in-plane wind profile as a :class:`~lvctl.models.tables.HermiteTable`.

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


def _great_circle(s, radius, sin_lat0, cos_lat0, cos_az0):
    """Sine of latitude and ``cos(lat) cos(az)`` at ground arc ``s`` along the circle."""
    d = s / radius
    sin_lat = sin_lat0 * ca.cos(d) + cos_lat0 * ca.sin(d) * cos_az0
    cos_lat_cos_az = -sin_lat0 * ca.sin(d) + cos_lat0 * ca.cos(d) * cos_az0
    return sin_lat, cos_lat_cos_az


@functools.lru_cache(maxsize=1)
def atmosphere_bspline() -> ca.Function:
    """US Standard Atmosphere 1976 as cubic B-spline interpolants (O(1) per evaluation).

    Same data and knots as :func:`lvctl.env.atmosphere.atmosphere_function` (exact
    values of the standard on its kink-refined grid, isothermal continuation above
    86 km, here extended to 1000 km), interpolated by CasADi ``'bspline'``
    interpolants of ``T_M`` and ``ln p`` instead of an ``if_else`` chain: an evaluation
    and its derivatives cost a few instructions instead of about 6,600, which makes the
    optimiser's Hessian about ten times cheaper. Altitude is clamped to the grid (the
    B-spline returns zero outside it). Deviation from :func:`lvctl.env.atmosphere.us76`
    is checked in ``tests/test_ascent_model.py``.

    Returns
    -------
    casadi.Function
        ``h_m -> [T_K, p_Pa, rho_kg_m3, a_m_s]`` (``T_K`` is the molecular-scale
        temperature, equal to the kinetic one below 80 km).

    References
    ----------
    U.S. Standard Atmosphere, 1976, NOAA-S/T 76-1562.
    """
    from lvctl.env import atmosphere as _atm

    z = _atm._smooth_grid()
    z = np.concatenate([z[z < 129_000.0], np.linspace(130_000.0, 1_000_000.0, 88)])
    st = us76(z, extrapolate=True)
    tm = st.p_Pa * _atm.M0 / (_atm.R_STAR * st.rho_kg_m3)
    f_t = ca.interpolant("us76_tm", "bspline", [z], tm)
    f_p = ca.interpolant("us76_lnp", "bspline", [z], np.log(st.p_Pa))
    h = ca.SX.sym("h_m")
    hc = ca.fmin(ca.fmax(h, z[0]), z[-1])
    temp = f_t(hc)
    p_pa = ca.exp(f_p(hc))
    rho = p_pa * _atm.M0 / (_atm.R_STAR * temp)
    a = ca.sqrt(_atm.GAMMA * _atm.R_STAR * temp / _atm.M0)
    return ca.Function("us76_bspline", [h], [temp, p_pa, rho, a], ["h_m"],
                       ["T_K", "p_Pa", "rho_kg_m3", "a_m_s"])


CONSTANT_NAMES = ("reference_area_m2", "omega_rad_s", "mu_m3_s2", "radius_m", "sin_lat0",
                  "cos_lat0", "sin_az0", "cos_az0")
"""Order of :attr:`AscentModel.constants`, the scalar run-time inputs of the model."""


@functools.lru_cache(maxsize=4)
def _core(atmosphere: str):
    """The model's SX functions with every number of the vehicle as an input.

    ``mach(x, theta, w)``; ``physics(x, theta, prop, w, coef[2], c) -> (xdot, y)`` with
    ``coef = [C_A, C_N_alpha]`` at that Mach number and ``c`` ordered as
    :data:`CONSTANT_NAMES`; ``gamma_air(x, w)``; ``orbit(x, c)``.
    """
    atm = atmosphere_bspline() if atmosphere == "bspline" else atmosphere_function()
    x = ca.SX.sym("x", 5)
    theta = ca.SX.sym("theta_rad")
    prop = ca.SX.sym("prop", 4)
    w = ca.SX.sym("w_m_s")
    coef = ca.SX.sym("coef", 2)
    c = ca.SX.sym("c", len(CONSTANT_NAMES))
    S, omega, mu, R, s_lat0, c_lat0, s_az0, c_az0 = (c[i] for i in range(len(CONSTANT_NAMES)))
    h, s, V, gam, m = x[0], x[1], x[2], x[3], x[4]
    t_vac, t_sl, mdot, lock = prop[0], prop[1], prop[2], prop[3]
    r = R + h
    _, p_pa, rho, a_snd = atm(h)
    # air-relative velocity (downrange, up), with a tiny floor along the body axis
    vx = V * ca.cos(gam) + w + _V_EPS * ca.cos(theta)
    vy = V * ca.sin(gam) + _V_EPS * ca.sin(theta)
    va2 = vx * vx + vy * vy
    va = ca.sqrt(va2)
    mach_f = ca.Function("ascent_mach", [x, theta, w], [va / a_snd])
    gam_a = ca.atan2(vy, vx)
    alpha = ca.atan2(ca.sin(theta) * vx - ca.cos(theta) * vy,
                     ca.cos(theta) * vx + ca.sin(theta) * vy)
    alpha_w = gam - gam_a
    q = 0.5 * rho * va2
    mach = va / a_snd
    c_a, c_na = coef[0], coef[1]
    thrust = t_vac - (t_vac - t_sl) * p_pa / P_SL_PA
    f_ax = thrust - q * S * c_a  # along the body axis
    f_n = q * S * c_na * alpha  # along the body normal (-sin theta, cos theta)
    d = theta - gam
    f_t = f_ax * ca.cos(d) - f_n * ca.sin(d)
    f_g = f_ax * ca.sin(d) + f_n * ca.cos(d)
    g = mu / (r * r)
    v_den = ca.fmax(V, _V_DEN)
    # rotation terms on the great circle (in-plane components)
    c0 = c_lat0 * s_az0  # cos(lat) sin(az), constant along the circle
    sin_lat, clca = _great_circle(s, R, s_lat0, c_lat0, c_az0)
    cos_lat2 = 1.0 - sin_lat * sin_lat
    cen_t = omega**2 * r * (ca.sin(gam) * cos_lat2 - ca.cos(gam) * sin_lat * clca)
    cen_n = omega**2 * r * (ca.cos(gam) * cos_lat2 + ca.sin(gam) * sin_lat * clca)
    cor_n = 2.0 * omega * V * c0
    h_dot = V * ca.sin(gam)
    s_dot = R * V * ca.cos(gam) / r
    v_dot = f_t / m - g * ca.sin(gam) + cen_t
    gam_dot = (f_g / m - (g - V * V / r) * ca.cos(gam) + cor_n + cen_n) / v_den
    gam_dot = (1 - lock) * gam_dot
    xdot = ca.vertcat(h_dot, s_dot, v_dot, gam_dot, -mdot)
    y = ca.vertcat(q, mach, alpha, alpha_w, q * alpha, f_ax / m, gam_a, va, thrust)
    phys = ca.Function("ascent_physics", [x, theta, prop, w, coef, c], [xdot, y],
                       ["x", "theta", "prop", "w", "coef", "c"], ["xdot", "y"])
    xg = ca.SX.sym("x", 5)
    wg = ca.SX.sym("w_m_s")
    gam_air = ca.Function("ascent_gamma_air", [xg, wg],
                          [ca.atan2(xg[2] * ca.sin(xg[3]), xg[2] * ca.cos(xg[3]) + wg)],
                          ["x", "w"], ["gamma_air"])
    # inertial velocity: in-plane (radial, along-track) + cross-plane Omega x r
    v_along = V * ca.cos(gam) + omega * r * c0
    v_cross2 = (omega * r * clca) ** 2  # cos(lat) cos(az) on the circle
    v_rad = V * ca.sin(gam)
    v_i2 = v_rad**2 + v_along**2 + v_cross2
    energy = 0.5 * v_i2 - mu / r
    h2 = r * r * (v_along**2 + v_cross2)
    ecc = ca.sqrt(ca.fmax(1.0 + 2.0 * energy * h2 / mu**2, 0.0))
    sma = -mu / (2.0 * energy)
    orbit = ca.Function("ascent_orbit_p", [x, c],
                        [ca.vertcat(r, ca.sqrt(v_i2), energy, h2,
                                    sma * (1 - ecc) - R, sma * (1 + ecc) - R)],
                        ["x", "c"], ["orbit"])
    return mach_f, phys, gam_air, orbit


class AscentFunctions:
    """The model's expressions for given (numeric or symbolic) run-time inputs.

    Parameters
    ----------
    atmosphere : str
        ``"bspline"`` or ``"smooth"``.
    constants : casadi.DM or casadi.MX
        Ordered as :data:`CONSTANT_NAMES`.
    wind : tuple of three (grid, data, ends) or casadi.Function
        Inputs of :func:`lvctl.models.tables.table_evaluator` (one column), or a fixed
        function ``h -> w``.
    aero : tuple of three
        Inputs of the two-column Mach table ``[C_A, C_N_alpha]``.

    Notes
    -----
    Used with numbers by :class:`AscentModel` and with MX symbols by
    :mod:`lvctl.trajectory.kernels`, so both evaluate one definition.
    """

    def __init__(self, atmosphere, constants, wind, aero):
        self._mach, self._phys, self.gamma_air, self._orbit = _core(atmosphere)
        self.constants = constants
        self._wind = wind
        self._aero = aero
        self.radius_m = constants[CONSTANT_NAMES.index("radius_m")]
        self.mu_m3_s2 = constants[CONSTANT_NAMES.index("mu_m3_s2")]

    def wind(self, h):
        """In-plane wind at altitude ``h``."""
        if isinstance(self._wind, ca.Function):
            return self._wind(h)
        return self._table(h, self._wind, 1)

    def _table(self, x, inputs, k):
        """A table's value at ``x`` (a hook: the optimiser kernels record the intervals)."""
        return hermite_eval(x, *inputs, k=k)

    def _both(self, x, theta, prop, w):
        coef = self._table(self._mach(x, theta, w), self._aero, 2)
        return self._phys(x, theta, prop, w, coef, self.constants)

    def dynamics(self, x, theta, prop, w):
        """``xdot`` for a given wind."""
        return self._both(x, theta, prop, w)[0]

    def outputs(self, x, theta, prop, w):
        """Outputs (:data:`OUTPUT_NAMES`) for a given wind."""
        return self._both(x, theta, prop, w)[1]

    def rhs(self, x, theta, prop):
        """Dynamics with the wind profile composed."""
        return self.dynamics(x, theta, prop, self.wind(x[0]))

    def out(self, x, theta, prop):
        """Outputs with the wind profile composed."""
        return self.outputs(x, theta, prop, self.wind(x[0]))

    def orbit(self, x):
        """Orbit outputs of a state."""
        return self._orbit(x, self.constants)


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
