"""The filter-design job of ``lvctl filter-design``: a vehicle and a schedule in, a filter file out.

:func:`filter_design_vehicle` designs the forward bending filter of a vehicle for a
fixed gain schedule over time slices times dispersions, scored either by the
sign-off's own rule (:func:`lvctl.design.search_filter`, the default) or by the
Ares-I mode windows (:func:`lvctl.design.design_bending_filter`), and returns the
filter file with its ``[design]`` record and, for the windows, the design table.

References
----------
Jang et al. (Ares-I bending-filter optimisation over slices and dispersions); Mori
(1999), section 5.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lvctl.design.filter_file import FilterFile, FilterSection
from lvctl.design.search import search_filter
from lvctl.design.templates import (
    DEFAULT_DISPERSIONS,
    design_bending_filter,
    dispersed_plants,
    saturn_sections,
    saturn_template,
)
from lvctl.core.options import require_int, require_real, resolve_options
from lvctl.errors import InputError
from lvctl.signoff.loops import sampled_loops
from lvctl.signoff.requirements import Requirements

__all__ = ["FilterJob", "FilterJobResult", "filter_design_vehicle"]


@dataclass(frozen=True)
class FilterJob:
    """What :func:`filter_design_vehicle` designs (all keyword, all optional).

    Attributes
    ----------
    method : {"signoff", "windows"}
        Score candidates by the sign-off's rule or by the Ares-I mode windows.
    slices : int
        Time slices the filter is designed on.
    t_start_s, t_end_s : float, optional
        First and last slice (default: where schedule and trajectory overlap).
    sample_time_s : float
        Control period.
    accelerometer_filter_hz : float
        Low-pass corner on the accelerometer (0: none).
    accelerometer_damping : float, optional
        Second-order accelerometer low-pass with this damping (default first order).
    second_lead : bool
        Template with a second lead/lag section.
    n_modes : int, optional
        Bending modes kept (default: the vehicle's).
    dispersions : bool
        Design on the default dispersions (else the nominal plant only).
    requirements : lvctl.signoff.Requirements
    maxiter, popsize, seed : int
        Differential evolution.
    """

    method: str = "signoff"
    slices: int = 8
    t_start_s: float | None = None
    t_end_s: float | None = None
    sample_time_s: float = 0.025
    accelerometer_filter_hz: float = 0.02
    accelerometer_damping: float | None = None
    second_lead: bool = False
    n_modes: int | None = None
    dispersions: bool = True
    requirements: Requirements = field(default_factory=Requirements)
    maxiter: int = 40
    popsize: int = 10
    seed: int = 0

    def __post_init__(self):
        if self.method not in ("signoff", "windows"):
            raise InputError(f"filter-design: method={self.method!r} is not 'signoff' or "
                             "'windows'")
        require_int("filter-design", "slices", self.slices, 2)
        require_real("filter-design", "sample_time_s", self.sample_time_s, lo=0.0, strict=True)


@dataclass(frozen=True, eq=False)
class FilterJobResult:
    """Result of :func:`filter_design_vehicle`.

    Attributes
    ----------
    filter_file : lvctl.design.FilterFile
    table : dict of str to ndarray or None
        The windows method's design table (``-999``: no crossover); None otherwise.
    dispersion_index : str
        Names of the dispersions, in the table's order.
    t_s : ndarray
        Slices designed on.
    worst_slack : float
    meets : bool
        Every check met on every slice x dispersion, every loop stable (on the design
        grid; sign off with ``lvctl stability``).
    n_stable, n_loops, n_evaluations : int
    """

    filter_file: FilterFile
    table: dict | None
    dispersion_index: str
    t_s: np.ndarray
    worst_slack: float
    meets: bool
    n_stable: int
    n_loops: int
    n_evaluations: int


def filter_design_vehicle(vehicle, schedule, *, job: FilterJob | None = None,
                          schedule_name: str = "", **changes) -> FilterJobResult:
    """Design the forward bending filter of ``vehicle`` for a fixed gain schedule.

    Parameters
    ----------
    vehicle : lvctl.Vehicle
        With a nominal trajectory.
    schedule : lvctl.autopilot.GainSchedule
        The gains flown.
    job : FilterJob, optional
    schedule_name : str
        Where the schedule came from (recorded in ``[design]`` and named in errors).
    **changes
        Fields of :class:`FilterJob` overriding ``job``.

    Returns
    -------
    FilterJobResult

    Raises
    ------
    InputError
        A vehicle without a nominal trajectory; slices outside the trajectory or the
        schedule.

    References
    ----------
    Jang et al. (Ares-I); Mori (1999), section 5.
    """
    job = resolve_options(FilterJob, job, changes, where="filter-design")
    traj = vehicle.nominal
    if traj is None:
        raise InputError(f"vehicle {vehicle.name!r} has no nominal trajectory: give "
                         "--trajectory pitch.csv, or write one into the vehicle file with "
                         "lvctl optimise-pitch FILE --out pitch.csv --nominal-into FILE")
    ts = np.asarray(schedule.t_s, dtype=float)
    tt = np.asarray(traj.t_s, dtype=float)
    t0 = job.t_start_s if job.t_start_s is not None else max(float(ts[0]), float(tt[0]))
    t1 = job.t_end_s if job.t_end_s is not None else min(float(ts[-1]), float(tt[-1]),
                                                          vehicle.controlled_end_s)
    if not (tt[0] <= t0 < t1 <= tt[-1]):
        raise InputError(f"--t-start {t0:g} and --t-end {t1:g} s must satisfy {tt[0]:g} <= "
                         f"--t-start < --t-end <= {tt[-1]:g} s (the trajectory)")
    schedule.require_covers(t0, t1, schedule_name or "schedule")
    t = np.linspace(t0, t1, job.slices)
    chan_sec, chan = {}, {}
    if job.accelerometer_filter_hz:
        fa = float(job.accelerometer_filter_hz)
        sec = (FilterSection("low_pass_1", {"corner_hz": fa}) if job.accelerometer_damping is None
               else FilterSection("low_pass_2", {"freq_hz": fa,
                                                 "damping": float(job.accelerometer_damping)}))
        chan_sec["a_acc"] = (sec,)
        chan["a_acc"] = sec.build("--accelerometer-filter")
    disp = DEFAULT_DISPERSIONS if job.dispersions else DEFAULT_DISPERSIONS[:1]
    tpl = saturn_template(second_lead=job.second_lead)
    table = None
    if job.method == "windows":
        d = design_bending_filter(vehicle, schedule, t, template=tpl, channel_filters=chan,
                                  dispersions=disp, sample_time_s=job.sample_time_s,
                                  n_modes=job.n_modes, maxiter=job.maxiter,
                                  popsize=job.popsize, seed=job.seed,
                                  requirements=job.requirements)
        params, worst, meets = d.params, float(d.worst_slack), bool(d.meets)
        n_stable, n_loops = int(d.table["closed_loop_stable"].sum()), len(d.table["time_s"])
        n_eval = d.n_evaluations
        table = {k: np.where(np.isfinite(v), v, -999.0) for k, v in d.table.items()}
        index = ", ".join(d.dispersions)
    else:
        plants = dispersed_plants(vehicle, t, dispersions=disp, n_modes=job.n_modes)
        loops = [sampled_loops(lm, schedule, channel_filters=chan,
                               sample_time_s=job.sample_time_s) for lm in plants.values()]
        d = search_filter(loops, tpl, maxiter=job.maxiter, popsize=job.popsize,
                          seed=job.seed, requirements=job.requirements)
        params, worst = d.params, float(d.worst_slack)
        meets = bool(worst >= 0 and d.stable.all())
        n_stable, n_loops, n_eval = int(d.stable.sum()), int(d.stable.size), d.n_evaluations
        index = ", ".join(x.name for x in disp)
    ff = FilterFile(
        name=f"{vehicle.name}_bending_filter", forward=saturn_sections(params),
        channels=chan_sec, sample_time_s=float(job.sample_time_s),
        design={"tool": "lvctl filter-design", "vehicle": vehicle.name,
                "schedule": str(schedule_name), "slices": int(job.slices),
                "t_start_s": float(t0), "t_end_s": float(t1), "method": job.method,
                "dispersions": ", ".join(x.name for x in disp),
                "worst_slack": float(worst), "meets": meets, "closed_loops_stable": n_stable,
                "loops": n_loops, "evaluations": int(n_eval)})
    return FilterJobResult(filter_file=ff, table=table, dispersion_index=index, t_s=t,
                           worst_slack=float(worst), meets=meets, n_stable=n_stable,
                           n_loops=n_loops, n_evaluations=int(n_eval))
