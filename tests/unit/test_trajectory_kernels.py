"""Shooting kernels, the assembled NLP derivatives and the batched warm start.

Compared against: central finite differences (kernel derivatives), CasADi's own
algorithmic differentiation of the same NLP (assembled Jacobian and Hessian), the
virtual-machine kernels (compiled C library) and the interval-by-interval Python
roll-outs of :mod:`lvctl.trajectory.phases` (batched warm start).
"""

import math
import shutil

import casadi as ca
import numpy as np
import pytest

from lvctl.models.ascent import ascent_model
from lvctl.trajectory.kernels import shooting_kernels
from lvctl.trajectory.grid import build_phases
from lvctl.trajectory.phases import natural_kick_end, rk4_step, roll_out
from lvctl.trajectory.problem import _derivative_functions
from lvctl.trajectory.segments import vehicle_segments
from lvctl.trajectory.warmstart import RollOut
from lvctl.vehicle import load_vehicle

WIND = ([0.0, 3000.0, 8000.0, 11000.0, 14000.0, 20000.0], [0.0, -8.0, -30.0, -45.0, -25.0, -5.0])
PAR = np.array([1.0, -0.004, 37.0, 1.64e6, 1.463e6, 611.2, 0.0])
W0 = np.array([0.9, 0.03, 0.42, 1.0, 0.71, 1.02, math.radians(-0.4), 40.0, 1.3])
# warm-start interval inputs: kick, zero-lift, jump, hold flags, drop, t, dt, rate, par
U0 = np.concatenate([[0.0, 1.0, 1.0, 0.0, 50.0, 40.0, 1.3, 0.01], PAR])


@pytest.fixture(scope="module")
def h1():
    return load_vehicle("h1_class")


@pytest.fixture(scope="module")
def model(h1):
    return ascent_model(h1, wind=WIND)


@pytest.fixture(scope="module")
def vm(model, h1):
    return shooting_kernels(model, h1.liftoff_mass_kg, compile=False)


def _fd_jac(f, w, h=1e-6):
    cols = []
    for k in range(w.size):
        e = np.zeros(w.size)
        e[k] = h * max(1.0, abs(w[k]))
        cols.append((np.asarray(f(w + e)).ravel() - np.asarray(f(w - e)).ravel()) / (2 * e[k]))
    return np.column_stack(cols)


def test_kernel_jacobian_and_hessian_match_finite_differences(vm):
    lam = np.array([0.3, -1.2, 0.8, 2.0, -0.5, 1.1])
    jf = np.asarray(vm.JF(W0, PAR))
    fd = _fd_jac(lambda w: vm.F(w, PAR), W0)
    assert np.max(np.abs(jf - fd)) < 1e-6 * max(1.0, np.max(np.abs(jf))), "JF vs differences"
    hf = np.asarray(vm.HF(W0, PAR, lam))
    fd2 = _fd_jac(lambda w: np.asarray(vm.JF(w, PAR)).T @ lam, W0)
    assert np.allclose(hf, hf.T, atol=1e-12), "the Lagrangian Hessian block is symmetric"
    assert np.max(np.abs(hf - fd2)) < 1e-5 * max(1.0, np.max(np.abs(hf))), "HF vs differences"
    v0 = np.append(W0[:6], 40.0)
    mu = np.array([1e-4, 2.0, -3e-4, 0.7])
    jy = np.asarray(vm.JY(v0, PAR))
    assert np.max(np.abs(jy - _fd_jac(lambda v: vm.Y(v, PAR), v0))) < 1e-6 * np.max(np.abs(jy))
    hy = np.asarray(vm.HY(v0, PAR, mu))
    fdy = _fd_jac(lambda v: np.asarray(vm.JY(v, PAR)).T @ mu, v0)
    assert np.max(np.abs(hy - fdy)) < 1e-5 * max(1.0, np.max(np.abs(hy)))


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler: kernels stay in the VM")
def test_compiled_kernels_equal_virtual_machine():
    # the calm saturn_v_class and h1_class kernels (the libraries the optimiser tests and
    # the H-I study use), both loaded in one process: each library answers for its model
    lam = np.linspace(-1.0, 1.0, 6)
    mu = np.array([1e-4, 2.0, -3e-4, 0.7])
    v0 = np.append(W0[:6], 40.0)
    loaded = []
    for name in ("saturn_v_class", "h1_class"):
        veh = load_vehicle(name)
        model = ascent_model(veh)
        kc = shooting_kernels(model, veh.liftoff_mass_kg)
        vm = shooting_kernels(model, veh.liftoff_mass_kg, compile=False)
        assert kc.compiled and kc.source in ("compiled", "cache", "memory")
        loaded.append((name, kc, vm))
    for name, kc, vm in loaded:
        for kern, args in (("JF", (W0, PAR)), ("HF", (W0, PAR, lam)), ("JY", (v0, PAR)),
                           ("HY", (v0, PAR, mu)), ("F_c", (W0, PAR)), ("Y_c", (v0, PAR)),
                           ("R_c", (W0[:6], U0)), ("K_c", (W0[:6], U0))):
            ref = getattr(vm, kern)(*args)
            outs = ref if isinstance(ref, tuple) else (ref,)
            got = getattr(kc, kern)(*args)
            got = got if isinstance(got, tuple) else (got,)
            for a, b in zip(outs, got, strict=True):
                a, b = np.asarray(a), np.asarray(b)
                assert np.max(np.abs(a - b)) <= 1e-12 * max(1.0, np.max(np.abs(a))), (name, kern)
    diff = np.asarray(loaded[0][1].HF(W0, PAR, lam)) - np.asarray(loaded[1][1].HF(W0, PAR, lam))
    assert np.max(np.abs(diff)) > 1e-6, "two vehicles, two different libraries"


@pytest.mark.parametrize("param_coefficient", [False, True])
def test_assembled_derivatives_equal_casadi_ad(vm, param_coefficient):
    # a small NLP of the same shape as the optimiser's: shooting defects, node outputs
    # under linear limits and a fraction of a parameter, times as decision variables and
    # a nonlinear terminal constraint
    n = 4
    opti = ca.Opti()
    Z = opti.variable(6, n + 1)
    U = opti.variable(1, n)
    T = opti.variable(2)
    qp = opti.parameter()
    dt = (T[1] - T[0]) / n
    t0 = T[0] + dt * ca.DM(np.arange(n)).T
    W = ca.vertcat(Z[:, :-1], U * 0.01, t0, dt * ca.DM.ones(1, n))
    P = ca.DM(np.tile(PAR[:, None], (1, n)))
    pred = vm.F.map(n)(W, P)
    V = ca.vertcat(Z, T[0] + dt * ca.DM(np.arange(n + 1)).T)
    Pn = ca.DM(np.tile(PAR[:, None], (1, n + 1)))
    Y = vm.Y.map(n + 1)(V, Pn)
    opti.subject_to(ca.vec(pred - Z[:, 1:]) == 0)
    opti.subject_to(Y[0, :] / 3e4 <= 1.0)
    if param_coefficient:  # coefficient of Y depends on a parameter: the general path
        opti.subject_to(Y[1, 2] / qp == 0.1)
    else:  # constant coefficients: the constant-matrix path the optimiser uses
        opti.subject_to(Y[1, 2] / 2.0 - 0.1 * qp / 2.0 == 0)
    opti.subject_to(Z[0, -1] ** 2 * Z[2, -1] == 1.0)
    opti.minimize(-Z[4, -1] + 1e-3 * ca.sumsqr(ca.diff(U, 1, 1)))
    opti.set_value(qp, 2.0)
    d = _derivative_functions(opti, vm, (pred, W, P), (Y, V, Pn))
    x, p, g = opti.x, opti.p, opti.g
    lam = ca.MX.sym("lam", g.numel())
    ref_j = ca.Function("rj", [x, p], [ca.jacobian(g, x)])
    ref_h = ca.Function("rh", [x, p, lam], [ca.hessian(-Z[4, -1] + 1e-3 * ca.sumsqr(
        ca.diff(U, 1, 1)) + ca.dot(lam, g), x)[0]])
    rng = np.random.default_rng(7)
    xv = np.concatenate([np.tile(W0[:6], n + 1), rng.normal(0, 0.3, n), [30.0, 34.0]])
    xv[:6 * (n + 1)] += rng.normal(0, 0.01, 6 * (n + 1))
    lv = rng.normal(size=g.numel())
    _, jac = d["jac_g"](xv, 2.0)
    hess = d["hess_lag"](xv, 2.0, 1.0, lv)
    np.testing.assert_allclose(np.asarray(ca.densify(jac)), np.asarray(ca.densify(ref_j(xv, 2.0))),
                               rtol=1e-10, atol=1e-10)
    href = np.asarray(ca.densify(ref_h(xv, 2.0, lv)))
    np.testing.assert_allclose(np.asarray(ca.densify(hess)), np.triu(href), rtol=1e-9,
                               atol=1e-9 * np.max(np.abs(href)))


@pytest.mark.parametrize("hold", [None, 1])
def test_batched_warm_start_equals_interval_loop(h1, model, hold):
    m0 = h1.liftoff_mass_kg
    segs = vehicle_segments(h1)
    step = rk4_step(model, m0)
    ro = RollOut(model, m0)
    for rate in (math.radians(0.3), math.radians(1.0)):
        a = natural_kick_end(model, segs, 10.0, rate, m0, kick_duration_s=5.0,
                             duration_max_s=30.0, step=step)
        b = ro.kick_end(segs, 10.0, rate, kick_duration_s=5.0, duration_max_s=30.0)
        assert (a is None and b is None) or b == pytest.approx(a, rel=1e-12)
        times = {"t_kick_s": 10.0, "t_kick_end_s": 15.0, "t_zero_lift_start_s": a or 25.0,
                 "t_zero_lift_end_s": 110.0, "t_cutoff_s": segs[-1].t1_s}
        ph = build_phases(segs, times, n_intervals=60, fixed=set())
        Z1, R1 = roll_out(model, ph, times, m0, kick_rate_rad_s=rate, hold_stage=hold,
                          step=step)
        Z2, R2 = ro.roll_out(ph, times, kick_rate_rad_s=rate, hold_stage=hold)
        for z1, z2, r1, r2 in zip(Z1, Z2, R1, R2, strict=True):
            np.testing.assert_allclose(z2, z1, rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(r2, r1, rtol=1e-12, atol=1e-12)
