import math

import control
import numpy as np
import pytest
from scipy.optimize import brentq, minimize_scalar

from lvctl.errors import InputError
from lvctl.filters.named import ryan_rate_gyro_filter, sleeper_lag_filter
from lvctl.filters.prototypes import (
    biquad,
    cascade,
    lag_1,
    lag_2,
    lead_lag,
    low_pass_1,
    low_pass_2,
    notch,
)


def h(tf, f_hz):
    s = 2j * np.pi * np.asarray(f_hz, dtype=float)
    return np.polyval(tf.num[0][0], s) / np.polyval(tf.den[0][0], s)


def gain_db(tf, f):
    return 20 * np.log10(np.abs(h(tf, f)))


def phase_deg(tf, f):
    return np.degrees(np.angle(h(tf, f)))


@pytest.mark.parametrize("phi", [5.0, 30.0, 55.0, -10.0, -45.0, 70.0])
@pytest.mark.parametrize("at_hz", [0.3, 2.0])
def test_lead_lag_extreme_phase_at_frequency(phi, at_hz):
    tf = lead_lag(max_phase_deg=phi, at_hz=at_hz)
    assert abs(phase_deg(tf, at_hz) - phi) < 1e-9, "closed form: phase at at_hz is the spec"
    # the extreme lies at at_hz: numerical search of the phase extremum
    sign = 1.0 if phi > 0 else -1.0
    res = minimize_scalar(lambda lf: -sign * phase_deg(tf, 10**lf), bounds=(math.log10(at_hz) - 1,
                          math.log10(at_hz) + 1), method="bounded", options={"xatol": 1e-10})
    assert abs(10**res.x / at_hz - 1) < 1e-4, "phase extremum found numerically must be at at_hz"
    assert abs(abs(h(tf, 0.0)) - 1) < 1e-12, "unity DC gain"
    assert tf.input_labels == ["u"] and tf.output_labels == ["y"]


@pytest.mark.parametrize("depth_db", [-3.0, -10.0, -30.0])
@pytest.mark.parametrize("f0,width", [(1.2, 0.3), (5.0, 4.0), (2.0, 0.05)])
def test_notch_depth_and_half_depth_width(depth_db, f0, width):
    tf = notch(freq_hz=f0, depth_db=depth_db, width_hz=width)
    assert abs(gain_db(tf, f0) - depth_db) < 1e-9, "gain at centre equals depth"
    target = depth_db / 2
    f1 = brentq(lambda f: gain_db(tf, f) - target, 1e-6 * f0, f0, xtol=1e-14)
    f2 = brentq(lambda f: gain_db(tf, f) - target, f0, 1e3 * f0 + 10 * width, xtol=1e-14)
    assert abs((f2 - f1) - width) < 1e-9 * max(1, width), "width is the half-depth width"
    assert abs(f1 * f2 - f0**2) < 1e-9 * f0**2, "half-depth edges geometric about centre"
    assert abs(gain_db(tf, 1e-6 * f0)) < 1e-6 and abs(gain_db(tf, 1e6 * f0)) < 1e-6


def test_low_pass_and_lag_closed_forms():
    lp = low_pass_1(corner_hz=0.239)
    assert abs(gain_db(lp, 0.239) + 10 * math.log10(2)) < 1e-12
    assert abs(phase_deg(lp, 0.239) + 45) < 1e-9
    sl = sleeper_lag_filter()
    assert np.allclose(sl.den[0][0], [1 / (2 * math.pi * 0.239), 1.0], rtol=1e-15)
    lp2 = low_pass_2(freq_hz=3.0, damping=0.3)
    assert abs(phase_deg(lp2, 3.0) + 90) < 1e-9
    assert abs(abs(h(lp2, 3.0)) - 1 / (2 * 0.3)) < 1e-12
    lg = lag_1(pole_hz=0.5, zero_hz=2.0)
    assert abs(abs(h(lg, 1e7)) - 0.25) < 1e-6, "high-frequency gain pole/zero"
    lg2 = lag_2(pole_hz=1.0, pole_damping=0.5, zero_hz=3.0, zero_damping=0.2)
    assert abs(abs(h(lg2, 1e7)) - 1 / 9) < 1e-6
    bq = biquad(zero_hz=2.0, zero_damping=0.05, pole_hz=2.0, pole_damping=0.5)
    assert abs(abs(h(bq, 2.0)) - 0.1) < 1e-12, "equal frequencies: gain = zeta_z/zeta_p"
    assert abs(abs(h(bq, 0.0)) - 1) < 1e-15


def test_ryan_rate_gyro_filter_natural_frequency():
    b1, b2 = 0.02, 1.0e-3
    tf = ryan_rate_gyro_filter(b1_s=b1, b2_s2=b2)
    fn = 1 / (2 * math.pi * math.sqrt(b2))
    assert abs(phase_deg(tf, fn) + 90) < 1e-9
    assert abs(abs(h(tf, fn)) - 1 / (2 * b1 / (2 * math.sqrt(b2)))) < 1e-9


def test_cascade_equals_control_series():
    parts = [notch(freq_hz=1.5, depth_db=-12, width_hz=0.4), low_pass_2(freq_hz=4, damping=0.6),
             lead_lag(max_phase_deg=-15, at_hz=0.8)]
    c = cascade(*parts, name="f")
    ref = control.series(*parts)
    f = np.geomspace(0.01, 50, 300)
    assert np.allclose(h(c, f), h(ref, f), rtol=1e-12, atol=0)
    assert c.name == "f"


@pytest.mark.parametrize(
    "call",
    [
        lambda: lead_lag(max_phase_deg=0.0, at_hz=1.0),
        lambda: lead_lag(max_phase_deg=95.0, at_hz=1.0),
        lambda: lead_lag(max_phase_deg=20.0, at_hz=-1.0),
        lambda: notch(freq_hz=1.0, depth_db=3.0, width_hz=0.1),
        lambda: notch(freq_hz=1.0, depth_db=-3.0, width_hz=0.0),
        lambda: low_pass_1(corner_hz=float("nan")),
        lambda: lag_1(pole_hz=2.0, zero_hz=1.0),
        lambda: cascade(),
        lambda: low_pass_2(freq_hz="x"),
    ],
)
def test_bad_input_raises_input_error(call):
    with pytest.raises(InputError):
        call()
