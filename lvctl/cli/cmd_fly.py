r"""``lvctl fly VEHICLE --pitch PITCH.csv --schedule GAINS.csv --out DIR``: nonlinear flight.

Examples::

    lvctl fly saturn_v_class --pitch out/demo/trajectory/pitch.csv \\
        --schedule out/demo/autopilot/gains.csv --filter out/demo/filters/bending_filter.toml \\
        --runs 0 --out fly/
    lvctl fly saturn_v_class --pitch pitch.csv --schedule gains.csv --filter filter.toml \\
        --runs 200 --dispersions dispersions.toml --winds 200 --seed 1 --out fly/
    lvctl fly saturn_v_class --pitch pitch.csv --schedule gains3.csv --filter filter.toml \\
        --axes all --runs 20 --winds 20 --wind-direction-deg 90 --out fly3/

Flies the whole ascent (translation, attitude, bending, slosh, actuator with its limits,
sensors at their stations) with the digital flight software, the nominal vehicle and
``--runs`` dispersed ones; writes ``runs.csv`` (a row per run: peaks, burnout state, what
it drew), ``percentiles.csv``, ``summary.txt`` and plots. A stopped run continues: the
finished chunks are kept in ``DIR/.chunks``. Exit codes: 0 every run within its limits,
1 a run failed a limit (listed in ``summary.txt``), 2 bad input, 130 / 143 stopped.
``--axes all`` flies the yaw plane and the roll axis beside the pitch plane, the three
commands through the engine mixing (a schedule from ``lvctl schedule --axes all``, a
vehicle with ``[[stages.engines]]`` and a roll inertia); ``--wind-direction-deg D`` blows
the synthetic profiles from ``D`` (0 a headwind, 90 from the right; ``uniform``: a drawn
direction per run).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from lvctl.cli._flight import add_design_args, read_design
from lvctl.cli._types import SEED, count, real

__all__ = ["register", "run"]


def _winds(text: str):
    """A count of synthetic profiles (ASCII digits) or an existing folder of profiles."""
    if text.strip().isdigit():
        return count(1, 100_000)(text)
    path = Path(text)
    if not path.is_dir():
        raise argparse.ArgumentTypeError(f"{text!r} is neither a number of synthetic profiles "
                                         "(1 to 100000) nor a folder of measured profiles")
    return path


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``fly`` sub-command."""
    p = sub.add_parser(
        "fly",
        help="fly the nonlinear closed-loop ascent: nominal and dispersed Monte Carlo runs",
        description="The whole ascent in a nonlinear simulation (the optimiser's ascent with "
        "the flexible vehicle's attitude, bending, slosh and actuator) flown by the digital "
        "flight software: the gain schedule, the filters at their sample rate (zero-order "
        "hold, computation delay), the drift guidance after max q. --runs 0 flies the "
        "nominal vehicle only (in the program's design mean wind, or calm with --calm).",
    )
    add_design_args(p)
    p.add_argument("--pitch", required=True, help="pitch program CSV (lvctl optimise-pitch)")
    p.add_argument("--runs", type=count(0, 1_000_000), default=0,
                   help="dispersed runs besides the nominal (default 0)")
    p.add_argument("--seed", type=SEED, default=0, help="seed of every draw")
    p.add_argument("--dispersions", help="dispersion file (TOML, format lvctl-dispersions)")
    p.add_argument("--winds", type=_winds,
                   help="N synthetic wind profiles (1 to 100000), or a folder of measured ones")
    p.add_argument("--calm", action="store_true",
                   help="fly calm air even if the program was optimised through a mean wind")
    p.add_argument("--no-guidance", action="store_true", help="no drift guidance after max q")
    p.add_argument("--axes", choices=("pitch", "all"), default="pitch",
                   help="pitch: the pitch plane (default); all: pitch, yaw and roll through "
                        "the engine mixing (a schedule from lvctl schedule --axes all)")
    p.add_argument("--wind-direction-deg", type=_direction,
                   help="direction the synthetic profiles blow from, clockwise from the "
                        "flight direction seen from above (0 a headwind, 90 from the right), "
                        "or 'uniform': each run draws one (default: in the plane)")
    p.add_argument("--roll-filter", choices=("forward", "none"),
                   help="with --axes all: the roll command's filter (the forward filter, "
                        "default, or none)")
    p.add_argument("--t-end", type=real(lo=0.0, lo_open=True),
                   help="end the flight here [s] (default: the end of the program or of the "
                        "steered flight)")
    p.add_argument("--chunk-runs", type=count(1, 100_000), default=250,
                   help="runs flown together (memory grows with it)")
    p.add_argument("--scheduler", help="Dask scheduler address (default in-process)")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--no-plots", action="store_true", help="tables and summary only")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Fly; write the tables, summary and plots; return 0, or 1 when a run failed."""
    from lvctl.errors import InputError
    from lvctl.flight.job import FlyJob, fly_job
    from lvctl.flight.montecarlo import MonteCarloOptions
    from lvctl.flight.pitch import read_pitch_plan
    from lvctl.flight.plan import FlightOptions
    from lvctl.loads.distributed import SchedulerError

    if args.roll_filter is not None and args.axes != "all":
        raise InputError(f"--roll-filter {args.roll_filter}: the roll axis is flown only with "
                         f"--axes all")
    vehicle, sched, ff, T = read_design(args)
    if args.axes == "all":  # refused before any work, naming everything missing
        from lvctl.flight.lateral import require_three_axes

        require_three_axes(vehicle, [0.0], sched, args.schedule)
    pitch = read_pitch_plan(args.pitch)
    disp = None
    if args.dispersions:
        from lvctl.flight.dispersions import read_dispersions

        disp = read_dispersions(args.dispersions)
    if args.runs == 0 and (args.dispersions or args.winds is not None):
        unused = "--dispersions" if args.dispersions else "--winds"
        raise InputError(f"{unused}: --runs 0 flies only the nominal vehicle, which draws "
                         f"nothing: give --runs N to fly N dispersed runs")
    winds = args.winds
    out = Path(args.out)
    flight = FlightOptions(sample_time_s=T, delay_s=args.delay_s, n_modes=args.modes,
                           slosh=not args.no_slosh, t_end_s=args.t_end,
                           guidance=None if args.no_guidance else FlightOptions().guidance,
                           axes=args.axes, roll_filter=args.roll_filter or "forward")
    job = FlyJob(runs=args.runs, seed=args.seed, dispersions=disp, winds=winds,
                 calm=args.calm, wind_direction_deg=args.wind_direction_deg,
                 monte_carlo=MonteCarloOptions(
                     chunk_runs=args.chunk_runs, scheduler=args.scheduler,
                     checkpoint_dir=out / ".chunks" if args.runs > 0 else None))
    bar = _progress(args.runs + 1)
    try:
        res, notes = fly_job(vehicle, pitch, sched, filter=ff, job=job, flight=flight,
                             progress=bar)
    except SchedulerError as exc:
        raise InputError(f"--scheduler {exc.address}: {exc.reason}") from None
    finally:
        bar.close()
    for n in notes:
        print(f"lvctl fly: note: {n}", file=sys.stderr)
    from lvctl.report.flight import write_flight_report

    files = write_flight_report(res, out, vehicle=vehicle.name, plots=not args.no_plots)
    print(res.summary())
    print(f"wrote {len(files)} files to {out}")
    return 1 if res.failed.any() else 0


def _direction(text: str):
    """``--wind-direction-deg``: degrees in [-360, 360], or ``uniform``."""
    return "uniform" if text.strip().lower() == "uniform" else real(lo=-360.0, hi=360.0)(text)


def _progress(total: int):
    from tqdm.auto import tqdm

    bar = tqdm(total=total, desc="fly", unit="run", disable=total < 2, file=sys.stderr)

    def update(done, n):
        bar.n = done
        bar.refresh()

    update.close = bar.close
    return update
