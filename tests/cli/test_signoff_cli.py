"""``lvctl stability`` and ``lvctl filter-design``: exit codes, report files."""

from __future__ import annotations

import numpy as np
import pytest

from lvctl import examples
from lvctl.autopilot import design_schedule, rigid_coefficients
from lvctl.cli.main import main
from lvctl.io import read_table

ACC_FILTER = """format = "lvctl-filter"
version = 1
sample_time_s = 0.025
[[channels.a_acc]]
kind = "low_pass_2"
freq_hz = 0.3
damping = 0.7
"""


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("signoff")
    v = examples.load("saturn_v_class")
    t = np.linspace(1.0, 150.45, 12)
    s = design_schedule(rigid_coefficients(v, v.nominal, t), omega_c=0.8, zeta_c=0.5,
                        law="drift-minimum", accelerometer_station_m=v.sensors.accelerometer_m)
    s.to_csv(d / "gains.csv")
    (d / "acc.toml").write_text(ACC_FILTER)
    return d


RIGID = ["--modes", "0", "--no-slosh", "--slices", "4", "--no-plots"]


def test_requirements_met_exit_0_and_table(files, capsys):
    rep = files / "ok"
    rc = main(["stability", "saturn_v_class", "--schedule", str(files / "gains.csv"),
               "--filter", str(files / "acc.toml"), *RIGID, "--pm-deg", "12",
               "--report", str(rep)])
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "ALL REQUIREMENTS MET" in out
    tab = read_table(rep / "margins_nominal.csv", required=["time_s", "pm_deg", "meets"])
    assert tab.n_rows == 4 and np.all(tab["meets"] == 1)
    g = read_table(rep / "guidance.csv", required=["time_s", "spectral_radius"])
    assert np.all(g["spectral_radius"] < 1)


def test_requirement_failure_exit_1(files, capsys):
    # same design, default PM 30 deg: the rigid PM of the upper slices is about 16-22 deg
    rc = main(["stability", "saturn_v_class", "--schedule", str(files / "gains.csv"),
               "--filter", str(files / "acc.toml"), *RIGID, "--report", str(files / "fail")])
    out = capsys.readouterr().out
    assert rc == 1, out
    assert "REQUIREMENTS NOT MET" in out and "|PM|" in out


def test_flexible_unfiltered_fails_and_writes_plots(files, capsys):
    rep = files / "flex"
    rc = main(["stability", "saturn_v_class", "--schedule", str(files / "gains.csv"),
               "--modes", "1", "--slices", "3", "--no-guidance", "--report", str(rep)])
    assert rc == 1
    for name in ("bode.png", "nyquist.png", "nichols.png", "summary.txt", "margins_nominal.csv"):
        assert (rep / name).stat().st_size > 0
    tab = read_table(rep / "margins_nominal.csv", required=["bending_1_gain_db"])
    assert np.all(tab["bending_1_gain_db"] > 0), "unfiltered first bending mode above 0 dB"


def test_bad_schedule_exit_2(files, capsys):
    bad = files / "bad.csv"
    bad.write_text("time_s,a0,a1_s,g2_s2_per_m\n0,1,1,0\n1,x,1,0\n")
    rc = main(["stability", "saturn_v_class", "--schedule", str(bad), *RIGID,
               "--report", str(files / "bad")])
    err = capsys.readouterr().err
    assert rc == 2 and "bad.csv" in err and "a0" in err, err
    assert not (files / "bad").exists(), "nothing written on bad input"


def test_bad_filter_exit_2(files, capsys):
    bad = files / "bad.toml"
    bad.write_text(ACC_FILTER.replace("damping = 0.7", "damping = -0.7"))
    rc = main(["stability", "saturn_v_class", "--schedule", str(files / "gains.csv"),
               "--filter", str(bad), *RIGID, "--report", str(files / "bad2")])
    err = capsys.readouterr().err
    assert rc == 2 and "bad.toml" in err and "damping" in err, err


def test_filter_design_cli_writes_a_readable_filter(files, capsys):
    out = files / "designed.toml"
    rc = main(["filter-design", "saturn_v_class", "--schedule", str(files / "gains.csv"),
               "--out", str(out), "--slices", "2", "--modes", "1", "--no-dispersions",
               "--maxiter", "2", "--popsize", "3", "--method", "windows"])
    text = capsys.readouterr().out
    assert rc in (0, 1), text
    from lvctl.design.filter_file import read_filter

    ff = read_filter(out)
    assert ff.forward and "a_acc" in ff.channels and ff.design["loops"] == 2
    assert rc == (0 if ff.design["meets"] else 1)
    rc2 = main(["stability", "saturn_v_class", "--schedule", str(files / "gains.csv"),
                "--filter", str(out), "--modes", "1", "--slices", "2", "--no-plots",
                "--no-guidance", "--report", str(files / "designed")])
    assert rc2 in (0, 1)


def test_filter_design_signoff_method(files, capsys):
    out = files / "designed2.toml"
    rc = main(["filter-design", "saturn_v_class", "--schedule", str(files / "gains.csv"),
               "--out", str(out), "--slices", "2", "--modes", "1", "--no-dispersions",
               "--maxiter", "2", "--popsize", "3", "--t-end", "144"])
    capsys.readouterr()
    from lvctl.design.filter_file import read_filter

    ff = read_filter(out)
    assert ff.channels["a_acc"][0].kind == "low_pass_1" and ff.design["method"] == "signoff"
    assert rc == (0 if ff.design["meets"] else 1)


def test_slosh_damping_option_and_the_filter_files_note(files, capsys):
    baffled = examples.path("saturn_v_class").with_name("saturn_v_filter_baffled.toml")
    common = ["stability", "saturn_v_class", "--schedule", str(files / "gains.csv"),
              "--filter", str(baffled), "--modes", "0", "--slices", "2", "--no-plots",
              "--no-guidance"]
    main([*common, "--report", str(files / "sd1")])
    cap = capsys.readouterr()
    # notes go to standard error, results to standard output
    assert "designed for slosh damping 0.02" in cap.err and "--slosh-damping 0.02" in cap.err
    assert "designed for slosh damping" not in cap.out
    main([*common, "--slosh-damping", "0.02", "--report", str(files / "sd2")])
    assert "designed for slosh damping" not in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:  # refused where the option is parsed
        main([*common, "--slosh-damping", "0", "--report", str(files / "sd3")])
    assert exc.value.code == 2
    assert "argument --slosh-damping: 0 must be > 0" in capsys.readouterr().err


def test_blended_filter_flies_its_second_gyro_and_blend_errors(files, capsys):
    blended = examples.path("saturn_v_class").with_name("saturn_v_filter_blended.toml")
    rep = files / "blend"
    main(["stability", "saturn_v_class", "--schedule", str(files / "gains.csv"),
          "--filter", str(blended), "--modes", "1", "--slices", "2", "--no-plots",
          "--no-guidance", "--dispersions", "--report", str(rep)])
    cap = capsys.readouterr()
    out = cap.out
    assert "blends a second rate gyro at 25 m" in cap.err, "a note, on standard error"
    for case in ("nominal", "low", "high", "nominal_w-", "high_w+"):
        assert f"case {case}:" in out and (rep / f"margins_{case}.csv").is_file(), case
    main(["stability", "saturn_v_class", "--schedule", str(files / "gains.csv"),
          "--filter", str(blended), "--modes", "1", "--slices", "2", "--no-plots",
          "--no-guidance", "--dispersions", "--blend-error", "0", "--report", str(rep / "b0")])
    assert "case nominal_w-" not in capsys.readouterr().out


def test_sign_off_along_an_optimised_trajectory(tmp_path, capsys):
    # a pitch program written by lvctl optimise-pitch (kept in tests/cli/bad_inputs) is
    # accepted by schedule and stability instead of the vehicle's [nominal]
    from pathlib import Path

    from lvctl.io import read_table
    from lvctl.models import read_trajectory

    pitch = Path(__file__).resolve().parent / "bad_inputs" / "saturn_v_class_trajectory.csv"
    gains = tmp_path / "g.csv"
    assert main(["schedule", "saturn_v_class", "--trajectory", str(pitch), "--slices", "20",
                 "--t-start", "5", "--out", str(gains)]) == 0
    rc = main(["stability", "saturn_v_class", "--schedule", str(gains), "--trajectory",
               str(pitch), "--slices", "3", "--t-start", "40", "--t-end", "90", "--no-plots",
               "--no-guidance", "--report", str(tmp_path / "r")])
    assert rc in (0, 1), capsys.readouterr().err
    tab = read_table(next((tmp_path / "r").glob("*margins*.csv")))
    assert list(tab.columns["time_s"]) == [40.0, 65.0, 90.0]
    # the slices fly the pitch program, not the nominal: the library's sign-off along
    # the same trajectory gives the table's margins, the nominal's others
    import numpy as np

    from lvctl import examples
    from lvctl.autopilot import GainSchedule
    from lvctl.signoff import vehicle_signoff

    v, g, t = examples.load("saturn_v_class"), GainSchedule.from_csv(gains), [40.0, 65.0, 90.0]
    along = vehicle_signoff(v, g, t, trajectory=read_trajectory(pitch), guidance=None)
    nominal = vehicle_signoff(v, g, t, guidance=None)
    pm = [s.min_pm_deg for s in along.nominal.slices]
    np.testing.assert_allclose(tab.columns["min_pm_deg"], np.minimum(pm, 999.0), rtol=1e-12,
                               err_msg="the CLI signed off along the given trajectory")
    assert [s.min_pm_deg for s in nominal.nominal.slices] != pm
    bad = tmp_path / "long.csv"
    text = pitch.read_text().splitlines()
    last = text[-1].split(",")
    last[0] = "1500"
    bad.write_text("\n".join(text + [",".join(last)]) + "\n")
    assert main(["stability", "saturn_v_class", "--schedule", str(gains), "--trajectory",
                 str(bad), "--report", str(tmp_path / "r2")]) == 2
    assert "beyond the powered flight of saturn_v_class" in capsys.readouterr().err
