"""Filter files (TOML): round trip and validation messages naming file, field and value."""

from __future__ import annotations

import numpy as np
import pytest

from lvctl.errors import InputError
from lvctl.filters import cascade, lead_lag, low_pass_2, notch
from lvctl.design.filter_file import FilterFile, FilterSection, read_filter, write_filter
from lvctl.stability import loop_response


def _ff():
    return FilterFile(
        name="demo",
        forward=(FilterSection("low_pass_2", {"freq_hz": 0.9, "damping": 0.3}),
                 FilterSection("notch", {"freq_hz": 5.0, "depth_db": -20.0, "width_hz": 1.0}),
                 FilterSection("lead_lag", {"max_phase_deg": 20.0, "at_hz": 0.3}),
                 FilterSection("tf", {"num": [1.0], "den": [0.01, 1.0]})),
        channels={"a_acc": (FilterSection("low_pass_2", {"freq_hz": 0.25, "damping": 0.7}),)},
        sample_time_s=0.025, prewarp_hz=1.0, design={"worst_slack": -0.5, "note": "x"})


def test_round_trip_gives_the_same_filters(tmp_path):
    p = write_filter(tmp_path / "f.toml", _ff())
    back = read_filter(p)
    assert back.sample_time_s == 0.025 and back.prewarp_hz == 1.0 and back.name == "demo"
    assert back.design == {"worst_slack": -0.5, "note": "x"}
    ref = cascade(low_pass_2(freq_hz=0.9, damping=0.3),
                  notch(freq_hz=5.0, depth_db=-20.0, width_hz=1.0),
                  lead_lag(max_phase_deg=20.0, at_hz=0.3))
    f = np.geomspace(0.01, 20, 300)
    ours = loop_response(back.forward_filter(), f)
    expected = loop_response(ref, f) / (1 + 0.01j * 2 * np.pi * f)
    assert np.max(np.abs(ours / expected - 1)) < 1e-12
    acc = back.channel_filters()["a_acc"]
    assert np.allclose(loop_response(acc, f), loop_response(low_pass_2(freq_hz=0.25,
                                                                       damping=0.7), f))


@pytest.mark.parametrize("text, needle", [
    ('format = "lvctl-filter"\nversion = 1\n[[forward]]\nkind = "notch"\nfreq_hz = -3.0\n'
     'depth_db = -10.0\nwidth_hz = 1.0\n', "forward[0]"),
    ('format = "lvctl-filter"\nversion = 1\n[[forward]]\nkind = "low_pass_9"\n', "low_pass_9"),
    ('format = "lvctl-filter"\nversion = 1\n[[forward]]\nkind = "low_pass_2"\nfreq_hz = 1.0\n',
     "damping"),
    ('format = "lvctl-filter"\nversion = 1\n[[forward]]\nkind = "low_pass_2"\nfreq_hz = "a"\n'
     'damping = 0.5\n', "freq_hz = 'a'"),
    ('format = "lvctl-filter"\nversion = 2\n', "version = 2"),
    ('format = "other"\nversion = 1\n', "format = 'other'"),
    ('format = "lvctl-filter"\nversion = 1\nsample_time_s = -0.1\n', "sample_time_s = -0.1"),
    ('format = "lvctl-filter"\nversion = 1\n[[channels.gps]]\nkind = "low_pass_1"\n'
     'corner_hz = 1.0\n', "channels.gps"),
    ('format = "lvctl-filter"\nversion = 1\ncolour = 1\n', "colour"),
    ('format = "lvctl-filter"\nversion = 1\n[[forward]\n', "TOML syntax error"),
])
def test_bad_files_name_file_field_and_value(tmp_path, text, needle):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(InputError) as exc:
        read_filter(p)
    msg = str(exc.value)
    assert str(p) in msg and needle in msg, msg


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match=r"none\.toml: no such file"):
        read_filter(tmp_path / "none.toml")


def test_rate_blend_round_trip_and_flown_on(tmp_path):
    from lvctl import examples
    from lvctl.vehicle import RateBlend

    b = RateBlend(station_m=25.0, t_s=(0.0, 75.0, 150.45), weight=(0.6, 0.58, 0.45))
    ff = FilterFile(name="f", forward=(FilterSection("low_pass_2", {"freq_hz": 3.0,
                                                                   "damping": 0.5}),),
                    rate_blend=b)
    back = read_filter(write_filter(tmp_path / "f.toml", ff))
    assert back.rate_blend == b, "station, times and weights survive the file"
    v = examples.load("saturn_v_class")
    assert back.flown_on(v).sensors.rate_blend == b and v.sensors.rate_blend is None
    assert read_filter(write_filter(tmp_path / "g.toml", FilterFile(name="g"))).flown_on(v) is v


@pytest.mark.parametrize("table, needle", [
    ('station_m = 25.0\nt_s = [0.0, 1.0]\n', "missing fields ['weight']"),
    ('station_m = "aft"\nt_s = [0.0]\nweight = [0.5]\n', "station_m = 'aft'"),
    ('station_m = 25.0\nt_s = [0.0, 1.0]\nweight = [0.5]\n', "t_s has 2 entries, weight 1"),
    ('station_m = 25.0\nt_s = [1.0, 0.0]\nweight = [0.5, 0.5]\n', "must increase"),
    ('station_m = 25.0\nt_s = [0.0]\nweight = [0.5]\ngain = 2\n', "unknown fields ['gain']"),
])
def test_bad_rate_blend_names_the_field(tmp_path, table, needle):
    p = tmp_path / "b.toml"
    p.write_text(f'format = "lvctl-filter"\nversion = 1\n[rate_blend]\n{table}')
    with pytest.raises(InputError, match="rate_blend") as e:
        read_filter(p)
    assert needle in str(e.value) and str(p) in str(e.value)
