"""alpha_w(t) = w(h(t)) / V(t) and its rate along a trajectory."""

import numpy as np
import pytest

from lvctl.env.wind import WindProfile, wind_angle_of_attack
from lvctl.errors import InputError


def test_linear_closed_form():
    a, b = 5.0, 0.003  # w = a + b h (155 m/s at 50 km: inside the 200 m/s bound)
    c, V0, d = 300.0, 200.0, 10.0  # h = 1000 + c t, V = V0 + d t
    prof = WindProfile(np.array([0.0, 50_000.0]), np.array([a, a + b * 50_000.0]))
    t = np.linspace(0.0, 60.0, 61)
    h, V = 1000.0 + c * t, V0 + d * t
    r = wind_angle_of_attack(t, h, V, prof)
    w = a + b * h
    np.testing.assert_allclose(r.alpha_w_rad, w / V, rtol=1e-13)
    np.testing.assert_allclose(r.alpha_w_dot_rad_s, b * c / V - w * d / V**2, rtol=1e-10)


def test_flight_path_projection_and_numerical_rate():
    # w along +z = wind * sin(gamma); rate compared with a fine finite difference of alpha_w
    h_nodes = np.linspace(0.0, 20_000.0, 401)
    prof = WindProfile(h_nodes, 40.0 * np.sin(h_nodes / 3000.0))
    t = np.linspace(30.0, 90.0, 6001)
    h = 0.5 * 3.0 * t**2
    V = 3.0 * t + 20.0
    g = np.deg2rad(90.0 - 0.5 * t)
    r = wind_angle_of_attack(t, h, V, prof, gamma_rad=g)
    np.testing.assert_allclose(r.w_m_s, prof(h) * np.sin(g), rtol=1e-12)
    num = np.gradient(r.alpha_w_rad, t)
    inner = slice(5, -5)
    # the chain rule uses the slope of the segment holding h; a finite difference straddling
    # a node sees the mean of two slopes, so they differ by at most the slope jump * hdot/V
    jump = np.max(np.abs(np.diff(prof.shear())))
    bound = jump * np.max(np.gradient(h, t) / V)
    assert np.max(np.abs(num[inner] - r.alpha_w_dot_rad_s[inner])) <= bound


def test_trajectory_errors():
    prof = WindProfile([0.0, 1000.0], [0.0, 10.0])
    with pytest.raises(InputError, match="speed_m_s"):
        wind_angle_of_attack([0.0, 1.0], [0.0, 10.0], [100.0, 0.0], prof)
    with pytest.raises(InputError, match="t_s"):
        wind_angle_of_attack([0.0, 0.0], [0.0, 10.0], [100.0, 100.0], prof)
    with pytest.raises(InputError, match="outside the wind profile"):
        wind_angle_of_attack([0.0, 1.0], [0.0, 2000.0], [100.0, 100.0], prof)
    r = wind_angle_of_attack([0.0, 1.0], [0.0, 2000.0], [100.0, 100.0], prof, extrapolate=True)
    assert r.alpha_w_rad[-1] == pytest.approx(0.1)
