"""``lvctl export``: a flight's linear models and loops, the flight software's filter coefficients.

Examples::

    lvctl export linear-models saturn_v_class --slices 40 --out plant.mat
    lvctl export linear-models saturn_v_class --trajectory pitch.csv --t-start 30 \
        --t-end 120 --slices 10 --out plant.npz
    lvctl export loops saturn_v_class --schedule gains.csv \
        --filter lvctl/examples/saturn_v_filter.toml --slices 40 --out loops.mat
    lvctl export filter-coefficients lvctl/examples/saturn_v_filter.toml --out coeffs.csv

Exit codes: 0 written, 2 bad input (via :mod:`lvctl.cli.main`).
"""

from __future__ import annotations

import argparse

from lvctl.core.limits import SAMPLE_TIME_RANGE_S
import sys
from pathlib import Path

from lvctl.cli._types import MAX_DELAY_PERIODS, MAX_DELAY_S, count, delay_fits, real
from lvctl.errors import InputError
from lvctl.io import atomic_outputs
from lvctl.vehicle.schema import MAX_MODES

__all__ = ["register", "run"]


def _out_file(*suffixes: str):
    """An output file name ending in one of ``suffixes`` (checked where it is parsed)."""
    def parse(text: str) -> str:
        if Path(text).suffix.lower() not in suffixes:
            raise argparse.ArgumentTypeError(
                f"{text!r}: the extension must be {' or '.join(suffixes)}")
        return text

    parse.__name__ = "file name"
    return parse


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``export`` sub-command and its actions."""
    p = sub.add_parser(
        "export",
        help="export the linear models or loops of a flight (.mat, .npz) or a filter's "
             "difference equations (CSV)",
        description="Bring your own tools: write the open-loop flexible plant at time slices "
        "(A, B, C, D stacked over slices, signal names) for MATLAB or numpy, the sampled open "
        "loops the sign-off checks, or the difference-equation coefficients of every section "
        "of a filter file exactly as the sign-off discretises them.",
    )
    acts = p.add_subparsers(dest="export_action", metavar="ACTION")

    lm = acts.add_parser(
        "linear-models", help="the flexible plant at time slices to .mat or .npz",
        description="Linearise the flexible vehicle (lvctl.models.linearize) at --slices "
        "times evenly spaced over the trajectory (or --t-start..--t-end) and write A[k], "
        "B[k], C[k], D[k], t_s and the state, input and output names.")
    lm.add_argument("vehicle", help="vehicle file or bundled name")
    lm.add_argument("--slices", type=count(1, 10_000), default=50,
                    help="number of time slices (default 50)")
    lm.add_argument("--trajectory",
                    help="trajectory CSV (e.g. from lvctl optimise-pitch; default: the "
                         "vehicle's [nominal])")
    lm.add_argument("--t-start", type=real(), help="first slice [s] (default: trajectory start)")
    lm.add_argument("--t-end", type=real(), help="last slice [s] (default: trajectory end)")
    lm.add_argument("--modes", type=count(0, MAX_MODES),
                    help=f"bending modes kept, 0 to {MAX_MODES} (default: the vehicle's)")
    lm.add_argument("--no-slosh", action="store_true", help="leave out the slosh masses")
    lm.add_argument("--no-loads", action="store_true",
                    help="leave out the bending-moment outputs M_<station>")
    lm.add_argument("--out", type=_out_file(".mat", ".npz"), required=True,
                    help="output file: .mat (MATLAB, scipy.io.savemat) or .npz (numpy)")
    lm.set_defaults(export_func=_linear_models)

    lp = acts.add_parser(
        "loops", help="the sign-off's sampled open loops L(z) at time slices to .mat or .npz",
        description="Build the nominal loops lvctl stability signs off (exact ZOH plant, "
        "bilinear filters, broken at beta_cmd: input v, output L, closed loop L/(1+L)) at "
        "--slices times and write them as discrete models (sample_time_s = T_c).")
    lp.add_argument("vehicle", help="vehicle file or bundled name")
    lp.add_argument("--schedule", required=True, help="gain schedule CSV (lvctl schedule)")
    lp.add_argument("--filter", help="filter file (TOML, format lvctl-filter)")
    lp.add_argument("--slices", type=count(1, 10_000), default=50,
                    help="number of time slices (default 50)")
    lp.add_argument("--trajectory",
                    help="trajectory CSV (default: the vehicle's [nominal])")
    lp.add_argument("--t-start", type=real(),
                    help="first slice [s] (default: start of schedule and trajectory)")
    lp.add_argument("--t-end", type=real(),
                    help="last slice [s] (default: end of schedule and trajectory)")
    lp.add_argument("--sample-time-s", type=real(lo=SAMPLE_TIME_RANGE_S[0],
                                                       hi=SAMPLE_TIME_RANGE_S[1]),
                    help="control period T_c [s] (default: the filter file's, else 0.025)")
    lp.add_argument("--delay-s", type=real(lo=0.0, hi=MAX_DELAY_S), default=0.0,
                    help=f"computation delay [s] (at most {MAX_DELAY_S:g} s and "
                         f"{MAX_DELAY_PERIODS} control periods)")
    lp.add_argument("--modes", type=count(0, MAX_MODES),
                    help=f"bending modes kept, 0 to {MAX_MODES} (default: the vehicle's)")
    lp.add_argument("--no-slosh", action="store_true", help="leave out the slosh masses")
    lp.add_argument("--out", type=_out_file(".mat", ".npz"), required=True,
                    help="output file: .mat (MATLAB, scipy.io.savemat) or .npz (numpy)")
    lp.set_defaults(export_func=_loops)

    fc = acts.add_parser(
        "filter-coefficients", help="difference equations of every filter section to CSV",
        description="Discretise every section of every channel of a filter file by the "
        "bilinear transform the sign-off uses (the file's prewarp_hz) and write one row of "
        "b0..bn, a0..an (a0 = 1) per section per channel.")
    fc.add_argument("filter", help="filter file (TOML, format lvctl-filter)")
    fc.add_argument("--sample-time-s", type=real(lo=SAMPLE_TIME_RANGE_S[0],
                                                       hi=SAMPLE_TIME_RANGE_S[1]),
                    help="control period T_c [s] (default: the filter file's, else 0.025)")
    fc.add_argument("--form", choices=("sections", "biquads"), default="sections",
                    help="one equation per filter section (default), or second-order "
                         "sections only")
    fc.add_argument("--out", type=_out_file(".csv"), required=True, help="output CSV")
    fc.set_defaults(export_func=_filter_coefficients)
    p.set_defaults(func=run, export_parser=p)


def run(args: argparse.Namespace) -> int:
    """Run the chosen ``export`` action and return the exit code (2: no action given)."""
    func = getattr(args, "export_func", None)
    if func is None:
        args.export_parser.print_help(sys.stderr)
        return 2
    return func(args)


def _trajectory(args, vehicle):
    from lvctl.models import read_trajectory, require_powered_flight

    if args.trajectory:
        traj = read_trajectory(args.trajectory)
        require_powered_flight(vehicle, traj, args.trajectory)
        return traj
    if vehicle.nominal is None:
        raise InputError(f"vehicle {vehicle.name!r} has no nominal trajectory: give "
                         "--trajectory (lvctl optimise-pitch writes one)")
    return vehicle.nominal


def _slice_times(args, traj, schedule=None):
    import numpy as np

    tt = np.asarray(traj.t_s, dtype=float)
    first, last = float(tt[0]), float(tt[-1])
    if schedule is not None:
        first, last = max(first, float(schedule.t_s[0])), min(last, float(schedule.t_s[-1]))
    t0 = args.t_start if args.t_start is not None else first
    t1 = args.t_end if args.t_end is not None else last
    tol = 1e-9 * max(1.0, abs(last))
    if not (first - tol <= t0 <= t1 <= last + tol) or (t0 == t1 and args.slices > 1):
        what = "the trajectory" + (" and the schedule" if schedule is not None else "")
        raise InputError(f"--t-start {t0:g} and --t-end {t1:g} s must satisfy {first:g} <= "
                         f"--t-start < --t-end <= {last:g} s ({what}; equal only with "
                         f"--slices 1, got {args.slices})")
    return np.linspace(t0, t1, args.slices) if args.slices > 1 else np.array([t0])


def _linear_models(args) -> int:
    from lvctl.models import linearize
    from lvctl.models.export import write_linear_models
    from lvctl.vehicle import load_vehicle

    vehicle = load_vehicle(args.vehicle)
    traj = _trajectory(args, vehicle)
    t = _slice_times(args, traj)
    lm = linearize(vehicle, t, trajectory=traj if args.trajectory else None,
                   n_modes=args.modes, slosh=not args.no_slosh, loads=not args.no_loads)
    where = args.trajectory or "the vehicle's [nominal] trajectory"
    with atomic_outputs() as outs:
        write_linear_models(outs.path(args.out), lm, meta={
            "vehicle": vehicle.name, "trajectory": where},
            description=f"open-loop flexible plant of {vehicle.name} (lvctl.models.linearize) "
                        f"at {t.size} slices along {where}; continuous, SI units")
    span = f"{t[0]:g} s" if t.size == 1 else f"{t[0]:g}-{t[-1]:g} s"
    print(f"{vehicle.name}: {t.size} linear model(s) at {span}, "
          f"{len(lm.state_names)} states, inputs {', '.join(lm.input_names)}, outputs "
          f"{', '.join(lm.output_names)}")
    print(f"wrote {args.out}")
    return 0


def _loops(args) -> int:
    from lvctl.autopilot import GainSchedule
    from lvctl.design.filter_file import read_filter
    from lvctl.design.loop_export import signoff_loops
    from lvctl.models.export import write_linear_models
    from lvctl.vehicle import load_vehicle

    vehicle = load_vehicle(args.vehicle)
    sched = GainSchedule.from_csv(args.schedule)
    ff = read_filter(args.filter) if args.filter else None
    T = args.sample_time_s if args.sample_time_s is not None else (
        ff.sample_time_s if ff and ff.sample_time_s else 0.025)
    delay_fits(args.delay_s, T, "--sample-time-s" if args.sample_time_s is not None else
               f"the filter file {args.filter}" if ff and ff.sample_time_s else "the default")
    traj = _trajectory(args, vehicle)
    t = _slice_times(args, traj, sched)
    sched.require_covers(float(t[0]), float(t[-1]), args.schedule)
    loops = signoff_loops(vehicle, sched, t, filter_file=ff, sample_time_s=args.sample_time_s,
                          delay_s=args.delay_s, trajectory=traj if args.trajectory else None,
                          n_modes=args.modes, slosh=not args.no_slosh)
    where = args.trajectory or "the vehicle's [nominal] trajectory"
    with atomic_outputs() as outs:
        write_linear_models(outs.path(args.out), loops, name="L", meta={
            "vehicle": vehicle.name, "trajectory": where, "schedule": str(args.schedule),
            "filter": str(args.filter or "none"), "delay_s": repr(float(args.delay_s))},
            description=f"sampled open loops L(z) of {vehicle.name} broken at beta_cmd (input "
                        f"v, output L, closed loop L/(1+L)), as lvctl stability signs them "
                        f"off, at {t.size} slices along {where}")
    span = f"{t[0]:g} s" if t.size == 1 else f"{t[0]:g}-{t[-1]:g} s"
    print(f"{vehicle.name}: {t.size} sampled open loop(s) at {span}, T_c = {loops.dt:g} s, "
          f"{loops.A.shape[1]} states, filter {args.filter or 'none'}")
    print(f"wrote {args.out}")
    return 0


def _filter_coefficients(args) -> int:
    from lvctl.design.filter_export import filter_coefficients
    from lvctl.design.filter_file import read_filter

    ff = read_filter(args.filter)
    fc = filter_coefficients(ff, sample_time_s=args.sample_time_s, form=args.form)
    if ff.sample_time_s and abs(ff.sample_time_s - fc.sample_time_s) > 1e-12:
        print(f"lvctl export: note: filter {args.filter} was designed for T_c = "
              f"{ff.sample_time_s:g} s; exporting at {fc.sample_time_s:g} s", file=sys.stderr)
    with atomic_outputs() as outs:
        fc.to_csv(outs.path(args.out))
    pw = "none" if fc.prewarp_hz is None else f"{fc.prewarp_hz:g} Hz"
    print(f"{ff.name}: {len(fc.rows)} difference equations ({args.form}) in channels "
          f"{', '.join(fc.channels())} at T_c = {fc.sample_time_s:g} s, prewarp {pw}")
    print(f"wrote {args.out}")
    return 0
