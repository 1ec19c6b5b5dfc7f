"""Numbered equations of the source papers that no other test checked (docs/equations.md).

Each test checks one equation against a closed form: the paper's own expression where the
OCR prints it cleanly, otherwise the residue / partial-fraction form derived from the
equations the paper states, or an independent hand assembly. Tolerances: 1e-9 relative for
closed-form algebra (both sides are exact to rounding; 1e-9 leaves room for the matrix
exponential and the eigen-solvers), looser only where a discretisation error is expected,
with the reason in the assert message.
"""

import sys
from pathlib import Path
import dataclasses

import numpy as np
import pytest

from lvctl import examples
from lvctl.autopilot import RigidCoefficients, design_gains, rigid_closed_loop, wind_response
from lvctl.models.linearize import linear_models
from lvctl.models.slices import slice_data
from lvctl.modes import axial_force_partials, axial_modes
from lvctl.pogo import (
    Engine,
    FeedLine,
    ModalState,
    assemble_coupled,
    mori_open_loop,
    pogo_modes,
    pogo_pencil,
    representative_model,
)

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "unit"))  # shared fixtures
from test_autopilot_design import SAT, W, Z  # noqa: E402

CLOSED = 1e-9  # closed-form algebra: rounding only


def _rel(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


# --- Mori (1999) -------------------------------------------------------------------------


@pytest.fixture(scope="module")
def saturn_rigid_engine():
    """saturn_v_class with a massless engine (no beta'' terms), no slosh, two bending modes."""
    v = examples.load("saturn_v_class")
    st = dataclasses.replace(v.stages[0], engine_mass_kg=0.0, engine_inertia_kg_m2=0.0)
    v = dataclasses.replace(v, stages=(st,))
    sd = slice_data(v, [75.0], n_modes=2, slosh=False)
    return sd, linear_models(sd)


def test_mori_eq7_modal_rows_of_the_flexible_model(saturn_rigid_engine):
    # eq. 7 with structural damping, in lvctl's signs (Z_beta = -T_c/m, docs/conventions.md):
    # eta_i'' + 2 zeta_i w_i eta_i' + w_i^2 eta_i = (Q_i alpha - T_c phi_i(x_g) beta) / M_i,
    # alpha = theta - z'/V + alpha_w (eq. 19); Q_i = q S integral phi_i dC_N/dx dx
    sd, lm = saturn_rigid_engine
    A, B = lm.A[0], lm.B[0]
    ix = {n: i for i, n in enumerate(lm.state_names)}
    V, tc = sd.flight.speed_m_s[0], sd.control_thrust_N[0]
    for i in range(sd.n_modes):
        r = ix[f"eta{i + 1}_dot"]
        w, zeta, gm = sd.mode_omega_rad_s[0, i], sd.mode_damping[0, i], sd.mode_mass_kg[0, i]
        q = sd.mode_aero_N[0, i]
        expect = {
            f"eta{i + 1}": -(w**2), f"eta{i + 1}_dot": -2 * zeta * w,
            "theta": q / gm, "z_dot": -q / (gm * V), "beta": -tc * sd.phi_gimbal[0, i] / gm,
        }
        row = A[r].copy()
        for name, val in expect.items():
            assert abs(row[ix[name]] - val) <= CLOSED * abs(val), (
                f"eta{i + 1} row, {name}: CasADi Jacobian vs eq. 7 closed form (rounding only)")
            row[ix[name]] = 0.0
        assert np.all(row == 0.0), "eq. 7: no other coupling without slosh and engine inertia"
        assert abs(B[r, 1] - q / gm) <= CLOSED * abs(q / gm), "alpha_w enters like alpha (eq. 7)"


def test_ryan_eq1_sensors_see_the_modal_superposition(saturn_rigid_engine):
    # y(x, t) = sum eta_mu(t) y_mu(x): a gyro at x reads theta + sum phi_i'(x) eta_i
    sd, lm = saturn_rigid_engine
    C = lm.C[0]
    ix = {n: i for i, n in enumerate(lm.state_names)}
    att, rate = lm.output_names.index("theta_gyro"), lm.output_names.index("q_gyro")
    assert C[att, ix["theta"]] == 1.0 and C[rate, ix["theta_dot"]] == 1.0
    for i in range(sd.n_modes):
        a, b = C[att, ix[f"eta{i + 1}"]], sd.dphi_att[0, i]
        assert abs(a - b) <= CLOSED * abs(b), "attitude gyro: slope of mode i at its station"
        a, b = C[rate, ix[f"eta{i + 1}_dot"]], sd.dphi_rate[0, i]
        assert abs(a - b) <= CLOSED * abs(b), "rate gyro: slope rate of mode i at its station"


def test_mori_eq9_axial_force_partials_of_a_uniform_rod():
    # eq. 9, P = integral_x^L (f - m u'') dxi, per unit modal acceleration of a uniform
    # free-free rod, U_n = cos(n pi x / L) (U_n(0) = 1):
    # P_n(x) = -m integral_x^L cos(n pi xi / L) dxi = m L / (n pi) sin(n pi x / L)
    L, ea, m = 30.0, 2.0e10, 1200.0
    am = axial_modes([0.0, L], [ea, ea], [m, m], n_modes=3, n_elements=600)
    x = np.linspace(0.0, L, 31)
    eta, rigid = axial_force_partials(am, x)
    n = np.arange(1, 4)[:, None]
    exact = m * L / (n * np.pi) * np.sin(n * np.pi * x[None, :] / L)
    err = np.max(np.abs(eta - exact)) / np.max(np.abs(exact))
    assert err < 1e-4, f"linear rod elements: mode shapes converge as h^2 (~7e-6 here), got {err}"
    assert np.allclose(rigid, -m * (L - x), rtol=CLOSED, atol=CLOSED * m * L), (
        "rigid partial = minus the mass ahead: exact quadrature of a constant")


def _mode(**kw):
    base = dict(name="m", freq_hz=21.0, damping=0.02, generalized_mass_kg=3.0e4,
                shape_engine=0.8, shape_tank={"lox": 0.6}, shape_pump={"lox": 1.0})
    base.update(kw)
    return ModalState(**base)


ENGINE = Engine(thrust_coefficient=1.6, throat_area_m2=0.13, c_star_m_s=1720.0,
                combustion_lag_s=0.002)
LOX = FeedLine("lox", 1141.0, 4.0, 0.0026, 6.05e4, 0.049, 30.0, 1.3, 1.1e5, 3e7)


def test_mori_eq28_structural_row_and_thrust_gain():
    # eq. 28: u_i'' + 2 zeta_i w_i u_i' + w_i^2 u_i = U_i(x_e) C_T A_t p_c / M_i
    md = _mode()
    kt = (md.shape_engine * ENGINE.thrust_coefficient * ENGINE.throat_area_m2
          / md.generalized_mass_kg)
    assert abs(md.thrust_gain(ENGINE) - kt) <= CLOSED * kt, "K_T of eq. 28 (closed form)"
    pen = pogo_pencil([md], [LOX], ENGINE, propulsion_gain=1.0)
    w = 2 * np.pi * md.freq_hz
    pc = pen.names.index("pc")
    row = (pen.M[0], pen.D[0], pen.K[0])
    assert (row[0][0], row[1][0], row[2][0]) == pytest.approx((1.0, 2 * md.damping * w, w**2),
                                                              rel=CLOSED), "eq. 28 left side"
    assert row[2][pc] == pytest.approx(-kt, rel=CLOSED), "eq. 28 right side: K_T p_c"
    others = [k for k in range(len(pen.names)) if k not in (0, pc)]
    assert all(np.all(r[others] == 0.0) for r in row), "the structure row sees only p_c"


def test_mori_eq36_combustion_row():
    # eq. 36: (1 + tau_c s) p_c = (c* rho / A_t) Q_d, i.e. c* = p_c A_t / m_dot in steady flow
    k = ENGINE.c_star_m_s * LOX.density_kg_m3 / ENGINE.throat_area_m2
    assert ENGINE.combustion_gain(LOX) == pytest.approx(k, rel=CLOSED), "K = c* rho / A_t"
    pen = pogo_pencil([_mode()], [LOX], ENGINE)
    pc, vd = pen.names.index("pc"), pen.names.index("Vd:lox")
    assert (pen.D[pc, pc], pen.K[pc, pc]) == (ENGINE.combustion_lag_s, 1.0), "(1 + tau_c s) p_c"
    assert pen.D[pc, vd] == pytest.approx(-k, rel=CLOSED), "... = K Q_d with Q_d = V_d'"
    others = [j for j in range(len(pen.names)) if j not in (pc, vd)]
    assert np.all(pen.M[pc] == 0) and np.all(pen.D[pc, others] == 0) and np.all(
        pen.K[pc, others] == 0), "the chamber row sees only p_c and the discharge flow"


def test_mori_eq29_pencil_roots_are_zeros_of_one_plus_open_loop():
    # eq. 29: the loop closes through p_c = [p_c/u''] u''; 1 + OL(s) = 0 at every closed-loop
    # root. The roots come from the independently assembled time-domain pencil (eq. 28,
    # 31-36, lumped line); OL from the frequency-domain transfer functions.
    md = _mode()
    for gain in (0.5, 3.0):
        roots = pogo_modes(pogo_pencil([md], [LOX], ENGINE, propulsion_gain=gain)).eigenvalues
        roots = roots[np.abs(roots) > 1e-6]
        res = 1 + mori_open_loop(roots, md, [LOX], ENGINE, lumped=True, propulsion_gain=gain)
        # near a root 1 + OL ~ (s - s_k) d(OL)/ds; the eigenvalues of the equilibrated pencil
        # are good to ~1e-10 relative, |s d(OL)/ds| ~ 1-10 here
        assert np.all(np.abs(res) < 1e-7), f"gain {gain}: |1 + OL(s_k)| = {np.abs(res)}"


# --- Ryan & Scoggins (1966) --------------------------------------------------------------


@pytest.fixture(scope="module")
def ryan_case():
    """Ryan's step wind alpha_w = K on the rigid loop in his signs (mapping of docs/autopilot.md:
    c1 = -mu_alpha, c2 = mu_beta, K1 = -Z_theta, K2 = -Z_alpha, K3 = Z_beta, beta_R = -beta)."""
    c = RigidCoefficients(**SAT)
    out = []
    for law, kw in (("attitude", {}), ("alpha", {"b0": 0.3})):
        g = design_gains(c, omega_c=W, zeta_c=Z, law=law, **kw)
        i, K = 2, 0.01
        t = np.linspace(0.0, 30.0, 3001)
        r = wind_response(c, g, kind="step", t_s=t, amplitude=K, index=i)
        sig, om = -Z * W, W * np.sqrt(1 - Z**2)  # eq. 17e-f
        p = dict(c1=-c.mu_alpha[i], c2=c.mu_beta[i], a0=g.a0[i], a1=g.a1_s[i], b0=g.b0[i],
                 A1=g.drift_root_rad_s[i], s=sig, w=om, K=K, t=t, r=r, c=c, g=g, i=i)
        out.append(p)
    return out


def _osc(K, w, resid, s, t):
    """2 Re[K R e^{(s + jw) t} / (2 j w)] = (K/w)|R| e^{s t} sin(w t + arg R)."""
    return K / w * np.abs(resid) * np.exp(s * t) * np.sin(w * t + np.angle(resid))


def test_ryan_eq18a_step_wind_angle_of_attack(ryan_case):
    for p in ryan_case:
        c2, a0, a1, A1, s, w, K, t = (p[k] for k in ("c2", "a0", "a1", "A1", "s", "w", "K", "t"))
        den = A1**2 - 2 * s * A1 + w**2 + s**2
        # the printed amplitude and drift-root term of eq. 18a
        amp = K / w * np.sqrt(((c2 * a0 + a1 * c2 * s + s**2 - w**2) ** 2
                               + w**2 * (a1 * c2 + 2 * s) ** 2) / den)
        drift = K * (A1**2 + c2 * (a1 * A1 + a0)) / den
        # the phase (eq. 18b is garbled in the OCR) from the residue N(p) / (p - A1)
        pc = s + 1j * w
        resid = (pc**2 + c2 * a1 * pc + c2 * a0) / (pc - A1)
        assert abs(K / w * abs(resid) - amp) <= CLOSED * amp, "eq. 18a amplitude = |residue|"
        alpha = _osc(K, w, resid, s, t) + drift * np.exp(A1 * t)
        assert _rel(p["r"].alpha, alpha) < CLOSED, (
            "eq. 18a vs forced_response (matrix exponential, exact for a step: rounding only)")
        assert abs(p["r"].alpha[0] - K) < CLOSED * K, "alpha(0+) = K"


def test_ryan_eq19a_step_wind_attitude_drift_root_term(ryan_case):
    # theta(s) = -K (c1 + b0 c2) / ((s - A1)(s^2 - 2 sigma s + w_c^2)); the printed drift-root
    # term of eq. 19a is its residue at A1; the oscillatory part is the residue at sigma + jw
    # (the OCR's amplitude and phase of eq. 19a-b are garbled)
    for p in ryan_case:
        c1, c2, b0, A1, s, w, K, t = (p[k] for k in ("c1", "c2", "b0", "A1", "s", "w", "K", "t"))
        den = A1**2 - 2 * s * A1 + s**2 + w**2
        cc = c1 + b0 * c2
        theta = _osc(K, w, -cc / (s + 1j * w - A1), s, t) - K * cc / den * np.exp(A1 * t)
        assert _rel(p["r"].theta, theta) < CLOSED, "eq. 19a drift-root term + residue (rounding)"
        assert abs(p["r"].theta[0]) < CLOSED * np.max(np.abs(theta)), "theta(0) = 0"


def test_ryan_eq20a_step_wind_gimbal_angle(ryan_case):
    # eq. 20a as printed (amplitude with the OCR's '^{1/2}' read as '^2') holds for lvctl's
    # beta = -beta_Ryan: its drift-root term K[-A1^2 b0 + c1 (a1 A1 + a0)] / den is the residue
    # of lvctl's beta; the phase (eq. 20b) from the residue
    for p in ryan_case:
        c1, a0, a1, b0, A1, s, w, K, t = (p[k] for k in ("c1", "a0", "a1", "b0", "A1", "s", "w",
                                                          "K", "t"))
        den = A1**2 - 2 * s * A1 + w**2 + s**2
        amp = K / w * np.sqrt(((a0 * c1 + a1 * c1 * s + b0 * (w**2 - s**2)) ** 2
                               + w**2 * (a1 * c1 - 2 * b0 * s) ** 2) / den)
        drift = K * (-(A1**2) * b0 + c1 * (a1 * A1 + a0)) / den
        pc = s + 1j * w
        resid = -(b0 * pc**2 - a1 * c1 * pc - a0 * c1) / (pc - A1)
        assert abs(K / w * abs(resid) - amp) <= CLOSED * amp, "eq. 20a amplitude = |residue|"
        beta = _osc(K, w, resid, s, t) + drift * np.exp(A1 * t)
        assert _rel(p["r"].beta, beta) < CLOSED, "eq. 20a vs forced_response (rounding only)"


def test_ryan_eq21a_drift_velocity_tends_to_v_K(ryan_case):
    # the constant term of eq. 21a: with a stable drift root (A1 < 0) the lateral velocity
    # settles at v K, i.e. the vehicle drifts with the wind (z'/V = alpha_w, alpha = 0)
    for p in ryan_case:
        assert p["A1"] < 0, "precondition: both laws leave a stable drift root"
        sys = rigid_closed_loop(p["c"], p["g"], index=p["i"])
        x_ss = -np.linalg.solve(np.asarray(sys.A), np.asarray(sys.B)[:, 0]) * p["K"]
        V = p["c"].V_m_s[p["i"]]
        zdot = x_ss[list(sys.state_labels).index("z_dot")]
        assert abs(zdot - V * p["K"]) <= CLOSED * V * p["K"], "eq. 21a: z'(inf) = v K"
        assert abs(x_ss[list(sys.state_labels).index("theta")]) < CLOSED, "no stationary theta"


# --- Sleeper (1966) ----------------------------------------------------------------------


def test_sleeper_engine_third_order_equation(saturn_rigid_engine):
    # Sleeper p. 11: delta''' + (K_r + 2 zeta w) delta'' + (2 K_r zeta w + w^2) delta'
    # + K_r w^2 delta = K_r w^2 delta_c, with his K_r = 20/s, 8.14 Hz, 0.02 (appendix B)
    sd, lm = saturn_rigid_engine
    kr, we, ze = sd.actuator
    assert (kr, we / (2 * np.pi), ze) == pytest.approx((20.0, 8.14, 0.02), rel=1e-12), (
        "saturn_v_class carries Sleeper's engine numbers")
    ix = {n: i for i, n in enumerate(lm.state_names)}
    r = ix["beta_ddot"]
    got = lm.A[0][r, [ix["beta"], ix["beta_dot"], ix["beta_ddot"]]]
    want = -np.array([kr * we**2, 2 * kr * ze * we + we**2, kr + 2 * ze * we])
    assert _rel(got, want) < CLOSED, "Sleeper's engine coefficients (closed form)"
    assert abs(lm.B[0][r, 0] - kr * we**2) <= CLOSED * kr * we**2, "K_r w^2 delta_c"


def test_sleeper_autopilot_gain_laws_and_lag_filter():
    # Sleeper p. 14 (control equation, gains linear in time) and the text near Fig. 10:
    # a0 = 0.501 - 0.002014 t, a1 = 1.039 - 0.00449 t s, forward lag filter at 0.239 Hz
    from lvctl.loads import sleeper_autopilot

    t = np.array([0.0, 40.0, 75.0, 150.0])
    g, filters = sleeper_autopilot(t)
    assert _rel(g.a0, 0.501 - 0.002014 * t) < CLOSED, "Sleeper's a0(t), published numbers"
    assert _rel(g.a1_s, 1.039 - 0.00449 * t) < CLOSED, "Sleeper's a1(t), published numbers"
    assert np.all(g.g2_s2_per_m == 0) and np.all(g.b0 == 0), "attitude-attitude-rate autopilot"
    lag = filters.forward
    assert _rel(lag.num[0][0], [1.0]) < CLOSED and _rel(
        lag.den[0][0], [1 / (2 * np.pi * 0.239), 1.0]) < CLOSED, "1/(1 + s/(2 pi 0.239))"


# --- Hopkins & Davis (1972) --------------------------------------------------------------


def test_hopkins_davis_eq13_tail_wags_dog_frequency_zeroes_the_modal_force():
    # eq. 13-14: the gimbal force on a structural mode is phi_zg (T beta + m_E l_E beta'');
    # H&D define the tail-wags-dog frequency as the one at which that modal force is zero
    m = representative_model()
    p = assemble_coupled(m, pogo=False, control=True)
    b = p.names.index("beta")
    s = 2j * np.pi * m.control.twd_freq_hz
    for k, mode in enumerate(m.modes):
        force = s * s * p.M[k, b] + s * p.D[k, b] + p.K[k, b]
        scale = abs(mode.lateral_gimbal) * m.control.thrust_N
        assert abs(force) <= CLOSED * scale, f"{mode.name}: modal gimbal force at f_twd"
        assert p.K[k, b] == pytest.approx(mode.lateral_gimbal * m.control.thrust_N, rel=CLOSED)


def test_hopkins_davis_eq17_engine_axial_force_on_the_structure():
    # eq. 17: the engine's axial force is the thrust C_T A_t p_c less the suction load A_E p_s;
    # H&D: a p_c/p_s gain of 0.618 balances the two (representative_model takes A_E from it)
    m = representative_model()
    p = assemble_coupled(m, pogo=True, control=False)
    pc, ps = p.names.index("pc"), p.names.index("ps")
    en = m.engine
    for k, mode in enumerate(m.modes):
        want = (-mode.axial_gimbal * en.thrust_area_m2, mode.axial_gimbal * en.suction_area_m2)
        assert (p.K[k, pc], p.K[k, ps]) == pytest.approx(want, rel=CLOSED, abs=0.0)
        net = p.K[k, pc] * 0.618 + p.K[k, ps]  # p_c = 0.618 p_s, p_s = 1 Pa
        assert abs(net) <= CLOSED * en.thrust_area_m2, "0.618 balances thrust and suction"
    assert np.all(p.M[: len(m.modes), pc] == 0) and np.all(p.D[: len(m.modes), pc] == 0)

