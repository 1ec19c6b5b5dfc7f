"""The simulated warm start in one CasADi call per trajectory.

:func:`lvctl.trajectory.phases.roll_out` and :func:`~lvctl.trajectory.phases.natural_kick_end`
fly the guidance laws interval by interval from Python; the warm start calls them a few
dozen times (scan and bisection of the kick rate), some 15,000 CasADi calls whose
Python overhead dominated the optimiser's run time. :class:`RollOut` writes one
interval of those laws as a CasADi function (RK4 step, zero-lift attitude predictor,
altitude-hold attitude) and accumulates it over all intervals with
``Function.mapaccum``: the same arithmetic, one call per trajectory. The per-interval
inputs (mode flags, times, propulsion parameters, mass drops) are laid out in numpy.

References
----------
Mori, H. (1999), section 3 (the guidance laws flown).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from lvctl.trajectory.phases import _scale, rk4_step, state_scale

__all__ = ["RollOut", "interval_functions"]

_PAD = 32  # interval counts are padded to a multiple of this (no-op intervals, dt = 0)
# per-interval input rows
_U = ("kick", "zl", "jump", "hold", "drop", "t", "dt", "rate") + tuple(f"par{i}" for i in range(7))


def interval_functions(model, m0_kg, *, inputs=()) -> tuple[ca.Function, ca.Function]:
    """The guidance laws over one interval as CasADi functions ``(z[6], u[15]) -> ...``.

    ``roll_interval -> (z_next, z_node, rate)``: the laws of :func:`phases.roll_out`
    (kick, zero-lift predictor, altitude hold, mass drop, jump onto zero lift);
    ``kick_interval -> (z_next, alpha_next)``: kick or attitude hold, the angle of attack
    after the step (:func:`phases.natural_kick_end`). Rows of ``u``: :data:`_U`. With
    ``inputs`` (see :func:`lvctl.trajectory.phases.rk4_step`) both take them after ``u``.
    """
    sc = _scale(m0_kg)
    step = rk4_step(model, m0_kg, inputs=inputs)
    z = ca.MX.sym("z", 6)
    u = ca.MX.sym("u", len(_U))
    kick, zl, jump, hold, drop, t, dt, rate = (u[i] for i in range(8))
    par = u[8:15]
    z0 = ca.vertcat(z[0:4], z[4] - drop / sc[4], z[5])
    th = ca.if_else(jump > 0, _zl_sx(model, z0 * sc), z0[5])
    z0 = ca.vertcat(z0[0:5], th)
    dts = ca.fmax(dt, 1e-12)
    x1 = step(z0, 0.0, t, dt, par, *inputs) * sc
    r_zl = (_zl_sx(model, x1) - th) / dts
    thr = par[0] + par[1] * (t - par[2])
    r_hold = (_hold_sx(model, z0 * sc, thr * par[3]) - th) / dts
    r = -kick * rate + ca.if_else(zl > 0, r_zl, 0) + ca.if_else(hold > 0, r_hold, 0)
    roll = ca.Function("lvk_R", [z, u, *inputs], [step(z0, r, t, dt, par, *inputs), z0, r])
    zk = ca.vertcat(z[0:4], z[4] - drop / sc[4], z[5])
    zn = step(zk, -kick * rate, t, dt, par, *inputs)
    kick_f = ca.Function("lvk_K", [z, u, *inputs], [zn, zn[5] - _zl_sx(model, zn * sc)])
    return roll, kick_f


class RollOut:
    """Batched roll-outs of the guidance laws for one model (see module docstring).

    Parameters
    ----------
    model : AscentModel
    m0_kg : float
        Lift-off mass (state scale).
    functions : (casadi.Function, casadi.Function), optional
        The two interval functions of :func:`interval_functions` (for instance compiled,
        :attr:`lvctl.trajectory.kernels.Kernels.R_c` and ``K_c``); default: built here.
    """

    def __init__(self, model, m0_kg: float, *, functions=None):
        self.sc = state_scale(m0_kg)
        self._acc: dict = {}
        self._step, self._kick_step = (interval_functions(model, m0_kg) if functions is None
                                       else functions)
        self._kick_cache: dict = {}

    def _run(self, z0: np.ndarray, U: np.ndarray):
        n = U.shape[1]
        n_pad = _PAD * max(1, math.ceil(n / _PAD))
        if n_pad not in self._acc:
            self._acc[n_pad] = self._step.mapaccum("roll", n_pad)
        Up = np.zeros((len(_U), n_pad))
        Up[:, :n] = U
        Up[8:15, n:] = U[8:15, -1:]
        znext, znode, r = self._acc[n_pad](z0, Up)
        return (np.asarray(znext)[:, :n], np.asarray(znode)[:, :n],
                np.asarray(r).ravel()[:n])

    def roll_out(self, phases, times: dict, *, kick_rate_rad_s: float,
                 hold_stage: int | None = None):
        """Same as :func:`lvctl.trajectory.phases.roll_out` (scaled node states, rates)."""
        cols, bounds = [], []
        prev_mode = None
        for ph in phases:
            t0, t1 = ph.span(times)
            dt = max(t1 - t0, 0.0) / ph.n
            hold = ph.mode == "free" and ph.seg.stage == hold_stage
            zl = ph.mode == "zero_lift" or (ph.mode == "free" and not hold)
            U = np.zeros((len(_U), ph.n))
            U[0] = ph.mode == "kick"
            U[1] = zl and dt > 0
            U[2, 0] = U[1, 0] and ph.mode == "zero_lift" and prev_mode != "zero_lift"
            U[3] = (not zl) and hold and dt > 0
            U[4, 0] = ph.drop_kg
            U[5] = t0 + np.arange(ph.n) * dt
            U[6] = dt
            U[7] = kick_rate_rad_s
            U[8:15] = ph.par()[:, None]
            cols.append(U)
            bounds.append(ph.n)
            prev_mode = ph.mode
        z = np.array([0.0, 0.0, 0.0, 0.5 * math.pi, 1.0, 0.5 * math.pi])  # m0 / scale = 1
        with np.errstate(all="ignore"):
            znext, znode, r = self._run(z, np.concatenate(cols, axis=1))
        Zs, Rs, k = [], [], 0
        for n in bounds:
            Zs.append(np.column_stack([znode[:, k:k + n], znext[:, k + n - 1]]))
            Rs.append(r[k:k + n])
            k += n
        return Zs, Rs

    def kick_end(self, segments, t_kick_s: float, rate_rad_s: float, *,
                 kick_duration_s: float, duration_max_s: float,
                 dt_s: float = 0.1) -> float | None:
        """Same as :func:`lvctl.trajectory.phases.natural_kick_end`."""
        return self.kick_ends(segments, t_kick_s, [rate_rad_s], kick_duration_s=kick_duration_s,
                              duration_max_s=duration_max_s, dt_s=dt_s)[0]

    def kick_ends(self, segments, t_kick_s: float, rates_rad_s, *, kick_duration_s: float,
                  duration_max_s: float, dt_s: float = 0.1) -> list[float | None]:
        """:meth:`kick_end` for several kick rates, flown in one call (results memoised)."""
        skey = (tuple(segments), t_kick_s, kick_duration_s, duration_max_s, dt_s)
        memo = self._kick_cache.setdefault(skey, {})
        todo = [float(r) for r in dict.fromkeys(float(r) for r in rates_rad_s) if r not in memo]
        if todo:
            if "sched" not in memo:
                memo["sched"] = _kick_schedule(segments, t_kick_s, kick_duration_s,
                                               duration_max_s, dt_s)
            U, t_after, lock, kicking = memo["sched"]
            n, m = U.shape[1], len(todo)
            key = ("kick", n, m)
            if key not in self._acc:
                self._acc[key] = self._kick_step.mapaccum("kick_roll", n).map(m)
            Ub = np.tile(U, (1, m))
            Ub[7] = np.repeat(todo, n)
            z = np.tile(np.array([0.0, 0.0, 0.0, 0.5 * math.pi, 1.0, 0.5 * math.pi])[:, None],
                        (1, m))
            with np.errstate(all="ignore"):
                _, alpha = self._acc[key](z, Ub)
            alpha = np.asarray(alpha).reshape(m, n)
            for j, r in enumerate(todo):
                memo[r] = _first_crossing(alpha[j], t_after, lock, kicking, U[6],
                                          t_kick_s + kick_duration_s)
        return [memo[float(r)] for r in rates_rad_s]


def _first_crossing(alpha, t_after, lock, kicking, h, t_kick_end):
    """The loop of :func:`natural_kick_end` over precomputed angles of attack."""
    a_prev = 0.0
    for k in range(alpha.size):
        t = t_after[k]
        if lock[k] or kicking[k] or t <= t_kick_end + 1e-9:
            if not lock[k]:
                a_prev = alpha[k]
            continue
        a = alpha[k]
        if a >= 0.0 > a_prev:
            return float(t - h[k] * a / (a - a_prev))
        a_prev = a
    return None


def _kick_schedule(segments, t_kick_s, kick_duration_s, duration_max_s, dt_s):
    """Time steps of :func:`natural_kick_end` (they do not depend on the state)."""
    rows, t_after, locks, kicks = [], [], [], []
    t, seg_i = 0.0, 0
    t_kick_end = t_kick_s + kick_duration_s
    t_end = t_kick_end + duration_max_s
    drop = 0.0
    while t < t_end - 1e-12:
        while segments[seg_i].t1_s <= t + 1e-12 and seg_i < len(segments) - 1:
            seg_i += 1
            drop += segments[seg_i].drop_kg
        seg = segments[seg_i]
        lock = t < t_kick_s - 1e-12
        kicking = t_kick_s - 1e-12 <= t < t_kick_end - 1e-12
        nxt = t_kick_s if lock else (t_kick_end if kicking else t_end)
        h = min(dt_s, nxt - t, seg.t1_s - t)
        par = [seg.throttle0, seg.throttle_rate_per_s, seg.t0_s, seg.thrust_vac_N,
               seg.thrust_sl_N, seg.mass_flow_kg_s, 1.0 if lock else 0.0]
        rows.append([1.0 if kicking else 0.0, 0.0, 0.0, 0.0, drop, t, h, 0.0, *par])
        drop = 0.0
        t += h
        t_after.append(t)
        locks.append(lock)
        kicks.append(kicking)
    return np.array(rows).T, np.array(t_after), np.array(locks), np.array(kicks)


def _zl_sx(model, x):
    return model.gamma_air(x[0:5], model.wind(x[0]))


def _hold_sx(model, x, thrust_N):
    r = ca.fmax(model.radius_m + x[0], 1.0)
    g = model.mu_m3_s2 / (r * r)
    need = g - (x[2] * ca.cos(x[3])) ** 2 / r - x[2] * ca.sin(x[3]) / 30.0
    return ca.asin(ca.fmin(ca.fmax(need * x[4] / ca.fmax(thrust_N, 1e-9), -0.9), 0.9))
