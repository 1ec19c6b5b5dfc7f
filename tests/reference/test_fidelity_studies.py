"""Issue 20, item 3: the published numbers lvctl did not show, and why (studies/ *_missing*).

Each test asserts the paper's number at the paper's precision (what it says the deviation
is, and its cause), and lvctl's own number as a regression (1e-4 relative) where the cause
is a modelling difference or absent data.
"""

import numpy as np
import pytest

from studyload import load_study

REG = 1e-4


def test_hopkins_missing_numbers(capsys):
    r = load_study("hopkins_missing_numbers").main()
    out = capsys.readouterr().out
    # H&D "Sensitivity": S5 "only 0.27 percent damped" (two decimals of a percent): the
    # invented [HD] shapes give 0.94 %, outside 0.27 +/- 0.005 %
    assert abs(100 * r.s5_zeta_pc - 0.27) > 0.005, "H&D 0.27 %: not reproduced"
    assert r.s5_zeta_pc == pytest.approx(0.00944429, rel=REG), "lvctl's S5, both loops"
    assert r.s5_zeta_c == pytest.approx(0.00889918, rel=REG), "lvctl's S5, control only"
    assert "S5 (second flexible mode)" in out and "basis: not reproduced [HD]" in out
    # cause: the control shift is the control loop's modal gain (rate-gyro slope x gimbal
    # shape / generalised mass): doubling either shape roughly doubles it (x2.32, x2.15),
    # doubling the mass halves it (first order: exactly 0.5)
    assert r.sensitivity["rot_rate_gyro"] == pytest.approx(2.3221, rel=1e-3)
    assert r.sensitivity["lateral_gimbal"] == pytest.approx(2.1532, rel=1e-3)
    assert r.sensitivity["generalized_mass_kg"] == pytest.approx(0.501, abs=2e-3)
    # the calibration needed (rate-gyro slope x5.32, or gimbal shape x5.63), and the
    # statement it breaks: H&D's baseline "all interaction coefficients 0.03 or less"
    assert r.gyro_factor == pytest.approx(5.31621, rel=REG)
    assert r.gimbal_factor == pytest.approx(5.62894, rel=REG)
    assert r.calibrated_ic_s5 == pytest.approx(-1.1733, rel=1e-3)
    assert abs(r.calibrated_ic_s5) > 0.03, "S5 at 0.27 % breaks H&D's baseline IC <= 0.03"
    assert r.calibrated_half_damping_s5 < 0, "H&D: halved structural damping -> S5 unstable"
    # the 21 % (structural gain x4) and the 20 % (S7 / F1 transition): not comparable on
    # the invented model; lvctl's values pinned
    assert r.gain4_ic["S6"] == pytest.approx(-56.549, rel=1e-3)
    assert r.gain3_max_abs_ic == pytest.approx(2.828, rel=1e-3)
    # at the S7 / F1 exchange: 0.173 with all structural frequencies scaled (H&D's
    # procedure; the size of their 20 %, on an invented model), 0.049 with S7 alone
    assert r.transition_all_max_abs_ic == pytest.approx(0.17302, rel=1e-3)
    assert r.transition_max_abs_ic == pytest.approx(0.04900, rel=1e-3)
    assert out.count("basis: not comparable (invented model, H&D's modal data absent)") == 3


def test_sleeper_missing_numbers(capsys):
    r = load_study("sleeper_missing_numbers").main()
    out = capsys.readouterr().out
    # Sleeper p. 21: "approximately 0.12 cps with 0.35 critical damping" (his gains, the
    # 0.239 Hz lag filter, his engine). At 75 s on lvctl's rigid coefficients: 0.115 Hz
    # (inside 0.12 +/- 0.005) but damping 0.552 (outside 0.35 +/- 0.005)
    f75, z75 = r.rigid_75
    assert abs(f75 - 0.12) <= 0.005 and abs(z75 - 0.35) > 0.005
    assert (f75, z75) == pytest.approx((0.115439, 0.552056), rel=REG), "lvctl's 75-s pair"
    # the cause: mu_alpha. Without it the same loop gives 0.338 (within 0.012 of 0.35);
    # Sleeper's pair needs mu_alpha 0.0173 (x0.088 of lvctl's 0.197) and mu_beta 1.043 (x0.868)
    assert r.rigid_no_aero_75 == pytest.approx((0.136465, 0.337645), rel=REG)
    assert r.needed_mu == pytest.approx((0.0173272, 1.042645), rel=1e-3)
    assert r.lvctl_mu_75 == pytest.approx((0.197448, 1.200681), rel=REG)
    # in geometry: lvctl's centre of pressure is 12.66 m ahead of the centre of mass at 75 s;
    # Sleeper's pair needs 1.11 m (same CN_alpha and inertia)
    assert (r.cp_arm_m, r.cp_arm_needed_m) == pytest.approx((12.6553, 1.11057), rel=1e-3)
    # the drift and the engine inertia change the closed form's damping by < 0.002
    assert abs(r.rigid_plant_75[1] - z75) < 2e-3
    # at 1 s (mu_alpha = 0) the damping is Sleeper's to his digits, the frequency +22 %;
    # no time of 1-149 s has both
    assert abs(r.rigid_liftoff[1] - 0.35) <= 0.005 and abs(r.rigid_liftoff[0] - 0.12) > 0.005
    assert r.rigid_scan_both == 0
    # appendix B generalized mass (108,200 - 416 t slug, phi(0) = 1): lvctl's, at 0.5 %
    # of Sleeper's law it misses everywhere (-34, -32, -17, -13, -47 %)
    dev = r.gm_ours / r.gm_sleeper - 1
    assert np.all(np.abs(dev) > 0.005)
    assert dev == pytest.approx([-0.33773, -0.32423, -0.17323, -0.13000, -0.47443], abs=1e-4)
    # causes: the [EI] uniform scale has no effect (shape invariance, 1e-9); the S-IC/upper
    # EI ratio moves it (x2: +33.7 % at 75 s); fitted at 75 s (x1.540) it leaves -21 % and
    # -41 %: the time law is the shape's, not one stiffness ratio
    assert abs(r.gm_ei_scale_change) < 1e-9
    assert r.gm_sic_ratio_x2 == pytest.approx(0.33710, rel=1e-3)
    assert r.gm_ratio_fit_75 == pytest.approx(1.53962, rel=1e-4)
    assert r.gm_ratio_fit_dev[[0, -1]] == pytest.approx([-0.20624, -0.41456], abs=1e-4)
    # Sleeper's slope 416/884.4 = 0.4704 as the burnt propellant's mean phi^2; lvctl 0.173
    assert r.burnt_phi2 == pytest.approx(0.172775, rel=1e-3)
    assert 416 / 884.4 == pytest.approx(0.470375, rel=1e-6)
    # appendix B gradients at station 120 ft (3 and 4 digits): C_b,1 -2.182e6 against
    # -2.24e6 slug ft (-2.6 %), C_b,3 -1.527e6 against -1.387e6 (+10 %): both outside the
    # printed digits; their ratio (mean phi forward of 120 ft) is 13 % above Sleeper's, so
    # the missing generalized mass is aft of 120 ft: x2.46 of lvctl's there
    assert abs(r.cb1 + 2.24e6) > 0.005e6 and abs(r.cb3 + 1.387e6) > 0.0005e6
    assert (r.cb1, r.cb3) == pytest.approx((-2.182002e6, -1.526715e6), rel=REG)
    assert r.gm_fwd_share == pytest.approx(0.74560, rel=1e-3)
    assert r.gm_aft_needed_factor == pytest.approx(2.4591, rel=1e-3)
    # slosh: uncoupled tables follow sqrt(1.841 a / R) within 1.7 % to 60 s; at max q
    # coupled 0.437 / 0.503 Hz (+9 / +26 % against 0.4); halving both masses: 0.465
    assert r.slosh_formula_max_dev < 0.017
    i_q = int(np.flatnonzero(r.slosh_times == r.t_q)[0])
    assert r.slosh_coupled[i_q] == pytest.approx([0.436961, 0.502920], rel=REG)
    assert r.slosh_half_mass_tq[1] == pytest.approx(0.465187, rel=REG)
    # the free rigid body with the two spring-masses (closed form) gives the same split,
    # 0.439 / 0.507 Hz; the upper at 0.45 needs both uncoupled x0.887 (0.388 Hz)
    assert r.slosh_free_body_tq == pytest.approx([0.439188, 0.507495], rel=REG)
    assert r.slosh_scale_needed == pytest.approx(0.88671, rel=1e-3)
    inside = np.all(np.abs(r.slosh_coupled - 0.4) <= 0.05, axis=1)
    assert list(r.slosh_times[inside]) == [15.0, 30.0, 45.0]
    assert "basis: not reproduced (statement) [tanks, kick]" in out


def test_baron_missing_numbers(capsys):
    r = load_study("baron_missing_numbers").main()
    out = capsys.readouterr().out
    d = r.default
    # the numbers the audit quoted (baron_shear_reversal, T/W 1.5, w1/wp 4.75): theta +0.5 %,
    # alpha +20.4 % at x = 0.5 and +9.5 % at x = 0.3 (regression, printed to 0.1 %)
    assert [round(100 * d[k], 1) for k in ("theta_x05_dev", "alpha_x05_dev", "alpha_x03_dev")] \
        == [0.5, 20.4, 9.5]
    # Baron Fig. 3 (theta-control, "about 20 percent", one figure: 20 +/- 5 %): over T/W
    # 1.2-5 and w1/wp 3, 4.75, 7 lvctl's |deviation| never exceeds 6.0 %: not reproduced
    assert abs(r.theta_max_abs_dev - 0.20) > 0.05
    assert r.theta_max_abs_dev == pytest.approx(0.060103, rel=1e-3)
    # cause: the theta-control load is quasi-static (peak alpha >= 0.98 of alpha_w, elastic
    # share <= 0.17); rho V falls 6.6 %/km, so 20 % needs the peak 2.75 km away, beyond
    # the reversal's 1.52 km half-width
    assert r.theta_alpha_ratio_min > 0.98 and r.theta_max_elastic < 0.17
    assert r.shift_for_20pct_km == pytest.approx(2.7497, rel=1e-3)
    assert r.shift_for_20pct_km > 5_000 * 0.3048 / 1e3
    # with drift relief the bound is k, the rising half's varying/frozen crossing time:
    # 1.05 on every trajectory (a 1.20 needs k >= 1.20); the drift-only model stays below it
    assert r.rise_time_ratio_max == pytest.approx(1.0536, abs=5e-4)
    assert max(r.drift_lag.values()) < r.rise_time_ratio_max < 1.20
    assert r.drift_lag[100.0] == pytest.approx(1.0209, abs=2e-4)
    # closed form: V ~ h^p; p = 1/2 gives k = 1.0385; k = 1.20 needs p = 2.3548 (1e-9: the
    # integral is exact)
    m = load_study("baron_missing_numbers")
    assert m.rise_time_ratio_power_law(0.5) == pytest.approx(
        2 * 35_000**0.5 * (35_000**0.5 - 30_000**0.5) / 5_000, rel=1e-12)
    assert m.rise_time_ratio_power_law(r.power_for_20pct) == pytest.approx(1.20, abs=1e-9)
    assert r.power_for_20pct == pytest.approx(2.354772, abs=1e-5)
    # that is 43 m/s^2 at 35,000 ft on the T/W 1.5 rise (it has 11.8) and 272 at T/W 5 (71)
    assert r.accel_needed[1.5] > 3 * r.default["a35_m_s2"]
    assert r.accel_needed[5.0] > 3 * r.grid[(7.0, 5.0)]["a35_m_s2"]
    # the T/W 5 rise has Baron's "approximately 5,000 lb per sq ft" (Fig. 8 text; one figure)
    assert abs(r.grid[(7.0, 5.0)]["q35_psf"] - 5000.0) <= 500.0
    assert r.grid[(7.0, 5.0)]["q35_psf"] == pytest.approx(4898.0, abs=1.0)
    # alpha-control at Baron's frequency ratios (3, 7): the deviation changes sign with T/W
    # at both stations (phasing), so Fig. 5's trend (almost 20 % -> insignificant at x = 0.3)
    # is not reproduced, and the x = 0.5 / x = 0.3 gap is not a station effect
    assert r.alpha_sign_changes
    assert r.grid[(3.0, 1.2)]["alpha_x03_dev"] == pytest.approx(-0.15316, abs=2e-4)
    assert r.grid[(7.0, 1.2)]["alpha_x03_dev"] == pytest.approx(-0.03283, abs=2e-4)
    assert r.grid[(3.0, 2.5)]["alpha_x03_dev"] == pytest.approx(-0.09066, abs=2e-4)
    assert r.grid[(7.0, 2.5)]["alpha_x03_dev"] == pytest.approx(0.04343, abs=2e-4)
    assert out.count("basis: not reproduced (statement)") == 3
