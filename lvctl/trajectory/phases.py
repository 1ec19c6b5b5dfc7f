"""Guidance phases over the propulsion segments, the RK4 shooting step, the warm start.

Guidance modes: ``vertical`` (flight-path angle held, attitude 90 deg), ``kick``
(constant pitch rate), ``transition`` (optimised pitch rate bringing the angle of attack
the kick built up back to zero: during a pitch-down kick the path lags the attitude),
``zero_lift`` (attitude = gamma - alpha_w at every node),
``free`` (optimised pitch rate), ``coast`` (attitude held). Mode switches are the
decision times ``t_kick``, ``t_kick_end``, ``t_zero_lift_start``, ``t_zero_lift_end`` and
``t_cutoff``; each
stays inside the propulsion segment where the warm start puts it.

References
----------
Mori, H. (1999), section 3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from lvctl.trajectory.segments import Segment

__all__ = ["Phase", "TIME_NAMES", "rk4", "rk4_step", "STATE_SCALE_NAMES",
           "state_scale", "roll_out", "natural_kick_end"]

TIME_NAMES = ("t_kick_s", "t_kick_end_s", "t_zero_lift_start_s", "t_zero_lift_end_s",
              "t_cutoff_s")
STATE_SCALE_NAMES = ("h_m", "s_m", "V_m_s", "gamma_rad", "m_kg", "theta_rad")


@dataclass(frozen=True)
class Phase:
    """A stretch with one guidance mode inside one propulsion segment.

    ``t0`` / ``t1`` are a float (fixed) or the name of a decision time.
    """

    mode: str
    seg: Segment
    t0: float | str
    t1: float | str
    n: int
    drop_kg: float

    def span(self, times: dict) -> tuple[float, float]:
        """``(t0, t1)`` with decision times looked up in ``times``."""
        t0 = times[self.t0] if isinstance(self.t0, str) else self.t0
        t1 = times[self.t1] if isinstance(self.t1, str) else self.t1
        return float(t0), float(t1)

    def par(self) -> np.ndarray:
        """Shooting-step parameters ``[thr0, thr_rate, seg_t0, T_vac, T_sl, mdot, lock]``."""
        s = self.seg
        return np.array([s.throttle0, s.throttle_rate_per_s, s.t0_s, s.thrust_vac_N,
                         s.thrust_sl_N, s.mass_flow_kg_s,
                         1.0 if self.mode == "vertical" else 0.0])


def state_scale(m0_kg: float) -> np.ndarray:
    """Scale of the shooting state ``[h, s, V, gamma, m, theta]``."""
    return np.array([1e4, 1e5, 1e3, 1.0, m0_kg, 1.0])


def _scale(m0_kg):
    """:func:`state_scale` for a number or a CasADi symbol."""
    if isinstance(m0_kg, ca.MX | ca.SX):
        return ca.vertcat(1e4, 1e5, 1e3, 1.0, m0_kg, 1.0)
    return state_scale(m0_kg)


def rk4(model, m0_kg, z, rate, t0, dt, par):
    """The RK4 step of :func:`rk4_step` as an expression of its (symbolic) arguments.

    ``model`` supplies ``rhs(x, theta, prop)``; it is called for the four stages in
    order (``k1`` to ``k4``).
    """
    sc = _scale(m0_kg)

    def f(zz, t):
        x = zz * sc
        thr = par[0] + par[1] * (t - par[2])
        prop = ca.vertcat(thr * par[3], thr * par[4], thr * par[5], par[6])
        xd = model.rhs(x[0:5], x[5], prop)
        return ca.vertcat(xd, rate) / sc

    k1 = f(z, t0)
    k2 = f(z + 0.5 * dt * k1, t0 + 0.5 * dt)
    k3 = f(z + 0.5 * dt * k2, t0 + 0.5 * dt)
    k4 = f(z + dt * k3, t0 + dt)
    return z + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


def rk4_step(model, m0_kg, *, inputs=()) -> ca.Function:
    """One RK4 step of the scaled state ``z = [h, s, V, gamma, m, theta] / scale``.

    ``F(z, rate, t0, dt, par, *inputs) -> z_next`` with ``theta' = rate`` and the model's
    dynamics (wind composed) for the rest; ``par`` as :meth:`Phase.par`. ``model`` is
    an :class:`~lvctl.models.ascent.AscentModel` or, with ``inputs`` (MX symbols the
    model's expressions and ``m0_kg`` depend on), an
    :class:`~lvctl.models.ascent.AscentFunctions`.
    """
    z = ca.MX.sym("z", 6)
    rate = ca.MX.sym("rate")
    t0 = ca.MX.sym("t0")
    dt = ca.MX.sym("dt")
    par = ca.MX.sym("par", 7)
    z1 = rk4(model, m0_kg, z, rate, t0, dt, par)
    names = ["z", "rate", "t0", "dt", "par"] + [f"d{i}" for i in range(len(inputs))]
    return ca.Function("ascent_rk4", [z, rate, t0, dt, par, *inputs], [z1], names, ["z_next"])


def roll_out(model, phases, times: dict, m0_kg: float, *, kick_rate_rad_s: float,
             hold_stage: int | None = None, step=None):
    """Fly the phases with the RK4 step; see :func:`_roll_out`.

    Floating-point warnings of diverging trial guesses are silenced: their caller
    rejects those guesses.
    """
    with np.errstate(all="ignore"):
        return _roll_out(model, phases, times, m0_kg, kick_rate_rad_s=kick_rate_rad_s,
                         hold_stage=hold_stage, step=step)


def _roll_out(model, phases, times: dict, m0_kg: float, *, kick_rate_rad_s: float,
              hold_stage: int | None = None, step=None):
    """Fly the phases with the RK4 step (the warm start, consistent with the transcription).

    Zero-lift nodes get ``theta = gamma - alpha_w`` (the guess may jump onto it at the
    kick end); free phases continue the zero-lift turn, except in stage ``hold_stage``
    where the attitude holds the altitude (thrust balancing gravity less centrifugal
    acceleration, with a 30 s damping of the climb rate): a guess for orbit targets.

    Returns
    -------
    Z : list of ndarray (6, n + 1)
        Scaled node states per phase.
    R : list of ndarray (n,)
        Pitch rate per interval.
    """
    step = rk4_step(model, m0_kg) if step is None else step
    sc = state_scale(m0_kg)
    z = np.array([0.0, 0.0, 0.0, 0.5 * math.pi, m0_kg, 0.5 * math.pi]) / sc
    zs, rs = [], []
    prev_mode = None
    for ph in phases:
        t0, t1 = ph.span(times)
        dt = max(t1 - t0, 0.0) / ph.n
        par = ph.par()
        Z = np.zeros((6, ph.n + 1))
        R = np.zeros(ph.n)
        Z[:, 0] = z
        Z[4, 0] -= ph.drop_kg / sc[4]
        for k in range(ph.n):
            t = t0 + k * dt
            hold = ph.mode == "free" and ph.seg.stage == hold_stage
            zl = ph.mode == "zero_lift" or (ph.mode == "free" and not hold)
            if ph.mode == "kick":
                r = -kick_rate_rad_s
            elif zl and dt > 0:
                if ph.mode == "zero_lift" and k == 0 and prev_mode != "zero_lift":
                    Z[5, k] = _zl(model, Z[:, k] * sc)
                x1 = np.asarray(step(Z[:, k], 0.0, t, dt, par)).ravel() * sc
                r = (_zl(model, x1) - Z[5, k]) / dt
            elif hold and dt > 0:
                r = (_hold(model, Z[:, k] * sc, ph.seg.prop(t)[0]) - Z[5, k]) / dt
            else:
                r = 0.0
            R[k] = r
            Z[:, k + 1] = np.asarray(step(Z[:, k], r, t, dt, par)).ravel()
        zs.append(Z)
        rs.append(R)
        z = Z[:, -1]
        prev_mode = ph.mode
    return zs, rs


def natural_kick_end(model, segments, t_kick_s: float, rate_rad_s: float, m0_kg: float, *,
                     kick_duration_s: float, duration_max_s: float, step=None,
                     dt_s: float = 0.1) -> float | None:
    """Time where the angle of attack returns to zero after a kick, attitude then held.

    During a pitch-down kick the flight-path angle lags the attitude (``alpha < 0``);
    with the attitude held afterwards, the normal force and gravity turn the path
    down and ``alpha`` comes back to zero: the zero-lift turn can start there without
    an attitude jump. Returns that time (linear interpolation between ``dt_s`` steps),
    or None if it does not happen within ``duration_max_s`` after the kick.
    """
    step = rk4_step(model, m0_kg) if step is None else step
    sc = state_scale(m0_kg)
    z = np.array([0.0, 0.0, 0.0, 0.5 * math.pi, m0_kg, 0.5 * math.pi]) / sc
    t = 0.0
    seg_i = 0
    a_prev = 0.0
    t_kick_end = t_kick_s + kick_duration_s
    t_end = t_kick_end + duration_max_s
    while t < t_end - 1e-12:
        while segments[seg_i].t1_s <= t + 1e-12 and seg_i < len(segments) - 1:
            seg_i += 1
            z = z.copy()
            z[4] -= segments[seg_i].drop_kg / sc[4]
        seg = segments[seg_i]
        lock = t < t_kick_s - 1e-12
        kicking = t_kick_s - 1e-12 <= t < t_kick_end - 1e-12
        nxt = t_kick_s if lock else (t_kick_end if kicking else t_end)
        h = min(dt_s, nxt - t, seg.t1_s - t)
        par = np.array([seg.throttle0, seg.throttle_rate_per_s, seg.t0_s, seg.thrust_vac_N,
                        seg.thrust_sl_N, seg.mass_flow_kg_s, 1.0 if lock else 0.0])
        z = np.asarray(step(z, -rate_rad_s if kicking else 0.0, t, h, par)).ravel()
        t += h
        if lock or kicking or t <= t_kick_end + 1e-9:
            if not lock:
                a_prev = z[5] - _zl(model, z * sc)
            continue
        alpha = z[5] - _zl(model, z * sc)
        if alpha >= 0.0 > a_prev:
            return t - h * alpha / (alpha - a_prev)
        a_prev = alpha
    return None


def _hold(model, x, thrust_N) -> float:
    r = max(model.radius_m + x[0], 1.0)
    g = model.mu_m3_s2 / (r * r)
    need = g - (x[2] * math.cos(x[3])) ** 2 / r - x[2] * math.sin(x[3]) / 30.0
    return math.asin(min(max(need * x[4] / max(thrust_N, 1e-9), -0.9), 0.9))


def _zl(model, x) -> float:
    return float(model.gamma_air(x[0:5], float(model.wind(x[0]))))
