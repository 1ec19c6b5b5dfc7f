"""Trajectories and autopilots for load studies that the vehicle file does not carry.

* :func:`vertical_rise`: Baron's vertical ascent flown by lvctl's ascent model
  (:func:`lvctl.models.ascent.ascent_model`, :func:`lvctl.trajectory.simulate.fly`).
* :func:`sleeper_autopilot`: Sleeper's attitude-attitude-rate gains and lag filter, the
  default autopilot of ``lvctl loads`` for vehicles without a schedule.

References
----------
.. [1] Baron (1961): vertically rising vehicle. .. [2] Sleeper (1966), p. 14, Fig. 3(a).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lvctl.errors import InputError
from lvctl.trajectory.segments import vehicle_segments

__all__ = ["VerticalRise", "vertical_rise", "sleeper_autopilot", "time_at_altitude"]


@dataclass(frozen=True, eq=False)
class VerticalRise:
    """A vertical ascent: arrays over time (usable as ``trajectory=``).

    Attributes
    ----------
    t_s, altitude_m, speed_m_s, gamma_rad, mach, q_Pa : ndarray
    """

    t_s: np.ndarray
    altitude_m: np.ndarray
    speed_m_s: np.ndarray
    gamma_rad: np.ndarray
    mach: np.ndarray
    q_Pa: np.ndarray


def vertical_rise(vehicle, *, t_end_s: float | None = None, dt_s: float = 0.5,
                  t_start_s: float = 1.0) -> VerticalRise:
    """Fly a vehicle straight up (calm air, non-rotating Earth).

    Parameters
    ----------
    vehicle : lvctl.Vehicle
    t_end_s : float, optional
        End time (default the last burnout).
    dt_s : float
        Output spacing.
    t_start_s : float
        First time kept (the speed must be positive for the perturbation model).

    Returns
    -------
    VerticalRise
    """
    from lvctl.models.ascent import ascent_model
    from lvctl.trajectory.simulate import AttitudePiece, fly

    segs = vehicle_segments(vehicle)
    t_bo = max(s.t_burnout_s for s in vehicle.stages)
    t_end = float(t_bo if t_end_s is None else t_end_s)
    if not (t_start_s < t_end <= t_bo + 1e-9):
        raise InputError(f"t_end_s = {t_end_s!r} must lie in ({t_start_s}, {t_bo}]")
    model = ascent_model(vehicle, rotating=False)
    x0 = [0.0, 0.0, 0.0, 0.5 * math.pi, vehicle.liftoff_mass_kg]
    sim = fly(model, segs, [AttitudePiece(0.0, "vertical")], t_end_s=t_end, x0=x0,
              dt_out_s=dt_s)
    t = sim.t_s
    keep = np.append(np.diff(t) > 1e-9, True) & (t >= t_start_s - 1e-9)
    return VerticalRise(t_s=t[keep], altitude_m=sim.x[0][keep], speed_m_s=sim.x[2][keep],
                        gamma_rad=sim.x[3][keep], mach=sim.outputs["mach"][keep],
                        q_Pa=sim.outputs["q_Pa"][keep])


def time_at_altitude(trajectory, altitude_m: float) -> float:
    """First time a trajectory reaches an altitude (linear interpolation).

    Parameters
    ----------
    trajectory : object
        With ``t_s`` and ``altitude_m`` arrays (for example ``vehicle.nominal``).
    altitude_m : float
        The altitude.
    """
    h = np.asarray(trajectory.altitude_m, dtype=float)
    t = np.asarray(trajectory.t_s, dtype=float)
    i = np.flatnonzero(h >= altitude_m)
    if i.size == 0 or i[0] == 0:
        raise InputError(f"the trajectory does not climb through {altitude_m} m "
                         f"(spans {h.min():.0f}-{h.max():.0f} m)")
    k = int(i[0])
    return float(t[k - 1] + (altitude_m - h[k - 1]) * (t[k] - t[k - 1]) / (h[k] - h[k - 1]))


def sleeper_autopilot(t_s=None):
    """Sleeper's gains ``a0 = 0.501 - 0.002014 t``, ``a1 = 1.039 - 0.00449 t`` s, and filters.

    Parameters
    ----------
    t_s : array_like, optional
        Times of the gain table (default 0-151 s every second).

    Returns
    -------
    gains : lvctl.autopilot.Gains
    filters : lvctl.signoff.vehicle_loops.FilterSet
        Sleeper's 0.239 Hz forward lag filter.

    References
    ----------
    Sleeper (1966), p. 14 and text near Fig. 10.
    """
    from lvctl.autopilot import Gains
    from lvctl.filters import sleeper_lag_filter
    from lvctl.signoff.vehicle_loops import FilterSet

    t = np.arange(0.0, 152.0) if t_s is None else np.asarray(t_s, dtype=float)
    g = Gains(a0=0.501 - 0.002014 * t, a1_s=1.039 - 0.00449 * t, t_s=t)
    return g, FilterSet(forward=sleeper_lag_filter())
