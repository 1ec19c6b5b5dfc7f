"""The nonlinear flight model: the ascent's translation with the flexible vehicle's attitude.

One CasADi function joins the two models lvctl already has, without linearising either:

* **translation** is the optimiser's point-mass ascent
  (:func:`lvctl.models.ascent_core.physics_functions`: US76, Mach tables, spherical rotating
  Earth, exact angle of attack from the air-relative velocity), with the attitude ``theta``
  now a state instead of the pitch program;
* **attitude, bending, slosh and the third-order actuator** are the flexible model
  :func:`lvctl.models.flex.build_flex_model` (the equations of the linear sign-off,
  evaluated nonlinearly: ``sin(theta)``, ``sin(beta)``, the mass matrix solve), with its
  coefficients taken from the flight instead of the nominal trajectory.

How they are joined. The flexible model's coordinates are put in the frame of the
*current* velocity: its attitude is ``theta - gamma``, its drift and drift rate are zero,
and its wind angle of attack is chosen so that its ``alpha`` equals the ascent's exact
angle of attack (the wind angle clamped at 80 deg, reached only at lift-off below a few
m/s). Its normal acceleration ``z''`` (rigid body with slosh, bending and
tail-wags-dog reactions, the gimbal force ``-T_c sin(beta)``) then turns the velocity:
``gamma' = (z'' + G_n) / V`` with ``G_n`` the ascent model's gravity, centrifugal and
Coriolis terms; the speed follows the axial and normal forces with the deflected engine,
``V' = [(F_A - T_c (1 - cos beta)) cos d - (N - T_c sin beta) sin d] / m + G_t``
(``d = theta - gamma``). The flexible model's coefficients that depend on the flight, not
on time, are recomputed from the state: ``N_alpha = q S C_N_alpha(M)``, the axial
acceleration, the control thrust ``T_c = f_g T(p)`` (``f_g`` the gimballed fraction), and
the modal and load-station aerodynamic partials, which scale with ``N_alpha`` (their
distribution over the body, like the centre of pressure, is that of the nominal Mach number
at that flight time). Everything else (mass, inertia, centre of mass, modes, slosh, engine)
varies with time as in :func:`lvctl.models.slices.slice_data`, linearly between
coefficient slices.

Approximations (stated once). The elastic, slosh and engine-inertia couplings are linear
in their small deflections, as in the flexible model; the body normal and the velocity
normal are not told apart in those couplings (they differ by ``alpha``); the local
horizontal's rotation (``V cos(gamma) / r``, about 3e-4 rad/s) is not seen by the gyros;
before the kick the flight-path angle is held (the pad and tower, as in the optimiser).
A thrust misalignment ``epsilon`` of the whole thrust ``T`` acts as ``T epsilon``
normal force at the gimbal, i.e. as ``epsilon T / T_c`` on the gimbal angle in the forces.

References
----------
.. [1] Sleeper (1966), pp. 9-13: nonlinear planar equations, engine dynamics and limits.
.. [2] Mori (1999), eq. 6-8 (the flexible model) and section 3 (the ascent).
.. [3] Vinh, Busemann & Culp (1980), ch. 2 (point-mass equations over a rotating Earth).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from lvctl.core.tables import hermite_local
from lvctl.env import atmosphere as _atm
from lvctl.models.ascent_core import CONSTANT_NAMES, physics_functions
from lvctl.models.flex import FlexModel, parameter_index

__all__ = ["FlightModel", "flight_model", "ENV_NAMES", "OUT_NAMES"]

#: Per-run inputs of the flight model besides the state, in this order.
ENV_NAMES = ("cn_scale", "stuck", "misalign_rad", "position_limit_rad", "rate_limit_rad_s",
             "gamma_nom_rad")

#: Outputs of the flight model (sampled at the control instants), before the loads.
OUT_NAMES = ("theta_gyro", "q_gyro", "a_acc", "alpha", "beta", "beta_dot", "beta_cmd",
             "q_Pa", "mach", "q_alpha_Pa_rad", "altitude_m", "speed_m_s", "gamma_rad",
             "z_m", "z_dot_m_s", "theta_rad", "mass_kg", "downrange_m", "axial_aero_N",
             "net_axial_N")

_TRANS = 5  # h, s, V, gamma, m
_AW_MAX = np.radians(80.0)
_AERO = 12  # hermite_locate of a two-column table


@dataclass(frozen=True, eq=False)
class FlightModel:
    """The compiled-or-virtual flight functions for one model structure.

    Attributes
    ----------
    rhs : casadi.Function
        ``(X, cmd, w, p, prop, env, aero, c) -> (Xdot, y)`` at one instant; ``aero`` is
        the Mach table's interval (:func:`lvctl.core.tables.hermite_locate`, found once
        per period from the Mach number at its start), ``c`` the ascent constants.
    period : casadi.Function
        One control period: ``(X, cmd_a, cmd_b, phi, w, p0, p1, p_scale, p_offset, prop0,
        prop1, env0, env1, T, aero, c) -> (X_next, y1)``; the command is ``cmd_a`` for the
        first fraction ``phi`` of the period and ``cmd_b`` after it (a computation delay);
        the nominal parameters ``p0``, ``p1`` (one column for every run), ``prop`` and ``env``
        vary linearly over it, a run's parameters being ``p * p_scale + p_offset`` (its
        dispersions: per-run inputs that do not change between periods); ``y1`` are the
        outputs at its end (the next sample: the measurements do not depend on the
        command, only on the actuator's states). ``n_sub`` RK4 steps on each side of the switch.
    held : casadi.Function
        The same period with ``cmd_b`` over all of it (``n_sub`` steps; no delay switch).
    frozen : casadi.Function
        One period of the flexible model alone with frozen coefficients and no limits,
        ``(x, cmd_a, cmd_b, phi, p, T) -> (x_next, y1)`` (time-domain margins at a slice).
    state_names, output_names : tuple of str
    n_par : int
        Length of the flexible model's parameter vector.
    n_sub : int
        RK4 steps per part of a period.
    flex : FlexModel
    """

    rhs: ca.Function
    period: ca.Function
    held: ca.Function
    frozen: ca.Function
    state_names: tuple[str, ...]
    output_names: tuple[str, ...]
    n_par: int
    n_sub: int
    flex: FlexModel

    @property
    def n_states(self) -> int:
        """Number of states."""
        return len(self.state_names)


def servo_rates(rate, accel, jerk, rate_limit):
    """Derivatives of the servo's ``(beta, beta', beta'')`` under its rate limit, no wind-up.

    The gimbal moves at ``clip(beta', +/- limit)``. While the rate state is at or past the
    limit and driven further out, it is held, and so is ``beta''`` while its own drive
    pushes out (conditional integration): the rate state does not wind up beyond the limit,
    and the gimbal leaves the limit as soon as the servo's dynamics turn it back. (Clipping
    only the gimbal's rate let ``beta'`` integrate on past the limit: after a reversal of
    the command the gimbal waited for it to come back, an extra lag exactly where the
    vehicle is rate limited.)

    Parameters
    ----------
    rate, accel, jerk : casadi.SX
        ``beta'`` (the state), ``beta''`` (the state) and the servo's ``beta'''``.
    rate_limit : casadi.SX
        The rate limit (> 0).

    Returns
    -------
    casadi.SX, shape (3, 1)
        ``d/dt (beta, beta', beta'')``.

    References
    ----------
    Sleeper (1966), pp. 9-13 (engine dynamics and limits); Astrom and Hagglund (1995),
    section 3.5 (conditional integration against wind-up).
    """
    hi, lo = rate >= rate_limit, rate <= -rate_limit
    held = ca.logic_or(ca.logic_and(hi, accel > 0), ca.logic_and(lo, accel < 0))
    pushed = ca.logic_or(ca.logic_and(hi, jerk > 0), ca.logic_and(lo, jerk < 0))
    return ca.vertcat(ca.fmin(ca.fmax(rate, -rate_limit), rate_limit),
                      ca.if_else(held, 0, accel), ca.if_else(pushed, 0, jerk))


def project_servo(x, i_rate: int, rate_limit):
    """A state after an integration step with its servo's rate back on the limit.

    A fixed step that crosses the limit overshoots it by ``beta'' h`` (a stiff servo's
    ``beta''`` is large); :func:`servo_rates` then holds the state there. Projected onto
    the limit, with ``beta''`` (index ``i_rate + 1``) no longer pushing out, the rate state
    never passes the limit (tests/unit/test_flight.py).
    """
    r, a = x[i_rate], x[i_rate + 1]
    hi, lo = r > rate_limit, r < -rate_limit
    r_new = ca.fmin(ca.fmax(r, -rate_limit), rate_limit)
    a_new = ca.if_else(hi, ca.fmin(a, 0), ca.if_else(lo, ca.fmax(a, 0), a))
    return ca.vertcat(x[:i_rate], r_new, a_new, x[i_rate + 2:])


def _vsub(v, sl: slice, new) -> ca.MX:
    """``v`` with rows ``sl`` replaced by ``new``."""
    parts = []
    if sl.start:
        parts.append(v[:sl.start])
    parts.append(new)
    if sl.stop < v.shape[0]:
        parts.append(v[sl.stop:])
    return ca.vertcat(*parts)


def flight_model(fm: FlexModel, *, n_sub: int, atmosphere: str = "bspline",
                 prefix: str = "lvk_") -> FlightModel:
    """Build the flight model's functions (see the module docstring for the equations).

    Parameters
    ----------
    fm : FlexModel
        The flexible model of the vehicle's modes, tanks and load stations.
    n_sub : int
        RK4 steps per part of a control period (a period with a delay switch has two
        parts).
    atmosphere : {"bspline", "smooth"}
        The ascent model's atmosphere.
    prefix : str
        Prefix of the function names (``lvk_``: the kernel cache's).

    Returns
    -------
    FlightModel
    """
    nxf = len(fm.state_names)
    idx = parameter_index(fm.n_modes, fm.n_slosh, fm.n_loads)
    names = ("altitude_m", "downrange_m", "speed_m_s", "gamma_rad", "mass_kg", "theta_rad",
             "theta_dot_rad_s", *fm.state_names[4:], "z_m")
    nX = len(names)
    X = ca.SX.sym("X", nX)
    cmd = ca.SX.sym("cmd")
    w = ca.SX.sym("w_m_s")
    p = ca.SX.sym("p", fm.n_par)
    prop = ca.SX.sym("prop", 4)
    env = ca.SX.sym("env", len(ENV_NAMES))
    aero = ca.SX.sym("aero", _AERO)  # the Mach table's interval (hermite_locate)
    c = ca.SX.sym("c", len(CONSTANT_NAMES))
    atl = ca.SX.sym("atm", 5)  # h0, T0, ln p0, dT/dh, d ln p/dh
    cn_scale, stuck, eps, pos_lim, rate_lim, gnom = (env[i] for i in range(len(ENV_NAMES)))

    x5 = X[:_TRANS]
    h, V, gam, m = x5[0], x5[2], x5[3], x5[4]
    th, thd = X[5], X[6]
    rest = X[7:7 + nxf - 4]  # bending, slosh, actuator
    atm_f, mach_f, phys, _, _ = physics_functions(atmosphere)
    # the atmosphere, linear in T and ln p about the period's starting altitude
    dh = h - atl[0]
    t_k = atl[1] + atl[3] * dh
    p_pa = ca.exp(atl[2] + atl[4] * dh)
    atm = ca.vertcat(t_k, p_pa, p_pa * _atm.M0 / (_atm.R_STAR * t_k),
                     ca.sqrt(_atm.GAMMA * _atm.R_STAR * t_k / _atm.M0))
    aero_mach = mach_f(x5, th, w, atm)
    cf = hermite_local(aero_mach, aero, k=2)
    coef = ca.vertcat(cf[0], cf[1] * cn_scale)
    xdot5, y = phys(x5, th, ca.vertcat(prop[0], prop[1], prop[2], 0), w, coef, c, atm)
    q, mach, alpha, thrust = y[0], y[1], y[2], y[8]
    S = c[0]
    f_ax = y[5] * m
    na = q * S * coef[1]
    f_n = na * alpha
    tc = p[idx["Tc"]] * thrust  # the row holds the gimballed fraction
    eps_b = eps * thrust / ca.fmax(tc, 1e-9)  # misalignment as a gimbal angle
    pf = p
    pf = _vsub(pf, idx["V"], ca.fmax(y[7], 1.0))
    pf = _vsub(pf, idx["ax"], y[5])
    pf = _vsub(pf, idx["Na"], na)
    pf = _vsub(pf, idx["Tc"], tc)
    if fm.n_modes:
        pf = _vsub(pf, idx["Qa"], p[idx["Qa"]] * na)
    if fm.n_loads:
        pf = _vsub(pf, idx["LA"], p[idx["LA"]] * na)
    th_rel = th - gam
    b = rest[-3]
    xf = ca.vertcat(th_rel, thd, 0, 0, rest[:-3], b + eps_b, rest[-2], rest[-1])
    cmd_l = ca.fmin(ca.fmax(cmd, -pos_lim), pos_lim)
    # the flexible model's alpha is theta - atan(-alpha_w): give it tan of the wind angle
    # (clamped at 80 deg, reached only below a few m/s at lift-off, where q is nil)
    aw = ca.fmin(ca.fmax(alpha - th_rel, -_AW_MAX), _AW_MAX)
    uf = ca.vertcat(cmd_l + eps_b, ca.tan(aw))
    dxf = fm.f(xf, uf, pf)
    yf = fm.h(xf, uf, pf)
    live = 1 - stuck
    act = servo_rates(rest[-2], dxf[nxf - 2], dxf[nxf - 1], rate_lim) * live
    zdd, thdd = dxf[3], dxf[1]
    d = th - gam
    v_den = ca.fmax(V, 1e-3)
    g_t = xdot5[2] - (f_ax * ca.cos(d) - f_n * ca.sin(d)) / m
    g_n = xdot5[3] * v_den - (f_ax * ca.sin(d) + f_n * ca.cos(d)) / m
    bf = b + eps_b
    a_tot = f_ax - tc * (1 - ca.cos(bf))
    n_rig = f_n - tc * ca.sin(bf)
    v_dot = (a_tot * ca.cos(d) - n_rig * ca.sin(d)) / m + g_t
    gam_dot = (1 - prop[3]) * (zdd + g_n) / v_den
    z_dot = V * ca.sin(gam - gnom)
    Xdot = ca.vertcat(xdot5[0], xdot5[1], v_dot, gam_dot, xdot5[4], thd, thdd,
                      dxf[4:nxf - 3], act, z_dot)
    on = list(fm.output_names)
    outs = [yf[on.index("theta_gyro")] + gam, yf[on.index("q_gyro")], yf[on.index("a_acc")],
            alpha, b, act[0], cmd_l, q, mach, q * alpha, h, V, gam, X[nX - 1], z_dot,
            th, m,
            x5[1], q * S * coef[0], f_ax]
    out_names = list(OUT_NAMES)
    for i, nm in enumerate(on):
        if nm.startswith("M_"):
            outs.append(yf[i])
            out_names.append(nm)
    Y = ca.vertcat(*outs)
    rhs_a = ca.Function("rhs_a", [X, cmd, w, p, prop, env, aero, c, atl], [Xdot, Y])
    # the atmosphere's expansion at the state's own altitude (exact there)
    hs = ca.SX.sym("h")
    av = atm_f(hs)
    lin = ca.Function("atm_lin", [hs], [ca.vertcat(hs, av[0], ca.log(av[1]),
                                                   ca.jacobian(av[0], hs),
                                                   ca.jacobian(ca.log(av[1]), hs))])
    Xr = ca.SX.sym("X", nX)
    args_r = [ca.SX.sym(n_, sz) for n_, sz in (("cmd", 1), ("w", 1), ("p", fm.n_par),
                                               ("prop", 4), ("env", len(ENV_NAMES)),
                                               ("aero", _AERO), ("c", len(CONSTANT_NAMES)))]
    rhs = ca.Function(f"{prefix}flight_rhs", [Xr, *args_r],
                      rhs_a(Xr, *args_r, lin(Xr[0])),
                      ["X", "cmd", "w", "p", "prop", "env", "aero", "c"], ["Xdot", "y"])

    # one control period: n_sub RK4 steps before the command switch, n_sub after
    Xp = ca.SX.sym("X", nX)
    ca_, cb = ca.SX.sym("cmd_a"), ca.SX.sym("cmd_b")
    phi = ca.SX.sym("phi")
    wp = ca.SX.sym("w_m_s")
    p0, p1 = ca.SX.sym("p0", fm.n_par), ca.SX.sym("p1", fm.n_par)
    pr0, pr1 = ca.SX.sym("prop0", 4), ca.SX.sym("prop1", 4)
    e0, e1 = ca.SX.sym("env0", len(ENV_NAMES)), ca.SX.sym("env1", len(ENV_NAMES))
    T = ca.SX.sym("T")
    ap = ca.SX.sym("aero", _AERO)
    cp = ca.SX.sym("c", len(CONSTANT_NAMES))

    ps, po = ca.SX.sym("p_scale", fm.n_par), ca.SX.sym("p_offset", fm.n_par)

    def at(s):  # coefficients at fraction s of the period (a run's: nominal * scale + offset)
        return ((p0 + s * (p1 - p0)) * ps + po, pr0 + s * (pr1 - pr0), e0 + s * (e1 - e0))

    def rk4(x, s0, s1, c):
        hs = (s1 - s0) / n_sub
        for k in range(n_sub):
            a = s0 + k * hs
            pa, ra, ea = at(a)
            pm, rm, em = at(a + 0.5 * hs)
            pb, rb, eb = at(a + hs)
            h_ = hs * T
            k1 = rhs_a(x, c, wp, pa, ra, ea, ap, cp, a0)[0]
            k2 = rhs_a(x + 0.5 * h_ * k1, c, wp, pm, rm, em, ap, cp, a0)[0]
            k3 = rhs_a(x + 0.5 * h_ * k2, c, wp, pm, rm, em, ap, cp, a0)[0]
            k4 = rhs_a(x + h_ * k3, c, wp, pb, rb, eb, ap, cp, a0)[0]
            x = project_servo(x + h_ / 6 * (k1 + 2 * k2 + 2 * k3 + k4), nX - 3, eb[4])
        return x

    ins = [Xp, ca_, cb, phi, wp, p0, p1, ps, po, pr0, pr1, e0, e1, T, ap, cp]
    in_names = ["X", "cmd_a", "cmd_b", "phi", "w", "p0", "p1", "p_scale", "p_offset", "prop0",
                "prop1", "env0", "env1", "T", "aero", "c"]
    a0 = lin(Xp[0])  # the atmosphere over the period (T, ln p linear in h)
    xn = rk4(rk4(Xp, 0.0, phi, ca_), phi, 1.0, cb)
    y1 = rhs(xn, cb, wp, p1 * ps + po, pr1, e1, ap, cp)[1]
    period = ca.Function(f"{prefix}flight_period", ins, [xn, y1], in_names, ["X_next", "y1"])
    xn1 = rk4(Xp, 0.0, 1.0, cb)
    y11 = rhs(xn1, cb, wp, p1 * ps + po, pr1, e1, ap, cp)[1]
    held = ca.Function(f"{prefix}flight_held", ins, [xn1, y11], in_names, ["X_next", "y1"])
    return FlightModel(rhs=rhs, period=period, held=held, frozen=_frozen_period(fm, n_sub, prefix),
                       state_names=names, output_names=tuple(out_names), n_par=fm.n_par,
                       n_sub=int(n_sub), flex=fm)


def _frozen_period(fm: FlexModel, n_sub: int, prefix: str) -> ca.Function:
    """One control period of the flexible model alone, coefficients frozen, no limits.

    The plant of the sign-off at one slice (drift, attitude, modes, slosh, actuator in the
    frame of the nominal velocity, :func:`lvctl.models.flex.build_flex_model`), integrated
    nonlinearly (``sin``, ``atan``, the mass-matrix solve) by ``n_sub`` RK4 steps on each
    side of the command switch: ``(x, cmd_a, cmd_b, phi, p, T) -> (x_next, y1)``.
    """
    nxf = len(fm.state_names)
    x = ca.SX.sym("x", nxf)
    ca_, cb, phi, T = (ca.SX.sym(n) for n in ("cmd_a", "cmd_b", "phi", "T"))
    p = ca.SX.sym("p", fm.n_par)

    def f(xx, c):
        return fm.f(xx, ca.vertcat(c, 0), p)

    def rk4(xx, s0, s1, c):
        h = (s1 - s0) / n_sub * T
        for _ in range(n_sub):
            k1 = f(xx, c)
            k2 = f(xx + 0.5 * h * k1, c)
            k3 = f(xx + 0.5 * h * k2, c)
            k4 = f(xx + h * k3, c)
            xx = xx + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        return xx

    xn = rk4(rk4(x, 0.0, phi, ca_), phi, 1.0, cb)
    y1 = fm.h(xn, ca.vertcat(cb, 0), p)
    return ca.Function(f"{prefix}flight_frozen", [x, ca_, cb, phi, p, T], [xn, y1],
                       ["x", "cmd_a", "cmd_b", "phi", "p", "T"], ["x_next", "y1"])


def state_index(model: FlightModel, name: str) -> int:
    """Index of a named state."""
    return model.state_names.index(name)


def initial_state(model: FlightModel, mass_kg: np.ndarray) -> np.ndarray:
    """States at rest on the pad, vertical, for each run's lift-off mass ``(nX, R)``."""
    m = np.atleast_1d(np.asarray(mass_kg, dtype=float))
    X = np.zeros((model.n_states, m.size))
    X[3] = 0.5 * np.pi
    X[4] = m
    X[5] = 0.5 * np.pi
    return X
