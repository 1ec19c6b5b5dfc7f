"""Dispersion files and the dispersed runs of a Monte Carlo flight.

A dispersion file (:mod:`lvctl.flight.dispersion_file`, whose names are re-exported here)
gives a distribution for each uncertain quantity, sensor noise and failure cases;
:func:`draw_runs` draws the runs of a :class:`lvctl.flight.FlightPlan` from it, run 0
the nominal vehicle, as a :class:`lvctl.flight.RunSet` and a table of the draws.

References
----------
.. [1] Hanson, J. M. and Beard, B. B. (2010), "Applying Monte Carlo Simulation to Launch
   Vehicle Design and Requirements Analysis", NASA/TP-2010-216447, NASA Marshall Space
   Flight Center; J. Spacecraft and Rockets 49(1), 2012, doi:10.2514/1.52910: dispersed
   vehicle, environment and failure cases flown as one Monte Carlo set.
.. [2] Ryan, R. S. and Scoggins, J. R. (1966), section III: the vehicle flown through every
   profile of an ensemble, exceedances counted.
"""

from __future__ import annotations

import numpy as np

from lvctl.errors import InputError
from lvctl.flight.dispersion_file import (
    FACTORS,
    FAILURE_KINDS,
    FORMAT,
    MAX_LENGTH_FRACTION,
    OFFSETS,
    SENSORS,
    VERSION,
    DispersionSpec,
    Distribution,
    Failure,
    _Problems,
    example_dispersions_path,
    read_dispersions,
)
from lvctl.flight.runs import RunSet

__all__ = ["FORMAT", "VERSION", "FACTORS", "OFFSETS", "SENSORS", "FAILURE_KINDS",
           "Distribution", "Failure", "DispersionSpec", "read_dispersions", "draw_runs",
           "example_dispersions_path"]

MAX_RUNS = 1_000_000
#: Columns of the sensor biases in the draws (the rows of ``RunSet.sensor_bias``).
BIAS_COLUMNS = ("theta_gyro_bias_rad", "q_gyro_bias_rad_s", "a_acc_bias_m_s2",
                "alpha_bias_rad")
#: Failure columns of the draws and their values in a run without a failure.
#: (The times are -1 without a failure, as ``lost_at_s`` in the Monte Carlo's tables: a
#: CSV of lvctl holds finite numbers only.)
_FAILURE_COLUMNS = {"failure_code": 0.0, "failure_t_s": -1.0, "actuator_stuck_t_s": -1.0,
                    "engine_out_t_s": -1.0, "rate_limit_factor": 1.0,
                    "failure_bandwidth_factor": 1.0, "engine_out_thrust_loss": 0.0,
                    "engine_out_control_loss": 0.0}
# one random stream per quantity, in this order (a new quantity goes at the end)
_STREAMS = (*FACTORS, "x_cg", "x_cp", "thrust_misalignment", *(f"bias_{s}" for s in SENSORS),
            "failure", "failure_t", "noise", "roll_misalignment")


def _check_for_plan(spec: DispersionSpec, plan) -> None:
    """What the file asks that this vehicle and flight cannot give (naming the file)."""
    veh, t_end, problems = plan.vehicle, float(plan.t_end_s), _Problems()
    for name, frac in MAX_LENGTH_FRACTION.items():
        d, cap = spec.offsets.get(name), frac * float(veh.geometry.length_m)
        if d is not None and d.std > cap:
            problems.add(f"offsets.{name}.{'sigma' if d.kind == 'normal' else 'half_width'}",
                         d.scale, f"a 1-sigma above {frac:g} of the length of {veh.name} "
                                  f"({cap:.3g} m) is not plausible")
    for f in spec.failures:
        where = f"failure[{f.index}]"
        if f.t_s is not None and f.t_s[0] > t_end:
            problems.add(f"{where}.t_s", f.t_s[0], f"after the end of the flight ({t_end:g} "
                                                   "s): the failure would never happen")
        if f.kind != "engine_out" or f.t_s[0] > t_end:
            continue
        k = veh.stage_index(f.t_s[0])
        st, fg = veh.stages[k], float(veh.stages[k].gimballed_fraction)
        nxt = veh.stages[k + 1] if k + 1 < len(veh.stages) else None
        if k != veh.stage_index(min(f.t_s[1], t_end)):
            problems.add(f"{where}.t_s", list(f.t_s), f"spans a staging of {veh.name}: one "
                                                      "stage's engines per failure")
        elif nxt is not None and t_end > nxt.t_ignition_s:
            problems.add(f"{where}.t_s", f.t_s[0], f"the flight goes on past stage {st.name!r} "
                         f"into {nxt.name!r} (ignition {nxt.t_ignition_s:g} s), and "
                         "lvctl.flight.fly keeps an engine out to the end of the flight: end "
                         "the flight at the staging (t_end_s)")
        elif fg >= 1.0 - 1e-9 and f.engines is None:
            problems.append(
                f"{where} (engine_out): stage {st.name!r} of {veh.name} gimbals all its thrust "
                "(gimballed_fraction = 1) and a vehicle file records no engine count: it may "
                "be a single gimballed engine, which cannot lose an engine and fly on. If the "
                "stage has N >= 2 engines, say so with engines = N")
        elif fg * f.control_loss > f.thrust_loss + 1e-9:
            problems.add(f"{where}.control_loss", f.control_loss,
                         f"loses {fg * f.control_loss:.3g} of the thrust of stage {st.name!r} "
                         f"(gimballed_fraction {fg:g}) as gimballed thrust, more than "
                         f"thrust_loss = {f.thrust_loss:g}")
        elif fg * (1.0 - f.control_loss) > 1.0 - f.thrust_loss + 1e-9:
            problems.add(f"{where}.thrust_loss", f.thrust_loss,
                         f"leaves less thrust ({1 - f.thrust_loss:.3g}) than gimballed thrust "
                         f"({fg * (1 - f.control_loss):.3g}) on stage {st.name!r}: the lost "
                         "engines must include gimballed ones (raise control_loss)")
    problems.raise_any(spec.path)


def draw_runs(spec: DispersionSpec, plan, n_runs: int, *, seed: int,
              winds: tuple | None = None):
    """Draw ``n_runs`` dispersed runs of a flight plan, run 0 the nominal vehicle.

    Each quantity draws from its own child stream of ``numpy.random.default_rng(seed)``
    (``spawn``, a fixed order): adding a quantity to the file leaves the others' draws
    alone, and run ``i`` draws the same whatever ``n_runs``. One uniform number per run
    picks at most one failure. How the draws reach the flight (rows of ``plan.P``,
    :func:`lvctl.models.flex.parameter_index`): ``mass`` sets ``mass_scale``, adds
    ``(f - 1) m_liftoff`` to row ``m`` (the flight's mass state burns the nominal flow from
    the dispersed lift-off mass) and scales row ``I``; ``inertia`` row ``I``; ``thrust``,
    ``isp``, ``cn_alpha`` ``thrust_scale``, ``isp_scale``, ``cn_scale``; ``mode_freq``,
    ``mode_damping`` rows ``w``, ``zt`` (every mode the same factor); ``mode_slope`` the
    slopes at the sensors ``dpt``, ``dpr``, ``dpa``; ``slosh_freq``, ``slosh_damping`` rows
    ``sw``, ``sz``; ``actuator_bandwidth`` (and ``actuator_slow``'s ``bandwidth_factor``)
    rows ``Kr``, ``we``, the servo's response scaled in frequency; ``x_cg`` row ``xcg`` and
    the opposite offset on ``sxr`` (slosh stations are relative to it); ``x_cp`` row
    ``xcp`` (the distribution of the modal and load aerodynamic terms kept).

    Parameters
    ----------
    spec : DispersionSpec
        From :func:`read_dispersions`.
    plan : lvctl.flight.FlightPlan
    n_runs : int
        Number of runs, the nominal one included (1 to 1,000,000).
    seed : int
        Seed (>= 0) of the draws and of the flight's sensor noise.
    winds : tuple, optional
        ``(altitude_m, wind_m_s[, labels])`` of :func:`lvctl.flight.winds.run_winds`.

    Returns
    -------
    runs : lvctl.flight.RunSet
    draws : dict of str to ndarray, shape (n_runs,)
        What each run drew, every column a number (``lvctl.io.write_table``): ``run``;
        ``<factor>_factor`` (1 nominal); ``x_cg_offset_m``, ``x_cp_offset_m``,
        ``thrust_misalignment_rad``, ``roll_misalignment_rad``; ``theta_gyro_bias_rad``,
        ``q_gyro_bias_rad_s``, ``a_acc_bias_m_s2``, ``alpha_bias_rad``; ``failure_code``
        (0 none, ``i + 1`` for ``failure[i]``, :meth:`DispersionSpec.failure_legend`),
        ``failure_t_s``, ``actuator_stuck_t_s``, ``engine_out_t_s`` (-1: none),
        ``rate_limit_factor``, ``failure_bandwidth_factor``, ``engine_out_thrust_loss``,
        ``engine_out_control_loss``.

    Raises
    ------
    lvctl.InputError
        A bad ``n_runs``, ``seed`` or ``winds``; naming the file: an offset implausibly
        large for the vehicle, a failure after the flight, an engine out the vehicle cannot
        have (a single gimballed engine, losses that do not fit its gimballed share of the
        thrust, a flight on past the stage).

    References
    ----------
    Hanson and Beard (2010), NASA/TP-2010-216447: the Monte Carlo set of dispersed runs.
    """
    for name, v, lo, hi in (("n_runs", n_runs, 1, MAX_RUNS), ("seed", seed, 0, 2**63 - 1)):
        if isinstance(v, bool) or not isinstance(v, int | np.integer) or not lo <= v <= hi:
            raise InputError(f"draw_runs: {name} = {v!r} must be an integer from {lo} to {hi}")
    n = int(n_runs)
    _check_for_plan(spec, plan)
    rngs = dict(zip(_STREAMS, np.random.default_rng(int(seed)).spawn(len(_STREAMS)),
                    strict=True))

    def draw(dist: Distribution | None, stream: str) -> np.ndarray:
        x = np.zeros(n) if dist is None else dist.sample(rngs[stream], n)
        x[0] = 0.0
        return x

    d = {"run": np.arange(n, dtype=float)}
    d.update({f"{k}_factor": 1.0 + draw(spec.factors.get(k), k) for k in FACTORS})
    length = float(plan.vehicle.geometry.length_m)
    for q in ("x_cg", "x_cp"):
        frac = spec.offsets.get(f"{q}_length_fraction")
        d[f"{q}_offset_m"] = (length * draw(frac, q) if frac is not None
                              else draw(spec.offsets.get(f"{q}_m"), q))
    d["thrust_misalignment_rad"] = draw(spec.offsets.get("thrust_misalignment_rad"),
                                        "thrust_misalignment")
    d["roll_misalignment_rad"] = draw(spec.offsets.get("roll_misalignment_rad"),
                                      "roll_misalignment")
    for s, col in zip(SENSORS, BIAS_COLUMNS, strict=True):
        d[col] = draw(spec.sensor_bias.get(s), f"bias_{s}")
    d.update({k: np.full(n, v) for k, v in _FAILURE_COLUMNS.items()})
    u, ut = rngs["failure"].random(n), rngs["failure_t"].random(n)
    pick = np.searchsorted(np.cumsum([fl.probability for fl in spec.failures]), u, "right")
    pick[0] = len(spec.failures)
    for j, fl in enumerate(spec.failures):
        sel = pick == j
        d["failure_code"][sel] = j + 1
        if fl.t_s is not None:
            d["failure_t_s"][sel] = fl.t_s[0] + ut[sel] * (fl.t_s[1] - fl.t_s[0])
        if fl.kind == "actuator_stuck":
            d["actuator_stuck_t_s"][sel] = d["failure_t_s"][sel]
        elif fl.kind == "actuator_slow":
            d["rate_limit_factor"][sel] = fl.rate_limit_factor
            d["failure_bandwidth_factor"][sel] = fl.bandwidth_factor
        else:
            d["engine_out_t_s"][sel] = d["failure_t_s"][sel]
            d["engine_out_thrust_loss"][sel] = fl.thrust_loss
            d["engine_out_control_loss"][sel] = fl.control_loss
    f = {k: d[f"{k}_factor"] for k in FACTORS}
    idx = plan.index
    p_scale = np.ones((int(np.asarray(plan.P).shape[0]), n))
    p_offset = np.zeros_like(p_scale)
    p_offset[idx["m"]] += (f["mass"] - 1.0) * float(plan.vehicle.liftoff_mass_kg)
    for rows, factor in ((("I",), f["mass"] * f["inertia"]), (("w",), f["mode_freq"]),
                         (("zt",), f["mode_damping"]), (("dpt", "dpr", "dpa"), f["mode_slope"]),
                         (("sw",), f["slosh_freq"]), (("sz",), f["slosh_damping"]),
                         (("Kr", "we"), f["actuator_bandwidth"] * d["failure_bandwidth_factor"])):
        for row in rows:
            p_scale[idx[row]] *= factor
    p_offset[idx["xcg"]] += d["x_cg_offset_m"]
    p_offset[idx["sxr"]] -= d["x_cg_offset_m"]
    p_offset[idx["xcp"]] += d["x_cp_offset_m"]
    noise = np.zeros((4, n))
    noise[:, 1:] = np.array([spec.sensor_noise.get(s, 0.0) for s in SENSORS])[:, None]
    wind = {}
    if winds is not None:
        h, w = np.asarray(winds[0], dtype=float), np.asarray(winds[1], dtype=float)
        if w.ndim != 2 or w.shape[1] != n:
            raise InputError(f"draw_runs: winds has wind_m_s of shape {w.shape}, need "
                             f"(n_alt, {n}) for {n} runs")
        wind = {"wind_altitude_m": h, "wind_m_s": w}
    stuck, eo_t = (np.where(d[k] < 0, np.inf, d[k]) for k in ("actuator_stuck_t_s",
                                                              "engine_out_t_s"))
    runs = RunSet(
        n=n, p_scale=p_scale, p_offset=p_offset, mass_scale=f["mass"],
        thrust_scale=f["thrust"], isp_scale=f["isp"], cn_scale=f["cn_alpha"],
        misalign_rad=d["thrust_misalignment_rad"], roll_misalign_rad=d["roll_misalignment_rad"],
        rate_limit_scale=d["rate_limit_factor"],
        stuck_at_s=stuck, engine_out_at_s=eo_t,
        engine_out_thrust_loss=d["engine_out_thrust_loss"],
        engine_out_control_loss=d["engine_out_control_loss"],
        sensor_bias=np.stack([d[c] for c in BIAS_COLUMNS]), sensor_noise=noise,
        seed=int(rngs["noise"].integers(0, 2**63 - 1)), **wind)
    return runs, d
