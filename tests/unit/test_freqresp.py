import control
import numpy as np
import pytest

from lvctl.errors import InputError
from lvctl.filters import cascade, low_pass_2, notch
from lvctl.design.synthetic import SyntheticVehicle, synthetic_family, synthetic_loop
from lvctl.stability.freqresp import freqresp_batch, freqresp_systems


def synthetic_loop_reference(v, f_hz):
    """Closed form of lvctl.design.synthetic's loop by scalar substitution (independent)."""
    s = 2j * np.pi * np.asarray(f_hz, dtype=float)
    w2 = lambda f: (2 * np.pi * f) ** 2  # noqa: E731
    kr, wa = 1 / v.actuator_lag_s, 2 * np.pi * v.actuator_hz
    beta = kr / (s + kr) * wa**2 / (s**2 + 2 * v.actuator_damping * wa * s + wa**2)
    eta = [g * beta / (s**2 + 2 * z * np.sqrt(w2(f)) * s + w2(f))
           for f, z, g in zip(v.bending_hz, v.bending_damping, v.bending_gain, strict=True)]
    den_z = s**2 + v.z_alpha * s / v.v_m_s  # z = pz theta + qz
    pz, qz = (v.z_theta + v.z_alpha) / den_z, v.z_beta * beta / den_z
    # slosh driven by the specific force a = s^2 z - Z_theta theta
    slosh = sum(c * w2(f) * (-1.0) / (s**2 + 2 * z * np.sqrt(w2(f)) * s + w2(f))
                for f, z, c in zip(v.slosh_hz, v.slosh_damping, v.slosh_coupling, strict=True))
    # s^2 th = mu_a (th - s z / V) + mu_b beta + slosh * (s^2 z - Z_theta th)
    lhs = (s**2 - v.mu_alpha + v.mu_alpha * s * pz / v.v_m_s
           - slosh * (s**2 * pz - v.z_theta))
    th = (v.mu_beta * beta - v.mu_alpha * s * qz / v.v_m_s + slosh * s**2 * qz) / lhs
    th_m = th + sum(a * e for a, e in zip(v.attitude_slope, eta, strict=True))
    r = s * (th + sum(a * e for a, e in zip(v.rate_slope, eta, strict=True)))
    if v.rate_gyro_hz is not None:
        wg = 2 * np.pi * v.rate_gyro_hz
        r = r * wg**2 / (s**2 + 1.4 * wg * s + wg**2)
    return v.a0 * th_m + v.a1 * r


def flexible_base(nb=12):
    sign = (-1.0) ** np.arange(nb)
    return SyntheticVehicle(
        bending_hz=tuple(np.geomspace(1.2, 22.0, nb)), bending_damping=(0.005,) * nb,
        bending_gain=tuple(np.linspace(18.0, 6.0, nb)), attitude_slope=tuple(0.02 * sign),
        rate_slope=tuple(0.03 * sign), rate_gyro_hz=25.0)


def control_fr(sys, f):
    return np.moveaxis(np.atleast_3d(control.frequency_response(sys, 2 * np.pi * f,
                                                                squeeze=False).complex), -1, 0)


def relerr(a, b):
    return np.max(np.abs(a - b) / np.abs(b))


def test_random_mimo_continuous_matches_control():
    rng = np.random.default_rng(0)
    # control.rss draws from numpy's global generator: seed it here (and restore it), so
    # the systems do not depend on which tests ran before (this test was order-dependent:
    # some draws are ill-conditioned enough, |G| ~ 1.7e4 near a pole at 0.065 rad/s,
    # that a balanced and an unbalanced direct solve already differ by 8e-9)
    state = np.random.get_state()
    try:
        np.random.seed(2024)
        systems = [control.rss(8, 2, 3, strictly_proper=False) for _ in range(5)]
    finally:
        np.random.set_state(state)
    for s in systems:  # keep poles off the imaginary axis
        s.A -= (0.1 + np.max(np.linalg.eigvals(s.A).real)) * np.eye(8) * (rng.random() + 1)
    f = np.geomspace(1e-3, 1e3, 400)
    G = freqresp_systems(systems, f)
    assert G.shape == (5, 400, 2, 3)
    for k, s in enumerate(systems):
        assert relerr(G[k], control_fr(s, f)) < 1e-9


def test_flexible_loop_matches_closed_form_and_control():
    fam = synthetic_family(6, base=flexible_base())
    loops = [synthetic_loop(v) for _, _, v in fam]
    f = np.geomspace(0.01, 50.0, 1500)
    G = freqresp_systems(loops, f)[:, :, 0, 0]
    ref = np.stack([synthetic_loop_reference(v, f) for _, _, v in fam])
    assert relerr(G, ref) < 1e-9, "36 states; measured 3e-11 against the closed form"
    ctl = np.stack([control_fr(s, f)[:, 0, 0] for s in loops])
    assert relerr(G, ctl) < 1e-9


def test_filtered_40_state_loop_accuracy():
    # benchmark loop: the series filter makes the eigenvectors non-normal (cond(V) ~ 200);
    # block-triangular eigen-decomposition keeps the modal form to ~5e-10 (measured on 150
    # slices), the direct method to ~3e-13
    F = cascade(notch(freq_hz=1.5, depth_db=-15.0, width_hz=0.6), low_pass_2(freq_hz=2.5,
                                                                            damping=0.5))
    fam = synthetic_family(6, base=flexible_base())
    loops = [control.series(control.ss(F), synthetic_loop(v)) for _, _, v in fam]
    assert loops[0].nstates == 40
    f = np.geomspace(0.01, 50.0, 1500)
    s = 2j * np.pi * f
    hf = np.polyval(F.num[0][0], s) / np.polyval(F.den[0][0], s)
    ref = np.stack([synthetic_loop_reference(v, f) * hf for _, _, v in fam])
    assert relerr(freqresp_systems(loops, f)[:, :, 0, 0], ref) < 1e-9
    assert relerr(freqresp_systems(loops, f, method="direct")[:, :, 0, 0], ref) < 1e-11


def test_discrete_zoh_loop_matches_control():
    fam = synthetic_family(4, base=flexible_base(4))
    loops = [synthetic_loop(v, sample_time_s=0.025) for _, _, v in fam]
    f = np.linspace(0.01, 19.99, 800)
    G = freqresp_systems(loops, f)
    for k, sys in enumerate(loops):
        z = np.exp(2j * np.pi * f * 0.025)
        assert relerr(G[k, :, 0, 0], sys(z)) < 1e-9


def test_lightly_damped_mode_at_resonance():
    zeta, w = 1e-5, 2 * np.pi * 7.3
    A = np.array([[0.0, 1.0], [-w * w, -2 * zeta * w]])
    B = np.array([[0.0], [1.0]])
    C = np.array([[1.0, 0.0]])
    f = np.array([7.3, 7.3 * (1 + 1e-6), 0.5, 70.0])
    G = freqresp_batch(A, B, C, np.zeros((1, 1)), f)[0, :, 0, 0]
    s = 2j * np.pi * f
    assert relerr(G, 1 / (s**2 + 2 * zeta * w * s + w * w)) < 1e-9


def test_defective_matrix_falls_back():
    # (s+1)^-6 as a chain of identical lags: one Jordan block, eigenvectors parallel
    n = 6
    A = -np.eye(n) + np.diag(np.ones(n - 1), -1)
    B = np.zeros((n, 1))
    B[0] = 1
    C = np.zeros((1, n))
    C[0, -1] = 1
    f = np.geomspace(1e-3, 1e3, 200)
    G = freqresp_batch(np.stack([A, 2 * A]), np.stack([B, B]), np.stack([C, C]),
                       np.zeros((2, 1, 1)), f)
    s = 2j * np.pi * f
    assert relerr(G[0, :, 0, 0], 1 / (s + 1) ** n) < 1e-9
    assert relerr(G[1, :, 0, 0], 2.0**5 / (s + 2) ** n) < 1e-9  # chain of 2/(s+2) scaled


def test_steep_rolloff_far_above_poles():
    # 8th-order low-pass evaluated to 1e4 times its corner: |G| ~ 1e-32, no cancellation loss
    tf = cascade(*[low_pass_2(freq_hz=1.0 + 0.1 * i, damping=0.3 + 0.05 * i) for i in range(4)])
    ss = control.ss(tf)
    f = np.geomspace(0.01, 1e4, 300)
    G = freqresp_systems([ss], f)[0, :, 0, 0]
    s = 2j * np.pi * f
    assert relerr(G, np.polyval(tf.num[0][0], s) / np.polyval(tf.den[0][0], s)) < 1e-9


def test_bad_input():
    A = np.zeros((2, 3, 3))
    with pytest.raises(InputError):
        freqresp_batch(A, np.zeros((2, 3, 1)), np.zeros((2, 1, 2)), np.zeros((2, 1, 1)), [1.0])
    with pytest.raises(InputError):
        freqresp_batch(-np.eye(2), np.ones((2, 1)), np.ones((1, 2)), np.zeros((1, 1)), [-1.0])
    bad = -np.eye(2)
    bad[0, 1] = np.nan
    with pytest.raises(InputError):
        freqresp_batch(bad, np.ones((2, 1)), np.ones((1, 2)), np.zeros((1, 1)), [1.0])
    with pytest.raises(InputError):
        freqresp_systems([control.ss(-1, 1, 1, 0), control.ss(-1, 1, 1, 0, 0.1)], [1.0])
    with pytest.raises(InputError):
        freqresp_systems([], [1.0])


def test_pole_on_the_grid_gives_inf_without_warnings():
    # discrete integrator evaluated at f = 0 (z = 1): infinite, like python-control, no
    # RuntimeWarning (pytest turns warnings into errors)
    A = np.array([[1.0, 0.025], [0.0, 0.9]])
    B = np.array([[0.0], [1.0]])
    C = np.array([[1.0, 0.0]])
    G = freqresp_batch(A, B, C, np.zeros((1, 1)), [0.0, 1.0], sample_time_s=0.025)[0, :, 0, 0]
    assert np.isinf(G[0].real) and np.isfinite(G[1])
    ref = control.ss(A, B, C, 0, 0.025)(np.exp(2j * np.pi * 0.025))
    assert abs(G[1] / ref - 1) < 1e-12
