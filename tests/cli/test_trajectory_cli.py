"""``lvctl optimise-pitch``: exit codes, outputs, nothing written on failure."""

import re

import numpy as np

from lvctl import examples
from lvctl.cli.main import main
from lvctl.io import read_table, write_table
from lvctl.vehicle import load_vehicle

_NOMINAL_BLOCK = re.compile(r"^\[nominal\].*?(?=^\[)", re.S | re.M)

ARGS = ["saturn_v_class", "--n-intervals", "40", "--target-altitude-m", "72800",
        "--target-speed-m-s", "2270", "--target-gamma-deg", "34.3775"]


def test_cli_writes_program_plot_and_nodes(tmp_path, capsys):
    out, nodes, png = tmp_path / "pitch.csv", tmp_path / "nodes.csv", tmp_path / "asc.png"
    wind = tmp_path / "wind.csv"
    # the mean wind of test_trajectory_optimise.py: the same compiled kernels serve both
    write_table(wind, {"altitude_m": [0.0, 3000.0, 8000.0, 11000.0, 14000.0, 20000.0, 30000.0],
                       "wind_m_s": [0.0, -5.0, -18.0, -25.0, -18.0, -8.0, 0.0]})
    vfile = tmp_path / "my_saturn.toml"
    original = examples.path("saturn_v_class").read_text()
    vfile.write_text(original)
    code = main(["optimise-pitch", str(vfile), *ARGS[1:], "--wind", str(wind), "--out", str(out),
                 "--nodes-out", str(nodes), "--plot", str(png), "--nominal-into", str(vfile)])
    assert code == 0
    tab = read_table(out, required=("time_s", "pitch_rate_cmd_deg_s", "alpha_deg", "q_Pa"))
    assert abs(tab["altitude_m"][-1] - 72800.0) < 1e-3, "the last row is the cutoff state"
    assert png.stat().st_size > 1000 and nodes.exists()
    assert "cutoff" in capsys.readouterr().out
    # the design mean wind rides with the program (the loads are about it)
    from lvctl.models import read_design_wind

    w_tab = read_table(wind)
    np.testing.assert_allclose(tab["design_wind_m_s"], np.interp(
        tab["altitude_m"], w_tab["altitude_m"], w_tab["wind_m_s"]), rtol=0, atol=1e-9)
    h, w = read_design_wind(out)
    assert np.all(np.diff(h) > 0) and h.size > 10
    # --nominal-into: every line outside [nominal] unchanged (comments = provenance)
    edited = vfile.read_text()
    assert _NOMINAL_BLOCK.sub("", edited) == _NOMINAL_BLOCK.sub("", original)
    header = edited.splitlines()[edited.splitlines().index(next(
        ln for ln in edited.splitlines() if ln.startswith("[nominal]")))]
    assert "lvctl optimise-pitch" in header and "wind.csv" in header, header
    # the table is the optimised trajectory (9 significant digits), lift-off row dropped
    nom = load_vehicle(vfile).nominal
    moving = tab["speed_m_s"] > 1e-3
    last = np.append(np.diff(tab["time_s"]) > 1e-9, True)
    keep = moving & last
    assert np.allclose(nom.t_s, tab["time_s"][keep], rtol=1e-8, atol=0.0)
    assert np.allclose(nom.altitude_m, tab["altitude_m"][keep], rtol=1e-8, atol=1e-6)
    assert np.allclose(nom.q_Pa, tab["q_Pa"][keep], rtol=1e-8, atol=1e-6)
    # the analyses fly it: a schedule along it equals one along --trajectory
    g1, g2 = tmp_path / "g1.csv", tmp_path / "g2.csv"
    assert main(["schedule", str(vfile), "--slices", "6", "--out", str(g1)]) == 0
    assert main(["schedule", str(vfile), "--slices", "6", "--trajectory", str(out),
                 "--out", str(g2)]) == 0
    a, b = read_table(g1), read_table(g2)
    for col in a.columns:
        assert np.allclose(a[col], b[col], rtol=1e-5, atol=1e-9), col


def test_nominal_into_another_vehicle_exits_2_before_solving(tmp_path, capsys):
    other = tmp_path / "h1.toml"
    text = examples.path("h1_class").read_text()
    other.write_text(text)
    out = tmp_path / "pitch.csv"
    assert main(["optimise-pitch", *ARGS, "--out", str(out), "--nominal-into", str(other)]) == 2
    err = capsys.readouterr().err
    assert f"--nominal-into {other}" in err and "another vehicle" in err, err
    assert "solver" not in err and not out.exists() and other.read_text() == text


def test_nominal_into_a_bundled_name_exits_2(tmp_path, capsys):
    out = tmp_path / "pitch.csv"
    assert main(["optimise-pitch", *ARGS, "--out", str(out),
                 "--nominal-into", "saturn_v_class"]) == 2
    err = capsys.readouterr().err
    assert "--nominal-into saturn_v_class" in err and "bundled vehicle is not edited" in err, err
    assert "solver" not in err and not out.exists()


def test_cli_bad_wind_column_exits_2(tmp_path, capsys):
    wind = tmp_path / "wind.csv"
    write_table(wind, {"altitude_m": [0, 5000], "speed_m_s": [0, 5]})
    out = tmp_path / "pitch.csv"
    assert main(["optimise-pitch", *ARGS, "--wind", str(wind), "--out", str(out)]) == 2
    assert "wind_m_s" in capsys.readouterr().err
    assert not out.exists()


def test_cli_decreasing_wind_altitude_exits_2(tmp_path, capsys):
    wind = tmp_path / "wind.csv"
    wind.write_text("altitude_m,wind_m_s\n0,0\n5000,3\n4000,4\n")
    out = tmp_path / "pitch.csv"
    assert main(["optimise-pitch", *ARGS, "--wind", str(wind), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "altitude_m" in err and "line" in err
    assert not out.exists()


def test_cli_infeasible_target_exits_3_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "pitch.csv"
    code = main(["optimise-pitch", "saturn_v_class", "--n-intervals", "40",
                 "--target-speed-m-s", "4000", "--target-gamma-deg", "34.4", "--out", str(out)])
    assert code == 3
    err = capsys.readouterr().err
    assert "solver status" in err and "worst constraint" in err
    assert not out.exists()
