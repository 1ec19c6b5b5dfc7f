"""Zero-lift-turn ascent optimisation: lift-off to burnout or orbit injection.

:func:`optimise_ascent` sets up the guidance phases of Mori (1999) section 3 (vertical
rise; kick turn at a constant pitch rate starting in the mission's window; zero-lift turn
``theta = gamma - alpha_w`` while the dynamic pressure matters; free steering to the
target) over the vehicle's propulsion segments, warm-starts from a simulated guess
(the kick rate found by bisection so the zero-lift turn reaches the target flight-path
angle), and solves the multiple-shooting NLP with IPOPT (:mod:`.problem`).

References
----------
Mori, H. (1999), section 3, eq. 17, Fig. 4.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np

from lvctl.models.ascent import ascent_model
from lvctl.errors import InputError, SolveError
from lvctl.trajectory.guess import (no_zero_lift_turn, search_kick, wind_failure,
                                    zero_lift_starts)
from lvctl.trajectory.kernels import shooting_kernels
from lvctl.trajectory.options import AscentOptions, resolve_targets
from lvctl.trajectory.grid import build_phases
from lvctl.trajectory.phases import TIME_NAMES, state_scale
from lvctl.trajectory.problem import solve_nlp
from lvctl.trajectory.program import PitchProgram
from lvctl.trajectory.segments import vehicle_segments
from lvctl.trajectory.solution import AscentSolution
from lvctl.trajectory.warmstart import RollOut

__all__ = ["optimise_ascent"]

_KICK_DURATION0_S = 5.0
_RELAX_SPEED = (0.03, 0.015)  # continuation: speed targets 3 % and 1.5 % lower
_ORBIT_GUESS_GAMMA = math.radians(20.0)  # at the end of the burn holding the zero-lift end


def _seg_containing(segs, t):
    for s in segs:
        if s.t0_s <= t < s.t1_s:
            return s
    return segs[-1]


def _node_series(model, phases, Z, R, times):
    ts, xs, ths, rates, props, modes = [], [], [], [], [], []
    for ph, z, r in zip(phases, Z, R, strict=True):
        t0, t1 = ph.span(times)
        t = t0 + (t1 - t0) * np.arange(ph.n + 1) / ph.n
        ts.append(t)
        xs.append(z[0:5])
        ths.append(z[5])
        rates.append(np.append(r, r[-1] if r.size else 0.0))
        lock = 1.0 if ph.mode == "vertical" else 0.0
        props.append(np.array([list(ph.seg.prop(tt)) + [lock] for tt in t]).T)
        modes += [ph.mode] * (ph.n + 1)
    t = np.concatenate(ts)
    x = np.concatenate(xs, axis=1)
    th = np.concatenate(ths)
    out = model.evaluate_outputs(x, th, np.concatenate(props, axis=1))
    return t, x, th, np.concatenate(rates), out, tuple(modes)


def _series(t, x, th, rate, out):
    return {"t_s": t, "altitude_m": x[0], "downrange_m": x[1], "speed_m_s": x[2],
            "gamma_rad": x[3], "theta_rad": th, "alpha_rad": out["alpha_rad"],
            "alpha_w_rad": out["alpha_w_rad"], "q_Pa": out["q_Pa"], "mach": out["mach"],
            "q_alpha_Pa_rad": out["q_alpha_Pa_rad"],
            "axial_accel_m_s2": out["axial_accel_m_s2"], "mass_kg": x[4],
            "pitch_rate_cmd_rad_s": rate}


def optimise_ascent(vehicle, *, wind=None, options: AscentOptions | None = None,
                    model=None) -> AscentSolution:
    """Optimise a zero-lift-turn pitch program for maximum final mass.

    Parameters
    ----------
    vehicle : lvctl.vehicle.Vehicle
        With a ``[mission]`` section, or targets given in ``options``.
    wind : WindProfile or (altitude_m, wind_m_s), optional
        Design mean wind, in-plane, positive uprange (headwind). The zero-lift turn
        anticipates it (``theta = gamma - alpha_w``).
    options : AscentOptions, optional
        Targets, limits, phases, grid and solver options.
    model : AscentModel, optional
        Prebuilt model (overrides ``wind``).

    Returns
    -------
    AscentSolution

    Raises
    ------
    lvctl.SolveError
        IPOPT failed (infeasible target, limits that cannot be met, iteration limit):
        carries IPOPT's ``return_status``, the iteration count and the worst constraint.
    lvctl.InputError
        Missing or contradictory targets.

    References
    ----------
    Mori, H. (1999), section 3, eq. 17 and Fig. 4.
    """
    opts = options or AscentOptions()
    tg = resolve_targets(vehicle, opts)
    has_wind = wind is not None or model is not None
    if model is None:
        model = ascent_model(vehicle, wind=wind, rotating=opts.rotating_earth)
    segs = vehicle_segments(vehicle, last_stage=tg.stage)
    m0 = vehicle.liftoff_mass_kg
    _check_against_flight(vehicle, segs, tg, opts, m0)
    t_start = time.perf_counter()
    kern = shooting_kernels(model, m0, compile=opts.compile)
    t_kern = time.perf_counter() - t_start
    roller = RollOut(model, m0, functions=(kern.R_c, kern.K_c))
    t_bo = segs[-1].t1_s
    tk = 0.5 * (tg.kick_start_min_s + tg.kick_start_max_s)
    times = {"t_kick_s": tk, "t_kick_end_s": tk + _KICK_DURATION0_S,
             "t_zero_lift_start_s": tk + _KICK_DURATION0_S + 2.0,
             "t_zero_lift_end_s": t_bo - 0.5, "t_cutoff_s": t_bo}
    fixed = set()
    if opts.zero_lift_end == "time":
        fixed.add("t_zero_lift_end_s")
        times["t_zero_lift_end_s"] = float(opts.zero_lift_end_s)
    if not opts.free_cutoff:
        fixed.add("t_cutoff_s")
    n_guess = max(40, opts.n_intervals // 2)

    def fly(rate, tms, hold=None, n=n_guess):
        ph = build_phases(segs, tms, n_intervals=n, fixed=fixed,
                          transition_max_s=opts.transition_max_s)
        Z, R = roller.roll_out(ph, tms, kick_rate_rad_s=rate, hold_stage=hold)
        t, x, th, _, out, _ = _node_series(model, ph, [z * state_scale(m0)[:, None] for z in Z],
                                           R, tms)
        return ph, Z, R, t, x, out

    def q_end(t, out):
        q = out["q_Pa"]
        i = int(np.argmax(q))
        after = np.flatnonzero((np.arange(q.size) > i) & (q < opts.zero_lift_q_fraction * q[i]))
        return float(q[i]), float(t[i]), (float(t[after[0]]) if after.size else t_bo - 0.5)

    def q_start_limit(t, out, q_pk):
        """Latest zero-lift start of the rule (q first at its fraction of the peak)."""
        f = opts.zero_lift_start_q_fraction
        if f is None:
            return math.inf
        q = out["q_Pa"]
        i = int(np.argmax(q >= f * q_pk))
        return float(np.interp(f * q_pk, q[max(i - 1, 0):i + 1], t[max(i - 1, 0):i + 1])) - 0.5

    def kick_end(rate):
        return roller.kick_end(segs, tk, rate, kick_duration_s=_KICK_DURATION0_S,
                               duration_max_s=opts.transition_max_s)

    def zl_start(rate, policy):
        if policy is None:  # where alpha comes back to zero; else jump onto zero lift
            return kick_end(rate) or tk + _KICK_DURATION0_S + 10.0
        return tk + _KICK_DURATION0_S + policy

    def aim(rate, policy):
        tms = dict(times)
        tms["t_zero_lift_start_s"] = zl_start(rate, policy)
        if "t_zero_lift_end_s" not in fixed:
            tms["t_zero_lift_end_s"] = t_bo - 0.5
        _, _, _, t, x, out = fly_ruled(rate, tms)
        bad = ~np.all(np.isfinite(x), axis=0) | (x[0] < -1.0)
        back = x[3] > 0.5 * math.pi + 1e-3
        i_bad = int(np.argmax(bad)) if bad.any() else x.shape[1]
        if back.any() and int(np.argmax(back)) < i_bad:  # pitched back past vertical: weak
            return 1.0
        if bad.any():  # crashed: too strong
            return -1.0
        if tg.kind == "burnout":
            return float(x[3, -1]) - tg.gamma_rad
        tz = q_end(t, out)[2]
        t_ref = _seg_containing(segs, tz).t1_s
        return float(np.interp(t_ref, t, x[3])) - _ORBIT_GUESS_GAMMA

    def fly_ruled(rate, tms):
        """Fly the guess; if its zero-lift start breaks the rule, start earlier and refly."""
        flown = fly(rate, tms)
        if not ruling[0]:  # the continuation's guess: the transition as long as it needs
            return flown
        t_rule = q_start_limit(flown[3], flown[5], q_end(flown[3], flown[5])[0])
        if tms["t_kick_end_s"] + opts.transition_min_s < t_rule < tms["t_zero_lift_start_s"]:
            tms["t_zero_lift_start_s"] = t_rule
            flown = fly(rate, tms)
        return flown

    def final_times(rate, policy):
        tms = dict(times)
        tms["t_zero_lift_start_s"] = zl_start(rate, policy)
        _, _, _, t, x, out = fly_ruled(rate, tms)
        q_pk, t_pk, tz = q_end(t, out)
        if "t_zero_lift_end_s" not in fixed:
            tms["t_zero_lift_end_s"] = tz
        return tms, q_pk, t_pk

    def valid(rate, policy):
        """The guess flies on the final grid (no crash, q peaks before the zero-lift end)."""
        tms, q_pk, t_pk = final_times(rate, policy)
        _, _, _, t, x, out = fly(rate, tms, hold, opts.n_intervals)
        return bool(np.all(np.isfinite(x)) and math.isfinite(q_pk) and np.min(x[0]) >= -1.0
                    and (opts.zero_lift_end == "time" or t_pk < tms["t_zero_lift_end_s"]))

    # scan the kick rate, then bisect its brackets; if no zero-lift turn started where
    # alpha comes back to zero flies, start it later (see lvctl.trajectory.guess)
    hold = None if tg.kind == "burnout" else tg.stage
    if not opts.free_cutoff:
        times["t_cutoff_s"] = t_bo
    scan = np.linspace(math.radians(0.02), opts.kick_rate_max_rad_s, 13)
    roller.kick_ends(segs, tk, scan, kick_duration_s=_KICK_DURATION0_S,
                     duration_max_s=opts.transition_max_s)  # all scan rates in one call
    policies = zero_lift_starts(tk + _KICK_DURATION0_S, _seg_containing(segs, tk).t1_s,
                                opts.transition_min_s, opts.transition_max_s)
    def find_rate():
        fallback = None
        with np.errstate(all="ignore"):
            for policy in policies:
                r, bracketed = search_kick(lambda r, p=policy: aim(r, p), scan,
                                           valid=lambda r, p=policy: valid(r, p))
                if r is not None and bracketed:
                    return r, policy
                if r is not None and fallback is None:
                    fallback = (r, policy)
        return fallback or (None, None)

    orbit_target = None
    if tg.kind == "orbit":
        mu, R = model.planet.mu_m3_s2, model.planet.radius_m
        rp, ra = R + tg.perigee_m, R + tg.apogee_m
        orbit_target = (-mu / (rp + ra), 2.0 * mu * rp * ra / (rp + ra))
    rule = opts.zero_lift_start_q_fraction is not None
    ruling = [rule]  # the guess obeys the zero-lift start rule
    unruled = {}  # the continuation's optimum without the rule (for the error, if it fails)

    def attempt(rescue=True):
        """Guess, grid and solve; without the rule in the guess, solve unruled first."""
        rate, policy = find_rate()
        if rate is None:
            latest = zl_start(scan[0], policies[-1])
            tms = dict(times, t_zero_lift_start_s=latest, t_zero_lift_end_s=t_bo - 0.5)
            ph, _, _, t, x, out = fly_ruled(scan[0], tms)
            modes = [p.mode for p in ph for _ in range(p.n + 1)]
            raise no_zero_lift_turn(vehicle.name, {"t": t, "x": x, "out": out, "modes": modes,
                                                   "t_zl": tms["t_zero_lift_start_s"],
                                                   "ruled": tms["t_zero_lift_start_s"] < latest,
                                                   "rates": scan}, tg=tg, opts=opts,
                                    wind=has_wind)
        tms, q_pk, t_pk = final_times(rate, policy)
        phases, Z0, R0, *_ = fly(rate, tms, hold, opts.n_intervals)
        bounds = _time_bounds(segs, tms, fixed, tg, opts, t_pk)

        def solve(targets, z0, r0, tms0, rate0, q0, o=opts):
            return solve_nlp(model, phases, targets, o, times=tms0, bounds=bounds, Z0=z0,
                             R0=r0, kick_rate0=rate0, m0_kg=m0, q_ref_Pa=q0,
                             orbit_target=orbit_target, kernels=kern)

        try:
            if rule and not ruling[0]:
                # the rule as a continuation: the optimum without it first (its transition
                # flies the kick's alpha out), then the rule from there
                res = solve(tg, Z0, R0, tms, rate, q_pk,
                            opts.with_(zero_lift_start_q_fraction=None))
                unruled["optimum"] = (phases, res)
                return phases, solve(tg, *_restart(res, m0))
            return phases, solve(tg, Z0, R0, tms, rate, q_pk)
        except SolveError as err:
            if not (has_wind and rescue):
                raise
            guess = _node_series(model, phases, [z * state_scale(m0)[:, None] for z in Z0],
                                 R0, tms)
            return phases, _rescue(solve, err, vehicle.name, tg, segs, guess,
                                   (Z0, R0, tms, rate, q_pk), m0, rule)

    try:
        phases, res = attempt()
    except SolveError as first:
        if not rule:
            raise
        # the guess that obeys the rule found no turn, or IPOPT failed from it: the
        # continuation (the error is the first attempt's, in its physical terms)
        ruling[0] = False
        try:  # without the wind's speed continuation a second time: it failed once
            phases, res = attempt(rescue=False)
        except SolveError:
            nodes = None
            if "optimum" in unruled:
                ph, r = unruled["optimum"]
                nodes = _series(*_node_series(model, ph, r["Z"], r["R"], r["times"])[:5])
            raise _rule_binds(vehicle, first, wind, model, opts, nodes=nodes) from None
    t_warm = time.perf_counter() - t_start - t_kern - res["stats"]["t_solve_s"]
    t, x, th, rates, out, modes = _node_series(model, phases, res["Z"], res["R"], res["times"])
    times = res["times"]
    nodes = _series(t, x, th, rates, out)
    keep = np.append(np.diff(t) > 1e-9, True)
    gridd = {k: np.asarray(v)[keep] for k, v in nodes.items()}
    gridd["pitch_rate_cmd_rad_s"] = np.append(np.diff(gridd["theta_rad"]) /
                                              np.diff(gridd["t_s"]), 0.0)
    program = PitchProgram(t_s=gridd["t_s"], pitch_rate_rad_s=gridd["pitch_rate_cmd_rad_s"][:-1],
                           theta0_rad=0.5 * math.pi, t_kick_s=times["t_kick_s"])
    orb = np.asarray(model.orbit(x[:, -1])).ravel()
    final = {"t_s": float(t[-1]), "altitude_m": float(x[0, -1]),
             "downrange_m": float(x[1, -1]), "speed_m_s": float(x[2, -1]),
             "gamma_rad": float(x[3, -1]), "mass_kg": float(x[4, -1]),
             "inertial_speed_m_s": float(orb[1]), "perigee_m": float(orb[4]),
             "apogee_m": float(orb[5])}
    stats = dict(res["stats"], t_warm_start_s=t_warm, t_kernels_s=t_kern)
    return AscentSolution(vehicle_name=vehicle.name, nodes=nodes, phase=modes, grid=gridd,
                          program=program, times=times,
                          kick_rate_rad_s=res["kick_rate_rad_s"], final=final, targets=tg,
                          stats=stats)


def _rescue(solve, err, name, tg, segs, guess, start, m0, rule):
    """After a failed solve in wind: continuation from relaxed targets, else explain.

    A burnout target that the zero-lift turn through a strong wind reaches only with
    (almost) all the propellant is an optimum at the edge of the feasible set, where
    IPOPT can fail from the simulated guess. The continuation solves for speed targets
    lower by :data:`_RELAX_SPEED` (each from the previous optimum), then the target. If
    that fails, the error says why in physical terms, with the cutoff time the relaxed
    optima extrapolate to (:func:`lvctl.trajectory.guess.wind_failure`).
    """
    if tg.kind != "burnout":
        raise wind_failure(name, err, tg, guess, start_rule=rule) from None
    relaxed = []
    for frac in _RELAX_SPEED:
        try:
            res = solve(replace(tg, speed_m_s=tg.speed_m_s * (1.0 - frac)), *start)
        except SolveError:
            break
        relaxed.append((tg.speed_m_s * (1.0 - frac), res))
        start = _restart(res, m0)
    if not relaxed:
        raise wind_failure(name, err, tg, guess, start_rule=rule) from None
    try:
        return solve(tg, *start)
    except SolveError as err2:
        raise wind_failure(name, err2, tg, guess, relaxed=relaxed, segment=segs[-1],
                           start_rule=rule) from None


def _rule_binds(vehicle, first: SolveError, wind, model, opts, *, nodes=None) -> SolveError:
    """The error when the zero-lift start rule is what fails: said so, if it is.

    The problem without the rule: its optimum from the continuation (``nodes``), else
    solved once here. If it solves, the rule binds (not the limits the wind's diagnosis
    names), and the error says how much angle of attack the program without it flies into
    high ``q``; else the first error stands.
    """
    f = opts.zero_lift_start_q_fraction
    if nodes is None:
        try:
            nodes = optimise_ascent(vehicle, wind=wind, model=model,
                                    options=opts.with_(zero_lift_start_q_fraction=None)).nodes
        except SolveError:
            return first
    n = nodes
    q = np.asarray(n["q_Pa"], dtype=float)
    high = q > f * q.max()
    a = np.abs(np.asarray(n["alpha_rad"], dtype=float))
    i = int(np.argmax(np.where(high, a, 0.0)))
    qa = float(np.max(np.abs(q * np.asarray(n["alpha_rad"], dtype=float))))
    msg = (f"{vehicle.name}: the zero-lift start rule binds: no zero-lift turn started before "
           f"q reaches {f:.0%} of its peak gets through this wind, while without the rule "
           f"(--zero-lift-start-q-fraction none, or a larger fraction) the optimum solves: its "
           f"transition flies alpha up to {math.degrees(a[i]):.1f} deg at {q[i] / q.max():.0%} "
           f"of the peak q (t = {float(n['t_s'][i]):.0f} s; q alpha up to "
           f"{math.degrees(qa):.0f} Pa deg), which the rule forbids. With the rule: "
           f"{str(first).split('; solver status:')[0]}")
    return SolveError(msg, status=first.status, iterations=first.iterations,
                      worst_constraint=first.worst_constraint)


def _check_against_flight(vehicle, segs, tg, opts, m0: float) -> None:
    """Options the vehicle's flight cannot meet, refused before any work (by their flag)."""
    t_bo = float(segs[-1].t1_s)
    if opts.zero_lift_end == "time":
        lo = tg.kick_start_max_s + opts.kick_duration_min_s + opts.transition_min_s
        if not lo < float(opts.zero_lift_end_s) < t_bo:
            raise InputError(f"{vehicle.name}: zero_lift_end_s (--zero-lift-end-s) = "
                             f"{float(opts.zero_lift_end_s):g} s must lie after the latest kick "
                             f"and transition ({lo:g} s) and before the burnout of the target "
                             f"stage ({t_bo:g} s)")
    s0 = segs[0]
    a0 = s0.throttle0 * s0.thrust_sl_N / m0  # on the pad: no drag, thrust along the axis
    if math.isfinite(tg.max_axial_accel_m_s2) and tg.max_axial_accel_m_s2 < a0 * (1 - 1e-9):
        raise InputError(f"{vehicle.name}: max_axial_accel_m_s2 (--max-axial-accel-m-s2) = "
                         f"{tg.max_axial_accel_m_s2:g} m/s^2 is below the axial acceleration "
                         f"at lift-off, {a0:.3g} m/s^2 (sea-level thrust over lift-off mass): "
                         "no trajectory can meet it")


def _restart(res: dict, m0: float) -> tuple:
    """The start of a solve from an optimum: scaled states, rates, times, kick rate, q peak."""
    scale = state_scale(m0)[:, None]
    return ([z / scale for z in res["Z"]], res["R"], res["times"], res["kick_rate_rad_s"],
            res["stats"]["q_peak_Pa"])


def _time_bounds(segs, times, fixed, tg, opts, t_peak):
    b = {}
    for name in TIME_NAMES:
        v = times[name]
        if name in fixed:
            b[name] = (v, v)
            continue
        s = _seg_containing(segs, v - 1e-9 if name == "t_cutoff_s" else v)
        lo, hi = s.t0_s + 0.05, s.t1_s - 0.05
        if name == "t_kick_s":
            lo, hi = max(lo, tg.kick_start_min_s), min(hi, tg.kick_start_max_s)
        elif name == "t_zero_lift_end_s":
            lo = max(lo, t_peak + 1.0)
        elif name == "t_cutoff_s":
            hi = s.t1_s
        b[name] = (lo, max(hi, lo))
    return b
