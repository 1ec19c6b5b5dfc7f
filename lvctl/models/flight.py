"""Flight conditions along a trajectory: speed, dynamic pressure, Mach, pressure.

Any trajectory lvctl produces or reads can be given: the vehicle's ``[nominal]``
table (the default), an ``AscentSolution`` from :mod:`lvctl.trajectory`, or any
object with arrays ``t_s``, ``altitude_m`` and ``speed_m_s`` (``mach`` and ``q_Pa``
are recomputed from the US Standard Atmosphere 1976 when absent).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from lvctl.errors import InputError
from lvctl.io import read_table
from lvctl.vehicle import NominalTrajectory
from lvctl.vehicle.mission import ALTITUDE_RANGE_M

__all__ = ["FlightConditions", "flight_conditions", "TrajectoryTable", "read_trajectory",
           "with_trajectory", "read_design_wind", "require_powered_flight"]


@dataclass(frozen=True, eq=False)
class FlightConditions:
    """Flight conditions at time slices (arrays over slices).

    Attributes
    ----------
    t_s, altitude_m, speed_m_s, mach, q_Pa, pressure_Pa : ndarray
        Flight time, altitude, speed (air-relative), Mach number, dynamic
        pressure and ambient pressure.
    gamma_rad : ndarray
        Flight-path angle (nan when the trajectory does not give it).
    """

    t_s: np.ndarray
    altitude_m: np.ndarray
    speed_m_s: np.ndarray
    mach: np.ndarray
    q_Pa: np.ndarray
    pressure_Pa: np.ndarray
    gamma_rad: np.ndarray


def flight_conditions(vehicle, trajectory, t_s) -> FlightConditions:
    """Interpolate a trajectory at flight times ``t_s``.

    Parameters
    ----------
    vehicle : lvctl.Vehicle
        Supplies the nominal trajectory when ``trajectory`` is None.
    trajectory : object or None
        Has arrays ``t_s``, ``altitude_m``, ``speed_m_s`` and optionally ``mach``,
        ``q_Pa``, ``gamma_rad`` (a vehicle's ``NominalTrajectory``, an
        ``AscentSolution``, ...).
    t_s : array_like
        Flight times, inside the trajectory's span.

    Returns
    -------
    FlightConditions

    Raises
    ------
    InputError
        No trajectory at all, or times outside it.
    """
    from lvctl.env.atmosphere import us76

    traj = trajectory if trajectory is not None else vehicle.nominal
    if traj is None:
        raise InputError(
            f"vehicle {vehicle.name!r} has no [nominal] trajectory; pass trajectory= "
            "(e.g. an AscentSolution from lvctl optimise-pitch)"
        )
    tt = np.asarray(traj.t_s, dtype=float)
    t = np.atleast_1d(np.asarray(t_s, dtype=float))
    if not np.all(np.isfinite(t)):
        raise InputError(f"flight times must be finite, got {t.tolist()[:5]}")
    lo, hi = tt[0], tt[-1]
    bad = np.flatnonzero((t < lo - 1e-9) | (t > hi + 1e-9))
    if bad.size:
        raise InputError(
            f"flight time t_s = {float(t[bad[0]])!r} is outside the trajectory [{lo}, {hi}] s"
        )
    h = np.interp(t, tt, np.asarray(traj.altitude_m, dtype=float))
    v = np.interp(t, tt, np.asarray(traj.speed_m_s, dtype=float))
    atm = us76(np.clip(h, -4999.0, 86000.0))
    mach_tab = getattr(traj, "mach", None)
    q_tab = getattr(traj, "q_Pa", None)
    mach = np.interp(t, tt, np.asarray(mach_tab)) if mach_tab is not None else v / atm.a_m_s
    q = np.interp(t, tt, np.asarray(q_tab)) if q_tab is not None else 0.5 * atm.rho_kg_m3 * v**2
    g_tab = getattr(traj, "gamma_rad", None)
    gamma = np.interp(t, tt, np.asarray(g_tab)) if g_tab is not None else np.full_like(t, np.nan)
    return FlightConditions(
        t_s=t, altitude_m=h, speed_m_s=v, mach=mach, q_Pa=q,
        pressure_Pa=np.where(h > 86000.0, 0.0, atm.p_Pa), gamma_rad=gamma,
    )


@dataclass(frozen=True, eq=False)
class TrajectoryTable:
    """A trajectory read from CSV (e.g. written by ``lvctl optimise-pitch``)."""

    t_s: np.ndarray
    altitude_m: np.ndarray
    speed_m_s: np.ndarray
    gamma_rad: np.ndarray | None = None
    mach: np.ndarray | None = None
    q_Pa: np.ndarray | None = None
    path: str = ""


def require_no_negative_speeds(tab) -> None:
    """Refuse a negative speed, Mach number or dynamic pressure in a table (file, row, value).

    Round-off of a solver's output (a speed of -1e-22 m/s at the pad) is let through, to be
    clipped by the reader; anything more is refused.
    """
    for name in ("speed_m_s", "mach", "q_Pa"):
        if name in tab:
            v = np.asarray(tab[name], dtype=float)
            tab.require_range(name, -1e-6 * max(1.0, float(np.max(np.abs(v)))), math.inf)


def read_trajectory(path) -> TrajectoryTable:
    """Read a trajectory CSV: ``time_s, altitude_m, speed_m_s`` (+ gamma_deg, mach, q_Pa).

    Rows with zero speed (on the pad) are dropped; a repeated time is a phase joint
    (``optimise-pitch`` writes both sides of a staging) and keeps the later row,
    wherever it lies (a duplicated last row included). Time may repeat but never
    decrease.

    Parameters
    ----------
    path : str or os.PathLike
        Trajectory CSV (for example the output of ``lvctl optimise-pitch``).

    Raises
    ------
    InputError
        Missing columns, non-numeric cells, decreasing time, values out of range, fewer
        than two moving rows (file, column and line).
    """
    tab = read_table(path, required=("time_s", "altitude_m", "speed_m_s"), min_rows=2)
    t = tab["time_s"]
    if np.any(np.diff(t) < 0):
        tab.require_increasing("time_s")
    require_no_negative_speeds(tab)
    tab.require_range("speed_m_s", -math.inf, 2.0e4)
    tab.require_range("altitude_m", *ALTITUDE_RANGE_M)
    if "mach" in tab:
        tab.require_range("mach", -math.inf, 100.0)
    if "gamma_deg" in tab:  # a flight-path angle, in degrees (as the pitch program's reader)
        tab.require_range("gamma_deg", -180.0, 180.0)
    speed = np.maximum(tab["speed_m_s"], 0.0)
    keep = np.append(np.diff(t) > 1e-9, True) & (speed > 1e-3)
    if keep.sum() < 2:
        raise InputError(f"{path}: fewer than two moving rows")

    def opt(name, scale=1.0):
        if name not in tab:
            return None
        v = tab[name][keep] * scale
        return np.maximum(v, 0.0) if name in ("mach", "q_Pa") else v

    return TrajectoryTable(
        t_s=t[keep], altitude_m=tab["altitude_m"][keep], speed_m_s=speed[keep],
        gamma_rad=opt("gamma_deg", np.pi / 180), mach=opt("mach"), q_Pa=opt("q_Pa"),
        path=str(path),
    )


def require_powered_flight(vehicle, traj, where) -> None:
    """Raise unless the trajectory ``traj`` lies within the vehicle's powered flight.

    Parameters
    ----------
    vehicle : lvctl.vehicle.Vehicle
    traj : object
        With an array ``t_s`` (e.g. :func:`read_trajectory` of a pitch-program CSV).
    where : str
        The trajectory's file, for the message.

    Raises
    ------
    InputError
        The trajectory starts before lift-off or ends after the last burnout.
    """
    t_end = max(float(st.t_burnout_s) for st in vehicle.stages)
    t = [float(x) for x in traj.t_s]
    if t[0] < -1e-9 or t[-1] > t_end + 1e-6 * max(1.0, t_end):
        raise InputError(f"{where}: the trajectory runs {t[0]:g}-{t[-1]:g} s, beyond the "
                         f"powered flight of {vehicle.name}, 0-{t_end:g} s (the last "
                         "burnout)")


def read_design_wind(path):
    """The design mean wind a pitch-program CSV was optimised for, or ``None``.

    ``lvctl optimise-pitch --wind W.csv`` writes the column ``design_wind_m_s`` (the mean
    wind at each row's altitude); a program optimised in calm air has none.

    Parameters
    ----------
    path : str or os.PathLike
        Trajectory CSV written by ``lvctl optimise-pitch``.

    Returns
    -------
    (altitude_m, wind_m_s) or None
        On the climbing rows (altitude strictly increasing), ready for interpolation.

    Raises
    ------
    InputError
        Fewer than two climbing rows, or wind speeds beyond any wind.
    """
    tab = read_table(path, required=("altitude_m",))
    if "design_wind_m_s" not in tab:
        return None
    h = np.asarray(tab["altitude_m"], dtype=float)
    tab.require_range("design_wind_m_s", -200.0, 200.0)
    w = np.asarray(tab["design_wind_m_s"], dtype=float)
    keep = np.append(True, np.diff(np.maximum.accumulate(h)) > 1e-6)
    if keep.sum() < 2:
        raise InputError(f"{path}: column 'design_wind_m_s' needs two rows at increasing "
                         "altitudes")
    return h[keep], w[keep]


def with_trajectory(vehicle, traj):
    """The vehicle with ``traj`` as its ``[nominal]`` trajectory (the one analyses fly).

    Every analysis that flies a vehicle's nominal (schedules, filter design,
    co-design, the sign-off, loads) flies a pitch program from ``lvctl optimise-pitch``
    this way. Mach number and dynamic pressure come from the table when it has them,
    else from the US Standard Atmosphere 1976; the flight-path angle, when absent,
    from the climb rate (``sin gamma = h' / V``).

    Parameters
    ----------
    vehicle : lvctl.vehicle.Vehicle
    traj : TrajectoryTable
        For example :func:`read_trajectory` of an ``optimise-pitch`` CSV.

    Returns
    -------
    lvctl.vehicle.Vehicle
        A copy with ``nominal`` replaced.

    Raises
    ------
    InputError
        The trajectory runs outside the vehicle's powered flight (naming its file).
    """
    require_powered_flight(vehicle, traj, getattr(traj, "path", "") or "trajectory")
    t = np.asarray(traj.t_s, dtype=float)
    fc = flight_conditions(vehicle, traj, t)
    gamma = getattr(traj, "gamma_rad", None)
    if gamma is None:
        climb = np.gradient(np.asarray(traj.altitude_m, dtype=float), t)
        gamma = np.arcsin(np.clip(climb / np.maximum(fc.speed_m_s, 1e-9), -1.0, 1.0))
    nominal = NominalTrajectory(
        t_s=tuple(float(x) for x in t), altitude_m=tuple(float(x) for x in fc.altitude_m),
        speed_m_s=tuple(float(x) for x in fc.speed_m_s),
        gamma_rad=tuple(float(x) for x in np.asarray(gamma, dtype=float)),
        mach=tuple(float(x) for x in fc.mach), q_Pa=tuple(float(x) for x in fc.q_Pa))
    return dataclasses.replace(vehicle, nominal=nominal)
