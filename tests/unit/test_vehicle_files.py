"""Vehicle files: loading, validation errors, round trip, the check CLI."""

import copy
import math
import tomllib

import numpy as np
import pytest

import lvctl
from lvctl import examples
from lvctl.cli.main import main as cli
from lvctl.errors import VehicleError
from lvctl.vehicle import dump_vehicle, load_vehicle, vehicle_from_mapping, vehicle_to_toml


@pytest.fixture(scope="module")
def saturn_data():
    return tomllib.loads(examples.path("saturn_v_class").read_text())


def problems_of(data):
    with pytest.raises(VehicleError) as err:
        vehicle_from_mapping(data, source="test.toml")
    return err.value


@pytest.mark.parametrize("name", examples.names())
def test_bundled_vehicles_load_and_round_trip(name, tmp_path):
    v = examples.load(name)
    assert isinstance(v, lvctl.vehicle.Vehicle)
    out = dump_vehicle(v, tmp_path / f"{name}.toml")
    assert load_vehicle(out) == v, "a vehicle written back to TOML must load equal"
    assert vehicle_from_mapping(tomllib.loads(vehicle_to_toml(v))) == v


@pytest.mark.parametrize("name", examples.names())
def test_check_cli_exits_0_with_summary(name, capsys):
    assert cli(["check", name]) == 0
    out = capsys.readouterr().out
    assert "lift-off mass" in out and "thrust-to-weight" in out and "burn" in out


def test_top_level_namespace():
    v = lvctl.load_vehicle(examples.path("h1_class"))
    assert isinstance(v, lvctl.Vehicle) and isinstance(v.at(10.0), lvctl.VehicleState)
    assert "saturn_v_class" in lvctl.examples.names()


def test_load_by_name_equals_load_by_path():
    assert load_vehicle("uniform_beam") == load_vehicle(examples.path("uniform_beam"))


# ------------------------------------------------------------------ error classes
def _mutate(data, path, value=None, delete=False):
    d = copy.deepcopy(data)
    node = d
    for key in path[:-1]:
        node = node[key]
    if delete:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return d


CASES = [
    # (description, path, value, expected field path, expected value text)
    ("missing field", ("stages", 0, "thrust_vac_N"), None, "stages[0].thrust_vac_N", "missing"),
    ("wrong type", ("geometry", "length_m"), [1.0], "geometry.length_m", "[1.0]"),
    ("string for number", ("stages", 0, "isp_vac_s"), "302 s", "stages[0].isp_vac_s", "'302 s'"),
    ("nan", ("geometry", "diameter_m"), math.nan, "geometry.diameter_m", "nan"),
    ("infinity", ("stages", 0, "thrust_vac_N"), math.inf, "stages[0].thrust_vac_N", "inf"),
    ("negative mass", ("stages", 0, "mass", "mass_kg", 3), -5.0, "stages[0].mass.mass_kg[3]",
     "-5.0"),
    ("negative inertia", ("stages", 0, "mass", "pitch_inertia_kg_m2", 0), -1.0,
     "stages[0].mass.pitch_inertia_kg_m2[0]", "-1.0"),
    ("non-increasing time", ("stages", 0, "mass", "t_s", 2), 5.0, "stages[0].mass.t_s[2]", "5.0"),
    ("non-increasing mach", ("aero", "mach", 3), 0.1, "aero.mach[3]", "0.1"),
    ("empty table", ("slosh", 0, "t_s"), [], "slosh[0].t_s", "[]"),
    ("cp off the body", ("aero", "distributed", "station_m", 3), 150.0,
     "aero.distributed.station_m[3]", "150.0"),
    ("sensor off the body", ("sensors", "rate_gyro_m"), -3.0, "sensors.rate_gyro_m", "-3.0"),
    ("blend gyro off the body", ("sensors", "rate_blend"),
     {"station_m": 500.0, "t_s": [0.0], "weight": [0.5]}, "sensors.rate_blend.station_m",
     "500.0"),
    ("blend table lengths", ("sensors", "rate_blend"),
     {"station_m": 25.0, "t_s": [0.0, 1.0], "weight": [0.5]}, "sensors.rate_blend.weight",
     "has 1 entries"),
    ("burnout before ignition", ("stages", 0, "t_burnout_s"), 0.0, "stages[0].t_burnout_s", "0.0"),
    ("unknown key", ("geometry", "lenght_m"), 3.0, "geometry.lenght_m", "unknown key"),
]


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_error_names_field_and_value(saturn_data, case):
    _, path, value, field, text = case
    data = _mutate(saturn_data, path, value, delete=value is None)
    err = problems_of(data)
    msg = str(err)
    assert "test.toml" in msg, msg
    hits = [p for p in err.problems if field in p]
    assert hits, f"no problem names {field}: {err.problems}"
    assert any(text in p for p in hits), f"{text!r} not in {hits}"


def test_mismatched_table_lengths(saturn_data):
    d = copy.deepcopy(saturn_data)
    d["stages"][0]["mass"]["x_cg_m"] = d["stages"][0]["mass"]["x_cg_m"][:-1]
    err = problems_of(d)
    assert any("stages[0].mass.x_cg_m" in p and "entries" in p for p in err.problems), err.problems


def test_mismatched_aero_rows(saturn_data):
    d = copy.deepcopy(saturn_data)
    d["aero"]["distributed"]["cn_alpha_per_rad"][2] = [1.0, 2.0]
    err = problems_of(d)
    assert any("aero.distributed.cn_alpha_per_rad[2]" in p for p in err.problems), err.problems


def test_inconsistent_stage_times():
    d = tomllib.loads(examples.path("h1_class").read_text())
    d["stages"][3]["t_ignition_s"] = 200.0  # before the core's end
    err = problems_of(d)
    assert any("stages[3].t_ignition_s" in p and "200.0" in p for p in err.problems), err.problems


def test_mass_table_against_thrust_and_isp(saturn_data):
    d = copy.deepcopy(saturn_data)
    d["stages"][0]["isp_vac_s"] = 400.0
    err = problems_of(d)
    assert any("stages[0].mass.mass_kg" in p and "kg/s" in p for p in err.problems), err.problems


def test_every_problem_is_reported_at_once(saturn_data):
    d = _mutate(saturn_data, ("geometry", "length_m"), "long")
    d = _mutate(d, ("actuator", "freq_hz"), -1.0)
    d = _mutate(d, ("mission", "max_q_Pa"), None, delete=True)
    err = problems_of(d)
    paths = sorted(p.split(": ")[0] for p in err.problems)
    assert paths == ["actuator.freq_hz", "geometry.length_m", "mission.max_q_Pa"], err.problems


def test_problems_in_and_across_tables_are_reported_in_one_pass(saturn_data):
    """A bad field inside a stage must not hide the cross-table and plausibility checks.

    The stage with an unreadable Isp is still checked against the body (sensors),
    lift-off thrust-to-weight and the actuator, and nothing is reported as a consequence
    of the unreadable field (no 'give both thrust_sl_N and isp_sl_s', no mass-flow
    mismatch, which needs the Isp).
    """
    d = _mutate(saturn_data, ("stages", 0, "isp_vac_s"), "302 s")
    d = _mutate(d, ("sensors", "rate_gyro_m"), -3.0)
    d = _mutate(d, ("actuator", "position_limit_rad"), 5.16)  # degrees typed for radians
    d = _mutate(d, ("stages", 0, "mass", "mass_kg"),
                [3.0 * m for m in saturn_data["stages"][0]["mass"]["mass_kg"]])
    err = problems_of(d)
    paths = [p.split(": ")[1] for p in str(err).splitlines()]
    assert paths == ["stages[0].isp_vac_s", "sensors.rate_gyro_m", "stages[0].thrust_sl_N",
                     "actuator.position_limit_rad"], str(err)
    text = str(err)
    assert "thrust-to-weight at lift-off is 0.417" in text, text  # 1/3 of Saturn's 1.25
    assert "295.6 deg" in text and "degrees?" in text, text
    assert "np." not in text and len(set(err.problems)) == len(err.problems), text


def test_messages_print_plain_numbers():
    from lvctl.vehicle._reader import Problems, fmt_value

    assert fmt_value(np.float64(1.5)) == "1.5"
    assert fmt_value((np.float64(0.0), np.int64(3))) == "(0.0, 3)"
    assert fmt_value(np.array([1.0, 2.0])) == "[1.0, 2.0]"
    p = Problems()
    p.add("a.b", "bad", np.float64(2.0))
    p.add("a.b", "bad", 2.0)  # the same problem twice is reported once
    assert p == ["a.b: bad (got 2.0)"]


def test_toml_syntax_error_names_line(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text('name = "x"\n\n[geometry\nlength_m = 3\n')
    with pytest.raises(VehicleError) as err:
        load_vehicle(p)
    assert "line 3" in str(err.value) and str(p) in str(err.value)


def test_vehicle_error_is_value_error():
    assert issubclass(VehicleError, ValueError)


def test_check_cli_reports_every_problem_and_exits_2(saturn_data, tmp_path, capsys):
    import tomli_w

    d = _mutate(saturn_data, ("geometry", "length_m"), "long")
    d = _mutate(d, ("actuator", "freq_hz"), -1.0)
    p = tmp_path / "bad.toml"
    p.write_text(tomli_w.dumps(d))
    assert cli(["check", str(p)]) == 2
    err = capsys.readouterr().err
    lines = [ln for ln in err.splitlines() if str(p) in ln]
    assert any("geometry.length_m" in ln for ln in lines)
    assert any("actuator.freq_hz" in ln for ln in lines)
    assert "Traceback" not in err


def test_check_cli_missing_file(capsys):
    assert cli(["check", "/nonexistent/vehicle.toml"]) == 2
    assert "no such file" in capsys.readouterr().err


# ------------------------------------------------------------------ interpolation
def test_at_interpolates_sleeper_mass_law():
    v = examples.load("saturn_v_class")
    # Sleeper (1966) appendix B: m = 186,500 - 884.4 t slug (0-144.45 s)
    for t in (0.0, 37.0, 75.0, 120.0):
        expected = (186500 - 884.4 * t) * 14.5939029
        assert v.at(t).mass_kg == pytest.approx(expected, rel=1e-6), "Sleeper appendix B mass law"
    # x_cg = 89.53 + 0.1612 t - 32.45e-4 t^2 + 30.60e-6 t^3 ft (appendix B), tabulated every
    # 10 s or less: linear interpolation of the cubic is within 2 cm
    tt = np.linspace(0, 150.45, 301)
    xcg = np.array([v.at(t).x_cg_m for t in tt])
    exact = 0.3048 * (89.53 + 0.1612 * tt - 32.45e-4 * tt**2 + 30.60e-6 * tt**3)
    assert np.abs(xcg - exact).max() < 0.02, "appendix B centre-of-mass law"


def test_at_thrust_and_throttle():
    v = examples.load("saturn_v_class")
    s0, s1 = v.at(10.0), v.at(147.0)
    # Sleeper: five F-1 of 1.5e6 lb at sea level; centre engine out 6 s before burnout
    assert s0.thrust_sl_N == pytest.approx(5 * 1.5e6 * 4.4482216152605, rel=1e-9)
    assert s1.thrust_sl_N == pytest.approx(0.8 * s0.thrust_sl_N, rel=1e-9)
    assert s0.thrust_N(101325.0) == pytest.approx(s0.thrust_sl_N, rel=1e-12)
    assert s0.thrust_N(0.0) == pytest.approx(s0.thrust_vac_N, rel=1e-12)
    # mass flow consistent with the mass table slope (884.4 slug/s)
    assert s0.mass_flow_kg_s == pytest.approx(884.4 * 14.5939029, rel=1e-6)


def test_stage_lookup_and_coast():
    v = examples.load("h1_class")
    assert v.at(20.0).stage == 0 and v.at(50.0).stage == 1 and v.at(100.0).stage == 2
    coast = v.at(268.0)  # between core burnout 263.95 s and second-stage ignition
    assert coast.stage == 2 and coast.throttle == 0.0 and coast.thrust_vac_N == 0.0
    assert v.at(300.0).stage == 3


def test_uniform_beam_variants():
    base = examples.load("uniform_beam")
    v = examples.uniform_beam(thrust_to_weight=3.0, bending_freq_hz=4.0)
    s = v.at(0.0)
    assert s.thrust_vac_N / (s.mass_kg * 9.80665) == pytest.approx(3.0, rel=1e-12)
    # the same propellant burns in half the time
    assert v.stages[0].t_burnout_s == pytest.approx(base.stages[0].t_burnout_s / 2, rel=1e-12)
    # EI scales with the square of the frequency (base file: 2 Hz)
    ratio = v.structure.beam.EI_Nm2[0] / base.structure.beam.EI_Nm2[0]
    assert ratio == pytest.approx(4.0, rel=1e-9)
    with pytest.raises(lvctl.InputError, match="thrust_to_weight"):
        examples.uniform_beam(thrust_to_weight=-1.0)


def test_unknown_example_name():
    with pytest.raises(lvctl.InputError, match="saturn_v_class"):
        examples.path("saturn_vi")


def test_check_cli_rejects_a_beam_that_contradicts_the_mass_table(saturn_data, tmp_path, capsys):
    import tomli_w

    d = copy.deepcopy(saturn_data)
    # centre of mass moved to 90 m: no positive running mass of the beam's shape fits
    d["stages"][0]["mass"]["x_cg_m"] = [90.0] * len(d["stages"][0]["mass"]["x_cg_m"])
    p = tmp_path / "contradict.toml"
    p.write_text(tomli_w.dumps(d))
    assert cli(["check", str(p)]) == 2
    err = capsys.readouterr().err
    assert "structure.beam.mass at t = 0.0 s" in err and "cannot be reconciled" in err


def test_rate_blend_round_trips_through_the_vehicle_file(tmp_path):
    from lvctl.models import null_mode_blend, with_rate_blend

    v = examples.load("saturn_v_class")
    w = with_rate_blend(v, null_mode_blend(v, 25.0, [0.0, 75.0, 150.45]))
    dump_vehicle(w, tmp_path / "b.toml")
    back = load_vehicle(tmp_path / "b.toml")
    assert back.sensors.rate_blend == w.sensors.rate_blend
    assert back == w
