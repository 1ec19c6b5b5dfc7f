"""Vehicle and filter files that read well but describe nothing that flies (fuzz report,
items 11, 12, 15, 16 and 22): each is refused with exit 2 naming the file, the field and
the value, before any analysis turns it into a RuntimeWarning, a non-finite matrix or a
silently wrong result.
"""

from __future__ import annotations

import tomllib
import warnings

import numpy as np
import pytest
import tomli_w

from lvctl import examples
from lvctl.cli.main import main as cli
from lvctl.errors import InputError

FILTER = examples.path("saturn_v_class").with_name("saturn_v_filter.toml")
BLENDED = examples.path("saturn_v_class").with_name("saturn_v_filter_blended.toml")


def _run(args, capsys):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a RuntimeWarning before the refusal fails here
        rc = cli([str(a) for a in args])
    err = capsys.readouterr().err
    assert "Traceback" not in err and "internal error" not in err, err
    assert "Warning" not in err, err
    return rc, err


def _edited(tmp_path, src, change, name):
    d = tomllib.loads(src.read_text())
    change(d)
    p = tmp_path / name
    p.write_text(tomli_w.dumps(d))
    return p


@pytest.fixture(scope="module")
def schedule_csv(tmp_path_factory):
    p = tmp_path_factory.mktemp("g") / "g.csv"
    assert cli(["schedule", "saturn_v_class", "--slices", "6", "--out", str(p)]) == 0
    return p


def _set(*path, value):
    def change(d):
        for k in path[:-1]:
            d = d[k]
        d[path[-1]] = value(d[path[-1]]) if callable(value) else value
    return change


def _times(k):
    return lambda v: [x * k for x in v]


def _all(x):
    return lambda v: [x] * len(v)


def _nominal_rows(n):
    return lambda d: d.update(nominal={k: v[:n] for k, v in d["nominal"].items()})


def _elem(path, i, x):
    def change(d):
        for k in path:
            d = d[k]
        d[i] = x
    return change


@pytest.mark.parametrize("change, field, value", [
    (_set("stages", 0, "engine_mass_kg", value=1e9), "stages[0].engine_mass_kg:"
     " the gimballed engines outweigh the whole stack", "1000000000.0"),
    (_set("slosh", 0, "mass_kg", value=_all(1e8)), "slosh[0].mass_kg[0]: above the stack "
     "mass", "100000000.0"),
    (_set("slosh", 0, "freq_hz", value=_all(1e6)), "slosh[0].freq_hz[0]: above 20 Hz",
     "1000000.0"),
    (_set("stages", 0, "isp_sl_s", value=1000.0), "stages[0].isp_sl_s: exceeds isp_vac_s",
     "1000.0"),
    (_set("geometry", "diameter_m", value=1e6), "geometry.diameter_m: length / diameter",
     "1000000.0"),
    (_set("actuator", "freq_hz", value=1e9), "actuator.freq_hz: above 200 Hz",
     "1000000000.0"),
    (_set("actuator", "damping", value=0.0), "actuator.damping: 0 is an undamped servo",
     "0.0"),
    (_elem(("nominal", "altitude_m"), 4, -5000.0), "nominal.altitude_m[4]: outside [-500, "
     "1e+06] m", "-5000.0"),
    (_set("nominal", "t_s", value=_times(3)), "nominal.t_s[50]: past the last burnout at "
     "150.45 s", "152.59"),
    (_nominal_rows(1), "nominal.t_s: one row", "(1.0,)"),
    (_set("name", value="a\nb"), "name: character 2 is U+000A", "'a\\nb'"),
    (_set("name", value="s\u202eat\x00"), "name: character 2 is U+202E (RIGHT-TO-LEFT "
     "OVERRIDE)", "'s\\u202eat\\x00'"),
    (_set("name", value="x" * 1000), "name: 1000 characters, more than 200", "'xxx"),
    (_set("stages", 0, "name", value="S\tIC"), "stages[0].name: character 2 is U+0009", ""),
    (_set("slosh", 1, "name", value="y" * 201), "slosh[1].name: 201 characters", ""),
    (_set("load_stations", 0, "name", value="a\rb"), "load_stations[0].name: character 2",
     ""),
    (_set("description", value="d" * 5000), "description: 5000 characters, more than 4000",
     ""),
    (_set("structure", "beam", "EI_Nm2", value=_all(1e300)), "structure.beam.EI_Nm2[0]: "
     "outside [1000, 1e+14] N m^2", "1e+300"),
    (_set("structure", "beam", "EI_Nm2", value=_all(1e-30)), "structure.beam.EI_Nm2[0]: "
     "outside [1000, 1e+14] N m^2", "1e-30"),
    (lambda d: d["aero"]["distributed"]["cn_alpha_per_rad"][2].__setitem__(1, 1e300),
     "aero.distributed.cn_alpha_per_rad[2][1]: beyond 100 per rad", "1e+300"),
    (_set("stages", 0, "throttle", "fraction", value=_all(0.0)),
     "stages[0].throttle.fraction[0]: thrust-to-weight at lift-off is 0.000 at this "
     "throttle", "0.0"),
])
def test_implausible_vehicles_are_refused_by_check(tmp_path, capsys, change, field, value):
    p = _edited(tmp_path, examples.path("saturn_v_class"), change, "v.toml")
    rc, err = _run(["check", p], capsys)
    assert rc == 2 and f"{p}: {field}" in err, err
    assert f"(got {value}" in err, err


def test_throttle_is_blamed_only_when_full_thrust_would_lift(tmp_path, capsys):
    p = _edited(tmp_path, examples.path("saturn_v_class"),
                _set("stages", 0, "thrust_sl_N", value=1e6), "v.toml")
    rc, err = _run(["check", p], capsys)
    assert rc == 2 and "stages[0].thrust_sl_N: thrust-to-weight at lift-off" in err, err
    assert "throttle.fraction" not in err, err


@pytest.mark.parametrize("name", ["saturn_v_class", "h1_class", "uniform_beam"])
def test_bundled_vehicles_pass_the_bounds(capsys, name):
    rc, err = _run(["check", name], capsys)
    assert rc == 0, err


@pytest.mark.parametrize("change, where", [
    (_set("structure", "beam", "EI_Nm2", value=_all(1e300)), "structure.beam.EI_Nm2[0]"),
    (_set("nominal", "t_s", value=_times(3)), "nominal.t_s[50]"),
])
def test_analyses_name_the_field_not_a_matrix(tmp_path, capsys, schedule_csv, change,
                                              where):
    """Item 15 (``A has a non-finite entry``) and 16 (``RigidCoefficients: mu_beta``)."""
    p = _edited(tmp_path, examples.path("saturn_v_class"), change, "v.toml")
    for argv in (["stability", p, "--schedule", schedule_csv, "--slices", "2", "--no-plots",
                  "--report", tmp_path / "r"],
                 ["schedule", p, "--slices", "3", "--out", tmp_path / "g.csv"]):
        rc, err = _run(argv, capsys)
        assert rc == 2 and f"{p}: {where}" in err, err
        assert "non-finite" not in err and "RigidCoefficients" not in err, err
    assert not (tmp_path / "r").exists() and not (tmp_path / "g.csv").exists()


def test_rigid_coefficients_say_there_is_no_control_in_a_coast():
    import types

    from lvctl.autopilot import rigid_coefficients

    v = examples.load("h1_class")
    t = np.linspace(0.0, 300.0, 31)
    traj = types.SimpleNamespace(t_s=t, altitude_m=200.0 * t, speed_m_s=10.0 + 10.0 * t,
                                 gamma_rad=None, mach=None, q_Pa=None, downrange_m=None)
    with pytest.raises(InputError) as exc:
        rigid_coefficients(v, traj, np.array([10.0, 268.0]))  # coast 263.95-271.95 s
    msg = str(exc.value)
    assert "vehicle 'h1_class' (gimballed thrust from 0 to 263.953 s)" in msg, msg
    assert "mu_beta = 0.0 at t = 268.0 s: there is no gimballed thrust" in msg, msg
    assert "a coast, after burnout" in msg, msg


def _tf(num, den):
    return lambda d: d.update(forward=[{"kind": "tf", "num": num, "den": den}])


@pytest.mark.parametrize("src, edit, text", [
    (FILTER, lambda d: d.update(sample_time_s=1e-9), "sample_time_s = 1e-09 is outside "
     "[0.0001, 0.5] s"),
    (FILTER, lambda d: d.update(sample_time_s=1.0), "sample_time_s = 1.0 is outside"),
    (FILTER, _tf([0.0], [1.0, 1.0]), "forward[0].num = [0.0]: all zero, a filter of zero "
     "gain"),
    (FILTER, _tf([1.0], [1.0, 0.0, 0.0]), "forward[0].den = [1.0, 0.0, 0.0] ends in 0: a "
     "pole at s = 0"),
    (FILTER, _tf([1e308], [1e-308, 1.0]), "forward[0]: num = [1e+308], den = [1e-308, 1.0]: "
     "divided by the leading coefficient"),
    (FILTER, lambda d: d["design"].update(blend_error=-0.5), "design.blend_error = -0.5 must "
     "be a number in [0, 0.9]"),
    (FILTER, lambda d: d["design"].update(blend_error=5.0), "design.blend_error = 5.0"),
    (FILTER, lambda d: d["schedule"].update(guidance_omega_rad_s=1000.0),
     "schedule.guidance_omega_rad_s = 1000.0 must be below the lowest omega_c_rad_s"),
    (FILTER, lambda d: d.update(name="f\nf"), "name = 'f\\nf': character 2 is U+000A"),
    (BLENDED, lambda d: d["rate_blend"].update(weight=_all(1e6)(d["rate_blend"]["weight"])),
     "rate_blend.weight[0] = 1000000.0: beyond +/-5"),
    (BLENDED, lambda d: d["rate_blend"].update(t_s=_times(1.0)(d["rate_blend"]["t_s"])[:-1]
                                               + [1150.45]),
     "rate_blend.t_s[30] = 1150.45 s is beyond the flight of vehicle 'saturn_v_class'"),
])
def test_implausible_filters_are_refused_by_stability(tmp_path, capsys, schedule_csv, src,
                                                      edit, text):
    f = _edited(tmp_path, src, edit, "f.toml")
    rc, err = _run(["stability", "saturn_v_class", "--schedule", schedule_csv, "--filter", f,
                    "--slices", "2", "--no-plots", "--report", tmp_path / "r"], capsys)
    assert rc == 2 and f"{f}: {text}" in err, err
    assert not (tmp_path / "r").exists()


@pytest.mark.parametrize("edit, text", [
    (lambda d: d["schedule"].update(t_s=[t + 500.0 for t in d["schedule"]["t_s"]]),
     "schedule.t_s[0] = 501.0 s is beyond the flight of vehicle 'saturn_v_class'"),
    (lambda d: d["schedule"].update(t_s=[1.0], omega_c_rad_s=[0.8], zeta_c=[0.6]),
     "schedule.t_s = [1.0]: one knot"),
])
def test_schedule_targets_beyond_the_flight_or_one_knot(tmp_path, capsys, edit, text):
    f = _edited(tmp_path, FILTER, edit, "f.toml")
    rc, err = _run(["schedule", "saturn_v_class", "--slices", "3", "--targets", f,
                    "--out", tmp_path / "g.csv"], capsys)
    assert rc == 2 and f"{f}: {text}" in err, err
    assert not (tmp_path / "g.csv").exists()


@pytest.mark.parametrize("path", [FILTER, BLENDED, FILTER.with_name(
    "saturn_v_filter_baffled.toml")])
def test_bundled_filters_pass_the_bounds(path):
    from lvctl.design.filter_file import read_filter

    ff = read_filter(path)
    ff.flown_on(examples.load("saturn_v_class"))
    if ff.schedule is not None:
        assert ff.schedule.guidance_omega_rad_s < min(ff.schedule.omega_c_rad_s)
