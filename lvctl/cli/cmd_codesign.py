"""``lvctl codesign VEHICLE --out filter.toml --schedule-out gains.csv``: schedule + filter.

Searches the gain-schedule targets (``omega_c`` at knots, ``zeta_c``, optionally the
accelerometer low-pass corner) together with the forward bending filter over time
slices times dispersions against the sign-off's checks
(:func:`lvctl.design.codesign.codesign`), then writes the filter file
(with its ``[schedule]`` targets) and the gain schedule designed from those targets
at ``--schedule-slices`` slices (unfitted: the slice designs the search scored). Sign
the pair off with ``lvctl stability``. Exit 0 when the design meets every requirement
on the design grid, 1 when not (the best design found is still written), 2 on bad
input.
"""

from __future__ import annotations

import argparse

from lvctl.core.limits import SAMPLE_TIME_RANGE_S

from lvctl.cli._types import SEED, count, real

from lvctl.cli._requirements import add_requirement_args, requirements_from_args
from lvctl.cli._vehicle import add_trajectory_arg, flown_vehicle

__all__ = ["register", "run"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``codesign`` sub-command."""
    p = sub.add_parser(
        "codesign",
        help="search the gain-schedule targets and the bending filter together; write both",
        description="Differential evolution (then Nelder-Mead) over omega_c(t) knots, zeta_c "
        "and the forward bending filter (resonant low-pass, second low-pass, notch, two "
        "lead/lags; bilinear at T_c) maximising the worst sign-off slack over time slices "
        "and dispersions.",
    )
    p.add_argument("vehicle", help="vehicle file or bundled name")
    add_trajectory_arg(p, "co-design")
    p.add_argument("--out", required=True, help="filter file to write (TOML)")
    p.add_argument("--schedule-out", required=True, help="gain schedule CSV to write")
    p.add_argument("--law", default="attitude", choices=("attitude", "drift-minimum",
                                                         "load-relief"),
                   help="control law of the schedule (default: attitude)")
    p.add_argument("--knots", type=real(lo=0.0), nargs="+",
                   help="omega_c knot times [s] (default: 7 over the trajectory)")
    p.add_argument("--omega-bounds", type=real(lo=0.0, lo_open=True), nargs=2, default=(0.4, 1.4),
                   metavar=("LO", "HI"), help="omega_c bounds [rad/s]")
    p.add_argument("--zeta-bounds", type=real(lo=0.0, lo_open=True, hi=1.0), nargs=2,
                   default=(0.35, 0.85),
                   metavar=("LO", "HI"), help="search bounds of the closed-loop damping zeta_c")
    p.add_argument("--zeta-per-knot", action="store_true",
                   help="one zeta_c per knot instead of one for the whole flight")
    p.add_argument("--template", choices=_TEMPLATES, default="allpass",
                   help="forward-filter template (allpass: all-pass + low-pass + notch + two "
                        "lead/lags; saturn: resonant low-pass + low-pass + notch + two lead/lags; "
                        "gain: low-pass + two notches + lead/lag, for --blend-gyro-m)")
    p.add_argument("--rate-filter", action="store_true",
                   help="also search a second-order low-pass on the rate gyro")
    p.add_argument("--slices", type=count(2, 10_000), default=40,
                   help="slices checked (every dispersion)")
    p.add_argument("--design-slices", type=count(1, 10_000), default=16,
                   help="slices searched first; the worst of the rest are added in rounds")
    p.add_argument("--rounds", type=count(0, 1000), default=5, help="outer-approximation rounds")
    p.add_argument("--schedule-slices", type=count(2, 100_000), default=150,
                   help="slices of the gain schedule written")
    p.add_argument("--guidance-omega-rad-s", type=real(lo=0.0, lo_open=True),
                   help="drift-guidance bandwidth to record with the schedule (default: a "
                        "seventh of the lowest omega_c after max q, halved up to three times "
                        "until the multirate guidance check passes); given or derived, it is "
                        "checked and the verdict counts in 'meets'")
    p.add_argument("--sample-time-s", type=real(lo=SAMPLE_TIME_RANGE_S[0],
                                                       hi=SAMPLE_TIME_RANGE_S[1]), default=0.025,
                   help="control period T_c [s]")
    p.add_argument("--no-dispersions", action="store_true", help="nominal plant only")
    p.add_argument("--blend-gyro-m", type=real(),
                   help="blend a second rate gyro at this station against bending mode 1 "
                        "(weights from the vehicle's mode slopes, written as [rate_blend])")
    p.add_argument("--blend-error", type=real(lo=0.0, hi=0.9), default=0.1,
                   help="with --blend-gyro-m: also design for the blend weights off by "
                        "-/+ this fraction, on every dispersion (default 0.1; 0: none)")
    p.add_argument("--slosh-damping", type=real(lo=0.0, lo_open=True, hi=1.0, hi_open=True),
                   help="design for this slosh damping ratio in every tank (a requirement on "
                        "the baffles; recorded in the file's [design]); default: the vehicle's")
    p.add_argument("--start", help="filter file written by lvctl codesign (same template) whose "
                   "parameters and [schedule] seed the search")
    p.add_argument("--maxiter", type=count(1, 100_000), default=60,
                   help="differential-evolution generations")
    p.add_argument("--popsize", type=count(1, 1000), default=8,
                   help="differential-evolution population per parameter")
    p.add_argument("--polish", type=count(0, 10_000_000), default=3000,
                   help="Nelder-Mead evaluations after")
    p.add_argument("--seed", type=SEED, default=0,
                   help="seed of the search (same seed, same design)")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.add_argument("--workers", type=_workers, default=-1,
                   help="processes scoring each generation (default: every core; 1: in this "
                        "process); the same design for any count")
    p.add_argument("--time-budget-s", type=real(lo=0.0, lo_open=True),
                   help="stop the search after this wall time and write the best design so "
                        "far (Ctrl-C and SIGTERM also write it); continue with --start OUT")
    add_requirement_args(p)
    p.set_defaults(func=run)


_TEMPLATES = ("allpass", "saturn", "gain")


def _workers(text: str) -> int:
    """``-1`` (every core) or a count from 1 to 1024."""
    if text.strip() == "-1":
        return -1
    return count(1, 1024)(text)


def run(args: argparse.Namespace) -> int:
    """Co-design; return 0 if the design meets the requirements on the grid, else 1."""
    import numpy as np

    from lvctl.design.codesign_job import CodesignJob, codesign_vehicle
    from lvctl.design.filter_file import write_filter
    from lvctl.design.options import CodesignOptions
    from lvctl.io import atomic_outputs

    search = CodesignOptions(law=args.law, sample_time_s=args.sample_time_s,
                             requirements=requirements_from_args(args), maxiter=args.maxiter,
                             popsize=args.popsize, seed=args.seed,
                             polish_evaluations=args.polish, design_slices=args.design_slices,
                             refine_rounds=args.rounds, progress=not args.quiet,
                             time_budget_s=args.time_budget_s, workers=args.workers)
    job = CodesignJob(template=args.template, knots_t_s=tuple(args.knots) if args.knots else None,
                      omega_bounds_rad_s=tuple(args.omega_bounds),
                      zeta_bounds=tuple(args.zeta_bounds), zeta_per_knot=args.zeta_per_knot,
                      rate_filter=args.rate_filter, slices=args.slices,
                      schedule_slices=args.schedule_slices, dispersions=not args.no_dispersions,
                      blend_gyro_m=args.blend_gyro_m, blend_error=args.blend_error,
                      slosh_damping=args.slosh_damping, start=args.start,
                      guidance_omega_rad_s=args.guidance_omega_rad_s, search=search)
    d = codesign_vehicle(flown_vehicle(args), job=job)
    with atomic_outputs() as outs:  # both files or neither
        write_filter(outs.path(args.out), d.filter_file)
        d.schedule.to_csv(outs.path(args.schedule_out))
    r, n_disp = d.result, len(d.filter_file.design["dispersions"].split(", "))
    print(f"{d.vehicle.name}: {r.stable.size} loops ({args.slices} slices {d.t_s[0]:g}-"
          f"{d.t_s[-1]:g} s x {n_disp} cases), {r.n_evaluations} evaluations")
    print("  omega_c [rad/s] at " + ", ".join(f"{k:g} s: {w:.3f}" for k, w in
                                               zip(r.knots_t_s, r.omega_c_rad_s, strict=True))
          + f"; zeta_c {', '.join(f'{z:.3f}' for z in np.unique(r.zeta_c))}")
    print(f"  worst slack {r.worst_slack:+.3f}; closed loops stable {int(r.stable.sum())}/"
          f"{r.stable.size}; {'meets' if d.meets else 'does NOT meet'} the requirements (on the "
          "design grid; sign off with lvctl stability)")
    print(f"  wrote {args.out} and {args.schedule_out}")
    if r.stopped:
        print(f"  the search stopped early ({r.stopped}): the files hold the best design so "
              f"far; continue with --start {args.out}")
    if r.interrupt is not None:
        raise r.interrupt  # exit 130 / 143 once the best design is saved
    return 0 if d.meets else 1
