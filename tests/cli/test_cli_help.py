"""Every option of every command has help, and ``lvctl --help`` lists every command."""

import argparse

from lvctl.cli.main import build_parser, main


def _actions(parser, path):
    for a in parser._actions:
        if isinstance(a, argparse._SubParsersAction):
            for name, sub in a.choices.items():
                yield from _actions(sub, [*path, name])
        elif not isinstance(a, argparse._HelpAction | argparse._VersionAction):
            yield " ".join(path), a


def test_every_option_has_help():
    missing = [f"{cmd} {'/'.join(a.option_strings) or a.dest}"
               for cmd, a in _actions(build_parser(), ["lvctl"])
               if not a.help or a.help == argparse.SUPPRESS]
    assert not missing, "options without help: " + ", ".join(missing)


def test_help_lists_every_command(capsys):
    try:
        main(["--help"])
    except SystemExit as exc:
        assert exc.code == 0
    out = capsys.readouterr().out
    for cmd in ("check", "optimise-pitch", "schedule", "filter-design", "codesign",
                "stability", "loads", "pogo", "wind", "demo"):
        assert cmd in out, cmd
