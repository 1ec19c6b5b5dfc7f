"""Slosh equivalent-mechanical models (lvctl.vehicle.slosh) against closed forms."""

import numpy as np
import pytest
import scipy.special

from lvctl.errors import InputError
from lvctl.vehicle.slosh import XI_1, cylinder_first_mode, domed_cylinder_first_mode


def test_xi1_is_first_zero_of_bessel_j1_derivative():
    # Abramson (1966), SP-106 ch. 6: xi_1 = 1.8412, the first zero of J1'
    assert XI_1 == pytest.approx(scipy.special.jnp_zeros(1, 1)[0], abs=1e-12), "closed form"


def test_deep_cylinder_tends_to_xi_a_over_r():
    # tanh -> 1 for h >> R: omega^2 = xi a / R; mass fraction 2R/(xi(xi^2-1)h)
    R, a, h = 5.0, 30.0, 200.0
    m = cylinder_first_mode(R, h, a)
    assert m.omega_rad_s == pytest.approx(np.sqrt(XI_1 * a / R), rel=1e-12), "deep-tank limit"
    assert m.mass_fraction == pytest.approx(2 * R / (XI_1 * (XI_1**2 - 1) * h), rel=1e-12)


def test_domed_equals_flat_while_the_surface_is_in_the_cylinder():
    R, a = 5.03, 12.0
    h = np.array([2.0, 5.0, 15.0])
    flat, dome = cylinder_first_mode(R, h, a), domed_cylinder_first_mode(R, h, a,
                                                                          bulkhead_ratio=0.7071)
    np.testing.assert_allclose(dome.omega_rad_s, flat.omega_rad_s, rtol=1e-14,
                               err_msg="above the floor the flat-bottomed result holds")
    np.testing.assert_allclose(dome.mass_fraction, flat.mass_fraction, rtol=1e-14)


def test_domed_tends_to_the_bowl_limit_when_nearly_empty():
    # particle in a bowl of curvature radius R_c = R^2 / b: omega^2 = a / R_c
    # (for a hemisphere, b = R, the sphere's nearly-empty limit omega^2 R / a = 1,
    # McIver 1989)
    R, a = 5.03, 40.0
    for ratio in (1.0, 0.7071, 0.5):
        m = domed_cylinder_first_mode(R, 1e-4, a, bulkhead_ratio=ratio)
        Rc = R**2 / (ratio * R)
        assert m.omega_rad_s == pytest.approx(np.sqrt(a / Rc), rel=1e-12), "bowl limit"
        flat = cylinder_first_mode(R, 1e-4, a)
        assert flat.omega_rad_s < 0.05 * m.omega_rad_s, "the flat bottom would go to zero"


def test_domed_frequency_is_continuous_and_monotone_in_fill():
    R, a = 5.03, 40.0
    h = np.linspace(1e-3, 10.0, 2001)
    w = domed_cylinder_first_mode(R, h, a, bulkhead_ratio=0.7071).omega_rad_s
    assert np.all(np.diff(w) >= -1e-12), "frequency does not decrease with fill"
    assert np.max(np.abs(np.diff(w))) < 1e-2 * w.max(), "no jump at the floor"


@pytest.mark.parametrize("ratio", [0.0, -0.5, 1.5, float("nan")])
def test_bad_bulkhead_ratio_is_named(ratio):
    with pytest.raises(InputError, match="bulkhead_ratio"):
        domed_cylinder_first_mode(5.0, 1.0, 10.0, bulkhead_ratio=ratio)


def test_saturn_slosh_stays_off_the_rigid_frequency_at_burnout():
    # the bundled saturn_v_class tables use the domed model: at burnout (150.45 s)
    # both tanks are near empty; the flat-bottomed model gave 0.11 Hz there
    from lvctl import examples

    v = examples.load("saturn_v_class")
    for s in v.slosh:
        assert s.freq_hz[-1] > 0.3, f"{s.name}: {s.freq_hz[-1]:.3f} Hz at burnout"


def test_with_slosh_damping_replaces_only_the_damping():
    from lvctl import examples
    from lvctl.vehicle import with_slosh_damping

    v = examples.load("saturn_v_class")
    w = with_slosh_damping(v, 0.02)
    for a, b in zip(v.slosh, w.slosh, strict=True):
        assert b.damping == (0.02,) * len(a.t_s), "every time point of every tank"
        assert (a.name, a.t_s, a.mass_kg, a.station_m, a.freq_hz) == (
            b.name, b.t_s, b.mass_kg, b.station_m, b.freq_hz), "nothing else changes"
    assert v.slosh[0].damping[0] == 0.005, "the bundled vehicle keeps Sleeper's 0.005"
    one = with_slosh_damping(v, 0.03, tanks=["fuel_aft"])
    assert {s.name: s.damping[0] for s in one.slosh} == {"lox_forward": 0.005, "fuel_aft": 0.03}
    assert one.at(60.0).slosh[1].damping == pytest.approx(0.03, abs=1e-15)


@pytest.mark.parametrize("bad", [0.0, 1.0, -0.01, float("nan")])
def test_with_slosh_damping_rejects_bad_ratio(bad):
    from lvctl import examples
    from lvctl.vehicle import with_slosh_damping

    with pytest.raises(InputError, match="slosh damping"):
        with_slosh_damping(examples.load("saturn_v_class"), bad)


def test_with_slosh_damping_names_unknown_tank_and_empty_vehicle():
    from lvctl import examples
    from lvctl.vehicle import with_slosh_damping

    with pytest.raises(InputError, match="lh2"):
        with_slosh_damping(examples.load("saturn_v_class"), 0.01, tanks=["lh2"])
    with pytest.raises(InputError, match="no slosh masses"):
        with_slosh_damping(examples.load("uniform_beam"), 0.01)
