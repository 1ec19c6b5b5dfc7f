"""What a flight flies: the pitch program, the flight software, the vehicle's coefficients.

A :class:`FlightPlan` is built once per vehicle and design and flown by
:func:`lvctl.flight.fly` any number of times (dispersed vehicles, winds, gain factors,
delays): the coefficient table of the flexible model along the pitch program's trajectory,
the propulsion segments, the attitude command, the gain schedule, the digital filters and
the guidance loop.

The flight software is the sign-off's (:mod:`lvctl.signoff.loops`): every ``T_c`` it
samples the gyros, the accelerometer and (if its gain is used) the angle of attack and
computes ``beta_cmd[k] = -F_d(z)[a0 H_0 (theta_gyro - theta_c) + a1 H_1 q_gyro + g2 H_2 a_acc
+ b0 H_3 alpha][k]`` with the filters discretised by the bilinear transform and the gains of
the schedule at ``t_k``; the command is held over the period (zero-order hold) after the
computation delay. After max q the drift guidance of :mod:`lvctl.signoff.guidance` adds
``theta_c += -(k_z z + k_v z')`` every ``T_g = N T_c``, the drift measured from the pitch
program's trajectory.

References
----------
.. [1] Mori (1999), section 5, eq. 26 (digital filter) and eq. 27, Fig. 13 (guidance).
.. [2] Sleeper (1966), pp. 9-13.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from lvctl.core.options import require_int, require_real, resolve_options
from lvctl.core.tables import hermite_table
from lvctl.errors import InputError
from lvctl.flight._coefficients import _ratio_rows, _steps_per_period
from lvctl.flight.kernel import FlightKernels, flight_kernels
from lvctl.flight.lateral import AXES_FLOWN, ROLL_FILTERS, LateralPlan, lateral_plan
from lvctl.flight.pitch import PitchPlan
from lvctl.loads.equations import mass_above
from lvctl.models.ascent import ascent_model
from lvctl.models.flex import pack_parameters, parameter_index
from lvctl.models.flight import TrajectoryTable, require_powered_flight, with_trajectory
from lvctl.models.linearize import flex_model_for
from lvctl.models.slices import slice_data
from lvctl.signoff.guidance import DriftGuidance
from lvctl.signoff.loops import MEASUREMENTS, digital_filter, gain_matrix
from lvctl.trajectory.segments import prop_at, vehicle_segments

__all__ = ["FlightOptions", "FlightPlan", "flight_plan"]


@dataclass(frozen=True)
class FlightOptions:
    """Options of :func:`flight_plan` (all keyword, all optional).

    Attributes
    ----------
    sample_time_s : float, optional
        Control period ``T_c`` (default: the filter file's, else 0.025 s).
    delay_s : float
        Computation delay from sampling to the new command.
    n_modes : int, optional
        Bending modes flown (default: the vehicle's).
    slosh : bool
        Fly the slosh masses.
    coefficient_step_s : float
        Spacing of the coefficient slices (linear in between).
    steps_per_period : int, optional
        RK4 steps per control period (default: from the fastest dynamics of the vehicle,
        ``omega_max h <= 0.5``).
    guidance : DriftGuidance or None
        The drift guidance after max q (None: none). The default's bandwidth is the filter
        file's ``[schedule] guidance_omega_rad_s`` when it has one (the design was signed
        off with it), else 0.1 rad/s.
    guidance_q_Pa : float
        Guidance engages after max q once the nominal dynamic pressure is below this.
    guidance_limit_rad : float
        Largest attitude command the guidance adds (the drift built up before it engages
        is removed at this attitude, not in one step).
    t_end_s : float, optional
        End of the flight (default: the end of the pitch program or of the steered flight,
        whichever is first).
    compile : bool
        Compile the flight model (cached); False: CasADi's virtual machine.
    axes : {"pitch", "all"}
        ``"all"``: fly the yaw plane and the roll axis beside the pitch flight, the three
        commands through the engine mixing (:mod:`lvctl.flight.lateral`; the schedule
        needs yaw and roll gains, the vehicle engines and a roll inertia).
    roll_filter : {"forward", "none"}
        The roll command's filter with ``axes="all"``: the forward filter (the sign-off's
        default) or none.
    """

    sample_time_s: float | None = None
    delay_s: float = 0.0
    n_modes: int | None = None
    slosh: bool = True
    coefficient_step_s: float = 1.0
    steps_per_period: int | None = None
    guidance: DriftGuidance | None = DriftGuidance()
    guidance_q_Pa: float = 2000.0
    guidance_limit_rad: float = math.radians(5.0)
    t_end_s: float | None = None
    compile: bool = True
    axes: str = "pitch"
    roll_filter: str = "forward"

    def __post_init__(self):
        w = "FlightOptions"
        if self.axes not in AXES_FLOWN:
            raise InputError(f"{w}: axes = {self.axes!r} is not one of {list(AXES_FLOWN)}")
        if self.roll_filter not in ROLL_FILTERS:
            raise InputError(f"{w}: roll_filter = {self.roll_filter!r} is not one of "
                             f"{list(ROLL_FILTERS)}")
        if self.sample_time_s is not None:
            require_real(w, "sample_time_s", self.sample_time_s, lo=0.0, strict=True)
        require_real(w, "delay_s", self.delay_s, lo=0.0)
        require_real(w, "coefficient_step_s", self.coefficient_step_s, lo=0.0, strict=True)
        require_real(w, "guidance_q_Pa", self.guidance_q_Pa, lo=0.0)
        require_real(w, "guidance_limit_rad", self.guidance_limit_rad, lo=0.0)
        if self.guidance_limit_rad > math.pi / 2:
            raise InputError(f"{w}: guidance_limit_rad = {self.guidance_limit_rad!r} must be "
                             "at most pi/2")
        if self.n_modes is not None:
            require_int(w, "n_modes", self.n_modes, 0)
        if self.steps_per_period is not None:
            require_int(w, "steps_per_period", self.steps_per_period, 1)
        if self.t_end_s is not None:
            require_real(w, "t_end_s", self.t_end_s, lo=0.0, strict=True)


@dataclass(frozen=True, eq=False)
class FlightPlan:
    """Everything :func:`lvctl.flight.fly` needs, built once (see :func:`flight_plan`).

    Attributes
    ----------
    vehicle : lvctl.vehicle.Vehicle
        With the pitch program's trajectory as its nominal.
    pitch : PitchPlan
    t_s : ndarray
        The sample instants ``k T_c`` up to the end of the flight.
    sample_time_s, delay_s : float
    grid_s : ndarray
        Coefficient slice times.
    P : ndarray, shape (n_par, n_grid)
        The flexible model's parameters at the slices; the rows that depend on the
        flight hold ratios (gimballed fraction, modal and load partials per unit
        ``N_alpha``), see :mod:`lvctl.flight.model`.
    gains : ndarray, shape (n_samples, 4)
        ``a0, a1_s, g2_s2_per_m, b0`` at the samples (the schedule, clamped at its ends).
    channels : dict
        Digital channel filters ``{measurement index: (A, B, C, D)}``.
    forward : tuple
        Digital forward filter ``(A, B, C, D)``.
    guidance : DriftGuidance or None
    guidance_start_s : float
        First sample of the guidance loop (inf: none).
    guidance_limit_rad : float
        Largest guidance attitude command.
    axial_accel_m_s2 : ndarray
        Nominal axial acceleration at the samples (the guidance gains).
    kernels : FlightKernels
    constants : ndarray
        The ascent model's constants (:data:`lvctl.models.ascent_core.CONSTANT_NAMES`).
    aero : HermiteTable
        ``[C_A, C_N_alpha]`` versus Mach.
    segments : tuple
        Propulsion segments.
    position_limit_rad, rate_limit_rad_s : float
    index : dict
        Rows of the parameter blocks (:func:`lvctl.models.flex.parameter_index`).
    schedule : GainSchedule or Gains
        The gains as given.
    filter_file : FilterFile or None
        The filters as given.
    n_modes : int or None
    slosh : bool
        Modes and slosh flown.
    options : FlightOptions
        The options the plan was built with.
    mass_above_share : ndarray, shape (n_samples, n_loads), or None
        Mass ahead of each load station over the vehicle's at every sample (beam
        vehicles): the axial force there is ``-(X_a + (T - X_a) m_above / m)`` (Mori eq. 16).
    """

    vehicle: object
    pitch: PitchPlan
    t_s: np.ndarray
    sample_time_s: float
    delay_s: float
    grid_s: np.ndarray
    P: np.ndarray
    gains: np.ndarray
    channels: dict
    forward: tuple
    guidance: DriftGuidance | None
    guidance_start_s: float
    guidance_limit_rad: float
    kernels: FlightKernels
    constants: np.ndarray
    aero: object
    segments: tuple
    position_limit_rad: float
    rate_limit_rad_s: float
    index: dict
    axial_accel_m_s2: np.ndarray
    schedule: object = None
    filter_file: object = None
    n_modes: int | None = None
    slosh: bool = True
    options: FlightOptions | None = None
    mass_above_share: np.ndarray | None = None
    lateral: LateralPlan | None = None

    @property
    def t_end_s(self) -> float:
        """End of the flight."""
        return float(self.t_s[-1])

    @property
    def model(self):
        """The symbolic flight model."""
        return self.kernels.model

    def parameters_at(self, t_s) -> np.ndarray:
        """Parameter columns ``(n_par, n)`` at times ``t_s`` (linear between slices)."""
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        g = self.grid_s
        j = np.clip(np.searchsorted(g, t, side="right") - 1, 0, g.size - 2)
        f = np.clip((t - g[j]) / (g[j + 1] - g[j]), 0.0, 1.0)
        return self.P[:, j] * (1 - f) + self.P[:, j + 1] * f

    def prop_at(self, t_s: float, lock: float) -> np.ndarray:
        """Propulsion input ``[T_vac, T_sl, mdot, lock]`` at ``t_s``."""
        for s in self.segments:
            if s.t0_s - 1e-12 <= t_s <= s.t1_s + 1e-12:
                return prop_at(s, t_s, lock)
        return prop_at(self.segments[-1], min(t_s, self.segments[-1].t1_s), lock)


def flight_plan(vehicle, pitch: PitchPlan, schedule, *, filter=None,
                options: FlightOptions | None = None, **changes) -> FlightPlan:
    """Prepare the flight of a vehicle with its pitch program, gain schedule and filters.

    Parameters
    ----------
    vehicle : lvctl.vehicle.Vehicle
    pitch : PitchPlan
        The attitude command and its trajectory (:func:`read_pitch_plan`).
    schedule : lvctl.autopilot.GainSchedule or Gains
        The autopilot gains (clamped at the schedule's ends).
    filter : lvctl.design.filter_file.FilterFile, optional
        The bending and channel filters (and a rate-gyro blend, flown with them).
    options : FlightOptions, optional
    **changes
        Fields of :class:`FlightOptions` overriding ``options``.

    Returns
    -------
    FlightPlan

    Raises
    ------
    lvctl.InputError
        The program runs beyond the vehicle's powered flight, a delay of more than ten
        periods, no steered flight; with ``axes="all"`` a schedule without yaw or roll
        gains, a vehicle without engines or roll inertia
        (:func:`lvctl.flight.lateral.require_three_axes`).

    References
    ----------
    Mori (1999), section 5, eq. 26-27.
    """
    o = resolve_options(FlightOptions, options, changes, where="flight_plan")
    where = pitch.path or "pitch program"
    if filter is not None and filter.rate_blend is not None:
        vehicle = filter.flown_on(vehicle)
    T = float(o.sample_time_s if o.sample_time_s is not None else (
        filter.sample_time_s if filter is not None and filter.sample_time_s else 0.025))
    if o.delay_s > 10 * T:
        raise InputError(f"delay_s = {o.delay_s!r} s is more than ten control periods "
                         f"({10 * T:g} s)")
    moving = pitch.speed_m_s > 1e-3
    traj = TrajectoryTable(t_s=pitch.t_s[moving], altitude_m=pitch.altitude_m[moving],
                           speed_m_s=pitch.speed_m_s[moving],
                           gamma_rad=pitch.gamma_rad[moving],
                           mach=None if pitch.mach is None else pitch.mach[moving],
                           q_Pa=None if pitch.q_Pa is None else pitch.q_Pa[moving], path=where)
    require_powered_flight(vehicle, traj, where)
    veh = with_trajectory(vehicle, traj)
    t_end = min(float(pitch.t_s[-1]), float(vehicle.controlled_end_s))
    if o.t_end_s is not None:
        if float(o.t_end_s) > t_end + 1e-9:  # not silently cut to the flight's end
            raise InputError(f"{where}: t_end_s (--t-end) = {float(o.t_end_s):g} s is after the "
                             f"end of the flight, {t_end:g} s (the program ends at "
                             f"{float(pitch.t_s[-1]):g} s, the steered flight of "
                             f"{vehicle.name} at {vehicle.controlled_end_s:g} s)")
        t_end = min(t_end, float(o.t_end_s))
    t0 = float(traj.t_s[0])
    if not t_end > t0 + 2 * T:
        raise InputError(f"{where}: no steered flight to fly (the program ends at "
                         f"{float(pitch.t_s[-1]):g} s, the steered flight of {vehicle.name} "
                         f"at {vehicle.controlled_end_s:g} s)")
    n = int(math.floor(t_end / T + 1e-9))
    t_s = np.arange(n + 1) * T
    grid = np.unique(np.concatenate([[t0], np.arange(math.ceil(t0), t_end, o.coefficient_step_s),
                                     [t_end]]))
    grid = grid[grid >= t0]
    sd = slice_data(veh, grid, n_modes=o.n_modes, slosh=o.slosh, loads=True)
    grid = np.concatenate([[0.0], grid]) if t0 > 0 else grid
    fm = flex_model_for(sd)
    idx = parameter_index(fm.n_modes, fm.n_slosh, fm.n_loads)
    P = pack_parameters(sd)
    P = _ratio_rows(P, idx, np.asarray(sd.normal_force_slope_N), np.asarray(sd.thrust_N))
    if t0 > 0:  # on the pad: the first slice's coefficients
        P = np.concatenate([P[:, :1], P], axis=1)
    n_sub = o.steps_per_period or _steps_per_period(sd, T)
    kern = flight_kernels(fm, n_sub=n_sub, compile=o.compile)
    gains = gain_matrix(schedule, np.clip(t_s, *_span(schedule, t_s)))
    channels = {}
    if filter is not None:
        for m, h in filter.channel_filters().items():
            if m not in MEASUREMENTS:
                raise InputError(f"{filter.path or '<filter>'}: channel filter {m!r} is not a "
                                 f"measurement {list(MEASUREMENTS)}")
            channels[MEASUREMENTS.index(m)] = digital_filter(h, T, prewarp_hz=filter.prewarp_hz)[1:]
    fwd = digital_filter(filter.forward_filter() if filter is not None else None, T,
                         prewarp_hz=filter.prewarp_hz if filter is not None else None)[1:]
    am = ascent_model(veh, rotating=True)
    cn_alpha, _ = veh.aero.totals
    aero = hermite_table(f"{veh.name}_aero", np.asarray(veh.aero.mach),
                         np.column_stack([veh.aero.ca, cn_alpha]), method="pchip")
    ax = np.interp(t_s, np.asarray(sd.t_s), np.asarray(sd.axial_accel_m_s2))
    g_start = math.inf
    if o.guidance is not None:
        q = np.asarray(sd.flight.q_Pa)
        imax = int(np.argmax(q))
        after = np.flatnonzero((np.arange(q.size) > imax) & (q < o.guidance_q_Pa))
        if after.size:
            g_start = float(np.asarray(sd.t_s)[after[0]])
    lat = None
    if o.axes == "all":
        lat = lateral_plan(veh, slice_t_s=np.asarray(sd.t_s), grid_s=grid, t_s=t_s,
                           schedule=schedule, sample_time_s=T, n_modes=o.n_modes,
                           slosh=o.slosh, n_sub=n_sub, pad=t0 > 0, roll_filter=o.roll_filter,
                           channels=channels, forward=fwd, compile=o.compile)
    guid = o.guidance
    tg = filter.schedule if filter is not None else None
    if guid == DriftGuidance() and tg is not None and getattr(tg, "guidance_omega_rad_s", None):
        guid = dataclasses.replace(guid, omega_rad_s=float(tg.guidance_omega_rad_s))
    act = veh.actuator
    above = None
    if sd.load_x_m.size and veh.structure is not None and veh.structure.beam is not None:
        x0 = float(veh.structure.beam.x_m[0])
        share = np.array([mass_above(veh, float(t), sd.load_x_m) / mass_above(veh, float(t), [x0])
                          for t in sd.t_s])  # (n_grid, n_loads): m_above / m
        above = np.column_stack([np.interp(t_s, np.asarray(sd.t_s), share[:, j])
                                 for j in range(share.shape[1])])
    return FlightPlan(
        vehicle=veh, pitch=pitch, t_s=t_s, sample_time_s=T, delay_s=float(o.delay_s),
        grid_s=grid, P=P, gains=gains, channels=channels, forward=fwd, guidance=guid,
        guidance_start_s=g_start, guidance_limit_rad=float(o.guidance_limit_rad),
        kernels=kern, constants=np.asarray(am.constants),
        aero=aero, segments=vehicle_segments(veh), position_limit_rad=act.position_limit_rad,
        rate_limit_rad_s=act.rate_limit_rad_s, index=idx, axial_accel_m_s2=ax,
        schedule=schedule, filter_file=filter, n_modes=o.n_modes, slosh=o.slosh, options=o,
        mass_above_share=above, lateral=lat)


def _span(schedule, t_s):
    t = getattr(schedule, "t_s", None)
    if t is None or np.size(t) == 0:
        return float(t_s[0]), float(t_s[-1])
    return float(np.min(t)), float(np.max(t))


def replace_plan(plan: FlightPlan, **changes) -> FlightPlan:
    """A copy of ``plan`` with fields replaced."""
    return dataclasses.replace(plan, **changes)
