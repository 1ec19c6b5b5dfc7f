"""Argument types that check a value where it is parsed (argparse names the option).

``lvctl stability --slices 0`` ends in ``argument --slices: 0 is not an integer in
[1, 10000]`` and exit 2, before any work or allocation.
"""

from __future__ import annotations

import argparse
import math

from lvctl.errors import InputError

__all__ = ["count", "real", "SEED"]


def count(lo: int = 1, hi: int = 10_000):
    """An integer in ``[lo, hi]`` (counts, sizes, iterations)."""
    def parse(text: str) -> int:
        try:
            v = int(text, 10)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"{text} is not an integer in [{lo}, {hi}]")
        return v

    parse.__name__ = "integer"
    return parse


def real(*, lo: float | None = None, hi: float | None = None, lo_open: bool = False,
         allow_inf: bool = False):
    """A finite float (``inf`` only with ``allow_inf``), optionally bounded."""
    def parse(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        if math.isnan(v) or (math.isinf(v) and not (allow_inf and v > 0)):
            raise argparse.ArgumentTypeError(f"{text} is not a finite number")
        if lo is not None and (v < lo or (lo_open and v == lo)):
            raise argparse.ArgumentTypeError(f"{text} must be {'>' if lo_open else '>='} {lo:g}")
        if hi is not None and v > hi:
            raise argparse.ArgumentTypeError(f"{text} must be <= {hi:g}")
        return v

    parse.__name__ = "number"
    return parse


#: Seeds of numpy's generators: 0 to 2**32 - 1.
SEED = count(0, 2**32 - 1)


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


def trajectory_fits(vehicle, traj, path) -> None:
    """The trajectory ``path`` lies within the vehicle's powered flight."""
    t_end = max(float(st.t_burnout_s) for st in vehicle.stages)
    t = [float(x) for x in traj.t_s]
    if t[0] < -1e-9 or t[-1] > t_end + 1e-6 * max(1.0, t_end):
        raise InputError(f"{path}: the trajectory runs {t[0]:g}-{t[-1]:g} s, beyond the "
                         f"powered flight of {vehicle.name}, 0-{t_end:g} s (the last "
                         "burnout)")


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
