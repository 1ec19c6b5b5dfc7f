"""Gain schedules: cvxpy fits against independent least squares, CSV round trip, errors."""

import numpy as np
import pytest
from numpy.polynomial import Chebyshev

from lvctl.autopilot import (
    FitOptions,
    GainSchedule,
    RigidCoefficients,
    design_gains,
    design_schedule,
    fit_gains,
    target_table,
)
from lvctl.errors import InputError


def ascent(n=150):
    """A smooth Saturn-V-like rigid-coefficient history (reconstructed magnitudes)."""
    t = np.linspace(30.0, 140.0, n)
    bump = np.exp(-(((t - 80.0) / 25.0) ** 2))
    return RigidCoefficients(
        t_s=t,
        Z_alpha=0.5 + 4.7 * bump,
        Z_beta=-12.0 - 0.1 * (t - 30.0),
        Z_theta=14.0 + 0.12 * (t - 30.0),
        mu_alpha=0.05 + 0.35 * bump,
        mu_beta=0.45 + 0.003 * (t - 30.0),
        V_m_s=150.0 + 7.0 * (t - 30.0),
        q_Pa=500.0 + 31.5e3 * bump,
        x_cg_m=28.0 + 0.03 * (t - 30.0),
    )


def test_unfitted_schedule_meets_targets_exactly():
    c = ascent()
    s = design_schedule(
        c, omega_c=lambda t: 1.0 + 0.002 * (t - 30), zeta_c=0.6, law="drift-minimum", fit=None
    )
    d = s.deviations()
    assert d["omega_rel"] < 1e-6 and d["zeta"] < 1e-6
    assert abs(d["drift_root_max_rad_s"]) < 1e-8 * 1.2


def test_target_table_rule():
    rule = target_table([30.0, 80.0, 140.0], [1.0, 1.4, 1.0], name="omega_c")
    np.testing.assert_allclose(rule(np.array([0.0, 55.0, 80.0, 200.0])), [1.0, 1.2, 1.4, 1.0])
    c = ascent(20)
    s = design_schedule(c, omega_c=rule, zeta_c=0.6, law="attitude", fit=None)
    np.testing.assert_allclose(s.omega_rad_s, rule(c.t_s), rtol=1e-6)
    with pytest.raises(InputError, match="row 3"):
        target_table([0.0, 1.0, 1.0], [1.0, 1.0, 1.0])


def test_fitted_schedule_is_close_and_smooth():
    c = ascent()
    s = design_schedule(
        c,
        omega_c=1.2,
        zeta_c=0.6,
        law="attitude",
        fit=FitOptions(n_knots=12, monotone={"a1_s": "decreasing"}),
    )
    d = s.deviations()
    assert d["omega_rel"] < 0.02 and d["zeta"] < 0.02, d
    assert np.all(np.diff(s.a1_s) <= 1e-9), "monotone constraint holds"
    assert s.slice_design is not None and np.all(s.g2_s2_per_m == 0)


def test_pwl_fit_equals_independent_least_squares():
    t = np.linspace(0.0, 150.0, 150)
    y = 1.0 + 0.5 * np.sin(t / 20.0)
    w = 1.0 + t / 150.0
    fit = fit_gains(t, {"a0": y}, FitOptions(n_knots=9, weights=w))["a0"]
    knots = np.linspace(0.0, 150.0, 9)
    # hat-function basis built independently with np.interp of unit vectors
    B = np.column_stack([np.interp(t, knots, e) for e in np.eye(9)])
    c, *_ = np.linalg.lstsq(B * np.sqrt(w)[:, None], y * np.sqrt(w), rcond=None)
    np.testing.assert_allclose(fit, B @ c, atol=1e-6)


def test_poly_fit_equals_numpy_chebyshev_fit():
    t = np.linspace(20.0, 150.0, 120)
    y = 0.3 + 0.1 * np.cos(t / 30.0)
    fit = fit_gains(t, {"a1_s": y}, FitOptions(basis="poly", degree=4))["a1_s"]
    ref = Chebyshev.fit(t, y, 4)(t)
    np.testing.assert_allclose(fit, ref, atol=1e-6)


def test_slope_and_curvature_bounds_hold():
    t = np.linspace(0.0, 100.0, 101)
    y = np.where(t < 50, 0.0, 1.0)
    fit = fit_gains(
        t, {"a0": y}, FitOptions(n_knots=21, max_slope={"a0": 0.02}, max_curvature={"a0": 0.002})
    )["a0"]
    assert np.max(np.abs(np.diff(fit) / np.diff(t))) <= 0.02 * (1 + 1e-6)
    with pytest.raises(InputError, match=r"max_slope\['a0'\] = -1.0"):
        fit_gains(t, {"a0": y}, FitOptions(max_slope={"a0": -1.0}))
    with pytest.raises(InputError, match="unknown gain"):
        fit_gains(t, {"a0": y}, FitOptions(max_slope={"g2": 1.0}))


def test_zero_slope_bound_flattens_the_fit():
    # every bound is satisfied by a constant, so the QP is always feasible
    t = np.linspace(0.0, 1.0, 11)
    opt = FitOptions(basis="poly", degree=2, max_slope={"a0": 0.0}, monotone={"a0": "increasing"})
    out = fit_gains(t, {"a0": t}, opt)["a0"]
    assert np.ptp(out) < 1e-6, "zero slope bound flattens the fit"


def _schedule():
    c = ascent(40)
    return design_schedule(
        c,
        omega_c=1.1,
        zeta_c=0.55,
        law="drift-minimum",
        accelerometer_station_m=40.0,
        fit=FitOptions(n_knots=8, monotone={"a1_s": "decreasing"}, max_slope={"a0": 0.05}),
    )


def test_csv_round_trip_is_exact(tmp_path):
    s = _schedule()
    p = s.to_csv(tmp_path / "gains.csv")
    back = GainSchedule.from_csv(p)
    assert back.same_as(s)
    for k in ("t_s", "a0", "a1_s", "g2_s2_per_m", "zeta", "drift_root_rad_s"):
        assert np.array_equal(getattr(back, k), getattr(s, k)), k
    header = [ln for ln in p.read_text().splitlines() if not ln.startswith("#")][0]
    assert header.startswith("time_s,a0,a1_s,g2_s2_per_m,")
    # awkward doubles survive too (within the reader's plausible ranges, CSV_LIMITS)
    odd = GainSchedule(
        t_s=[0.0, 0.1, 1 / 3],
        a0=[-0.0, 1e-300, np.pi],
        a1_s=[5e-324, 1.0, 2.0],
        g2_s2_per_m=[0.1 + 0.2, 0.0, np.nextafter(1e3, 0.0)],  # the largest gain read back
        b0=[0, 0, 0],
        omega_c_rad_s=[1, 1, 1],
        zeta_c=[0.5, 0.5, 0.5],
        omega_rad_s=[1, 1, 1],
        zeta=[0.5, 0.5, 0.5],
        drift_root_rad_s=[0, 0, 0],
        law="custom",
    )
    assert GainSchedule.from_csv(odd.to_csv(tmp_path / "odd.csv")).same_as(odd)


def test_at_interpolates_linearly_and_clamps():
    s = _schedule()
    tm = 0.5 * (s.t_s[3] + s.t_s[4])
    g = s.at([s.t_s[0] - 10.0, s.t_s[3], tm, s.t_s[-1] + 5.0])
    assert g.a0[0] == s.a0[0] and g.a0[3] == s.a0[-1], "clamped at both ends"
    assert g.a0[1] == s.a0[3]
    assert abs(g.g2_s2_per_m[2] - 0.5 * (s.g2_s2_per_m[3] + s.g2_s2_per_m[4])) < 1e-15
    assert g.accelerometer_station_m == 40.0 and g.law == "drift-minimum"


def _write(tmp_path, text):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    return p


def test_malformed_csv_rejected_with_row_and_column(tmp_path):
    head = "# law: attitude\ntime_s,a0,a1_s,g2_s2_per_m\n"
    with pytest.raises(InputError, match=r"line 4: column 'a1_s' has 'abc'"):
        GainSchedule.from_csv(_write(tmp_path, head + "0,1,1,0\n1,1,abc,0\n"))
    with pytest.raises(InputError, match=r"line 5 \(data row 3\): column 'time_s' must increase"):
        GainSchedule.from_csv(_write(tmp_path, head + "0,1,1,0\n2,1,1,0\n1,1,1,0\n"))
    with pytest.raises(InputError, match=r"missing column\(s\) \['g2_s2_per_m'\]"):
        GainSchedule.from_csv(_write(tmp_path, "time_s,a0,a1_s\n0,1,1\n"))
    with pytest.raises(InputError, match=r"line 3: column 'a0' is 'nan'"):
        GainSchedule.from_csv(_write(tmp_path, head + "0,nan,1,0\n"))
    with pytest.raises(InputError, match=r"line 3: 3 cells"):
        GainSchedule.from_csv(_write(tmp_path, head + "0,1,1\n"))
    with pytest.raises(InputError, match=r"zeta_c.*outside"):
        GainSchedule.from_csv(_write(tmp_path, "time_s,a0,a1_s,g2_s2_per_m,zeta_c\n0,1,1,0,1.5\n"))
    with pytest.raises(InputError, match="law: pid"):
        GainSchedule.from_csv(_write(tmp_path, "# law: pid\ntime_s,a0,a1_s,g2_s2_per_m\n0,1,1,0\n"))
    with pytest.raises(InputError, match="accelerometer_station_m: aft"):
        GainSchedule.from_csv(
            _write(
                tmp_path, "# accelerometer_station_m: aft\ntime_s,a0,a1_s,g2_s2_per_m\n0,1,1,0\n"
            )
        )


def test_hand_written_table_reads_and_writes(tmp_path):
    # Sleeper (1966): a0 = 0.501 - 0.002014 t, a1 = 1.039 - 0.00449 t s
    t = np.array([0.0, 75.0, 150.0])
    text = "time_s,a0,a1_s,g2_s2_per_m\n" + "".join(
        f"{x!r},{0.501 - 0.002014 * x!r},{1.039 - 0.00449 * x!r},0\n" for x in t.tolist()
    )
    s = GainSchedule.from_csv(_write(tmp_path, text))
    assert s.law == "custom" and np.all(np.isnan(s.zeta))
    g = s.at(100.0)
    assert abs(g.a0[0] - (0.501 - 0.2014)) < 1e-12, "linear gains are reproduced exactly"
    back = GainSchedule.from_csv(s.to_csv(tmp_path / "again.csv"))
    assert back.same_as(s)


def test_vectorised_design_of_150_slices_matches_per_slice():
    c = ascent()
    g = design_gains(c, omega_c=1.2, zeta_c=0.6, law="load-relief", blend=0.5)
    for i in (0, 74, 149):
        gi = design_gains(c.slice(i), omega_c=1.2, zeta_c=0.6, law="load-relief", blend=0.5)
        assert abs(gi.a1_s[0] - g.a1_s[i]) < 1e-12 * abs(g.a1_s[i])
