"""``lvctl export linear-models`` and ``filter-coefficients``: round trips and bad input."""

from __future__ import annotations

import csv
from pathlib import Path

import control
import numpy as np
import pytest
import scipy.io
import scipy.signal

from lvctl import examples
from lvctl.autopilot import GainSchedule, design_schedule, rigid_coefficients
from lvctl.cli.main import main
from lvctl.design import read_filter
from lvctl.models import (
    linear_models,
    linearize,
    load_linear_models,
    read_linear_models,
    read_trajectory,
    slice_data,
)
from lvctl.signoff.loops import digital_filter, sampled_loops

ROOT = Path(__file__).resolve().parents[2]
FILTER = ROOT / "lvctl" / "examples" / "saturn_v_filter.toml"
TRAJECTORY = Path(__file__).resolve().parent / "bad_inputs" / "saturn_v_class_trajectory.csv"


def _run(argv, capsys):
    """Exit code, stdout, stderr of ``lvctl argv`` (argparse errors included)."""
    try:
        rc = main([str(a) for a in argv])
    except SystemExit as exc:
        rc = exc.code
    out, err = capsys.readouterr()
    assert "Traceback" not in err and "internal error" not in err, err
    return rc, out, err


def _close(a, b, tol=1e-12):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape
    assert np.max(np.abs(a - b), initial=0.0) <= tol * max(1.0, np.max(np.abs(b), initial=0.0))


@pytest.fixture(scope="module")
def gains_csv(tmp_path_factory):
    v = examples.load("saturn_v_class")
    t = np.linspace(1.0, 150.45, 12)
    s = design_schedule(rigid_coefficients(v, v.nominal, t), omega_c=0.8, zeta_c=0.5,
                        law="drift-minimum", accelerometer_station_m=v.sensors.accelerometer_m)
    p = tmp_path_factory.mktemp("export") / "gains.csv"
    s.to_csv(p)
    return p


def test_help_lists_export(capsys):
    rc, out, _ = _run(["--help"], capsys)
    assert rc == 0 and "export" in out
    rc, _, err = _run(["export"], capsys)
    assert rc == 2 and "linear-models" in err and "filter-coefficients" in err and "loops" in err


@pytest.mark.parametrize("ext", ["mat", "npz"])
def test_linear_models_round_trip(tmp_path, capsys, ext):
    out = tmp_path / f"plant.{ext}"
    rc, text, _ = _run(["export", "linear-models", "saturn_v_class", "--slices", "3",
                        "--t-start", "30", "--t-end", "120", "--out", out], capsys)
    assert rc == 0, text
    assert f"wrote {out}" in text and "3 linear model(s) at 30-120 s" in text
    ref = linearize(examples.load("saturn_v_class"), np.linspace(30.0, 120.0, 3))
    systems = read_linear_models(out)
    assert [s.name for s in systems] == ["flex_t30p00", "flex_t75p00", "flex_t120p00"]
    for k, s in enumerate(systems):
        r = ref.statespace(k)
        for m in "ABCD":
            _close(getattr(s, m), getattr(r, m))
        assert (s.state_labels, s.input_labels, s.output_labels) == (
            r.state_labels, r.input_labels, r.output_labels)
    if ext == "mat":
        m = scipy.io.loadmat(out)
        _close(m["t_s"].ravel(), [30.0, 75.0, 120.0])
        _close(m["B"][1], ref.B[1])
        assert [str(c[0]) for c in m["input_names"].ravel()] == ["beta_cmd", "alpha_w"]
        assert str(m["trajectory"][0]) == "the vehicle's [nominal] trajectory"
    assert sorted(p.name for p in tmp_path.iterdir()) == [out.name]  # no temporary left


def test_linear_models_along_a_trajectory_and_options(tmp_path, capsys):
    out = tmp_path / "rigid.npz"
    rc, text, _ = _run(["export", "linear-models", "saturn_v_class", "--trajectory",
                        TRAJECTORY, "--slices", "2", "--t-start", "40", "--t-end", "80",
                        "--modes", "0", "--no-slosh", "--no-loads", "--out", out], capsys)
    assert rc == 0, text
    v = examples.load("saturn_v_class")
    ref = linearize(v, np.array([40.0, 80.0]), trajectory=read_trajectory(TRAJECTORY),
                    n_modes=0, slosh=False, loads=False)
    nominal = linearize(v, np.array([40.0, 80.0]), n_modes=0, slosh=False, loads=False)
    systems = read_linear_models(out)
    assert not any(n.startswith("M_") for n in systems[0].output_labels)
    for k, s in enumerate(systems):
        _close(s.A, ref.A[k])
        assert s.state_labels == list(ref.state_names)
    assert not np.allclose(ref.A, nominal.A)  # the trajectory was used, not [nominal]


def test_loops_are_the_signoff_loops(tmp_path, capsys, gains_csv):
    out = tmp_path / "loops.mat"
    rc, text, err = _run(["export", "loops", "saturn_v_class", "--schedule", gains_csv,
                          "--filter", FILTER, "--slices", "3", "--t-start", "20", "--t-end",
                          "140", "--delay-s", "0.005", "--out", out], capsys)
    assert rc == 0, err
    assert "3 sampled open loop(s) at 20-140 s, T_c = 0.025 s" in text
    # the sign-off's loops, built here from the library's pieces
    v = examples.load("saturn_v_class")
    ff = read_filter(FILTER)
    t = np.linspace(20.0, 140.0, 3)
    lm = linear_models(slice_data(ff.flown_on(v), t, loads=False))
    ref = sampled_loops(lm, GainSchedule.from_csv(gains_csv), filter=ff.forward_filter(),
                        channel_filters=ff.channel_filters(), sample_time_s=0.025,
                        delay_s=0.005, prewarp_hz=ff.prewarp_hz)
    systems = read_linear_models(out)
    assert [s.name for s in systems] == ["L_t20p00", "L_t80p00", "L_t140p00"]
    for k, s in enumerate(systems):
        r = ref.statespace(k)
        for m in "ABCD":
            _close(getattr(s, m), getattr(r, m))
        assert s.dt == 0.025 and s.input_labels == ["v"] and s.output_labels == ["L"]
    em = load_linear_models(out)
    assert em.sample_time_s == 0.025 and em.meta["delay_s"] == "0.005"
    assert em.meta["filter"] == str(FILTER)
    m = scipy.io.loadmat(out)
    _close(m["A"][2], ref.A[2])


def test_loops_window_is_checked_against_the_schedule(tmp_path, capsys, gains_csv):
    v = examples.load("saturn_v_class")
    t = np.linspace(20.0, 100.0, 5)
    short = tmp_path / "short.csv"
    design_schedule(rigid_coefficients(v, v.nominal, t), omega_c=0.8, zeta_c=0.5,
                    law="attitude").to_csv(short)
    rc, _, err = _run(["export", "loops", "saturn_v_class", "--schedule", short, "--slices",
                       "2", "--modes", "0", "--no-slosh", "--out", tmp_path / "ok.npz"], capsys)
    assert rc == 0, err
    _close(load_linear_models(tmp_path / "ok.npz").t_s, [20.0, 100.0])  # the schedule's span
    rc, _, err = _run(["export", "loops", "saturn_v_class", "--schedule", short,
                       "--t-end", "120", "--out", tmp_path / "l.npz"], capsys)
    assert rc == 2 and "--t-end 120" in err and "<= 100 s (the trajectory and the schedule" \
        in err
    rc, _, err = _run(["export", "loops", "saturn_v_class", "--schedule", "nosched.csv",
                       "--out", tmp_path / "l.npz"], capsys)
    assert rc == 2 and "nosched.csv" in err
    rc, _, err = _run(["export", "loops", "saturn_v_class", "--schedule", gains_csv,
                       "--filter", FILTER, "--sample-time-s", "0.2", "--out",
                       tmp_path / "l.npz"], capsys)
    assert rc == 2 and "saturn_v_filter.toml" in err and "sample_time_s = 0.2" in err
    assert not (tmp_path / "l.npz").exists()


def test_filter_coefficients_round_trip(tmp_path, capsys):
    out = tmp_path / "coeffs.csv"
    rc, text, err = _run(["export", "filter-coefficients", FILTER, "--out", out], capsys)
    assert rc == 0, err
    assert "6 difference equations (sections) in channels forward, a_acc at T_c = 0.025 s" \
        in text
    with open(out, newline="") as fh:
        rows = [r for r in csv.reader(fh) if r and not r[0].startswith("#")]
    head, body = rows[0], np.array([[float(x) for x in r] for r in rows[1:]])
    col = {h: body[:, j] for j, h in enumerate(head)}
    ff = read_filter(FILTER)
    u = np.random.default_rng(11).standard_normal(2500)
    y = u.copy()
    for i in np.flatnonzero(col["channel_code"] == 0):
        y = scipy.signal.lfilter(body[i, [head.index(f"b{j}") for j in range(3)]],
                                 body[i, [head.index(f"a{j}") for j in range(3)]], y)
    _, A, B, C, D = digital_filter(ff.forward_filter(), 0.025)
    ref = control.forced_response(control.ss(A, B, C, D, 0.025), T=np.arange(u.size) * 0.025,
                                  U=u).outputs
    assert np.max(np.abs(y - ref)) <= 1e-9 * np.max(np.abs(ref))


def test_filter_coefficients_other_period_biquads_note(tmp_path, capsys):
    out = tmp_path / "c10.csv"
    rc, text, err = _run(["export", "filter-coefficients", FILTER, "--sample-time-s", "0.01",
                          "--form", "biquads", "--out", out], capsys)
    assert rc == 0, err
    assert "designed for T_c = 0.025 s; exporting at 0.01 s" in err
    assert "# sample_time_s: 0.01" in out.read_text()


def _no_new_files(d, before):
    assert sorted(p.name for p in d.iterdir()) == before


@pytest.mark.parametrize("argv, names", [
    (["linear-models", "no_such_vehicle.toml", "--out", "p.mat"], ["no_such_vehicle.toml"]),
    (["linear-models", "saturn_v_class", "--out", "p.txt"], ["--out", "p.txt", ".mat"]),
    (["linear-models", "saturn_v_class", "--out", "plant"], ["--out", "plant"]),
    (["linear-models", "saturn_v_class", "--slices", "0", "--out", "p.mat"],
     ["--slices", "0"]),
    (["linear-models", "saturn_v_class", "--slices", "many", "--out", "p.mat"],
     ["--slices", "many"]),
    (["linear-models", "saturn_v_class", "--t-start", "200", "--out", "p.npz"],
     ["--t-start", "200"]),
    (["linear-models", "saturn_v_class", "--t-start", "90", "--t-end", "60", "--out",
      "p.npz"], ["--t-start", "90", "--t-end", "60"]),
    (["linear-models", "saturn_v_class", "--trajectory", "no_traj.csv", "--out", "p.npz"],
     ["no_traj.csv"]),
    (["filter-coefficients", "no_such_filter.toml", "--out", "c.csv"],
     ["no_such_filter.toml"]),
    (["filter-coefficients", FILTER, "--out", "c.mat"], ["--out", "c.mat", ".csv"]),
    (["filter-coefficients", FILTER, "--sample-time-s", "0", "--out", "c.csv"],
     ["--sample-time-s", "0"]),
    (["filter-coefficients", FILTER, "--sample-time-s", "0.2", "--out", "c.csv"],
     ["saturn_v_filter.toml", "sample_time_s = 0.2", "7.86 Hz"]),
    (["filter-coefficients", FILTER, "--form", "direct", "--out", "c.csv"],
     ["--form", "direct"]),
    (["filter-coefficients", TRAJECTORY, "--out", "c.csv"], ["saturn_v_class_trajectory.csv"]),
])
def test_bad_input_exits_2_naming_it(tmp_path, capsys, monkeypatch, argv, names):
    monkeypatch.chdir(tmp_path)
    before = sorted(p.name for p in tmp_path.iterdir())
    rc, _, err = _run(["export", *argv], capsys)
    assert rc == 2
    for n in names:
        assert str(n) in err, (n, err)
    _no_new_files(tmp_path, before)


def test_a_folder_as_output_exits_2(tmp_path, capsys):
    (tmp_path / "d.npz").mkdir()
    rc, _, err = _run(["export", "linear-models", "saturn_v_class", "--slices", "1",
                       "--modes", "0", "--out", tmp_path / "d.npz"], capsys)
    assert rc == 2 and "d.npz" in err and "folder" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d.npz"]
