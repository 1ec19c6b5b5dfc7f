"""The vehicle a design command flies: a file or bundled name, optionally along ``--trajectory``."""

from __future__ import annotations

import argparse

__all__ = ["add_trajectory_arg", "flown_vehicle"]


def add_trajectory_arg(p: argparse.ArgumentParser, what: str) -> None:
    """Add ``--trajectory CSV`` (a pitch program from ``lvctl optimise-pitch``)."""
    p.add_argument("--trajectory",
                   help=f"trajectory CSV to {what} along (e.g. from lvctl optimise-pitch; "
                        "default: the vehicle's [nominal])")


def flown_vehicle(args: argparse.Namespace):
    """Load ``args.vehicle``; with ``args.trajectory`` its ``[nominal]`` is that trajectory."""
    from lvctl.models import read_trajectory, with_trajectory
    from lvctl.vehicle import load_vehicle

    vehicle = load_vehicle(args.vehicle)
    if getattr(args, "trajectory", None):
        vehicle = with_trajectory(vehicle, read_trajectory(args.trajectory))
    return vehicle
