"""Load equations: partials vanish at both ends, the rigid/elastic split, axial loads."""

import numpy as np
import pytest

from lvctl import examples
from lvctl.errors import InputError
from lvctl.loads import (
    axial_force,
    bending_moment,
    bending_partials,
    envelope,
    equivalent_axial_load,
    mass_above,
    q_alpha,
    unit_compressive_load,
)


@pytest.fixture(scope="module")
def saturn():
    return examples.load("saturn_v_class")


@pytest.mark.parametrize("name", ["saturn_v_class", "uniform_beam"])
def test_every_bending_partial_vanishes_at_both_ends(name, saturn):
    v = saturn if name == "saturn_v_class" else examples.load(name)
    L = v.geometry.length_m
    x = np.array([0.0, 0.3 * L, 0.6 * L, L])
    traj = None
    if v.nominal is None:
        from lvctl.loads import vertical_rise

        traj = vertical_rise(v, t_end_s=80.0, dt_s=1.0)
    t = np.array([40.0, 70.0])
    bp = bending_partials(v, t, x, trajectory=traj)
    for arr, what in ((bp.alpha, "M_alpha"), (bp.beta, "M_beta")):
        scale = np.abs(arr).max()
        assert scale > 0
        # Ryan eq. 6: each partial satisfies zero moment at both ends
        assert np.abs(arr[:, [0, -1]]).max() < 1e-9 * scale, f"{what} at the ends"
    for arr, what in ((bp.modal, "M_eta"), (bp.slosh, "M_slosh")):
        if arr.size:
            scale = np.abs(arr).max(axis=-1, keepdims=True)
            assert np.all(np.abs(arr[..., [0, -1]]) < 1e-9 * scale), f"{what} at the ends"
    # the raw inertia partials do not vanish aft: translation(0) = -m x_cg
    assert abs(bp.translation[0, 0]) > 1e3


def test_bending_moment_sums_the_parts(saturn):
    bp = bending_partials(saturn, [70.0], [36.576, 70.4088])
    a, b = np.array([0.01, -0.02]), np.array([0.003, 0.001])
    e = np.array([[0.1, 0.2], [0.0, -0.1], [0.3, 0.0]])
    y = np.array([[0.05, -0.05], [0.01, 0.02]])
    out = bending_moment(bp, 0, alpha=a, beta=b, eta_ddot=e, slosh_ddot=y)
    manual = (a[:, None] * bp.alpha[0] + b[:, None] * bp.beta[0] + e.T @ bp.modal[0]
              + y.T @ bp.slosh[0])
    np.testing.assert_allclose(out["total"], manual, rtol=1e-12)
    np.testing.assert_allclose(out["rigid"] + out["elastic"] + out["slosh"], out["total"],
                               rtol=1e-12)


def test_axial_force_ends_and_combined_loads(saturn):
    L = saturn.geometry.length_m
    x = np.array([0.0, 30.0, L])
    ma = mass_above(saturn, 70.0, x)
    from lvctl.models.slices import structural_modes_at

    m = structural_modes_at(saturn, 70.0).modeset.mass_kg
    assert ma[0] == pytest.approx(m, rel=1e-9), "all the mass is above the aft end"
    assert ma[-1] == 0.0
    T, X = 3.5e7, 1.2e6
    P = axial_force(T, X, m, ma)[0]
    # Mori eq. 16: thrust compresses the aft end, drag alone the nose
    assert P[0] == pytest.approx(-T, rel=1e-12)
    assert P[-1] == pytest.approx(-X, rel=1e-12)
    M, D = np.array([2e7, -3e7, 0.0]), 10.0
    comp, tens = equivalent_axial_load(P, M, D)
    np.testing.assert_allclose(comp, P - 4 * np.abs(M) / D, rtol=1e-14)
    np.testing.assert_allclose(tens, P + 4 * np.abs(M) / D, rtol=1e-14)
    # Ryan eq. 7 is the equivalent compressive load per unit circumference
    nc = unit_compressive_load(T, X, m, ma, M, D)
    np.testing.assert_allclose(nc, -comp / (np.pi * D), rtol=1e-12)
    assert q_alpha(3e4, 0.05) == pytest.approx(1500.0)
    up, lo = envelope(np.array([[1.0, -2.0], [3.0, 0.5]]))
    np.testing.assert_array_equal(up, [3.0, 0.5])
    np.testing.assert_array_equal(lo, [1.0, -2.0])


def test_bad_inputs_raise_input_errors(saturn):
    with pytest.raises(InputError, match="outside the body"):
        bending_partials(saturn, [70.0], [-5.0])
    with pytest.raises(InputError, match="diameter"):
        equivalent_axial_load(1.0, 1.0, 0.0)
    with pytest.raises(InputError, match="mass_kg"):
        axial_force(1.0, 1.0, 0.0, [0.0])


def test_rigid_partials_reproduce_the_models_rigid_moment():
    # Ryan eq. 6 rigid part M_alpha alpha + M_beta beta (partials from lvctl.loads) against
    # the CasADi model's aerodynamic + rigid-inertia moment (lvctl.models.flex): equal when
    # the engine has no inertia and there is no slosh (uniform_beam)
    from lvctl.loads import load_model, simulate_batch, vertical_rise

    v = examples.uniform_beam()
    tr = vertical_rise(v, t_end_s=80.0, dt_s=0.5)
    m = load_model(v, gains=np.array([1.8, 0.36, 0.0, 0.0]), t_span=(50.0, 56.0), dt_s=0.01,
                   trajectory=tr, slosh=False, frozen_at_s=53.0, ideal_sensors=True)
    aw = 1e-2 * np.sin(np.linspace(0.0, 6.0, m.t_s.size))[None]
    h = simulate_batch(m, aw, histories=True).histories
    bp = bending_partials(v, [53.0], [7.2, 12.0], trajectory=tr, slosh=False)
    for j, st in enumerate(("x03", "x05")):
        pred = bp.alpha[0, j] * h["alpha"][0] + bp.beta[0, j] * h["beta"][0]
        ref = h[f"M_{st}_rigid"][0]
        assert np.abs(pred - ref).max() < 1e-9 * np.abs(ref).max()
