"""``lvctl optimise-pitch``: exit codes, outputs, nothing written on failure."""

from lvctl.cli.main import main
from lvctl.io import read_table, write_table

ARGS = ["saturn_v_class", "--n-intervals", "40", "--target-altitude-m", "72800",
        "--target-speed-m-s", "2270", "--target-gamma-deg", "34.3775"]


def test_cli_writes_program_plot_and_nodes(tmp_path, capsys):
    out, nodes, png = tmp_path / "pitch.csv", tmp_path / "nodes.csv", tmp_path / "asc.png"
    wind = tmp_path / "wind.csv"
    # the mean wind of test_trajectory_optimise.py: the same compiled kernels serve both
    write_table(wind, {"altitude_m": [0.0, 3000.0, 8000.0, 11000.0, 14000.0, 20000.0, 30000.0],
                       "wind_m_s": [0.0, -5.0, -18.0, -25.0, -18.0, -8.0, 0.0]})
    code = main(["optimise-pitch", *ARGS, "--wind", str(wind), "--out", str(out),
                 "--nodes-out", str(nodes), "--plot", str(png)])
    assert code == 0
    tab = read_table(out, required=("time_s", "pitch_rate_cmd_deg_s", "alpha_deg", "q_Pa"))
    assert abs(tab["altitude_m"][-1] - 72800.0) < 1e-3, "the last row is the cutoff state"
    assert png.stat().st_size > 1000 and nodes.exists()
    assert "cutoff" in capsys.readouterr().out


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
