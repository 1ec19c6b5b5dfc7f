"""One call per command: ``lvctl fly`` and ``lvctl td-margins``.

``fly_job``: plan, draws, winds, the Monte Carlo, with progress; ``td_margins_job``: plan,
checked times, the margins.

References
----------
.. [1] Hanson, J. M. and Beard, B. B. (2010), NASA TP-2010-216447 (Monte Carlo practice).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from lvctl.core.options import require_int, require_real, resolve_options
from lvctl.errors import InputError
from lvctl.flight.dispersions import draw_runs
from lvctl.flight.margins import TdMarginTable, td_margins
from lvctl.flight.montecarlo import MonteCarloOptions, MonteCarloResult, monte_carlo
from lvctl.flight.pitch import PitchPlan
from lvctl.flight.plan import FlightOptions, flight_plan
from lvctl.flight.runs import RunSet
from lvctl.flight.winds import run_winds
from lvctl.loads.crosswind import wind_components

__all__ = ["FlyJob", "fly_job", "td_margins_job", "turn_winds"]

_DIRECTION_STREAM = 0x77696E64  # the wind directions' own stream of the seed ("wind")


@dataclass(frozen=True)
class FlyJob:
    """What ``lvctl fly`` flies (all keyword, all optional).

    Attributes
    ----------
    runs : int
        Dispersed runs besides the nominal (0: only the nominal vehicle).
    seed : int
        Seed of every draw (dispersions, winds, sensor noise).
    dispersions : DispersionSpec, optional
        :func:`lvctl.flight.dispersions.read_dispersions`.
    winds : int or path-like, optional
        ``N`` synthetic profiles or a folder of measured ones (:func:`run_winds`).
    calm : bool
        Fly in calm air even when the pitch program was optimised through a mean wind
        (by default the nominal flies the program's design wind).
    monte_carlo : MonteCarloOptions
        Chunks, histories, scheduler, checkpoint folder.
    wind_direction_deg : float or "uniform", optional
        Direction the synthetic profiles (``winds = N``) blow from, clockwise seen from
        above from the flight direction (docs/conventions.md: 0 a headwind, 90 from the
        right): each profile's deviation from the design mean, ``W``, is flown as
        ``W cos d`` in the plane (about the mean) and ``W sin d`` across it (the yaw plane
        of a three-axis flight). ``"uniform"``: each dispersed run draws its direction
        uniformly in [-180, 180) deg (its own stream of ``seed``: run ``i`` draws the same
        direction whatever the number of runs). None: in the plane.
    """

    runs: int = 0
    seed: int = 0
    dispersions: object = None
    winds: object = None
    calm: bool = False
    monte_carlo: MonteCarloOptions = MonteCarloOptions()
    wind_direction_deg: float | None = None

    def __post_init__(self):
        require_int("FlyJob", "runs", self.runs, 0)
        require_int("FlyJob", "seed", self.seed, 0)
        if self.wind_direction_deg is not None and self.wind_direction_deg != "uniform":
            require_real("FlyJob", "wind_direction_deg", self.wind_direction_deg)


def fly_job(vehicle, pitch: PitchPlan, schedule, *, filter=None, job: FlyJob | None = None,
            flight: FlightOptions | None = None, progress=None,
            **changes) -> tuple[MonteCarloResult, list[str]]:
    """Fly the nominal vehicle and ``job.runs`` dispersed ones; return the result and notes.

    Parameters
    ----------
    vehicle : lvctl.vehicle.Vehicle
    pitch : PitchPlan
    schedule : GainSchedule
    filter : FilterFile, optional
    job : FlyJob, optional
    flight : FlightOptions, optional
        The plan's options (sample time, delay, modes, guidance, ...).
    progress : callable, optional
        ``progress(runs_done, runs_total)``.
    **changes
        Fields of :class:`FlyJob` overriding ``job``.

    Returns
    -------
    (MonteCarloResult, list of str)
        The runs, and notes for the user (what the nominal flies in, how winds cycle).

    Raises
    ------
    lvctl.InputError
        Dispersed runs with nothing to disperse; a wind direction for measured profiles.

    References
    ----------
    Hanson & Beard (2010), NASA TP-2010-216447; NASA SP-8035 (1970): the wind's direction
    relative to the flight plane.
    """
    j = resolve_options(FlyJob, job, changes, where="fly_job")
    notes = []
    plan = flight_plan(vehicle, pitch, schedule, filter=filter, options=flight)
    n = j.runs + 1
    if j.runs > 0 and j.dispersions is None and j.winds is None:
        raise InputError(f"--runs {j.runs}: nothing disperses the runs; give --dispersions "
                         "FILE and/or --winds N|DIR")
    mean = None if j.calm else pitch.design_wind
    if mean is not None:
        notes.append(f"the nominal flies the mean wind {pitch.path} was optimised through "
                     "(--calm: calm air)")
    if j.dispersions is not None and j.runs > 0:
        runs, draws = draw_runs(j.dispersions, plan, n, seed=j.seed)
    else:
        runs, draws = RunSet(n=n), {}
    if j.winds is not None and j.runs > 0:
        az = np.degrees(vehicle.mission.launch_azimuth_rad) if vehicle.mission else 90.0
        alt, w, labels, wnote = _winds(j.winds, n, j.seed, az, mean)
        if j.wind_direction_deg is not None:
            if not isinstance(j.winds, int | np.integer):
                raise InputError("--wind-direction-deg turns synthetic profiles (--winds N); "
                                 "measured profiles are flown as measured, in the plane")
            d = (np.random.default_rng([j.seed, _DIRECTION_STREAM]).uniform(-180.0, 180.0, n - 1)
                 if j.wind_direction_deg == "uniform"
                 else np.full(n - 1, float(j.wind_direction_deg)))
            w, cross = turn_winds(w, d)
            runs = dataclasses.replace(runs, crosswind_m_s=cross, wind_altitude_m=alt)
            draws = {**draws, "wind_direction_deg": np.concatenate([[0.0], d])}
            if plan.lateral is None:
                notes.append("a pitch-plane flight: the crosswind part of the winds is not "
                             "flown (--axes all flies it)")
        runs = dataclasses.replace(runs, wind_altitude_m=alt, wind_m_s=w)
        n_prof = max(1, sum("(repeat" not in str(lab) for lab in labels[1:]))
        prof = np.concatenate([[-1.0], np.arange(n - 1) % n_prof])  # -1: the nominal's
        draws = {**draws, "wind_profile": prof}
        if wnote:
            notes.append(wnote)
    elif mean is not None:
        runs = dataclasses.replace(runs, wind_altitude_m=mean[0], wind_m_s=mean[1])
    if j.wind_direction_deg is not None and (j.winds is None or j.runs == 0):
        notes.append("--wind-direction-deg: no wind profiles are flown (give --winds N and "
                     "--runs): the nominal flies the design mean wind, in the plane")
    res = monte_carlo(plan, runs, draws=draws, options=j.monte_carlo, progress=progress)
    return res, notes


def td_margins_job(vehicle, pitch: PitchPlan, schedule, *, times_s, filter=None,
                   flight: FlightOptions | None = None, time_varying: bool = True,
                   progress=None, times_option: str = "times_s",
                   source: str = "") -> TdMarginTable:
    """The time-domain margins of ``lvctl td-margins``: the plan, the times checked, the table.

    Parameters
    ----------
    vehicle : lvctl.vehicle.Vehicle
    pitch : PitchPlan
    schedule : lvctl.autopilot.GainSchedule
    times_s : sequence of float
        Flight times; each must lie in the flight (checked before any work).
    filter : lvctl.design.filter_file.FilterFile, optional
    flight : FlightOptions, optional
    time_varying : bool
        Also search along the time-varying flight (the ``_tv`` columns).
    progress : callable, optional
        ``progress(i, n)`` after each time.
    times_option, source : str
        How the caller names the times (e.g. ``"--times"``) and the program flown, in the
        error of a time outside the flight.

    Returns
    -------
    TdMarginTable

    Raises
    ------
    lvctl.InputError
        A time outside the flight, naming ``times_option`` and ``source``.

    References
    ----------
    Baron (1961); Mori (1999), section 5 (:func:`lvctl.flight.td_margins`).
    """
    plan = flight_plan(vehicle, pitch, schedule, filter=filter,
                       options=flight if flight is not None else FlightOptions())
    lo = float(plan.grid_s[1]) if plan.grid_s.size > 1 else 0.0
    bad = [float(x) for x in times_s if not lo <= float(x) <= plan.t_end_s]
    if bad:  # before the work, naming the option
        raise InputError(f"{times_option} {bad[0]:g}: outside the flight {lo:g}-"
                         f"{plan.t_end_s:g} s" + (f" ({source})" if source else ""))
    return td_margins(plan, list(times_s), time_varying=time_varying, progress=progress)


def _winds(source, n, seed, az, mean):
    alt, w, labels = run_winds(source, n_runs=n, seed=seed, azimuth_deg=az, mean=mean)
    rep = sum("(repeat" in str(lab) for lab in labels)
    note = (f"{rep} of the {n - 1} dispersed runs repeat a wind profile (fewer profiles "
            "than runs)") if rep else ""
    return alt, w, labels, note


def turn_winds(wind_m_s, direction_deg: float) -> tuple[np.ndarray, np.ndarray]:
    """The runs' winds blown from a direction: in-plane and crosswind profiles.

    Parameters
    ----------
    wind_m_s : ndarray, shape (n_alt, n)
        In-plane winds of :func:`run_winds`: column 0 the design mean (or calm), the others
        the mean plus each profile's deviation ``W``.
    direction_deg : float or array_like, shape (n - 1,)
        Direction the deviations blow from, clockwise seen from above from the flight
        direction (docs/conventions.md); one for all, or one per profile column.

    Returns
    -------
    in_plane, crosswind : ndarray, shape (n_alt, n)
        ``mean + W cos d`` (positive uprange) and ``W sin d`` along ``+y``; column 0 the
        mean and no crosswind.

    References
    ----------
    NASA SP-8035 (1970): the wind's direction relative to the flight plane.
    """
    w = np.asarray(wind_m_s, dtype=float)
    along, across = wind_components(w[:, 1:] - w[:, :1], np.radians(direction_deg))
    return (np.concatenate([w[:, :1], w[:, :1] + along], axis=1),
            np.concatenate([np.zeros((w.shape[0], 1)), across], axis=1))
