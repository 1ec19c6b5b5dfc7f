"""Argument types that check a value where it is parsed (argparse names the option).

``lvctl stability --slices 0`` ends in ``argument --slices: 0 is not an integer in
[1, 10000]`` and exit 2, before any work or allocation.
"""

from __future__ import annotations

import argparse
import math
import re

from lvctl.errors import InputError
from lvctl.io.table import number_cell

_INTEGER = re.compile(r"[+-]?[0-9]+\Z")

__all__ = ["count", "real", "figure_file", "SEED", "MAX_DELAY_S", "delay_fits"]


def count(lo: int = 1, hi: int = 10_000):
    """An integer in ``[lo, hi]`` (counts, sizes, iterations), in ASCII digits."""
    def parse(text: str) -> int:
        if not _INTEGER.match(text.strip(" \t")):  # int() also takes 1_0 and other scripts
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer (ASCII digits)")
        v = int(text, 10)
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"{text} is not an integer in [{lo}, {hi}]")
        return v

    parse.__name__ = "integer"
    return parse


def real(*, lo: float | None = None, hi: float | None = None, lo_open: bool = False,
         hi_open: bool = False, allow_inf: bool = False):
    """A finite float (``inf`` only with ``allow_inf``), optionally bounded."""
    def parse(text: str) -> float:
        try:  # ASCII decimal notation, as in a CSV cell (float() also takes 1_0, NBSP)
            v = number_cell(text.strip(" \t"))
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{text!r} is not a number (ASCII decimal notation, e.g. 0.025 or 1e-3)"
            ) from None
        if math.isnan(v) or (math.isinf(v) and not (allow_inf and v > 0)):
            raise argparse.ArgumentTypeError(f"{text} is not a finite number")
        if lo is not None and (v < lo or (lo_open and v == lo)):
            raise argparse.ArgumentTypeError(f"{text} must be {'>' if lo_open else '>='} {lo:g}")
        if hi is not None and (v > hi or (hi_open and v == hi)):
            raise argparse.ArgumentTypeError(f"{text} must be {'<' if hi_open else '<='} {hi:g}")
        return v

    parse.__name__ = "number"
    return parse


def figure_file(text: str):
    """A figure's destination whose suffix names a format matplotlib writes (PNG without one).

    Checked where parsed, so that the message names the option and the path the user
    gave (not the temporary file the figure is written to) before any work.
    """
    from pathlib import Path

    from lvctl.plot.common import figure_format

    try:
        figure_format(text)
    except InputError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return Path(text)


figure_file.__name__ = "figure file"


#: Seeds of numpy's generators: 0 to 2**32 - 1.
SEED = count(0, 2**32 - 1)

#: Longest computation delay (``--delay-s``) accepted: 1 s, and 10 control periods. A
#: flight computer's computation delay is a fraction of its frame (a few frames with
#: transport lags); a delay of k periods adds k states (``z^-k``) to every sampled loop,
#: so a nonsense value (1e6 s) would ask for millions of states. 1 s is also a full
#: turn of phase at 1 Hz, far inside any launch vehicle's bending band: no loop with
#: such a delay is stabilised.
MAX_DELAY_S = 1.0
MAX_DELAY_PERIODS = 10


def delay_fits(delay_s: float, sample_time_s: float, source: str) -> None:
    """Refuse a ``--delay-s`` longer than :data:`MAX_DELAY_PERIODS` control periods.

    ``source`` names where ``sample_time_s`` came from (e.g. ``"--sample-time-s"``).
    """
    if delay_s > MAX_DELAY_PERIODS * sample_time_s * (1 + 1e-12):
        raise InputError(f"--delay-s {delay_s:g}: more than {MAX_DELAY_PERIODS} control "
                         f"periods of T_c = {sample_time_s:g} s ({source}); a computation "
                         f"delay is at most a few frames (at most "
                         f"{MAX_DELAY_PERIODS * sample_time_s:g} s here)")


def time_window(args, t_first: float, t_last: float, *, start: float | None = None,
                end: float | None = None, what: str = "the trajectory") -> tuple[float, float]:
    """``(t0, t1)`` from ``--t-start`` / ``--t-end`` inside ``[t_first, t_last]``.

    Defaults: ``start`` / ``end`` (else the bounds). The error names both options,
    their values and the range they must lie in.
    """
    t0 = args.t_start if getattr(args, "t_start", None) is not None else (
        t_first if start is None else start)
    t1 = args.t_end if getattr(args, "t_end", None) is not None else (
        t_last if end is None else end)
    tol = 1e-9 * max(1.0, abs(t_last))
    if not (t_first - tol <= t0 < t1 <= t_last + tol):
        raise InputError(f"--t-start {t0:g} and --t-end {t1:g} s must satisfy {t_first:g} <= "
                         f"--t-start < --t-end <= {t_last:g} s ({what})")
    return float(t0), float(t1)


def output_folder(path, option: str) -> None:
    """Before any work: ``path`` (an output folder) is not an existing file."""
    from pathlib import Path

    p = Path(path)
    if p.exists() and not p.is_dir():
        raise InputError(f"{option} {p}: is a file; an output folder was expected")
    for up in p.parents:
        if up.exists():
            if not up.is_dir():
                raise InputError(f"{option} {p}: {up} is a file, not a folder")
            break
