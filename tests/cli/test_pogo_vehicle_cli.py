"""``lvctl pogo`` with the modes from the vehicle (in-process)."""

import numpy as np
import pytest

from lvctl.cli.main import main
from lvctl.examples import load
from lvctl.io.table import read_table
from lvctl.models.slices import beam_running_mass
from lvctl.modes import axial_modes
from lvctl.pogo.vehicle_modes import bundled_feed_path

FAST = ["--times", "2", "--map-times", "2", "--map-bubbles", "2", "--no-plots"]


def test_saturn_with_bundled_feed(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["pogo", "saturn_v_class", "--out", str(out), *FAST[:-1]]) == 0
    assert "from the vehicle" in capsys.readouterr().out
    for png in ("vehicle_modes", "nyquist_L1", "map_L1"):
        assert (out / f"{png}.png").stat().st_size > 1000
    vm = read_table(out / "vehicle_modes.csv")
    assert vm.meta["modes_from"] == "vehicle" and vm.meta["modes"] == "L1,L2"
    assert vm.meta["feed"] == bundled_feed_path("saturn_v_class")
    assert vm.n_rows == 2 * 10  # two modes at the feed file's ten times
    # independent: the vehicle's rod modes at 120 s straight from lvctl.modes
    v = load("saturn_v_class")
    b = v.structure.beam
    ms = axial_modes(b.x_m, b.EA_N, beam_running_mass(v, 120.0), n_modes=2)
    for i in range(2):
        row = (vm["mode_index"] == i) & (vm["time_s"] == 120.0)
        assert vm["freq_hz"][row][0] == pytest.approx(ms.frequencies_hz[i], rel=1e-9)
        assert vm["generalized_mass_kg"][row][0] == pytest.approx(ms.generalized_mass_kg[i],
                                                                  rel=1e-9)
        assert vm["shape_tank_lox"][row][0] == pytest.approx(float(ms.shape(18.2)[i]), rel=1e-9)
    np.testing.assert_array_equal(vm["shape_engine"], 1.0)
    np.testing.assert_array_equal(vm["damping"], 0.02)  # the feed file's [vehicle_modes]
    for name in ("L1", "L2"):
        t = read_table(out / f"stability_{name}.csv")
        assert t.meta["vehicle_name"] == "saturn_v_class" and t.meta["lines"] == "lox,fuel"
        assert t.n_rows == 2
    st = read_table(out / "stability_L1.csv")
    np.testing.assert_allclose(st["time_s"], [0.0, 144.0])
    assert st["observed_pogo"].tolist() == [0.0, 0.0]  # Apollo 6 window 110-140 s


def test_h1_class_uses_the_feed_files_modes(tmp_path):
    out = tmp_path / "out"
    assert main(["pogo", "h1_class", "--out", str(out), *FAST]) == 0
    b = read_table(out / "bubble_frequencies.csv")
    assert b.meta["modes_from"] == "feed" and b.meta["modes"] == "PMP-1,PMP-2,MP"
    assert not (out / "vehicle_modes.csv").exists()


def test_bad_vehicle_file_exits_2(tmp_path, capsys):
    bad = tmp_path / "veh.toml"
    bad.write_text('schema_version = 1\nname = "x"\n')
    feed = bundled_feed_path("saturn_v_class")
    rc = main(["pogo", str(bad), "--feed", feed, "--out", str(tmp_path / "o"), *FAST])
    assert rc == 2
    err = capsys.readouterr().err
    assert "veh.toml" in err and "geometry" in err, err
    # even when the feed file gives the modes, a vehicle file is validated
    h1 = bundled_feed_path("h1_class")
    assert main(["pogo", str(bad), "--feed", h1, "--out", str(tmp_path / "o2"), *FAST]) == 2


def test_unknown_vehicle_without_feed_modes_exits_2(tmp_path, capsys):
    feed = bundled_feed_path("saturn_v_class")
    rc = main(["pogo", "atlas", "--feed", feed, "--out", str(tmp_path / "o"), *FAST])
    assert rc == 2
    assert "no such file or bundled vehicle" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_feed_required_without_bundled_one(tmp_path, capsys):
    rc = main(["pogo", "uniform_beam", "--out", str(tmp_path / "o"), *FAST])
    assert rc == 2
    err = capsys.readouterr().err
    assert "--feed" in err and "saturn_v_class" in err
