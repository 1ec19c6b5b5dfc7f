"""The warm start of the ascent optimiser: kick rate and zero-lift start, and why none flies.

The guess is the simulated zero-lift turn (:class:`lvctl.trajectory.warmstart.RollOut`):
vertical rise, kick at a constant rate, attitude held, then ``theta = gamma - alpha_w``.
The kick rate is found by a scan and a bisection so that the turn reaches the target
flight-path angle (burnout) or a climb angle at the end of the zero-lift stage (orbit).
The zero-lift turn first starts where the angle of attack comes back to zero after the
kick. A headwind near the ground keeps the angle of attack to the air positive after the
kick (it never comes back from below zero), and a zero-lift turn started at low speed
points the thrust ``alpha_w`` below the path (``alpha_w`` about ``w sin(gamma) / V``):
the path turns down and the vehicle falls back for every kick rate. The search then
starts the zero-lift turn later (the transition, optimised by IPOPT, holds the attitude
in the guess) until the turn flies. Every bracket is checked on the final grid; a
guess that crashes there is rejected. When nothing flies, :func:`no_zero_lift_turn`
says why in physical terms.

References
----------
Mori, H. (1999), section 3, eq. 17 (the zero-lift turn anticipates the design mean
wind).
"""

from __future__ import annotations

import math

import numpy as np

from lvctl.errors import SolveError

__all__ = ["search_kick", "no_zero_lift_turn", "wind_failure", "zero_lift_starts", "MEAN_WIND_NOTE"]

MEAN_WIND_NOTE = ("a zero-lift turn anticipates a design MEAN wind (Mori eq. 17): a 95 % "
                  "envelope (or a gust) is a load case to fly the mean-wind program through, "
                  "not a profile to bias for")


def zero_lift_starts(t_kick_end_s: float, seg_end_s: float, transition_min_s: float,
                     transition_max_s: float) -> list:
    """Zero-lift start policies, tried in turn.

    ``None`` (where alpha comes back to zero after the kick), then transitions of fixed
    lengths up to ``transition_max_s`` (inside the propulsion segment of the kick end).
    """
    out: list = [None]
    hi = min(transition_max_s, seg_end_s - 0.1 - t_kick_end_s)
    for d in (10.0, 15.0, 20.0, 25.0, 30.0, 40.0, 50.0, 60.0):
        d = min(d, hi)
        if d >= transition_min_s and (len(out) == 1 or d > out[-1] + 1e-6):
            out.append(d)
    return out


def search_kick(aim, scan, *, valid, bisect_steps: int = 12):
    """Kick rate: scan, then bisect each bracket (too weak -> too strong) in turn.

    Parameters
    ----------
    aim : callable
        ``aim(rate) -> float``: positive too weak, negative too strong (or crashed).
    scan : array
        Kick rates scanned.
    valid : callable
        ``valid(rate) -> bool``: the bracketed guess flies on the final grid.
    bisect_steps : int
        Bisection steps per bracket.

    Returns
    -------
    (rate, bracketed) : (float or None, bool)
        The first valid bracketed rate; else the valid scan rate nearest the aim (not
        bracketed), or None if no scan rate is valid.
    """
    f = [aim(r) for r in scan]
    for k in range(len(scan) - 1):
        if f[k] > 0 >= f[k + 1]:
            lo, hi = scan[k], scan[k + 1]
            for _ in range(bisect_steps):
                mid = 0.5 * (lo + hi)
                if aim(mid) > 0:
                    lo = mid
                else:
                    hi = mid
            if valid(lo):
                return float(lo), True
    order = np.argsort(np.abs(np.asarray(f, dtype=float)))
    for i in order:
        if abs(f[i]) < 1.0 and valid(scan[i]):  # +-1: pitched back / crashed
            return float(scan[i]), False
    return None, False


_Q_ALPHA_PROGRAM = ("the q-alpha-limited program (--zero-lift-start-q-fraction none: the "
                    "transition after the kick may then fly an angle of attack up to the "
                    "q-alpha limit into high q, and the zero-lift turn starts later); ")


def no_zero_lift_turn(vehicle_name: str, trial: dict, *, tg, opts, wind: bool) -> SolveError:
    """The error when no simulated zero-lift turn flies, in physical terms.

    ``trial`` describes the latest-starting zero-lift turn tried (weakest kick): node
    series ``t, x, out, modes`` and the zero-lift start ``t_zl``.
    """
    t, x, out, modes = trial["t"], trial["x"], trial["out"], trial["modes"]
    zl = np.asarray(modes) == "zero_lift"
    ok = np.all(np.isfinite(x), axis=0)
    aw = np.where(zl & ok, np.abs(out["alpha_w_rad"]), 0.0)
    i = int(np.argmax(aw)) if aw.any() else int(np.argmax(zl))
    q = out["q_Pa"]
    qaw = np.where(ok, np.abs(q * out["alpha_w_rad"]), 0.0)
    j = int(np.argmax(qaw))
    down = np.flatnonzero(ok & zl & (x[3] < 0.0))
    fall = (f"the path is horizontal by t = {t[down[0]]:.0f} s at {x[0, down[0]] / 1e3:.1f} km "
            f"and the vehicle falls back" if down.size else
            "the path turns down too early to reach the target")
    ruled = trial.get("ruled", False)
    head = (f"{vehicle_name}: no zero-lift turn through this wind reaches the "
            f"{tg.kind} target (every kick rate from "
            f"{math.degrees(trial['rates'][0]):.2f} to "
            f"{math.degrees(trial['rates'][-1]):.1f} deg/s, zero-lift starts up to "
            f"t = {trial['t_zl']:.0f} s"
            + (f", where q reaches {opts.zero_lift_start_q_fraction:.0%} of its peak: alpha = 0 "
               f"wherever q is above it" if ruled else "") + "): ")
    if not wind:
        return SolveError(head + fall + "; check the targets and the vehicle's thrust",
                          status="no_zero_lift_turn", iterations=0)
    lim = tg.max_q_alpha_Pa_rad
    lim_txt = (f"; flying the Earth-relative path through it instead (alpha = alpha_w) would "
               f"load q alpha_w = {math.degrees(qaw[j]):.0f} Pa deg at {x[0, j] / 1e3:.1f} km "
               f"against the q-alpha limit {math.degrees(lim):.0f} Pa deg"
               if math.isfinite(lim) else "")
    msg = (head + f"theta = gamma - alpha_w needs alpha_w = {math.degrees(aw[i]):.1f} deg at "
           f"{x[0, i] / 1e3:.1f} km (t = {t[i]:.0f} s, {x[2, i]:.0f} m/s, q = "
           f"{q[i] / 1e3:.1f} kPa): the thrust points that far below the path and turns it "
           f"down; {fall}{lim_txt}. Alternatives: optimise for the monthly-mean wind and fly "
           f"this profile as a load case ({MEAN_WIND_NOTE}); a lower percentile; "
           + (_Q_ALPHA_PROGRAM if ruled else "") +
           "or end the zero-lift turn earlier (--zero-lift-end-s, a larger "
           "--zero-lift-q-fraction)")
    return SolveError(msg, status="no_zero_lift_turn", iterations=0)


def _zero_lift_wind(guess, tg):
    """Largest ``|alpha_w|`` along the simulated zero-lift turn, where, and its q alpha_w."""
    t, x, _, _, out, modes = guess
    zl = (np.asarray(modes) == "zero_lift") & np.all(np.isfinite(x), axis=0)
    aw = np.where(zl, np.abs(out["alpha_w_rad"]), 0.0)
    i = int(np.argmax(aw))
    qaw = np.where(zl, out["q_Pa"] * aw, 0.0)
    j = int(np.argmax(qaw))
    txt = (f"alpha_w up to {math.degrees(aw[i]):.1f} deg at {x[0, i] / 1e3:.1f} km (t = "
           f"{t[i]:.0f} s, {x[2, i]:.0f} m/s, q = {out['q_Pa'][i] / 1e3:.1f} kPa)")
    txt += (" where" if j == i else f" and {math.degrees(aw[j]):.1f} deg at "
            f"{x[0, j] / 1e3:.1f} km where")
    txt += f" q alpha_w peaks at {math.degrees(qaw[j]):.0f} Pa deg"
    lim = tg.max_q_alpha_Pa_rad
    if math.isfinite(lim):
        txt += (f" ({'above' if qaw[j] > lim else 'below'} the q-alpha limit "
                f"{math.degrees(lim):.0f} Pa deg: flying the path through this wind instead "
                f"of the zero-lift attitude would {'exceed' if qaw[j] > lim else 'meet'} it)")
    return txt


def wind_failure(vehicle_name: str, err: SolveError, tg, guess, *, relaxed=(),
                 segment=None, start_rule: bool = False) -> SolveError:
    """The error when the optimiser fails in a wind, in physical terms.

    Parameters
    ----------
    vehicle_name : str
    err : SolveError
        IPOPT's failure (its status, iterations and worst constraint are kept).
    tg : ResolvedTargets
    guess : tuple
        Node series of the simulated zero-lift turn (``optimise._node_series``).
    relaxed : sequence of (float, dict)
        Speed targets below the target and their optima (``solve_nlp`` results).
    segment : Segment, optional
        The last propulsion segment (its burnout bounds the cutoff).
    start_rule : bool
        The zero-lift start rule was on (the q-alpha-limited program is an alternative).
    """
    where = _zero_lift_wind(guess, tg)
    alt = ("Alternatives: optimise for the monthly-mean wind and fly this profile as a "
           f"load case ({MEAN_WIND_NOTE}); a lower percentile; "
           + (_Q_ALPHA_PROGRAM if start_rule else "") + "end the zero-lift turn "
           "earlier (--zero-lift-end-s, a larger --zero-lift-q-fraction); a lower target "
           "speed")
    if relaxed and segment is not None:
        pts = [(v, r["times"]["t_cutoff_s"]) for v, r in relaxed]
        (v1, t1), (v2, t2) = pts[0], pts[-1]
        t_pred = t2 + (t2 - t1) / (v2 - v1) * (tg.speed_m_s - v2) if len(pts) > 1 else t2
        seen = "; ".join(f"{v:.0f} m/s cuts off at {t:.2f} s" for v, t in pts)
        if t_pred > segment.t1_s:
            head = (f"{vehicle_name}: the burnout target ({tg.altitude_m / 1e3:.1f} km, "
                    f"{tg.speed_m_s:.1f} m/s) is out of reach through this wind: the "
                    f"zero-lift turn theta = gamma - alpha_w needs {where}; the thrust "
                    f"pointed below the path bends it and costs propellant, and the "
                    f"propellant binds (the optimum for {seen}; extrapolated, the target "
                    f"needs a cutoff at {t_pred:.2f} s, after burnout at "
                    f"{segment.t1_s:.2f} s). ")
        else:
            head = (f"{vehicle_name}: through this wind the burnout target "
                    f"({tg.speed_m_s:.1f} m/s) needs nearly all the propellant (the "
                    f"zero-lift turn needs {where}; the optimum for {seen}; extrapolated, "
                    f"the target cuts off at {t_pred:.2f} s, burnout {segment.t1_s:.2f} s): "
                    f"the optimum lies at the edge of what the stage can do and IPOPT did "
                    f"not converge there. ")
    else:
        t, x, _, _, out, _ = guess
        q_pk = float(np.nanmax(out["q_Pa"]))
        binds = (f"the simulated turn is pushed flat and its dynamic pressure peaks at "
                 f"{q_pk / 1e3:.1f} kPa against the q limit {tg.max_q_Pa / 1e3:.1f} kPa"
                 if q_pk > tg.max_q_Pa else
                 "the turn bends the path down and costs propellant")
        head = (f"{vehicle_name}: lvctl finds no zero-lift turn through this wind meeting "
                f"the limits that reaches the {tg.kind} target"
                f"{', not even 3 % below its speed' if tg.kind == 'burnout' else ''}: "
                f"theta = gamma - alpha_w needs {where}; {binds}. ")
    return SolveError(head + alt, status=err.status, iterations=err.iterations,
                      worst_constraint=err.worst_constraint)
