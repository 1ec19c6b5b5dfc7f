"""The optimised ascent: time series, pitch program, solver statistics, CSV, nominal table.

References
----------
Mori, H. (1999), section 3 and Fig. 4.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lvctl.io import write_table
from lvctl.trajectory.program import PitchProgram

__all__ = ["AscentSolution", "SERIES_KEYS", "nominal_trajectory"]

#: Keys of :attr:`AscentSolution.nodes` and :attr:`AscentSolution.grid` (SI units).
SERIES_KEYS = ("t_s", "altitude_m", "downrange_m", "speed_m_s", "gamma_rad", "theta_rad",
               "alpha_rad", "alpha_w_rad", "q_Pa", "mach", "q_alpha_Pa_rad",
               "axial_accel_m_s2", "mass_kg", "pitch_rate_cmd_rad_s")

_CSV = (("time_s", "t_s", 1.0), ("altitude_m", "altitude_m", 1.0),
        ("downrange_m", "downrange_m", 1.0), ("speed_m_s", "speed_m_s", 1.0),
        ("gamma_deg", "gamma_rad", None), ("theta_deg", "theta_rad", None),
        ("alpha_deg", "alpha_rad", None), ("alpha_w_deg", "alpha_w_rad", None),
        ("q_Pa", "q_Pa", 1.0), ("mach", "mach", 1.0),
        ("q_alpha_Pa_deg", "q_alpha_Pa_rad", None), ("axial_accel_m_s2", "axial_accel_m_s2", 1.0),
        ("pitch_rate_cmd_deg_s", "pitch_rate_cmd_rad_s", None), ("mass_kg", "mass_kg", 1.0))


@dataclass(frozen=True)
class AscentSolution:
    """An optimised zero-lift-turn ascent.

    Attributes
    ----------
    vehicle_name : str
    nodes : dict of str to ndarray
        The continuous solution at the shooting nodes (keys :data:`SERIES_KEYS`;
        ``pitch_rate_cmd_rad_s`` is the rate of the interval starting at the node).
    phase : tuple of str
        Guidance mode of each node (``vertical``, ``kick``, ``transition``, ``zero_lift``,
        ``free``,
        ``coast``); at a phase joint both nodes appear, each with its phase.
    grid : dict of str to ndarray
        The same quantities on the pitch-program grid (the flight-computer steps).
    program : PitchProgram
        Steps of pitch rate (Mori Fig. 4).
    times : dict of str to float
        ``t_kick_s``, ``t_kick_end_s``, ``t_zero_lift_start_s``, ``t_zero_lift_end_s``,
        ``t_cutoff_s``.
    kick_rate_rad_s : float
        Pitch rate of the kick turn (magnitude, pitching downrange).
    final : dict of str to float
        Final state: ``t_s``, ``altitude_m``, ``downrange_m``, ``speed_m_s``,
        ``gamma_rad``, ``mass_kg``, ``inertial_speed_m_s``, ``perigee_m``, ``apogee_m``.
    targets : ResolvedTargets
    stats : dict
        ``return_status``, ``iterations``, ``t_build_s``, ``t_solve_s``, ``t_ipopt_s``,
        ``worst_constraint``, ``n_intervals``, ``passes`` (re-solves of the zero-lift end),
        ``t_warm_start_s``, ``kernels`` (how the derivative kernels were obtained:
        ``compiled``, ``cache``, ``memory`` or ``virtual machine``), ``t_kernels_s``.
    """

    vehicle_name: str
    nodes: dict
    phase: tuple
    grid: dict
    program: PitchProgram
    times: dict
    kick_rate_rad_s: float
    final: dict
    targets: object
    stats: dict = field(default_factory=dict)

    @property
    def zero_lift_duration_s(self) -> float:
        """Length of the zero-lift turn."""
        return self.times["t_zero_lift_end_s"] - self.times["t_zero_lift_start_s"]

    def in_phase(self, mode: str) -> np.ndarray:
        """Boolean mask of the nodes in guidance mode ``mode``."""
        return np.array([p == mode for p in self.phase])

    def to_csv(self, path, *, series: str = "grid", wind=None) -> None:
        """Write the solution with a units header.

        Parameters
        ----------
        path : path-like
        series : {"grid", "nodes"}
            ``"grid"`` (default): rows at the pitch-program step boundaries, so that
            :func:`lvctl.trajectory.read_pitch_program` reads the program back exactly
            (each row's ``pitch_rate_cmd_deg_s`` holds until the next row);
            ``"nodes"``: the shooting nodes.
        wind : (altitude_m, wind_m_s), optional
            The design mean wind the program was optimised for: written as the column
            ``design_wind_m_s`` (the wind at each row's altitude), so that the loads of
            this program are computed about the wind it anticipates
            (:func:`lvctl.models.read_design_wind`).
        """
        src = self.grid if series == "grid" else self.nodes
        cols = {}
        for name, key, factor in _CSV:
            v = np.asarray(src[key], dtype=float)
            cols[name] = np.degrees(v) if factor is None else v
        if wind is not None:
            alt, w = (np.asarray(a, dtype=float) for a in wind)
            cols["design_wind_m_s"] = np.interp(np.asarray(src["altitude_m"], dtype=float),
                                                alt, w)
        meta = {"kind": "ascent solution", "vehicle": self.vehicle_name,
                "series": series, "t_kick_s": repr(float(self.times["t_kick_s"])),
                "t_kick_end_s": repr(float(self.times["t_kick_end_s"])),
                "t_zero_lift_start_s": repr(float(self.times["t_zero_lift_start_s"])),
                "t_zero_lift_end_s": repr(float(self.times["t_zero_lift_end_s"])),
                "t_cutoff_s": repr(float(self.times["t_cutoff_s"])),
                "solver_status": self.stats.get("return_status", "")}
        write_table(path, cols, meta=meta,
                    comment="lvctl optimise-pitch: zero-lift-turn ascent (angles in degrees)")


def nominal_trajectory(solution: AscentSolution, *, series: str = "nodes",
                       min_speed_m_s: float = 1e-3) -> dict:
    """Arrays for a vehicle file's ``[nominal]`` table from an optimised ascent.

    Parameters
    ----------
    solution : AscentSolution
    series : {"nodes", "grid"}
        Shooting nodes (default) or the program grid.
    min_speed_m_s : float
        Rows slower than this (lift-off) are dropped: the vehicle schema wants
        ``speed_m_s > 0``.

    Returns
    -------
    dict
        ``t_s``, ``altitude_m``, ``speed_m_s``, ``gamma_rad``, ``mach``, ``q_Pa``,
        ``downrange_m`` (lists of float, strictly increasing time: duplicate nodes at
        phase joints are dropped, keeping the later one after a mass drop).
    """
    src = solution.grid if series == "grid" else solution.nodes
    t = np.asarray(src["t_s"], dtype=float)
    keep = np.append(np.diff(t) > 1e-9, True) & (np.asarray(src["speed_m_s"]) >= min_speed_m_s)
    keys = ("t_s", "altitude_m", "speed_m_s", "gamma_rad", "mach", "q_Pa", "downrange_m")
    return {k: [float(v) for v in np.asarray(src[k])[keep]] for k in keys}
