"""``lvctl demo``: the whole pipeline on a bundled vehicle."""

from __future__ import annotations

import argparse

__all__ = ["register", "run"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``demo`` sub-command."""
    p = sub.add_parser(
        "demo",
        help="run the whole pipeline on a bundled vehicle, writing CSVs, plots and a report",
    )
    p.add_argument("--out", default="out/demo", help="output folder (default: out/demo)")
    p.add_argument("--vehicle", default="saturn_v_class", help="bundled vehicle or file")
    p.add_argument("--fast", action="store_true", help="coarser grids (a quick check)")
    p.add_argument("--trajectory", metavar="CSV",
                   help="fly this pitch program (e.g. from lvctl optimise-pitch) instead of "
                        "optimising one in the demo")
    p.add_argument("--feed", metavar="FEED.toml",
                   help="POGO feed-system file (default: the bundled one of a bundled "
                        "vehicle; without one POGO is skipped with a note)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the demo; 0 when every checked requirement is met, 1 (naming them) otherwise.

    The products are written either way: a failed requirement is a finding about the
    design, reported in the summary, the report and on standard error.
    """
    import sys

    from lvctl.cli._demo import run_demo

    if args.feed:  # the inputs are checked before the work, not after the pitch program
        from lvctl.pogo.config import load_feed

        load_feed(args.feed)
    if args.trajectory:
        from lvctl.models import read_trajectory

        read_trajectory(args.trajectory)

    results = run_demo(args.out, vehicle=args.vehicle, fast=args.fast, feed=args.feed,
                       trajectory=args.trajectory)
    failed = [r for r in results if not r.ok]
    for r in failed:
        rows = "; ".join(f"{q}: {v}" for q, v in r.summary)
        print(f"lvctl demo: requirement not met in step {r.name!r} ({rows})", file=sys.stderr)
    return 1 if failed else 0
