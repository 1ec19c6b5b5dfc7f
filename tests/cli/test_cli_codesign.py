"""``lvctl codesign`` and ``lvctl schedule --targets`` end to end."""

import numpy as np
import pytest

from lvctl import examples
from lvctl.autopilot import GainSchedule, design_schedule, rigid_coefficients
from lvctl.cli.main import main as cli
from lvctl.errors import InputError
from lvctl.design.filter_file import FilterFile, ScheduleTargets, read_filter, write_filter


def test_codesign_writes_a_filter_with_its_schedule_and_the_schedule(tmp_path, capsys):
    out, gains = tmp_path / "f.toml", tmp_path / "g.csv"
    rc = cli(["codesign", "saturn_v_class", "--out", str(out), "--schedule-out", str(gains),
              "--slices", "3", "--design-slices", "2", "--rounds", "1", "--no-dispersions",
              "--knots", "1", "150", "--maxiter", "1",
              "--popsize", "1", "--polish", "5", "--schedule-slices", "12", "--quiet"])
    assert rc in (0, 1), capsys.readouterr().err
    ff = read_filter(out)
    assert ff.schedule is not None and ff.schedule.law == "attitude"
    assert ff.schedule.t_s == (1.0, 150.0)
    s = GainSchedule.from_csv(gains)
    v = examples.load("saturn_v_class")
    t = np.linspace(1.0, v.nominal.t_s[-1], 12)
    ref = design_schedule(rigid_coefficients(v, None, t), omega_c=ff.schedule.omega_rule(),
                          zeta_c=ff.schedule.zeta_rule(), law="attitude", fit=None)
    assert s.same_as(ref), "the schedule written is the one the filter file's targets give"
    text = capsys.readouterr().out
    assert "worst slack" in text and ("meets" in text or "does NOT meet" in text)
    # lvctl schedule --targets reproduces it
    g2 = tmp_path / "g2.csv"
    assert cli(["schedule", "saturn_v_class", "--targets", str(out), "--slices", "12",
                "--t-start", "1", "--out", str(g2)]) == 0
    assert GainSchedule.from_csv(g2).same_as(ref), "--targets keeps the slice designs"
    # a second search seeded from the first file (--start) keeps its point or improves it
    out2 = tmp_path / "f2.toml"
    rc = cli(["codesign", "saturn_v_class", "--out", str(out2), "--schedule-out",
              str(tmp_path / "g3.csv"), "--start", str(out), "--slices", "3",
              "--design-slices", "3", "--rounds", "0", "--no-dispersions", "--knots", "1", "150",
              "--maxiter", "1", "--popsize", "1", "--polish", "5", "--quiet"])
    assert rc in (0, 1)
    ws1, ws2 = (read_filter(x).design["worst_slack"] for x in (out, out2))
    # elitist search from the same point on the same grid; the objective caps the slack at
    # 0.2 and trades at most 0.02 * 180/90 = 0.04 of it for less filter lag
    assert ws2 >= min(ws1, 0.2) - 0.04 - 1e-9, (ws1, ws2)


def test_schedule_targets_round_trip_and_errors(tmp_path, capsys):
    tg = ScheduleTargets(law="drift-minimum", t_s=(1.0, 70.0, 150.0),
                         omega_c_rad_s=(0.6, 0.9, 0.6), zeta_c=(0.5, 0.6, 0.5))
    p = write_filter(tmp_path / "f.toml", FilterFile(name="x", schedule=tg))
    back = read_filter(p).schedule
    assert back.to_dict() == tg.to_dict()
    assert back.omega_rule()(35.5) == pytest.approx(0.75, abs=1e-12), "linear between knots"
    with pytest.raises(InputError, match="zeta_c"):
        ScheduleTargets(law="attitude", t_s=(1.0,), omega_c_rad_s=(0.5,), zeta_c=(1.2,))
    with pytest.raises(InputError, match="t_s"):
        ScheduleTargets(law="attitude", t_s=(5.0, 1.0), omega_c_rad_s=(0.5, 0.5),
                        zeta_c=(0.5, 0.5))
    bad = tmp_path / "bad.toml"
    bad.write_text('format = "lvctl-filter"\nversion = 1\n[schedule]\nlaw = "attitude"\n'
                   't_s = [1.0, 2.0]\nomega_c_rad_s = [0.5]\nzeta_c = [0.5, 0.5]\n')
    with pytest.raises(InputError, match=r"bad\.toml: schedule\.omega_c_rad_s"):
        read_filter(bad)
    nofile = write_filter(tmp_path / "n.toml", FilterFile(name="n"))
    assert cli(["schedule", "saturn_v_class", "--targets", str(nofile), "--out",
                str(tmp_path / "o.csv")]) == 2, "a filter file without [schedule] is bad input"
    assert not (tmp_path / "o.csv").exists(), "nothing written"
    assert "needs a [schedule] table" in capsys.readouterr().err


def test_codesign_records_the_slosh_damping_it_designed_for(tmp_path, capsys):
    out = tmp_path / "f.toml"
    rc = cli(["codesign", "saturn_v_class", "--out", str(out), "--schedule-out",
              str(tmp_path / "g.csv"), "--slices", "2", "--design-slices", "2", "--rounds", "0",
              "--no-dispersions", "--knots", "1", "150", "--maxiter", "1", "--popsize", "1",
              "--polish", "2", "--schedule-slices", "6", "--slosh-damping", "0.02", "--quiet"])
    assert rc in (0, 1), capsys.readouterr().err
    assert read_filter(out).design["slosh_damping"] == 0.02
    with pytest.raises(SystemExit) as exc:  # refused where the option is parsed
        cli(["codesign", "saturn_v_class", "--out", str(tmp_path / "x.toml"), "--schedule-out",
             str(tmp_path / "x.csv"), "--slosh-damping", "1.5", "--quiet"])
    assert exc.value.code == 2
    assert "argument --slosh-damping: 1.5 must be < 1" in capsys.readouterr().err
    assert not (tmp_path / "x.toml").exists(), "nothing written on bad input"


def _scaled_trajectory(tmp_path, v, q_scale):
    """The vehicle's nominal as an optimise-pitch style CSV, with q scaled (another flight)."""
    from lvctl.io import write_table

    n = v.nominal
    path = tmp_path / "pitch.csv"
    write_table(path, {"time_s": n.t_s, "altitude_m": n.altitude_m, "speed_m_s": n.speed_m_s,
                       "gamma_deg": np.degrees(n.gamma_rad), "mach": n.mach,
                       "q_Pa": q_scale * np.asarray(n.q_Pa)})
    return path


def test_codesign_and_filter_design_fly_trajectory(tmp_path, capsys):
    """--trajectory: the schedule is designed along that trajectory, not the [nominal]."""
    from lvctl.models import read_trajectory

    v = examples.load("saturn_v_class")
    pitch = _scaled_trajectory(tmp_path, v, 0.8)
    out, gains = tmp_path / "f.toml", tmp_path / "g.csv"
    rc = cli(["codesign", "saturn_v_class", "--trajectory", str(pitch), "--out", str(out),
              "--schedule-out", str(gains), "--slices", "3", "--design-slices", "2",
              "--rounds", "0", "--no-dispersions", "--knots", "1", "150", "--maxiter", "1",
              "--popsize", "1", "--polish", "2", "--schedule-slices", "8", "--quiet"])
    assert rc in (0, 1), capsys.readouterr().err
    ff = read_filter(out)
    t = np.linspace(1.0, v.nominal.t_s[-1], 8)
    traj = read_trajectory(pitch)
    kw = dict(omega_c=ff.schedule.omega_rule(), zeta_c=ff.schedule.zeta_rule(),
              law="attitude", fit=None)
    along = design_schedule(rigid_coefficients(v, traj, t), **kw)
    nominal = design_schedule(rigid_coefficients(v, None, t), **kw)
    s = GainSchedule.from_csv(gains)
    assert s.same_as(along), "the schedule is the design along --trajectory"
    assert not s.same_as(nominal), "and differs from the one along [nominal] (q is 0.8 x)"
    # filter-design takes it too; a trajectory beyond the powered flight is refused first
    bad = tmp_path / "long.csv"
    bad.write_text("time_s,altitude_m,speed_m_s\n0.0,0.0,1.0\n400.0,9.0e4,3000.0\n")
    assert cli(["filter-design", "saturn_v_class", "--schedule", str(gains),
                "--trajectory", str(bad), "--out", str(tmp_path / "x.toml")]) == 2
    err = capsys.readouterr().err
    assert str(bad) in err and "beyond the powered flight" in err, err
    assert not (tmp_path / "x.toml").exists()


_SMALL = ["--slices", "4", "--design-slices", "2", "--no-dispersions", "--knots", "1", "150",
          "--schedule-slices", "8"]


def test_time_budget_writes_the_best_design_so_far(tmp_path, capsys):
    out, gains = tmp_path / "f.toml", tmp_path / "g.csv"
    rc = cli(["codesign", "saturn_v_class", "--out", str(out), "--schedule-out", str(gains),
              *_SMALL, "--maxiter", "50", "--popsize", "2", "--time-budget-s", "0.01"])
    cap = capsys.readouterr()
    assert rc in (0, 1), cap.err
    ff = read_filter(out)
    assert ff.design["stopped"] == "time budget"
    # stopped right after the first generation (0.01 s is less than one): no polish, no
    # second generation, the evaluations those of generation 1
    import re

    n1 = int(re.search(r"generation 1/50: (\d+) evaluations", cap.err).group(1))
    assert ff.design["evaluations"] == n1 and "generation 2/50" not in cap.err, cap.err
    assert "s of search left" in cap.err
    assert f"continue with --start {out}" in cap.out


def test_ctrl_c_writes_the_best_design_so_far_and_exits_130(tmp_path):
    import os
    import signal
    import subprocess
    import sys
    from pathlib import Path

    exe = Path(sys.executable).with_name("lvctl")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "lvctl.cli.main"]
    out, gains = tmp_path / "f.toml", tmp_path / "g.csv"
    proc = subprocess.Popen(cmd + ["codesign", "saturn_v_class", "--out", str(out),
                                   "--schedule-out", str(gains), *_SMALL, "--maxiter", "500",
                                   "--popsize", "2"],
                            env=dict(os.environ, OPENBLAS_NUM_THREADS="1", PYTHONUNBUFFERED="1"),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    seen = []
    for line in proc.stderr:  # interrupt once a generation has been searched
        seen.append(line)
        if "codesign generation 1/" in line:
            proc.send_signal(signal.SIGINT)
            break
    rest_out, rest_err = proc.communicate(timeout=120)
    err = "".join(seen) + rest_err
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    ff = read_filter(out)
    assert ff.design["stopped"] == "interrupted" and GainSchedule.from_csv(gains).t_s.size == 8
    assert f"continue with --start {out}" in rest_out
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.toml", "g.csv"], "no temp files"


def test_workers_option_is_checked_where_parsed(tmp_path, capsys):
    for bad in ("0", "-3", "two"):
        with pytest.raises(SystemExit) as exc:
            cli(["codesign", "saturn_v_class", "--out", str(tmp_path / "f.toml"),
                  "--workers", bad])
        err = capsys.readouterr().err
        assert exc.value.code == 2 and "--workers" in err and bad in err
    assert not (tmp_path / "f.toml").exists()
