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
    p.add_argument("--out", required=True, help="filter file to write (TOML)")
    p.add_argument("--schedule-out", required=True, help="gain schedule CSV to write")
    p.add_argument("--law", default="attitude", choices=("attitude", "drift-minimum",
                                                         "load-relief"),
                   help="control law of the schedule (default: attitude)")
    p.add_argument("--knots", type=float, nargs="+",
                   help="omega_c knot times [s] (default: 7 over the trajectory)")
    p.add_argument("--omega-bounds", type=float, nargs=2, default=(0.4, 1.4),
                   metavar=("LO", "HI"), help="omega_c bounds [rad/s]")
    p.add_argument("--zeta-bounds", type=float, nargs=2, default=(0.35, 0.85),
                   metavar=("LO", "HI"), help="search bounds of the closed-loop damping zeta_c")
    p.add_argument("--zeta-per-knot", action="store_true",
                   help="one zeta_c per knot instead of one for the whole flight")
    p.add_argument("--template", choices=_TEMPLATES, default="allpass",
                   help="forward-filter template (allpass: all-pass + low-pass + notch + two "
                        "lead/lags; saturn: resonant low-pass + low-pass + notch + two lead/lags; "
                        "gain: low-pass + two notches + lead/lag, for --blend-gyro-m)")
    p.add_argument("--rate-filter", action="store_true",
                   help="also search a second-order low-pass on the rate gyro")
    p.add_argument("--slices", type=int, default=40, help="slices checked (every dispersion)")
    p.add_argument("--design-slices", type=int, default=16,
                   help="slices searched first; the worst of the rest are added in rounds")
    p.add_argument("--rounds", type=int, default=5, help="outer-approximation rounds")
    p.add_argument("--schedule-slices", type=int, default=150,
                   help="slices of the gain schedule written")
    p.add_argument("--guidance-omega-rad-s", type=float,
                   help="drift-guidance bandwidth to record with the schedule (not searched; "
                        "lvctl stability checks the guidance loop)")
    p.add_argument("--sample-time-s", type=float, default=0.025,
                   help="control period T_c [s]")
    p.add_argument("--no-dispersions", action="store_true", help="nominal plant only")
    p.add_argument("--blend-gyro-m", type=float,
                   help="blend a second rate gyro at this station against bending mode 1 "
                        "(weights from the vehicle's mode slopes, written as [rate_blend])")
    p.add_argument("--blend-error", type=float, default=0.1,
                   help="with --blend-gyro-m: also design for the blend weights off by "
                        "-/+ this fraction, on every dispersion (default 0.1; 0: none)")
    p.add_argument("--slosh-damping", type=float,
                   help="design for this slosh damping ratio in every tank (a requirement on "
                        "the baffles; recorded in the file's [design]); default: the vehicle's")
    p.add_argument("--start", help="filter file written by lvctl codesign (same template) whose "
                   "parameters and [schedule] seed the search")
    p.add_argument("--maxiter", type=int, default=60,
                   help="differential-evolution generations")
    p.add_argument("--popsize", type=int, default=8,
                   help="differential-evolution population per parameter")
    p.add_argument("--polish", type=int, default=3000, help="Nelder-Mead evaluations after")
    p.add_argument("--seed", type=int, default=0,
                   help="seed of the search (same seed, same design)")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(func=run)


_TEMPLATES = ("allpass", "saturn", "gain")


def _template(name):
    from lvctl.design.gain_template import gain_template
    from lvctl.design.templates import allpass_template, saturn_template

    if name == "gain":
        return gain_template()
    return allpass_template() if name == "allpass" else saturn_template(second_lead=True)


def _start_point(path, tpl, space, law):
    """Search coordinates from a filter file written by ``lvctl codesign``."""
    import numpy as np

    from lvctl.errors import InputError
    from lvctl.design.filter_file import read_filter

    ff = read_filter(path)
    p = ff.design.get("template_params")
    if ff.design.get("template") != tpl.name or not isinstance(p, dict):
        raise InputError(f"{path}: --start needs a filter file written by lvctl codesign with "
                         f"template {tpl.name!r} (design.template = "
                         f"{ff.design.get('template')!r})")
    missing = [q.name for q in tpl.params if q.name not in p]
    if missing:
        raise InputError(f"{path}: design.template_params lacks {missing}")
    uf = [float(np.log10(p[q.name])) if q.log else float(p[q.name]) for q in tpl.params]
    k = np.asarray(space.knots_t_s)
    if ff.schedule is not None and ff.schedule.law == law:
        w, z = ff.schedule.omega_rule()(k), ff.schedule.zeta_rule()(k)
    else:
        w, z = np.full(k.size, 0.8), np.full(k.size, 0.55)
    u = list(w) + (list(z) if space.zeta_per_knot else [float(np.mean(z))])
    if space.accel_corner_bounds_hz is not None:
        c = ff.channels.get("a_acc")
        fc = c[0].params.get("corner_hz", 0.007) if c and c[0].kind == "low_pass_1" else 0.007
        u.append(float(np.log10(fc)))
    if space.rate_lowpass_bounds_hz is not None:
        c = ff.channels.get("q_gyro")
        ok = bool(c) and c[0].kind == "low_pass_2"
        u += [float(np.log10(c[0].params["freq_hz"])) if ok else float(np.log10(3.0)),
              float(c[0].params["damping"]) if ok else 0.7]
    return u + uf


def run(args: argparse.Namespace) -> int:
    """Co-design; return 0 if the design meets the requirements on the grid, else 1."""
    import numpy as np

    from lvctl.errors import InputError
    from lvctl.design.filter_file import FilterFile, FilterSection, ScheduleTargets, write_filter
    from lvctl.design.codesign import CodesignSpace, codesign
    from lvctl.design.templates import DEFAULT_DISPERSIONS
    from lvctl.vehicle import load_vehicle

    vehicle = load_vehicle(args.vehicle)
    if args.slosh_damping is not None:
        from lvctl.vehicle import with_slosh_damping

        vehicle = with_slosh_damping(vehicle, args.slosh_damping)
    traj = vehicle.nominal
    if traj is None:
        raise InputError(f"vehicle {vehicle.name!r} has no nominal trajectory")
    if args.slices < 2 or args.schedule_slices < 2:
        raise InputError(f"--slices {args.slices} and --schedule-slices {args.schedule_slices} "
                         "must be >= 2")
    t0, t1 = max(1.0, float(traj.t_s[0])), float(traj.t_s[-1])
    blend = None
    if args.blend_gyro_m is not None:
        from lvctl.models.blend import null_mode_blend, with_rate_blend

        blend = null_mode_blend(vehicle, args.blend_gyro_m,
                                np.linspace(float(traj.t_s[0]), t1, 31))
        vehicle = with_rate_blend(vehicle, blend)
    knots = tuple(args.knots) if args.knots else tuple(np.linspace(t0, t1, 7))
    space = CodesignSpace(knots_t_s=knots, omega_bounds_rad_s=tuple(args.omega_bounds),
                          zeta_bounds=tuple(args.zeta_bounds), zeta_per_knot=args.zeta_per_knot,
                          accel_corner_bounds_hz=None if args.law == "attitude"
                          else (0.003, 0.05),
                          rate_lowpass_bounds_hz=(0.8, 8.0) if args.rate_filter else None)
    tpl = _template(args.template)
    x0 = _start_point(args.start, tpl, space, args.law) if args.start else None
    disp = DEFAULT_DISPERSIONS[:1] if args.no_dispersions else DEFAULT_DISPERSIONS
    if blend is not None:
        from lvctl.design.templates import with_blend_errors

        disp = with_blend_errors(disp, args.blend_error)
    t = np.linspace(t0, t1, args.slices)
    r = codesign(vehicle, t, template=tpl, space=space, law=args.law, dispersions=disp,
                 sample_time_s=args.sample_time_s, maxiter=args.maxiter, popsize=args.popsize,
                 seed=args.seed, x0=x0, polish_evaluations=args.polish,
                 design_slices=args.design_slices, refine_rounds=args.rounds,
                 progress=not args.quiet)
    targets = ScheduleTargets(law=args.law, t_s=tuple(float(x) for x in r.knots_t_s),
                              omega_c_rad_s=tuple(float(x) for x in r.omega_c_rad_s),
                              zeta_c=tuple(float(x) for x in r.zeta_c),
                              guidance_omega_rad_s=args.guidance_omega_rad_s)
    chan = {}
    if r.accel_corner_hz is not None:
        chan["a_acc"] = (FilterSection("low_pass_1", {"corner_hz": float(r.accel_corner_hz)}),)
    if r.rate_lowpass is not None:
        chan["q_gyro"] = (FilterSection("low_pass_2", {"freq_hz": r.rate_lowpass[0],
                                                       "damping": r.rate_lowpass[1]}),)
    meets = bool(r.worst_slack >= 0 and r.stable.all())
    ff = FilterFile(name=f"{vehicle.name}_bending_filter", forward=tpl.sections(r.filter_params),
                    channels=chan, sample_time_s=float(args.sample_time_s), schedule=targets,
                    rate_blend=blend,
                    design={"tool": "lvctl codesign", "vehicle": vehicle.name, "law": args.law,
                            "slices": int(args.slices), "t_start_s": t0, "t_end_s": t1,
                            "dispersions": ", ".join(x.name for x in disp),
                            "worst_slack": float(r.worst_slack), "meets": meets,
                            "closed_loops_stable": int(r.stable.sum()),
                            "loops": int(r.stable.size), "evaluations": int(r.n_evaluations),
                            "template": tpl.name,
                            "template_params": {k: float(v) for k, v in r.filter_params.items()}}
                    | ({} if args.slosh_damping is None
                       else {"slosh_damping": float(args.slosh_damping)})
                    | ({} if blend is None else {"blend_error": float(args.blend_error)}))
    ts = np.linspace(t0, t1, args.schedule_slices)
    sched = targets.design(vehicle, ts, trajectory=traj)
    out = write_filter(args.out, ff)
    sched.to_csv(args.schedule_out)
    print(f"{vehicle.name}: {r.stable.size} loops ({args.slices} slices {t0:g}-{t1:g} s x "
          f"{len(disp)} dispersions), {r.n_evaluations} evaluations")
    print("  omega_c [rad/s] at " + ", ".join(f"{k:g} s: {w:.3f}" for k, w in
                                               zip(r.knots_t_s, r.omega_c_rad_s, strict=True))
          + f"; zeta_c {', '.join(f'{z:.3f}' for z in np.unique(r.zeta_c))}")
    print(f"  worst slack {r.worst_slack:+.3f}; closed loops stable {int(r.stable.sum())}/"
          f"{r.stable.size}; {'meets' if meets else 'does NOT meet'} the requirements (on the "
          "design grid; sign off with lvctl stability)")
    print(f"  wrote {out} and {args.schedule_out}")
    return 0 if meets else 1
