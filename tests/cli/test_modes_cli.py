"""``lvctl modes``: the computed modes to a modal CSV, and back into a vehicle (in-process)."""

from __future__ import annotations

import copy
import tomllib

import numpy as np
import pytest
import tomli_w

from lvctl import examples
from lvctl.cli.main import main
from lvctl.models import mode_tables, slice_data
from lvctl.models.slices import structural_modes_at
from lvctl.vehicle import load_vehicle, read_modal_csv


@pytest.fixture(scope="module")
def saturn():
    return load_vehicle("saturn_v_class")


def _csv_vehicle(folder, csv_name="modes.csv"):
    d = copy.deepcopy(tomllib.loads(examples.path("saturn_v_class").read_text()))
    d["structure"] = {"modes_csv": csv_name}
    p = folder / "vehicle.toml"
    p.write_bytes(tomli_w.dumps(d).encode())
    return p


def test_modes_round_trip_through_a_vehicle_file(saturn, tmp_path, capsys):
    out = tmp_path / "modes.csv"
    assert main(["modes", "saturn_v_class", "--out", str(out)]) == 0
    said = capsys.readouterr().out
    assert "3 bending mode(s) at 6 time(s)" in said and str(out) in said
    modes = read_modal_csv(out)
    assert modes == mode_tables(saturn)  # the library's tables, bit for bit
    # independent reference: the beam's FE solution at 112.5 s
    ref = structural_modes_at(saturn, 112.5)
    assert [m.freq_hz[3] for m in modes] == ref.freq_hz.tolist()
    k = modes[0].x_m.index(saturn.sensors.rate_gyro_m)
    assert modes[0].slope_per_m[3][k] == float(ref.slope(np.array([61.2648]))[0, 0])
    # a vehicle with [structure] modes_csv = the file checks, and exports the same file
    veh = _csv_vehicle(tmp_path)
    assert main(["check", str(veh)]) == 0
    assert "3 tabulated mode(s)" in capsys.readouterr().out
    again = tmp_path / "again.csv"
    assert main(["modes", str(veh), "--out", str(again)]) == 0
    assert read_modal_csv(again) == modes
    # and its model equals the beam vehicle's at a tabulated time
    a = slice_data(saturn, [75.0], loads=False)
    b = slice_data(load_vehicle(veh), [75.0], loads=False)
    np.testing.assert_allclose(b.dphi_rate, a.dphi_rate, rtol=1e-12)
    np.testing.assert_allclose(b.mode_omega_rad_s, a.mode_omega_rad_s, rtol=1e-12)


def test_times_stations_and_mode_count(saturn, tmp_path, capsys):
    out = tmp_path / "m.csv"
    argv = ["modes", "saturn_v_class", "--times", "30", "60", "90", "--stations", "0",
            "41.7576", "61.2648", "96.012", "--n-modes", "2", "--out", str(out)]
    assert main(argv) == 0
    modes = read_modal_csv(out)
    assert [m.name for m in modes] == ["bending_1", "bending_2"]
    assert modes[1].t_s == (30.0, 60.0, 90.0)
    assert modes[1].x_m == (0.0, 41.7576, 61.2648, 96.012)
    assert modes[1].freq_hz[1] == structural_modes_at(saturn, 60.0, n_modes=2).freq_hz[1]
    assert "# vehicle: saturn_v_class" in out.read_text()


@pytest.mark.parametrize("args, says", [
    (["--times", "50", "20"], ["--times 50 20", "increase strictly", "20 after 50"]),
    (["--times", "20", "200"], ["--times 20 200", "t_s = 200 s", "0-150.45 s"]),
    (["--times", "nan"], ["--times", "nan", "finite"]),
    (["--times", "-5"], ["--times", "-5", ">= 0"]),
    (["--stations", "0", "120"], ["--stations 0 120", "120 m", "0-96.012 m"]),
    (["--stations", "10", "5"], ["--stations 10 5", "5 after 10"]),
    (["--stations", "10"], ["--stations 10", "at least 2"]),
    (["--n-modes", "0"], ["--n-modes", "0"]),
])
def test_bad_options_exit_2_naming_option_and_value(args, says, tmp_path, capsys):
    out = tmp_path / "m.csv"
    try:
        rc = main(["modes", "saturn_v_class", *args, "--out", str(out)])
    except SystemExit as exc:  # argparse: an option's type refused the value
        rc = exc.code
    err = capsys.readouterr().err
    assert rc == 2 and "Traceback" not in err and "internal error" not in err
    for s in says:
        assert s in err, (s, err)
    assert list(tmp_path.iterdir()) == []  # nothing written, no temporary file


def test_bad_vehicle_or_output_exits_2(tmp_path, capsys):
    assert main(["modes", str(tmp_path / "none.toml"), "--out", str(tmp_path / "m.csv")]) == 2
    assert "none.toml" in capsys.readouterr().err
    assert main(["modes", "saturn_v_class", "--out", str(tmp_path)]) == 2
    assert "is a folder" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_a_vehicle_with_a_bad_modes_csv_exits_2(tmp_path, capsys):
    out = tmp_path / "modes.csv"
    assert main(["modes", "saturn_v_class", "--out", str(out)]) == 0
    lines = out.read_text().splitlines()
    cells = lines[20].split(",")
    cells[3] = "1.2 Hz"
    lines[20] = ",".join(cells)
    out.write_text("\n".join(lines) + "\n")
    veh = _csv_vehicle(tmp_path)
    capsys.readouterr()
    for cmd in (["check", str(veh)], ["modes", str(veh), "--out", str(tmp_path / "x.csv")]):
        assert main(cmd) == 2
        err = capsys.readouterr().err
        assert str(veh) in err and "structure.modes_csv" in err and str(out) in err
        assert "line 21" in err and "'freq_hz'" in err and "'1.2 Hz'" in err
    assert not (tmp_path / "x.csv").exists()
