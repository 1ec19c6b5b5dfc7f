"""The CLI's last-resort handler and grouped outputs (exit codes 2, 70, 130, 143)."""

from __future__ import annotations

import argparse
from pathlib import Path

import pytest

from lvctl.cli import main as main_mod
from lvctl.cli.main import EXIT_CODES, Terminated, main as cli
from lvctl.errors import InputError
from lvctl.io import atomic_outputs


def _with_func(monkeypatch, func):
    """Make ``lvctl check`` run ``func`` instead of its own command."""
    real = main_mod.build_parser

    def build():
        parser = real()
        for action in parser._subparsers._group_actions:
            if isinstance(action, argparse._SubParsersAction):
                action.choices["check"].set_defaults(func=func)
        return parser

    monkeypatch.setattr(main_mod, "build_parser", build)


@pytest.mark.parametrize("exc, code, says", [
    (NotADirectoryError(20, "Not a directory", "/x/file.csv/out.csv"), 2,
     "/x/file.csv/out.csv: Not a directory"),
    (OSError(28, "No space left on device", "/disk/out.csv"), 2,
     "/disk/out.csv: No space left on device"),
    (MemoryError(), 2, "not enough memory"),
    (KeyboardInterrupt(), 130, "interrupted"),
    (Terminated(), 143, "terminated"),
    (InputError("f.csv: column 'x' = 'a' is not a number"), 2, "column 'x' = 'a'"),
    (RuntimeError("boom"), 70, "internal error (a bug in lvctl"),
])
def test_every_exception_has_its_exit_code(monkeypatch, capsys, exc, code, says):
    def func(args):
        raise exc

    _with_func(monkeypatch, func)
    assert cli(["check", "saturn_v_class"]) == code
    err = capsys.readouterr().err
    assert says in err and "Traceback" not in err, err
    assert err.count("\n") == 1, "one line"


def test_debug_prints_the_traceback_of_an_internal_error(monkeypatch, capsys):
    def func(args):
        raise RuntimeError("boom")

    _with_func(monkeypatch, func)
    assert cli(["--debug", "check", "saturn_v_class"]) == 70
    err = capsys.readouterr().err
    assert "Traceback" in err and "RuntimeError: boom" in err


def test_exit_code_table_is_the_readme_table():
    text = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    for code in EXIT_CODES.values():
        assert f"| {code} |" in text, f"README exit-code table lacks {code}"


def test_outputs_are_renamed_together_or_not_at_all(tmp_path):
    a, b = tmp_path / "a.csv", tmp_path / "b.png"
    a.write_text("old a")
    with pytest.raises(RuntimeError), atomic_outputs() as out:
        out.path(a).write_text("new a")
        out.path(b).write_text("new b")
        raise RuntimeError("the plot failed")
    assert a.read_text() == "old a" and not b.exists(), "nothing replaced"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv"], "no temporary left"
    with atomic_outputs() as out:
        out.path(a).write_text("new a")
        out.path(b).write_text("new b")
    assert a.read_text() == "new a" and b.read_text() == "new b"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv", "b.png"]
    with pytest.raises(InputError, match="is a folder"), atomic_outputs() as out:
        out.path(tmp_path)


def test_schedule_plot_failure_leaves_no_table(tmp_path, monkeypatch, capsys):
    import lvctl.plot.autopilot as pa

    def broken(*a, **k):
        raise OSError(28, "No space left on device", str(tmp_path / "g.png"))

    monkeypatch.setattr(pa, "plot_schedule", broken)
    out = tmp_path / "g.csv"
    assert cli(["schedule", "saturn_v_class", "--slices", "4", "--out", str(out)]) == 2
    assert "No space left on device" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == [], "neither the table nor a temporary file"


@pytest.mark.parametrize("argv, says", [
    (["schedule", "saturn_v_class", "--slices", "0", "--out", "x.csv"],
     "argument --slices: 0 is not an integer in [2, 100000]"),
    (["schedule", "saturn_v_class", "--slices", "200000000", "--out", "x.csv"],
     "argument --slices: 200000000 is not an integer"),
    (["loads", "saturn_v_class", "--winds", "3", "--dt", "0", "--out", "o"],
     "argument --dt: 0 must be > 0"),
    (["optimise-pitch", "saturn_v_class", "--max-q-pa", "-1", "--out", "p.csv"],
     "argument --max-q-pa: -1 must be > 0"),
    (["stability", "saturn_v_class", "--schedule", "g.csv", "--report", "r",
      "--sample-time-s", "nan"], "argument --sample-time-s: nan is not a finite number"),
    (["wind", "ensemble", "--n", "1000000000", "--out", "w"],
     "argument --n: 1000000000 is not an integer in [1, 1000000]"),
])
def test_options_are_checked_where_parsed(argv, says, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exc:
        cli(argv)
    assert exc.value.code == 2
    assert says in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []
