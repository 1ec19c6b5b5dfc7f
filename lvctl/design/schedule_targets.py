"""Gain-schedule targets recorded with a filter design (a filter file's ``[schedule]``).

``lvctl codesign`` searches the closed-loop frequency ``omega_c(t)`` and damping
``zeta_c(t)`` of the rigid pair at knots; :class:`ScheduleTargets` keeps them and
designs the gain schedule they give (:func:`lvctl.autopilot.design_schedule`).

References
----------
Mori (1999), section 5 and Fig. 6 (gain schedule from the rigid-pair targets).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lvctl.autopilot import design_schedule, rigid_coefficients, target_table
from lvctl.errors import InputError

__all__ = ["ScheduleTargets"]

_LAWS = ("attitude", "drift-minimum", "load-relief")


@dataclass(frozen=True)
class ScheduleTargets:
    """Gain-schedule targets a filter was designed with (the ``[schedule]`` table).

    Attributes
    ----------
    law : {"attitude", "drift-minimum", "load-relief"}
    t_s, omega_c_rad_s, zeta_c : tuple of float
        Target table, linear between the times and constant outside.
    guidance_omega_rad_s : float or None
        Bandwidth of the drift guidance designed with this schedule (the outer loop
        must stay well inside the attitude loop); ``None``: the sign-off default.
    where : str
        Source, for messages.
    """

    law: str
    t_s: tuple
    omega_c_rad_s: tuple
    zeta_c: tuple
    guidance_omega_rad_s: float | None = None
    where: str = "schedule"

    def __post_init__(self):
        if self.law not in _LAWS:
            raise InputError(f"{self.where}.law = {self.law!r}: not one of {list(_LAWS)}")
        n = len(self.t_s)
        for k in ("t_s", "omega_c_rad_s", "zeta_c"):
            v = getattr(self, k)
            if (not isinstance(v, (list, tuple)) or len(v) != n or n == 0 or not all(
                    isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
                    for x in v)):
                raise InputError(f"{self.where}.{k} = {v!r}: need {max(n, 1)} finite numbers "
                                 "(as many as t_s)")
        t = np.asarray(self.t_s, dtype=float)
        if np.any(np.diff(t) <= 0):
            raise InputError(f"{self.where}.t_s = {list(self.t_s)!r} must increase")
        if min(self.omega_c_rad_s) <= 0:
            raise InputError(f"{self.where}.omega_c_rad_s = {list(self.omega_c_rad_s)!r} must be "
                             "> 0")
        if not all(0 < z < 1 for z in self.zeta_c):
            raise InputError(f"{self.where}.zeta_c = {list(self.zeta_c)!r} must lie in (0, 1)")
        if n < 2:
            raise InputError(f"{self.where}.t_s = {list(self.t_s)!r}: one knot; a schedule "
                             "needs at least two (a constant target is --omega-c and "
                             "--zeta-c of lvctl schedule, without a file)")
        g = self.guidance_omega_rad_s
        if g is not None and (isinstance(g, bool) or not isinstance(g, (int, float))
                              or not math.isfinite(g) or g <= 0):
            raise InputError(f"{self.where}.guidance_omega_rad_s = {g!r} must be a finite "
                             "number > 0")
        if g is not None and g >= min(self.omega_c_rad_s):
            raise InputError(f"{self.where}.guidance_omega_rad_s = {g!r} must be below the "
                             f"lowest omega_c_rad_s = {min(self.omega_c_rad_s)!r}: the drift "
                             "guidance is an outer loop and must be slower than the attitude "
                             "loop it steers")

    def omega_rule(self):
        """``omega_c(t)`` for :func:`lvctl.autopilot.design_schedule`."""
        return target_table(self.t_s, self.omega_c_rad_s, name=f"{self.where}.omega_c_rad_s")

    def zeta_rule(self):
        """``zeta_c(t)`` for :func:`lvctl.autopilot.design_schedule`."""
        return target_table(self.t_s, self.zeta_c, name=f"{self.where}.zeta_c")

    def design(self, vehicle, t_s, *, trajectory=None,
               accelerometer_station_m: float | None = None):
        """The gain schedule these targets give on ``vehicle`` at slices ``t_s``.

        The slice designs are kept unfitted: the targets were searched for them
        (a smoothing fit would move the achieved ``omega_c``).

        Parameters
        ----------
        vehicle : lvctl.Vehicle
        t_s : array_like
            Slice times.
        trajectory : optional
            As for :func:`lvctl.autopilot.rigid_coefficients` (default: nominal).
        accelerometer_station_m : float, optional
            Default: the vehicle's (unused by the attitude law).

        Returns
        -------
        lvctl.autopilot.GainSchedule
        """
        t_end = float(vehicle.t_end_s)
        k = next((j for j, x in enumerate(self.t_s) if x > t_end + 1e-6), None)
        if k is not None:
            raise InputError(f"{self.where}.t_s[{k}] = {self.t_s[k]!r} s is beyond the flight "
                             f"of vehicle {vehicle.name!r} (it ends at {t_end:g} s): the "
                             "targets were designed for another flight")
        station = None if self.law == "attitude" else (
            vehicle.sensors.accelerometer_m if accelerometer_station_m is None
            else accelerometer_station_m)
        return design_schedule(rigid_coefficients(vehicle, trajectory, t_s),
                               omega_c=self.omega_rule(), zeta_c=self.zeta_rule(),
                               law=self.law, accelerometer_station_m=station, fit=None)

    def to_dict(self) -> dict:
        """The TOML table."""
        d = {"law": self.law, "t_s": [float(x) for x in self.t_s],
             "omega_c_rad_s": [float(x) for x in self.omega_c_rad_s],
             "zeta_c": [float(x) for x in self.zeta_c]}
        if self.guidance_omega_rad_s is not None:
            d["guidance_omega_rad_s"] = float(self.guidance_omega_rad_s)
        return d
