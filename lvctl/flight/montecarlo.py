"""Dispersed Monte Carlo: many nonlinear flights, their peaks, burnout states and failures.

The runs are flown in chunks (all runs of a chunk in one vectorised flight,
:func:`lvctl.flight.fly`); the chunks run in this process or, with ``scheduler=``, on a
Dask cluster, where every worker rebuilds the same plan from the same inputs: the two
give the same numbers bit for bit (same chunks, same compiled code). With a checkpoint
folder each finished chunk is kept (atomically), so a stopped run continues where it
stopped.

A run *fails* when it is lost (:mod:`lvctl.flight.simulate`), when its gimbal command sat
on the position limit, or when its largest ``q alpha`` passed the vehicle's
``mission.max_q_alpha_Pa_rad``.

References
----------
.. [1] Hanson, J. M. and Beard, B. B. (2010), "Applying Monte Carlo simulation to launch
   vehicle design and requirements analysis", NASA TP-2010-216447.
.. [2] Mori (1999), section 5; Sleeper (1966), pp. 9-13.
"""

from __future__ import annotations

import hashlib
import math
import pickle
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lvctl.core.options import require_int, require_real, resolve_options
from lvctl.flight.kernel import threads
from lvctl.flight.lateral_fly import lateral_columns
from lvctl.flight.plan import FlightPlan, flight_plan
from lvctl.flight.runs import RunSet
from lvctl.flight.simulate import FlightResult, fly
from lvctl.io import atomic_write
from lvctl.loads.distributed import chunk_bounds, dask_client

__all__ = ["MonteCarloOptions", "MonteCarloResult", "monte_carlo", "PERCENTILES",
           "FlightRecipe"]

#: Percentiles of ``percentiles.csv`` (the 3-sigma pair, 1, 5, 50, 95, 99).
PERCENTILES = (0.135, 1.0, 5.0, 50.0, 95.0, 99.0, 99.865)


@dataclass(frozen=True)
class MonteCarloOptions:
    """Options of :func:`monte_carlo` (all keyword, all optional).

    Attributes
    ----------
    chunk_runs : int
        Runs flown together (memory grows with it).
    record_every_s : float
        Spacing of the recorded histories (the envelopes).
    scheduler : str or dask.distributed.Client, optional
        Run the chunks on a Dask cluster.
    workers : int, optional
        Local worker processes (default: the cores this process may use, at most one per
        chunk; 1: this process). Each rebuilds the plan and flies whole chunks, so the
        numbers are the same for any number of workers.
    checkpoint_dir : path-like, optional
        Keep each finished chunk there; a later call with the same inputs continues.
    """

    chunk_runs: int = 250
    record_every_s: float = 0.5
    scheduler: object = None
    workers: int | None = None
    checkpoint_dir: object = None

    def __post_init__(self):
        require_int("MonteCarloOptions", "chunk_runs", self.chunk_runs, 1)
        if self.workers is not None:
            require_int("MonteCarloOptions", "workers", self.workers, 1)
        require_real("MonteCarloOptions", "record_every_s", self.record_every_s, lo=0.0,
                     strict=True)


@dataclass(frozen=True, eq=False)
class FlightRecipe:
    """The inputs of a plan (picklable: what a Dask worker rebuilds the plan from)."""

    vehicle: object
    pitch: object
    schedule: object
    filter_file: object
    options: object

    def plan(self) -> FlightPlan:
        """Build (or reuse, in this process) the plan."""
        key = hashlib.sha256(pickle.dumps(self)).hexdigest()
        if key not in _PLANS:
            if len(_PLANS) > 4:
                _PLANS.clear()
            _PLANS[key] = flight_plan(self.vehicle, self.pitch, self.schedule,
                                      filter=self.filter_file, options=self.options)
        return _PLANS[key]


_PLANS: dict = {}


@dataclass(frozen=True, eq=False)
class MonteCarloResult:
    """Every run's peaks, burnout state and failures, and the recorded histories.

    Attributes
    ----------
    flights : FlightResult
        All runs (histories at ``record_every_s``).
    draws : dict of str to ndarray
        What each run drew (dispersions, wind profile index, failure cases).
    failed : ndarray of bool
    reasons : tuple of str
        Why each run failed ("" when it did not).
    target : dict
        The pitch program's state at the end of the flight.
    limits : dict
        ``q_alpha_Pa_rad``, ``gimbal_rad``, ``gimbal_rate_rad_s``.
    """

    flights: FlightResult
    draws: dict
    failed: np.ndarray
    reasons: tuple
    target: dict
    limits: dict

    def runs_table(self) -> dict[str, np.ndarray]:
        """``runs.csv``: a row per run, peaks and burnout states with units in the names."""
        f = self.flights
        cols = {"run": np.arange(f.n, dtype=float),
                "max_q_alpha_Pa_rad": f.peaks["q_alpha_Pa_rad"],
                "max_alpha_deg": np.degrees(f.peaks["alpha_rad"]),
                "max_gimbal_deg": np.degrees(f.peaks["beta_rad"]),
                "max_gimbal_rate_deg_s": np.degrees(f.peaks["beta_dot_rad_s"]),
                "max_q_Pa": f.peaks["q_Pa"],
                "time_on_position_limit_s": f.time_on_limits_s["position"],
                "time_on_rate_limit_s": f.time_on_limits_s["rate"]}
        for nm in f.peaks:
            if nm.startswith("M_"):
                cols[f"max_{nm}_Nm"] = f.peaks[nm]
        for nm in f.peaks:
            if nm.startswith("Peq_"):
                cols[f"min_{nm}_N"] = f.peaks[nm]
        cols.update(lateral_columns(f))  # three-axis flights: yaw, roll, mixing
        cols.update({
            "burnout_altitude_m": f.final["altitude_m"],
            "burnout_speed_m_s": f.final["speed_m_s"],
            "burnout_gamma_deg": np.degrees(f.final["gamma_rad"]),
            "burnout_downrange_m": f.final["downrange_m"],
            "burnout_mass_kg": f.final["mass_kg"],
            "burnout_drift_m": f.final["z_m"],
            "lost_at_s": np.where(np.isfinite(f.lost_at_s), f.lost_at_s, -1.0),
            "failed": self.failed.astype(float)})
        for k, v in self.draws.items():
            if k not in cols:
                cols[k] = np.asarray(v, dtype=float)
        return cols

    def percentiles(self) -> dict[str, np.ndarray]:
        """``percentiles.csv``: :data:`PERCENTILES` of every column of :meth:`runs_table`."""
        tab = self.runs_table()
        skip = {"run", "failed", "lost_at_s"} | set(self.draws)
        ok = ~np.isfinite(self.flights.lost_at_s)
        out = {"percentile": np.array(PERCENTILES)}
        for k, v in tab.items():
            if k in skip:
                continue
            vv = v[ok] if np.any(ok) else v
            out[k] = np.percentile(vv, PERCENTILES)
        return out

    def summary(self) -> str:
        """Plain-text summary: worst cases, failures."""
        f = self.flights
        lines = [f"{f.n} runs, {int(self.failed.sum())} failed, "
                 f"{int(np.isfinite(f.lost_at_s).sum())} lost"]
        tab = self.runs_table()
        for k in ("max_q_alpha_Pa_rad", "max_gimbal_deg", "max_gimbal_rate_deg_s",
                  "max_alpha_deg", "burnout_altitude_m", "burnout_speed_m_s",
                  "burnout_gamma_deg", "max_q_alpha_total_Pa_rad", "max_yaw_gimbal_deg",
                  "max_sideslip_deg", "max_lateral_drift_m", "max_roll_deg",
                  "max_roll_rate_deg_s"):
            if k not in tab:
                continue
            v = tab[k]
            lines.append(f"  {k:26s} nominal {v[0]:12.5g}   median {np.median(v):12.5g}   "
                         f"worst {np.max(np.abs(v)) if k.startswith('max') else np.min(v):12.5g}")
        for i in np.flatnonzero(self.failed)[:20]:
            lines.append(f"  run {i}: {self.reasons[i]}")
        if self.failed.sum() > 20:
            lines.append(f"  ... and {int(self.failed.sum()) - 20} more (runs.csv)")
        return "\n".join(lines)


def _judge(res: FlightResult, limits: dict) -> tuple[np.ndarray, tuple]:
    reasons = []
    for i in range(res.n):
        why = []
        if np.isfinite(res.lost_at_s[i]):
            why.append(f"lost at {res.lost_at_s[i]:.2f} s")
        if res.time_on_limits_s["position"][i] > 0:
            why.append(f"gimbal on its {math.degrees(limits['gimbal_rad']):.3g} deg limit "
                       f"for {res.time_on_limits_s['position'][i]:.3g} s")
        if res.time_on_limits_s.get("mixing", np.zeros(res.n))[i] > 0:
            why.append("engines on their position limit (the mixing scaled the commands) "
                       f"for {res.time_on_limits_s['mixing'][i]:.3g} s")
        qa = res.peaks.get("q_alpha_total_Pa_rad", res.peaks["q_alpha_Pa_rad"])[i]
        if limits.get("q_alpha_Pa_rad") and qa > limits["q_alpha_Pa_rad"]:
            why.append(f"q alpha {qa:.4g} Pa rad over the limit "
                       f"{limits['q_alpha_Pa_rad']:.4g}")
        reasons.append("; ".join(why))
    return np.array([bool(r) for r in reasons]), tuple(reasons)


def _concat(parts: list[FlightResult]) -> FlightResult:
    if len(parts) == 1:
        return parts[0]

    def cat(dicts):
        return {k: np.concatenate([d[k] for d in dicts], axis=-1) for k in dicts[0]}

    p0 = parts[0]
    return FlightResult(
        t_s=p0.t_s, outputs=cat([p.outputs for p in parts]), peaks=cat([p.peaks for p in parts]),
        final=cat([p.final for p in parts]),
        time_on_limits_s=cat([p.time_on_limits_s for p in parts]),
        lost_at_s=np.concatenate([p.lost_at_s for p in parts]), t_end_s=p0.t_end_s,
        compiled=p0.compiled)


def _quiet_worker() -> None:
    """A worker leaves Ctrl-C to its parent (which stops the pool): no traceback of its own."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


_SHARED: dict = {}  # the plan a forked worker inherits


def _fly_task(task):
    i, recipe, runs, every = task
    return i, _fly_chunk(recipe if recipe is not None else _SHARED["plan"], runs, every)


def _fly_chunk(recipe_or_plan, runs: RunSet, record_every_s: float) -> FlightResult:
    plan = recipe_or_plan.plan() if isinstance(recipe_or_plan, FlightRecipe) else recipe_or_plan
    return fly(plan, runs, record_every_s=record_every_s)


def monte_carlo(plan: FlightPlan, runs: RunSet, *, draws: dict | None = None,
                options: MonteCarloOptions | None = None, progress=None,
                **changes) -> MonteCarloResult:
    """Fly every run of ``runs``; peaks, burnout states, failures, histories.

    Parameters
    ----------
    plan : FlightPlan
    runs : RunSet
        The dispersed runs (e.g. :func:`lvctl.flight.dispersions.draw_runs` with winds).
    draws : dict, optional
        What each run drew (written beside its results).
    options : MonteCarloOptions, optional
    progress : callable, optional
        ``progress(runs_done, runs_total)`` after each chunk.
    **changes
        Fields of :class:`MonteCarloOptions` overriding ``options``.

    Returns
    -------
    MonteCarloResult

    References
    ----------
    Hanson & Beard (2010), NASA TP-2010-216447.
    """
    o = resolve_options(MonteCarloOptions, options, changes, where="monte_carlo")
    bounds = chunk_bounds(runs.n, o.chunk_runs)
    parts: list = [None] * len(bounds)
    ck = None
    if o.checkpoint_dir is not None:
        ck = Path(o.checkpoint_dir)
        ck.mkdir(parents=True, exist_ok=True)
        tag = hashlib.sha256(pickle.dumps((
            plan.vehicle, plan.pitch, plan.schedule, plan.filter_file, plan.sample_time_s,
            plan.delay_s, plan.n_modes, plan.slosh, runs, o.record_every_s,
            o.chunk_runs, plan.options))).hexdigest()[:16]  # the options too (guidance)
        for i, (a, b) in enumerate(bounds):
            f = ck / f"chunk_{tag}_{a}_{b}.pkl"
            if f.exists():
                try:
                    parts[i] = pickle.loads(f.read_bytes())
                except (OSError, pickle.UnpicklingError, EOFError):
                    parts[i] = None
    todo = [i for i, p in enumerate(parts) if p is None]
    done = runs.n - sum(b - a for i, (a, b) in enumerate(bounds) if i in todo)
    if progress is not None and done:
        progress(done, runs.n)

    def keep(i, res):
        parts[i] = res
        if ck is not None:
            a, b = bounds[i]
            with atomic_write(ck / f"chunk_{tag}_{a}_{b}.pkl", mode="wb") as fh:
                fh.write(pickle.dumps(res))

    if o.scheduler is not None and todo:
        client, own = dask_client(o.scheduler)
        try:
            recipe = FlightRecipe(plan.vehicle, plan.pitch, plan.schedule, plan.filter_file,
                                  plan.options)
            rf = client.scatter(recipe, broadcast=True, hash=False)
            futs = {client.submit(_fly_chunk, rf, runs.take(np.arange(*bounds[i])),
                                  o.record_every_s, pure=False): i for i in todo}
            from dask.distributed import as_completed

            for fut in as_completed(list(futs)):
                i = futs[fut]
                keep(i, fut.result())
                done += bounds[i][1] - bounds[i][0]
                if progress is not None:
                    progress(done, runs.n)
        finally:
            if own:
                client.close()
    else:
        workers = min(o.workers or threads(), len(todo))
        if workers > 1:
            import multiprocessing as mp

            # fork where the system has it: the workers inherit the plan (nothing rebuilt,
            # the caller's script is not re-imported); spawn elsewhere (a script must then
            # guard its work with if __name__ == "__main__")
            fork = "fork" in mp.get_all_start_methods()
            recipe = plan if fork else FlightRecipe(plan.vehicle, plan.pitch, plan.schedule,
                                                    plan.filter_file, plan.options)
            _SHARED["plan"] = plan
            tasks = [(i, None if fork else recipe, runs.take(np.arange(*bounds[i])),
                      o.record_every_s) for i in todo]
            pool = mp.get_context("fork" if fork else "spawn").Pool(
                workers, initializer=_quiet_worker)
            try:
                for i, res in pool.imap_unordered(_fly_task, tasks):
                    keep(i, res)
                    done += bounds[i][1] - bounds[i][0]
                    if progress is not None:
                        progress(done, runs.n)
                pool.close()
            finally:
                pool.terminate()  # Ctrl-C or a failure: no worker flies on
                pool.join()
                _SHARED.clear()
        else:
            for i in todo:
                keep(i, _fly_chunk(plan, runs.take(np.arange(*bounds[i])), o.record_every_s))
                done += bounds[i][1] - bounds[i][0]
                if progress is not None:
                    progress(done, runs.n)
    res = _concat(parts)
    limits = {"q_alpha_Pa_rad": getattr(plan.vehicle.mission, "max_q_alpha_Pa_rad", None)
              if plan.vehicle.mission is not None else None,
              "gimbal_rad": plan.position_limit_rad,
              "gimbal_rate_rad_s": plan.rate_limit_rad_s}
    failed, reasons = _judge(res, limits)
    return MonteCarloResult(flights=res, draws=dict(draws or {}), failed=failed,
                            reasons=reasons, target=plan.pitch.state_at(res.t_end_s),
                            limits=limits)
