"""The requirement options shared by ``stability``, ``codesign`` and ``filter-design``.

One set of options builds one :class:`lvctl.signoff.Requirements`, so that the
searches score a design against exactly what ``lvctl stability`` checks.
"""

from __future__ import annotations

import argparse
import re

from lvctl.cli._types import real
from lvctl.errors import InputError

__all__ = ["add_requirement_args", "requirements_from_args"]


def add_requirement_args(p: argparse.ArgumentParser) -> None:
    """Add the ``requirements`` option group (defaults of :class:`Requirements`)."""
    g = p.add_argument_group("requirements (the same for lvctl stability, codesign and "
                             "filter-design)")
    g.add_argument("--gm-db", type=real(), default=6.0, help="|GM| at every phase crossover [dB]")
    g.add_argument("--pm-deg", type=real(), default=30.0,
                   help="|PM| at every gain crossover [deg]")
    g.add_argument("--mode-gain-db", type=real(), default=-6.0,
                   help="gain stabilisation: peak loop gain at most this [dB]")
    g.add_argument("--phase-window-deg", type=real(), nargs=2, default=(-60.0, 60.0),
                   metavar=("LO", "HI"), help="phase stabilisation window of the loop phase "
                                              "[deg]")
    g.add_argument("--bending-policy", choices=("either", "gain", "phase"), default="either",
                   help="bending modes must be gain or phase stabilised (either), or one")
    g.add_argument("--check-slosh", action="store_true",
                   help="require slosh modes gain or phase stabilised too")
    g.add_argument("--min-delay-margin-s", type=real(), default=0.0,
                   help="required delay margin [s] (0: not checked)")
    g.add_argument("--min-disk-margin", type=real(), default=0.0,
                   help="required disk margin alpha (0: not checked)")
    g.add_argument("--drift-tolerance-rad-s", type=real(), default=5e-3,
                   help="accepted |drift root| of the drift-minimum law [rad/s]; crossovers "
                        "below tolerance / 2 pi Hz are then not margins (0: strict)")


#: The option of each :class:`Requirements` field set from the command line.
_FLAGS = {"gain_margin_db": "--gm-db", "phase_margin_deg": "--pm-deg",
          "mode_gain_db": "--mode-gain-db", "phase_window_deg": "--phase-window-deg",
          "min_delay_margin_s": "--min-delay-margin-s", "min_disk_margin": "--min-disk-margin",
          "drift_tolerance_rad_s": "--drift-tolerance-rad-s"}
_FIELD_ERROR = re.compile(r"Requirements: (\w+)=.*? must be (?:finite and )?(.+)\Z", re.S)


def requirements_from_args(args: argparse.Namespace):
    """The :class:`lvctl.signoff.Requirements` of the parsed options.

    Raises
    ------
    lvctl.errors.InputError
        A requirement out of range, named by its option and value
        (``--pm-deg 1000: must be in (0, 180)``).
    """
    from lvctl.signoff.requirements import Requirements

    try:
        return Requirements(gain_margin_db=args.gm_db, phase_margin_deg=args.pm_deg,
                            mode_gain_db=args.mode_gain_db,
                            phase_window_deg=tuple(args.phase_window_deg),
                            bending_policy=args.bending_policy, check_slosh=args.check_slosh,
                            min_delay_margin_s=args.min_delay_margin_s,
                            min_disk_margin=args.min_disk_margin,
                            drift_tolerance_rad_s=args.drift_tolerance_rad_s)
    except InputError as exc:  # the model names its field: name the option instead
        m = _FIELD_ERROR.match(str(exc))
        if m is None or m.group(1) not in _FLAGS:
            raise
        flag = _FLAGS[m.group(1)]
        value = getattr(args, flag[2:].replace("-", "_"))
        text = " ".join(f"{v:g}" for v in value) if isinstance(value, (list, tuple)) \
            else f"{value:g}"
        raise InputError(f"{flag} {text}: must be {m.group(2)}") from None
