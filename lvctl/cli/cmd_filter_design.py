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

from lvctl.cli._types import SEED, count, real, schedule_covers

from lvctl.cli._requirements import add_requirement_args, requirements_from_args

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
    p.add_argument("--schedule", required=True, help="gain schedule CSV (lvctl schedule)")
    p.add_argument("--out", required=True, help="filter file to write (TOML)")
    p.add_argument("--table", help="design table CSV (default: beside --out)")
    p.add_argument("--method", choices=("signoff", "windows"), default="signoff",
                   help="score candidates on the full sign-off checks, or on mode windows")
    p.add_argument("--slices", type=count(2, 10_000), default=8,
                   help="time slices the filter is designed on")
    p.add_argument("--t-start", type=real(), help="first slice [s] (default: schedule start)")
    p.add_argument("--t-end", type=real(), help="last slice [s] (default: schedule end)")
    p.add_argument("--sample-time-s", type=real(lo=0.0, lo_open=True), default=0.025,
                   help="control period T_c [s]")
    p.add_argument("--accelerometer-filter-hz", type=real(lo=0.0), default=0.02,
                   help="low-pass corner on the accelerometer (0: none)")
    p.add_argument("--accelerometer-damping", type=real(lo=0.0, lo_open=True),
                   help="second-order accelerometer low-pass with this damping "
                        "(default: first order)")
    p.add_argument("--second-lead", action="store_true",
                   help="template with a second lead/lag section")
    p.add_argument("--modes", type=count(0, 100),
                   help="bending modes kept (default: the vehicle's)")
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

    import numpy as np

    from lvctl.autopilot import GainSchedule
    from lvctl.errors import InputError
    from lvctl.design.filter_file import FilterFile, FilterSection, write_filter
    from lvctl.io import atomic_outputs, write_table
    from lvctl.design.templates import (
        DEFAULT_DISPERSIONS,
        design_bending_filter,
        dispersed_plants,
        saturn_sections,
        saturn_template,
    )
    from lvctl.signoff.loops import sampled_loops
    from lvctl.design.search import search_filter
    from lvctl.vehicle import load_vehicle

    vehicle = load_vehicle(args.vehicle)
    sched = GainSchedule.from_csv(args.schedule)
    traj = vehicle.nominal
    if traj is None:
        raise InputError(f"vehicle {vehicle.name!r} has no nominal trajectory")
    if args.slices < 2:
        raise InputError(f"--slices {args.slices} must be >= 2")
    t0 = args.t_start if args.t_start is not None else max(float(sched.t_s[0]),
                                                             float(traj.t_s[0]))
    t1 = args.t_end if args.t_end is not None else min(float(sched.t_s[-1]),
                                                       float(traj.t_s[-1]))
    if not (traj.t_s[0] <= t0 < t1 <= traj.t_s[-1]):
        raise InputError(f"need {traj.t_s[0]:g} <= --t-start < --t-end <= {traj.t_s[-1]:g} s "
                         f"(got {t0}, {t1})")
    schedule_covers(sched, t0, t1, args.schedule)
    t = np.linspace(t0, t1, args.slices)
    chan_sec = {}
    chan = {}
    if args.accelerometer_filter_hz:
        fa = float(args.accelerometer_filter_hz)
        sec = (FilterSection("low_pass_1", {"corner_hz": fa}) if args.accelerometer_damping is None
               else FilterSection("low_pass_2", {"freq_hz": fa,
                                                 "damping": float(args.accelerometer_damping)}))
        chan_sec["a_acc"] = (sec,)
        chan["a_acc"] = sec.build("--accelerometer-filter")
    disp = DEFAULT_DISPERSIONS[:1] if args.no_dispersions else DEFAULT_DISPERSIONS
    tpl = saturn_template(second_lead=args.second_lead)
    if args.method == "windows":
        d = design_bending_filter(vehicle, sched, t, template=tpl, channel_filters=chan,
                                  dispersions=disp, sample_time_s=args.sample_time_s,
                                  n_modes=args.modes, maxiter=args.maxiter,
                                  popsize=args.popsize, seed=args.seed,
                                  requirements=requirements_from_args(args))
        params, worst, meets = d.params, float(d.worst_slack), bool(d.meets)
        n_stable, n_loops = int(d.table["closed_loop_stable"].sum()), len(d.table["time_s"])
        n_eval = d.n_evaluations
    else:
        plants = dispersed_plants(vehicle, t, dispersions=disp, n_modes=args.modes)
        loops = [sampled_loops(lm, sched, channel_filters=chan,
                               sample_time_s=args.sample_time_s) for lm in plants.values()]
        d = search_filter(loops, tpl, maxiter=args.maxiter, popsize=args.popsize,
                          seed=args.seed, requirements=requirements_from_args(args))
        params, worst = d.params, d.worst_slack
        meets = bool(worst >= 0 and d.stable.all())
        n_stable, n_loops, n_eval = int(d.stable.sum()), int(d.stable.size), d.n_evaluations
    ff = FilterFile(
        name=f"{vehicle.name}_bending_filter", forward=saturn_sections(params),
        channels=chan_sec, sample_time_s=float(args.sample_time_s),
        design={"tool": "lvctl filter-design", "vehicle": vehicle.name,
                "schedule": str(args.schedule), "slices": int(args.slices),
                "t_start_s": float(t0), "t_end_s": float(t1), "method": args.method,
                "dispersions": ", ".join(x.name for x in disp),
                "worst_slack": float(worst), "meets": meets, "closed_loops_stable": n_stable,
                "loops": n_loops, "evaluations": int(n_eval)})
    out = Path(args.out)
    written = [str(out)]
    with atomic_outputs() as outs:  # the filter and its table, or neither
        write_filter(outs.path(out), ff)
        if args.method == "windows":
            tab = Path(args.table) if args.table else out.with_suffix(".csv")
            cols = {k: np.where(np.isfinite(v), v, -999.0) for k, v in d.table.items()}
            write_table(outs.path(tab), cols,
                        comment="lvctl filter-design table (-999: no crossover)",
                        meta={"dispersion_index": ", ".join(d.dispersions)})
            written.append(str(tab))
    print(f"{vehicle.name}: {n_loops} loops ({len(t)} slices {t0:g}-{t1:g} s x {len(disp)} "
          f"dispersions), {n_eval} filter evaluations ({args.method})")
    print(f"  worst slack {worst:+.3f}; closed loops stable {n_stable}/{n_loops}; "
          f"{'meets' if meets else 'does NOT meet'} the requirements (on the design grid; "
          "sign off with lvctl stability)")
    print(f"  wrote {' and '.join(written)}")
    return 0 if meets else 1
