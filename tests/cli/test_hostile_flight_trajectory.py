"""Hostile inputs of ``lvctl fly`` and ``lvctl optimise-pitch`` found by fuzzing (2026-12-18).

Each was accepted and ignored, clamped, or ran to a solver failure (exit 3) or an
unnamed message; each now ends in exit 2 before any work, naming the flag (or the file
and column) and the value. None may end in a traceback or exit 70, and nothing is written.
"""

from __future__ import annotations

import pytest

from lvctl.cli.main import main as cli
from lvctl.examples import path as example_path
from lvctl.io import read_table, write_table
from clirun import run_cli as _run




@pytest.mark.parametrize("extra, want", [
    (["--target-kind", "burnout", "--target-perigee-m", "200000"],
     "target_perigee_m (--target-perigee-m) = 200000.0 is not a burnout target"),
    (["--zero-lift-end-s", "-5"], "--zero-lift-end-s) = -5 s must lie after"),
    (["--zero-lift-end-s", "1e6"], "--zero-lift-end-s) = 1e+06 s must lie after"),
    (["--max-axial-accel-m-s2", "1"], "--max-axial-accel-m-s2) = 1 m/s^2 is below the axial "
                                      "acceleration at lift-off"),
])
def test_optimise_pitch_options_the_flight_cannot_meet(tmp_path, capsys, extra, want):
    out = tmp_path / "p.csv"
    rc, err = _run(["optimise-pitch", "saturn_v_class", "--out", out, *extra], capsys)
    assert rc == 2 and want in err, err
    assert not out.exists()


@pytest.fixture(scope="module")
def design(tmp_path_factory):
    d = tmp_path_factory.mktemp("fly")
    assert cli(["optimise-pitch", "saturn_v_class", "--n-intervals", "40",
                "--out", str(d / "p.csv")]) == 0
    assert cli(["schedule", "saturn_v_class", "--trajectory", str(d / "p.csv"), "--slices", "8",
                "--out", str(d / "g.csv")]) == 0
    return d


def _fly(d, out, *extra, pitch="p.csv"):
    return ["fly", "saturn_v_class", "--pitch", d / pitch, "--schedule", d / "g.csv",
            "--filter", example_path("saturn_v_class").with_name("saturn_v_filter.toml"),
            "--no-plots", "--out", out, *extra]


@pytest.mark.parametrize("extra, want", [
    (["--t-end", "1000000"], "t_end_s (--t-end) = 1e+06 s is after the end of the flight"),
    (["--runs", "1", "--winds", "0"], "--winds: 0 is not an integer in [1, 100000]"),
    (["--runs", "1", "--winds", "1000000000"], "--winds: 1000000000 is not an integer"),
    (["--runs", "1", "--winds", "no_such_folder"], "--winds: 'no_such_folder' is neither"),
    (["--runs", "0", "--winds", "2"], "--winds: --runs 0 flies only the nominal vehicle"),
    (["--runs", "0", "--dispersions", example_path("saturn_v_class").with_name(
        "dispersions.toml")], "--dispersions: --runs 0 flies only the nominal vehicle"),
])
def test_fly_options_that_were_ignored_or_unnamed(design, tmp_path, capsys, extra, want):
    out = tmp_path / "F"
    rc, err = _run(_fly(design, out, *extra), capsys)
    assert rc == 2 and want in err, err
    assert not out.exists()


@pytest.mark.parametrize("column, value, want", [
    ("mach", -1.0, "mach"), ("speed_m_s", -5.0, "speed_m_s"), ("q_Pa", -100.0, "q_Pa")])
def test_pitch_csv_with_negative_speeds_is_refused_not_clamped(design, tmp_path, capsys,
                                                              column, value, want):
    tab = read_table(design / "p.csv")
    cols = {k: list(tab[k]) for k in tab.columns}
    cols[column][5] = value
    write_table(tmp_path / "bad.csv", cols, meta=dict(tab.meta))
    out = tmp_path / "F"
    rc, err = _run(["fly", "saturn_v_class", "--pitch", tmp_path / "bad.csv", "--schedule",
                    design / "g.csv", "--no-plots", "--out", out], capsys)
    assert rc == 2 and "bad.csv" in err and want in err and str(value) in err, err
    assert not out.exists()


def test_pitch_csv_of_another_kind_is_refused(design, tmp_path, capsys):
    tab = read_table(design / "p.csv")
    write_table(tmp_path / "k.csv", {k: list(tab[k]) for k in tab.columns},
                meta=dict(tab.meta, kind="bogus"))
    rc, err = _run(["fly", "saturn_v_class", "--pitch", tmp_path / "k.csv", "--schedule",
                    design / "g.csv", "--no-plots", "--out", tmp_path / "F"], capsys)
    assert rc == 2 and "k.csv" in err and "kind = 'bogus'" in err, err


def test_dispersion_description_is_limited_like_a_vehicle_files_text(tmp_path):
    from lvctl.errors import InputError
    from lvctl.flight import read_dispersions

    f = tmp_path / "d.toml"
    f.write_text('format = "lvctl-dispersions"\nversion = 1\ndescription = "'
                 + "x" * 5000 + '"\n')
    with pytest.raises(InputError, match="description.*5000 characters"):
        read_dispersions(f)


def test_filter_design_table_of_the_signoff_method_is_refused(design, tmp_path, capsys):
    # --method signoff writes no table: a --table asked for was silently not written
    out = tmp_path / "f.toml"
    rc, err = _run(["filter-design", "saturn_v_class", "--schedule", design / "g.csv",
                    "--out", out, "--table", tmp_path / "t.csv"], capsys)
    assert rc == 2 and "--table" in err and "only --method windows" in err, err
    assert not out.exists() and not (tmp_path / "t.csv").exists()
