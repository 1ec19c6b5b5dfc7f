"""Joint search of the gain-schedule targets and the bending filter (co-design).

A bending filter alone cannot always meet the rigid-body and flexible-mode margins
over a whole flight: near maximum dynamic pressure the aerodynamically unstable
vehicle needs attitude stiffness (the low-frequency gain-reduction margin), early
and late in flight the same stiffness costs phase margin, and the slosh circles
inside the rigid band move with the rate gain. The schedule's design targets
(closed-loop frequency ``omega_c(t)`` and damping ``zeta_c(t)`` of the rigid pair,
piecewise linear between knots) are therefore searched together with the forward
bending filter (a :class:`lvctl.filters.FilterTemplate`) and, optionally, the corner
of the accelerometer low-pass, against the sign-off's own rule
(:class:`lvctl.signoff.Requirements` scored by :mod:`lvctl.signoff.rules`, with exact
closed-loop stability) on every slice of every dispersion.

For speed the exact ZOH plants are discretised once and their responses from
``beta_cmd`` to each measurement ``P_i(z)`` tabulated once; a candidate then costs
the closed-form gain design (:func:`lvctl.autopilot.design_gains`) at the slices,
``L = F_d sum_i g_i H_i P_i`` on the grid, and one eigenvalue problem per loop.

References
----------
Mori (1999), section 5 and Fig. 6 (gain schedule from the rigid-pair targets);
Jang et al. (Ares-I bending-filter optimisation over slices and dispersions).
"""

from __future__ import annotations

import dataclasses
import math
import sys
import time

import numpy as np
import scipy.optimize

from lvctl.autopilot import design_gains, rigid_coefficients
from lvctl.core.options import resolve_options
from lvctl.design.options import CodesignOptions
from lvctl.design.templates import dispersed_plants
from lvctl.errors import InputError, clear_signals, raise_if_signalled
from lvctl.filters import low_pass_1, low_pass_2
from lvctl.stability.filtered import filter_response
from lvctl.stability.freqresp import freqresp_batch
from lvctl.signoff.loops import (
    MEASUREMENTS,
    close_law,
    controller,
    digital_filter,
    discrete_plants,
    plant_modes,
)
from lvctl.design.codesign_pool import GenerationPool, score
from lvctl.design.codesign_space import CodesignResult, CodesignSpace
from lvctl.design.search import mode_windows, search_grid_hz
from lvctl.signoff import rules

__all__ = ["CodesignSpace", "CodesignResult", "CodesignOptions", "CodesignProblem", "codesign"]


class _Tables:
    """Per-measurement responses of every slice x dispersion, computed once."""

    def __init__(self, plants: dict, dt: float, f: np.ndarray, req, n_win: int = 61):
        ad, bd, cd, dd, wins, names = [], [], [], [], [], None
        for lm in plants.values():
            A, B, C, D = discrete_plants(lm, dt)
            mn, mf, _ = plant_modes(lm)
            names = mn if names is None else names
            bend = np.array([m.startswith("bending") for m in mn])
            for k in range(A.shape[0]):
                ad.append(A[k]), bd.append(B[k]), cd.append(C[k]), dd.append(D[k])
                w, self.policies = mode_windows(mf[k], bend, req, n_win)
                wins.append(w)
        sizes = {a.shape[0] for a in ad}
        if len(sizes) != 1:
            raise InputError(f"codesign: plants of different orders {sorted(sizes)}")
        self.Ad, self.Bd, self.Cd, self.Dd = (np.stack(x) for x in (ad, bd, cd, dd))
        self.W = np.stack(wins)  # (S, nb, nw)
        self.f, self.dt = f, dt
        self.P = freqresp_batch(self.Ad, self.Bd, self.Cd, self.Dd, f, sample_time_s=dt)[..., 0]
        S, nb, nw = self.W.shape
        self.Pw = np.empty((S, nb * nw, 4), dtype=complex)
        for k in range(S):
            self.Pw[k] = freqresp_batch(self.Ad[k], self.Bd[k], self.Cd[k], self.Dd[k],
                                        self.W[k].ravel(), sample_time_s=dt)[0, :, :, 0]


def _response(filt, freq, dt):
    freq = np.asarray(freq, dtype=float)
    if filt is None:
        return np.ones(freq.shape, dtype=complex)
    return filter_response(filt, freq.ravel(), sample_time_s=dt).reshape(freq.shape)


class CodesignProblem:
    """The co-design objective on a fixed set of slices and dispersions.

    Parameters are those of :func:`codesign` (the search settings of the options are
    not used here).
    ``evaluate(u)`` scores a point ``u`` (schedule coordinates of ``space``, then
    the template's coordinates).
    """

    def __init__(self, vehicle, t_s, *, template, space: CodesignSpace,
                 options: CodesignOptions | None = None, **changes):
        opts = resolve_options(CodesignOptions, options, changes, where="codesign")
        if vehicle.nominal is None:
            raise InputError(f"codesign: vehicle {vehicle.name!r} has no nominal trajectory")
        self.options = opts
        self.t = np.atleast_1d(np.asarray(t_s, dtype=float))
        self.req = opts.requirements
        self.dispersions = opts.dispersions
        self.dt = float(opts.sample_time_s)
        station = opts.accelerometer_station_m
        if opts.law in ("drift-minimum", "load-relief") and station is None:
            station = vehicle.sensors.accelerometer_m
        self.law, self.station = opts.law, station
        self.template, self.space = template, space
        self.coeffs = rigid_coefficients(vehicle, vehicle.nominal, self.t)
        self.f = search_grid_hz(self.dt, self.req, opts.n_freq)
        self.tab = _Tables(dispersed_plants(vehicle, self.t, dispersions=self.dispersions),
                           self.dt, self.f, self.req)
        self.fixed = dict(opts.channel_filters or {})
        for m in self.fixed:
            if m not in MEASUREMENTS:
                raise InputError(f"codesign: channel filter {m!r} is not one of "
                                 f"{list(MEASUREMENTS)}")
        self.knots = np.asarray(space.knots_t_s, dtype=float)

    def bounds(self) -> list[tuple[float, float]]:
        """Search bounds: schedule coordinates, then the template's."""
        return self.space.bounds() + self.template.bounds()

    def gains(self, u) -> np.ndarray:
        """Gains ``(n_slices, 4)`` of the schedule coordinates in ``u``."""
        w, z, _ = self.space.decode(u[:self.space.n_schedule])
        g = design_gains(self.coeffs, omega_c=np.interp(self.t, self.knots, w),
                         zeta_c=np.interp(self.t, self.knots, z), law=self.law,
                         accelerometer_station_m=self.station)
        return np.column_stack([g.a0, g.a1_s, g.g2_s2_per_m, g.b0])

    def filters(self, u) -> tuple[object, dict, dict]:
        """``(forward filter, channel filters, template parameters)`` of ``u``."""
        key = np.asarray(u, dtype=float).tobytes()
        if getattr(self, "_last", (None,))[0] != key:
            self._last = (key, self._build_filters(u))
        return self._last[1]

    def _build_filters(self, u):
        ns = self.space.n_schedule
        _, _, fc = self.space.decode(u[:ns])
        chan = dict(self.fixed)
        if fc is not None:
            chan["a_acc"] = low_pass_1(corner_hz=fc)
        rl = self.space.rate_lowpass(u)
        if rl is not None:
            chan["q_gyro"] = low_pass_2(freq_hz=rl[0], damping=rl[1])
        params = self.template.to_params(u[ns:])
        return self.template.build(**params), chan, params

    @property
    def n_loops(self) -> int:
        """Slices times dispersions."""
        return int(self.tab.P.shape[0])

    def evaluate(self, u, loops=None) -> tuple[np.ndarray, np.ndarray]:
        """Per-loop worst slack and exact closed-loop stability at ``u``.

        Loops are ordered dispersion-major (all slices of the first dispersion first);
        ``loops`` (indices) evaluates a subset.

        Raises
        ------
        lvctl.autopilot.design.InfeasibleDesignError
            The schedule targets cannot be met at a slice.
        """
        tab, f, dt = self.tab, self.f, self.dt
        ix = np.arange(self.n_loops) if loops is None else np.asarray(loops, dtype=int)
        g = np.tile(self.gains(u), (len(self.dispersions), 1))[ix]  # nominal flies all
        filt, chan, _ = self.filters(u)
        W = tab.W[ix]
        Wf = W.reshape(ix.size, -1)
        H = np.stack([_response(chan.get(m), f, dt) for m in MEASUREMENTS], axis=-1)
        Hw = np.stack([_response(chan.get(m), Wf, dt) for m in MEASUREMENTS], axis=-1)
        L = _response(filt, f, dt)[None] * np.einsum("sfi,fi,si->sf", tab.P[ix], H, g)
        Lw = (_response(filt, Wf, dt) * np.einsum("swi,swi,si->sw", tab.Pw[ix], Hw, g)
              ).reshape(W.shape)
        dchan = {m: digital_filter(h, dt)[1:] for m, h in chan.items() if h is not None}
        A, B, C, D = close_law(tab.Ad[ix], tab.Bd[ix], tab.Cd[ix], tab.Dd[ix],
                               *controller(g, dchan, digital_filter(filt, dt)[1:]))
        cl = rules.closed_loop(rules.roots_s(np.linalg.eigvals(A - B @ C / (1.0 + D)), dt),
                               self.req)
        s_resp = rules.grid_slack(L, Lw, f, self.req, drift_present=cl.drift_present,
                                  policies=tab.policies)
        return np.minimum(s_resp, rules.stability_slack(cl)), cl.stable

    def lag_deg(self, u) -> float:
        """Phase lag of the digital forward filter at 0.15 Hz (near the rigid crossover)."""
        filt = self.filters(u)[0]
        return float(-np.degrees(np.angle(_response(filt, np.array([0.15]), self.dt)[0])))

    def result(self, u, n_evaluations: int = 0) -> CodesignResult:
        """The :class:`CodesignResult` of ``u``."""
        per, stable = self.evaluate(u)
        w, z, fc = self.space.decode(u[:self.space.n_schedule])
        filt, _, params = self.filters(u)
        return CodesignResult(knots_t_s=self.knots, omega_c_rad_s=w, zeta_c=z,
                              accel_corner_hz=fc, rate_lowpass=self.space.rate_lowpass(u),
                              filter_params=params, filter=filt,
                              worst_slack=float(per.min()), slack_per_loop=per, stable=stable,
                              n_evaluations=int(n_evaluations))


def codesign(vehicle, t_s, *, template, space: CodesignSpace,
             options: CodesignOptions | None = None, **changes) -> CodesignResult:
    """Search the schedule targets and the forward filter against the sign-off's rule.

    Parameters
    ----------
    vehicle : lvctl.Vehicle
        With a nominal trajectory.
    t_s : array_like
        Design slices.
    template : lvctl.filters.FilterTemplate
        Forward bending filter (e.g. :func:`~lvctl.design.templates.saturn_template`).
    space : CodesignSpace
    options : CodesignOptions, optional
        Law, dispersions, requirements, objective and search budget.
    **changes
        Fields of :class:`CodesignOptions` overriding ``options``.

    Returns
    -------
    CodesignResult

    Raises
    ------
    InputError
        Bad options; a vehicle without a nominal trajectory.

    References
    ----------
    Mori (1999), section 5, Fig. 6; Jang et al. (Ares-I).
    """
    prob = CodesignProblem(vehicle, t_s, template=template, space=space, options=options,
                           **changes)
    o = prob.options
    margin_target, lag_weight, seed = o.margin_target, o.lag_weight, o.seed
    popsize, progress, design_slices, x0 = o.popsize, o.progress, o.design_slices, o.x0
    n_t = prob.t.size
    if design_slices is None or int(design_slices) >= n_t:
        active = np.arange(prob.n_loops)
    else:
        k = np.unique(np.round(np.linspace(0, n_t - 1, int(design_slices))).astype(int))
        active = np.concatenate([k + j * n_t for j in range(len(prob.dispersions))])
    n_eval = 0
    t_start = time.perf_counter()
    best = {"x": None, "f": math.inf}
    # the loops searched on (the rounds add to them) and the best point on them so far
    state = {"active": active, "best": best}

    def record(u, f):
        nonlocal n_eval
        n_eval += 1
        if f < best["f"]:
            best.update(x=np.array(u, dtype=float), f=f)
        return f

    def objective(u):
        return record(u, score(prob, u, state["active"], margin_target, lag_weight))

    def generation(_func, points):
        # scipy's map over a generation: scored together (on the pool's workers), then
        # recorded in the population's order (the same best whatever the worker count)
        points = list(points)
        fs = pool.scores(points, state["active"], margin_target, lag_weight)
        return [record(u, f) for u, f in zip(points, fs, strict=True)]

    def over_budget() -> bool:
        return (o.time_budget_s is not None
                and time.perf_counter() - t_start > float(o.time_budget_s))

    bounds = prob.bounds()
    lo, hi = np.array(bounds).T
    init = "sobol"
    if x0 is not None:
        x0 = np.clip(np.asarray(x0, dtype=float), lo, hi)
        rng = np.random.default_rng(seed)
        pop = lo + (hi - lo) * rng.random((max(5, int(popsize) * len(bounds)), len(bounds)))
        k = len(pop) // 3
        pop[1:k] = np.clip(x0 + 0.05 * (hi - lo) * rng.standard_normal((k - 1, len(bounds))),
                           lo, hi)
        pop[0] = x0
        init = pop
    gen = 0

    def callback(xk, convergence=0.0):
        nonlocal gen
        gen += 1
        if progress:
            took = time.perf_counter() - t_start
            left = took / gen * (int(o.maxiter) - gen)
            print(f"  codesign generation {gen}/{int(o.maxiter)}: {n_eval} evaluations, best "
                  f"objective {best['f']:+.4f} on {state['active'].size} loops; {took:.0f} s, "
                  f"about {left:.0f} s of search left (then polishing)", file=sys.stderr,
                  flush=True)
        return over_budget()  # True stops the search

    pool = GenerationPool(prob, o.workers)
    try:
        with pool:  # the whole population scored before it is updated: any worker count
            res = scipy.optimize.differential_evolution(
                objective, bounds, maxiter=int(o.maxiter), popsize=int(popsize), seed=seed,
                tol=1e-8, polish=False, init=init, callback=callback, updating="deferred",
                workers=generation)
        x, fx = res.x, res.fun
        x, fx = _polish_and_refine(prob, objective, x, fx, state, lo, hi, bounds, o,
                                   over_budget)
    except (KeyboardInterrupt, SystemExit) as exc:
        return _stopped(prob, best, n_eval, "interrupted", exc)
    except BaseException as exc:  # SIGTERM arrives as the CLI's Terminated
        if isinstance(exc, Exception):
            # a library that calls back into Python (CasADi, scipy) may turn the
            # interrupt into an error of its own: the signal record says what happened
            try:
                raise_if_signalled()
            except BaseException as sig:
                return _stopped(prob, best, n_eval, "interrupted", sig)
            raise
        return _stopped(prob, best, n_eval, "interrupted", exc)
    if over_budget():
        return dataclasses.replace(prob.result(x, n_evaluations=n_eval), stopped="time budget")
    return prob.result(x, n_evaluations=n_eval)


def _stopped(prob, best, n_eval, why, exc) -> CodesignResult:
    """The best point so far, marked as stopped (``interrupt`` carries ``exc``)."""
    if best["x"] is None:
        raise exc
    clear_signals()  # handled: the result carries it, and the best design may be written
    return dataclasses.replace(prob.result(best["x"], n_evaluations=n_eval), stopped=why,
                               interrupt=exc)


def _polish_and_refine(prob, objective, x, fx, state, lo, hi, bounds, o, over_budget):
    """Nelder-Mead polish and the outer-approximation rounds (skipped past the budget).

    ``state["active"]`` holds the loops ``objective`` evaluates; the rounds add to it.
    """
    active = state["active"]
    polish_evaluations, refine_rounds, progress = (o.polish_evaluations, o.refine_rounds,
                                                   o.progress)
    margin_target, add_per_round = o.margin_target, o.add_per_round
    for rnd in range(int(refine_rounds) + 1):
        if over_budget():
            break
        if polish_evaluations:
            # the objective is a max-min (non-smooth): a derivative-free local search
            x = np.clip(x, lo, hi)  # a start outside the bounds (e.g. --start) is moved in
            loc = scipy.optimize.minimize(objective, x, method="Nelder-Mead", bounds=bounds,
                                          options={"maxfev": int(polish_evaluations),
                                                   "xatol": 1e-6, "fatol": 1e-7,
                                                   "initial_simplex": _simplex(x, lo, hi)})
            if progress:
                print(f"  codesign polish: objective {fx:+.4f} -> {min(loc.fun, fx):+.4f} on "
                      f"{active.size} loops", file=sys.stderr, flush=True)
            if loc.fun <= fx:
                x, fx = loc.x, loc.fun
        if rnd == int(refine_rounds) or active.size == prob.n_loops:
            break
        # outer approximation: add the loops of the full grid that are worse than the
        # design grid's worst (or fail) and search again
        per, _ = prob.evaluate(x)
        worst_active = per[active].min()
        bad = np.setdiff1d(np.flatnonzero(per < min(worst_active, margin_target)), active)
        if bad.size == 0:
            break
        add = bad[np.argsort(per[bad])][:max(1, int(add_per_round))]
        active = np.union1d(active, add)
        state["active"] = active
        state["best"].update(x=np.array(x, dtype=float), f=math.inf)  # scores on new loops
        fx = objective(x)
        if progress:
            print(f"  codesign round {rnd + 1}: added {add.size} loops (worst {per.min():+.3f} "
                  f"on the full grid), {active.size} active", file=sys.stderr, flush=True)
    return x, fx


def _simplex(x, lo, hi, frac: float = 0.03):
    """Nelder-Mead start: ``x`` and one step of ``frac`` of the range per coordinate."""
    pts = [np.asarray(x, dtype=float)]
    for i in range(len(x)):
        y = pts[0].copy()
        step = frac * (hi[i] - lo[i])
        y[i] = y[i] + step if y[i] + step <= hi[i] else y[i] - step
        pts.append(y)
    return np.array(pts)
