"""``lvctl schedule`` end to end."""

import numpy as np
import pytest

from lvctl.autopilot import GainSchedule, design_schedule, rigid_coefficients
from lvctl.cli.main import main as cli
from lvctl import examples


def test_schedule_cli_writes_the_designed_schedule(tmp_path, capsys):
    out = tmp_path / "gains.csv"
    rc = cli(["schedule", "saturn_v_class", "--slices", "40", "--omega-c", "0.9",
              "--zeta-c", "0.6", "--out", str(out)])
    assert rc == 0, capsys.readouterr().err
    assert out.exists() and out.with_suffix(".png").exists()
    s = GainSchedule.from_csv(out)
    v = examples.load("saturn_v_class")
    t = np.linspace(v.nominal.t_s[0], v.nominal.t_s[-1], 40)
    ref = design_schedule(rigid_coefficients(v, None, t), omega_c=0.9, zeta_c=0.6,
                          law="drift-minimum", accelerometer_station_m=v.sensors.accelerometer_m)
    assert s.same_as(ref), "the CLI writes what the API designs"
    assert "drift-minimum schedule at 40 slices" in capsys.readouterr().out


def test_schedule_cli_target_table_and_trajectory_csv(tmp_path):
    v = examples.load("saturn_v_class")
    nom = v.nominal
    traj = tmp_path / "traj.csv"
    from lvctl.io import write_table

    write_table(traj, {"time_s": nom.t_s, "altitude_m": nom.altitude_m,
                       "speed_m_s": nom.speed_m_s, "gamma_deg": np.degrees(nom.gamma_rad)})
    out = tmp_path / "g.csv"
    rc = cli(["schedule", "saturn_v_class", "--trajectory", str(traj), "--law", "attitude",
              "--omega-c", "0.7", "1.0", "--zeta-c", "0.5", "0.6", "--t-table", "0", "150",
              "--slices", "20", "--out", str(out)])
    assert rc == 0
    s = GainSchedule.from_csv(out)
    assert np.all(s.g2_s2_per_m == 0.0), "attitude law has no accelerometer gain"
    assert s.omega_c_rad_s[0] == pytest.approx(0.7 + 0.3 * s.t_s[0] / 150, rel=1e-9)


@pytest.mark.parametrize("argv, text", [
    (["--omega-c", "0.7", "1.0"], "--t-table"),
    (["--law", "alpha"], "b0"),
    (["--slices", "1"], "argument --slices: 1 is not an integer in [2, 100000]"),
    (["--t-start", "-50"], "--t-start -50 and --t-end 150.45 s must satisfy 1 <= --t-start"),
])
def test_schedule_cli_bad_options_exit_2(tmp_path, capsys, argv, text):
    try:
        rc = cli(["schedule", "saturn_v_class", "--out", str(tmp_path / "x.csv"), *argv])
    except SystemExit as exc:  # argparse refuses the option where it is parsed
        rc = exc.code
    assert rc == 2
    assert text in capsys.readouterr().err
    assert not (tmp_path / "x.csv").exists()


def test_schedule_cli_bad_trajectory_csv(tmp_path, capsys):
    bad = tmp_path / "t.csv"
    bad.write_text("time_s,altitude_m\n0,0\n1,10\n")
    rc = cli(["schedule", "saturn_v_class", "--trajectory", str(bad), "--out",
              str(tmp_path / "x.csv")])
    assert rc == 2 and "speed_m_s" in capsys.readouterr().err
