r"""``lvctl td-margins VEHICLE --schedule GAINS.csv --times T1,T2 --out DIR``: time-domain margins.

Examples::

    lvctl td-margins saturn_v_class --schedule gains.csv --filter filter.toml \\
        --pitch pitch.csv --times 30,60,90,120 --out td/

At each flight time a gain factor (above and below 1) or a pure delay is inserted at the
actuator command in the simulation and the smallest one at which the response diverges is
found, with the coefficients frozen at that time and along the time-varying flight; the
table puts them beside the sign-off's frequency-domain margins. Exit codes: 0 written, 2
bad input.
"""

from __future__ import annotations

import argparse
import sys


from lvctl.cli._flight import add_design_args, read_design
from lvctl.cli._types import real

__all__ = ["register", "run"]


def _times(text: str) -> list[float]:
    parse = real(lo=0.0)
    items = text.split(",")
    if len(items) > 1 and any(not x.strip() for x in items):
        raise argparse.ArgumentTypeError(f"{text!r}: an empty item between commas (give "
                                         "times such as 30,60,90)")
    out = [parse(x) for x in items if x.strip()]
    if not out or len(out) > 200:
        raise argparse.ArgumentTypeError(f"{text!r}: 1 to 200 comma-separated times")
    dup = sorted({f"{x:g}" for x in out if out.count(x) > 1})
    if dup:
        raise argparse.ArgumentTypeError(f"{text!r}: {', '.join(dup)} given twice (each time "
                                         "counts once)")
    return out


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``td-margins`` sub-command."""
    p = sub.add_parser(
        "td-margins",
        help="time-domain gain and delay margins beside the sign-off's, at flight times",
        description="Raise or lower the loop gain, or add delay, in the simulation until "
        "the vehicle diverges: with the coefficients frozen at each time (the sign-off's "
        "plant and law; equal to its margins) and along the time-varying flight.",
    )
    add_design_args(p)
    p.add_argument("--pitch", help="pitch program CSV (lvctl optimise-pitch; default: a "
                   "zero-lift command along the vehicle's [nominal])")
    p.add_argument("--times", type=_times, required=True, help="flight times, e.g. 30,60,90")
    p.add_argument("--frozen-only", action="store_true",
                   help="skip the time-varying margins")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--no-plots", action="store_true", help="the table only")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Compute and write the margins; return 0."""
    import math

    from lvctl.flight.job import td_margins_job
    from lvctl.flight.pitch import pitch_plan_from_nominal, read_pitch_plan
    from lvctl.flight.plan import FlightOptions
    from lvctl.report.flight import write_td_report

    vehicle, sched, ff, T = read_design(args)
    pitch = read_pitch_plan(args.pitch) if args.pitch else pitch_plan_from_nominal(vehicle)

    def progress(i, n):
        print(f"lvctl td-margins: {i}/{n} times", file=sys.stderr, flush=True)

    tab = td_margins_job(
        vehicle, pitch, sched, times_s=args.times, filter=ff,
        flight=FlightOptions(sample_time_s=T, delay_s=args.delay_s, n_modes=args.modes,
                             slosh=not args.no_slosh),
        time_varying=not args.frozen_only, progress=progress, times_option="--times",
        source=(f"of the pitch program {args.pitch}" if args.pitch else
                f"along the [nominal] of {vehicle.name}"))
    files = write_td_report(tab, args.out, vehicle=vehicle.name, plots=not args.no_plots)

    def f(x, scale=1.0, unit=""):
        return "  n/a" if not math.isfinite(x) else f"{x * scale:7.2f}{unit}"

    print(f"{'t_s':>7} {'GM low fd/td dB':>18} {'GM high fd/td dB':>18} "
          f"{'delay fd/td ms':>18} {'tv low/high/delay':>24}")
    for r in tab.rows:
        print(f"{r.t_s:7.2f} {f(r.gm_fd_low_db)}/{f(r.gm_td_low_db)} "
              f"{f(r.gm_fd_high_db)}/{f(r.gm_td_high_db)} "
              f"{f(r.delay_fd_s, 1e3)}/{f(r.delay_td_s, 1e3)} "
              f"{f(r.gm_td_low_tv_db)}/{f(r.gm_td_high_tv_db)}/{f(r.delay_td_tv_s, 1e3)}")
        for n in r.notes:
            print(f"        note: {n}")
    print(f"wrote {len(files)} files to {args.out}")
    return 0
