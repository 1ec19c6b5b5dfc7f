"""Margins against python-control, closed-loop eigenvalues and exact delay checks."""

import warnings

import control
import numpy as np
import pytest

from lvctl.errors import InputError
from lvctl.stability.margins import loop_response, margins

s = control.tf("s")
ACT = 1 / (1 + 0.05 * s) / (1 + 0.02 * s)
C_PD = 2.0 * (1 + 0.8 * s)
P_RIGID = 1 / (s**2 - 1.0)  # aerodynamically unstable rigid body (mu_alpha = 1 /s^2)
WB = 2 * np.pi * 1.5


def flexible(k_b):
    """Rigid unstable body + one 1 %-damped bending mode at 1.5 Hz, PD + actuator."""
    return C_PD * ACT * (P_RIGID + k_b / (s**2 + 2 * 0.01 * WB * s + WB**2))


LOOPS = {
    "type1": 2 / (s * (s + 1) * (s + 2)),
    "rigid_unstable": C_PD * ACT * P_RIGID,
    "phase_stabilised_mode": flexible(10.0),
    "gain_stabilised_mode": flexible(5.0),
}


def _control_margins(L, method="best"):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # discrete: "falling back to 'frd' method"
        gm, pm, _, wpc, wgc, _ = control.stability_margins(L, returnall=True, method=method)
    return [(w, 20 * np.log10(g)) for w, g in zip(wpc, gm, strict=True)], list(
        zip(wgc, pm, strict=True)
    )


def _L_at(L, w):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # at a pole (an integrator at z = 1): inf
        return complex(np.squeeze(L(np.exp(1j * w * L.dt) if L.dt else 1j * w)))


def _cases():
    for name, L in LOOPS.items():
        yield pytest.param(L, id=f"{name}-c")
        yield pytest.param(control.c2d(control.ss(L), 0.02), id=f"{name}-d")


def _on_boundary(L, k, omega):
    """Distance of the closed-loop roots of k*L from the stability boundary at omega."""
    roots = control.poles(control.feedback(k * L, 1))
    target = np.exp(1j * omega * L.dt) if L.dt else 1j * omega
    return np.min(np.abs(roots - target))


@pytest.mark.parametrize("L", list(_cases()))
def test_agrees_with_python_control_where_it_is_right(L):
    m = margins(L)
    ours_gm = [(2 * np.pi * f, g) for f, g in m.gain_margins_db]
    ours_pm = [(2 * np.pi * f, p) for f, p in m.phase_margins_deg]
    wrong, ftol = 0, (1e-3 if L.dt else 1e-6)
    for method in ("poly", "frd") if L.dt else ("best",):
        gm_ctl, pm_ctl = _control_margins(L, method)
        # each python-control entry either equals one of ours (0.01 dB / 0.01 deg) or
        # is shown wrong by python-control's own evaluation of L at its frequency
        for w, p in pm_ctl:
            hit = [x for x in ours_pm if abs(x[0] - w) <= ftol * w and abs(x[1] - p) < 0.01]
            if not hit:
                wrong += 1
                assert abs(abs(_L_at(L, w)) - 1) > 1e-6, "not a gain crossover: |L| != 1"
        for w, g in gm_ctl:
            hit = [x for x in ours_gm if abs(x[0] - w) <= ftol * max(w, 1) and abs(x[1] - g) < 0.01]
            if not hit:
                wrong += 1
                v = _L_at(L, w)
                on_axis = np.isfinite(v) and v.real < 0 and abs(v.imag) < 1e-9 * abs(v)
                assert not on_axis or abs(-20 * np.log10(abs(v)) - g) > 0.01, "not a crossover"
        if not L.dt:  # continuous 'poly' is exact: same lists
            assert len(gm_ctl) == len(ours_gm) and len(pm_ctl) == len(ours_pm)
    assert wrong == 0 or L.dt, "python-control's continuous margins are all right"
    # every crossover of ours is a true boundary: scaling by the margin puts a
    # closed-loop root on the imaginary axis / unit circle at that frequency
    for w, g in ours_gm:
        assert _on_boundary(L, 10 ** (g / 20), w) < 1e-6 * max(1.0, w)
    # every phase margin: |L| = 1 and arg L = PM - 180 by python-control's own evaluation
    for w, p in ours_pm:
        v = _L_at(L, w)
        assert abs(abs(v) - 1) < 1e-9
        assert abs(np.angle(-v, deg=True) - p) < 1e-6
    # stability: python-control closed-loop poles
    cl = control.poles(control.feedback(L, 1))
    unstable = np.sum(np.abs(cl) > 1) if L.dt else np.sum(cl.real > 0)
    assert m.closed_loop_unstable == unstable and m.stable == (unstable == 0)
    if not L.dt:  # Nyquist criterion Z = P + N with python-control's encirclement count
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            n_cw = control.nyquist_response(L).count
        assert m.closed_loop_unstable == m.open_loop_unstable + n_cw


def test_discrete_python_control_misses_dc_margin_and_is_inaccurate():
    """python-control 0.10.2 drops the DC gain-reduction margin of sampled unstable loops."""
    L = control.c2d(control.ss(LOOPS["gain_stabilised_mode"]), 0.02)
    m = margins(L)
    gm_ctl, _ = _control_margins(L)
    assert m.gain_margins_db[0][0] == 0.0
    assert all(w > 0 for w, _ in gm_ctl), "python-control reports no DC crossover here"
    # ours: gain reduction by the DC margin puts a closed-loop pole at z = 1 exactly
    k_low = 10 ** (m.lower_gain_margin_db / 20)
    assert _on_boundary(L, k_low, 0.0) < 1e-9
    assert margins(k_low * 0.99 * L).stable is False and margins(k_low * 1.01 * L).stable


def test_gain_margin_brackets_stability_interval():
    L = LOOPS["phase_stabilised_mode"]
    m = margins(L)
    lo, hi = 10 ** (m.lower_gain_margin_db / 20), 10 ** (m.upper_gain_margin_db / 20)
    assert lo < 1 < hi
    for k, expect in [(0.98 * lo, False), (1.02 * lo, True), (0.98 * hi, True), (1.02 * hi, False)]:
        cl = control.poles(control.feedback(k * L, 1))
        assert bool(np.all(cl.real < 0)) is expect


def _pade_cascade(tau, n=60):
    sec = control.tf(*control.pade(tau / n, 2))
    out = control.ss(sec)
    for _ in range(n - 1):
        out = control.ss(out * sec)
    return out


def test_delay_exact_phase_shift_and_characteristic_equation():
    L = LOOPS["phase_stabilised_mode"]
    m0 = margins(L)
    tau = 0.01
    m = margins(L, delay_s=tau)
    # closed form: a pure delay lowers each phase margin by omega*tau, same crossovers
    for (f0, p0), (f, p) in zip(m0.phase_margins_deg, m.phase_margins_deg, strict=True):
        assert abs(f - f0) < 1e-9 * f0
        d = p0 - np.degrees(2 * np.pi * f0 * tau)
        assert abs((p - d + 180) % 360 - 180) < 1e-9
    # delay margin: the crossover that sets it is the 2.76 Hz one, not the rigid one
    f_dm, tau_dm = min(m0.delay_margins_s, key=lambda x: x[1])
    assert f_dm > 2 and m0.delay_margin_s == tau_dm
    assert abs(m.delay_margin_s - (tau_dm - tau)) < 1e-12
    # exact characteristic equation den(s) + num(s) exp(-s tau) at s = j omega
    num, den = L.num[0][0], L.den[0][0]
    sj = 2j * np.pi * f_dm
    res = np.polyval(den, sj) + np.polyval(num, sj) * np.exp(-sj * tau_dm)
    assert abs(res) < 1e-9 * abs(np.polyval(den, sj))


@pytest.mark.parametrize("tau", [0.005, 0.02, 0.03, 0.21, 0.6, 0.8, 1.0])
def test_delay_stability_count_vs_pade_cascade(tau):
    """Root count with an exact delay vs a 60-section Pade(2,2) cascade (independent)."""
    L = LOOPS["phase_stabilised_mode"]
    m = margins(L, delay_s=tau)
    cl = control.poles(control.feedback(control.ss(L) * _pade_cascade(tau), 1))
    assert m.closed_loop_unstable == int(np.sum(cl.real > 0)), f"tau = {tau}"
    assert m.stable == (tau < margins(L).delay_margin_s)


def test_python_control_with_pade_differs_from_exact_delay():
    L = LOOPS["type1"]
    tau = 0.4
    exact = margins(L, delay_s=tau)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        gm, pm, *_ = control.stability_margins(L * control.tf(*control.pade(tau, 1)))
    assert abs(pm - exact.phase_margin_deg) > 0.01  # first-order Pade: phase error
    # closed-form check of ours: PM(tau) = PM(0) - omega_c tau
    w_c = 2 * np.pi * exact.phase_margins_deg[0][0]
    pm0 = margins(L).phase_margin_deg
    assert abs(exact.phase_margin_deg - (pm0 - np.degrees(w_c * tau))) < 1e-9
    # exact gain margin with delay: boundary of 1 + k L e^{-s tau} at omega_pc
    f, g = exact.gain_margins_db[0]
    v = 10 ** (g / 20) * loop_response(L, [f], delay_s=tau)[0]
    assert abs(v + 1) < 1e-9


def test_disk_margin_matches_python_control_and_definition():
    L = LOOPS["rigid_unstable"]
    m = margins(L)
    w = np.logspace(-3, 3, 20001)
    alpha_ctl, _, _ = control.disk_margins(L, w, skew=0.0)
    assert abs(m.disk_margin - alpha_ctl) < 1e-6 and m.disk_margin <= alpha_ctl
    # definition: the destabilising gain f = -1/L at the worst frequency lies on the
    # boundary of the balanced disk {(1 + d alpha/2)/(1 - d alpha/2): |d| <= 1}
    fcrit = -1 / loop_response(L, [m.disk_freq_hz])[0]
    d = (2 / m.disk_margin) * (fcrit - 1) / (fcrit + 1)
    assert abs(abs(d) - 1) < 1e-9
    # integrator: S - T is all-pass, alpha = 2, disk phase margin 90 deg
    mi = margins(1 / s)
    assert abs(mi.disk_margin - 2) < 1e-9 and abs(mi.disk_phase_margin_deg - 90) < 1e-6


def test_peaks_report_gain_and_phase():
    L = LOOPS["gain_stabilised_mode"]
    m = margins(L, peaks_hz=[1.5, 0.4])
    for f, g, p in m.peaks:
        v = complex(np.squeeze(L(2j * np.pi * f)))
        assert abs(g - 20 * np.log10(abs(v))) < 1e-9 and abs(p - np.angle(v, deg=True)) < 1e-9


def test_state_space_and_tf_agree_and_discrete_delay_is_whole_samples():
    L = LOOPS["phase_stabilised_mode"]
    a, b = margins(L), margins(control.ss(L))
    for x, y in zip(a.phase_margins_deg, b.phase_margins_deg, strict=True):
        assert np.allclose(x, y, rtol=1e-8)
    Ld = control.c2d(control.ss(L), 0.01)
    m2 = margins(Ld, delay_s=0.02)  # two samples: z^-2 exactly
    cl = control.poles(control.feedback(Ld * control.tf([1], [1, 0, 0], 0.01), 1))
    assert m2.closed_loop_unstable == int(np.sum(np.abs(cl) > 1))
    with pytest.raises(InputError, match="whole number"):
        margins(Ld, delay_s=0.015)


@pytest.mark.parametrize(
    ("bad", "match"),
    [
        (control.ss([[0.0]], [[0.0, 0.0]], [[0.0]], [[0.0, 0.0]]), "SISO"),
        (control.tf([1], [1, 1], True), "dt"),
        ("not a loop", "StateSpace"),
    ],
)
def test_bad_input(bad, match):
    with pytest.raises(InputError, match=match):
        margins(bad)
    with pytest.raises(InputError, match="delay_s"):
        margins(LOOPS["type1"], delay_s=-1.0)


def _dde_amplitude(tau, t_end=60.0):
    """y''' + 3 y'' + 2 y' + 2 y(t - tau) = 0 (type1 loop, delay): RK4, interpolated lag."""
    h = tau / 100
    n = int(t_end / h)
    y = np.zeros((n + 1, 3))
    y[0] = [1.0, 0.0, 0.0]  # history y = 1 for t <= 0

    def past(i):  # y(t_i - tau), i possibly fractional
        j = i - 100
        if j <= 0:
            return 1.0
        j0 = int(np.floor(j))
        return y[j0, 0] + (j - j0) * (y[min(j0 + 1, n), 0] - y[j0, 0])

    def rhs(v, d):
        return np.array([v[1], v[2], -3 * v[2] - 2 * v[1] - 2 * d])

    for i in range(n):
        v = y[i]
        k1 = rhs(v, past(i))
        k2 = rhs(v + 0.5 * h * k1, past(i + 0.5))
        k3 = rhs(v + 0.5 * h * k2, past(i + 0.5))
        k4 = rhs(v + h * k3, past(i + 1.0))
        y[i + 1] = v + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    t = np.arange(n + 1) * h
    late, early = y[t > t_end - 15, 0], y[(t > 15) & (t < 30), 0]
    return np.max(np.abs(late)) / np.max(np.abs(early))


def test_delay_margin_time_domain():
    """Simulated delay-differential closed loop decays below the margin, grows above it."""
    dm = margins(LOOPS["type1"]).delay_margin_s
    below, above = _dde_amplitude(0.98 * dm), _dde_amplitude(1.02 * dm)
    assert below < 0.97 and above > 1.03, (below, above)  # seen 0.92, 1.09


def _random_flexible_loop(rng):
    P = 1 / (s**2 - rng.uniform(-1, 2))
    for _ in range(rng.integers(1, 5)):
        w, z = 2 * np.pi * rng.uniform(0.5, 15), 10 ** rng.uniform(-3, -1.5)
        P = P + rng.normal() * w**2 / rng.uniform(5, 50) / (s**2 + 2 * z * w * s + w**2)
    return control.ss(rng.uniform(0.5, 5) * (1 + rng.uniform(0.2, 1.5) * s) * ACT * P)


@pytest.mark.parametrize("seed", range(6))
def test_every_crossover_found_vs_brute_force_grid(seed):
    """Crossover counts equal sign changes on a 150 000-point grid (0.001-50 Hz)."""
    rng = np.random.default_rng(seed)
    L = _random_flexible_loop(rng)
    if seed % 2:
        L = control.c2d(L, 0.01)  # Nyquist 50 Hz
    m = margins(L)
    f = np.logspace(-3, np.log10(50.0), 150_000)
    v = loop_response(L, f)
    lm = np.log(np.abs(v))
    n_gc = int(np.sum(np.sign(lm[:-1]) != np.sign(lm[1:])))
    flip = (np.sign(v.imag[:-1]) != np.sign(v.imag[1:])) & (v.real[:-1] < 0)
    n_pc = int(np.sum(flip & (np.abs(v[:-1]) > 1e-5)))
    assert len(m.phase_margins_deg) == n_gc
    assert len([x for x in m.gain_margins_db if 0 < x[0] < 50 * (1 - 1e-9)]) == n_pc


def test_margins_of_a_tustin_loop_with_a_zero_at_nyquist():
    # regression: the bilinear low-pass has L = 0 at pi/dt, where the phase function is
    # undefined; the default grid ends there and used to raise from scipy's brentq
    import control
    import numpy as np

    from lvctl.filters import bilinear, low_pass_1
    from lvctl.stability import margins

    dt = 0.025
    lp = bilinear(low_pass_1(corner_hz=2.0), dt)
    plant = control.c2d(control.tf([2.0], [1.0, 0.5, 0.0]), dt, "zoh")
    L = lp * plant
    m = margins(L)
    assert m.phase_margins_deg and np.isfinite(m.phase_margins_deg[0][1])
