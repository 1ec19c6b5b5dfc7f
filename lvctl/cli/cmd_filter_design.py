"""``lvctl filter-design VEHICLE --schedule gains.csv --out filter.toml``: bending filter.

Searches the forward bending filter over time slices times dispersions with a fixed
accelerometer low-pass, either against the sign-off's own checks
(``--method signoff``, :func:`lvctl.design.search.search_filter`, the
default) or the Ares-I style windows of :func:`lvctl.design.optimise_filter`
(``--method windows``), and writes the filter file (TOML) for ``lvctl stability
--filter`` (and, for ``windows``, the per-loop design table, CSV). Exit 0 when the
design meets every requirement on every loop, 1 when not (the best filter found is
still written), 2 on bad input.
"""

from __future__ import annotations

import argparse

from lvctl.core.limits import SAMPLE_TIME_RANGE_S

from lvctl.cli._types import SEED, count, real
from lvctl.errors import InputError

from lvctl.cli._requirements import add_requirement_args, requirements_from_args
from lvctl.cli._vehicle import add_trajectory_arg, flown_vehicle
from lvctl.vehicle.schema import MAX_MODES

__all__ = ["register", "run"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``filter-design`` sub-command."""
    p = sub.add_parser(
        "filter-design",
        help="optimise a bending filter across flight (slices x dispersions), write TOML",
        description="Differential-evolution search of the forward bending filter (resonant "
        "low-pass, second low-pass, notch, lead/lag; bilinear at T_c) maximising the worst "
        "requirement slack over time slices and dispersions.",
    )
    p.add_argument("vehicle", help="vehicle file or bundled name")
    add_trajectory_arg(p, "design the filter")
    p.add_argument("--schedule", required=True, help="gain schedule CSV (lvctl schedule)")
    p.add_argument("--out", required=True, help="filter file to write (TOML)")
    p.add_argument("--table", help="per-loop design table CSV of --method windows (default: "
                   "beside --out); --method signoff writes none")
    p.add_argument("--method", choices=("signoff", "windows"), default="signoff",
                   help="score candidates on the full sign-off checks, or on mode windows")
    p.add_argument("--slices", type=count(2, 10_000), default=8,
                   help="time slices the filter is designed on")
    p.add_argument("--t-start", type=real(), help="first slice [s] (default: schedule start)")
    p.add_argument("--t-end", type=real(), help="last slice [s] (default: schedule end)")
    p.add_argument("--sample-time-s", type=real(lo=SAMPLE_TIME_RANGE_S[0],
                                                       hi=SAMPLE_TIME_RANGE_S[1]), default=0.025,
                   help="control period T_c [s]")
    p.add_argument("--accelerometer-filter-hz", type=real(lo=0.0), default=0.02,
                   help="low-pass corner on the accelerometer (0: none)")
    p.add_argument("--accelerometer-damping", type=real(lo=0.0, lo_open=True),
                   help="second-order accelerometer low-pass with this damping "
                        "(default: first order)")
    p.add_argument("--second-lead", action="store_true",
                   help="template with a second lead/lag section")
    p.add_argument("--modes", type=count(0, MAX_MODES),
                   help=f"bending modes kept, 0 to {MAX_MODES} (default: the vehicle's)")
    p.add_argument("--no-dispersions", action="store_true", help="nominal plant only")
    p.add_argument("--maxiter", type=count(1, 100_000), default=40,
                   help="differential-evolution generations")
    p.add_argument("--popsize", type=count(1, 1000), default=10,
                   help="differential-evolution population per parameter")
    p.add_argument("--seed", type=SEED, default=0,
                   help="seed of the search (same seed, same design)")
    add_requirement_args(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Design the filter; return 0 if it meets the requirements, else 1."""
    from pathlib import Path

    from lvctl.autopilot import GainSchedule
    from lvctl.design.filter_file import write_filter
    from lvctl.design.filter_job import FilterJob, filter_design_vehicle
    from lvctl.io import atomic_outputs, write_table

    if args.table and args.method != "windows":  # asked for, never written: refused first
        raise InputError(f"--table {args.table}: only --method windows writes a design table")
    job = FilterJob(method=args.method, slices=args.slices, t_start_s=args.t_start,
                    t_end_s=args.t_end, sample_time_s=args.sample_time_s,
                    accelerometer_filter_hz=args.accelerometer_filter_hz,
                    accelerometer_damping=args.accelerometer_damping,
                    second_lead=args.second_lead, n_modes=args.modes,
                    dispersions=not args.no_dispersions,
                    requirements=requirements_from_args(args), maxiter=args.maxiter,
                    popsize=args.popsize, seed=args.seed)
    d = filter_design_vehicle(flown_vehicle(args), GainSchedule.from_csv(args.schedule),
                              job=job, schedule_name=str(args.schedule))
    out = Path(args.out)
    written = [str(out)]
    with atomic_outputs() as outs:  # the filter and its table, or neither
        write_filter(outs.path(out), d.filter_file)
        if d.table is not None:
            tab = Path(args.table) if args.table else out.with_suffix(".csv")
            write_table(outs.path(tab), d.table,
                        comment="lvctl filter-design table (-999: no crossover)",
                        meta={"dispersion_index": d.dispersion_index})
            written.append(str(tab))
    n_disp = len(d.filter_file.design["dispersions"].split(", "))
    print(f"{d.filter_file.design['vehicle']}: {d.n_loops} loops ({len(d.t_s)} slices "
          f"{d.t_s[0]:g}-{d.t_s[-1]:g} s x {n_disp} dispersions), {d.n_evaluations} filter "
          f"evaluations ({args.method})")
    print(f"  worst slack {d.worst_slack:+.3f}; closed loops stable {d.n_stable}/{d.n_loops}; "
          f"{'meets' if d.meets else 'does NOT meet'} the requirements (on the design grid; "
          "sign off with lvctl stability)")
    print(f"  wrote {' and '.join(written)}")
    return 0 if d.meets else 1
