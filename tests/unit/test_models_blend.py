"""Blended rate gyros (lvctl.models.blend) against the single-gyro models they combine."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from lvctl import examples
from lvctl.errors import InputError
from lvctl.models import linear_models, null_mode_blend, slice_data, structural_modes_at
from lvctl.models import with_rate_blend
from lvctl.vehicle import RateBlend


@pytest.fixture(scope="module")
def vehicle():
    return examples.load("saturn_v_class")


def test_null_mode_blend_cancels_the_first_mode_slope(vehicle):
    t = np.array([1.0, 40.0, 80.0, 120.0, 150.0])
    b = null_mode_blend(vehicle, 25.0, t)
    x1 = vehicle.sensors.rate_gyro_m
    for tk, w in zip(t, b.weight, strict=True):
        s = structural_modes_at(vehicle, tk).slope(np.array([x1, 25.0]))
        assert abs((1 - w) * s[0, 0] + w * s[0, 1]) < 1e-12 * abs(s[0, 0]), "closed form"
    sd = slice_data(with_rate_blend(vehicle, b), t, loads=False)
    np.testing.assert_allclose(sd.dphi_rate[:, 0], 0.0, atol=1e-12,
                               err_msg="the model's blended gyro sees no mode 1 at the knots")
    assert np.all(np.abs(sd.dphi_rate[:, 2]) < np.abs(slice_data(vehicle, t, loads=False)
                                                      .dphi_rate[:, 2])), "mode 3 seen less"


def test_blended_output_is_the_weighted_sum_of_two_single_gyro_models(vehicle):
    # independent route: the CasADi model with the gyro at x1 and at x2, combined
    t = np.array([30.0, 90.0])
    b = RateBlend(station_m=25.0, t_s=(0.0, 150.45), weight=(0.3, 0.7))
    lm = linear_models(slice_data(with_rate_blend(vehicle, b), t, loads=False))
    at2 = dataclasses.replace(vehicle, sensors=dataclasses.replace(vehicle.sensors,
                                                                   rate_gyro_m=25.0))
    l1 = linear_models(slice_data(vehicle, t, loads=False))
    l2 = linear_models(slice_data(at2, t, loads=False))
    i = list(lm.output_names).index("q_gyro")
    w = b.weight_at(t)
    want = (1 - w)[:, None] * l1.C[:, i] + w[:, None] * l2.C[:, i]
    np.testing.assert_allclose(lm.C[:, i], want, rtol=1e-9, atol=1e-12,
                               err_msg="q = (1 - w) q_1 + w q_2 (linear in the slopes)")
    j = list(lm.output_names).index("theta_gyro")
    np.testing.assert_allclose(lm.C[:, j], l1.C[:, j], rtol=1e-12, atol=0,
                               err_msg="the attitude gyro is unchanged")


def test_blend_errors_name_the_field(vehicle):
    with pytest.raises(InputError, match="station_m = 500"):
        null_mode_blend(vehicle, 500.0, [1.0, 2.0])
    with pytest.raises(InputError, match="differ from rate_gyro_m"):
        null_mode_blend(vehicle, vehicle.sensors.rate_gyro_m, [1.0, 2.0])
    with pytest.raises(InputError, match="mode = 7"):
        null_mode_blend(vehicle, 25.0, [1.0, 2.0], mode=7)
    with pytest.raises(InputError, match="increasing"):
        null_mode_blend(vehicle, 25.0, [2.0, 1.0])
    with pytest.raises(InputError, match="off the body"):
        with_rate_blend(vehicle, RateBlend(station_m=-3.0, t_s=(0.0,), weight=(0.5,)))


def test_blend_weight_dispersion_rescales_the_weights(vehicle):
    from lvctl.design.templates import Dispersion, with_blend_errors

    t = np.array([20.0, 100.0])
    b = null_mode_blend(vehicle, 25.0, np.linspace(0.0, 150.45, 11))
    sd = slice_data(with_rate_blend(vehicle, b), t, loads=False)
    s1, s2, w = sd.rate_blend_slopes
    np.testing.assert_allclose(w, b.weight_at(t), rtol=1e-15)
    d = Dispersion("w+", blend_weight=1.1).apply(sd)
    np.testing.assert_allclose(d.dphi_rate, (1 - 1.1 * w)[:, None] * s1 + (1.1 * w)[:, None] * s2,
                               rtol=1e-12, err_msg="(1 - k w) s1 + k w s2")
    assert np.all(np.abs(d.dphi_rate[:, 0]) > 1e-3 * np.abs(s1[:, 0])), "mode 1 seen again"
    one = slice_data(vehicle, t, loads=False)
    assert one.rate_blend_slopes is None
    np.testing.assert_array_equal(Dispersion("w+", blend_weight=1.1).apply(one).dphi_rate,
                                  one.dphi_rate)
    cases = with_blend_errors((Dispersion("nominal"), Dispersion("low", bending_freq=0.85)), 0.1)
    assert [c.name for c in cases] == ["nominal", "low", "nominal_w-", "nominal_w+", "low_w-",
                                       "low_w+"]
    assert cases[5].bending_freq == 0.85 and cases[5].blend_weight == pytest.approx(1.1)
    assert with_blend_errors(cases[:2], 0.0) == cases[:2]
    with pytest.raises(InputError, match="blend error = 1.5"):
        with_blend_errors(cases, 1.5)
