"""Feed-system files: the H-I example and validation errors."""

from importlib.resources import files

import numpy as np
import pytest

from lvctl.errors import InputError
from lvctl.pogo.config import FeedError, load_feed

H1 = files("lvctl.pogo") / "data" / "h1_feed.toml"

MINIMAL = """
[engine]
thrust_coefficient = 1.6
throat_area_m2 = 0.13
c_star_m_s = 1720.0

[[lines]]
name = "lox"
density_kg_m3 = 1141.0
tank_height_m = 4.0
transit_time_s = 0.0026
inertance_kg_m4 = 6.05e4
area_m2 = 0.049
bubble_freq_hz = 30.0
pump_gain = 1.3

[[modes]]
name = "m"
t_s = [0.0, 10.0]
freq_hz = [20.0, 21.0]
damping = [0.02, 0.02]
generalized_mass_kg = [1e4, 1e4]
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


def test_h1_example_loads_with_published_numbers():
    feed = load_feed(str(H1))
    # Mori (1999) text after eq. 40: tau = 0.26e-2 s (LOX), 1.72e-2 s (fuel)
    assert feed.line("lox").transit_time_s == 0.0026
    assert feed.line("fuel").transit_time_s == 0.0172
    assert feed.line("lox").accumulator is not None and feed.line("fuel").accumulator is None
    assert [m.name for m in feed.modes] == ["PMP-1", "PMP-2", "MP"]
    # Mori Table 1 POGO frequencies at the window centres
    for name, f in (("PMP-1", 22.0), ("PMP-2", 32.0), ("MP", 17.5)):
        m = feed.mode(name)
        assert m.at(float(np.mean(m.observed_pogo_s))).freq_hz == pytest.approx(f, abs=0.15)
    # Table 2 bubble frequencies through the schedule (LOX) and the line (fuel)
    assert feed.lines_at(135.0)[0].bubble_freq_hz == 33.5
    assert feed.lines_at(265.0)[0].bubble_freq_hz == 23.8
    assert feed.line("fuel").bubble_freq_hz == 9.9


def test_minimal_file(tmp_path):
    feed = load_feed(_write(tmp_path, MINIMAL))
    assert feed.engine.combustion_lag_s == 0.0
    assert feed.modes[0].at(5.0).freq_hz == pytest.approx(20.5)


@pytest.mark.parametrize(
    ("old", "new", "path", "value"),
    [
        ("transit_time_s = 0.0026", "transit_time_s = -0.0026", "lines[0].transit_time_s",
         "-0.0026"),
        ("transit_time_s = 0.0026", 'transit_time_s = "fast"', "lines[0].transit_time_s", "'fast'"),
        ("transit_time_s = 0.0026", "transit_time_s = nan", "lines[0].transit_time_s", "nan"),
        ("pump_gain = 1.3", "pump_gain = 1.3\npump_gian = 2", "lines[0].pump_gian", "unknown key"),
        ("damping = [0.02, 0.02]", "damping = [0.02, -0.02]", "modes[0].damping[1]", "-0.02"),
        ("t_s = [0.0, 10.0]", "t_s = [10.0, 0.0]", "modes[0].t_s[1]", "increase"),
        ("freq_hz = [20.0, 21.0]", "freq_hz = [20.0]", "modes[0].freq_hz", "has 1 values"),
        ("lox = [0.5, 0.5]", "oxy = [0.5, 0.5]", "modes[0].shape_tank.oxy", "no such line"),
        ("c_star_m_s = 1720.0", "c_star_m_s = true", "engine.c_star_m_s", "True"),
        ("area_m2 = 0.049\n", "", "lines[0].area_m2", "missing"),
    ],
)
def test_errors_name_file_field_and_value(tmp_path, old, new, path, value):
    assert old in MINIMAL
    p = _write(tmp_path, MINIMAL.replace(old, new, 1))
    with pytest.raises(FeedError) as exc:
        load_feed(p)
    msg = str(exc.value)
    assert str(p) in msg and path in msg and value in msg, msg
    assert isinstance(exc.value, InputError)


def test_syntax_error_has_line(tmp_path):
    text = MINIMAL.replace("pump_gain = 1.3", "pump_gain = = 1.3")
    line = text.splitlines().index("pump_gain = = 1.3") + 1
    p = _write(tmp_path, text)
    with pytest.raises(FeedError, match=rf"line {line}\b"):
        load_feed(p)


def test_several_problems_reported_together(tmp_path):
    text = MINIMAL.replace("pump_gain = 1.3", "pump_gain = -1").replace(
        "area_m2 = 0.049", "area_m2 = 0")
    with pytest.raises(FeedError) as exc:
        load_feed(_write(tmp_path, text))
    assert len(exc.value.problems) == 2


def test_missing_file(tmp_path):
    with pytest.raises(FeedError, match="not found"):
        load_feed(tmp_path / "nope.toml")


def test_bubble_schedule_interpolates():
    feed = load_feed(str(H1))
    # schedule t = [0, 170, 230, 275] s, f_b = [33.5, 33.5, 23.8, 23.8] Hz
    assert feed.lines_at(200.0)[0].bubble_freq_hz == pytest.approx(33.5 + (23.8 - 33.5) * 0.5)
    assert feed.lines_at(200.0)[1].bubble_freq_hz == 9.9  # fuel: no schedule


def test_stability_map_lumped_matches_pencil():
    from lvctl.pogo import mode_damping, pogo_modes, pogo_pencil, stability_map

    feed = load_feed(str(H1))
    t, fb = [110.0, 135.0], [25.0, 33.5, 45.0]
    smap = stability_map(feed, "PMP-1", t, fb, lumped=True)
    mode = feed.mode("PMP-1")
    for i, ti in enumerate(t):
        ms = mode.at(ti)
        for k, f in enumerate(fb):
            lines = [ln.with_bubble_freq(f) for ln in feed.active_lines(mode, ti)]
            pen = pogo_pencil([ms], lines, feed.engine)
            ev = pogo_modes(pen).eigenvalues
            band = (ev.real > 0) & (np.abs(ev.imag / (2 * np.pi) / ms.freq_hz - 1) < 0.25)
            assert smap.band_unstable[i, k] == int(np.sum(band))
            assert smap.modal_damping[i, k] == pytest.approx(mode_damping(pen)[0].damping,
                                                             abs=1e-9)
    assert smap.band_unstable.max() > 0 and smap.band_unstable.min() == 0
