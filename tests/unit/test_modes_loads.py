"""Tests of the bending-moment and axial-force partials (lvctl.modes.loads, axial)."""

import numpy as np
import pytest

from lvctl.errors import InputError
from lvctl.modes import (
    PointMass,
    axial_force_partials,
    axial_modes,
    beam_modes,
    distributed_load_moment,
    inertia_moment_partials,
    modal_load_integrals,
    point_force_moment,
    rigid_load_partials,
)

L = 40.0
EI = 6.0e9
M = 1500.0
X = np.linspace(0.0, L, 11)
EI_X = EI * (1.4 - 0.7 * X / L)
M_X = M * (1.2 + 0.4 * np.cos(X / 6.0))
PMS = [PointMass(0.0, 9000.0, 5000.0), PointMass(14.5, 20000.0, 30000.0),
       PointMass(33.0, 4000.0, 2000.0)]
X_AERO = np.array([0.0, 4.0, 30.0, 36.0, 40.0])
DCN_DX = np.array([0.02, 0.0, 0.0, 0.06, 0.1])  # 1/(rad m): fin and nose lift, plausible


def _vehicle(n_modes=4, **kw):
    return beam_modes(X, EI_X, M_X, n_modes=n_modes, point_masses=PMS, **kw)


def test_every_partial_vanishes_at_both_ends():
    ms = _vehicle()
    xs = np.linspace(0.0, L, 41)
    inert = inertia_moment_partials(ms, xs)
    rig = rigid_load_partials(ms, xs, x_aero_m=X_AERO, dCN_dx_per_rad_m=DCN_DX,
                              q_S_N=3.0e6, thrust_control_N=4.0e6)
    for name, part in (("eta", inert.eta), ("alpha", rig.alpha[None]), ("beta", rig.beta[None])):
        scale = np.max(np.abs(part), axis=-1)
        assert np.all(scale > 0), name
        # x = L: nothing ahead of the section (trivially zero)
        assert np.all(np.abs(part[..., -1]) <= 1e-12 * scale), f"{name} at the nose"
        # x = 0: M_i by orthogonality to both rigid modes; M_alpha, M_beta by equilibrium
        assert np.all(np.abs(part[..., 0]) <= 1e-9 * scale), f"{name} at the gimbal end"
    # the rigid partials alone do not vanish at x = 0: the relief is what balances them
    assert abs(inert.translation[0]) > 1e3 and abs(inert.rotation[0]) > 1e3


def test_uniform_beam_rigid_partials_match_baron_appendix_d():
    ms = beam_modes([0.0, L], [EI, EI], [M, M], n_modes=2)
    xb = np.linspace(0.0, 1.0, 21)
    p = inertia_moment_partials(ms, xb * L)
    # Baron (1961), app. D: -D4 = (1 - x)^2 / 2, -D5 = (1 + 2x)(1 - x)^2 / 12 (x over L)
    assert np.allclose(p.translation, -M * L**2 * 0.5 * (1 - xb) ** 2, rtol=1e-12, atol=1e-6)
    assert np.allclose(p.rotation, -M * L**3 * (1 + 2 * xb) * (1 - xb) ** 2 / 12,
                       rtol=1e-12, atol=1e-4)


def test_uniform_load_on_uniform_beam_gives_no_moment_and_gimbal_closed_form():
    ms = beam_modes([0.0, L], [EI, EI], [M, M], n_modes=2)
    xs = np.linspace(0.0, L, 17)
    qs, tc = 2.0e6, 3.0e6
    c = np.full(2, 0.05)
    rig = rigid_load_partials(ms, xs, x_aero_m=[0.0, L], dCN_dx_per_rad_m=c, q_S_N=qs,
                              thrust_control_N=tc)
    # load proportional to mass: it accelerates every slice equally, no internal moment
    assert np.max(np.abs(rig.alpha)) < 1e-9 * qs * 0.05 * L**2
    assert np.isclose(rig.mu_alpha, 0.0, atol=1e-12) and np.isclose(rig.Z_alpha, qs * 2.0 / (M * L))
    # gimbal force -T beta at x = 0: M_beta = -T L xb (1 - xb)^2 (from Baron's D4, D5)
    xb = xs / L
    assert np.allclose(rig.beta, -tc * L * xb * (1 - xb) ** 2, rtol=1e-10, atol=1e-3)
    assert rig.mu_beta > 0 and rig.Z_beta < 0, "docs/develop.md signs"


def test_quasi_static_modal_acceleration_equals_mode_displacement_sum():
    # Under a steady load (eta'' = 0) the modal-acceleration moment M_alpha (M_beta) must
    # equal the mode-displacement moment sum_i EI phi_i'' eta_i, eta_i = Q_i / (M_i w_i^2),
    # in the limit of many modes: an independent check of every sign in the partials.
    # The displacement sum converges slowly for the concentrated gimbal force (the reason
    # the modal-acceleration form is used, Ryan & Scoggins 1966, text after eq. 6).
    xs = np.array([4.0, 8.0, 12.0, 17.0, 21.0, 25.0, 29.0, 36.0])  # away from point masses
    qs, tc = 2.0e6, 3.0e6
    ei = np.interp(xs, X, EI_X)
    err_a, err_b = [], []
    for n in (6, 12, 24):
        ms = beam_modes(X, EI_X, M_X, n_modes=n, point_masses=PMS, n_elements=240)
        rig = rigid_load_partials(ms, xs, x_aero_m=X_AERO, dCN_dx_per_rad_m=DCN_DX,
                                  q_S_N=qs, thrust_control_N=tc)
        k = ms.generalized_mass_kg * ms.omega_rad_s**2
        q_alpha = qs * modal_load_integrals(ms, X_AERO, DCN_DX)  # Mori eq. 7
        q_beta = -tc * ms.shape(0.0)
        m_a = ei * ((q_alpha / k) @ ms.curvature(xs))
        m_b = ei * ((q_beta / k) @ ms.curvature(xs))
        err_a.append(np.max(np.abs(m_a - rig.alpha)) / np.max(np.abs(rig.alpha)))
        err_b.append(np.max(np.abs(m_b - rig.beta)) / np.max(np.abs(rig.beta)))
    assert np.all(np.diff(err_a) < 0) and np.all(np.diff(err_b) < 0), (err_a, err_b)
    assert err_a[-1] < 1e-3, err_a
    assert err_b[-1] < 5e-3, err_b


def test_distributed_and_point_load_moments_closed_form():
    xs = np.linspace(0.0, L, 9)
    q = 123.0
    assert np.allclose(distributed_load_moment([0.0, L], [q, q], xs), q * (L - xs) ** 2 / 2,
                       rtol=1e-13)
    # triangular load rising to the nose: integral (xi - x) q xi / L = q/L (L^3/3 - ...)
    tri = distributed_load_moment([0.0, L], [0.0, q], xs)
    exact = q / L * ((L**3 - xs**3) / 3 - xs * (L**2 - xs**2) / 2)
    assert np.allclose(tri, exact, rtol=1e-12, atol=1e-8)
    assert np.allclose(point_force_moment(10.0, [0.0, 10.0, 20.0]), [10.0, 0.0, 0.0])


def test_modal_load_integral_of_the_mass_distribution_vanishes():
    ms = beam_modes(X, EI_X, M_X, n_modes=3)
    # integral m phi_i dx = 0 (orthogonality to translation) without point masses
    g = modal_load_integrals(ms, X, M_X)
    assert np.max(np.abs(g)) < 1e-10 * M * L


def test_axial_force_partials_vanish_at_both_ends():
    ea = 3.0e10 * (1.3 - 0.5 * X / L)
    am = axial_modes(X, ea, M_X, n_modes=3, point_masses=PMS[:2])
    xs = np.linspace(0.0, L, 21)
    eta, rigid = axial_force_partials(am, xs)
    scale = np.max(np.abs(eta), axis=1)
    assert np.all(np.abs(eta[:, 0]) < 1e-9 * scale) and np.all(eta[:, -1] == 0)
    assert np.isclose(rigid[0], -am.mass_kg, rtol=1e-12), "all the mass is ahead of x = 0"
    assert rigid[-1] == 0.0


def test_bad_stations_and_tables_raise():
    ms = _vehicle(n_modes=2)
    with pytest.raises(InputError, match="outside the body"):
        inertia_moment_partials(ms, [0.0, L + 1.0])
    with pytest.raises(InputError, match="x_aero_m spans"):
        rigid_load_partials(ms, [1.0], x_aero_m=[-1.0, 3.0], dCN_dx_per_rad_m=[1.0, 1.0],
                            q_S_N=1.0, thrust_control_N=1.0)
    with pytest.raises(InputError, match="strictly increasing"):
        distributed_load_moment([0.0, 0.0], [1.0, 1.0], [0.0])
