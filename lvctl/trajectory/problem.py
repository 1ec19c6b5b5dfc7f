"""The multiple-shooting NLP (CasADi Opti, IPOPT) of the zero-lift-turn ascent.

Transcription: per phase ``n`` RK4 intervals of equal length (the phase's ends may be
decision times); state ``z = [h, s, V, gamma, m, theta] / scale`` at every node; the
pitch rate is constant on each interval (zero in the vertical rise and coasts, the
shared kick rate in the kick turn, free in the zero-lift and free phases). The
zero-lift turn is ``alpha = 0`` at every node; path limits on ``q``, ``q alpha`` and the
axial acceleration at every node; mass drops at phase joints; the objective is the
final mass. IPOPT gets an exact constraint Jacobian and Lagrangian Hessian assembled
from per-interval kernels (:mod:`.kernels`, compiled to C when a compiler exists):
the constraints are linear in the interval predictions and node outputs, whose inputs
are affine in the decision variables.

References
----------
Mori, H. (1999), section 3. Betts, J. T., *Practical Methods for Optimal Control
Using Nonlinear Programming* (2010), ch. 4 (direct multiple shooting, scaling).
"""

from __future__ import annotations

import math
import time

import casadi as ca
import numpy as np

from lvctl.errors import SolveError, raise_if_signalled
from lvctl.trajectory.kernels import shooting_kernels
from lvctl.trajectory.phases import TIME_NAMES, state_scale

__all__ = ["solve_nlp"]

_T_SCALE = 100.0
_IPOPT_EXTRA: dict = {}
_WARM = {"warm_start_init_point": "yes", "mu_init": 1e-6, "warm_start_bound_push": 1e-9,
         "warm_start_mult_bound_push": 1e-9, "warm_start_slack_bound_push": 1e-9}
_DEG = math.pi / 180.0
_OK = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


def solve_nlp(model, phases, tg, opts, *, times, bounds, Z0, R0, kick_rate0, m0_kg,
              q_ref_Pa, orbit_target=None, kernels=None):
    """Build and solve the NLP; return a dict of numeric results.

    Raises
    ------
    lvctl.SolveError
        IPOPT failed: its ``return_status``, iterations and the worst constraint.
    KeyboardInterrupt, lvctl.errors.Terminated
        A SIGINT or SIGTERM noted by :func:`lvctl.errors.note_signal` ended the solve
        (IPOPT reports it as ``NonIpopt_Exception_Thrown``).
    """
    t_build = time.perf_counter()
    opti = ca.Opti()
    sc = state_scale(m0_kg)
    Tv = opti.variable(len(TIME_NAMES))
    wk = opti.variable()  # kick rate, deg/s (pitching down)
    groups = []  # (name, expr, lb, ub)

    def tval(tok):
        return Tv[TIME_NAMES.index(tok)] * _T_SCALE if isinstance(tok, str) else ca.DM(tok)

    def add(name, expr, lb, ub):
        groups.append((name, expr, lb, ub))
        if lb == ub:
            opti.subject_to(expr == lb)
        elif math.isinf(lb):
            opti.subject_to(expr <= ub)
        elif math.isinf(ub):
            opti.subject_to(expr >= lb)
        else:
            opti.subject_to(opti.bounded(lb, expr, ub))

    Zs, rate_rows, t0s, dts, pars, node_t, node_par, U_free = [], [], [], [], [], [], [], []
    smooth_terms = []
    for p, ph in enumerate(phases):
        Z = opti.variable(6, ph.n + 1)
        opti.set_initial(Z, Z0[p])
        Zs.append(Z)
        a, b = tval(ph.t0), tval(ph.t1)
        dt = (b - a) / ph.n
        short = (not isinstance(ph.t0, str) and not isinstance(ph.t1, str)
                 and (ph.t1 - ph.t0) / ph.n < opts.min_step_s)
        if ph.mode in ("transition", "free") and short and U_free and p > 0 and \
                phases[p - 1].mode in ("transition", "free", "zero_lift"):
            # a fixed stretch shorter than the shortest program step (e.g. a throttle
            # ramp): it flies the rate of the step before it
            rate = U_free[-1][:, -1] * _DEG * ca.DM.ones(1, ph.n)
        elif ph.mode in ("transition", "zero_lift", "free"):
            U = opti.variable(1, ph.n)
            opti.set_initial(U, R0[p] / _DEG)
            U_free.append(U)
            add(f"pitch_rate[{p}]", U, -opts.max_pitch_rate_rad_s / _DEG,
                opts.max_pitch_rate_rad_s / _DEG)
            rate = U * _DEG
            if ph.mode in ("free", "transition"):
                smooth_terms.append(ca.sumsqr(ca.diff(U, 1, 1)))
        elif ph.mode == "kick":
            rate = -wk * _DEG * ca.DM.ones(1, ph.n)
        else:
            rate = ca.DM.zeros(1, ph.n)
        rate_rows.append(rate)
        ks = ca.DM(np.arange(ph.n)).T
        t0s.append(a + dt * ks)
        dts.append(dt * ca.DM.ones(1, ph.n))
        pars.append(ca.repmat(ca.DM(ph.par()), 1, ph.n))
        node_t.append(a + dt * ca.DM(np.arange(ph.n + 1)).T)
        node_par.append(ca.repmat(ca.DM(ph.par()), 1, ph.n + 1))
        if isinstance(ph.t0, str) or isinstance(ph.t1, str):
            steps = ph.mode in ("transition", "zero_lift", "free")
            add(f"duration[{p}:{ph.mode}]", b - a,
                max(0.05, ph.n * opts.min_step_s) if steps else 0.05, math.inf)
    N = sum(ph.n for ph in phases)
    t_kern = time.perf_counter()
    kern = kernels if kernels is not None else shooting_kernels(model, m0_kg,
                                                                compile=opts.compile)
    t_kern = time.perf_counter() - t_kern
    z_start = ca.horzcat(*[Z[:, :-1] for Z in Zs])
    z_end = ca.horzcat(*[Z[:, 1:] for Z in Zs])
    W = ca.vertcat(z_start, ca.horzcat(*rate_rows), ca.horzcat(*t0s), ca.horzcat(*dts))
    P = ca.DM(ca.horzcat(*pars))
    pred = kern.map("F", N)(W, P)
    add("defects", ca.vec(pred - z_end), 0.0, 0.0)
    z0 = np.array([0.0, 0.0, 0.0, 0.5 * math.pi, m0_kg, 0.5 * math.pi]) / sc
    add("initial_state", Zs[0][:, 0] - z0, 0.0, 0.0)
    for p in range(1, len(phases)):
        drop = np.zeros(6)
        drop[4] = phases[p].drop_kg / sc[4]
        add(f"joint[{p}]", Zs[p][:, 0] - (Zs[p - 1][:, -1] - drop), 0.0, 0.0)
    # outputs at every node
    Zn = ca.horzcat(*Zs)
    n_nodes = Zn.shape[1]
    V = ca.vertcat(Zn, ca.horzcat(*node_t))
    Pn = ca.DM(ca.horzcat(*node_par))
    Y = kern.map("Y", n_nodes)(V, Pn)
    off = 0
    zl_first = zl_last = None
    for p, ph in enumerate(phases):
        cols = list(range(off, off + ph.n + 1))
        if ph.mode == "zero_lift":
            zl_first = off if zl_first is None else zl_first
            if p > 0 and phases[p - 1].mode == "zero_lift":
                cols = cols[1:]  # the joint node is already constrained
            add(f"zero_lift_alpha[{p}]", Y[1, cols], 0.0, 0.0)
            zl_last = off + ph.n
        off += ph.n + 1
    if math.isfinite(tg.max_q_Pa):
        add("max_q", Y[0, :] / tg.max_q_Pa, -math.inf, 1.0)
    if math.isfinite(tg.max_q_alpha_Pa_rad):
        add("max_q_alpha", Y[2, :] / tg.max_q_alpha_Pa_rad, -1.0, 1.0)
    if math.isfinite(tg.max_axial_accel_m_s2):
        add("max_axial_accel", Y[3, :] / tg.max_axial_accel_m_s2, -math.inf, 1.0)
    q_par = opti.parameter()
    opti.set_value(q_par, q_ref_Pa)
    if opts.zero_lift_end == "q_fraction" and zl_last is not None:
        # (q_end - fraction * q_peak) / q_peak0: linear in Y with constant coefficients
        add("zero_lift_end_q", Y[0, zl_last] / q_ref_Pa - opts.zero_lift_q_fraction * q_par /
            q_ref_Pa, 0.0, 0.0)
    start_rule = opts.zero_lift_start_q_fraction is not None and zl_first is not None
    if start_rule:
        # alpha = 0 wherever q is above the fraction of its peak: q at the zero-lift start
        add("zero_lift_start_q", Y[0, zl_first] / q_ref_Pa - opts.zero_lift_start_q_fraction *
            q_par / q_ref_Pa, -math.inf, 0.0)
    end_rule = opts.zero_lift_end == "q_fraction" and zl_last is not None
    # state bounds
    # never pitch back past vertical (with a tailwind at low speed the air-relative
    # velocity can point uprange: the zero-lift attitude would flip the vehicle over)
    free_cols, off = [], 0
    for ph in phases:
        if ph.mode != "vertical":
            free_cols += list(range(off + (1 if ph.mode == "kick" else 0), off + ph.n + 1))
        off += ph.n + 1
    add("theta_max", Zn[5, free_cols], -math.inf, 0.5 * math.pi)
    add("altitude_min", Zn[0, 1:], 0.0, math.inf)  # node 0 is fixed on the pad
    add("speed_min", Zn[2, 1:], 0.0, math.inf)
    add("mass_min", Zn[4, :], 1e-3, math.inf)
    # times
    for k, name in enumerate(TIME_NAMES):
        lo, hi = bounds[name]
        add(name, Tv[k] * _T_SCALE, lo, hi)
        opti.set_initial(Tv[k], times[name] / _T_SCALE)
    add("kick_duration", (Tv[1] - Tv[0]) * _T_SCALE, opts.kick_duration_min_s,
        opts.kick_duration_max_s)
    add("transition_duration", (Tv[2] - Tv[1]) * _T_SCALE, opts.transition_min_s,
        opts.transition_max_s)
    add("kick_rate", wk, 0.0, opts.kick_rate_max_rad_s / _DEG)
    opti.set_initial(wk, kick_rate0 / _DEG)
    # terminal
    zf = Zs[-1][:, -1]
    xf = zf * sc
    if tg.kind == "burnout":
        add("target_altitude", xf[0] / tg.altitude_m - 1.0, 0.0, 0.0)
        add("target_speed", xf[2] / tg.speed_m_s - 1.0, 0.0, 0.0)
        if not opts.target_gamma_free:
            add("target_gamma", xf[3] - tg.gamma_rad, 0.0, 0.0)
    else:
        orb = model.orbit(xf[0:5])
        e_t, h2_t = orbit_target
        add("target_energy", orb[2] / abs(e_t) - e_t / abs(e_t), 0.0, 0.0)
        add("target_momentum", orb[3] / h2_t - 1.0, 0.0, 0.0)
    J = -zf[4]
    if smooth_terms:
        J = J + opts.smoothing * sum(smooth_terms)
    opti.minimize(J)
    ipopt = {"tol": opts.tol, "max_iter": opts.max_iter, "print_level": 5 if opts.verbose else 0,
             "sb": "yes", "constr_viol_tol": 1e-9, "mu_strategy": "adaptive", **_IPOPT_EXTRA}
    derivs = _derivative_functions(opti, kern, (pred, W, P), (Y, V, Pn))
    opti.solver("ipopt", {"expand": False, "print_time": False, **derivs}, ipopt)
    if opts.verbose:
        init = opti.initial()
        for name, expr, lb, ub in groups:
            v = np.atleast_1d(np.asarray(opti.debug.value(expr, init), dtype=float)).ravel()
            viol = np.maximum(np.maximum(lb - v, v - ub), 0.0)
            if viol.size and viol.max() > 1e-6:
                print(f"initial guess: {name} worst {viol.max():.3g} at {int(viol.argmax())}")
    t_solve = time.perf_counter()
    passes, iters, t_ipopt = 0, 0, 0.0
    q_ref = q_ref_Pa
    while True:
        passes += 1
        try:
            sol = opti.solve()
        except RuntimeError:
            raise_if_signalled()  # IPOPT ends a solve a signal interrupted as a failure
            stats = opti.stats()
            raise SolveError("ascent optimisation failed",
                             status=str(stats.get("return_status")),
                             iterations=iters + int(stats.get("iter_count", 0)),
                             worst_constraint=_worst(opti.debug.value, groups)) from None
        stats = sol.stats()
        iters += int(stats.get("iter_count", 0))
        t_ipopt += float(stats.get("t_wall_total", float("nan")))
        status = str(stats.get("return_status"))
        if status not in _OK:
            raise_if_signalled()
            raise SolveError("ascent optimisation failed", status=status, iterations=iters,
                             worst_constraint=_worst(sol.value, groups))
        q_new = float(np.max(sol.value(Y[0, :])))
        if not (start_rule or end_rule) or abs(q_new - q_ref) <= 1e-3 * q_new or passes >= 5:
            break
        # the zero-lift start and end are fractions of the peak q: re-solve warm with it
        q_ref = q_new
        opti.set_value(q_par, q_ref)
        opti.set_initial(sol.value_variables())
        opti.set_initial(opti.lam_g, sol.value(opti.lam_g))
        if passes == 1 and _WARM:  # primal-dual warm start of IPOPT for the re-solves
            opti.solver("ipopt", {"expand": False, "print_time": False, **derivs},
                        {**ipopt, **_WARM})
    t_done = time.perf_counter()
    val = sol.value
    worst = _worst(val, groups)
    return {
        "Z": [np.atleast_2d(val(Z)) * sc[:, None] for Z in Zs],
        "R": [np.atleast_1d(val(r)).ravel() for r in rate_rows],
        "times": {k: float(val(Tv[i])) * _T_SCALE for i, k in enumerate(TIME_NAMES)},
        "kick_rate_rad_s": float(val(wk)) * _DEG,
        "stats": {"return_status": status,
                  "t_build_s": t_solve - t_build, "t_solve_s": t_done - t_solve,
                  "worst_constraint": worst, "n_intervals": N, "passes": passes,
                  "iterations": iters, "t_ipopt_s": t_ipopt, "q_peak_Pa": q_new,
                  "kernels": kern.source, "t_kernels_s": t_kern},
    }


def _worst(value, groups) -> str:
    best, where = -1.0, "none"
    for name, expr, lb, ub in groups:
        try:
            v = np.atleast_1d(np.asarray(value(expr), dtype=float)).ravel()
        except Exception:  # noqa: BLE001 - debug values may be unavailable
            continue
        viol = np.maximum(np.maximum(lb - v, v - ub), 0.0)
        if viol.size and np.nanmax(viol) > best:
            i = int(np.nanargmax(viol))
            best, where = float(viol[i]), f"{name}[{i}] violated by {viol[i]:.3g}"
    return where


def _blockdiag(M, n_cols: int):
    """Block-diagonal matrix of the ``n_cols``-wide blocks of the row of blocks ``M``."""
    return ca.diagcat(*ca.horzsplit(M, n_cols))


def _derivative_functions(opti, kern, shoot, nodes) -> dict:
    """IPOPT's constraint Jacobian and Lagrangian Hessian from the per-interval kernels.

    The constraints are linear in the shooting predictions
    ``pred = F(W)`` and the node outputs ``Y(V)``, whose inputs are affine in the decision
    vector ``x`` (``W = A x + a``, ``V = B x + b``). With ``g = g_s(x, pred, Y)``:
    ``dg/dx = dg_s/dx + G_F diag(JF) A + G_Y diag(JY) B`` and the Lagrangian Hessian is
    ``A^T diag(HF(lam_pred)) A + B^T diag(HY(lam_Y)) B + d2(lam^T g_s)/dx2`` with
    ``lam_pred = G_F^T lam`` (likewise for ``Y``); the last term holds the remaining
    nonlinear constraints (orbit targets). If ``G_F`` and ``G_Y`` are constant (they
    are in :func:`solve_nlp`), the Jacobian's nonzeros are computed as constant sparse
    matrices times the kernel outputs plus the remaining term.
    """
    x, p, g = opti.x, opti.p, opti.g
    pred, W, P = shoot
    Y, V, Pn = nodes
    Fs = ca.MX.sym("pred", *pred.shape)
    Ys = ca.MX.sym("Y", *Y.shape)
    g_s = ca.graph_substitute(g, [pred, Y], [Fs, Ys])
    lam_f = ca.MX.sym("lam_f")
    lam_g = ca.MX.sym("lam_g", g.numel())
    n, m = W.shape[1], V.shape[1]
    x0, p0 = ca.DM.zeros(x.shape), ca.DM.zeros(p.shape)
    GF, GY = ca.jacobian(g_s, ca.vec(Fs)), ca.jacobian(g_s, ca.vec(Ys))
    constant = not ca.depends_on(ca.vertcat(ca.vec(GF), ca.vec(GY)), ca.vertcat(x, p))
    consts = ca.Function("consts", [x, p], [ca.jacobian(ca.vec(W), x), ca.jacobian(ca.vec(V), x)]
                         + ([GF, GY] if constant else []))
    A, B, *G = (ca.DM(v) for v in consts(x0, p0))
    if constant:
        GF, GY = G
    JFm, JYm = kern.map("JF", n)(W, P), kern.map("JY", m)(V, Pn)
    if constant:  # nonzeros = constant sparse matrices times the kernel outputs
        JFs = ca.MX.sym("JF", JFm.sparsity())
        JYs = ca.MX.sym("JY", JYm.sparsity())
        jac = _linear_in(ca.jacobian(g_s, x),
                         [(GF, JFs, 9, A, JFm), (GY, JYs, 7, B, JYm)], [x, p], x0, p0)
    else:  # coefficients depending on parameters: sparse products at every evaluation
        jac = (ca.jacobian(g_s, x) + ca.mtimes(GF, ca.mtimes(_blockdiag(JFm, 9), A))
               + ca.mtimes(GY, ca.mtimes(_blockdiag(JYm, 7), B)))
    lam_F = ca.reshape(ca.mtimes(GF.T, lam_g), 6, n)
    lam_Y = ca.reshape(ca.mtimes(GY.T, lam_g), 4, m)
    hess = ca.triu(ca.mtimes(A.T, ca.mtimes(_blockdiag(kern.map("HF", n)(W, P, lam_F), 9), A))
                   + ca.mtimes(B.T, ca.mtimes(_blockdiag(kern.map("HY", m)(V, Pn, lam_Y), 7), B))
                   + ca.hessian(lam_f * opti.f + ca.dot(lam_g, g_s), x)[0])
    jac, hess = ca.graph_substitute([jac, hess], [Fs, Ys], [pred, Y])
    return {"jac_g": ca.Function("nlp_jac_g", [x, p], [g, jac]),
            "hess_lag": ca.Function("nlp_hess_l", [x, p, lam_f, lam_g], [hess])}


def _linear_in(rest, parts, args, *vals):
    """``rest + sum_k G_k blockdiag(K_k) M_k`` as constant matrices times kernel outputs.

    Each part ``(G, Ks, w, M, K)``: ``K`` the mapped kernel output (``w``-wide blocks),
    ``Ks`` a symbol of its sparsity, ``G`` and ``M`` constant. The result has the
    sparsity of the sum and is evaluated as ``rest`` plus one sparse product per part.
    """
    expr = rest
    for G, Ks, w, M, _ in parts:
        expr = expr + ca.mtimes(G, ca.mtimes(_blockdiag(Ks, w), M))
    sp = expr.sparsity()
    nz = expr.nz[:]
    syms = [Ks for _, Ks, _, _, _ in parts]
    mats = ca.Function("lin_maps", args + syms, [ca.jacobian(nz, Ks) for Ks in syms])
    zeros = [ca.DM(Ks.sparsity(), 0.0) for Ks in syms]
    Ms = [ca.DM(v) for v in mats(*vals, *zeros)]
    out = ca.project(rest, sp).nz[:]
    for Mk, (_, _, _, _, K) in zip(Ms, parts, strict=True):
        out = out + ca.mtimes(Mk, ca.vec(K))
    return ca.MX(sp, out)
