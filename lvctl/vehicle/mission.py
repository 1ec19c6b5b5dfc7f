"""Mission and trajectory tables of a vehicle file (part of the TOML schema).

References
----------
.. [1] Mori, H. (1999), section 3: targets and limits of the ascent.
"""

from __future__ import annotations

from dataclasses import dataclass

from lvctl.vehicle._reader import Problems
from lvctl.vehicle.schema import _f, _opt, _same_length

__all__ = ["NominalTrajectory", "Target", "Mission", "ALTITUDE_RANGE_M"]

#: Altitudes a trajectory may hold, m (the ``[nominal]`` table and the trajectory CSV
#: reader, :func:`lvctl.models.read_trajectory`): the lowest land is the Dead Sea shore
#: at -430 m; 1000 km is above any ascent's burnout.
ALTITUDE_RANGE_M = (-500.0, 1.0e6)


@dataclass(frozen=True)
class NominalTrajectory:
    """A nominal ascent for analyses that do not optimise their own."""

    t_s: tuple[float, ...] = _f(increasing=True, nonnegative=True)
    altitude_m: tuple[float, ...] = _f()
    speed_m_s: tuple[float, ...] = _f(positive=True)
    gamma_rad: tuple[float, ...] = _f(min=-1.6, max=1.6)
    mach: tuple[float, ...] = _f(nonnegative=True)
    q_Pa: tuple[float, ...] = _f(nonnegative=True)
    downrange_m: tuple[float, ...] | None = _opt()

    def _check(self, path: str, problems: Problems) -> None:
        names = ("t_s", "altitude_m", "speed_m_s", "gamma_rad", "mach", "q_Pa", "downrange_m")
        _same_length(self, names, path, problems)
        if len(self.t_s) < 2:
            problems.add(f"{path}.t_s", "one row: a trajectory needs at least two (as a "
                         "trajectory CSV does)", self.t_s)
        lo, hi = ALTITUDE_RANGE_M
        for k, h in enumerate(self.altitude_m):
            if not lo <= h <= hi:
                problems.add(f"{path}.altitude_m[{k}]", f"outside [{lo:g}, {hi:g}] m (the "
                             "lowest land is at -430 m; the trajectory CSV reader's bound)", h)
                break


@dataclass(frozen=True)
class Target:
    """Terminal conditions for the ascent optimiser.

    ``kind = "burnout"``: altitude, speed and flight-path angle at the end of the
    last stage modelled; ``kind = "orbit"``: perigee and apogee altitudes (the
    altitude, speed and angle then are the injection point's, optional).
    """

    kind: str = _f(choices=("burnout", "orbit"))
    altitude_m: float | None = _opt(nonnegative=True)
    speed_m_s: float | None = _opt(positive=True)
    gamma_rad: float | None = _opt(min=-1.6, max=1.6)
    perigee_m: float | None = _opt(positive=True)
    apogee_m: float | None = _opt(positive=True)

    def _check(self, path: str, problems: Problems) -> None:
        if self.kind == "burnout":
            for k in ("altitude_m", "speed_m_s", "gamma_rad"):
                if getattr(self, k) is None:
                    problems.add(f"{path}.{k}", "required for kind = 'burnout'")
        else:
            for k in ("perigee_m", "apogee_m"):
                if getattr(self, k) is None:
                    problems.add(f"{path}.{k}", "required for kind = 'orbit'")
            if self.perigee_m and self.apogee_m and self.apogee_m < self.perigee_m:
                problems.add(f"{path}.apogee_m", "must not be below perigee_m", self.apogee_m)


@dataclass(frozen=True)
class Mission:
    """Targets and limits the analyses use by default.

    ``target_stage`` is the index of the stage at whose burnout the target
    applies (default: the last stage).
    """

    max_q_Pa: float = _f(positive=True)
    max_q_alpha_Pa_rad: float = _f(positive=True)
    max_axial_accel_m_s2: float = _f(positive=True)
    target: Target = _f()
    launch_latitude_rad: float = _opt(0.0, min=-1.5708, max=1.5708)
    launch_azimuth_rad: float = _opt(1.5707963267948966, min=0.0, max=6.2832)
    kick_start_min_s: float = _opt(8.0, nonnegative=True)
    kick_start_max_s: float = _opt(12.0, nonnegative=True)
    target_stage: int | None = _opt(min=0)

    def _check(self, path: str, problems: Problems) -> None:
        if self.kick_start_max_s < self.kick_start_min_s:
            problems.add(
                f"{path}.kick_start_max_s", "below kick_start_min_s", self.kick_start_max_s
            )
