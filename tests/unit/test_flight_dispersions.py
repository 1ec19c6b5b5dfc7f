"""Dispersion files, seeded dispersed runs and the winds of each run (lvctl.flight)."""

import dataclasses
import math
import re
import shutil

import numpy as np
import pytest
from scipy import stats

from lvctl.errors import InputError
from lvctl.flight.dispersions import (
    FACTORS,
    Distribution,
    draw_runs,
    example_dispersions_path,
    read_dispersions,
)
from lvctl.flight.winds import run_winds

HEAD = 'format = "lvctl-dispersions"\nversion = 1\n'


@pytest.fixture(scope="module")
def plan():
    from lvctl.autopilot import Gains
    from lvctl.flight import flight_plan, pitch_plan_from_nominal
    from lvctl.vehicle import load_vehicle

    v = load_vehicle("saturn_v_class")
    return flight_plan(v, pitch_plan_from_nominal(v),
                       Gains(a0=1.0, a1_s=0.5, g2_s2_per_m=0.0, b0=0.0), compile=False,
                       t_end_s=20.0, coefficient_step_s=5.0)


def _write(tmp_path, body: str, name: str = "d.toml"):
    p = tmp_path / name
    p.write_text(HEAD + body)
    return p


def _spec(tmp_path, body: str):
    return read_dispersions(_write(tmp_path, body))


# ------------------------------------------------------------------ the file
def test_bundled_example_reads_and_disperses_every_quantity():
    s = read_dispersions(example_dispersions_path())
    assert set(s.factors) == set(FACTORS)
    assert s.clip_sigma == 3.0
    assert all(d.clip_sigma == 3.0 for d in s.factors.values())
    assert set(s.offsets) == {"x_cg_length_fraction", "x_cp_length_fraction",
                              "thrust_misalignment_rad", "roll_misalignment_rad"}
    assert s.failures == ()
    assert s.failure_legend() == "0 none"


def test_entry_clip_overrides_the_file_and_uniform_is_never_clipped(tmp_path):
    s = _spec(tmp_path, "clip_sigma = 3\n[factors]\n"
                        'mass = { kind = "normal", sigma = 0.01, clip_sigma = 2 }\n'
                        'thrust = { kind = "normal", sigma = 0.01 }\n'
                        'isp = { kind = "uniform", half_width = 0.01 }\n')
    assert s.factors["mass"].clip_sigma == 2.0
    assert s.factors["thrust"].clip_sigma == 3.0
    assert s.factors["isp"].clip_sigma is None


_BAD = [
    # (body, field named, value named)
    ('[factors]\nmasss = { kind = "normal", sigma = 0.01 }\n', "factors.masss", "did you mean"),
    ("colour = 1\n", "colour", "1"),
    ('[factors]\nmass = { kind = "gauss", sigma = 0.01 }\n', "factors.mass.kind", "'gauss'"),
    ('[factors]\nmass = { kind = "normal", sigma = -0.01 }\n', "factors.mass.sigma", "-0.01"),
    ('[factors]\nmass = { kind = "normal", sigma = nan }\n', "factors.mass.sigma", "nan"),
    ('[factors]\nmass = { kind = "normal", sigma = "2 %" }\n', "factors.mass.sigma", "'2 %'"),
    ('[factors]\nmass = { kind = "normal", sigma = true }\n', "factors.mass.sigma", "True"),
    ('[factors]\nmass = { kind = "normal", sigma = 0.6, clip_sigma = 1 }\n',
     "factors.mass.sigma", "0.6"),
    ('[factors]\nmass = { kind = "normal", sigma = 5.0 }\n', "factors.mass.sigma", "5.0"),
    ('[factors]\nmass = { kind = "normal", sigma = 0.2 }\n', "factors.mass.sigma", "0.2"),
    ('[factors]\nmass = { kind = "normal", sigma = 0.4, clip_sigma = 3 }\n',
     "factors.mass.sigma", "0.4"),
    ('[factors]\nmass = { kind = "normal" }\n', "factors.mass.sigma", "None"),
    ('[factors]\nmass = { kind = "uniform", sigma = 0.1 }\n', "factors.mass.sigma", "0.1"),
    ('[factors]\nmass = { kind = "uniform", half_width = 0.1, clip_sigma = 3 }\n',
     "factors.mass.clip_sigma", "3"),
    ("[factors]\nmass = 0.01\n", "factors.mass", "0.01"),
    ("clip_sigma = 0.5\n", "clip_sigma", "0.5"),
    ('[offsets]\nthrust_misalignment_rad = { kind = "normal", sigma = 0.25 }\n',
     "offsets.thrust_misalignment_rad.sigma", "degrees"),
    ('[offsets]\nx_cg_m = { kind = "normal", sigma = 0.1 }\n'
     'x_cg_length_fraction = { kind = "normal", sigma = 0.001 }\n', "offsets", "not both"),
    ('[sensor_bias]\ntheta_gyro_rad = { kind = "normal", sigma = 0.5 }\n',
     "sensor_bias.theta_gyro_rad.sigma", "0.5"),
    ("[sensor_noise]\nq_gyro_rad_s = -1e-4\n", "sensor_noise.q_gyro_rad_s", "-0.0001"),
    ("[sensor_noise]\nq_gyro_deg_s = 1e-4\n", "sensor_noise.q_gyro_deg_s", "0.0001"),
    ('[[failure]]\nkind = "meteor"\nprobability = 0.1\n', "failure[0].kind", "'meteor'"),
    ('[[failure]]\nkind = "actuator_stuck"\nt_s = 10.0\nprobability = 1.5\n',
     "failure[0].probability", "1.5"),
    ('[[failure]]\nkind = "actuator_stuck"\nt_s = 10.0\nprobability = 0.1\nruns = "all"\n',
     "failure[0] (actuator_stuck)", "runs"),
    ('[[failure]]\nkind = "actuator_stuck"\nt_s = 10.0\nruns = "half"\n',
     "failure[0].runs", "'half'"),
    ('[[failure]]\nkind = "actuator_stuck"\nprobability = 0.1\n', "failure[0]", "needs t_s"),
    ('[[failure]]\nkind = "actuator_stuck"\nt_s = [30.0, 10.0]\nprobability = 0.1\n',
     "failure[0].t_s", "[30.0, 10.0]"),
    ('[[failure]]\nkind = "actuator_slow"\nprobability = 0.1\n', "failure[0]",
     "rate_limit_factor"),
    ('[[failure]]\nkind = "actuator_slow"\nrate_limit_factor = 2.0\nprobability = 0.1\n',
     "failure[0].rate_limit_factor", "2.0"),
    ('[[failure]]\nkind = "actuator_slow"\nt_s = 3.0\nrate_limit_factor = 0.5\n'
     'probability = 0.1\n', "failure[0].t_s", "3.0"),
    ('[[failure]]\nkind = "engine_out"\nt_s = 10.0\ncontrol_loss = 0.2\nprobability = 0.1\n',
     "failure[0]", "thrust_loss"),
    ('[[failure]]\nkind = "engine_out"\nt_s = 10.0\nthrust_loss = 1.0\ncontrol_loss = 0.2\n'
     'probability = 0.1\n', "failure[0].thrust_loss", "1.0"),
    ('[[failure]]\nkind = "engine_out"\nt_s = 10.0\nthrust_loss = 0.2\ncontrol_loss = 0.2\n'
     'engines = 1\nprobability = 0.1\n', "failure[0].engines", "1"),
    ('[[failure]]\nkind = "actuator_stuck"\nt_s = 1.0\nprobability = 0.7\n'
     '[[failure]]\nkind = "actuator_slow"\nrate_limit_factor = 0.5\nprobability = 0.4\n',
     "failure[*].probability", "1.1"),
]


@pytest.mark.parametrize("body, field, value", _BAD)
def test_bad_input_names_file_field_and_value(tmp_path, body, field, value):
    p = _write(tmp_path, body)
    with pytest.raises(InputError) as err:
        read_dispersions(p)
    msg = str(err.value)
    assert msg.startswith(str(p) + ": "), msg
    assert field in msg, msg
    assert value in msg, msg


@pytest.mark.parametrize("text, field, value", [
    ('format = "lvctl-filter"\nversion = 1\n', "format", "'lvctl-filter'"),
    ('format = "lvctl-dispersions"\nversion = 2\n', "version", "2"),
    ('format = "lvctl-dispersions"\nversion = true\n', "version", "True"),
    ('format = "lvctl-dispersions"\nversion = 1\n[factors\n', "TOML syntax error", "line"),
])
def test_bad_header_names_file_field_and_value(tmp_path, text, field, value):
    p = tmp_path / "h.toml"
    p.write_text(text)
    with pytest.raises(InputError) as err:
        read_dispersions(p)
    msg = str(err.value)
    assert msg.startswith(str(p) + ": ") and field in msg and value in msg, msg


def test_every_problem_of_a_file_is_reported_at_once(tmp_path):
    p = _write(tmp_path, '[factors]\nmass = { kind = "normal", sigma = -1 }\n'
                         'thrust = { kind = "normal", sigma = nan }\n')
    with pytest.raises(InputError) as err:
        read_dispersions(p)
    lines = str(err.value).splitlines()
    assert len(lines) == 2 and all(x.startswith(str(p)) for x in lines)


def test_missing_file_names_it(tmp_path):
    with pytest.raises(InputError, match=re.escape(str(tmp_path / "none.toml"))):
        read_dispersions(tmp_path / "none.toml")


# ----------------------------------------------------------------- the draws
# 20000 draws: the sample mean has a standard error s / sqrt(N) = s / 141 (s the standard
# deviation) and the sample standard deviation s sqrt((kurtosis - 1) / (4 N)): s / 200 for a
# normal (kurtosis 3; a truncated normal has less, the bound is conservative), s / 316 for
# a uniform (kurtosis 1.8). The tolerances are 5 standard errors (a false failure with
# probability below 1e-6; the draws are seeded anyway).
N_STAT = 20000


@pytest.mark.parametrize("dist, std", [
    (Distribution("normal", 0.02), 0.02),
    (Distribution("normal", 0.02, clip_sigma=3.0), 0.02 * stats.truncnorm(-3, 3).std()),
    (Distribution("normal", 0.02, clip_sigma=1.5), 0.02 * stats.truncnorm(-1.5, 1.5).std()),
    (Distribution("uniform", 0.05), 0.05 / math.sqrt(3)),
])
def test_sample_statistics_match_the_distribution(dist, std):
    x = dist.sample(np.random.default_rng(7), N_STAT)
    se = std / math.sqrt(N_STAT)
    assert abs(x.mean()) < 5 * se
    kurtosis = 3.0 if dist.kind == "normal" else 1.8
    se_std = std * math.sqrt((kurtosis - 1.0) / (4 * N_STAT))
    assert abs(x.std(ddof=1) - std) < 5 * se_std
    assert np.all(np.abs(x) <= dist.bound)


def test_clip_truncates_without_piling_up_at_the_bound():
    d = Distribution("normal", 0.1, clip_sigma=2.0)
    x = d.sample(np.random.default_rng(1), N_STAT)
    assert np.max(np.abs(x)) <= 0.2
    assert np.max(np.abs(x)) > 0.19  # the tail up to the bound is drawn
    assert np.sum(np.abs(x) > 0.2 - 1e-12) == 0  # no atom at the bound (not a np.clip)
    # the share beyond 1 sigma is that of the truncated normal
    share = np.mean(np.abs(x) > 0.1)
    expect = 2 * (stats.norm.cdf(2) - stats.norm.cdf(1)) / (1 - 2 * stats.norm.cdf(-2))
    assert abs(share - expect) < 5 * math.sqrt(expect * (1 - expect) / N_STAT)


def test_seeded_draws_are_byte_identical_and_run_zero_is_nominal(plan):
    s = read_dispersions(example_dispersions_path())
    r1, d1 = draw_runs(s, plan, 64, seed=11)
    r2, d2 = draw_runs(s, plan, 64, seed=11)
    assert list(d1) == list(d2)
    for k in d1:
        assert d1[k].tobytes() == d2[k].tobytes(), k
    for f in dataclasses.fields(r1):
        a, b = getattr(r1, f.name), getattr(r2, f.name)
        if isinstance(a, np.ndarray):
            assert a.tobytes() == b.tobytes(), f.name
        else:
            assert a == b, f.name
    _, d3 = draw_runs(s, plan, 64, seed=12)
    assert d3["mass_factor"].tobytes() != d1["mass_factor"].tobytes()
    # run 0: the nominal vehicle
    for k, v in d1.items():
        if k.endswith("_factor"):
            assert v[0] == 1.0, k
        elif k.endswith("_t_s"):
            assert v[0] == -1.0, k
        else:
            assert v[0] == 0.0, k
    assert np.all(r1.p_scale[:, 0] == 1.0) and np.all(r1.p_offset[:, 0] == 0.0)
    assert np.all(r1.sensor_noise[:, 0] == 0.0) and np.all(r1.sensor_noise[1, 1:] == 2e-4)
    assert all(v.shape == (64,) for v in d1.values())


def test_run_i_draws_the_same_whatever_the_number_of_runs(plan):
    s = read_dispersions(example_dispersions_path())
    _, small = draw_runs(s, plan, 10, seed=5)
    _, big = draw_runs(s, plan, 300, seed=5)
    for k in small:
        np.testing.assert_array_equal(small[k], big[k][:10], err_msg=k)


def test_a_quantity_draws_the_same_when_another_is_added(plan, tmp_path):
    one = _spec(tmp_path, '[factors]\nmass = { kind = "normal", sigma = 0.01 }\n')
    two = read_dispersions(_write(tmp_path, '[factors]\nmass = { kind = "normal", sigma = 0.01 }'
                                            '\nthrust = { kind = "normal", sigma = 0.01 }\n',
                                  "two.toml"))
    _, a = draw_runs(one, plan, 50, seed=2)
    _, b = draw_runs(two, plan, 50, seed=2)
    np.testing.assert_array_equal(a["mass_factor"], b["mass_factor"])
    assert np.all(a["thrust_factor"] == 1.0) and np.std(b["thrust_factor"]) > 0


def test_draws_are_applied_to_the_plan_rows(plan, tmp_path):
    s = _spec(tmp_path, "clip_sigma = 3\n[factors]\n" + "".join(
        f'{k} = {{ kind = "normal", sigma = 0.05 }}\n' for k in FACTORS)
        + '[offsets]\nx_cg_m = { kind = "normal", sigma = 0.2 }\n'
          'x_cp_length_fraction = { kind = "uniform", half_width = 0.02 }\n'
          'thrust_misalignment_rad = { kind = "normal", sigma = 0.001 }\n'
          '[sensor_bias]\na_acc_m_s2 = { kind = "normal", sigma = 0.02 }\n')
    n = 40
    runs, d = draw_runs(s, plan, n, seed=3)
    idx = plan.index
    assert runs.n == n and runs.p_scale.shape == (plan.P.shape[0], n)
    assert idx["w"].stop - idx["w"].start >= 1 and idx["sw"].stop > idx["sw"].start

    def rows(name):
        return runs.p_scale[idx[name]], runs.p_offset[idx[name]]

    for name, col in (("w", "mode_freq"), ("zt", "mode_damping"), ("dpt", "mode_slope"),
                      ("dpr", "mode_slope"), ("dpa", "mode_slope"), ("sw", "slosh_freq"),
                      ("sz", "slosh_damping"), ("Kr", "actuator_bandwidth"),
                      ("we", "actuator_bandwidth")):
        sc, of = rows(name)
        np.testing.assert_array_equal(sc, np.broadcast_to(d[f"{col}_factor"], sc.shape))
        assert np.all(of == 0.0)
    np.testing.assert_allclose(rows("I")[0][0], d["mass_factor"] * d["inertia_factor"])
    m0 = plan.vehicle.liftoff_mass_kg
    np.testing.assert_allclose(rows("m")[1][0], (d["mass_factor"] - 1) * m0)
    np.testing.assert_array_equal(runs.mass_scale, d["mass_factor"])
    np.testing.assert_array_equal(runs.thrust_scale, d["thrust_factor"])
    np.testing.assert_array_equal(runs.isp_scale, d["isp_factor"])
    np.testing.assert_array_equal(runs.cn_scale, d["cn_alpha_factor"])
    np.testing.assert_array_equal(rows("xcg")[1][0], d["x_cg_offset_m"])
    np.testing.assert_array_equal(rows("sxr")[1], -np.broadcast_to(d["x_cg_offset_m"],
                                                                    rows("sxr")[1].shape))
    np.testing.assert_array_equal(rows("xcp")[1][0], d["x_cp_offset_m"])
    L = plan.vehicle.geometry.length_m
    assert np.max(np.abs(d["x_cp_offset_m"])) <= 0.02 * L and np.std(d["x_cp_offset_m"]) > 0
    np.testing.assert_array_equal(runs.misalign_rad, d["thrust_misalignment_rad"])
    np.testing.assert_array_equal(runs.sensor_bias[2], d["a_acc_bias_m_s2"])
    assert np.all(runs.sensor_bias[[0, 1, 3]] == 0.0)
    # rows that the flight recomputes or that hold ratios are left alone
    for name in ("V", "ax", "Na", "Tc", "Qa", "LA", "xg", "xa"):
        assert np.all(runs.p_scale[idx[name]] == 1.0) and np.all(runs.p_offset[idx[name]] == 0)
    # the scale of the relative draws
    assert 0.02 < np.std(d["mode_freq_factor"][1:]) < 0.08


def test_failures_are_drawn_at_their_probability(plan, tmp_path):
    s = _spec(tmp_path, '[[failure]]\nkind = "actuator_stuck"\nname = "servo"\n'
                        't_s = [5.0, 15.0]\nprobability = 0.3\n'
                        '[[failure]]\nkind = "actuator_slow"\nrate_limit_factor = 0.5\n'
                        'bandwidth_factor = 0.8\nprobability = 0.2\n'
                        '[[failure]]\nkind = "engine_out"\nt_s = 12.0\nthrust_loss = 0.2\n'
                        'control_loss = 0.25\nprobability = 0.1\n')
    n = 4000
    runs, d = draw_runs(s, plan, n, seed=9)
    code = d["failure_code"]
    assert code[0] == 0
    for c, p in ((0, 0.4), (1, 0.3), (2, 0.2), (3, 0.1)):  # 5 binomial standard errors
        assert abs(np.mean(code[1:] == c) - p) < 5 * math.sqrt(p * (1 - p) / n), c
    stuck = code == 1
    assert np.all((runs.stuck_at_s[stuck] >= 5.0) & (runs.stuck_at_s[stuck] <= 15.0))
    assert np.all(np.isinf(runs.stuck_at_s[~stuck]))
    np.testing.assert_array_equal(runs.stuck_at_s[stuck], d["failure_t_s"][stuck])
    slow = code == 2
    assert np.all(runs.rate_limit_scale[slow] == 0.5) and np.all(runs.rate_limit_scale[~slow] == 1)
    kr = runs.p_scale[plan.index["Kr"]][0]
    assert np.all(kr[slow] == 0.8) and np.all(kr[~slow] == 1.0)
    eo = code == 3
    assert np.all(runs.engine_out_at_s[eo] == 12.0) and np.all(np.isinf(runs.engine_out_at_s[~eo]))
    assert np.all(runs.engine_out_thrust_loss[eo] == 0.2)
    assert np.all(runs.engine_out_control_loss[eo] == 0.25)
    assert np.all(runs.engine_out_thrust_loss[~eo] == 0.0)
    legend = s.failure_legend()
    assert legend.startswith("0 none; 1 servo (t 5-15 s") and "3 engine_out (t 12 s" in legend


def test_draws_are_a_csv_table_of_finite_numbers(plan, tmp_path):
    from lvctl.io import read_table, write_table

    s = _spec(tmp_path, '[factors]\nmass = { kind = "normal", sigma = 0.01 }\n'
                        '[[failure]]\nkind = "engine_out"\nt_s = [5.0, 10.0]\n'
                        'thrust_loss = 0.2\ncontrol_loss = 0.25\nprobability = 0.5\n')
    runs, d = draw_runs(s, plan, 30, seed=4)
    out = write_table(tmp_path / "draws.csv", d, meta={"failures": s.failure_legend()})
    back = read_table(out)
    for k, v in d.items():
        np.testing.assert_allclose(back[k], v, rtol=1e-11, err_msg=k)
    eo = d["failure_code"] == 1
    assert np.all(d["engine_out_t_s"][~eo] == -1.0) and np.all(d["failure_t_s"][~eo] == -1.0)
    np.testing.assert_array_equal(runs.engine_out_at_s[eo], d["engine_out_t_s"][eo])
    assert np.all(np.isinf(runs.engine_out_at_s[~eo]))


def test_winds_go_into_the_run_set(plan):
    s = read_dispersions(example_dispersions_path())
    h, w, _ = run_winds(4, n_runs=6, seed=2, azimuth_deg=90.0)
    runs, _ = draw_runs(s, plan, 6, seed=2, winds=(h, w))
    np.testing.assert_array_equal(runs.wind_m_s, w)
    np.testing.assert_array_equal(runs.wind_altitude_m, h)


def test_runs_all_gives_every_dispersed_run_the_failure(plan, tmp_path):
    s = _spec(tmp_path, '[[failure]]\nkind = "actuator_stuck"\nt_s = 8.0\nruns = "all"\n')
    runs, d = draw_runs(s, plan, 20, seed=0)
    assert np.isinf(runs.stuck_at_s[0]) and np.all(runs.stuck_at_s[1:] == 8.0)
    assert np.all(d["failure_code"][1:] == 1)


def _plan_error(spec, plan, **kw):
    with pytest.raises(InputError) as err:
        draw_runs(spec, plan, 10, seed=0, **kw)
    return str(err.value)


def test_engine_out_refused_where_the_vehicle_cannot_have_one(plan, tmp_path):
    from lvctl.vehicle import load_vehicle

    body = ('[[failure]]\nkind = "engine_out"\nt_s = 10.0\nthrust_loss = 0.5\n'
            'control_loss = 0.5\nprobability = 0.1\n')
    p = _write(tmp_path, body)
    spec = read_dispersions(p)
    # Saturn V class: 80 % of the thrust gimballed, five engines: accepted
    draw_runs(spec, plan, 10, seed=0)
    # one gimballed RD-180: refused, naming the file and saying what to give
    atlas = dataclasses.replace(plan, vehicle=load_vehicle("atlas_v_401_class"))
    msg = _plan_error(spec, atlas)
    assert msg.startswith(str(p)) and "failure[0] (engine_out)" in msg and "engines = N" in msg
    ok = read_dispersions(_write(tmp_path, body + "engines = 2\n", "two.toml"))
    draw_runs(ok, atlas, 10, seed=0)
    # losses that do not fit the gimballed share (0.8): losing 25 % of the control thrust
    # is 20 % of the thrust, not 10 %
    bad = read_dispersions(_write(tmp_path, body.replace("thrust_loss = 0.5", "thrust_loss = 0.1")
                                  .replace("control_loss = 0.5", "control_loss = 0.25"),
                                  "bad.toml"))
    msg = _plan_error(bad, plan)
    assert "failure[0].control_loss = 0.25" in msg and "bad.toml" in msg


def test_failures_after_the_flight_and_implausible_offsets_refused(plan, tmp_path):
    late = _spec(tmp_path, '[[failure]]\nkind = "actuator_stuck"\nt_s = 300.0\n'
                           'probability = 0.1\n')
    assert "failure[0].t_s = 300.0" in _plan_error(late, plan)
    big = read_dispersions(_write(tmp_path, '[offsets]\nx_cg_m = { kind = "normal", '
                                            'sigma = 20.0 }\n', "big.toml"))
    msg = _plan_error(big, plan)
    assert "big.toml" in msg and "offsets.x_cg_m.sigma = 20.0" in msg


def test_bad_counts_and_winds_refused(plan):
    s = read_dispersions(example_dispersions_path())
    for n, seed in ((0, 1), (True, 1), (2.5, 1), (5, -1), (5, 1.5)):
        with pytest.raises(InputError, match="draw_runs"):
            draw_runs(s, plan, n, seed=seed)
    with pytest.raises(InputError, match=r"\(n_alt, 5\)"):
        draw_runs(s, plan, 5, seed=1, winds=(np.arange(3.0), np.zeros((3, 4))))


def test_the_nominal_run_flies_as_the_undispersed_vehicle(plan):
    from lvctl.flight import fly

    s = read_dispersions(example_dispersions_path())
    runs, _ = draw_runs(s, plan, 4, seed=1)
    res = fly(plan, runs, t_end_s=2.0)
    ref = fly(plan, None, t_end_s=2.0)
    for k in ("theta_rad", "beta", "altitude_m"):
        np.testing.assert_allclose(res.outputs[k][:, 0], ref.outputs[k][:, 0], rtol=1e-9,
                                   atol=1e-12, err_msg=k)
    assert np.all(np.isnan(res.lost_at_s))
    assert np.ptp(res.final["altitude_m"]) > 0  # the dispersed runs differ


# ------------------------------------------------------------------ the winds
def test_synthetic_winds_are_those_of_lvctl_loads_about_the_mean():
    from lvctl.env.wind import VonKarmanSpectrum, example_ensemble, generate_ensemble

    mean = (np.array([0.0, 10000.0, 40000.0]), np.array([0.0, 30.0, 10.0]))
    h, w, labels = run_winds(3, n_runs=8, seed=4, azimuth_deg=90.0, mean=mean)
    assert w.shape == (h.size, 8) and np.all(np.diff(h) > 0)
    assert labels[0] == "nominal (design mean wind)"
    assert labels[1:4] == ("synthetic_1", "synthetic_2", "synthetic_3")
    assert labels[4] == "synthetic_1 (repeat 2)" and labels[7] == "synthetic_1 (repeat 3)"
    m = np.interp(h, *mean)
    np.testing.assert_allclose(w[:, 0], m)
    ens = generate_ensemble(3, spectrum=VonKarmanSpectrum(sigma_m_s=6.0, length_m=1500.0),
                            altitude_m=example_ensemble().altitude_m, seed=4)
    on = np.isin(h, ens.altitude_m)
    np.testing.assert_allclose(w[on, 2] - m[on], ens.wind_m_s[1], atol=1e-12)
    np.testing.assert_array_equal(w[:, 1], w[:, 4])  # cycled
    assert 0.0 in h and 40000.0 in h  # the mean's altitudes are on the grid
    h2, w2, _ = run_winds(3, n_runs=8, seed=4, azimuth_deg=90.0, mean=mean)
    assert w2.tobytes() == w.tobytes()
    _, calm, lab = run_winds(2, n_runs=3, seed=4, azimuth_deg=0.0)
    assert lab[0] == "nominal (calm)" and np.all(calm[:, 0] == 0.0)


def test_measured_winds_cycle_and_are_flown_as_measured(tmp_path):
    from lvctl.data import bundled_folder
    from lvctl.env.wind import read_ensemble_dir

    src = sorted(bundled_folder("wind").glob("wind_synthetic_example_*.csv"))[:3]
    for p in src:
        shutil.copy(p, tmp_path / p.name)
    mean = (np.array([0.0, 20000.0]), np.array([5.0, 5.0]))
    h, w, labels = run_winds(tmp_path, n_runs=5, seed=0, azimuth_deg=90.0, mean=mean)
    ens = read_ensemble_dir(tmp_path, azimuth_deg=90.0)
    on = np.isin(h, ens.altitude_m)
    np.testing.assert_allclose(w[on, 1], ens.wind_m_s[0])  # the mean not added
    np.testing.assert_allclose(w[:, 0], 5.0)
    assert labels[1:] == (*ens.labels, f"{ens.labels[0]} (repeat 2)")
    # in-plane profiles are read as they are (no azimuth)
    flat = tmp_path / "flat"
    flat.mkdir()
    for k in range(2):
        (flat / f"p{k}.csv").write_text("altitude_m,wind_m_s\n0,1\n20000,%d\n" % (10 + k))
    h, w, labels = run_winds(flat, n_runs=3, seed=0, azimuth_deg=90.0)
    np.testing.assert_allclose(w[-1], [0.0, 10.0, 11.0])
    shutil.copy(src[0], flat / src[0].name)
    with pytest.raises(InputError, match="one kind per folder"):
        run_winds(flat, n_runs=3, seed=0, azimuth_deg=90.0)


@pytest.mark.parametrize("source, kw, match", [
    (0, {}, "source = 0"),
    (True, {}, "source = True"),
    (3.5, {}, "source = 3.5"),
    ("/nonexistent/winds", {}, "not a folder"),
    (3, {"n_runs": 0}, "n_runs = 0"),
    (3, {"seed": -1}, "seed = -1"),
    (3, {"azimuth_deg": float("nan")}, "azimuth_deg"),
    (3, {"mean": (np.array([0.0, 1.0]), np.array([1.0]))}, "design mean wind"),
    (3, {"sigma_m_s": -1.0}, "sigma_m_s"),
])
def test_bad_wind_sources_refused(source, kw, match):
    args = {"n_runs": 4, "seed": 1, "azimuth_deg": 90.0} | kw
    with pytest.raises(InputError, match=re.escape(match)):
        run_winds(source, **args)
