"""Options of the ascent optimiser: targets, limits, guidance phases, grid, solver.

Every target and limit left as ``None`` takes the vehicle's ``[mission]`` value.

References
----------
Mori, H. (1999), section 3: vertical lift-off, kick turn 8-12 s after lift-off at a
constant pitch rate, zero-lift turn while dynamic pressure matters, minimum fuel to the
target.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from lvctl.errors import InputError

__all__ = ["AscentOptions", "ResolvedTargets", "resolve_targets"]


@dataclass(frozen=True)
class AscentOptions:
    """Options of :func:`lvctl.trajectory.optimise_ascent` (all keyword, all optional).

    Attributes
    ----------
    target_kind : {"burnout", "orbit"}, optional
        Terminal condition type (default: the mission's).
    target_altitude_m, target_speed_m_s, target_gamma_rad : float, optional
        Burnout target (Earth-relative speed and flight-path angle).
    target_perigee_m, target_apogee_m : float, optional
        Orbit target (altitudes above the spherical Earth).
    target_stage : int, optional
        Stage whose burn ends at the target (default: mission, else the last).
    max_q_Pa, max_q_alpha_Pa_rad, max_axial_accel_m_s2 : float, optional
        Path limits (default: mission). ``math.inf`` disables one.
    kick_start_min_s, kick_start_max_s : float, optional
        Window of the kick-turn start (default: mission).
    kick_duration_min_s, kick_duration_max_s : float
        Bounds of the kick-turn duration.
    kick_rate_max_rad_s : float
        Largest kick pitch rate (magnitude; the kick pitches downrange).
    transition_min_s, transition_max_s : float
        Bounds of the transition from the kick to the zero-lift turn (optimised pitch
        rate bringing back to zero the angle of attack the kick built up).
    zero_lift_start_q_fraction : float or None
        The zero-lift turn starts no later than where the dynamic pressure first reaches
        this fraction of its peak, so that ``alpha = 0`` holds wherever ``q`` is above it
        (default a quarter: the kick's angle of attack is gone before the loads matter,
        whatever the vehicle). The transition then ends earlier than
        ``transition_max_s`` where it must. ``None``: only the transition bounds.
    zero_lift_end : {"q_fraction", "time"}
        Rule ending the zero-lift turn: when the dynamic pressure has fallen to
        ``zero_lift_q_fraction`` of its peak (after the peak), or at ``zero_lift_end_s``.
    zero_lift_q_fraction : float
        Fraction of peak dynamic pressure ending the zero-lift turn.
    zero_lift_end_s : float, optional
        Flight time ending the zero-lift turn (rule ``"time"``).
    free_cutoff : bool
        Let the last burn end before its burnout (maximising final mass); False fixes
        the cutoff at burnout (the objective then only smooths the steering).
    max_pitch_rate_rad_s : float
        Bound on the free-steering pitch rate.
    min_step_s : float
        Shortest step of the pitch program (its steered intervals): default 0.5 s, the
        guidance period ``T_g = N T_c`` of lvctl's default flight software (20 x 0.025 s,
        :class:`lvctl.signoff.DriftGuidance`). A steered phase with a decision-time end
        lasts at least its intervals times this; a fixed stretch shorter than it (a
        throttle ramp) flies the rate of the step before it.
    n_intervals : int
        Total number of shooting intervals, shared by the phases by duration.
    target_gamma_free : bool
        Leave the burnout flight-path angle free (altitude and speed only).
    rotating_earth : bool
        Include Earth rotation.
    smoothing : float
        Weight of the squared pitch-rate changes in the objective (relative to final
        mass over lift-off mass), to keep the free steering smooth.
    tol : float
        IPOPT tolerance.
    max_iter : int
        IPOPT iteration limit.
    verbose : bool
        Print IPOPT's log.
    compile_kernels : bool or None
        Compile the per-interval derivative kernels to C with the system compiler and
        cache them (:mod:`lvctl.trajectory.kernels`; about seven times faster IPOPT
        iterations, a few seconds the first time for a new vehicle or wind). False, or
        no compiler: CasADi's virtual machine (same results). ``None`` (default): True
        unless the environment variable ``LVCTL_COMPILE_KERNELS`` is ``0`` (the test
        suite sets it, so a fresh machine does not compile a library per test wind).
    """

    target_kind: str | None = None
    target_altitude_m: float | None = None
    target_speed_m_s: float | None = None
    target_gamma_rad: float | None = None
    target_perigee_m: float | None = None
    target_apogee_m: float | None = None
    target_stage: int | None = None
    max_q_Pa: float | None = None
    max_q_alpha_Pa_rad: float | None = None
    max_axial_accel_m_s2: float | None = None
    kick_start_min_s: float | None = None
    kick_start_max_s: float | None = None
    kick_duration_min_s: float = 2.0
    kick_duration_max_s: float = 20.0
    kick_rate_max_rad_s: float = math.radians(3.0)
    transition_min_s: float = 1.0
    transition_max_s: float = 30.0
    zero_lift_start_q_fraction: float | None = 0.25
    zero_lift_end: str = "q_fraction"
    zero_lift_q_fraction: float = 0.1
    zero_lift_end_s: float | None = None
    free_cutoff: bool = True
    max_pitch_rate_rad_s: float = math.radians(3.0)
    min_step_s: float = 0.5
    n_intervals: int = 120
    target_gamma_free: bool = False
    rotating_earth: bool = True
    smoothing: float = 1e-7
    tol: float = 1e-9
    max_iter: int = 300
    verbose: bool = False
    compile_kernels: bool | None = None

    @property
    def compile(self) -> bool:
        """Resolved :attr:`compile_kernels`."""
        if self.compile_kernels is None:
            import os

            return os.environ.get("LVCTL_COMPILE_KERNELS", "1") != "0"
        return bool(self.compile_kernels)

    def __post_init__(self):
        if self.zero_lift_end not in ("q_fraction", "time"):
            raise InputError(f"zero_lift_end must be 'q_fraction' or 'time', got "
                             f"{self.zero_lift_end!r}")
        if self.zero_lift_end == "time" and self.zero_lift_end_s is None:
            raise InputError("zero_lift_end = 'time' needs zero_lift_end_s")
        if not 0.0 < self.zero_lift_q_fraction < 1.0:
            raise InputError(f"zero_lift_q_fraction must lie in (0, 1), got "
                             f"{self.zero_lift_q_fraction!r}")
        f = self.zero_lift_start_q_fraction
        if f is not None and not (isinstance(f, (int, float)) and 0.0 < f < 1.0):
            raise InputError(f"zero_lift_start_q_fraction must lie in (0, 1) or be None, got "
                             f"{f!r}")
        if not (isinstance(self.min_step_s, (int, float)) and 0.0 <= self.min_step_s < 10.0):
            raise InputError(f"min_step_s must lie in [0, 10) s, got {self.min_step_s!r}")
        if self.n_intervals < 10:
            raise InputError(f"n_intervals must be at least 10, got {self.n_intervals}")
        if self.kick_duration_max_s < self.kick_duration_min_s:
            raise InputError("kick_duration_max_s is below kick_duration_min_s")

    def with_(self, **changes) -> AscentOptions:
        """Return a copy with fields changed."""
        return replace(self, **changes)


@dataclass(frozen=True)
class ResolvedTargets:
    """Targets and limits after applying mission defaults."""

    kind: str
    altitude_m: float | None
    speed_m_s: float | None
    gamma_rad: float | None
    perigee_m: float | None
    apogee_m: float | None
    stage: int
    max_q_Pa: float
    max_q_alpha_Pa_rad: float
    max_axial_accel_m_s2: float
    kick_start_min_s: float
    kick_start_max_s: float


_FLAGS = {"altitude_m": "--target-altitude-m", "speed_m_s": "--target-speed-m-s",
          "gamma_rad": "--target-gamma-deg", "perigee_m": "--target-perigee-m",
          "apogee_m": "--target-apogee-m"}


def _pick(value, mission, name, default=None):
    if value is not None:
        return value
    if mission is not None and getattr(mission, name, None) is not None:
        return getattr(mission, name)
    return default


def resolve_targets(vehicle, options: AscentOptions) -> ResolvedTargets:
    """Merge options over the vehicle's mission; raise InputError if something is missing."""
    mis = vehicle.mission
    tgt = mis.target if mis is not None else None
    kind = options.target_kind or (tgt.kind if tgt is not None else None)
    if kind not in ("burnout", "orbit"):
        raise InputError(f"{vehicle.name}: no target given (the vehicle has no [mission] "
                         f"target; give target_kind and its values), got kind {kind!r}")
    vals = {}
    for k in ("altitude_m", "speed_m_s", "gamma_rad", "perigee_m", "apogee_m"):
        vals[k] = _pick(getattr(options, "target_" + k), tgt, k)
    need = ("altitude_m", "speed_m_s", "gamma_rad") if kind == "burnout" else (
        "perigee_m", "apogee_m")
    other = ("perigee_m", "apogee_m") if kind == "burnout" else (
        "altitude_m", "speed_m_s", "gamma_rad")
    for k in other:  # a target of the other kind would be silently ignored
        if getattr(options, "target_" + k) is not None:
            raise InputError(f"{vehicle.name}: target_{k} ({_FLAGS[k]}) "
                             f"= {getattr(options, 'target_' + k)!r} is not a {kind} target "
                             f"(a {kind} target is {', '.join(need)}; target_kind selects "
                             "the other kind)")
    for k in need:
        if vals[k] is None:
            raise InputError(f"{vehicle.name}: target {kind} needs target_{k}")
    if kind == "orbit" and vals["apogee_m"] < vals["perigee_m"]:
        raise InputError(f"target_apogee_m = {vals['apogee_m']} is below target_perigee_m = "
                         f"{vals['perigee_m']}")
    stage = options.target_stage
    if stage is None:
        stage = mis.target_stage if mis is not None and mis.target_stage is not None else (
            len(vehicle.stages) - 1)
    if not 0 <= stage < len(vehicle.stages):
        raise InputError(f"{vehicle.name}: target_stage {stage} does not exist "
                         f"(there are {len(vehicle.stages)} stages)")
    lim = {k: float(_pick(getattr(options, k), mis, k, math.inf))
           for k in ("max_q_Pa", "max_q_alpha_Pa_rad", "max_axial_accel_m_s2")}
    kmin = float(_pick(options.kick_start_min_s, mis, "kick_start_min_s", 8.0))
    kmax = float(_pick(options.kick_start_max_s, mis, "kick_start_max_s", 12.0))
    if kmax < kmin:
        raise InputError(f"kick_start_max_s = {kmax} is below kick_start_min_s = {kmin}")
    return ResolvedTargets(kind=kind, stage=int(stage), kick_start_min_s=kmin,
                           kick_start_max_s=kmax, **vals, **lim)
