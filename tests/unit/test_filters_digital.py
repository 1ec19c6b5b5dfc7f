import math

import control
import numpy as np
import pytest

from lvctl.errors import InputError
from lvctl.filters.accuracy import digital_accuracy
from lvctl.filters.digital import (
    bilinear,
    difference_equation,
    realise,
    run_difference_equation,
    run_second_order_sections,
    second_order_sections,
)
from lvctl.filters.prototypes import cascade, lead_lag, low_pass_1, low_pass_2, notch

DT = 0.025  # H-I control period, Mori (1999) section 5

FILTERS = {
    "lead": lead_lag(max_phase_deg=40, at_hz=2.0),
    "notch": notch(freq_hz=3.0, depth_db=-20, width_hz=1.0),
    "lp2": low_pass_2(freq_hz=4.0, damping=0.5),
    "cascade": cascade(notch(freq_hz=2.5, depth_db=-15, width_hz=0.8),
                       low_pass_2(freq_hz=5.0, damping=0.4),
                       lead_lag(max_phase_deg=-20, at_hz=1.0)),
}


def hd(tf, f):
    z = np.exp(2j * np.pi * np.asarray(f) * tf.dt)
    return np.polyval(tf.num[0][0], z) / np.polyval(tf.den[0][0], z)


def hc(tf, f):
    s = 2j * np.pi * np.asarray(f)
    return np.polyval(tf.num[0][0], s) / np.polyval(tf.den[0][0], s)


@pytest.mark.parametrize("key", list(FILTERS))
@pytest.mark.parametrize("prewarp_hz", [None, 1.2, 3.0, 15.0])
def test_bilinear_equals_control_tustin(key, prewarp_hz):
    f = FILTERS[key]
    d = bilinear(f, DT, prewarp_hz=prewarp_hz)
    pw = None if prewarp_hz is None else 2 * math.pi * prewarp_hz
    ref = control.c2d(f, DT, "tustin", prewarp_frequency=pw)
    assert d.dt == DT
    for a, b in ((d.num[0][0], ref.num[0][0]), (d.den[0][0], ref.den[0][0])):
        assert np.max(np.abs(np.asarray(a) - np.asarray(b))) < 1e-10, "coefficients equal control's"
    # responses: control goes tf -> ss -> tf through scipy and loses ~1e-10 relative near
    # Nyquist where a 6th-order response is tiny; below 15 Hz both agree to 1e-10
    fr = np.geomspace(0.01, 15.0, 400)
    assert np.allclose(hd(d, fr), hd(ref, fr), rtol=1e-10, atol=0)


@pytest.mark.parametrize("key", list(FILTERS))
@pytest.mark.parametrize("prewarp_hz", [None, 3.0])
def test_bilinear_equals_continuous_at_warped_frequency(key, prewarp_hz):
    # independent closed form: D(exp(jwT)) = F(j k tan(wT/2)), k = 2/T or w_p/tan(w_p T/2)
    f = FILTERS[key]
    d = bilinear(f, DT, prewarp_hz=prewarp_hz)
    k = 2 / DT if prewarp_hz is None else 2 * np.pi * prewarp_hz / np.tan(np.pi * prewarp_hz * DT)
    fr = np.geomspace(0.01, 19.9, 500)
    ref = hc(f, k * np.tan(np.pi * fr * DT) / (2 * np.pi))
    assert np.allclose(hd(d, fr), ref, rtol=1e-11, atol=0), "up to Nyquist"


@pytest.mark.parametrize("key", list(FILTERS))
@pytest.mark.parametrize("prewarp_hz", [0.7, 3.0, 12.0])
def test_prewarped_matches_continuous_at_prewarp(key, prewarp_hz):
    f = FILTERS[key]
    d = bilinear(f, DT, prewarp_hz=prewarp_hz)
    r = hd(d, prewarp_hz) / hc(f, prewarp_hz)
    assert abs(20 * np.log10(abs(r))) < 1e-9 and abs(np.degrees(np.angle(r))) < 1e-9


def test_bilinear_mimo_statespace_entrywise():
    tf = control.tf([[[1.0], [2.0, 1.0]]], [[[1.0, 3.0], [1.0, 1.0, 4.0]]])
    ss = control.append(control.ss(tf[0, 0]), control.ss(tf[0, 1]))
    ss = control.ss(ss.A, ss.B, ss.C.sum(axis=0, keepdims=True), ss.D.sum(axis=0, keepdims=True))
    d = bilinear(ss, 0.01, prewarp_hz=2.0)
    assert (d.noutputs, d.ninputs) == (1, 2)
    fr = np.geomspace(0.1, 40, 50)
    for i in range(2):
        ref = control.c2d(tf[0, i], 0.01, "tustin", prewarp_frequency=2 * math.pi * 2.0)
        assert np.allclose(d[0, i](np.exp(2j * np.pi * fr * 0.01)),
                           ref(np.exp(2j * np.pi * fr * 0.01)), rtol=1e-9, atol=0)


def test_bilinear_rejects_bad_input():
    with pytest.raises(InputError):
        bilinear(FILTERS["lead"], 0.0)
    with pytest.raises(InputError):
        bilinear(FILTERS["lead"], DT, prewarp_hz=25.0)  # above Nyquist (20 Hz)
    with pytest.raises(InputError):
        bilinear(control.c2d(FILTERS["lead"], DT), DT)
    with pytest.raises(InputError):
        bilinear(control.tf([1.0, 0.0, 0.0], [1.0, 1.0]), DT)


@pytest.mark.parametrize("key", list(FILTERS))
def test_difference_equation_reproduces_control_response(key):
    d = bilinear(FILTERS[key], DT, prewarp_hz=2.0)
    rng = np.random.default_rng(1)
    u = rng.standard_normal(300)
    t = np.arange(u.size) * DT
    ref = control.forced_response(d, T=t, U=u).outputs
    de = difference_equation(d)
    assert de.a[0] == 1.0 and de.b.size == de.a.size
    y = run_difference_equation(de, u)
    assert np.max(np.abs(y - ref)) < 1e-10 * max(1.0, np.max(np.abs(ref)))
    ss = realise(d)
    y_ss = control.forced_response(ss, T=t, U=u).outputs
    assert np.max(np.abs(y_ss - ref)) < 1e-10 * max(1.0, np.max(np.abs(ref)))
    assert ss.dt == DT and ss.input_labels == d.input_labels
    y_sos = run_second_order_sections(second_order_sections(d), u)
    assert np.max(np.abs(y_sos - ref)) < 1e-9 * max(1.0, np.max(np.abs(ref)))


def test_accuracy_first_order_closed_form():
    # digital response at w equals the continuous one at the warped wa = (2/T) tan(wT/2)
    fc = 3.0
    f = low_pass_1(corner_hz=fc)
    acc = digital_accuracy(f, DT)
    wa = (2 / DT) * np.tan(np.pi * acc.freq_hz * DT)
    wc = 2 * np.pi * fc
    ref = (1 + 1j * 2 * np.pi * acc.freq_hz / wc) / (1 + 1j * wa / wc)
    assert np.allclose(acc.gain_error_db, 20 * np.log10(np.abs(ref)), atol=1e-9)
    assert np.allclose(acc.phase_error_deg, np.degrees(np.angle(ref)), atol=1e-9)
    ok = (np.abs(acc.gain_error_db) <= 1) & (np.abs(acc.phase_error_deg) <= 5)
    inside = acc.freq_hz <= acc.band_hz
    assert ok[inside].all() and not ok[np.argmax(~inside)], "band ends at the first violation"
    assert acc.mori_limit_hz == pytest.approx(5.0, rel=1e-12)  # 1/(8T), Mori: 5 Hz at 25 ms
