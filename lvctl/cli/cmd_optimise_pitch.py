"""``lvctl optimise-pitch VEHICLE --out pitch.csv``: zero-lift-turn pitch program.

Optimises the ascent (Mori 1999, section 3) and writes the solution at the steps of
the pitch program (each row's ``pitch_rate_cmd_deg_s`` holds until the next row).
Targets and limits default to the vehicle's ``[mission]``; flags override them. A
solver failure prints IPOPT's status, iterations and worst constraint, exits 3 and
writes nothing.
"""

from __future__ import annotations

import argparse
import sys

from lvctl.cli._types import count, figure_file, real
import math
from datetime import date

__all__ = ["register", "run"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``optimise-pitch`` sub-command."""
    p = sub.add_parser(
        "optimise-pitch",
        help="optimise a zero-lift-turn pitch program (maximum final mass)",
        description="Optimise the ascent of VEHICLE: vertical rise, kick turn, zero-lift turn "
        "anticipating the mean wind, free steering to the target; write the pitch-rate "
        "program and trajectory as CSV. Exit 2 on bad input, 3 if the solver fails.",
    )
    p.add_argument("vehicle", help="a vehicle TOML file or the name of a bundled vehicle")
    p.add_argument("--out", required=True, help="output CSV (program steps and trajectory)")
    p.add_argument("--wind", help="mean-wind CSV with columns altitude_m, wind_m_s "
                   "(in-plane, positive uprange = headwind)")
    p.add_argument("--nodes-out", help="also write the solution at every shooting node")
    p.add_argument("--program-out", help="also write the bare pitch program CSV")
    p.add_argument("--plot", type=figure_file,
                   help="also write a plot of program and trajectory (PNG unless the suffix "
                        "says otherwise)")
    p.add_argument("--nominal-into", metavar="VEHICLE_FILE",
                   help="also write the optimised trajectory as the [nominal] table of this "
                        "vehicle file (the vehicle flown, e.g. VEHICLE itself), keeping its "
                        "comments and layout; the analyses then fly it by default")
    for name, unit in (("target-altitude", "m"), ("target-speed", "m-s"),
                       ("target-perigee", "m"), ("target-apogee", "m")):
        p.add_argument(f"--{name}-{unit}", type=real(lo=0.0, lo_open=True, hi=1e8),
                       help=f"override the mission {name}")
    p.add_argument("--target-gamma-deg", type=real(lo=-90.0, hi=90.0),
                   help="override the burnout flight-path angle")
    p.add_argument("--target-kind", choices=("burnout", "orbit"),
                   help="target kind (default: the vehicle's [mission] target)")
    p.add_argument("--target-stage", type=count(0, 100),
                   help="stage whose burn ends at the target (default: the mission's)")
    p.add_argument("--max-q-pa", type=real(lo=0.0, lo_open=True, allow_inf=True),
                   help="dynamic-pressure limit [Pa] (default: the mission's)")
    p.add_argument("--max-q-alpha-pa-deg", type=real(lo=0.0, lo_open=True, allow_inf=True),
                   help="q-alpha limit [Pa deg] (default: the mission's)")
    p.add_argument("--max-axial-accel-m-s2", type=real(lo=0.0, lo_open=True, allow_inf=True),
                   help="axial-acceleration limit [m/s2] (default: the mission's)")
    p.add_argument("--kick-start-min-s", type=real(lo=0.0),
                   help="earliest kick-turn start [s] (default: the mission's)")
    p.add_argument("--kick-start-max-s", type=real(lo=0.0),
                   help="latest kick-turn start [s] (default: the mission's)")
    p.add_argument("--zero-lift-q-fraction", type=real(lo=0.0, lo_open=True, hi=1.0), default=0.1,
                   help="end the zero-lift turn when q has fallen to this fraction of its peak")
    p.add_argument("--zero-lift-start-q-fraction", type=_fraction_or_none, default=0.25,
                   metavar="F|none",
                   help="start the zero-lift turn at the latest where q first reaches this "
                        "fraction of its peak, so that alpha = 0 wherever q is above it "
                        "(default 0.25); 'none' lets the transition after the kick fly alpha "
                        "up to the q-alpha limit into high q (the q-alpha-limited program)")
    p.add_argument("--zero-lift-end-s", type=real(),
                   help="end the zero-lift turn at this time instead")
    p.add_argument("--min-step-s", type=real(lo=0.0, hi=9.99), default=0.5,
                   help="shortest pitch-program step [s] (default 0.5: the guidance period "
                        "of lvctl's default flight software, 20 x 0.025 s)")
    p.add_argument("--n-intervals", type=count(10, 5000), default=120,
                   help="shooting intervals (the grid of the step pitch-rate program)")
    p.add_argument("--fixed-cutoff", action="store_true",
                   help="burn to burnout (no early cutoff)")
    p.add_argument("--no-rotation", action="store_true", help="non-rotating Earth")
    p.set_defaults(func=run)


def _fraction_or_none(text: str):
    """A fraction in (0, 1), or ``none`` (no zero-lift start rule)."""
    if text.strip().lower() == "none":
        return None
    v = real(lo=0.0, lo_open=True)(text)
    if not v < 1.0:
        raise argparse.ArgumentTypeError(f"{text} must be < 1 (or 'none')")
    return v


def _read_wind(path: str):
    """The in-plane mean wind (checked like every wind file: speeds, altitudes, rows)."""
    from lvctl.env.wind.measured import read_profile

    prof = read_profile(path)
    h0 = float(prof.altitude_m[0])
    if h0 > 0.0:  # said, not silently extrapolated
        print(f"lvctl optimise-pitch: note: the wind {path} starts at {h0:g} m: below it the "
              f"optimiser holds its first value, {float(prof.wind_m_s[0]):.3g} m/s, down to "
              "the pad (give rows down to 0 m for another surface wind)", file=sys.stderr)
    return prof.altitude_m, prof.wind_m_s


def run(args: argparse.Namespace) -> int:
    """Optimise and write; return the exit code (SolveError -> 3 via the main CLI)."""
    from lvctl.trajectory import AscentOptions, nominal_trajectory, optimise_ascent
    from lvctl.vehicle import check_nominal_target, edit_nominal, load_vehicle

    vehicle = load_vehicle(args.vehicle)
    if args.nominal_into:  # before the solve: the file must be this vehicle's
        check_nominal_target(args.nominal_into, vehicle,
                             source=f"--nominal-into {args.nominal_into}")
    wind = _read_wind(args.wind) if args.wind else None
    kw = {
        "target_kind": args.target_kind,
        "target_altitude_m": args.target_altitude_m,
        "target_speed_m_s": args.target_speed_m_s,
        "target_gamma_rad": None if args.target_gamma_deg is None else math.radians(
            args.target_gamma_deg),
        "target_perigee_m": args.target_perigee_m,
        "target_apogee_m": args.target_apogee_m,
        "target_stage": args.target_stage,
        "max_q_Pa": args.max_q_pa,
        "max_q_alpha_Pa_rad": None if args.max_q_alpha_pa_deg is None else math.radians(
            args.max_q_alpha_pa_deg),
        "max_axial_accel_m_s2": args.max_axial_accel_m_s2,
        "kick_start_min_s": args.kick_start_min_s,
        "kick_start_max_s": args.kick_start_max_s,
        "zero_lift_q_fraction": args.zero_lift_q_fraction,
        "zero_lift_start_q_fraction": args.zero_lift_start_q_fraction,
        "n_intervals": args.n_intervals,
        "min_step_s": args.min_step_s,
        "free_cutoff": not args.fixed_cutoff,
        "rotating_earth": not args.no_rotation,
    }
    if args.zero_lift_end_s is not None:
        kw.update(zero_lift_end="time", zero_lift_end_s=args.zero_lift_end_s)
    options = AscentOptions(**kw)
    sol = optimise_ascent(vehicle, wind=wind, options=options)  # SolveError -> exit 3
    from lvctl.io import atomic_outputs
    from lvctl.plot.trajectory import plot_ascent

    nominal_text = None
    if args.nominal_into:
        nominal_text, _ = edit_nominal(
            args.nominal_into, nominal_trajectory(sol), vehicle=vehicle,
            comment=f"lvctl optimise-pitch {date.today().isoformat()}: "
                    f"{'wind ' + args.wind if args.wind else 'calm air'}, IPOPT "
                    f"{sol.stats['return_status']}")
    with atomic_outputs() as outs:  # every output, or none
        sol.to_csv(outs.path(args.out), wind=wind)  # the design mean, for the loads
        if nominal_text is not None:
            with open(outs.path(args.nominal_into, replaces_input=True), "w",
                      encoding="utf-8", newline="") as fh:  # the file's own line endings
                fh.write(nominal_text)
        if args.nodes_out:
            sol.to_csv(outs.path(args.nodes_out), series="nodes", wind=wind)
        if args.program_out:
            sol.program.to_csv(outs.path(args.program_out))
        if args.plot:
            plot_ascent(sol, path=outs.path(args.plot))
    f = sol.final
    print(f"{vehicle.name}: kick {sol.times['t_kick_s']:.2f}-{sol.times['t_kick_end_s']:.2f} s "
          f"at {math.degrees(sol.kick_rate_rad_s):.3f} deg/s; zero-lift "
          f"{sol.times['t_zero_lift_start_s']:.1f}-{sol.times['t_zero_lift_end_s']:.1f} s; "
          f"cutoff {f['t_s']:.2f} s at {f['altitude_m'] / 1e3:.2f} km, {f['speed_m_s']:.1f} m/s, "
          f"gamma {math.degrees(f['gamma_rad']):.3f} deg, mass {f['mass_kg']:.1f} kg "
          f"(IPOPT {sol.stats['return_status']}, {sol.stats['iterations']} iterations)")
    print(f"wrote {args.out}" + (f"; [nominal] of {args.nominal_into}"
                                 if args.nominal_into else ""))
    return 0
