"""Hostile inputs of the newer features (issue 19, fourth round): the three-axis vehicle data
(engine tables, roll and yaw inertia, C_lp, [structure_yaw]), yaw and roll schedule
columns, modal damping, option combinations that would be ignored, huge counts, and the
vehicle builder's components. Each ends in exit 2 (or the builder's VehicleError /
InputError) naming the file, the field or the option and the value; no traceback, no
internal error, no output left behind. Cases that already passed are kept as controls.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
import warnings

import pytest
import tomli_w

from lvctl import examples
from lvctl.cli.main import main as cli
from clirun import run_cli

SATURN = examples.path("saturn_v_class")
BLENDED = SATURN.with_name("saturn_v_filter_blended.toml")
FEED = SATURN.parents[1] / "pogo" / "data" / "saturn_v_feed.toml"


def _run(args, capsys):
    return run_cli(args, capsys, warnings_as_errors=True)


def _saturn(tmp_path, change, name="v.toml"):
    d = tomllib.loads(SATURN.read_text())
    change(d)
    p = tmp_path / name
    p.write_text(tomli_w.dumps(d))
    return p


def _engines(d):
    return d["stages"][0]["engines"]


def _mass(d):
    return d["stages"][0]["mass"]


@pytest.fixture(scope="module")
def axes_schedule(tmp_path_factory):
    """A three-axis gain schedule (pitch, yaw and roll columns) written by lvctl schedule."""
    p = tmp_path_factory.mktemp("gs") / "gs.csv"
    assert cli(["schedule", "saturn_v_class", "--targets", str(BLENDED), "--t-start", "1",
                "--slices", "8", "--axes", "all", "--out", str(p)]) == 0
    return p


# ------------------------------------------------------------- vehicle files: three axes


@pytest.mark.parametrize("change, tokens", [
    # fixed: an unnamed engine is named by its number, which another engine carried, so
    # that --engine-out 3 took out two engines
    (lambda d: _engines(d)[2].pop("name"), ["stages[0].engines[2].name", "3"]),
    (lambda d: _engines(d)[2].update(name=""), ["stages[0].engines[2].name", "3"]),
    # fixed: a roll damping a million times any vehicle's was signed off
    (lambda d: d["aero"].__setitem__("clp_per_rad", -5000.0), ["aero.clp_per_rad", "-5000"]),
    # fixed: a yaw inertia the yaw plane's beam cannot carry passed lvctl check (every
    # yaw-plane analysis then refused it)
    (lambda d: _mass(d).__setitem__("yaw_inertia_kg_m2", [1e15] * 33),
     ["yaw_inertia_kg_m2", "1e+15", "structure.beam.mass"]),
    # fixed: critically damped structural and slosh modes were accepted
    (lambda d: d["structure"]["beam"].__setitem__("damping", 1.0),
     ["structure.beam.damping", "1.0", "critically damped"]),
    (lambda d: d["slosh"][0]["damping"].__setitem__(2, 1.0), ["slosh[0].damping[2]", "1.0"]),
    # controls (already refused)
    (lambda d: _engines(d)[1].__setitem__("y_m", math.nan), ["stages[0].engines[1].y_m", "nan"]),
    (lambda d: _engines(d)[1].__setitem__("thrust_fraction", 0.3), ["thrust_fraction", "0.9"]),
    (lambda d: _engines(d)[1].__setitem__("gimballed", "yes"), ["gimballed", "yes"]),
    (lambda d: _engines(d)[2].__setitem__("name", "a,b"), ["engines[2].name", "a,b"]),
    (lambda d: _engines(d)[2].__setitem__("name", "1"), ["stages[0].engines", "1"]),
    (lambda d: _engines(d)[1].__setitem__("colour", "red"), ["engines[1].colour"]),
    (lambda d: _mass(d)["roll_inertia_kg_m2"].__setitem__(3, 1e12),
     ["roll_inertia_kg_m2[3]", "1000000000000"]),
    (lambda d: _mass(d)["roll_inertia_kg_m2"].pop(), ["roll_inertia_kg_m2", "32 entries"]),
    (lambda d: d["aero"].__setitem__("clp_per_rad", 0.5), ["aero.clp_per_rad", "0.5"]),
    (lambda d: d.__setitem__("structure_yaw", {"x": 1}), ["structure_yaw.x"]),
    (lambda d: d.__setitem__("structure_yaw", {"modes_csv": "nope.csv"}),
     ["structure_yaw.modes_csv", "nope.csv"]),
], ids=["engine-unnamed-is-another-engines-name", "engine-empty-name-is-another-engines-name",
        "clp-5000", "yaw-inertia-1e15", "beam-damping-1", "slosh-damping-1", "engine-y-nan",
        "engine-shares", "engine-gimballed-text", "engine-name-comma", "engine-names-twice",
        "engine-unknown-key", "roll-inertia-1e12", "roll-inertia-short", "clp-positive",
        "structure-yaw-unknown-key", "structure-yaw-modes-csv-missing"])
def test_three_axis_vehicle_data_is_checked(tmp_path, capsys, change, tokens):
    p = _saturn(tmp_path, change, "bad_v.toml")
    rc, err = _run(["check", p], capsys)
    assert rc == 2, err
    for t in ["bad_v.toml", *tokens]:
        assert t in err, (t, err)


def test_every_engine_unnamed_is_numbered(tmp_path, capsys):
    p = _saturn(tmp_path, lambda d: [e.pop("name") for e in _engines(d)])
    rc, err = _run(["check", p], capsys)
    assert rc == 0, err


# ------------------------------------------------------------------- modal damping >= 1


@pytest.fixture(scope="module")
def beam_modes(tmp_path_factory):
    p = tmp_path_factory.mktemp("m") / "modes.csv"
    assert cli(["modes", "uniform_beam", "--out", str(p)]) == 0
    return p.read_text()


@pytest.mark.parametrize("value", ["1.0", "1", "1.5"])
def test_modal_csv_critically_damped_is_refused_per_row(tmp_path, capsys, beam_modes, value):
    lines = beam_modes.splitlines()
    head = next(i for i, x in enumerate(lines) if x.startswith("mode,"))
    col = lines[head].split(",").index("damping")
    rows = [x.split(",") for x in lines[head + 1:]]
    first = rows[0][0]
    for r in rows:
        if r[0] == first:
            r[col] = value
    (tmp_path / "modes.csv").write_text("\n".join(lines[:head + 1] + [",".join(r) for r in rows])
                                        + "\n")
    d = tomllib.loads(examples.path("uniform_beam").read_text())
    d["structure"] = {"modes_csv": "modes.csv"}
    (tmp_path / "v.toml").write_text(tomli_w.dumps(d))
    rc, err = _run(["check", tmp_path / "v.toml"], capsys)
    assert rc == 2, err
    assert f"modes.csv, line {head + 2}: column 'damping' has '{value}'" in err, err
    assert f"modes.csv, line {head + 3}: column 'damping'" in err, err  # each row its line
    assert "critically damped" in err, err


def test_feed_mode_damping_of_one_is_refused(tmp_path, capsys):
    d = tomllib.loads(FEED.read_text())
    d["vehicle_modes"]["damping"] = 1.0
    p = tmp_path / "bad_feed.toml"
    p.write_text(tomli_w.dumps(d))
    rc, err = _run(["pogo", "saturn_v_class", "--feed", p, "--out", tmp_path / "P", "--times",
                    "2", "--map-times", "2", "--map-bubbles", "2", "--no-plots"], capsys)
    assert rc == 2 and "bad_feed.toml" in err and "vehicle_modes.damping" in err, err
    assert "1.0" in err and not (tmp_path / "P").exists(), err


# ------------------------------------------------ yaw and roll columns of a schedule CSV


def _cells(src, dst, edit):
    lines = src.read_text().splitlines()
    head = next(i for i, x in enumerate(lines) if x.startswith("time_s"))
    cols = lines[head].split(",")
    rows = [x.split(",") for x in lines[head + 1:] if x]
    cols, rows = edit(cols, rows)
    dst.write_text("\n".join(lines[:head] + [",".join(cols)] + [",".join(r) for r in rows])
                   + "\n")
    return dst


def _set_cell(name, value, row=3):
    def edit(cols, rows):
        rows[row][cols.index(name)] = value
        return cols, rows
    return edit


def _rename(name, new):
    def edit(cols, rows):
        cols[cols.index(name)] = new
        return cols, rows
    return edit


@pytest.mark.parametrize("edit, axis, tokens", [
    (_set_cell("a0_roll", "-0.1"), "all", ["a0_roll", "-0.1", "line"]),
    (_set_cell("a0_yaw", "abc"), "yaw", ["a0_yaw", "abc", "line"]),
    (_set_cell("g2_yaw_s2_per_m", "nan"), "all", ["g2_yaw_s2_per_m", "nan"]),
    (_set_cell("a1_roll_s", "1e9"), "roll", ["a1_roll_s", "1000000000"]),
    (_rename("a1_roll_s", "a1_roll_ms"), "roll", ["a1_roll_s"]),
    (_rename("a1_yaw_s", "a1_yaw"), "yaw", ["a1_yaw_s"]),
    (lambda c, r: (c, r[:1]), "all", ["at least 2 rows"]),
], ids=["a0_roll-negative", "a0_yaw-text", "g2_yaw-nan", "a1_roll-1e9", "a1_roll-units",
        "a1_yaw-units", "one-row"])
def test_yaw_and_roll_columns_are_checked(tmp_path, capsys, axes_schedule, edit, axis, tokens):
    bad = _cells(axes_schedule, tmp_path / "bad_gs.csv", edit)
    rc, err = _run(["stability", "saturn_v_class", "--schedule", bad, "--filter", BLENDED,
                    "--slices", "2", "--no-plots", "--no-guidance", "--axis", axis,
                    "--report", tmp_path / "R"], capsys)
    assert rc == 2 and "bad_gs.csv" in err, err
    for t in tokens:
        assert t in err, (t, err)
    assert not (tmp_path / "R").exists()


def test_every_refused_row_is_named(tmp_path, capsys, axes_schedule):
    def edit(cols, rows):
        for k in (1, 3, 5):
            rows[k][cols.index("a0_roll")] = "-1"
        return cols, rows
    bad = _cells(axes_schedule, tmp_path / "bad_gs.csv", edit)
    rc, err = _run(["stability", "saturn_v_class", "--schedule", bad, "--slices", "1",
                    "--no-plots", "--axis", "roll", "--report", tmp_path / "R"], capsys)
    assert rc == 2, err
    for row in (2, 4, 6):
        assert f"bad_gs.csv, line {row + 5} (data row {row}): column 'a0_roll' = -1.0" in err, err

    def text(cols, rows):
        rows[2][cols.index("a0_yaw")] = "abc"
        rows[4][cols.index("a1_s")] = "1 s"
        return cols, rows
    bad = _cells(axes_schedule, tmp_path / "bad_gs2.csv", text)
    rc, err = _run(["stability", "saturn_v_class", "--schedule", bad, "--slices", "1",
                    "--no-plots", "--report", tmp_path / "R"], capsys)
    assert rc == 2 and "line 8: column 'a0_yaw' has 'abc'" in err, err
    assert "line 10: column 'a1_s' has '1 s'" in err, err


def test_columns_reordered_sign_off_the_same(tmp_path, capsys, axes_schedule):
    def reverse(cols, rows):
        return cols[::-1], [r[::-1] for r in rows]
    out = {}
    for name, g in (("a", axes_schedule), ("b", _cells(axes_schedule, tmp_path / "r.csv",
                                                       reverse))):
        rc, _ = _run(["stability", "saturn_v_class", "--schedule", g, "--filter", BLENDED,
                      "--slices", "2", "--no-plots", "--no-guidance", "--axis", "roll",
                      "--report", tmp_path / name], capsys)
        assert rc == 0
        out[name] = (tmp_path / name / "roll" / "margins_nominal.csv").read_text()
    assert out["a"].splitlines()[-2:] == out["b"].splitlines()[-2:]


@pytest.fixture(scope="module")
def trajectory_csv(tmp_path_factory):
    """A trajectory CSV as lvctl writes one (from the vehicle's [nominal])."""
    from lvctl.io import write_table
    from lvctl.vehicle import load_vehicle

    n = load_vehicle("saturn_v_class").nominal
    p = tmp_path_factory.mktemp("t") / "traj.csv"
    cols = {"time_s": n.t_s, "altitude_m": n.altitude_m, "speed_m_s": n.speed_m_s}
    if n.gamma_rad is not None:
        cols["gamma_deg"] = [math.degrees(g) for g in n.gamma_rad]
    write_table(p, {k: __import__("numpy").asarray(v, dtype=float) for k, v in cols.items()})
    return p


@pytest.mark.parametrize("column, value", [("gamma_deg", "1e6"), ("speed_m_s", "-5"),
                                           ("altitude_m", "nan")])
def test_trajectory_cells_out_of_range_name_file_column_and_line(tmp_path, capsys,
                                                                 trajectory_csv, column, value):
    bad = _cells(trajectory_csv, tmp_path / "bad_traj.csv", _set_cell(column, value, row=10))
    rc, err = _run(["export", "linear-models", "saturn_v_class", "--trajectory", bad,
                    "--slices", "2", "--out", tmp_path / "a.npz"], capsys)
    assert rc == 2 and "bad_traj.csv, line" in err and column in err, err
    assert not (tmp_path / "a.npz").exists()


# ------------------------------------------------ options that would be ignored or conflict


@pytest.mark.parametrize("extra, tokens", [
    (["--roll-filter", "none"], ["--roll-filter", "none", "--axis pitch"]),
    (["--axis", "yaw", "--roll-filter", "forward"], ["--roll-filter", "--axis yaw"]),
    (["--blend-error", "0.2"], ["--blend-error", "0.2", "--dispersions"]),
    (["--no-guidance", "--guidance-damping", "0.5"], ["--guidance-damping", "--no-guidance"]),
    (["--no-guidance", "--guidance-ratio", "5"], ["--guidance-ratio", "--no-guidance"]),
    (["--engine-out", ""], ["--engine-out", "''"]),
    (["--engine-out", "1,1"], ["--engine-out", "'1,1'", "twice"]),
    (["--engine-out", "7"], ["--engine-out 7", "centre, 1, 2, 3, 4"]),
    (["--engine-out", "1,2,3,4"], ["--engine-out", "no gimballed thrust left"]),
    (["--axis", "sideways"], ["--axis", "sideways"]),
], ids=["roll-filter-pitch", "roll-filter-yaw", "blend-error-without-dispersions",
        "guidance-damping-without-guidance", "guidance-ratio-without-guidance",
        "engine-out-empty", "engine-out-twice", "engine-out-unknown", "engine-out-all-gimballed",
        "axis-unknown"])
def test_stability_option_combinations(tmp_path, capsys, axes_schedule, extra, tokens):
    rc, err = _run(["stability", "saturn_v_class", "--schedule", axes_schedule, "--slices", "1",
                    "--no-plots", "--report", tmp_path / "R", *extra], capsys)
    assert rc == 2, err
    for t in tokens:
        assert t in err, (t, err)
    assert not (tmp_path / "R").exists()


def test_one_engine_on_the_roll_axis_signs_off_pitch_and_yaw(tmp_path, capsys, axes_schedule):
    """A stage that lists its one gimballed engine (on the roll axis) has no roll control,
    which couples nothing: pitch and yaw are signed off alone (they were refused as
    'coupled', and --axis all then refused the missing roll control), roll is refused."""
    def one_engine(d):
        d["stages"][0]["gimballed_fraction"] = 1.0
        d["stages"][0]["engines"] = [{"name": "main", "y_m": 0.0, "z_m": 0.0,
                                      "thrust_fraction": 1.0}]
    v = _saturn(tmp_path, one_engine)
    common = ["--schedule", axes_schedule, "--filter", BLENDED, "--slices", "1", "--no-plots",
              "--no-guidance"]
    for axis in ("pitch", "yaw"):
        rc, err = _run(["stability", v, *common, "--axis", axis, "--report", tmp_path / axis],
                       capsys)
        assert rc in (0, 1), err
    rc, err = _run(["stability", v, *common, "--axis", "roll", "--report", tmp_path / "r"],
                   capsys)
    assert rc == 2 and "no roll control" in err and not (tmp_path / "r").exists(), err


def test_stability_yaw_of_a_pitch_schedule_names_the_file(tmp_path, capsys):
    g = tmp_path / "g.csv"
    assert cli(["schedule", "saturn_v_class", "--slices", "3", "--out", str(g)]) == 0
    rc, err = _run(["stability", "saturn_v_class", "--schedule", g, "--slices", "1",
                    "--no-plots", "--axis", "yaw", "--report", tmp_path / "R"], capsys)
    assert rc == 2 and f"{g}: the gain schedule has no yaw gains" in err, err


@pytest.mark.parametrize("extra, tokens", [
    (["--targets", BLENDED, "--omega-c", "0.9"], ["--targets", "--omega-c"]),
    (["--targets", BLENDED, "--law", "attitude"], ["--targets", "--law"]),
    (["--targets", BLENDED, "--blend", "0.5"], ["--targets", "--blend"]),
    (["--t-table", "10", "100"], ["--t-table 10 100", "one value"]),
    (["--roll-omega-c", "1"], ["--roll-omega-c", "--axes all"]),
    (["--axes", "all", "--roll-omega-c", "1e9"], ["--roll-omega-c 1e+09", "a0_roll"]),
    (["--axes", "all", "--roll-zeta-c", "nan"], ["--roll-zeta-c", "nan"]),
    (["--axes", "all", "--roll-zeta-c", "2"], ["--roll-zeta-c", "2 must be < 1"]),
    (["--axes", "all", "--roll-zeta-c", "1"], ["--roll-zeta-c", "1 must be < 1"]),
], ids=["targets-and-omega", "targets-and-law", "targets-and-blend", "t-table-single-values",
        "roll-omega-without-axes", "roll-omega-1e9", "roll-zeta-nan", "roll-zeta-2",
        "roll-zeta-1"])
def test_schedule_option_combinations(tmp_path, capsys, extra, tokens):
    rc, err = _run(["schedule", "saturn_v_class", "--slices", "3", "--out", tmp_path / "g.csv",
                    *extra], capsys)
    assert rc == 2, err
    for t in tokens:
        assert str(t) in err, (t, err)
    assert not (tmp_path / "g.csv").exists()


@pytest.mark.parametrize("extra, tokens", [
    (["--winds", "2", "--no-lag"], ["--no-lag", "--sleeper-autopilot"]),
    (["--winds", "DIR", "--seed", "5"], ["--seed", "--winds"]),
    (["--winds", "DIR", "--sigma-m-s", "3"], ["--sigma-m-s", "--winds"]),
    (["--winds", "2", "--directions-deg", ""], ["--directions-deg", "empty item"]),
    (["--winds", "2", "--directions-deg", "0,360"], ["--directions-deg", "0 and 360"]),
    (["--winds", "2", "--directions-deg", "0", "--all-directions"],
     ["--all-directions", "--directions-deg"]),
    (["--winds", "2", "--azimuth-deg", "90"], ["--azimuth-deg", "--winds 2"]),
], ids=["no-lag-with-schedule", "seed-with-folder", "sigma-with-folder", "directions-empty",
        "directions-0-and-360", "directions-and-all-directions", "azimuth-generated"])
def test_loads_option_combinations(tmp_path, capsys, axes_schedule, extra, tokens):
    winds = tmp_path / "winds"
    winds.mkdir()
    assert cli(["wind", "synth", "--peak-km", "9", "--out", str(winds / "a.csv")]) == 0
    extra = [str(winds) if x == "DIR" else x for x in extra]
    rc, err = _run(["loads", "saturn_v_class", "--schedule", axes_schedule, "--out",
                    tmp_path / "L", "--t-start", "60", "--t-end", "62", *extra], capsys)
    assert rc == 2, err
    for t in tokens:
        assert t in err, (t, err)
    assert not (tmp_path / "L").exists()


def test_loads_winds_beyond_memory_are_refused_before_generating(tmp_path, capsys,
                                                                monkeypatch):
    """The winds at every step of every profile would not fit: refused naming --winds and
    the window, before the profiles are generated (it was a MemoryError after allocating,
    or a run that took the machine's memory)."""
    import lvctl.core.limits

    monkeypatch.setattr(lvctl.core.limits, "available_memory_bytes", lambda: 2**30)
    rc, err = _run(["loads", "saturn_v_class", "--sleeper-autopilot", "--winds", "5000",
                    "--out", tmp_path / "L"], capsys)
    assert rc == 2 and "--winds 5000 (5000 profiles) x" in err and "--dt 0.01" in err, err
    assert "GB of memory" in err and not (tmp_path / "L").exists(), err


@pytest.mark.parametrize("argv, tokens", [
    (["--peak-km", "9", "--method", "reversal", "--gust"], ["--gust", "reversal"]),
    (["--peak-km", "9", "--side", "low"], ["--side", "envelope"]),
    (["--peak-km", "9", "--wavelength-m", "500"], ["--wavelength-m", "envelope"]),
    (["--peak-km", "9", "--method", "reversal", "--percentile", "50"], ["--percentile"]),
    (["--peak-km", "9", "--azimuth-deg", "45"], ["--azimuth-deg", "envelope"]),
], ids=["gust-reversal", "side-envelope", "wavelength-envelope", "percentile-reversal",
        "azimuth-envelope"])
def test_wind_synth_options_of_another_method(tmp_path, capsys, argv, tokens):
    rc, err = _run(["wind", "synth", *argv, "--out", tmp_path / "w.csv"], capsys)
    assert rc == 2, err
    for t in tokens:
        assert t in err, (t, err)
    assert not (tmp_path / "w.csv").exists()


def test_wind_ensemble_step_longer_than_the_band(tmp_path, capsys):
    rc, err = _run(["wind", "ensemble", "--n", "3", "--step-m", "1e9", "--out", tmp_path / "E"],
                   capsys)
    assert rc == 2 and "--step-m 1e+09" in err and "--top-km 16" in err, err
    assert not (tmp_path / "E").exists()


def test_export_loops_delay_beyond_ten_periods(tmp_path, capsys, axes_schedule):
    rc, err = _run(["export", "loops", "saturn_v_class", "--schedule", axes_schedule,
                    "--filter", BLENDED, "--slices", "2", "--delay-s", "0.9", "--out",
                    tmp_path / "l.npz"], capsys)
    assert rc == 2 and "--delay-s 0.9" in err and "10 control periods" in err, err
    assert not (tmp_path / "l.npz").exists()


@pytest.mark.parametrize("option, n", [("--stations", 20_000), ("--times", 2_000)])
def test_modes_huge_counts_are_refused_before_the_work(tmp_path, capsys, option, n):
    values = [f"{i * 1e-3:g}" for i in range(n)]
    rc, err = _run(["modes", "saturn_v_class", option, *values, "--out", tmp_path / "m.csv"],
                   capsys)
    assert rc == 2 and f"{option}: {n} values, at most" in err, err
    assert not (tmp_path / "m.csv").exists()


@pytest.mark.parametrize("times, tokens", [
    ("30,30", ["--times", "'30,30'", "twice"]),
    ("30,", ["--times", "'30,'", "empty item"]),
    ("nan", ["--times", "nan"]),
], ids=["twice", "trailing-comma", "nan"])
def test_td_margins_times_are_checked_where_parsed(tmp_path, capsys, axes_schedule, times,
                                                   tokens):
    rc, err = _run(["td-margins", "saturn_v_class", "--schedule", axes_schedule, "--times",
                    times, "--out", tmp_path / "T"], capsys)
    assert rc == 2, err
    for t in tokens:
        assert t in err, (t, err)


def test_td_margins_time_past_the_flight_names_the_option(tmp_path, capsys, axes_schedule):
    rc, err = _run(["td-margins", "saturn_v_class", "--schedule", axes_schedule, "--filter",
                    BLENDED, "--times", "1000", "--frozen-only", "--no-plots", "--out",
                    tmp_path / "T"], capsys)
    assert rc == 2 and "--times 1000: outside the flight" in err, err
    assert not (tmp_path / "T").exists()


# ---------------------------------------------------------- the vehicle builder's components


def _spec(**change):
    from lvctl.vehicle import Actuator, Sensors
    from lvctl.vehicle.build import (AeroTable, Engines, Outline, ShellSegment, StageSpec, Tank,
                                     VehicleSpec)

    eng = Engines(count=1, thrust_vac_N=1.0e6, thrust_sl_N=0.9e6, isp_vac_s=300.0,
                  isp_sl_s=270.0, mass_kg=1000.0, cg_aft_m=0.5)
    kw = dict(
        name="my_rocket",
        stages=(StageSpec(name="S1", aft_m=0.0, fwd_m=20.0, structure_mass_kg=3000.0,
                          engines=eng),),
        tanks=(Tank(name="prop", stage="S1", aft_m=2.0, fwd_m=18.0, radius_m=1.2,
                    density_kg_m3=1000.0, load_kg=50000.0, residual_kg=500.0),),
        shell=(ShellSegment(aft_m=0.0, fwd_m=25.0, radius_m=1.25, thickness_m=0.004,
                            youngs_modulus_Pa=70e9, density_kg_m3=2800.0),),
        outline=Outline(station_m=(0.0, 21.0, 25.0), radius_m=(1.25, 1.25, 0.0)),
        aero=AeroTable(mach=(0.0, 1.0, 5.0), ca=(0.3, 0.5, 0.25)),
        actuator=Actuator(lag_rate_per_s=20.0, freq_hz=10.0, damping=0.5,
                          position_limit_rad=0.1, rate_limit_rad_s=0.3),
        sensors=Sensors(attitude_gyro_m=22.0, rate_gyro_m=15.0, accelerometer_m=12.0))
    if "engines" in change:
        kw["stages"] = (dataclasses.replace(kw["stages"][0], engines=dataclasses.replace(
            eng, **change.pop("engines"))),)
    if "tank" in change:
        kw["tanks"] = (dataclasses.replace(kw["tanks"][0], **change.pop("tank")),)
    kw.update(change)
    return VehicleSpec(**kw)


@pytest.mark.parametrize("change, tokens", [
    ({"engines": {"thrust_vac_N": "1e6"}}, ["stages[0].engines.thrust_vac_N", "'1e6'"]),
    ({"engines": {"thrust_vac_N": 10**400}}, ["stages[0].engines.thrust_vac_N", "401 characters"]),
    ({"engines": {"isp_vac_s": 0.0}}, ["stages[0].engines.isp_vac_s", "0.0"]),
    ({"aero": None}, ["aero", "AeroTable", "None"]),
    ({"name": ""}, ["name", "''"]),
    ({"tank": {"radius_m": 5.0}}, ["tanks[0].radius_m", "wider than the body", "5.0"]),
    ({"tank": {"stage": 3}}, ["tanks[0].stage", "3"]),
], ids=["thrust-text", "thrust-400-digits", "isp-zero", "aero-none", "name-empty",
        "tank-wider-than-body", "tank-stage-number"])
def test_builder_components_are_checked(change, tokens):
    from lvctl.errors import VehicleError
    from lvctl.vehicle.build import build_vehicle

    with pytest.raises(VehicleError) as exc:
        build_vehicle(_spec(**change))
    for t in tokens:
        assert t in str(exc.value), (t, str(exc.value))


@pytest.mark.parametrize("option, value", [
    ("beam_nodes", 10**7), ("beam_times", 10**6), ("structural_damping", 1.0),
    ("table_dt_s", math.nan), ("significant_digits", 0), ("pressure_decay_s", -1.0),
    ("min_fill_m", -1.0), ("n_modes", 1000),
])
def test_builder_options_are_bounded(option, value):
    from lvctl.errors import InputError
    from lvctl.vehicle.build import build_vehicle

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(InputError) as exc:
            build_vehicle(_spec(), **{option: value})
    assert f"BuildOptions.{option} = {value!r}" in str(exc.value), str(exc.value)
