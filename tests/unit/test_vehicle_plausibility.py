"""A vehicle that cannot fly is refused with the field and the value, not flown."""

from __future__ import annotations

import re

import pytest

from lvctl import examples
from lvctl.errors import VehicleError
from lvctl.vehicle import load_vehicle

BASE = examples.path("saturn_v_class").read_text()


def _edit(tmp_path, pattern, repl, count=1):
    text, n = re.subn(pattern, repl, BASE, count=count, flags=re.M)
    assert n == count, pattern
    p = tmp_path / "v.toml"
    p.write_text(text)
    return p


def test_thrust_to_weight_below_one_is_refused(tmp_path):
    m = re.search(r"^thrust_sl_N = ([0-9.e+]+)", BASE, re.M)
    low = float(m.group(1)) * 0.3  # T/W 1.25 -> 0.375
    p = _edit(tmp_path, r"^thrust_sl_N = [0-9.e+]+", f"thrust_sl_N = {low!r}")
    with pytest.raises(VehicleError, match=r"stages\[0\]\.thrust_sl_N.*thrust-to-weight at "
                                           r"lift-off is 0\.375"):
        load_vehicle(p)


def test_body_far_longer_than_its_beam_is_refused(tmp_path):
    p = _edit(tmp_path, r"^length_m = [0-9.e+]+", "length_m = 1e300")
    with pytest.raises(VehicleError, match=r"geometry\.length_m.*longer than any launch vehicle"):
        load_vehicle(p)


def test_mass_falling_after_burnout_is_refused(tmp_path):
    # burnout at 100 s while the mass table keeps falling until 150.45 s
    p = _edit(tmp_path, r"^t_burnout_s = 150\.45", "t_burnout_s = 100.0")
    want = r"mass_kg\[\d+\]: the mass falls from 1431078\.1 kg at 100(\.0)? s after burnout"
    with pytest.raises(VehicleError, match=want):
        load_vehicle(p)


def test_bundled_vehicles_are_plausible():
    for name in examples.names():
        load_vehicle(name)
