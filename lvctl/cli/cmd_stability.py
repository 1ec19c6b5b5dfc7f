"""``lvctl stability VEHICLE --schedule gains.csv --report DIR``: stability sign-off.

Exit codes: 0 every requirement met at every slice (and the guidance loop), 1 a
requirement failed, 2 bad input (via :mod:`lvctl.cli.main`).
"""

from __future__ import annotations

import argparse

from lvctl.core.limits import SAMPLE_TIME_RANGE_S

from lvctl.cli._types import (
    MAX_DELAY_PERIODS,
    MAX_DELAY_S,
    count,
    delay_fits,
    output_folder,
    real,
    time_window,
)
import sys

from lvctl.cli._requirements import add_requirement_args, requirements_from_args
from lvctl.vehicle.schema import G0_M_S2, MAX_MODES

__all__ = ["register", "run"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``stability`` sub-command."""
    p = sub.add_parser(
        "stability",
        help="sign off the flexible-vehicle control loop over flight time (margins, plots)",
        description="Sampled-data loops broken at beta_cmd at time slices (exact ZOH plant, "
        "digital filters), margins and bending / slosh peaks per slice, requirement checks, "
        "the multirate guidance loop after max q; writes a margin table, plots and a summary.",
    )
    p.add_argument("vehicle", help="vehicle file or bundled name")
    p.add_argument("--schedule", required=True, help="gain schedule CSV (lvctl schedule)")
    p.add_argument("--trajectory",
                   help="trajectory CSV to sign off along (e.g. from lvctl optimise-pitch; "
                        "default: the vehicle's [nominal])")
    p.add_argument("--filter", help="filter file (TOML, format lvctl-filter)")
    p.add_argument("--slices", type=count(1, 10_000), default=50,
                   help="number of time slices (default 50)")
    p.add_argument("--t-start", type=real(), help="first slice [s] (default: schedule start)")
    p.add_argument("--t-end", type=real(), help="last slice [s] (default: schedule end)")
    p.add_argument("--sample-time-s", type=real(lo=SAMPLE_TIME_RANGE_S[0],
                                                       hi=SAMPLE_TIME_RANGE_S[1]),
                   help="control period T_c [s] (default: the filter file's, else 0.025)")
    p.add_argument("--delay-s", type=real(lo=0.0, hi=MAX_DELAY_S), default=0.0,
                   help=f"computation delay [s] (at most {MAX_DELAY_S:g} s and "
                        f"{MAX_DELAY_PERIODS} control periods)")
    p.add_argument("--modes", type=count(0, MAX_MODES),
                   help=f"bending modes kept, 0 to {MAX_MODES} (default: the vehicle's)")
    p.add_argument("--no-slosh", action="store_true", help="leave out the slosh masses")
    p.add_argument("--blend-error", type=real(lo=0.0, hi=0.9),
                   help="with --dispersions and a filter that blends rate gyros: also each "
                        "case with the blend weights off by -/+ this fraction (default: the "
                        "filter's design blend_error, else 0.1; 0: none)")
    p.add_argument("--slosh-damping", type=real(lo=0.0, lo_open=True, hi=1.0, hi_open=True),
                   help="damping ratio of every slosh mass (e.g. what the tanks' baffles "
                        "must give; default: the vehicle's)")
    p.add_argument("--dispersions", action="store_true",
                   help="also sign off the low / high dispersion cases (pitch and yaw)")
    p.add_argument("--engine-out", metavar="NAMES",
                   help="comma-separated engines of the first stage lost for the whole "
                        "window (its [[stages.engines]] names): thrust, gimballed share and "
                        "the engine mixing re-allocated over the engines left; prints the "
                        "trim of the thrust line's offset")
    p.add_argument("--roll-filter", choices=("forward", "none"),
                   help="the roll command's filter: the filter file's forward (bending) "
                        "filter, as on pitch and yaw (default), or none (a bending filter "
                        "can cost the roll loop its margin; no torsion modes are modelled)")
    p.add_argument("--axis", choices=("pitch", "yaw", "roll", "all"), default="pitch",
                   help="the loop signed off: pitch (default), yaw or roll (the schedule's "
                        "yaw / roll columns, lvctl schedule --axes all), or all: the three "
                        "and the multi-loop check (loop-at-a-time margins with the other "
                        "loops closed, multivariable disk margins); the report then holds "
                        "pitch/, yaw/, roll/ and multiloop.csv")
    add_requirement_args(p)
    q = p.add_argument_group("guidance loop (Mori Fig. 13)")
    q.add_argument("--no-guidance", action="store_true", help="skip the multirate check")
    q.add_argument("--guidance-ratio", type=count(1, 1000), help="N = T_g / T_c (default 20)")
    q.add_argument("--guidance-omega-rad-s", type=real(lo=0.0, lo_open=True),
                   help="drift-guidance bandwidth (default: the filter file's "
                        "[schedule] guidance_omega_rad_s, else 0.1)")
    q.add_argument("--guidance-damping", type=real(lo=0.0, lo_open=True),
                   help="damping of the drift-guidance pair (default 0.7)")
    q.add_argument("--guidance-q-pa", type=real(lo=0.0),
                   help="slices after max q below this dynamic pressure get the guidance check "
                        "(default 2000)")
    p.add_argument("--report", required=True, help="output folder")
    p.add_argument("--no-plots", action="store_true",
                   help="write the tables and summary only (no Bode, Nyquist, Nichols)")
    p.set_defaults(func=run)


def _check_options(args: argparse.Namespace) -> None:
    """Refuse options that would be ignored (before any work), then fill in the defaults."""
    from lvctl.errors import InputError

    if args.roll_filter is not None and args.axis not in ("roll", "all"):
        raise InputError(f"--roll-filter {args.roll_filter}: the roll command's filter, for "
                         f"--axis roll or all (got --axis {args.axis})")
    if args.blend_error is not None and not args.dispersions:
        raise InputError(f"--blend-error {args.blend_error:g}: the blend cases are dispersion "
                         "cases; give --dispersions")
    if args.no_guidance:
        given = [f for f, v in (("--guidance-omega-rad-s", args.guidance_omega_rad_s),
                                ("--guidance-damping", args.guidance_damping),
                                ("--guidance-q-pa", args.guidance_q_pa),
                                ("--guidance-ratio", args.guidance_ratio)) if v is not None]
        if given:
            raise InputError(f"{', '.join(given)}: options of the guidance check, which "
                             "--no-guidance skips")
    for k, v in (("roll_filter", "forward"), ("guidance_damping", 0.7),
                 ("guidance_q_pa", 2000.0), ("guidance_ratio", 20)):
        if getattr(args, k) is None:
            setattr(args, k, v)


def run(args: argparse.Namespace) -> int:
    """Run the sign-off; return 0 (all met) or 1 (a requirement failed)."""
    import numpy as np

    from lvctl.autopilot import GainSchedule
    from lvctl.errors import InputError
    from lvctl.design.filter_file import read_filter
    from lvctl.signoff.slices import SignoffSpec
    from lvctl.design.templates import DEFAULT_DISPERSIONS, design_cases
    from lvctl.signoff.guidance import DriftGuidance
    from lvctl.report.signoff import write_report
    from lvctl.signoff.run import summary_text, vehicle_signoff
    from lvctl.vehicle import load_vehicle

    _check_options(args)
    output_folder(args.report, "--report")
    vehicle = load_vehicle(args.vehicle)
    if args.slosh_damping is not None:
        from lvctl.vehicle import with_slosh_damping

        vehicle = with_slosh_damping(vehicle, args.slosh_damping)
    if args.engine_out is not None:
        from lvctl.models import with_engines_out

        names = [n.strip() for n in args.engine_out.split(",")]
        if not all(names):
            raise InputError(f"--engine-out {args.engine_out!r}: give engine names "
                             "separated by commas")
        if len(set(names)) < len(names):
            raise InputError(f"--engine-out {args.engine_out!r}: an engine named twice")
        try:
            vehicle = with_engines_out(vehicle, names)
        except InputError as exc:
            raise InputError(f"--engine-out {args.engine_out}: {exc}") from None
    sched = GainSchedule.from_csv(args.schedule)
    ff = read_filter(args.filter) if args.filter else None
    if ff is not None and ff.rate_blend is not None:
        vehicle = ff.flown_on(vehicle)
        print(f"lvctl stability: note: filter {args.filter} blends a second rate gyro at "
              f"{ff.rate_blend.station_m:g} m (weights {min(ff.rate_blend.weight):.3f}-"
              f"{max(ff.rate_blend.weight):.3f}); signing off with it", file=sys.stderr)
    T = args.sample_time_s if args.sample_time_s is not None else (
        ff.sample_time_s if ff and ff.sample_time_s else 0.025)
    if not (np.isfinite(T) and T > 0):
        raise InputError(f"--sample-time-s {T!r} must be > 0")
    delay_fits(args.delay_s, T, "--sample-time-s" if args.sample_time_s is not None else
               f"the filter file {args.filter}" if ff and ff.sample_time_s else "the default")
    if ff:
        ff.check_sampling(T)
    if ff and ff.sample_time_s and abs(ff.sample_time_s - T) > 1e-12:
        print(f"lvctl stability: note: filter {args.filter} was designed for T_c = "
              f"{ff.sample_time_s:g} s; signing off at {T:g} s", file=sys.stderr)
    zs = ff.design.get("slosh_damping") if ff else None
    if isinstance(zs, (int, float)) and args.slosh_damping is None:
        print(f"lvctl stability: note: filter {args.filter} was designed for slosh damping "
              f"{zs:g} in every tank; signing off with the vehicle's (pass --slosh-damping "
              f"{zs:g} for the tanks the design needs)", file=sys.stderr)
    if args.trajectory:
        from lvctl.models import read_trajectory, require_powered_flight

        traj = read_trajectory(args.trajectory)
        require_powered_flight(vehicle, traj, args.trajectory)
    else:
        traj = vehicle.nominal
    if traj is None:
        raise InputError(f"vehicle {vehicle.name!r} has no nominal trajectory: give "
                         "--trajectory (lvctl optimise-pitch writes one)")
    tt = np.asarray(traj.t_s, dtype=float)
    sched.require_covers(float(sched.t_s[0]), float(sched.t_s[-1]), args.schedule)  # 2 rows
    t0, t1 = time_window(args, float(tt[0]), float(tt[-1]),
                         start=max(float(sched.t_s[0]), float(tt[0])),
                         end=min(float(sched.t_s[-1]), float(tt[-1])),
                         what=f"the trajectory {args.trajectory}" if args.trajectory
                         else f"the nominal trajectory of {vehicle.name}")
    sched.require_covers(t0, t1, args.schedule)
    t = np.linspace(t0, t1, args.slices) if args.slices > 1 else np.array([t0])
    spec = SignoffSpec(requirements=requirements_from_args(args))
    wg = args.guidance_omega_rad_s
    if wg is None:
        wg = (ff.schedule.guidance_omega_rad_s if ff and ff.schedule
              and ff.schedule.guidance_omega_rad_s else 0.1)
    guid = None if args.no_guidance else DriftGuidance(
        n_ratio=args.guidance_ratio, omega_rad_s=wg, damping=args.guidance_damping)
    disp = (design_cases(ff, DEFAULT_DISPERSIONS, blend_error=args.blend_error)
            if args.dispersions else None)
    opts = dict(sample_time_s=T, delay_s=args.delay_s, prewarp_hz=ff.prewarp_hz if ff else None,
                n_modes=args.modes, slosh=not args.no_slosh, dispersions=disp, spec=spec,
                guidance=guid, guidance_q_Pa=args.guidance_q_pa)
    filt = dict(filter=ff.forward_filter() if ff else None,
                channel_filters=ff.channel_filters() if ff else None,
                trajectory=traj if args.trajectory else None)
    print(f"{vehicle.name}: {t.size} slices {t0:g}-{t1:g} s, T_c = {T:g} s, "
          f"filter {args.filter or 'none'}" + ("" if args.axis == "pitch" else
                                              f", axis {args.axis}"))
    trim_ok, notes = True, ""
    if vehicle.stages[0].engines:  # the thrust line off the roll axis: its trim
        from lvctl.models import thrust_offset_trim, trim_travel

        trim = np.degrees(np.abs(thrust_offset_trim(vehicle, t, trajectory=filt["trajectory"])))
        if args.engine_out is not None or trim.max() > 1e-9:
            travel = trim_travel(vehicle, t, trajectory=filt["trajectory"])
            trim_ok = bool(np.all(travel <= 1.0))
            k = int(np.argmax(travel))
            what = (f"engine {args.engine_out} out" if args.engine_out is not None
                    else "thrust line off the roll axis (engine shares)")
            notes = (f"{what}: trim up to {trim[:, 0].max():.2f} deg pitch, "
                     f"{trim[:, 1].max():.2f} deg yaw, taking {100 * travel[k]:.0f} % of the "
                     f"engines' gimbal travel at {t[k]:g} s\n")
            if not trim_ok:
                notes += "TRIM NOT MET: the engines cannot hold the thrust line's moment\n"
            print(notes, end="")
        if args.engine_out is not None:
            from lvctl.models import flight_conditions

            p_amb = flight_conditions(vehicle, filt["trajectory"], t).pressure_Pa
            states = [vehicle.at(float(x)) for x in t]
            tw = np.array([float(st.thrust_N(p)) / (st.mass_kg * G0_M_S2)
                           for st, p in zip(states, p_amb, strict=True)])
            if tw.min() < 1.0:
                trim_ok = False
                k = int(np.argmin(tw))
                notes += (f"THRUST NOT MET: engine {args.engine_out} out leaves a "
                          f"thrust-to-weight of {tw[k]:.2f} at {t[k]:g} s\n")
                print(notes.splitlines()[-1])
        t_stage = vehicle.stages[0].t_end_s
        if args.engine_out is not None and t[-1] > t_stage + 1e-9:
            print(f"lvctl stability: note: --engine-out loses engines of the first stage "
                  f"({vehicle.stages[0].name}, to {t_stage:g} s); later slices fly the next "
                  "stage's engines", file=sys.stderr)
    if args.axis != "pitch":
        from lvctl.report.signoff import write_axes_report
        from lvctl.signoff.axes import AXES, axes_signoff, axes_summary_text

        axes = AXES if args.axis == "all" else (args.axis,)
        for a in axes:
            try:
                sched.for_axis(a)
            except InputError as exc:
                raise InputError(f"{args.schedule}: {exc}") from None
        so = axes_signoff(vehicle, sched, t, axes=axes, **filt, **opts,
                          roll_filter=None if args.roll_filter == "none" else "forward")
        files = write_axes_report(so, args.report, plots=not args.no_plots, notes=notes)
        text = axes_summary_text(so)
    else:
        if vehicle.stages[0].engines and any(e.gimballed for e in vehicle.stages[0].engines):
            from lvctl.models import engine_mixer

            engine_mixer(vehicle, 0).require_uncoupled(("pitch",))
        so = vehicle_signoff(vehicle, sched, t, **filt, **opts)
        files = write_report(so, args.report, plots=not args.no_plots, notes=notes)
        text = summary_text(so)
    print(text, end="")
    if not trim_ok:
        print("NOT MET: the engine-out trim or thrust (above)")
    print(f"wrote {len(files)} files to {args.report}")
    return 0 if so.meets and trim_ok else 1
