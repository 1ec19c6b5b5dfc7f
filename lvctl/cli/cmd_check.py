"""``lvctl check FILE|EXAMPLE``: validate a vehicle file and print its summary."""

from __future__ import annotations

import argparse
import sys

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``check`` sub-command."""
    p = sub.add_parser(
        "check",
        help="validate a vehicle file (or bundled example) and print its summary",
        description="Validate a vehicle file. Exit 0 and print a summary when it is valid; "
        "print every problem, one per line, and exit 2 when it is not.",
    )
    p.add_argument("vehicle", help="a vehicle TOML file or the name of a bundled vehicle")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Check the vehicle; return the exit code."""
    from lvctl.errors import VehicleError
    from lvctl.vehicle import load_vehicle

    try:
        vehicle = load_vehicle(args.vehicle)
    except VehicleError as exc:
        print(f"{len(exc.problems)} problem(s) in {exc.path or args.vehicle}:", file=sys.stderr)
        for line in str(exc).splitlines():
            print(line, file=sys.stderr)
        return 2
    problems = _structural_problems(vehicle)
    if problems:
        print(f"{len(problems)} problem(s) in {args.vehicle}:", file=sys.stderr)
        for line in problems:
            print(f"{args.vehicle}: {line}", file=sys.stderr)
        return 2
    print(vehicle.summary())
    print("ok")
    return 0


def _structural_problems(vehicle) -> list[str]:
    """Check that the beam's running mass reconciles with the mass table and has modes.

    The yaw plane too, when the file gives yaw-plane data (``yaw_inertia_kg_m2`` or
    ``[structure_yaw]``): its beam must reconcile with the yaw inertia, as the pitch
    plane's with the pitch inertia, or every yaw-plane analysis would refuse the file.
    """
    out = _plane_problems(vehicle, "structure", "inertia")
    if vehicle.structure_yaw is not None or any(
            st.mass.yaw_inertia_kg_m2 is not None for st in vehicle.stages):
        from lvctl.models.axes import yaw_plane

        key = "structure_yaw" if vehicle.structure_yaw is not None else "structure"
        out += _plane_problems(yaw_plane(vehicle), key, "yaw_inertia_kg_m2", yaw=True)
    return out


def _plane_problems(vehicle, key: str, inertia: str, yaw: bool = False) -> list[str]:
    import re

    from lvctl.errors import LvctlError
    from lvctl.models.slices import structural_modes_at

    st = vehicle.structure
    if st is None or st.beam is None:
        return []
    out = []
    t = [bm.t_s for bm in st.beam.mass]
    span = (f"the beam's mass snapshots span {t[0]:g}-{t[-1]:g} s, the flight "
            f"0-{vehicle.t_end_s:g} s")
    plane = (f"; the yaw plane: {key}.beam with stages[*].mass.{inertia}" if yaw else "")
    for bm in st.beam.mass:
        where = f"{key}.beam.mass at t = {bm.t_s} s"
        try:
            modes = structural_modes_at(vehicle, bm.t_s)
        except LvctlError as exc:
            msg = re.sub(r"^\S+( \(or structure\))?\.beam\.mass at t = \S+ s:?\s*", "",
                         str(exc))
            out.append(f"{where} ({span}{plane}): {msg}")
            continue
        if modes.freq_hz.size and not modes.freq_hz[0] > 0:
            out.append(f"{key}.beam at t = {bm.t_s} s: first mode {modes.freq_hz[0]} Hz")
    return out
