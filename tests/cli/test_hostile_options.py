"""Hostile options, CSV cells and signals found by fuzzing the CLI (2026-12-17).

Each bad value ends in exit 2 naming the option (the flag, not the library's field) or
the file, line and column, and the value; an interrupted solve ends in 130 or 143, not
in a solver failure. None may end in a traceback or exit 70.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import threading
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

from lvctl.cli.main import main as cli
from clirun import run_cli as _run

ROOT = Path(__file__).resolve().parents[2]
SATURN_FEED = ROOT / "lvctl" / "pogo" / "data" / "saturn_v_feed.toml"




@pytest.fixture(scope="module")
def schedule_csv(tmp_path_factory):
    p = tmp_path_factory.mktemp("g") / "g.csv"
    assert cli(["schedule", "saturn_v_class", "--slices", "6", "--out", str(p)]) == 0
    return p


def _stability(schedule, tmp_path, *extra):
    return ["stability", "saturn_v_class", "--schedule", schedule, "--slices", "2",
            "--no-plots", "--no-guidance", "--report", tmp_path / "R", *extra]


# ------------------------------------------------------------------ requirement options (E17)


@pytest.mark.parametrize("extra, want", [
    (["--pm-deg", "1000"], "--pm-deg 1000: must be in (0, 180)"),
    (["--gm-db", "-6"], "--gm-db -6: must be > 0"),
    (["--min-disk-margin", "100"], "--min-disk-margin 100: must be in [0, 2)"),
    (["--min-delay-margin-s", "-1"], "--min-delay-margin-s -1: must be >= 0"),
    (["--drift-tolerance-rad-s", "-1"], "--drift-tolerance-rad-s -1: must be >= 0"),
    (["--phase-window-deg", "10", "10"], "--phase-window-deg 10 10: must be LO < HI"),
    (["--phase-window-deg", "-1000", "1000"], "--phase-window-deg -1000 1000: must be"),
], ids=lambda v: v[0] if isinstance(v, list) else None)
def test_requirement_options_are_named_by_flag(schedule_csv, tmp_path, capsys, extra, want):
    rc, err = _run(_stability(schedule_csv, tmp_path, *extra), capsys)
    assert rc == 2 and want in err, err
    assert "Requirements:" not in err and "phase_margin_deg" not in err, err


# ------------------------------------------------------------------ stability options (D14, E18)


def test_delay_beyond_one_second_is_refused_where_parsed(schedule_csv, tmp_path, capsys):
    rc, err = _run(_stability(schedule_csv, tmp_path, "--delay-s", "1e6"), capsys)
    assert rc == 2 and "argument --delay-s: 1e6 must be <= 1" in err, err
    assert "memory" not in err, err


def test_delay_beyond_ten_control_periods_is_refused(schedule_csv, tmp_path, capsys):
    rc, err = _run(_stability(schedule_csv, tmp_path, "--delay-s", "0.5"), capsys)
    assert rc == 2 and "--delay-s 0.5: more than 10 control periods of T_c = 0.025 s" in err, \
        err


def test_stability_empty_window_gives_the_message_loads_gives(schedule_csv, tmp_path, capsys):
    rc, err = _run(_stability(schedule_csv, tmp_path, "--t-start", "50", "--t-end", "50"),
                   capsys)
    assert rc == 2 and "--t-start 50 and --t-end 50 s must satisfy" in err, err
    assert "--t-start < --t-end" in err, err


# ------------------------------------------------------------------ CSV cells (D13)


def _with_cell(src: Path, dst: Path, row: int, col: str, value: str) -> int:
    """Copy ``src`` with data row ``row``'s ``col`` set to ``value``; return its line number."""
    lines = src.read_text().splitlines()
    h = next(i for i, x in enumerate(lines) if not x.startswith("#"))
    j = lines[h].split(",").index(col)
    cells = lines[h + 1 + row].split(",")
    cells[j] = value
    lines[h + 1 + row] = ",".join(cells)
    dst.write_text("\n".join(lines) + "\n")
    return h + 2 + row


@pytest.mark.parametrize("row, col, value", [(2, "a0", "1e308"), (5, "time_s", "1e308"),
                                             (1, "g2_s2_per_m", "-5000")])
def test_schedule_cells_out_of_range_are_refused(schedule_csv, tmp_path, capsys, row, col,
                                                 value):
    g = tmp_path / "g.csv"
    line = _with_cell(schedule_csv, g, row, col, value)
    rc, err = _run(_stability(g, tmp_path), capsys)
    assert rc == 2 and f"{g}, line {line} (data row {row + 1}): column {col!r} = " in err, err
    assert "is outside" in err, err


def test_unnamed_trailing_column_is_refused(schedule_csv, tmp_path, capsys):
    lines = schedule_csv.read_text().splitlines()
    h = next(i for i, x in enumerate(lines) if not x.startswith("#"))
    lines = lines[:h] + [lines[h] + ","] + [x + ",1" for x in lines[h + 1:]]
    g = tmp_path / "g.csv"
    g.write_text("\n".join(lines) + "\n")
    rc, err = _run(_stability(g, tmp_path), capsys)
    assert rc == 2 and f"{g}, line {h + 1}: header column 11 of 11 has no name" in err, err


def test_trajectory_last_row_repeated_is_a_phase_joint(tmp_path):
    """Documented in read_trajectory: a repeated time keeps the later row, at the end too."""
    from lvctl.models import read_trajectory

    p = tmp_path / "p.csv"
    p.write_text("time_s,altitude_m,speed_m_s\n0,0,1\n10,100,50\n20,400,100\n20,401,101\n")
    traj = read_trajectory(p)
    assert list(traj.t_s) == [0.0, 10.0, 20.0] and traj.altitude_m[-1] == 401.0
    p.write_text("time_s,altitude_m,speed_m_s\n0,0,1\n10,100,50\n20,400,100\n19,401,101\n")
    from lvctl.errors import InputError

    with pytest.raises(InputError, match="line 5"):
        read_trajectory(p)


# ------------------------------------------------------------------ loads options (D14, E19)


def _loads(tmp_path, *extra):
    return ["loads", "saturn_v_class", "--sleeper-autopilot", "--winds", "2", "--out",
            tmp_path / "L", *extra]


@pytest.mark.parametrize("extra, want", [
    (["--sigma-m-s", "1e6"], "argument --sigma-m-s: 1e6 must be <= 200"),
    (["--n-modes", "50"], "argument --n-modes: 50 is not an integer in [0, 20]"),
    (["--ramp-s", "1000"], "--ramp-s 1000 s is not shorter than the loads window --t-start"),
], ids=["sigma", "n-modes", "ramp"])
def test_loads_options_are_bounded(tmp_path, capsys, extra, want):
    rc, err = _run(_loads(tmp_path, *extra), capsys)
    assert rc == 2 and want in err, err
    assert not (tmp_path / "L").exists()


def test_wind_ensemble_sigma_is_bounded(tmp_path, capsys):
    rc, err = _run(["wind", "ensemble", "--n", "2", "--sigma-m-s", "1e6", "--out",
                    tmp_path / "E"], capsys)
    assert rc == 2 and "argument --sigma-m-s: 1e6 must be <= 200" in err, err


@pytest.fixture
def junk_server():
    """A server that answers anything with HTTP 400 (not a Dask scheduler)."""
    srv = socket.socket()
    srv.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    srv.bind(("127.0.0.1", 0))
    srv.listen(5)
    srv.settimeout(0.2)
    stop = threading.Event()

    def serve():
        while not stop.is_set():
            try:
                c, _ = srv.accept()
            except OSError:
                continue
            with c:
                try:
                    c.sendall(b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n" * 50)
                except OSError:
                    pass

    th = threading.Thread(target=serve, daemon=True)
    th.start()
    yield f"tcp://127.0.0.1:{srv.getsockname()[1]}"
    stop.set()
    th.join(5)
    srv.close()


@pytest.mark.filterwarnings("ignore")  # distributed's own warnings about the failed comm
def test_scheduler_that_is_not_dask_is_named(tmp_path, capsys, junk_server):
    rc, err = _run(_loads(tmp_path, "--scheduler", junk_server), capsys)
    assert rc == 2 and f"--scheduler {junk_server}: " in err, err
    assert "did not answer as a Dask scheduler" in err and "not enough memory" not in err, err


# ------------------------------------------------------------------ pogo (D14)


def test_feed_of_another_vehicle_is_refused(tmp_path, capsys):
    rc, err = _run(["pogo", "h1_class", "--feed", SATURN_FEED, "--out", tmp_path / "P",
                    "--no-plots"], capsys)
    assert rc == 2 and f"{SATURN_FEED}: lines[0].tank_station_m: " in err, err
    assert "reaches past the gimbal plane of stage '2nd' of vehicle 'h1_class' at 22 m" in err
    assert "vehicle length 40.3 m" in err, err
    assert not (tmp_path / "P").exists()


# ------------------------------------------------------------------ wind (E21)


def test_wind_split_names_the_file_and_step(tmp_path, capsys):
    w = tmp_path / "w.csv"
    w.write_text("altitude_m,wind_m_s\n0,10\n25,10.1\n")
    rc, err = _run(["wind", "split", w, "--out", tmp_path / "o"], capsys)
    assert rc == 2 and f"{w}: altitudes 0-25 m at --step-m 25 give 2 point(s)" in err, err
    w.write_text("altitude_m,wind_m_s\n0,10\n5000,12\n10000,30\n")
    rc, err = _run(["wind", "split", w, "--step-m", "1e6", "--out", tmp_path / "o"], capsys)
    assert rc == 2 and f"{w}: altitudes 0-10000 m at --step-m 1e+06 give 1 point(s)" in err, err
    assert "--step-m at most 5000" in err and "wind profile" not in err, err


def test_output_folder_below_a_file_is_named(tmp_path, capsys):
    f = tmp_path / "w.csv"
    f.write_text("x\n")
    rc, err = _run(["wind", "ensemble", "--n", "2", "--out", f / "sub"], capsys)
    assert rc == 2 and f"--out {f / 'sub'}: {f} is a file, not a folder" in err, err
    assert f.read_text() == "x\n"


# ------------------------------------------------------------------ warnings (E22)


def test_runtime_warnings_are_one_line(monkeypatch, tmp_path, capsys):
    """A numpy RuntimeWarning during a command is one stderr line, no source excerpt."""
    import lvctl.cli.cmd_check as cmd_check

    def noisy(args):
        with np.errstate(over="warn"):
            np.float64(1e308) * np.float64(10.0)  # overflow encountered in scalar multiply
        return 0

    monkeypatch.setattr(cmd_check, "run", noisy)
    with warnings.catch_warnings():
        warnings.simplefilter("default", RuntimeWarning)
        rc, err = _run(["check", "saturn_v_class"], capsys)
    assert rc == 0, err
    lines = [x for x in err.splitlines() if x.strip()]
    assert len(lines) == 1 and lines[0].startswith("lvctl check: warning: overflow"), err
    assert "RuntimeWarning, tests/cli/test_hostile_options.py:" not in err  # not an lvctl path
    assert "np.float64(1e308)" not in err, "no source line"


# ------------------------------------------------------------------ signals (C9, C10)


def test_a_signal_noted_before_a_failed_solve_is_re_raised():
    """problem.py: a solve that fails after SIGINT / SIGTERM re-raises the interrupt."""
    from lvctl.errors import SolveError, Terminated, clear_signals, note_signal
    from lvctl.examples import load
    from lvctl.trajectory import AscentOptions, optimise_ascent

    vehicle = load("saturn_v_class")
    for sig, exc in ((None, SolveError), (signal.SIGINT, KeyboardInterrupt),
                     (signal.SIGTERM, Terminated)):
        clear_signals()
        if sig is not None:
            note_signal(sig)
        try:
            with pytest.raises(exc):
                optimise_ascent(vehicle, options=AscentOptions(n_intervals=20, max_iter=1))
        finally:
            clear_signals()


def _lvctl_cmd() -> list[str]:
    exe = Path(sys.executable).parent / "lvctl"
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "lvctl.cli.main"]


@pytest.fixture(scope="module")
def warm_kernels(tmp_path_factory):
    """Compile the ascent kernels once, so that the signal lands in IPOPT's solve."""
    out = tmp_path_factory.mktemp("warm") / "p.csv"
    assert cli(["optimise-pitch", "saturn_v_class", "--n-intervals", "20", "--out",
                str(out)]) == 0


@pytest.mark.parametrize("sig, want", [(signal.SIGINT, 130), (signal.SIGTERM, 143)],
                         ids=["SIGINT", "SIGTERM"])
def test_signal_during_the_ipopt_solve(warm_kernels, tmp_path, sig, want):
    """Popen starts the child with Python's SIGINT handler (a bash '&' job ignores SIGINT)."""
    out = tmp_path / "o" / "p.csv"
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", PYTHONUNBUFFERED="1")
    proc = subprocess.Popen(_lvctl_cmd() + ["optimise-pitch", "saturn_v_class",
                                            "--n-intervals", "300", "--out", str(out)],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(3.0)
    running = proc.poll() is None
    if running:
        proc.send_signal(sig)
    try:
        _, err = proc.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        pytest.fail("still running 60 s after the signal")
    assert running, "the solve ended before the signal was sent"
    assert proc.returncode == want, err
    assert "Traceback" not in err and "solver failed" not in err, err
    assert ("interrupted" if want == 130 else "terminated") in err, err
    leftover = list((tmp_path / "o").iterdir()) if (tmp_path / "o").exists() else []
    assert not leftover, leftover


# ------------------------------------------------------------------ mode counts, figure formats


def _mode_count_commands(tmp_path, schedule):
    from lvctl.vehicle.schema import MAX_MODES

    n = str(MAX_MODES + 1)
    return [
        (["modes", "saturn_v_class", "--out", tmp_path / "m.csv", "--n-modes", n],
         "--n-modes", 1),
        (_stability(schedule, tmp_path, "--modes", n), "--modes", 0),
        (["export", "linear-models", "saturn_v_class", "--slices", "2", "--out",
          tmp_path / "x.npz", "--modes", n], "--modes", 0),
        (["export", "loops", "saturn_v_class", "--schedule", schedule, "--slices", "2",
          "--out", tmp_path / "x.npz", "--modes", n], "--modes", 0),
        (["filter-design", "saturn_v_class", "--schedule", schedule, "--out",
          tmp_path / "f.toml", "--modes", n], "--modes", 0),
        (_loads(tmp_path, "--n-modes", n), "--n-modes", 0),
    ]


@pytest.mark.parametrize("i", range(6), ids=["modes", "stability", "export-linear-models",
                                             "export-loops", "filter-design", "loads"])
def test_mode_counts_stop_at_the_vehicle_files_limit(schedule_csv, tmp_path, capsys, i):
    """One limit (lvctl.vehicle.schema.MAX_MODES) for the vehicle file and every flag."""
    from lvctl.vehicle.schema import MAX_MODES

    argv, flag, lo = _mode_count_commands(tmp_path, schedule_csv)[i]
    rc, err = _run(argv, capsys)
    assert rc == 2 and f"argument {flag}: {MAX_MODES + 1} is not an integer in [{lo}, " \
        f"{MAX_MODES}]" in err, err
    assert not any(tmp_path.iterdir()), list(tmp_path.iterdir())


@pytest.mark.parametrize("argv, flag", [
    (["schedule", "saturn_v_class", "--slices", "4", "--out", "{d}/g.csv", "--plot",
      "{d}/g.xyz"], "--plot"),
    (["optimise-pitch", "saturn_v_class", "--out", "{d}/p.csv", "--plot", "{d}/g.xyz"],
     "--plot"),
    (["wind", "plot", "{d}/w.csv", "--out", "{d}/g.xyz"], "--out"),
    (["wind", "plot", "{d}/w.csv", "--out", "{d}/ok.png", "--shear-out", "{d}/g.xyz"],
     "--shear-out"),
], ids=["schedule", "optimise-pitch", "wind-plot", "wind-plot-shear"])
def test_an_unknown_figure_format_names_the_path_given(tmp_path, capsys, argv, flag):
    """Fuzz item 6b: the message named lvctl's temporary ``.part`` file, after the work."""
    (tmp_path / "w.csv").write_text("altitude_m,wind_m_s\n0,0\n1000,3\n2000,4\n")
    rc, err = _run([a.format(d=tmp_path) for a in argv], capsys)
    assert rc == 2 and f"argument {flag}: {tmp_path}/g.xyz: figure format 'xyz'" in err, err
    assert "png, ps, raw" in err and ".part" not in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["w.csv"]


def test_a_figure_refused_inside_the_outputs_names_its_destination(tmp_path):
    from lvctl.errors import InputError
    from lvctl.io import atomic_outputs
    from lvctl.plot.common import new_figure, save_figure

    fig, _ = new_figure()
    dest = tmp_path / "g.xyz"
    with pytest.raises(InputError) as exc, atomic_outputs() as outs:
        save_figure(fig, outs.path(dest))
    assert str(exc.value).startswith(f"{dest}: figure format 'xyz'"), exc.value
    assert ".part" not in str(exc.value) and not any(tmp_path.iterdir())


def test_every_mode_count_flag_takes_the_vehicle_files_limit():
    """Every ``--modes`` / ``--n-modes`` of every command (and any added later)."""
    import argparse

    from lvctl.cli.main import build_parser
    from lvctl.vehicle.schema import MAX_MODES

    def parsers(p, name):
        yield name, p
        for a in p._actions:
            if isinstance(a, argparse._SubParsersAction):
                for sub_name, sub in a.choices.items():
                    yield from parsers(sub, f"{name} {sub_name}")

    found = []
    for name, p in parsers(build_parser(), "lvctl"):
        for a in p._actions:
            if set(a.option_strings) & {"--modes", "--n-modes"}:
                found.append(name)
                assert a.type(str(MAX_MODES)) == MAX_MODES, name
                with pytest.raises(argparse.ArgumentTypeError, match=f", {MAX_MODES}]"):
                    a.type(str(MAX_MODES + 1))
    assert len(found) >= 6, found


@pytest.mark.parametrize("text", ["1_0", "\u00a00.025", "０.025", "0x1p-3"])
def test_number_options_take_ascii_decimals_only(text, capsys):
    """``float()`` and ``int()`` accept digit separators, other scripts and NBSP: an option
    is read like a CSV cell, in ASCII decimal notation, or refused naming the option."""
    from lvctl.cli.main import main

    with pytest.raises(SystemExit) as e:
        main(["stability", "saturn_v_class", "--schedule", "x.csv", "--sample-time-s", text,
              "--report", "r"])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert "--sample-time-s" in err and "ASCII decimal" in err
    with pytest.raises(SystemExit) as e:
        main(["stability", "saturn_v_class", "--schedule", "x.csv", "--slices",
              text.replace("0.025", "12"), "--report", "r"])
    assert e.value.code == 2 and "--slices" in capsys.readouterr().err
