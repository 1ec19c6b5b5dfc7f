"""Feed files whose modes come from the vehicle: the new fields and their errors."""

from importlib.resources import files

import numpy as np
import pytest

from lvctl.errors import InputError
from lvctl.examples import load
from lvctl.pogo.config import FeedError, load_feed
from lvctl.pogo.vehicle_modes import bundled_feed_path, feed_with_vehicle_modes

SATURN = files("lvctl.pogo") / "data" / "saturn_v_feed.toml"

BASE = """
[engine]
thrust_coefficient = 1.68
throat_area_m2 = 3.26
c_star_m_s = 1770.0

[[lines]]
name = "lox"
density_kg_m3 = 1141.0
tank_height_m = 15.0
transit_time_s = 0.033
inertance_kg_m4 = 3.07e4
area_m2 = 0.73
bubble_freq_hz = 7.0
pump_gain = 1.5
tank_station_m = 18.2
pump_station_m = 0.0
  [lines.tank_height_schedule]
  t_s = [0.0, 150.0]
  tank_height_m = [15.0, 0.1]

[[lines]]
name = "fuel"
density_kg_m3 = 810.0
tank_height_m = 11.0
transit_time_s = 0.007
inertance_kg_m4 = 5.7e3
area_m2 = 0.73
bubble_freq_hz = 18.0
pump_gain = 1.2

[vehicle_modes]
n_modes = 2
lines = ["lox"]
t_s = [0.0, 60.0, 120.0]
  [vehicle_modes.observed_pogo_s]
  L1 = [110.0, 140.0]
"""

MODES = """
[[modes]]
name = "m"
lines = ["lox"]
t_s = [0.0, 10.0]
freq_hz = [5.0, 5.0]
damping = [0.02, 0.02]
generalized_mass_kg = [1e6, 1e6]
shape_engine = [1.0, 1.0]
  [modes.shape_tank]
  lox = [0.5, 0.5]
  [modes.shape_pump]
  lox = [1.0, 1.0]
"""


def _write(tmp_path, text):
    p = tmp_path / "feed.toml"
    p.write_text(text)
    return p


def test_base_parses_and_fills_from_vehicle(tmp_path):
    feed = load_feed(_write(tmp_path, BASE))
    assert feed.modes == ()
    spec = feed.vehicle_modes
    assert spec.n_modes == 2 and spec.lines == ("lox",) and spec.mode_names() == ("L1", "L2")
    assert spec.observed_pogo_s == {"L1": (110.0, 140.0)}
    assert feed.line("lox").tank_station_m == 18.2 and not feed.line("fuel").has_stations
    # tank height schedule, linear: 15 - 14.9 t / 150
    assert feed.lines_at(75.0)[0].tank_height_m == pytest.approx(7.55)
    assert feed.lines_at(75.0)[1].tank_height_m == 11.0
    full = feed_with_vehicle_modes(feed, load("saturn_v_class"))
    assert [m.name for m in full.modes] == ["L1", "L2"]
    assert full.modes[0].observed_pogo_s == (110.0, 140.0)
    np.testing.assert_array_equal(full.modes[0].t_s, [0.0, 60.0, 120.0])
    assert [ln.name for ln in full.active_lines(full.modes[0], 60.0)] == ["lox"]


def test_without_vehicle_modes_table_defaults(tmp_path):
    text = BASE.split("[vehicle_modes]")[0]
    feed = load_feed(_write(tmp_path, text))
    assert feed.vehicle_modes.n_modes == 1 and feed.vehicle_modes.t_s is None
    full = feed_with_vehicle_modes(feed, load("saturn_v_class"))
    (m,) = full.modes
    assert m.lines == ("lox",)  # the only line with both stations
    assert m.t_s.size == 11 and m.t_s[-1] == pytest.approx(150.45)


def test_modes_in_the_file_are_used_unchanged(tmp_path):
    text = BASE.split("[vehicle_modes]")[0] + MODES
    feed = load_feed(_write(tmp_path, text))
    assert feed_with_vehicle_modes(feed, load("saturn_v_class")) is feed


@pytest.mark.parametrize(
    ("old", "new", "path", "value"),
    [
        ("pump_station_m = 0.0\n", "", "lines[0].pump_station_m", "give both stations"),
        ("tank_station_m = 18.2", 'tank_station_m = "aft"', "lines[0].tank_station_m", "'aft'"),
        ("n_modes = 2", "n_modes = 0", "vehicle_modes.n_modes", "positive integer"),
        ("n_modes = 2", "n_modes = 1.5", "vehicle_modes.n_modes", "1.5"),
        ('lines = ["lox"]', 'lines = ["oxy"]', "vehicle_modes.lines", "no such line 'oxy'"),
        ('lines = ["lox"]', 'lines = ["fuel"]', "lines[1].tank_station_m", "required"),
        ("t_s = [0.0, 60.0, 120.0]", "t_s = [0.0, 60.0, 30.0]", "vehicle_modes.t_s[2]",
         "increase"),
        ("n_modes = 2", 'n_modes = 2\nnames = ["a"]', "vehicle_modes.names", "n_modes is 2"),
        ("L1 = [110.0, 140.0]", "L7 = [110.0, 140.0]", "vehicle_modes.observed_pogo_s.L7",
         "no such mode"),
        ("L1 = [110.0, 140.0]", "L1 = [140.0, 110.0]", "vehicle_modes.observed_pogo_s.L1",
         "t_end_s > t_start_s"),
        ("n_modes = 2", "n_modes = 2\nn_mode = 3", "vehicle_modes.n_mode", "unknown key"),
        ("tank_height_m = [15.0, 0.1]", "tank_height_m = [15.0]",
         "lines[0].tank_height_schedule.tank_height_m", "has 1 values"),
        ("tank_height_m = [15.0, 0.1]", "tank_height_m = [15.0, -0.1]",
         "lines[0].tank_height_schedule.tank_height_m[1]", "-0.1"),
        ("[vehicle_modes]", MODES + "\n[vehicle_modes]", "vehicle_modes", "not both"),
    ],
)
def test_errors_name_file_field_and_value(tmp_path, old, new, path, value):
    assert old in BASE
    p = _write(tmp_path, BASE.replace(old, new, 1))
    with pytest.raises(FeedError) as exc:
        load_feed(p)
    msg = str(exc.value)
    assert str(p) in msg and path in msg and value in msg, msg
    assert isinstance(exc.value, InputError)


def test_station_off_the_vehicle_beam(tmp_path):
    p = _write(tmp_path, BASE.replace("tank_station_m = 18.2", "tank_station_m = 180.0"))
    feed = load_feed(p)  # the file alone cannot know the vehicle's length
    with pytest.raises(FeedError) as exc:
        feed_with_vehicle_modes(feed, load("saturn_v_class"))
    msg = str(exc.value)
    assert str(p) in msg and "lines[0].tank_station_m" in msg and "180.0" in msg, msg


def test_times_outside_the_beam_snapshots(tmp_path):
    p = _write(tmp_path, BASE.replace("t_s = [0.0, 60.0, 120.0]", "t_s = [0.0, 60.0, 200.0]"))
    with pytest.raises(FeedError) as exc:
        feed_with_vehicle_modes(load_feed(p), load("saturn_v_class"))
    msg = str(exc.value)  # saturn_v_class beam snapshots: 0-150.45 s
    assert str(p) in msg and "vehicle_modes.t_s[2]" in msg and "200.0" in msg, msg


def test_no_line_with_stations(tmp_path):
    text = BASE.split("[vehicle_modes]")[0].replace("tank_station_m = 18.2\n", "").replace(
        "pump_station_m = 0.0\n", "")
    feed = load_feed(_write(tmp_path, text))
    with pytest.raises(FeedError, match="no line has tank_station_m"):
        feed_with_vehicle_modes(feed, load("saturn_v_class"))


def test_bundled_saturn_feed():
    feed = load_feed(str(SATURN))
    assert feed.modes == () and feed.vehicle_modes.lines == ("lox", "fuel")
    assert str(SATURN) == bundled_feed_path("saturn_v_class")
    assert bundled_feed_path("h1_class").endswith("h1_feed.toml")
    assert bundled_feed_path("uniform_beam") is None
    # five F-1 lumped as one engine: A_t = 5 x pi (143.5 in / 2)^2 / 16 (public F-1 figures)
    a_t = 5 * np.pi * (143.5 * 0.0254 / 2) ** 2 / 16
    assert feed.engine.throat_area_m2 == pytest.approx(a_t, rel=2e-3)
    # c* = p_c A_t / mdot per engine: 7.0 MPa, 2,577 kg/s (public F-1 figures)
    assert feed.engine.c_star_m_s == pytest.approx(7.0e6 * a_t / 5 / 2577.0, rel=2e-3)
    # saturn_v_class layout: LOX tank bottom 18.20 m, fuel tank bottom 3.61 m
    assert feed.line("lox").tank_station_m == 18.2 and feed.line("fuel").tank_station_m == 3.61
