"""Run the command line as the hostile-input tests do: the exit code and stderr, checked.

``run_cli(args, capsys)`` calls ``lvctl.cli.main.main`` with the arguments as strings; an
argparse refusal (``SystemExit``) gives its code. Nothing a user can cause may end in a
traceback or the internal-error line (exit 70): both fail the calling test here.
"""

from __future__ import annotations

import warnings

from lvctl.cli.main import main as cli

__all__ = ["run_cli"]


def run_cli(args, capsys, *, warnings_as_errors: bool = False) -> tuple[int, str]:
    """``(exit code, stderr)`` of ``lvctl ARGS``, asserting no traceback and no exit 70.

    ``warnings_as_errors``: a warning (e.g. a RuntimeWarning before a refusal) fails too.
    """
    with warnings.catch_warnings():
        if warnings_as_errors:
            warnings.simplefilter("error")
        try:
            rc = cli([str(a) for a in args])
        except SystemExit as exc:  # argparse refused the value where it is parsed
            rc = exc.code
    err = capsys.readouterr().err
    assert "Traceback" not in err and "internal error" not in err, err
    return rc, err
