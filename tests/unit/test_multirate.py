"""Lifted multirate loop vs a brute-force hybrid simulation and the single-rate loop."""

import control
import numpy as np
import pytest
import scipy.linalg

from lvctl.errors import InputError
from lvctl.stability.multirate import multirate_closed_loop

T_C = 0.02
MU_A, MU_B, ACC, Z_B = 0.5, 2.0, 10.0, -1.0  # unstable rigid body, drift z'' = ACC theta + Z_B beta


def plant():
    A = np.array([[0, 1, 0, 0], [MU_A, 0, 0, 0], [0, 0, 0, 1], [ACC, 0, 0, 0]], dtype=float)
    B = np.array([[0], [MU_B], [0], [Z_B]], dtype=float)
    return control.ss(
        A, B, np.eye(4), 0,
        inputs=["beta"], outputs=["theta", "q", "z", "zdot"], states=["th", "thd", "z", "zd"],
    )


def inner(a0=3.0, a1=1.2, lag_hz=8.0):
    """beta = -(a0 (theta - r) + a1 q_f), q_f a bilinear first-order lag of q."""
    w = 2 * np.pi * lag_hz
    lag = control.c2d(control.ss(-w, w, 1, 0), T_C, "tustin")
    A, B, C, D = (np.asarray(m) for m in (lag.A, lag.B, lag.C, lag.D))
    return control.ss(
        A, np.hstack([np.zeros((1, 2)), B]), -a1 * C, np.hstack([[[a0, -a0]], -a1 * D]), T_C,
        inputs=["r", "theta", "q"], outputs=["beta"], states=["qf"],
    )


def outer(N, kz=0.01, kv=0.05, ki=0.0005):
    """r = -(kz z + kv zdot + ki int z), integrator by forward Euler at T_g."""
    Tg = N * T_C
    return control.ss(
        [[1.0]], [[Tg, 0.0]], [[-ki]], [[-kz, -kv]], Tg,
        inputs=["z", "zdot"], outputs=["r"], states=["iz"],
    )


def simulate(P, Ki, Ko, N, x0, n_slow, *, computation_delay=False, delay_s=0.0):
    """Hybrid loop: plant integrated exactly by expm, inner at T_c, outer at T_g."""
    A, B, C = (np.asarray(m, dtype=float) for m in (P.A, P.B, P.C))
    n = A.shape[0]

    def flow(h):
        M = np.zeros((n + 1, n + 1))
        M[:n, :n], M[:n, n:] = A * h, B
        M[:n, n:] *= h
        E = scipy.linalg.expm(M)
        return E[:n, :n], E[:n, n:]

    eps = delay_s  # fractional computation delay < T_c in these tests
    F1, G1 = flow(eps)
    F2, G2 = flow(T_C - eps)
    Ai, Bi, Ci, Di = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (Ki.A, Ki.B, Ki.C, Ki.D))
    Ao, Bo, Co, Do = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (Ko.A, Ko.B, Ko.C, Ko.D))
    x, xi, xo = x0[:n], x0[n : n + 1], x0[-1:]
    u_prev = x0[n : n + 1] * 0
    k0 = n
    if delay_s:
        u_prev, k0 = x0[n : n + 1], n + 1
        xi = x0[k0 : k0 + 1]
    r_prev = x0[k0 + 1 : k0 + 2] if computation_delay else None
    r = None
    for j in range(N * n_slow):
        y = C @ x
        if j % N == 0:
            r_new = Co @ xo + Do @ y[2:4]
            xo = Ao @ xo + Bo @ y[2:4]
            if computation_delay:
                r, r_prev = r_prev, r_new
            else:
                r = r_new
        elif computation_delay:
            r = r_prev
        v = np.concatenate([r, y[0:2]])
        u = Ci @ xi + Di @ v
        xi = Ai @ xi + Bi @ v
        if delay_s:
            x = F2 @ (F1 @ x + G1 @ u_prev) + G2 @ u
        else:
            x = F2 @ x + G2 @ u
        u_prev = u
    parts = [x] + ([u_prev] if delay_s else []) + [xi] + ([r_prev] if computation_delay else [])
    return np.concatenate(parts + [xo])


@pytest.mark.parametrize(
    ("N", "cd", "delay"),
    [(10, False, 0.0), (7, True, 0.0), (5, False, 0.35 * T_C), (4, True, 0.5 * T_C)],
)
def test_lifted_map_equals_hybrid_simulation(N, cd, delay):
    P, Ki, Ko = plant(), inner(), outer(N)
    res = multirate_closed_loop(P, Ki, Ko, computation_delay=cd, delay_s=delay)
    rng = np.random.default_rng(1)
    x0 = rng.normal(size=res.lifted.shape[0])
    for k in (1, 3, 12):
        sim = simulate(P, Ki, Ko, N, x0, k, computation_delay=cd, delay_s=delay)
        lift = np.linalg.matrix_power(res.lifted, k) @ x0
        assert np.allclose(sim, lift, rtol=1e-9, atol=1e-9 * np.max(np.abs(lift))), res.state_names
    assert res.N == N and res.stable and res.spectral_radius < 1


def test_growth_rate_of_unstable_guidance_matches_spectral_radius():
    N = 25
    P, Ki, Ko = plant(), inner(), outer(N, kz=0.4, kv=0.6, ki=0.0)  # too much gain for T_g = 0.5 s
    res = multirate_closed_loop(P, Ki, Ko)
    assert not res.stable and res.spectral_radius > 1
    x0 = np.ones(res.lifted.shape[0])
    a, b = simulate(P, Ki, Ko, N, x0, 40), simulate(P, Ki, Ko, N, x0, 80)
    growth = (np.linalg.norm(b) / np.linalg.norm(a)) ** (1 / 40)
    assert abs(growth / res.spectral_radius - 1) < 0.01, (growth, res.spectral_radius)
    # the guidance open loop agrees: Nyquist count of its margins says unstable
    assert res.guidance_margins is not None and not res.guidance_margins.stable


def _same_set(a, b, tol):
    a, b = list(a), list(b)
    assert len(a) == len(b)
    for x in a:
        j = int(np.argmin([abs(x - y) for y in b]))
        assert abs(x - b[j]) < tol, (x, b[j])
        b.pop(j)


STATIC_INNER = control.ss(
    [], [], [], [[3.0, -3.0, -1.2]], T_C, inputs=["r", "theta", "q"], outputs=["beta"]
)
STATIC_OUTER = control.ss([], [], [], [[-0.01, -0.05]], T_C, inputs=["z", "zdot"], outputs=["r"])


@pytest.mark.parametrize("static", [False, True])
def test_single_rate_degenerate_case(static):
    """N = 1: the lifted loop is the single-rate loop built with control.interconnect."""
    P, Ki, Ko = plant(), inner(), outer(1)
    if static:
        Ki, Ko = STATIC_INNER, STATIC_OUTER
    res = multirate_closed_loop(P, Ki, Ko)
    Pd = control.c2d(P, T_C, "zoh")
    cl = control.interconnect([Pd, Ki, Ko], inplist=["beta"], outlist=["theta"], check_unused=False)
    # interconnect adds an external beta input; the closed-loop A is what we compare
    _same_set(res.eigenvalues, np.linalg.eigvals(cl.A), 1e-10)


def test_guidance_open_loop_closes_to_the_lifted_loop():
    res = multirate_closed_loop(plant(), inner(), outer(10))
    m = res.guidance_margins
    _same_set(m.closed_loop_poles, res.eigenvalues, 1e-9)
    assert m.stable and m.dt == pytest.approx(0.2)
    assert m.phase_margin_deg > 30 and m.upper_gain_margin_db > 6


def test_bad_inputs():
    P, Ki = plant(), inner()
    with pytest.raises(InputError, match="whole multiple"):
        Ko = outer(3)
        multirate_closed_loop(P, Ki, control.ss(Ko.A, Ko.B, Ko.C, Ko.D, 0.05,
                                                inputs=["z", "zdot"], outputs=["r"]))
    bad = control.ss([[1.0]], [[0.1, 0]], [[-1.0]], [[0, 0]], 0.2, inputs=["z", "alt"],
                     outputs=["r"])
    with pytest.raises(InputError, match="alt"):
        multirate_closed_loop(P, Ki, bad)


def test_guidance_gain_margins_put_lifted_roots_on_unit_circle():
    """Scaling the guidance law by each of its gain margins makes rho(lifted) = 1."""
    P, Ki, Ko = plant(), inner(), outer(10)
    m = multirate_closed_loop(P, Ki, Ko).guidance_margins
    assert m.gain_margins_db, "the guidance loop has phase crossovers"
    for f_hz, g_db in m.gain_margins_db:
        k = 10 ** (g_db / 20)
        scaled = control.ss(Ko.A, Ko.B, k * Ko.C, k * Ko.D, Ko.dt,
                            inputs=list(Ko.input_labels), outputs=["r"])
        ev = multirate_closed_loop(P, Ki, scaled).eigenvalues
        target = np.exp(2j * np.pi * f_hz * Ko.dt)
        assert np.min(np.abs(ev - target)) < 1e-7, (f_hz, g_db)


def test_one_second_guidance_period_is_accepted():
    # regression: dt = 1.0 compared equal to True and was rejected as "not discrete"
    import control
    import numpy as np

    from lvctl.stability.multirate import _discrete

    sys = control.ss(np.array([[0.5]]), np.array([[1.0]]), np.array([[1.0]]), 0.0, dt=1.0)
    assert _discrete(sys, "outer").dt == 1.0
