"""The yaw plane and the roll axis of many runs, flown in step with the pitch flight.

:func:`lvctl.flight.fly` calls a :class:`LateralFlight` twice per control period when its
plan has a :class:`~lvctl.flight.lateral.LateralPlan` (``FlightOptions(axes="all")``):

1. :meth:`LateralFlight.command` at ``t_k``: the yaw and roll laws on the yaw and roll
   measurements, then the engine mixing of the three commands (the pitch one computed by
   the flight); returns the realised pitch command the pitch flight flies;
2. :meth:`LateralFlight.step` after the pitch flight's period: the yaw plane and the roll
   axis over the same period (the same delay switch), with the coefficients of the pitch
   flight's state at both ends of the period.

Wind and disturbances: each run's crosswind ``w_y`` (``RunSet.crosswind_m_s`` on the wind
altitudes, plus ``RunSet.crosswind_gust_m_s`` at the samples; along ``+y``,
docs/conventions.md) enters as ``alpha_w,y = w_y / V_a``, held over the period as the
pitch flight's wind; the roll torque ``RunSet.roll_torque_Nm`` acts from
``RunSet.roll_torque_from_s``.

References
----------
.. [1] Mori (1999), section 5, eq. 27: the digital loop and the drift guidance (here
   also on the lateral drift).
.. [2] Durham (1993), J. Guidance 16(4): direction-preserving scaling of the allocation.
"""

from __future__ import annotations

import numpy as np

from lvctl.flight._coefficients import profiles_at
from lvctl.flight.software import DigitalLaw, _mv

__all__ = ["LateralFlight", "LATERAL_PEAKS"]

#: Peaks of the lateral axes (absolute values, SI), besides ``M_<station>_yaw`` and
#: ``M_<station>_resultant``.
LATERAL_PEAKS = ("psi_rad", "beta_yaw_rad", "beta_yaw_dot_rad_s", "alpha_y_rad",
                 "q_alpha_y_Pa_rad", "q_alpha_total_Pa_rad", "y_m", "phi_rad", "p_rad_s",
                 "beta_roll_rad", "beta_roll_dot_rad_s")
_RECORDED = ("psi_rad", "psi_gyro", "r_gyro", "ay_acc", "alpha_y", "beta_yaw", "y_m",
             "y_dot_m_s", "phi_rad", "p_rad_s", "beta_roll", "beta_yaw_cmd", "beta_roll_cmd",
             "mixing_scale")
_LOST_RAD = 1.0
_AW_MAX_TAN = float(np.tan(np.radians(80.0)))


def _cn_alpha(tab, mach: np.ndarray) -> np.ndarray:
    """``C_N_alpha(M)`` from the plan's Mach table (its cubic Hermite, ends held)."""
    x = tab.x
    mc = np.clip(mach, x[0], x[-1])
    j = np.clip(np.searchsorted(x, mc, side="right") - 1, 0, x.size - 2)
    h = x[j + 1] - x[j]
    s = (mc - x[j]) / h
    s2, s3 = s * s, s * s * s
    y0, y1, d0, d1 = tab.y[j, 1], tab.y[j + 1, 1], tab.d[j, 1], tab.d[j + 1, 1]
    return ((2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * h * d0
            + (3 * s2 - 2 * s3) * y1 + (s3 - s2) * h * d1)


class LateralFlight:
    """States, laws, delay lines, peaks and records of the lateral axes of ``n`` runs.

    Parameters
    ----------
    plan : FlightPlan
        With ``plan.lateral``.
    runs : RunSet
    t_all : ndarray
        The samples flown.
    rec_k : ndarray of int
        Samples recorded.
    p_scale, p_offset : ndarray, shape (n_par, n)
        The runs' dispersions of the flexible model (applied to the yaw plane alike when
        its layout is the pitch plane's; the roll axis takes the inertia and actuator rows).
    rate_limit_rad_s : ndarray, shape (n,)
    n_buffer : int
        Length of the delay line (the pitch flight's).
    q_floor_Pa : float
        Angles of attack count as peaks from this dynamic pressure (the pitch flight's).
    """

    def __init__(self, plan, runs, t_all, rec_k, *, p_scale, p_offset, rate_limit_rad_s,
                 n_buffer, q_floor_Pa):
        lp = plan.lateral
        self.plan, self.lp, self.runs = plan, lp, runs
        R = self.n = runs.n
        self.T = plan.sample_time_s
        self.t_all = t_all
        fm = lp.flex
        oi = {nm: i for i, nm in enumerate(plan.model.output_names)}
        self._oi = oi
        self._yo = {nm: i for i, nm in enumerate(fm.output_names)}
        same = p_scale.shape[0] == fm.n_par
        self.ps = p_scale if same else np.ones((fm.n_par, R))
        self.po = p_offset if same else np.zeros((fm.n_par, R))
        pidx = plan.index
        self.roll_scale = np.ones((7, R))
        self.roll_offset = np.zeros((7, R))
        for row, name in ((0, "I"), (4, "Kr"), (5, "we"), (6, "ze")):
            self.roll_scale[row] = p_scale[pidx[name]][0]
            self.roll_offset[row] = p_offset[pidx[name]][0] if name != "I" else 0.0
        self.rate_lim = rate_limit_rad_s
        self.q_floor = q_floor_Pa
        self.xy = np.zeros((len(fm.state_names), R))
        self.xr = np.zeros((5, R))
        self.yy = np.zeros((len(fm.output_names), R))
        self.yr = np.zeros((5, R))
        self.yaw_law = DigitalLaw(lp.yaw_channels, lp.yaw_forward, R)
        self.roll_law = DigitalLaw({}, lp.roll_forward, R)
        self.ybuf = np.zeros((n_buffer, R))
        self.rbuf = np.zeros((n_buffer, R))
        self.psi_g = np.zeros(R)
        self.cmd = np.zeros((3, R))  # the laws' commands at the last sample
        self.scale = np.ones(R)
        loads = lp.load_names
        self.peaks = {nm: np.zeros(R) for nm in LATERAL_PEAKS}
        self.peaks.update({f"{nm}_yaw": np.zeros(R) for nm in loads})
        self._pitch_loads = [nm for nm in loads if nm in oi]
        self.peaks.update({f"{nm}_resultant": np.zeros(R) for nm in self._pitch_loads})
        self.on_mixing = np.zeros(R)
        self.rec_k = np.asarray(rec_k)
        self._rec_at = {int(k): i for i, k in enumerate(self.rec_k)}
        self.rec = {nm: np.zeros((self.rec_k.size, R)) for nm in
                    (*_RECORDED, *(f"{nm}_yaw" for nm in loads))}
        self._maps: dict = {}

    # ---- the flight software -------------------------------------------------------
    def command(self, k: int, t: float, u_pitch: np.ndarray) -> np.ndarray:
        """Yaw and roll laws at ``t_k``, the mixing; the realised pitch command.

        Parameters
        ----------
        k : int
            Sample index.
        t : float
            ``t_k``.
        u_pitch : ndarray, shape (n,)
            The pitch law's command.

        Returns
        -------
        ndarray, shape (n,)
            The pitch command the engines realise (the whole command vector scaled into
            the engines' position limits, its direction kept).
        """
        lp, plan, yo = self.lp, self.plan, self._yo
        guid = plan.guidance
        if guid is not None and t >= plan.guidance_start_s:
            if int(round((t - plan.guidance_start_s) / self.T)) % guid.n_ratio == 0:
                ax = float(plan.axial_accel_m_s2[min(k, plan.axial_accel_m_s2.size - 1)])
                if ax > 0:
                    kz, kv = guid.omega_rad_s**2 / ax, 2 * guid.damping * guid.omega_rad_s / ax
                    fade = min(1.0, (t - plan.guidance_start_s) * guid.omega_rad_s)
                    lim = plan.guidance_limit_rad
                    drift = kz * self.yy[yo["z"]] + kv * self.yy[yo["z_dot"]]
                    self.psi_g = fade * np.clip(-drift, -lim, lim)
        e = np.stack([self.yy[yo["theta_gyro"]] - self.psi_g, self.yy[yo["q_gyro"]],
                      self.yy[yo["a_acc"]], self.yy[yo["alpha"]]])
        kk = min(k, lp.yaw_gains.shape[0] - 1)
        u_y = self.yaw_law.step(e, lp.yaw_gains[kk])
        z = np.zeros(self.n)
        u_r = self.roll_law.step(np.stack([self.yr[0], self.yr[1], z, z]), lp.roll_gains[kk])
        c = np.stack([u_pitch, u_y, u_r])
        self.cmd = c
        mix = lp.mixers[int(lp.stage_of_sample[min(k, lp.stage_of_sample.size - 1)])]
        # (2N, n): every engine in both planes (summed in a fixed order, no BLAS: a run's
        # numbers do not depend on the chunk it flies in)
        d = _mv(mix.allocation, c)
        worst = np.max(np.abs(d), axis=0) / mix.position_limit_rad
        s = 1.0 / np.maximum(worst, 1.0)
        R_ = mix.realised
        real = c * s if np.array_equal(R_, np.eye(3)) else _mv(R_, c) * s
        self.scale = s
        self.ybuf = np.roll(self.ybuf, 1, axis=0)
        self.ybuf[0] = real[1]
        self.rbuf = np.roll(self.rbuf, 1, axis=0)
        self.rbuf[0] = real[2]
        return real[0]

    # ---- one period ----------------------------------------------------------------
    def _coefficients(self, t: float, Y: np.ndarray, w: np.ndarray, tc_scale: np.ndarray):
        """Yaw ``(n_par, n)`` and roll ``(7, n)`` parameters from the pitch flight's state."""
        lp, oi, idx = self.lp, self._oi, self.lp.index
        py, pr = lp.at(t)
        p = py[:, None] * self.ps + self.po
        r = pr[:, None] * self.roll_scale + self.roll_offset
        q, mach, m = Y[oi["q_Pa"]], Y[oi["mach"]], Y[oi["mass_kg"]]
        V, gam = Y[oi["speed_m_s"]], Y[oi["gamma_rad"]]
        thrust = Y[oi["net_axial_N"]] + Y[oi["axial_aero_N"]]
        va = np.maximum(np.hypot(V * np.cos(gam) + w, V * np.sin(gam)), 1.0)
        S = float(self.plan.constants[0])
        na = q * S * _cn_alpha(self.plan.aero, mach) * self.runs.cn_scale
        tc = p[idx["Tc"]] * thrust * tc_scale
        p[idx["V"]] = va
        p[idx["ax"]] = Y[oi["net_axial_N"]] / m
        p[idx["Na"]] = na
        p[idx["Tc"]] = tc
        if lp.flex.n_modes:
            p[idx["Qa"]] = p[idx["Qa"]] * na
        if lp.flex.n_loads:
            p[idx["LA"]] = p[idx["LA"]] * na
        r[1] = -q * lp.clp_factor_m3 / va
        r[2] = r[2] * thrust * tc_scale
        return p, r, va

    def _crosswind(self, k: int, h: np.ndarray) -> np.ndarray:
        runs = self.runs
        wy = np.zeros(self.n)
        if runs.crosswind_m_s is not None:
            wy = profiles_at(runs.wind_altitude_m, runs.crosswind_m_s, h)
        if runs.crosswind_gust_m_s is not None:
            wy = wy + runs.crosswind_gust_m_s[min(k, runs.crosswind_gust_m_s.shape[0] - 1)]
        return wy

    def step(self, k: int, Y: np.ndarray, Yn: np.ndarray, w: np.ndarray, m: np.ndarray,
             phi: np.ndarray, bad: np.ndarray, ok: np.ndarray, tc_scale: np.ndarray
             ) -> np.ndarray:
        """Fly the lateral axes over the period ``[t_k, t_k+1]``; the runs lost by now.

        Parameters
        ----------
        k : int
        Y, Yn : ndarray
            The pitch flight's outputs at ``t_k`` and ``t_k+1``.
        w : ndarray, shape (n,)
            The in-plane wind held over the period (the airspeed).
        m, phi : ndarray, shape (n,)
            The delay of each run in whole periods and its fraction (the pitch flight's).
        bad : ndarray of bool
            Runs the pitch flight found lost in this period.
        ok : ndarray of bool
            Runs not lost before.
        tc_scale : ndarray, shape (n,)
            Factor on the control thrust (engine out).

        Returns
        -------
        ndarray of bool
            ``bad`` or lost in yaw or roll (attitude beyond 1 rad, a non-finite state).
        """
        runs, oi, T = self.runs, self._oi, self.T
        t, t1 = float(self.t_all[k]), float(self.t_all[k + 1])
        cols = np.arange(self.n)
        nb = self.ybuf.shape[0]
        mb, ma = m, np.minimum(m + 1, nb - 1)
        py0, pr0, va0 = self._coefficients(t, Y, w, tc_scale)
        py1, pr1, _ = self._coefficients(t1, Yn, w, tc_scale)
        aw = np.clip(self._crosswind(k, Y[oi["altitude_m"]]) / va0, -_AW_MAX_TAN, _AW_MAX_TAN)
        # the disturbance torque, and the roll misalignment's T_c r_bar epsilon_r
        Ld = (np.where(t >= runs.roll_torque_from_s, runs.roll_torque_Nm, 0.0)
              + runs.roll_misalign_rad * pr0[2])
        live0 = 1.0 - (t >= runs.stuck_at_s)
        live1 = 1.0 - (t1 >= runs.stuck_at_s)
        f = self._maps.get(self.n)
        if f is None:
            f = self._maps[self.n] = self.lp.period.map(self.n)
        out = f(self.xy, self.xr, self.ybuf[ma, cols][None], self.ybuf[mb, cols][None],
                self.rbuf[ma, cols][None], self.rbuf[mb, cols][None], phi[None], aw[None],
                Ld[None], py0, py1, pr0, pr1, T, self.rate_lim[None], live0[None],
                live1[None])
        xy, yy, xr, yr = (np.asarray(o) for o in out)
        stuck_now = (t1 >= runs.stuck_at_s) & (t < runs.stuck_at_s)
        if np.any(stuck_now):
            xy[-2:, stuck_now] = 0.0
            xr[3:, stuck_now] = 0.0
        lost = (~np.all(np.isfinite(xy), axis=0) | ~np.all(np.isfinite(xr), axis=0)
                | (np.abs(xy[0] - self.psi_g) > _LOST_RAD) | (np.abs(xr[0]) > _LOST_RAD))
        bad = bad | lost
        hold = bad | ~ok
        for new, old in ((xy, self.xy), (yy, self.yy), (xr, self.xr), (yr, self.yr)):
            new[:, hold] = old[:, hold]
        self.xy, self.yy, self.xr, self.yr = xy, yy, xr, yr
        if np.any(hold):
            self.yaw_law.hold(hold)
            self.roll_law.hold(hold)
        self.on_mixing += (self.scale < 1.0) * T
        self._peaks(Yn)
        i = self._rec_at.get(k + 1)
        if i is not None:
            self._record(i)
        return bad

    def _peaks(self, Yn: np.ndarray) -> None:
        pk, yo, oi = self.peaks, self._yo, self._oi
        q = Yn[oi["q_Pa"]]
        aloft = q >= self.q_floor
        ay = self.yy[yo["alpha"]]
        vals = {"psi_rad": self.xy[0], "beta_yaw_rad": self.xy[-3],
                "beta_yaw_dot_rad_s": self.xy[-2], "alpha_y_rad": np.where(aloft, ay, 0.0),
                "q_alpha_y_Pa_rad": np.where(aloft, q * ay, 0.0),
                "q_alpha_total_Pa_rad": np.where(
                    aloft, q * np.hypot(Yn[oi["alpha"]], ay), 0.0),
                "y_m": self.xy[2], "phi_rad": self.xr[0], "p_rad_s": self.xr[1],
                "beta_roll_rad": self.xr[2], "beta_roll_dot_rad_s": self.xr[3]}
        for nm, v in vals.items():
            np.maximum(pk[nm], np.abs(v), out=pk[nm])
        for nm in self.lp.load_names:
            np.maximum(pk[f"{nm}_yaw"], np.abs(self.yy[yo[nm]]), out=pk[f"{nm}_yaw"])
        for nm in self._pitch_loads:
            res = np.hypot(Yn[oi[nm]], self.yy[yo[nm]])
            np.maximum(pk[f"{nm}_resultant"], res, out=pk[f"{nm}_resultant"])

    def _record(self, i: int) -> None:
        yo, rec = self._yo, self.rec
        vals = {"psi_rad": self.xy[0], "psi_gyro": self.yy[yo["theta_gyro"]],
                "r_gyro": self.yy[yo["q_gyro"]], "ay_acc": self.yy[yo["a_acc"]],
                "alpha_y": self.yy[yo["alpha"]], "beta_yaw": self.xy[-3], "y_m": self.xy[2],
                "y_dot_m_s": self.xy[3], "phi_rad": self.xr[0], "p_rad_s": self.xr[1],
                "beta_roll": self.xr[2], "beta_yaw_cmd": self.cmd[1],
                "beta_roll_cmd": self.cmd[2], "mixing_scale": self.scale}
        for nm, v in vals.items():
            rec[nm][i] = v
        for nm in self.lp.load_names:
            rec[f"{nm}_yaw"][i] = self.yy[yo[nm]]

    def start(self, k0: int) -> None:
        """Record the first sample (``k0``)."""
        i = self._rec_at.get(int(k0))
        if i is not None:
            self._record(i)

    # ---- results and snapshots -----------------------------------------------------
    def finish(self, outputs: dict, peaks: dict, final: dict, limits: dict) -> None:
        """Add the lateral records, peaks, final state and time on the mixing limit."""
        outputs.update(self.rec)
        peaks.update(self.peaks)
        final.update({"y_m": self.xy[2].copy(), "psi_rad": self.xy[0].copy(),
                      "phi_rad": self.xr[0].copy()})
        limits["mixing"] = self.on_mixing

    def snapshot(self) -> tuple:
        """Copies of every state (for :class:`lvctl.flight.simulate.FlightSnapshot`)."""
        return (self.xy.copy(), self.xr.copy(), self.yy.copy(), self.yr.copy(),
                self.yaw_law.snapshot(), self.roll_law.snapshot(), self.ybuf.copy(),
                self.rbuf.copy(), self.psi_g.copy())

    def restore(self, snap: tuple) -> None:
        """Continue from a snapshot of one run (given to every run) or of as many runs."""
        R = self.n

        def rep(a):
            return np.array(np.broadcast_to(a[..., :1] if a.shape[-1] != R else a,
                                            a.shape[:-1] + (R,)))

        xy, xr, yy, yr, ylaw, rlaw, yb, rb, pg = snap
        self.xy, self.xr, self.yy, self.yr = rep(xy), rep(xr), rep(yy), rep(yr)
        self.yaw_law.restore(ylaw, R)
        self.roll_law.restore(rlaw, R)
        nb = min(self.ybuf.shape[0], yb.shape[0])
        self.ybuf[:nb], self.rbuf[:nb] = rep(yb)[:nb], rep(rb)[:nb]
        self.psi_g = rep(pg)


#: ``runs.csv`` columns of the lateral axes: (column, peak or final name, factor).
LATERAL_COLUMNS = (
    ("max_yaw_deg", "psi_rad", "deg"), ("max_yaw_gimbal_deg", "beta_yaw_rad", "deg"),
    ("max_yaw_gimbal_rate_deg_s", "beta_yaw_dot_rad_s", "deg"),
    ("max_sideslip_deg", "alpha_y_rad", "deg"), ("max_q_alpha_yaw_Pa_rad", "q_alpha_y_Pa_rad", ""),
    ("max_q_alpha_total_Pa_rad", "q_alpha_total_Pa_rad", ""),
    ("max_lateral_drift_m", "y_m", ""), ("max_roll_deg", "phi_rad", "deg"),
    ("max_roll_rate_deg_s", "p_rad_s", "deg"), ("max_roll_gimbal_deg", "beta_roll_rad", "deg"),
    ("max_roll_gimbal_rate_deg_s", "beta_roll_dot_rad_s", "deg"))


def lateral_columns(flights) -> dict:
    """The lateral axes' ``runs.csv`` columns of a :class:`FlightResult` ({} for pitch only).

    Parameters
    ----------
    flights : FlightResult

    Returns
    -------
    dict of str to ndarray
        :data:`LATERAL_COLUMNS`, ``time_on_mixing_limit_s`` and the burnout
        ``burnout_lateral_drift_m``, ``burnout_yaw_deg``, ``burnout_roll_deg``.
    """
    if "psi_rad" not in flights.peaks:
        return {}
    cols = {c: np.degrees(flights.peaks[k]) if u == "deg" else flights.peaks[k]
            for c, k, u in LATERAL_COLUMNS}
    cols["time_on_mixing_limit_s"] = flights.time_on_limits_s["mixing"]
    cols["burnout_lateral_drift_m"] = flights.final["y_m"]
    cols["burnout_yaw_deg"] = np.degrees(flights.final["psi_rad"])
    cols["burnout_roll_deg"] = np.degrees(flights.final["phi_rad"])
    return cols
