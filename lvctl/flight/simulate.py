"""Fly a plan: many runs at once, one control period at a time.

Every run is a column: the flight model's period function (compiled, mapped over the
runs) integrates all of them over one control period; between periods the digital flight
software of all runs is evaluated with numpy (its filters, gains and guidance are the same
for every run, its states and measurements are not). Nothing is compiled per run, per wind
or per dispersion: the coefficients, winds and failures are inputs.

A run is *lost* when its state is no longer finite, its attitude error passes 1 rad or it
falls below the pad: its state is then held and the time is reported
(:attr:`FlightResult.lost_at_s`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from lvctl.errors import InputError
from lvctl.flight._coefficients import _tc_apply, _wind_at
from lvctl.flight.model import ENV_NAMES, initial_state
from lvctl.flight.kernel import Direct
from lvctl.flight.lateral_fly import LateralFlight
from lvctl.flight.plan import FlightPlan
from lvctl.flight.runs import RunSet
from lvctl.flight.software import DigitalLaw

__all__ = ["FlightResult", "FlightSnapshot", "fly", "PEAK_NAMES"]

#: Peaks tracked per run (absolute values, SI units).
PEAK_NAMES = ("q_alpha_Pa_rad", "alpha_rad", "beta_rad", "beta_dot_rad_s", "q_Pa")

_LOST_ATTITUDE_RAD = 1.0
_Q_FLOOR = 0.1  # of the program's max q: below it alpha is not a peak (pad, tower, low speed)


@dataclass(frozen=True, eq=False)
class FlightResult:
    """The runs of one :func:`fly`.

    Attributes
    ----------
    t_s : ndarray, shape (n_rec,)
        Recorded samples.
    outputs : dict of str to ndarray, shape (n_rec, n)
        The flight model's outputs (:data:`lvctl.flight.model.OUT_NAMES`, bending moments
        ``M_<station>``) and ``theta_cmd``, ``beta_cmd`` at the recorded samples.
    peaks : dict of str to ndarray, shape (n,)
        Largest absolute value over the flight (:data:`PEAK_NAMES`, ``M_<station>``); the
        angle of attack and ``q alpha`` only where ``q`` is at least 10 % of the program's
        largest (on the pad and the tower the wind angle means nothing). ``Peq_<station>``
        (beam vehicles): the most compressive equivalent axial load ``P - 4 |M| / D`` over
        the flight, negative (Mori eq. 16 and 23).
    final : dict of str to ndarray, shape (n,)
        State at the end: ``altitude_m``, ``speed_m_s``, ``gamma_rad``, ``downrange_m``,
        ``mass_kg``, ``z_m``. A three-axis plan adds its yaw and roll outputs, peaks
        (:data:`lvctl.flight.lateral_fly.LATERAL_PEAKS`, ``M_<station>_yaw``,
        ``M_<station>_resultant``), final ``y_m``, ``psi_rad``, ``phi_rad`` and the time
        on the mixing's limits (``time_on_limits_s["mixing"]``).
    time_on_limits_s : dict of str to ndarray, shape (n,)
        Time with the gimbal command on its position limit and the gimbal on its rate limit.
    lost_at_s : ndarray, shape (n,)
        When a run was lost (nan: flown to the end).
    t_end_s : float
    compiled : bool
    """

    t_s: np.ndarray
    outputs: dict
    peaks: dict
    final: dict
    time_on_limits_s: dict
    lost_at_s: np.ndarray
    t_end_s: float
    compiled: bool = False
    extra: dict = field(default_factory=dict)

    @property
    def n(self) -> int:
        """Number of runs."""
        return int(self.lost_at_s.size)


@dataclass(frozen=True, eq=False)
class FlightSnapshot:
    """Everything a flight needs to continue from sample ``k`` (states of every run).

    Attributes
    ----------
    k : int
        Sample index in the plan.
    X, Y : ndarray
        Flight-model states and outputs, ``(n_states, n)`` and ``(n_outputs, n)``.
    law : tuple
        Filter states of the flight software (:meth:`DigitalLaw.snapshot`).
    commands : ndarray, shape (n_buffer, n)
        Commands computed in the last periods (the delay line).
    theta_guidance_rad : ndarray, shape (n,)
        The guidance attitude command held.
    lateral : tuple or None
        The yaw and roll states of a three-axis plan (:meth:`LateralFlight.snapshot`).
    """

    k: int
    X: np.ndarray
    Y: np.ndarray
    law: tuple
    commands: np.ndarray
    theta_guidance_rad: np.ndarray
    lateral: tuple | None = None

    def runs(self, n: int) -> FlightSnapshot:
        """The snapshot given to ``n`` runs (a one-run snapshot repeated)."""
        def rep(a):
            return np.array(np.broadcast_to(a[..., :1] if a.shape[-1] != n else a,
                                            a.shape[:-1] + (n,)))
        xf, xch = self.law
        return FlightSnapshot(self.k, rep(self.X), rep(self.Y),
                              (rep(xf), {i: rep(x) for i, x in xch.items()}),
                              rep(self.commands), rep(self.theta_guidance_rad), self.lateral)


def _aero_intervals(plan: FlightPlan, mach: np.ndarray) -> np.ndarray:
    """``hermite_locate`` of the Mach table at each run's Mach number, ``(12, n)``."""
    tab = plan.aero
    x = tab.x
    mc = np.clip(mach, x[0], x[-1])
    j = np.clip(np.searchsorted(x, mc, side="right") - 1, 0, x.size - 2)
    out = np.empty((12, mach.size))
    out[0], out[1] = x[0], x[-1]
    out[2] = x[j]
    out[3] = x[j + 1] - x[j]
    out[4:6] = tab.y[j].T
    out[6:8] = tab.d[j].T
    out[8:10] = tab.y[j + 1].T
    out[10:12] = tab.d[j + 1].T
    return out


def fly(plan: FlightPlan, runs: RunSet | None = None, *, record_every_s: float | None = None,
        record: tuple[str, ...] | None = None, t_end_s: float | None = None,
        start: FlightSnapshot | None = None, snapshot_at_s: float | None = None,
        progress=None) -> FlightResult:
    """Fly the runs of ``runs`` through the whole plan at once.

    Parameters
    ----------
    plan : FlightPlan
        From :func:`lvctl.flight.flight_plan`.
    runs : RunSet, optional
        Dispersions, winds, failures, gain factors and delays of each run (default: one
        nominal run in calm air).
    record_every_s : float, optional
        Spacing of the recorded outputs (default: every sample).
    record : tuple of str, optional
        Outputs recorded (default: all).
    t_end_s : float, optional
        Stop earlier than the plan's end.
    start : FlightSnapshot, optional
        Continue from a snapshot (of one run, given to every run, or of as many runs)
        instead of lift-off.
    snapshot_at_s : float, optional
        Keep a :class:`FlightSnapshot` at the first sample at or after this time
        (``result.extra["snapshot"]``).
    progress : callable, optional
        Called as ``progress(t_s, t_end_s)`` about every simulated second.

    Returns
    -------
    FlightResult

    References
    ----------
    Mori (1999), section 5 (the digital loop), eq. 27 (guidance); Sleeper (1966),
    pp. 9-13 (nonlinear equations, engine limits).
    """
    runs = runs or RunSet()
    R = runs.n
    fm = plan.model
    T = plan.sample_time_s
    t_all = plan.t_s
    if t_end_s is not None:
        t_all = t_all[t_all <= float(t_end_s) + 1e-9]
    nk = t_all.size - 1
    names = fm.output_names
    oi = {nm: i for i, nm in enumerate(names)}
    rec_names = (*names, "theta_cmd") if record is None else tuple(record)
    unknown = [r for r in rec_names if r not in oi and r not in ("theta_cmd",)]
    if unknown:
        raise InputError(f"fly: record {unknown} are not outputs {list(names)}")
    every = 1 if record_every_s is None else max(1, int(round(record_every_s / T)))
    rec_k = np.arange(0, nk + 1, every)
    if rec_k[-1] != nk:
        rec_k = np.append(rec_k, nk)
    rec = {nm: np.empty((rec_k.size, R)) for nm in rec_names}
    rec_t = t_all[rec_k]
    loads = [nm for nm in names if nm.startswith("M_")]
    peaks = {nm: np.zeros(R) for nm in PEAK_NAMES + tuple(loads)}
    share = plan.mass_above_share if loads else None  # equivalent axial loads (Mori eq. 23)
    peq = [f"Peq_{nm[2:]}" for nm in loads] if share is not None else []
    peaks.update({nm: np.full(R, np.inf) for nm in peq})
    four_over_d = 4.0 / float(plan.vehicle.geometry.diameter_m)
    on_pos, on_rate = np.zeros(R), np.zeros(R)
    lost_at = np.full(R, np.nan)

    # run-dependent constants
    P_scale = runs.p_scale if runs.p_scale is not None else None
    P_off = runs.p_offset if runs.p_offset is not None else None
    rate_lim = plan.rate_limit_rad_s * runs.rate_limit_scale
    pos_lim = np.full(R, plan.position_limit_rad)
    noisy = bool(np.any(runs.sensor_noise > 0))
    noise = None
    if noisy:  # each run's own stream: the same noise whatever chunk it flies in
        noise = np.stack([np.random.default_rng([int(runs.seed), int(r)]).standard_normal(
            (t_all.size, 4)) for r in runs.run_id], axis=-1)  # (n_samples, 4, R)
    idx = plan.index

    n_par = plan.P.shape[0]
    ps_np = (np.ones((n_par, R)) if P_scale is None
             else np.array(np.broadcast_to(P_scale, (n_par, R))))
    po_np = (np.zeros((n_par, R)) if P_off is None
             else np.array(np.broadcast_to(P_off, (n_par, R))))

    tcs_now = None
    ps_dm = po_dm = None

    def prop_at(t, lock):
        pr = plan.prop_at(t, lock)
        out = np.empty((4, R))
        out_f = np.where(t >= runs.engine_out_at_s, 1 - runs.engine_out_thrust_loss, 1.0)
        ts = runs.thrust_scale * out_f
        out[0] = pr[0] * ts
        out[1] = pr[1] * ts
        out[2] = pr[2] * ts / runs.isp_scale
        out[3] = lock
        return out

    tc_row = idx["Tc"]

    def env_at(t, gnom):
        e = np.empty((len(ENV_NAMES), R))
        e[0] = runs.cn_scale
        e[1] = (t >= runs.stuck_at_s).astype(float)
        e[2] = runs.misalign_rad
        e[3] = pos_lim
        e[4] = rate_lim
        e[5] = gnom
        return e

    def tc_scale(t):
        # engine out: the control thrust's share of the (reduced) thrust
        lost_t = np.where(t >= runs.engine_out_at_s, runs.engine_out_thrust_loss, 0.0)
        lost_c = np.where(t >= runs.engine_out_at_s, runs.engine_out_control_loss, 0.0)
        return (1 - lost_c) / np.maximum(1 - lost_t, 1e-9)

    # flight software
    law = DigitalLaw(plan.channels, plan.forward, R)
    delay = plan.delay_s + runs.extra_delay_s  # applied from margin_from_s
    n_buf = int(math.floor(float(np.max(delay)) / T + 1e-9)) + 2
    ubuf = np.zeros((n_buf, R))  # ubuf[j] = command computed j periods ago
    theta_g = np.zeros(R)
    guid = plan.guidance
    n_g = guid.n_ratio if guid is not None else 0
    kern = plan.kernels
    X = initial_state(fm, plan.vehicle.liftoff_mass_kg * runs.mass_scale)
    lock_until = plan.pitch.t_kick_s
    # outputs at the first sample
    t0 = float(t_all[0])
    gnom0 = np.interp(t0, plan.pitch.t_s, plan.pitch.gamma_rad)
    p0 = plan.parameters_at(t0)
    pr0 = prop_at(t0, 1.0 if t0 < lock_until else 0.0)
    e0 = env_at(t0, gnom0)
    w = _wind_at(runs, X[0])
    rhs = kern.mapped("rhs", R)
    aero0 = _aero_intervals(plan, np.zeros(R))
    Y = np.asarray(rhs(X, np.zeros((1, R)), w[None],
                       _tc_apply(p0 * ps_np + po_np, tc_row, tc_scale(t0)),
                       pr0, e0, aero0, plan.constants)[1])
    k0 = 0
    if start is not None:
        st = start.runs(R)
        k0 = int(st.k)
        X, Y = st.X.copy(), st.Y.copy()
        law.restore(st.law, R)
        nb = min(n_buf, st.commands.shape[0])
        ubuf[:nb] = st.commands[:nb]
        theta_g = st.theta_guidance_rad.copy()
        p0 = plan.parameters_at(float(t_all[k0]))
    snap = None
    fun_held = kern.mapped("held", R)
    fun_split = kern.mapped("period", R)
    i_rec = 0
    j_th, j_q, j_a, j_al = oi["theta_gyro"], oi["q_gyro"], oi["a_acc"], oi["alpha"]
    i_mach, i_alt, i_q = oi["mach"], oi["altitude_m"], oi["q_Pa"]
    q_nom = plan.pitch.q_Pa if plan.pitch.q_Pa is not None else np.zeros(1)
    q_floor = _Q_FLOOR * float(np.max(q_nom))
    next_progress = 1.0
    g_idx = [oi[nm] for nm in ("q_alpha_Pa_rad", "alpha", "beta", "beta_dot", "q_Pa")]
    load_idx = [oi[nm] for nm in loads]
    i_xa, i_fax = oi["axial_aero_N"], oi["net_axial_N"]
    ok = np.ones(R, dtype=bool)
    if k0 > 0:
        rec_k = rec_k[rec_k >= k0]
        rec = {nm: np.empty((rec_k.size, R)) for nm in rec_names}
        rec_t = t_all[rec_k]
    lat = None if plan.lateral is None else LateralFlight(  # yaw, roll, mixing (axes="all")
        plan, runs, t_all, rec_k, p_scale=ps_np, p_offset=po_np, rate_limit_rad_s=rate_lim,
        n_buffer=n_buf, q_floor_Pa=q_floor)
    if lat is not None:
        if start is not None and st.lateral is not None:
            lat.restore(st.lateral)
        lat.start(k0)
    for k in range(k0, nk + 1):
        t = float(t_all[k])
        if snapshot_at_s is not None and snap is None and t >= snapshot_at_s - 1e-9:
            snap = FlightSnapshot(k, X.copy(), Y.copy(), law.snapshot(), ubuf.copy(),
                                  theta_g.copy(), None if lat is None else lat.snapshot())
        # measurements at t_k
        meas = np.stack([Y[j_th], Y[j_q], Y[j_a], Y[j_al]]) + runs.sensor_bias
        if noisy:
            meas = meas + runs.sensor_noise * noise[k]
        th_c = float(plan.pitch.theta_cmd(t))
        kick = np.where((t >= runs.margin_from_s)
                        & (t < runs.margin_from_s + runs.kick_duration_s), runs.kick_rad, 0.0)
        if guid is not None and t >= plan.guidance_start_s:
            if int(round((t - plan.guidance_start_s) / T)) % n_g == 0:
                ax = float(plan.axial_accel_m_s2[min(k, plan.axial_accel_m_s2.size - 1)])
                if ax > 0:
                    kz = guid.omega_rad_s**2 / ax
                    kv = 2 * guid.damping * guid.omega_rad_s / ax
                    # faded in over one guidance time constant: no step at engagement
                    fade = min(1.0, (t - plan.guidance_start_s) * guid.omega_rad_s)
                    theta_g = fade * np.clip(-(kz * Y[oi["z_m"]] + kv * Y[oi["z_dot_m_s"]]),
                                             -plan.guidance_limit_rad, plan.guidance_limit_rad)
        th_cmd = th_c + theta_g + kick
        q_cmd = float(plan.pitch.rate_cmd(t))
        # record
        if i_rec < rec_k.size and rec_k[i_rec] == k:
            for nm in rec_names:
                rec[nm][i_rec] = th_cmd if nm == "theta_cmd" else Y[oi[nm]]
            i_rec += 1
        aloft = Y[i_q] >= q_floor  # alpha means nothing on the pad: peaks with some q
        for nm, j in zip(PEAK_NAMES, g_idx, strict=True):
            v = np.abs(Y[j]) if nm not in ("alpha_rad", "q_alpha_Pa_rad") else np.where(
                aloft, np.abs(Y[j]), 0.0)
            np.maximum(peaks[nm], v, out=peaks[nm])
        for nm, j in zip(loads, load_idx, strict=True):
            np.maximum(peaks[nm], np.abs(Y[j]), out=peaks[nm])
        for nm, j, sh in zip(peq, load_idx, share[min(k, share.shape[0] - 1)] if peq else (),
                             strict=True):
            axial = -(Y[i_xa] + Y[i_fax] * sh)  # tension positive
            np.minimum(peaks[nm], axial - four_over_d * np.abs(Y[j]), out=peaks[nm])
        if k == nk:
            break
        # the digital law: u = -F [g . H e]
        g = plan.gains[min(k, plan.gains.shape[0] - 1)]
        e = meas.copy()
        e[0] = meas[0] - th_cmd
        e[1] = meas[1] - q_cmd  # the program's rate command (feed-forward, not in the loop)
        u = law.step(e, g)
        active = t >= runs.margin_from_s
        u = np.where(active, u * runs.gain_factor, u)
        u = u if lat is None else lat.command(k, t, u)  # the engines' realised pitch command
        ubuf = np.roll(ubuf, 1, axis=0)
        ubuf[0] = u
        d = np.where(active, delay, plan.delay_s)
        m = np.floor(d / T + 1e-9).astype(int)
        phi = d / T - m
        cols = np.arange(R)
        cmd_b = ubuf[m, cols]
        cmd_a = ubuf[np.minimum(m + 1, n_buf - 1), cols]
        # one period
        t1 = float(t_all[k + 1])
        lock0 = 1.0 if t < lock_until else 0.0
        gn0 = np.interp(t, plan.pitch.t_s, plan.pitch.gamma_rad)
        gn1 = np.interp(t1, plan.pitch.t_s, plan.pitch.gamma_rad)
        p1 = plan.parameters_at(t1)
        pr1 = prop_at(t1, lock0)
        pr0 = prop_at(t, lock0)
        e1 = env_at(t1, gn1)
        e0 = env_at(t, gn0)
        w = _wind_at(runs, Y[i_alt])
        if runs.gust_m_s is not None:
            w = w + runs.gust_m_s[min(k, runs.gust_m_s.shape[0] - 1)]
        aero = _aero_intervals(plan, Y[i_mach])
        tcs = tc_scale(t)
        fun = fun_split if np.any(phi > 1e-12) else fun_held
        if ps_dm is None or not np.array_equal(tcs, tcs_now):
            # the runs' dispersions enter once (converted to CasADi once, not every period;
            # the compiled library is called on the arrays themselves); an engine out
            # scales the control thrust's row from then on
            tcs_now = tcs
            ps_dm = np.asfortranarray(_tc_apply(ps_np, tc_row, tcs))
            po_dm = np.asfortranarray(po_np)
            if not isinstance(fun, Direct):
                ps_dm, po_dm = ca.DM(ps_dm), ca.DM(po_dm)
        Xn, Yn = fun(X, cmd_a[None], cmd_b[None], phi[None], w[None], p0, p1, ps_dm, po_dm,
                     pr0, pr1, e0, e1, T, aero, plan.constants)
        Xn, Yn = np.asarray(Xn), np.asarray(Yn)
        # a jettison (booster casings, interstage) inside the period: drop its mass
        for seg in plan.segments:
            if seg.drop_kg > 0 and t < seg.t0_s <= t1:
                Xn[4] -= seg.drop_kg
        # stuck actuator: the servo's rate and acceleration stop with it
        stuck_now = (t1 >= runs.stuck_at_s) & (t < runs.stuck_at_s)
        if np.any(stuck_now):
            Xn[-3:-1, stuck_now] = 0.0
        on_pos += (np.abs(Yn[oi["beta_cmd"]]) >= pos_lim * (1 - 1e-9)) * T
        on_rate += (np.abs(Yn[oi["beta_dot"]]) >= rate_lim * (1 - 1e-6)) * T
        # lost runs keep their last state
        bad = (~np.all(np.isfinite(Xn), axis=0) | ~np.all(np.isfinite(Yn), axis=0)
               | (np.abs(Xn[5] - th_cmd) > _LOST_ATTITUDE_RAD) | (Xn[0] < -100.0))
        bad = bad if lat is None else lat.step(k, Y, Yn, w, m, phi, bad, ok, tcs)
        newly = bad & ok
        if np.any(newly):
            lost_at[newly] = t1
            ok &= ~bad
        Xn[:, ~ok] = X[:, ~ok]
        Yn[:, ~ok] = Y[:, ~ok]
        X, Y, p0 = Xn, Yn, p1
        if not np.all(ok):
            law.hold(~ok)
        if progress is not None and t1 >= next_progress:
            progress(t1, float(t_all[-1]))
            next_progress = math.floor(t1) + 1.0
    final = {"altitude_m": X[0].copy(), "downrange_m": X[1].copy(), "speed_m_s": X[2].copy(),
             "gamma_rad": X[3].copy(), "mass_kg": X[4].copy(), "z_m": X[-1].copy()}
    limits = {"position": on_pos, "rate": on_rate}
    if lat is not None:
        lat.finish(rec, peaks, final, limits)
    return FlightResult(t_s=rec_t, outputs=rec, peaks=peaks, final=final,
                        time_on_limits_s=limits,
                        lost_at_s=lost_at, t_end_s=float(t_all[-1]),
                        compiled=plan.kernels.compiled, extra={"snapshot": snap})
