"""``lvctl fly --axes all``: the three-axis columns, a crosswind from a direction, refusals."""

from __future__ import annotations

import numpy as np
import pytest

from lvctl.cli.main import main
from lvctl.examples import path as example_path
from lvctl.io import read_table, write_table
from lvctl.vehicle import load_vehicle


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """The zero-lift command along saturn_v_class's [nominal] as a pitch CSV, the shipped
    blended design's schedule with and without the yaw and roll columns."""
    d = tmp_path_factory.mktemp("fly3")
    v = load_vehicle("saturn_v_class")
    n = v.nominal
    t = np.asarray(n.t_s, dtype=float)
    g = np.degrees(np.asarray(n.gamma_rad, dtype=float))
    write_table(d / "pitch.csv", {
        "time_s": t, "altitude_m": n.altitude_m, "downrange_m": np.zeros(t.size),
        "speed_m_s": n.speed_m_s, "gamma_deg": g, "theta_deg": g,
        "mass_kg": [v.at(float(x)).mass_kg for x in t], "mach": n.mach, "q_Pa": n.q_Pa},
        meta={"t_kick_s": float(t[0])})
    filt = example_path("saturn_v_class").with_name("saturn_v_filter_blended.toml")
    for axes, name in (("all", "gs.csv"), ("pitch", "gp.csv")):
        assert main(["schedule", "saturn_v_class", "--targets", str(filt), "--t-start", "1",
                     "--slices", "30", "--axes", axes, "--out", str(d / name)]) == 0
    return d, filt


def _fly(d, filt, out, sched, *extra, vehicle="saturn_v_class"):
    return main(["fly", vehicle, "--pitch", str(d / "pitch.csv"), "--schedule", str(d / sched),
                 "--filter", str(filt), "--out", str(out), "--no-plots", *extra])


def test_axes_all_writes_the_yaw_and_roll_columns(files):
    d, filt = files
    out = d / "three"
    args = ("--axes", "all", "--t-end", "40", "--runs", "2", "--winds", "2", "--seed", "3",
            "--wind-direction-deg", "90")
    assert _fly(d, filt, out, "gs.csv", *args) == 0
    tab = read_table(out / "runs.csv")
    for col in ("max_yaw_gimbal_deg", "max_sideslip_deg", "max_q_alpha_total_Pa_rad",
                "max_lateral_drift_m", "max_roll_deg", "max_roll_rate_deg_s",
                "max_M_sta120_yaw_Nm", "max_M_sta120_resultant_Nm", "time_on_mixing_limit_s",
                "burnout_lateral_drift_m", "wind_direction_deg"):
        assert col in tab, col
    # run 0 flies calm air: nothing across the plane; the profiles from 90 deg blow across
    assert tab["max_yaw_gimbal_deg"][0] == 0.0 and tab["max_sideslip_deg"][0] == 0.0
    assert np.all(tab["max_sideslip_deg"][1:] > 0.0)
    assert np.all(tab["max_M_sta120_resultant_Nm"] >= tab["max_M_sta120_Nm"])
    assert tab["max_roll_deg"].tolist() == [0.0, 0.0, 0.0]  # no roll disturbance
    pct = read_table(out / "percentiles.csv")
    assert "max_yaw_gimbal_deg" in pct and "max_q_alpha_total_Pa_rad" in pct


def test_uniform_wind_directions_are_drawn_per_run_and_seeded(files):
    d, filt = files
    args = ("--axes", "all", "--t-end", "25", "--runs", "3", "--winds", "3", "--seed", "5",
            "--wind-direction-deg", "uniform")
    assert _fly(d, filt, d / "u1", "gs.csv", *args) == 0
    assert _fly(d, filt, d / "u2", "gs.csv", *args[:-6], "--runs", "2", "--winds", "3",
                "--seed", "5", "--wind-direction-deg", "uniform") == 0
    a, b = read_table(d / "u1" / "runs.csv"), read_table(d / "u2" / "runs.csv")
    da = a["wind_direction_deg"]
    assert da[0] == 0.0 and np.unique(da[1:]).size == 3 and np.all(np.abs(da) <= 180.0)
    assert b["wind_direction_deg"].tolist() == da[:3].tolist()  # run i: the same direction
    assert b["max_sideslip_deg"].tolist() == a["max_sideslip_deg"][:3].tolist()


def test_axes_all_refusals_exit_2_and_name_what_is_missing(files, capsys):
    d, filt = files
    assert _fly(d, filt, d / "r1", "gp.csv", "--axes", "all", "--t-end", "20") == 2
    err = capsys.readouterr().err
    assert "gp.csv" in err and "no yaw or roll gains" in err and "schedule --axes all" in err
    assert _fly(d, filt, d / "r2", "gs.csv", "--axes", "all", "--t-end", "20",
                vehicle="h1_class") == 2
    err = capsys.readouterr().err
    assert "[[stages.engines]]" in err and "roll_inertia_kg_m2" in err
    assert not (d / "r1" / "runs.csv").exists() and not (d / "r2" / "runs.csv").exists()
    # the roll filter of a pitch-only flight would be silently ignored: refused by name
    assert _fly(d, filt, d / "r3", "gs.csv", "--roll-filter", "none", "--t-end", "20") == 2
    err = capsys.readouterr().err
    assert "--roll-filter none" in err and "--axes all" in err
    assert not (d / "r3").exists()
