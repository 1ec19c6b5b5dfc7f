"""The saturn_v_class flight study (studies/saturn_v_flight.py), with a smaller Monte Carlo.

The study is run once (10 dispersed runs instead of 100, margins at 72 s only) and its
numbers are held: the nominal flight's burnout against the program (the issue's
requirement, 0.5 % and 0.2 deg), the frozen time-domain margins against the sign-off's
(the library's 0.3 dB / 5 %), and the cross-check of the nonlinear flight against the
linear loads simulation, the air-relative wind angle recomputed here from the
trajectory and the mean wind. The other numbers are regressions at the study's printed
precision: lvctl's own results (no paper number), pinned so that a change of the flight
model, the software or the draws shows.
"""

from __future__ import annotations

import contextlib
import io
import math

import numpy as np
import pytest
from studyload import load_study


@pytest.fixture(scope="module")
def flight():
    study = load_study("saturn_v_flight")
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        out = study.main(n_runs=10, td_times=(72.0,))
    return study, out, buf.getvalue()


def test_nominal_flight_reaches_the_programs_burnout(flight):
    _, out, text = flight
    nd = out["nominal"]
    assert not nd["lost"]
    # the requirement: the closed-loop nonlinear flight of the nominal vehicle in
    # its design wind ends within 0.5 % and 0.2 deg of the trajectory it was programmed for
    assert abs(nd["altitude_pct"]) <= 0.5
    assert abs(nd["speed_pct"]) <= 0.5
    assert abs(nd["gamma_deg"]) <= 0.2
    # regressions at the printed precision (3 decimals; the optimiser's tolerance moves
    # them by far less)
    assert nd["altitude_pct"] == pytest.approx(-0.0004, abs=0.002)  # printed -0.000
    assert nd["speed_pct"] == pytest.approx(-0.041, abs=0.002)
    assert nd["gamma_deg"] == pytest.approx(-0.026, abs=0.002)
    assert text.count("requirement |dev|") == 3 and "NOT met" not in text
    # the target is the program's own trajectory at the end of the flight
    pitch = out["plan"].pitch
    assert nd["target"]["altitude_m"] == pytest.approx(
        np.interp(nd["t_end_s"], pitch.t_s, pitch.altitude_m), rel=1e-12)


def test_monte_carlo(flight):
    _, out, _ = flight
    mc = out["mc"]
    f = mc.flights
    assert f.n == 11 and not mc.failed.any() and not np.isfinite(f.lost_at_s).any()
    tab = mc.runs_table()
    # run 0 is the nominal vehicle in the design wind: nothing drawn, the (a) flight
    assert tab["mass_factor"][0] == 1.0 and tab["thrust_factor"][0] == 1.0
    assert tab["burnout_altitude_m"][0] == pytest.approx(out["nominal"]["altitude_m"], rel=0)
    # every run saturates the gimbal rate (5 deg/s) at the kick: the pitch program's
    # rate step; never the position limit
    np.testing.assert_allclose(tab["max_gimbal_rate_deg_s"], 5.0, atol=1e-4)
    assert np.all(tab["time_on_position_limit_s"] == 0)
    # lvctl's percentiles (0.135, 5, 50, 95, 99.865) over these 11 runs, at the study's
    # printed precision (regressions: no paper number)
    p = out["percentiles"]
    np.testing.assert_allclose(p["max_q_alpha_Pa_rad"], [232, 586, 1302, 1876, 1883], atol=1.0)
    # (the servo's rate state no longer winds up past the limit at the kick: the gimbal
    # turns back sooner, a sharper transient; before: 1.755 ... 1.931 deg, 10.55 ... 14.86)
    np.testing.assert_allclose(p["max_gimbal_deg"], [1.759, 1.771, 1.826, 1.904, 1.914],
                               atol=1e-3)
    np.testing.assert_allclose(p["max_M_sta120_Nm"], [12.18, 12.25, 13.20, 14.53, 14.86],
                               atol=0.01)
    np.testing.assert_allclose(p["burnout_altitude_m"], [68.38, 69.74, 72.31, 75.28, 75.72],
                               atol=0.01)
    # the burnout altitude follows the thrust draw (no guidance in the atmosphere)
    assert out["correlation"]["thrust_factor"] > 0.8
    # the design's drift guidance (0.05 rad/s) flies from the first slice after max q
    # below 2000 Pa; the drift it meets is measured from the program's trajectory
    plan = out["plan"]
    assert plan.guidance.omega_rad_s == 0.05 and plan.guidance_start_s == pytest.approx(126.0)
    g = out["guidance"]
    assert 0 <= g["at_limit"] <= f.n and g["max_drift_m"] > 100.0
    # faded in over 1/omega (no step at the engagement), it adds no load peak: the runs'
    # bending moments after it stay well below those before (the kick, max q)
    assert g["median_after_MNm"] < 0.5 * g["median_before_MNm"]


def test_frozen_td_margins_equal_the_signoffs(flight):
    _, out, _ = flight
    (r,) = out["td"].rows
    assert r.t_s == 72.0
    # the library's claim (lvctl.flight.margins): within 0.3 dB and 5 % of the delay margin
    assert abs(r.gm_td_low_db - r.gm_fd_low_db) <= 0.3
    assert abs(r.gm_td_high_db - r.gm_fd_high_db) <= 0.3
    assert abs(r.delay_td_s / r.delay_fd_s - 1) <= 0.05
    # regressions of the sign-off's margins at 72 s (2 decimals as printed)
    assert r.gm_fd_low_db == pytest.approx(-9.70, abs=0.005)
    assert r.gm_fd_high_db == pytest.approx(11.15, abs=0.005)
    assert 1e3 * r.delay_fd_s == pytest.approx(181.87, abs=0.05)
    # Baron's criterion: the rigid low crossing (~28 s period) is not short against the
    # change of mu_alpha, mu_beta; the ~1 Hz crossings are
    ch = out["coefficient_change"]
    assert ch[(72.0, "low")] > 0.1
    assert ch[(72.0, "high")] < 0.05 and ch[(72.0, "delay")] < 0.05


def test_cross_check_against_the_linear_loads(flight):
    study, out, _ = flight
    ck = out["check"]
    plan = out["plan"]
    assert ck["lost"] == [False, False]
    nl_m, t_m = ck["nl_M"]
    nl_a, _ = ck["nl_alpha"]
    (air_m, _), (air_a, _) = ck["lin"]["air"]
    (gr_m, _), (gr_a, _) = ck["lin"]["ground"]
    # the nonlinear flight and the linear loads with the air-relative wind angle agree
    # within 2 % (the study prints -0.1 % and +0.9 %)
    assert air_m / nl_m - 1 == pytest.approx(0.0, abs=0.02)
    assert air_a / nl_a - 1 == pytest.approx(0.0, abs=0.02)
    # the air-relative factor recomputed here from the nominal trajectory and the mean
    nom = plan.vehicle.nominal
    V = np.interp(t_m, nom.t_s, nom.speed_m_s)
    g = np.interp(t_m, nom.t_s, nom.gamma_rad)
    h = np.interp(t_m, nom.t_s, nom.altitude_m)
    w = np.interp(h, *plan.pitch.design_wind)

    def angle(wind):  # flight-path angle of the air-relative velocity
        return math.atan2(V * math.sin(g), V * math.cos(g) + wind)

    exact = (angle(w) - angle(w + 1.0)) / (math.sin(g) / V)  # per m/s, over lvctl's
    assert ck["factor_at_peak"] == pytest.approx(exact, rel=2e-3)
    # calm air's gain w sin(gamma)/V about this mean wind (lvctl.loads before the fix the
    # study found) is off by that factor (about -11 %)
    for gr, air in ((gr_m, air_m), (gr_a, air_a)):
        assert gr / air == pytest.approx(1 / ck["factor_at_peak"], rel=0.02)
    # regressions (4 digits as printed)
    assert nl_m / 1e6 == pytest.approx(4.0591, abs=5e-4)
    assert math.degrees(nl_a) == pytest.approx(1.3627, abs=5e-4)
    assert study.BUMP_M_S == 10.0
