"""Tests of lvctl.modes: free-free beam and rod modes against closed forms."""

import dataclasses

import numpy as np
import pytest
from scipy.optimize import brentq

from lvctl.errors import InputError
from lvctl.modes import PointMass, axial_modes, beam_modes, beam_modes_series

L = 30.0
EI = 4.0e9
M = 900.0
# Baron (1961), appendix C: uniform free-free beam, unit deflection at the aft end.
BETA_L = np.array([4.7300, 7.8532, 10.9956])
SLOPE_L = np.array([-4.647, -7.859, -10.996])


def _roots_free_free(n):
    # cos(bL) cosh(bL) = 1, roots near (k + 1/2) pi
    f = lambda b: np.cos(b) * np.cosh(b) - 1.0  # noqa: E731
    return np.array([brentq(f, (k + 0.5) * np.pi - 0.3, (k + 0.5) * np.pi + 0.3, xtol=1e-14)
                     for k in range(1, n + 1)])


def _closed_form_shape(bl, xi):
    sig = (np.cosh(bl) - np.cos(bl)) / (np.sinh(bl) - np.sin(bl))
    b = bl * xi
    return 0.5 * (np.cosh(b) + np.cos(b) - sig * (np.sinh(b) + np.sin(b)))


def _uniform(n_modes=3, n_elements=None):
    return beam_modes([0.0, L], [EI, EI], [M, M], n_modes=n_modes, n_elements=n_elements)


def test_uniform_free_free_beam_matches_baron_appendix_c():
    ms = _uniform()
    bl = (ms.omega_rad_s**2 * M / EI) ** 0.25 * L
    assert np.all(np.abs(bl / BETA_L - 1) < 1e-4), f"beta L {bl} vs Baron {BETA_L}"
    slopes = ms.slope(0.0) * L
    # the printed slopes are rounded; -10.996 is beta_3 L (closed form sigma_3 beta_3 L = -10.9952)
    assert np.all(np.abs(slopes / SLOPE_L - 1) < 1e-3), f"slopes {slopes}"
    assert np.allclose(ms.shape(0.0), 1.0, atol=1e-13), "Sleeper normalisation phi(0) = +1"
    assert np.all(np.abs(ms.generalized_mass_kg / (M * L / 4) - 1) < 1e-3), "M_i = m L / 4"
    assert np.isclose(ms.mass_kg, M * L, rtol=1e-12)
    assert np.isclose(ms.x_cg_m, L / 2, rtol=1e-12)
    assert np.isclose(ms.inertia_kg_m2, M * L**3 / 12, rtol=1e-12)


def test_uniform_beam_against_exact_transcendental_solution():
    bl_exact = _roots_free_free(4)
    ms = _uniform(n_modes=4, n_elements=48)
    bl = (ms.omega_rad_s**2 * M / EI) ** 0.25 * L
    assert np.allclose(bl, bl_exact, rtol=1e-5), "48 elements: O(h^4) error ~ 3e-6 on mode 4"
    xi = np.linspace(0.0, 1.0, 101)
    for i in range(4):
        exact = _closed_form_shape(bl_exact[i], xi) / _closed_form_shape(bl_exact[i], 0.0)
        # Hermite interpolation inside the elements: O(h^4) ~ 2e-5 here
        assert np.max(np.abs(ms.shape(xi * L)[i] - exact)) < 5e-5 * np.max(np.abs(exact))
        sig = (np.cosh(bl_exact[i]) - np.cos(bl_exact[i])) / (
            np.sinh(bl_exact[i]) - np.sin(bl_exact[i])
        )
        assert np.isclose(ms.slope(0.0)[i] * L, -sig * bl_exact[i], rtol=1e-5)


def test_convergence_rate_over_element_count():
    bl_exact = _roots_free_free(3)
    errs = []
    counts = [4, 8, 16, 32]
    for ne in counts:
        ms = _uniform(n_elements=ne)
        errs.append(np.abs((ms.omega_rad_s**2 * M / EI) ** 0.25 * L - bl_exact) / bl_exact)
    errs = np.array(errs)
    assert np.all(np.diff(errs, axis=0) < 0), "error decreases with every refinement"
    # Hermite cubic, consistent mass: eigenvalue error O(h^4) (Strang & Fix, ch. 6)
    rate = np.log2(errs[-2] / errs[-1])
    assert np.all((rate > 3.7) & (rate < 4.3)), f"observed orders {rate}"


def test_elastic_modes_are_orthogonal_to_rigid_modes_and_each_other():
    x = np.linspace(0.0, L, 9)
    ei = EI * (1.5 - 0.8 * x / L)
    m = M * (1.0 + 0.5 * np.sin(x / 5))
    pms = [PointMass(0.0, 3000.0, 2000.0), PointMass(21.0, 1500.0, 800.0)]
    ms = beam_modes(x, ei, m, n_modes=4, point_masses=pms)
    # independent quadrature: 8-point Gauss on a fine grid (not the FE mass matrix)
    g, w = np.polynomial.legendre.leggauss(8)
    edges = np.unique(np.concatenate([ms.nodes_m, x]))
    xg = ((edges[:-1, None] + edges[1:, None]) / 2 + np.diff(edges)[:, None] / 2 * g).ravel()
    wg = (np.diff(edges)[:, None] / 2 * w).ravel() * np.interp(xg, x, m)
    phi = ms.shape(xg)
    rig = ms.rigid_shape(xg)
    phi_k = ms.shape(np.array([p.x_m for p in pms]))
    dphi_k = ms.slope(np.array([p.x_m for p in pms]))
    rig_k = ms.rigid_shape(np.array([p.x_m for p in pms]))
    mk = np.array([p.mass_kg for p in pms])
    jk = np.array([p.inertia_kg_m2 for p in pms])
    gram = phi @ (wg[:, None] * phi.T) + (phi_k * mk) @ phi_k.T + (dphi_k * jk) @ dphi_k.T
    assert np.allclose(np.diag(gram), ms.generalized_mass_kg, rtol=1e-10)
    off = gram - np.diag(np.diag(gram))
    assert np.max(np.abs(off)) < 1e-9 * ms.generalized_mass_kg.max()
    rig_slope = np.array([0.0, 1.0])
    cross = phi @ (wg[:, None] * rig.T) + (phi_k * mk) @ rig_k.T + (dphi_k * jk) @ np.outer(
        np.ones(2), rig_slope
    )
    assert np.max(np.abs(cross)) < 1e-9 * ms.mass_kg * L


def _end_mass_beam_roots(m0, j0, n):
    # uniform free-free beam (EI, M, L) with mass m0 and rotary inertia j0 at x = 0:
    # EI w''(0) = -w^2 j0 w'(0), EI w'''(0) = w^2 m0 w(0), w''(L) = w'''(L) = 0
    def det(b):
        om2 = EI * b**4 / M
        bl = b * L
        c, s, ch, sh = np.cos(bl), np.sin(bl), np.cosh(bl), np.sinh(bl)
        # w = A ch + B sh + C cos + D sin (argument b x)
        rows = [
            [b**2, om2 * j0 / EI * b, -(b**2), om2 * j0 / EI * b],
            [-om2 * m0 / EI, b**3, -om2 * m0 / EI, -(b**3)],
            [ch, sh, -c, -s],
            [sh, ch, s, -c],
        ]
        return np.linalg.det(np.array(rows))

    bs = np.linspace(0.5 / L, 14.0 / L, 4000)
    vals = np.array([det(b) for b in bs])
    roots = [brentq(det, bs[i], bs[i + 1], xtol=1e-15)
             for i in range(bs.size - 1) if np.sign(vals[i]) != np.sign(vals[i + 1])]
    return np.sqrt(EI * np.array(roots[:n]) ** 4 / M) / (2 * np.pi)


def test_end_mass_and_rotary_inertia_against_transcendental_solution():
    m0, j0 = 0.4 * M * L, 0.02 * M * L**3
    f_exact = _end_mass_beam_roots(m0, j0, 3)
    ms = beam_modes([0.0, L], [EI, EI], [M, M], n_modes=3,
                    point_masses=[PointMass(0.0, m0, j0)])
    assert np.allclose(ms.frequencies_hz, f_exact, rtol=2e-5), (ms.frequencies_hz, f_exact)
    # the end mass lowers every frequency against the bare beam
    bare = _uniform()
    assert np.all(ms.frequencies_hz < bare.frequencies_hz)


def test_interior_point_mass_against_fine_mesh():
    pm = [PointMass(11.3, 0.3 * M * L, 0.01 * M * L**3)]
    coarse = beam_modes([0.0, L], [EI, EI], [M, M], n_modes=3, point_masses=pm, n_elements=30)
    fine = beam_modes([0.0, L], [EI, EI], [M, M], n_modes=3, point_masses=pm, n_elements=300)
    assert np.allclose(coarse.frequencies_hz, fine.frequencies_hz, rtol=1e-4)
    xq = np.linspace(0.0, L, 57)
    scale = np.max(np.abs(fine.shape(xq)), axis=1, keepdims=True)
    assert np.all(np.abs(coarse.shape(xq) - fine.shape(xq)) < 1e-4 * scale)


def test_mode_displacement_moment_equals_modal_acceleration_moment():
    # free vibration: EI phi_i'' = integral_x^L (xi - x) w_i^2 m phi_i dxi = -w_i^2 M_i(x);
    # checks the sign convention of the partials independently of their integration
    from lvctl.modes import inertia_moment_partials

    x = np.linspace(0.0, L, 7)
    ei = EI * (1.2 - 0.4 * x / L)
    m = M * (1.3 - 0.6 * x / L)
    ms = beam_modes(x, ei, m, n_modes=3, n_elements=240)
    xs = np.linspace(3.0, 27.0, 9)
    lhs = np.interp(xs, x, ei) * ms.curvature(xs)
    rhs = -(ms.omega_rad_s[:, None] ** 2) * inertia_moment_partials(ms, xs).eta
    scale = np.max(np.abs(rhs), axis=1, keepdims=True)
    assert np.max(np.abs(lhs - rhs) / scale) < 1e-3, "FE curvature converges as h^2"


def test_axial_rod_closed_form():
    ea, mr = 2.0e10, 1200.0
    c = np.sqrt(ea / mr)
    am = axial_modes([0.0, L], [ea, ea], [mr, mr], n_modes=3)
    exact = np.arange(1, 4) * c / (2 * L)
    assert np.all(np.abs(am.frequencies_hz / exact - 1) < 1e-3)
    assert np.allclose(am.shape(0.0), 1.0)
    # U_n = cos(n pi x / L): generalized mass m L / 2, U(L) = (-1)^n
    assert np.allclose(am.generalized_mass_kg, mr * L / 2, rtol=1e-3)
    assert np.allclose(am.shape(L), [-1.0, 1.0, -1.0], atol=1e-3)


def test_axial_end_mass_against_transcendental_solution():
    ea, mr = 2.0e10, 1200.0
    m0 = 0.5 * mr * L
    # U = cos kx + tan(kL) sin kx;  EA U'(0) = -w^2 m0 U(0)  ->  tan(kL) = -k m0 / m
    f = lambda k: np.sin(k * L) + k * m0 / mr * np.cos(k * L)  # noqa: E731
    ks = np.linspace(0.01 / L, 10.0 / L, 3000)
    v = f(ks)
    roots = [brentq(f, ks[i], ks[i + 1]) for i in range(ks.size - 1) if v[i] * v[i + 1] < 0]
    exact = np.array(roots[:2]) * np.sqrt(ea / mr) / (2 * np.pi)
    am = axial_modes([0.0, L], [ea, ea], [mr, mr], n_modes=2,
                     point_masses=[PointMass(0.0, m0)], n_elements=400)
    assert np.allclose(am.frequencies_hz, exact, rtol=2e-4)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"x_m": [0.0, 5.0, 5.0]}, "strictly increasing; x_m\\[2\\]"),
        ({"EI_Nm2": [EI, -1.0, EI]}, "EI_Nm2\\[1\\]"),
        ({"m_kg_per_m": [M, M, np.nan]}, "m_kg_per_m\\[2\\]"),
        ({"x_m": [1.0, 5.0, 9.0]}, "gimbal station x = 0"),
        ({"point_masses": [PointMass(40.0, 1.0)]}, "point_masses\\[0\\].x_m"),
        ({"point_masses": [(3.0, -1.0)]}, "point_masses\\[0\\]"),
        ({"n_modes": 0}, "n_modes"),
        ({"n_elements": 0}, "n_elements"),
        ({"n_modes": 500, "n_elements": 2}, "n_modes = 500"),
    ],
)
def test_bad_input_raises_input_error(kwargs, match):
    args = {"x_m": [0.0, 10.0, 30.0], "EI_Nm2": [EI] * 3, "m_kg_per_m": [M] * 3, "n_modes": 2}
    args.update(kwargs)
    x = args.pop("x_m")
    ei = args.pop("EI_Nm2")
    m = args.pop("m_kg_per_m")
    with pytest.raises(InputError, match=match):
        beam_modes(x, ei, m, **args)


def test_modeset_is_frozen_and_evaluation_checks_range():
    ms = _uniform()
    with pytest.raises(dataclasses.FrozenInstanceError):
        ms.mass_kg = 1.0
    with pytest.raises(InputError, match="outside the body"):
        ms.shape([1.0, L + 1.0])
    assert ms.shape(np.zeros((2, 5))).shape == (3, 2, 5)


def test_mode_series_scales_with_mass_and_keeps_order_and_sign():
    # scaling m(x) and the point masses by s scales every frequency by 1/sqrt(s) exactly
    x = np.linspace(0.0, L, 6)
    ei = EI * (1.3 - 0.5 * x / L)
    m = M * (1.0 + 0.3 * x / L)
    s = np.array([1.0, 0.8, 0.5, 0.3])
    pms = [[PointMass(9.0, 2000.0 * sk, 100.0 * sk)] for sk in s]
    ser = beam_modes_series([0.0, 40.0, 80.0, 120.0], x, ei, m[None, :] * s[:, None],
                            n_modes=3, point_masses=pms)
    assert ser.frequencies_hz.shape == (4, 3)
    # rtol: LAPACK's generalized eigensolver resolves the lowest eigenvalue to about
    # eps * lambda_max / lambda_1 ~ 1e-8 on this mesh
    assert np.allclose(ser.frequencies_hz, ser.frequencies_hz[0] / np.sqrt(s)[:, None],
                       rtol=1e-7)
    assert np.allclose(ser.shape([0.0])[:, :, 0], 1.0)
    assert np.allclose(ser.slope([5.0]), ser.slope([5.0])[0], rtol=1e-6), "same shapes"
    assert np.allclose(ser.generalized_mass_kg, ser.generalized_mass_kg[0] * s[:, None],
                       rtol=1e-6)


def test_mode_series_accepts_shared_point_masses_as_tuples():
    t = [0.0, 10.0, 20.0]
    shared = beam_modes_series(t, [0.0, L], [EI, EI], [M, M], n_modes=2,
                               point_masses=[(5.0, 1000.0, 50.0)])
    single = beam_modes([0.0, L], [EI, EI], [M, M], n_modes=2,
                        point_masses=[PointMass(5.0, 1000.0, 50.0)])
    assert np.allclose(shared.frequencies_hz, single.frequencies_hz[None, :], rtol=1e-12)
    with pytest.raises(InputError, match="2 lists for 3 flight times"):
        beam_modes_series(t, [0.0, L], [EI, EI], [M, M], n_modes=2,
                          point_masses=[[(5.0, 1.0)], [(5.0, 2.0)]])


def test_mode_series_errors_name_the_flight_time():
    with pytest.raises(InputError, match="t_s\\[1\\]"):
        beam_modes_series([0.0, 1.0], [0.0, L], [EI, EI], [[M, M], [M, -M]], n_modes=2)
    with pytest.raises(InputError, match="strictly increasing"):
        beam_modes_series([1.0, 0.0], [0.0, L], [EI, EI], [M, M], n_modes=2)


def test_results_are_read_only_and_inputs_untouched():
    x = np.array([0.0, L])
    ms = beam_modes(x, np.array([EI, EI]), np.array([M, M]), n_modes=2)
    with pytest.raises(ValueError, match="read-only"):
        ms.dofs[0, 0, 0] = 3.0
    x[1] = 2 * L  # the caller's array stays writeable and is not shared
    assert ms.x_table_m[1] == L
