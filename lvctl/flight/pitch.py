"""The attitude command of a flight and the trajectory it aims at.

A pitch program from ``lvctl optimise-pitch`` (its CSV carries both the program and the
optimised trajectory, with the design mean wind when it was optimised through one), or a
zero-lift command along a vehicle file's ``[nominal]`` trajectory.

References
----------
.. [1] Mori (1999), section 3 and Fig. 4 (the pitch program and its rate command).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lvctl.errors import InputError
from lvctl.io import read_table
from lvctl.models.flight import require_no_negative_speeds

__all__ = ["PitchPlan", "read_pitch_plan", "pitch_plan_from_nominal"]

_KINDS = ("ascent solution",)  # the metadata kind of an lvctl optimise-pitch CSV


@dataclass(frozen=True, eq=False)
class PitchPlan:
    """The attitude command and the trajectory it was optimised for.

    Attributes
    ----------
    t_s : ndarray
        Times of the table (from lift-off).
    theta_rad : ndarray
        Attitude command from the local horizontal (piecewise linear between rows: the
        pitch program's constant rates).
    altitude_m, downrange_m, speed_m_s, gamma_rad, mass_kg : ndarray
        The trajectory the program flies (the optimiser's), the target of the flight.
    t_kick_s : float
        End of the vertical rise (flight-path angle held before it).
    design_wind : tuple of ndarray or None
        ``(altitude_m, wind_m_s)``: the mean wind the program was optimised for.
    path : str
        Source file.
    mach, q_Pa : ndarray or None
        Mach number and dynamic pressure of the trajectory (in its design wind), when the
        file gives them (else from US76 and the speed).
    alpha_rad : ndarray or None
        The trajectory's angle of attack (zero along a zero-lift turn).
    """

    t_s: np.ndarray
    theta_rad: np.ndarray
    altitude_m: np.ndarray
    downrange_m: np.ndarray
    speed_m_s: np.ndarray
    gamma_rad: np.ndarray
    mass_kg: np.ndarray
    t_kick_s: float = 0.0
    design_wind: tuple | None = None
    path: str = ""
    mach: np.ndarray | None = None
    q_Pa: np.ndarray | None = None
    alpha_rad: np.ndarray | None = None

    def theta_cmd(self, t_s) -> np.ndarray:
        """Attitude command at ``t_s`` (vertical before the kick)."""
        t = np.asarray(t_s, dtype=float)
        return np.where(t < self.t_kick_s, 0.5 * np.pi, np.interp(t, self.t_s, self.theta_rad))

    def rate_cmd(self, t_s) -> np.ndarray:
        """Pitch-rate command at ``t_s``: the slope of the attitude command (0 before the kick)."""
        t = np.asarray(t_s, dtype=float)
        j = np.clip(np.searchsorted(self.t_s, t, side="right") - 1, 0, self.t_s.size - 2)
        dt = self.t_s[j + 1] - self.t_s[j]
        r = (self.theta_rad[j + 1] - self.theta_rad[j]) / dt
        inside = (t >= max(self.t_kick_s, float(self.t_s[0]))) & (t < self.t_s[-1])
        return np.where(inside, r, 0.0)

    def state_at(self, t_s: float) -> dict[str, float]:
        """The trajectory's altitude, downrange, speed, flight-path angle and mass at ``t_s``."""
        return {k: float(np.interp(t_s, self.t_s, getattr(self, k)))
                for k in ("altitude_m", "downrange_m", "speed_m_s", "gamma_rad", "mass_kg")}


def read_pitch_plan(path) -> PitchPlan:
    """Read the pitch program and its trajectory from an ``lvctl optimise-pitch`` CSV.

    Parameters
    ----------
    path : path-like
        Columns ``time_s, altitude_m, downrange_m, speed_m_s, gamma_deg, theta_deg,
        mass_kg`` (and ``design_wind_m_s`` when optimised through a wind); metadata
        ``t_kick_s``.

    Returns
    -------
    PitchPlan

    Raises
    ------
    lvctl.InputError
        Missing columns, decreasing time, a bad ``t_kick_s``.
    """
    cols = ("time_s", "altitude_m", "downrange_m", "speed_m_s", "gamma_deg", "theta_deg",
            "mass_kg")
    tab = read_table(path, required=cols, min_rows=2)
    t = np.asarray(tab["time_s"], dtype=float)
    if np.any(np.diff(t) < 0):
        tab.require_increasing("time_s")
    tab.require_range("theta_deg", -180.0, 180.0)
    tab.require_range("gamma_deg", -180.0, 180.0)
    tab.require_range("mass_kg", 0.0, math.inf)
    require_no_negative_speeds(tab)  # as the trajectory reader does; round-off clipped below
    kind = tab.meta.get("kind")
    if kind is not None and kind not in _KINDS:
        raise InputError(f"{path}: metadata kind = {kind!r} is not a pitch program (an lvctl "
                         f"optimise-pitch CSV says kind: {_KINDS[0]})")
    keep = np.append(np.diff(t) > 1e-9, True)  # a repeated time (a joint) keeps the later row
    raw = tab.meta.get("t_kick_s", "0")
    try:
        t_kick = float(raw)
    except ValueError:
        raise InputError(f"{path}: metadata t_kick_s = {raw!r} is not a number") from None
    if not math.isfinite(t_kick) or t_kick < 0:
        raise InputError(f"{path}: metadata t_kick_s = {raw!r} must be a time >= 0")
    wind = None
    if "design_wind_m_s" in tab:
        h = np.asarray(tab["altitude_m"], dtype=float)
        up = np.append(True, np.diff(np.maximum.accumulate(h)) > 1e-6)
        if up.sum() >= 2:
            wind = (h[up], np.asarray(tab["design_wind_m_s"], dtype=float)[up])
    return PitchPlan(
        t_s=t[keep], theta_rad=np.radians(tab["theta_deg"][keep]),
        altitude_m=tab["altitude_m"][keep], downrange_m=tab["downrange_m"][keep],
        speed_m_s=np.maximum(tab["speed_m_s"][keep], 0.0),
        gamma_rad=np.radians(tab["gamma_deg"][keep]), mass_kg=tab["mass_kg"][keep],
        t_kick_s=t_kick, design_wind=wind, path=str(path),
        mach=np.maximum(tab["mach"][keep], 0.0) if "mach" in tab else None,
        q_Pa=np.maximum(tab["q_Pa"][keep], 0.0) if "q_Pa" in tab else None,
        alpha_rad=np.radians(tab["alpha_deg"][keep]) if "alpha_deg" in tab else None)


def pitch_plan_from_nominal(vehicle) -> PitchPlan:
    """A zero-lift attitude command (``theta_c = gamma``) along the vehicle's ``[nominal]``.

    For analyses at flight times that need a flight but no optimised program (time-domain
    margins of a vehicle file without one): the nominal trajectory flown in calm air.

    Parameters
    ----------
    vehicle : lvctl.vehicle.Vehicle
        With a ``[nominal]`` trajectory that gives ``gamma_rad``.

    Returns
    -------
    PitchPlan

    Raises
    ------
    lvctl.InputError
        The vehicle has no nominal trajectory, or it has no flight-path angle.
    """
    nom = vehicle.nominal
    if nom is None or nom.gamma_rad is None:
        raise InputError(f"vehicle {vehicle.name!r} has no [nominal] trajectory with "
                         "gamma_rad: give --pitch (lvctl optimise-pitch writes one)")
    t = np.asarray(nom.t_s, dtype=float)
    g = np.asarray(nom.gamma_rad, dtype=float)
    mass = np.array([vehicle.at(float(x)).mass_kg for x in t])
    return PitchPlan(t_s=t, theta_rad=g, altitude_m=np.asarray(nom.altitude_m, dtype=float),
                     downrange_m=np.full(t.size, np.nan),
                     speed_m_s=np.asarray(nom.speed_m_s, dtype=float), gamma_rad=g,
                     mass_kg=mass, t_kick_s=float(t[0]), path=f"{vehicle.name} [nominal]",
                     mach=None if nom.mach is None else np.asarray(nom.mach, dtype=float),
                     q_Pa=None if nom.q_Pa is None else np.asarray(nom.q_Pa, dtype=float))
