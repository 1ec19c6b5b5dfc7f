"""Mori (1999) section 6: bubble frequencies, feed transfer functions, open loop."""

import numpy as np
import pytest

from lvctl.errors import InputError
from lvctl.pogo import (
    Accumulator,
    Engine,
    FeedLine,
    ModalState,
    bubble_frequency_hz,
    feed_response,
    loop_gain,
    mori_open_loop,
    resonant_bubble_frequency,
)

ENGINE = Engine(thrust_coefficient=1.6, throat_area_m2=0.13, c_star_m_s=1720.0,
                combustion_lag_s=0.002)
LOX = FeedLine("lox", 1141.0, 4.0, 0.0026, 6.05e4, 0.049, 30.0, 1.3, 1.1e5, 3e7,
               accumulator=Accumulator(1e3, 1e5, 2e9))
FUEL = FeedLine("fuel", 810.0, 6.0, 0.0172, 4.5e5, 0.031, 9.9, 1.3, 1e5, 3e7)
MODE = ModalState("m", 21.0, 0.02, 30000.0, 1.0, {"lox": 0.6, "fuel": 0.9},
                  {"lox": 1.0, "fuel": 0.8})
MODE2 = ModalState("n", 33.0, 0.015, 1500.0, 0.7, {"lox": -0.2, "fuel": 0.9},
                   {"lox": 0.6, "fuel": 0.7})
S = 2j * np.pi * np.array([0.3, 4.0, 17.5, 21.0, 32.0, 90.0]) + np.array([0, 0, 0, -3, 2, 0])


@pytest.mark.parametrize(
    ("f_hz", "tau_s", "paper"),
    [(22.0, 0.26e-2, 22.5), (32.0, 1.72e-2, 9.85), (17.5, 0.26e-2, 17.7)],
)
def test_resonant_bubble_frequency_table1(f_hz, tau_s, paper):
    # Mori (1999) Table 1 (values printed to 3 significant figures); tau from the text
    ours = resonant_bubble_frequency(f_hz, tau_s)
    assert abs(ours - paper) <= 0.05 + 1e-12, f"eq. 40 gives {ours}, Table 1 {paper}"
    # rounding to the paper's digits reproduces the printed number
    assert float(f"{ours:.3g}") == pytest.approx(paper, abs=1e-12)


def test_fuel_case_is_the_positive_tan_branch():
    # 2 pi f tau = 3.458 lies in (pi, 3 pi/2): tan > 0 (period pi), fbar << f
    x = 2 * np.pi * 32.0 * 1.72e-2
    assert np.pi < x < 1.5 * np.pi
    assert resonant_bubble_frequency(32.0, 1.72e-2) == pytest.approx(
        32.0 * np.sqrt(np.tan(x - np.pi) / x), rel=1e-12)


def test_resonant_bubble_frequency_zeroes_c_and_limits():
    # c(omega) = 1 - (omega/omega_b)^2 tan(omega tau)/(omega tau) vanishes at fbar (eq. 39)
    for f, tau in [(22.0, 0.0026), (32.0, 0.0172), (5.0, 0.01)]:
        fb = resonant_bubble_frequency(f, tau)
        x = 2 * np.pi * f * tau
        assert 1 - (f / fb) ** 2 * np.tan(x) / x == pytest.approx(0.0, abs=1e-12)
    assert resonant_bubble_frequency(10.0, 0.0) == pytest.approx(10.0, rel=1e-15)
    v = resonant_bubble_frequency(np.array([22.0, 17.5]), 0.0026)
    assert v.shape == (2,)
    with pytest.raises(InputError, match="tan"):
        resonant_bubble_frequency(32.0, 0.0026 * 4)  # 2 pi f tau = 2.09: tan < 0
    with pytest.raises(InputError, match="f_hz"):
        resonant_bubble_frequency(-1.0, 0.001)


def test_bubble_frequency_eq37():
    fb = bubble_frequency_hz(LOX.cavitation_compliance_m3_Pa, LOX.inertance_kg_m4)
    assert fb == pytest.approx(LOX.bubble_freq_hz, rel=1e-12)
    with pytest.raises(InputError):
        bubble_frequency_hz(0.0, 1.0)


def test_open_loop_without_propulsion_is_minus_one_minus_2j_zeta():
    # Mori's argument after eq. 30: K_T = 0 -> OL(j omega_i) = -1 - 2 j zeta_i
    s = 1j * MODE.omega_rad_s
    ol = mori_open_loop(s, MODE, [LOX], ENGINE, propulsion_gain=0.0)[0]
    assert abs(ol - (-1 - 2j * MODE.damping)) < 1e-9
    zero_shape = ModalState("z", 21.0, 0.02, 3e4, 0.0, MODE.shape_tank, MODE.shape_pump)
    ol = mori_open_loop(s, zero_shape, [LOX], ENGINE)[0]
    assert abs(ol - (-1 - 2j * MODE.damping)) < 1e-9


def test_open_loop_and_loop_gain_are_the_same_characteristic_equation():
    # 1 - L = s^2 (1 + OL) / (s^2 + 2 zeta w s + w^2) for one mode
    w, z = MODE.omega_rad_s, MODE.damping
    ol = mori_open_loop(S, MODE, [LOX, FUEL], ENGINE)
    lg = loop_gain(S, [MODE], [LOX, FUEL], ENGINE)
    rhs = S**2 * (1 + ol) / (S**2 + 2 * z * w * S + w**2)
    np.testing.assert_allclose(1 - lg, rhs, rtol=1e-9, atol=1e-12)


def _closed_form_single(s, ln, eng, m):
    """Independent elimination of eq. 31-36 for one line (hand derivation)."""
    tau = ln.transit_time_s
    ch, zl = np.cosh(s * tau), ln.inertance_kg_m4 * np.sinh(s * tau) / tau
    ya = 0.0
    if ln.accumulator is not None:
        a = ln.accumulator
        ya = s / (a.inertance_kg_m4 * s**2 + a.resistance_Pa_s_m3 * s + a.stiffness_Pa_m3)
    yb = ln.cavitation_compliance_m3_Pa * s
    zd = ln.discharge_inertance_kg_m4 * s + ln.discharge_resistance_Pa_s_m3
    gc = (1 + eng.combustion_lag_s * s) / eng.combustion_gain(ln)
    num = ln.pump_gain * (ln.density_kg_m3 * ln.tank_height_m * m.shape_tank[ln.name]
                          + zl * ln.area_m2 * m.shape_pump[ln.name] / s)
    den = (ch + zl * (ya + yb)) * (1 + zd * gc) + ln.pump_gain * zl * gc
    return num / den


def test_feed_response_matches_closed_form_single_line():
    for ln in (LOX, FUEL):
        p = feed_response(S, [ln], ENGINE, [MODE])[:, 0]
        np.testing.assert_allclose(p, _closed_form_single(S, ln, ENGINE, MODE), rtol=1e-9)


def test_feed_response_two_lines_matches_scalar_elimination():
    # per line: Q_d = [N u'' - (ch + Zl Y) p_c / a] / [(ch + Zl Y) Z_d / a + Zl];
    # then (1 + tau_c s) p_c = sum K Q_d (eq. 36 summed over the lines)
    p = feed_response(S, [LOX, FUEL], ENGINE, [MODE, MODE2])
    for i, m in enumerate((MODE, MODE2)):
        a_sum, b_sum = 0.0, 0.0
        for ln in (LOX, FUEL):
            tau = ln.transit_time_s
            ch, zl = np.cosh(S * tau), ln.inertance_kg_m4 * np.sinh(S * tau) / tau
            ya = 0.0
            if ln.accumulator is not None:
                a = ln.accumulator
                ya = S / (a.inertance_kg_m4 * S**2 + a.resistance_Pa_s_m3 * S + a.stiffness_Pa_m3)
            cy = ch + zl * (ya + ln.cavitation_compliance_m3_Pa * S)
            zd = ln.discharge_inertance_kg_m4 * S + ln.discharge_resistance_Pa_s_m3
            n = (ln.density_kg_m3 * ln.tank_height_m * m.shape_tank[ln.name]
                 + zl * ln.area_m2 * m.shape_pump[ln.name] / S)
            den = cy * zd / ln.pump_gain + zl
            k = ENGINE.combustion_gain(ln)
            a_sum = a_sum + k * n / den
            b_sum = b_sum + k * (cy / ln.pump_gain) / den
        expect = a_sum / (1 + ENGINE.combustion_lag_s * S + b_sum)
        np.testing.assert_allclose(p[:, i], expect, rtol=1e-9)


def test_simplified_case_is_mori_eq38():
    # no accumulator, R = 0, tau_c = 0: p_c/u'' = a d K / (c K + j w (c L_pd + a L_l T))
    ln = FeedLine("lox", 1141.0, 4.0, 0.0026, 6.05e4, 0.049, 30.0, 1.3, 1.1e5, 0.0)
    eng = Engine(1.6, 0.13, 1720.0, 0.0)
    w = 2 * np.pi * np.array([3.0, 17.5, 22.0, 40.0])
    p = feed_response(1j * w, [ln], eng, [MODE])[:, 0]
    tau, lin, k = ln.transit_time_s, ln.inertance_kg_m4, eng.combustion_gain(ln)
    t = np.tan(w * tau) / (w * tau)
    c = 1 - (w / (2 * np.pi * ln.bubble_freq_hz)) ** 2 * t
    d = ln.density_kg_m3 / np.cos(w * tau) * (
        ln.tank_height_m * MODE.shape_tank["lox"]
        + (lin * ln.area_m2 / ln.density_kg_m3) * MODE.shape_pump["lox"]
        * np.sin(w * tau) / (w * tau))
    expect = ln.pump_gain * d * k / (c * k + 1j * w * (c * ln.discharge_inertance_kg_m4
                                                       + ln.pump_gain * lin * t))
    np.testing.assert_allclose(p, expect, rtol=1e-9)
    # at the resonant bubble frequency (eq. 39) c(w_i) = 0: Re OL(j w_i) = -1 exactly
    fb = resonant_bubble_frequency(MODE.freq_hz, tau)
    ol = mori_open_loop(1j * MODE.omega_rad_s, MODE, [ln.with_bubble_freq(fb)], eng)[0]
    assert ol.real == pytest.approx(-1.0, abs=1e-9)


def test_lumped_is_the_short_line_limit():
    short = FeedLine("lox", 1141.0, 4.0, 1e-5, 6.05e4, 0.049, 30.0, 1.3, 1.1e5, 3e7)
    d = feed_response(S, [short], ENGINE, [MODE])
    lu = feed_response(S, [short], ENGINE, [MODE], lumped=True)
    np.testing.assert_allclose(d, lu, rtol=1e-5)  # error ~ (omega tau)^2 = 3e-5 at 90 Hz
    zero = FeedLine("lox", 1141.0, 4.0, 0.0, 6.05e4, 0.049, 30.0, 1.3, 1.1e5, 3e7)
    np.testing.assert_allclose(feed_response(S, [zero], ENGINE, [MODE]), lu, rtol=1e-5)


def test_feed_response_bad_input():
    with pytest.raises(InputError, match="s = 0"):
        feed_response([0.0], [LOX], ENGINE, [MODE])
    bad = ModalState("b", 20.0, 0.02, 1e4, 1.0, {}, {})
    with pytest.raises(InputError, match="no shape"):
        feed_response([1j], [LOX], ENGINE, [bad])
