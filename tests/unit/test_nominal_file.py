"""Writing a [nominal] table into a vehicle file (tomlkit): layout kept, checked first."""

import re

import numpy as np
import pytest

from lvctl import examples
from lvctl.errors import VehicleError
from lvctl.vehicle import load_vehicle, write_nominal
from lvctl.vehicle.nominal_file import nominal_toml

BLOCK = re.compile(r"^\[nominal\].*?(?=^\[)", re.S | re.M)


def _nominal(v, scale=1.0):
    n = v.nominal
    return {"t_s": n.t_s, "altitude_m": n.altitude_m, "speed_m_s": n.speed_m_s,
            "gamma_rad": n.gamma_rad, "mach": n.mach,
            "q_Pa": [scale * q for q in n.q_Pa], "downrange_m": n.downrange_m}


def test_replacing_the_table_keeps_every_other_line():
    text = examples.path("saturn_v_class").read_text()
    v = examples.load("saturn_v_class")
    new, edited = nominal_toml(text, _nominal(v, 0.5), comment="test run")
    assert BLOCK.sub("", new) == BLOCK.sub("", text)
    assert "[nominal] # test run" in new or "[nominal]  # test run" in new
    np.testing.assert_allclose(edited.nominal.q_Pa, 0.5 * np.asarray(v.nominal.q_Pa),
                               rtol=1e-8, err_msg="9 significant digits are written")
    assert edited.stages == v.stages and edited.mission == v.mission


def test_a_file_without_the_table_gets_one(tmp_path):
    v = examples.load("saturn_v_class")
    text = BLOCK.sub("", examples.path("saturn_v_class").read_text())
    p = tmp_path / "v.toml"
    p.write_text(text)
    assert load_vehicle(p).nominal is None
    out = write_nominal(p, _nominal(v), comment="added")
    assert out.nominal == load_vehicle(p).nominal
    assert p.read_text().startswith(text.rstrip("\n").split("\n")[0])
    np.testing.assert_allclose(out.nominal.t_s, v.nominal.t_s, rtol=1e-9)


def test_bad_table_is_refused_and_the_file_left_alone(tmp_path):
    v = examples.load("saturn_v_class")
    p = tmp_path / "v.toml"
    text = examples.path("saturn_v_class").read_text()
    p.write_text(text)
    bad = _nominal(v)
    bad["q_Pa"] = list(bad["q_Pa"])
    bad["q_Pa"][3] = float("nan")
    with pytest.raises(VehicleError, match=r"nominal\.q_Pa: not finite") as err:
        write_nominal(p, bad, comment="x")
    assert str(p) in str(err.value)
    short = _nominal(v)
    short["mach"] = short["mach"][:-1]
    with pytest.raises(VehicleError, match=r"nominal\.mach"):
        write_nominal(p, short, comment="x")
    assert p.read_text() == text and list(tmp_path.iterdir()) == [p]


def test_another_vehicle_is_refused(tmp_path):
    p = tmp_path / "h1.toml"
    p.write_text(examples.path("h1_class").read_text())
    v = examples.load("saturn_v_class")
    with pytest.raises(VehicleError, match="another vehicle"):
        write_nominal(p, _nominal(v), comment="x", vehicle=v)
