"""The co-design job of ``lvctl codesign``: a vehicle in, a filter file and a schedule out.

:func:`codesign_vehicle` prepares the vehicle (slosh damping the design must assume, an
optional second rate gyro blended against bending mode 1), builds the search space
from the vehicle's trajectory, runs :func:`lvctl.design.codesign`, and returns the
filter file (forward filter, channel filters, ``[schedule]`` targets, ``[design]``
record) with the gain schedule those targets give. Nothing here is tuned to a bundled
vehicle: knots and slices span the vehicle's own trajectory.

References
----------
Mori (1999), section 5, Fig. 6 (gain schedule from the rigid-pair targets); Jang et
al. (Ares-I bending-filter optimisation over slices and dispersions).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from lvctl.autopilot import GainSchedule
from lvctl.core.options import resolve_options
from lvctl.design.codesign import codesign
from lvctl.design.codesign_space import CodesignResult, CodesignSpace
from lvctl.design.filter_file import FilterFile, FilterSection, ScheduleTargets, read_filter
from lvctl.design.gain_template import gain_template
from lvctl.design.guidance_pick import pick_guidance
from lvctl.design.options import CodesignOptions
from lvctl.design.templates import allpass_template, saturn_template
from lvctl.errors import InputError
from lvctl.models.blend import null_mode_blend, with_rate_blend
from lvctl.signoff.dispersions import DEFAULT_DISPERSIONS, with_blend_errors
from lvctl.vehicle import with_slosh_damping

__all__ = ["TEMPLATES", "CodesignJob", "CodesignDesign", "codesign_vehicle", "start_point"]

#: Forward-filter templates by name.
TEMPLATES = {
    "allpass": allpass_template,
    "saturn": lambda: saturn_template(second_lead=True),
    "gain": gain_template,
}


@dataclass(frozen=True)
class CodesignJob:
    """What :func:`codesign_vehicle` designs (all keyword, all optional).

    Attributes
    ----------
    template : {"allpass", "saturn", "gain"}
        Forward-filter template (:data:`TEMPLATES`).
    knots_t_s : tuple of float, optional
        ``omega_c`` knot times (default: 7 evenly over the trajectory from 1 s).
    omega_bounds_rad_s, zeta_bounds : tuple of float
        Search bounds of the rigid-pair targets.
    zeta_per_knot : bool
        One ``zeta_c`` per knot instead of one for the flight.
    rate_filter : bool
        Also search a second-order low-pass on the rate gyro.
    slices : int
        Slices checked (every dispersion), evenly over the trajectory from 1 s.
    schedule_slices : int
        Slices of the gain schedule returned.
    dispersions : bool
        Design on the default dispersions (else the nominal plant only).
    blend_gyro_m : float, optional
        Blend a second rate gyro at this station against bending mode 1.
    blend_error : float
        With ``blend_gyro_m``: also design for the blend weights off by -/+ this.
    slosh_damping : float, optional
        Design for this slosh damping ratio in every tank (recorded in ``[design]``).
    start : path-like, optional
        Filter file written by ``lvctl codesign`` (same template) seeding the search.
    guidance_omega_rad_s : float, optional
        Drift-guidance bandwidth recorded with the schedule (not searched).
    search : CodesignOptions
        Law, requirements, sample time and search budget of :func:`codesign`
        (``dispersions`` and ``x0`` are set from the fields above).
    """

    template: str = "allpass"
    knots_t_s: tuple[float, ...] | None = None
    omega_bounds_rad_s: tuple[float, float] = (0.4, 1.4)
    zeta_bounds: tuple[float, float] = (0.35, 0.85)
    zeta_per_knot: bool = False
    rate_filter: bool = False
    slices: int = 40
    schedule_slices: int = 150
    dispersions: bool = True
    blend_gyro_m: float | None = None
    blend_error: float = 0.1
    slosh_damping: float | None = None
    start: object = None
    guidance_omega_rad_s: float | None = None
    search: CodesignOptions = field(default_factory=CodesignOptions)

    def __post_init__(self):
        if self.template not in TEMPLATES:
            raise InputError(f"codesign: template={self.template!r} is not one of "
                             f"{sorted(TEMPLATES)}")
        for name in ("slices", "schedule_slices"):
            v = getattr(self, name)
            if not isinstance(v, int) or isinstance(v, bool) or v < 2:
                raise InputError(f"codesign: {name}={v!r} must be an integer >= 2")
        if not (math.isfinite(self.blend_error) and 0 <= self.blend_error < 1):
            raise InputError(f"codesign: blend_error={self.blend_error!r} must be in [0, 1)")
        # what the filter file's [schedule] will be held to (ScheduleTargets), known now
        if self.knots_t_s is not None and len(self.knots_t_s) < 2:
            raise InputError(f"codesign: knots_t_s={self.knots_t_s!r}: a schedule needs at "
                             "least two knots")
        g, lo = self.guidance_omega_rad_s, self.omega_bounds_rad_s[0]
        if g is not None and g >= lo:
            raise InputError(f"codesign: guidance_omega_rad_s={g!r} must be below the lowest "
                             f"omega_c searched, omega_bounds_rad_s[0]={lo!r}: the drift "
                             "guidance is an outer loop, slower than the attitude loop")
        if not isinstance(self.search, CodesignOptions):
            raise InputError(f"codesign: search={self.search!r} is not a CodesignOptions")


@dataclass(frozen=True, eq=False)
class CodesignDesign:
    """Result of :func:`codesign_vehicle`.

    Attributes
    ----------
    filter_file : lvctl.design.FilterFile
        Forward and channel filters, ``[schedule]`` targets and the ``[design]`` record.
    schedule : lvctl.autopilot.GainSchedule
        The schedule the targets give at ``schedule_slices`` slices (unfitted).
    result : CodesignResult
    vehicle : lvctl.Vehicle
        The vehicle as designed for (slosh damping, blended gyros).
    t_s : ndarray
        Slices checked.
    meets : bool
        Every check met on every slice x dispersion and every loop stable.
    """

    filter_file: FilterFile
    schedule: GainSchedule
    result: CodesignResult
    vehicle: object
    t_s: np.ndarray
    meets: bool


def start_point(path, tpl, space: CodesignSpace, law: str) -> list[float]:
    """Search coordinates of :func:`codesign` from a filter file written by ``lvctl codesign``.

    Parameters
    ----------
    path : path-like
        The filter file (same template).
    tpl : lvctl.filters.FilterTemplate
    space : CodesignSpace
    law : str
        The schedule targets are used when the file's law is this one.

    Returns
    -------
    list of float
        Schedule coordinates of ``space``, then the template's.
    """
    ff = read_filter(path)
    p = ff.design.get("template_params")
    if ff.design.get("template") != tpl.name or not isinstance(p, dict):
        raise InputError(f"{path}: start needs a filter file written by lvctl codesign with "
                         f"template {tpl.name!r} (design.template = "
                         f"{ff.design.get('template')!r})")
    missing = [q.name for q in tpl.params if q.name not in p]
    if missing:
        raise InputError(f"{path}: design.template_params lacks {missing}")
    uf = [float(np.log10(p[q.name])) if q.log else float(p[q.name]) for q in tpl.params]
    k = np.asarray(space.knots_t_s)
    if ff.schedule is not None and ff.schedule.law == law:
        w, z = ff.schedule.omega_rule()(k), ff.schedule.zeta_rule()(k)
    else:
        w, z = np.full(k.size, 0.8), np.full(k.size, 0.55)
    u = list(w) + (list(z) if space.zeta_per_knot else [float(np.mean(z))])
    if space.accel_corner_bounds_hz is not None:
        c = ff.channels.get("a_acc")
        fc = c[0].params.get("corner_hz", 0.007) if c and c[0].kind == "low_pass_1" else 0.007
        u.append(float(np.log10(fc)))
    if space.rate_lowpass_bounds_hz is not None:
        c = ff.channels.get("q_gyro")
        ok = bool(c) and c[0].kind == "low_pass_2"
        u += [float(np.log10(c[0].params["freq_hz"])) if ok else float(np.log10(3.0)),
              float(c[0].params["damping"]) if ok else 0.7]
    return u + uf


def codesign_vehicle(vehicle, *, job: CodesignJob | None = None, **changes) -> CodesignDesign:
    """Co-design the schedule targets and the bending filter of ``vehicle``.

    Parameters
    ----------
    vehicle : lvctl.Vehicle
        With a nominal trajectory.
    job : CodesignJob, optional
        What to design and how to search.
    **changes
        Fields of :class:`CodesignJob` overriding ``job``.

    Returns
    -------
    CodesignDesign

    Raises
    ------
    InputError
        Bad options; a vehicle without a nominal trajectory; a start file of another
        template.

    References
    ----------
    Mori (1999), section 5, Fig. 6; Jang et al. (Ares-I).
    """
    job = resolve_options(CodesignJob, job, changes, where="codesign")
    if job.slosh_damping is not None:
        vehicle = with_slosh_damping(vehicle, job.slosh_damping)
    traj = vehicle.nominal
    if traj is None:
        raise InputError(f"vehicle {vehicle.name!r} has no nominal trajectory: give "
                         "--trajectory pitch.csv, or write one into the vehicle file with "
                         "lvctl optimise-pitch FILE --out pitch.csv --nominal-into FILE")
    # lift-off to the end of the steered flight (Vehicle.controlled_end_s), within the trajectory
    t0, t1 = max(1.0, float(traj.t_s[0])), min(float(traj.t_s[-1]), vehicle.controlled_end_s)
    if job.knots_t_s and not all(float(traj.t_s[0]) <= k <= t1 for k in job.knots_t_s):
        raise InputError(f"codesign: knots_t_s (--knots) {list(job.knots_t_s)} must lie in the "
                         f"trajectory of {vehicle.name}, {float(traj.t_s[0]):g}-{t1:g} s")
    length = float(vehicle.geometry.length_m)
    if job.blend_gyro_m is not None and not 0.0 <= job.blend_gyro_m <= length:
        raise InputError(f"codesign: blend_gyro_m (--blend-gyro-m) = {job.blend_gyro_m:g} m is "
                         f"off the body of {vehicle.name} [0, {length:g}] m")
    blend = None
    if job.blend_gyro_m is not None:
        blend = null_mode_blend(vehicle, job.blend_gyro_m,
                                np.linspace(float(traj.t_s[0]), t1, 31))
        vehicle = with_rate_blend(vehicle, blend)
    law = job.search.law
    knots = tuple(job.knots_t_s) if job.knots_t_s else tuple(np.linspace(t0, t1, 7))
    space = CodesignSpace(knots_t_s=knots, omega_bounds_rad_s=tuple(job.omega_bounds_rad_s),
                          zeta_bounds=tuple(job.zeta_bounds), zeta_per_knot=job.zeta_per_knot,
                          accel_corner_bounds_hz=None if law == "attitude" else (0.003, 0.05),
                          rate_lowpass_bounds_hz=(0.8, 8.0) if job.rate_filter else None)
    tpl = TEMPLATES[job.template]()
    x0 = start_point(job.start, tpl, space, law) if job.start is not None else None
    disp = DEFAULT_DISPERSIONS if job.dispersions else DEFAULT_DISPERSIONS[:1]
    if blend is not None:
        disp = with_blend_errors(disp, job.blend_error)
    search = dataclasses.replace(job.search, dispersions=disp, x0=x0)
    t = np.linspace(t0, t1, job.slices)
    r = codesign(vehicle, t, template=tpl, space=space, options=search)
    targets = ScheduleTargets(law=law, t_s=tuple(float(x) for x in r.knots_t_s),
                              omega_c_rad_s=tuple(float(x) for x in r.omega_c_rad_s),
                              zeta_c=tuple(float(x) for x in r.zeta_c),
                              guidance_omega_rad_s=job.guidance_omega_rad_s)
    chan = {}
    if r.accel_corner_hz is not None:
        chan["a_acc"] = (FilterSection("low_pass_1", {"corner_hz": float(r.accel_corner_hz)}),)
    if r.rate_lowpass is not None:
        chan["q_gyro"] = (FilterSection("low_pass_2", {"freq_hz": r.rate_lowpass[0],
                                                       "damping": r.rate_lowpass[1]}),)
    req = search.requirements
    # the drift guidance rides on the attitude loops the search made: chosen and checked
    sched = targets.design(vehicle, np.linspace(t0, t1, job.schedule_slices), trajectory=traj)
    forward = tpl.sections(r.filter_params)
    guid = pick_guidance(vehicle, sched, FilterFile(
        name="check", forward=forward, channels=chan,
        sample_time_s=float(search.sample_time_s)), t, requirements=req,
        sample_time_s=float(search.sample_time_s), omega_rad_s=job.guidance_omega_rad_s)
    targets = dataclasses.replace(targets, guidance_omega_rad_s=guid.omega_rad_s)
    meets = bool(r.worst_slack >= 0 and r.stable.all() and guid.meets)
    design = {"tool": "lvctl codesign", "vehicle": vehicle.name, "law": law,
              "slices": int(job.slices), "t_start_s": t0, "t_end_s": t1,
              "dispersions": ", ".join(x.name for x in disp),
              "requirements": (f"|GM|>={req.gain_margin_db:g} dB; |PM|>={req.phase_margin_deg:g}"
                               f" deg; bending {req.bending_policy}; drift tolerance "
                               f"{req.drift_tolerance_rad_s:g} rad/s"),
              "worst_slack": float(r.worst_slack), "meets": meets,
              "closed_loops_stable": int(r.stable.sum()), "loops": int(r.stable.size),
              "evaluations": int(r.n_evaluations), "template": tpl.name,
              "template_params": {k: float(v) for k, v in r.filter_params.items()},
              "guidance": guid.note}
    if job.slosh_damping is not None:
        design["slosh_damping"] = float(job.slosh_damping)
    if r.stopped:  # the best point when the search stopped early (continue with --start)
        design["stopped"] = r.stopped
    if blend is not None:
        design["blend_error"] = float(job.blend_error)
    ff = FilterFile(name=f"{vehicle.name}_bending_filter", forward=forward,
                    channels=chan, sample_time_s=float(search.sample_time_s), schedule=targets,
                    rate_blend=blend, design=design)
    return CodesignDesign(filter_file=ff, schedule=sched, result=r, vehicle=vehicle, t_s=t,
                          meets=meets)
