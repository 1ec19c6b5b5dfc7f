"""``lvctl modes VEHICLE --out modes.csv``: write the vehicle's bending modes to a modal CSV.

Examples::

    lvctl modes saturn_v_class --out modes.csv
    lvctl modes saturn_v_class --times 30 60 90 --n-modes 2 --out modes.csv

The CSV (:mod:`lvctl.vehicle.modal_csv`) is what a vehicle file's ``[structure]
modes_csv`` reads: edit it, or replace it by your own finite-element model's modes.
Exit codes: 0 written, 2 bad input (via :mod:`lvctl.cli.main`).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from lvctl.cli._types import count, real
from lvctl.errors import InputError
from lvctl.io import atomic_outputs
from lvctl.vehicle import load_vehicle, write_modal_csv
from lvctl.vehicle.schema import MAX_MODES

__all__ = ["register", "run"]

#: Most flight times (each a finite-element eigen-solve) and stations asked for, and most
#: rows (modes x times x stations) written: a table far beyond any finite-element model's
#: output is a typing slip, refused before the work.
MAX_TIMES = 1000
MAX_STATIONS = 10_000
MAX_ROWS = 2_000_000


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``modes`` sub-command."""
    p = sub.add_parser(
        "modes",
        help="write the bending modes lvctl computes for a vehicle to a modal-data CSV",
        description="Tabulate the vehicle's bending modes (frequency, generalized mass, "
        "damping, shape and slope; from its beam, or its own modal tables) at flight times "
        "and body stations, one row per mode, time and station. A vehicle file reads the "
        "CSV back with [structure] modes_csv = \"modes.csv\".",
    )
    p.add_argument("vehicle", help="vehicle file or bundled name")
    p.add_argument("--out", required=True, help="output CSV")
    p.add_argument("--times", type=real(lo=0.0), nargs="+", metavar="T_S",
                   help="flight times [s], increasing (default: the beam's mass times)")
    p.add_argument("--stations", type=real(), nargs="+", metavar="X_M",
                   help="body stations [m], increasing (default: the finite-element nodes "
                        "and the model's gimbal, sensor, aerodynamic, load and slosh "
                        "stations)")
    p.add_argument("--n-modes", type=count(1, MAX_MODES),
                   help=f"bending modes, 1 to {MAX_MODES} (default: the vehicle's)")
    p.set_defaults(func=run)


def _values(xs) -> str:
    return " ".join(f"{x:g}" for x in xs)


def _increasing(values, option: str) -> None:
    for a, b in zip(values, values[1:], strict=False):
        if not b > a:
            raise InputError(f"{option} {_values(values)}: must increase strictly ({b:g} "
                             f"after {a:g})")


def run(args: argparse.Namespace) -> int:
    """Tabulate the modes and write the CSV; return the exit code."""
    from lvctl.models.modal_tables import mode_tables

    for option, values, most in (("--times", args.times, MAX_TIMES),
                                 ("--stations", args.stations, MAX_STATIONS)):
        if values and len(values) > most:
            raise InputError(f"{option}: {len(values)} values, at most {most} (got "
                             f"{_values(values[:3])} ...)")
    vehicle = load_vehicle(args.vehicle)
    if args.times:
        _increasing(args.times, "--times")
    if args.stations:
        _increasing(args.stations, "--stations")
    if args.times and args.stations:
        st = vehicle.structure
        n = args.n_modes or (st.beam.n_modes if st is not None and st.beam is not None
                             else MAX_MODES)
        rows = len(args.times) * len(args.stations) * n
        if rows > MAX_ROWS:
            raise InputError(f"--times ({len(args.times)} values) x --stations "
                             f"({len(args.stations)}) x {n} modes (--n-modes): {rows:.3g} rows,"
                             f" at most {MAX_ROWS:g}")
    try:
        modes = mode_tables(vehicle, args.times, station_m=args.stations, n_modes=args.n_modes)
    except InputError as exc:  # name the option the library's argument came from
        msg = str(exc)
        if args.times and msg.startswith("t_s"):
            raise InputError(f"--times {_values(args.times)}: {msg}") from None
        if args.stations and msg.startswith("station_m"):
            raise InputError(f"--stations {_values(args.stations)}: {msg}") from None
        raise
    out = Path(args.out)
    src = "beam finite elements" if vehicle.structure.beam is not None else "modal tables"
    with atomic_outputs() as outs:
        write_modal_csv(modes, outs.path(out), meta={"vehicle": vehicle.name,
                                                     "source": f"lvctl modes ({src})"})
    m0 = modes[0]
    print(f"{vehicle.name}: {len(modes)} bending mode(s) at {len(m0.t_s)} time(s), "
          f"{m0.t_s[0]:g}-{m0.t_s[-1]:g} s, {len(m0.x_m)} stations, "
          f"{m0.x_m[0]:g}-{m0.x_m[-1]:g} m ({src})")
    for m in modes:
        print(f"  {m.name}: {min(m.freq_hz):.4g}-{max(m.freq_hz):.4g} Hz")
    print(f"  wrote {out}")
    return 0
