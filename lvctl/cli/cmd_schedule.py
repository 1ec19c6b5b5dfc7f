"""``lvctl schedule VEHICLE``: design and export an autopilot gain schedule."""

from __future__ import annotations

import argparse

from lvctl.cli._types import count, figure_file, real, time_window
from pathlib import Path

import numpy as np

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``schedule`` sub-command."""
    p = sub.add_parser(
        "schedule",
        help="design a gain schedule at time slices, fit it smoothly, write CSV and a plot",
        description="Design autopilot gains at every time slice of a trajectory from targets "
        "omega_c(t), zeta_c(t), fit smooth schedules (cvxpy) and write them to CSV.",
    )
    p.add_argument("vehicle", help="vehicle file or bundled name")
    p.add_argument("--trajectory", help="trajectory CSV (lvctl optimise-pitch output); "
                   "default: the vehicle's nominal trajectory")
    p.add_argument("--law",
                   choices=("attitude", "drift-minimum", "load-relief", "alpha"),
                   help="control law (default: drift-minimum)")
    p.add_argument("--omega-c", type=real(lo=0.0, lo_open=True), nargs="+",
                   help="target rigid frequency [rad/s]: one value, or values at --t-table "
                        f"(default {_DEFAULTS['omega_c'][0]:g})")
    p.add_argument("--zeta-c", type=real(lo=0.0, lo_open=True), nargs="+",
                   help="target damping: one value, or values at --t-table (default "
                        f"{_DEFAULTS['zeta_c'][0]:g})")
    p.add_argument("--t-table", type=real(), nargs="+",
                   help="flight times [s] of multi-valued --omega-c / --zeta-c tables")
    p.add_argument("--targets", help="filter file whose [schedule] table gives the law and the "
                   "omega_c / zeta_c targets (lvctl codesign); replaces --law, --omega-c, "
                   "--zeta-c, --t-table and keeps the slice designs unfitted (the targets were "
                   "searched for them)")
    p.add_argument("--slices", type=count(2, 100_000), default=150, help="number of time slices")
    p.add_argument("--t-start", type=real(), help="first slice [s] (default: trajectory start)")
    p.add_argument("--t-end", type=real(), help="last slice [s] (default: trajectory end)")
    p.add_argument("--accelerometer-station-m", type=real(lo=0.0),
                   help="accelerometer station for the design (default: the vehicle's)")
    p.add_argument("--blend", type=real(), help="load-relief blend (0 attitude hold, 1 full)")
    p.add_argument("--b0", type=real(), help="angle-of-attack gain for --law alpha")
    p.add_argument("--no-fit", action="store_true", help="keep the slice designs unsmoothed")
    p.add_argument("--axes", choices=("pitch", "all"), default="pitch",
                   help="pitch (default), or all: also the yaw gains (the same law and "
                        "targets on the yaw-plane data) and the roll gains (columns a0_yaw, "
                        "a1_yaw_s, g2_yaw_s2_per_m, b0_yaw, a0_roll, a1_roll_s)")
    p.add_argument("--roll-omega-c", type=real(lo=0.0, lo_open=True),
                   help="roll-pair frequency [rad/s] with --axes all (default: the pitch "
                        "target at each slice)")
    p.add_argument("--roll-zeta-c", type=real(lo=0.0, lo_open=True, hi=1.0, hi_open=True),
                   help="roll-pair damping with --axes all, in (0, 1) as the pitch targets "
                        "(default: the pitch target)")
    p.add_argument("--out", required=True, help="output CSV")
    p.add_argument("--plot", type=figure_file,
                   help="figure of gains and roots, PNG unless the suffix says otherwise "
                        "(default: a PNG beside --out)")
    p.set_defaults(func=run)


#: Defaults of the options that ``--targets`` replaces (a value given with it is refused).
_DEFAULTS = {"law": "drift-minimum", "omega_c": [0.8], "zeta_c": [0.5]}


def _check_options(args) -> None:
    """Refuse options that would be ignored, then fill in the defaults."""
    from lvctl.errors import InputError

    if args.targets:
        given = [f"--{k.replace('_', '-')}" for k in ("law", "omega_c", "zeta_c", "t_table",
                                                       "blend", "b0")
                 if getattr(args, k) is not None]
        if given:
            raise InputError(f"--targets {args.targets}: its [schedule] table gives the law and "
                             f"the targets, which {', '.join(given)} would set too: give one "
                             "or the other")
    for k, v in _DEFAULTS.items():
        if getattr(args, k) is None:
            setattr(args, k, list(v) if isinstance(v, list) else v)
    if args.t_table is not None and len(args.omega_c) == 1 and len(args.zeta_c) == 1:
        raise InputError(f"--t-table {' '.join(f'{x:g}' for x in args.t_table)}: the times of "
                         "multi-valued --omega-c / --zeta-c tables, but each has one value")


def _target(values, t_table, name):
    from lvctl.autopilot import target_table
    from lvctl.errors import InputError

    if len(values) == 1:
        return float(values[0])
    if t_table is None or len(t_table) != len(values):
        raise InputError(f"--{name}: {len(values)} values need --t-table with as many times")
    try:
        return target_table(t_table, values, name=name)
    except InputError as exc:
        raise InputError(f"--{name} with --t-table {' '.join(f'{t:g}' for t in t_table)}: "
                         f"{exc}") from None


def run(args: argparse.Namespace) -> int:
    """Design the schedule; return the exit code."""
    from lvctl.errors import InputError
    from lvctl.models import read_trajectory, require_powered_flight
    from lvctl.io import atomic_outputs
    from lvctl.plot.autopilot import plot_schedule
    from lvctl.vehicle import load_vehicle

    _check_options(args)
    vehicle = load_vehicle(args.vehicle)
    traj = read_trajectory(args.trajectory) if args.trajectory else vehicle.nominal
    if traj is None:
        raise InputError(f"vehicle {vehicle.name!r} has no nominal trajectory: give --trajectory")
    if args.trajectory:
        require_powered_flight(vehicle, traj, args.trajectory)
    t_tab = np.asarray(traj.t_s, dtype=float)
    t_last = min(float(t_tab[-1]), vehicle.controlled_end_s)
    t0, t1 = time_window(args, float(t_tab[0]), t_last,
                         what=f"the trajectory of {args.trajectory or vehicle.name}"
                              + (f", steered to {t_last:g} s (the end of gimballed thrust)"
                                 if t_last < float(t_tab[-1]) else ""))
    if args.t_table and (min(args.t_table) > t1 or max(args.t_table) < t0):
        raise InputError(f"--t-table {' '.join(f'{x:g}' for x in args.t_table)}: the target "
                         f"table does not reach the slices, {t0:g}-{t1:g} s")
    length = float(vehicle.geometry.length_m)
    if args.accelerometer_station_m is not None and args.accelerometer_station_m > length:
        raise InputError(f"--accelerometer-station-m {args.accelerometer_station_m:g} is off the "
                         f"body of {vehicle.name} [0, {length:g}] m")
    t = np.linspace(t0, t1, args.slices)
    if args.axes == "pitch" and (args.roll_omega_c is not None or args.roll_zeta_c is not None):
        raise InputError("--roll-omega-c / --roll-zeta-c: give --axes all (the roll gains are "
                         "designed only with it)")
    sched, law = _design(args, vehicle, traj, t)
    if args.axes == "all":
        from lvctl.autopilot import roll_gains, with_axes
        from lvctl.models import yaw_plane

        try:
            yaw, _ = _design(args, yaw_plane(vehicle), traj, t)
        except InputError as exc:  # name the plane (a yaw-plane datum is the likely cause)
            raise InputError(f"--axes all, the yaw-plane design (yaw_inertia_kg_m2, "
                             f"[structure_yaw]): {exc}") from None
        w = args.roll_omega_c if args.roll_omega_c is not None else sched.omega_c_rad_s
        z = args.roll_zeta_c if args.roll_zeta_c is not None else sched.zeta_c
        if not (np.all(np.isfinite(w)) and np.all(np.isfinite(z))):
            raise InputError("--axes all: the pitch design has no targets to take for roll; "
                             "give --roll-omega-c and --roll-zeta-c")
        given = " ".join(f"--{k} {v:g}" for k, v in (("roll-omega-c", args.roll_omega_c),
                                                      ("roll-zeta-c", args.roll_zeta_c))
                         if v is not None) or "the pitch targets"
        try:
            roll = roll_gains(vehicle, t, omega_rad_s=w, zeta=z, trajectory=traj)
        except InputError as exc:
            raise InputError(f"--axes all ({given} for roll): {exc}") from None
        sched = with_axes(sched, yaw=yaw, roll=roll)
    out = Path(args.out)
    png = Path(args.plot) if args.plot else out.with_suffix(".png")
    with atomic_outputs() as outs:  # the table and its plot, or neither
        sched.to_csv(outs.path(out))
        plot_schedule(sched, outs.path(png))
    dev = sched.deviations()
    print(f"{vehicle.name}: {law} schedule at {t.size} slices, {t0:g}-{t1:g} s"
          + (" (pitch, yaw and roll)" if args.axes == "all" else ""))
    print(f"  fitted gains against targets: omega {100 * dev['omega_rel']:.2f} % max, "
          f"zeta {dev['zeta']:.4f} max, largest drift root {dev['drift_root_max_rad_s']:.2e} 1/s")
    print(f"  wrote {out} and {png}")
    return 0


def _warn_below_divergence(coeffs, omega, given) -> None:
    """Note a target pair slower than the aerodynamic divergence ``sqrt(mu_alpha)``."""
    import sys

    mu = np.sqrt(np.maximum(np.asarray(coeffs.mu_alpha, dtype=float), 0.0))
    w = np.asarray(omega(coeffs.t_s) if callable(omega) else omega, dtype=float)
    w = np.broadcast_to(w, mu.shape)
    k = int(np.argmax(mu - w))
    if mu[k] > w[k]:
        print(f"lvctl schedule: note: the target --omega-c {' '.join(f'{x:g}' for x in given)} "
              f"rad/s is below this vehicle's aerodynamic divergence rate sqrt(mu_alpha) = "
              f"{mu[k]:.3g} rad/s at {coeffs.t_s[k]:g} s: the rigid loop will have little "
              "low-frequency gain margin (a target of 1.5-2 times it is usual)", file=sys.stderr)


def _design(args, vehicle, traj, t):
    """The pitch-form schedule of ``vehicle`` (the yaw plane's with a yaw-plane vehicle)."""
    from lvctl.autopilot import design_schedule, rigid_coefficients
    from lvctl.errors import InputError

    law = args.law
    if args.targets:
        from lvctl.design.filter_file import read_filter

        tg = read_filter(args.targets).schedule
        if tg is None:
            raise InputError(f"{args.targets}: --targets needs a [schedule] table (lvctl "
                             "codesign writes one)")
        law = tg.law
        sched = tg.design(vehicle, t, trajectory=traj,
                          accelerometer_station_m=args.accelerometer_station_m)
    else:
        station = (args.accelerometer_station_m if args.accelerometer_station_m is not None
                   else vehicle.sensors.accelerometer_m)
        if law in ("attitude", "alpha"):
            if args.accelerometer_station_m is not None:
                raise InputError(f"--accelerometer-station-m: law {law!r} uses no "
                                 "accelerometer")
            station = None  # no accelerometer in the law
        kwargs = {"accelerometer_station_m": station, "blend": args.blend, "b0": args.b0}
        if args.no_fit:
            kwargs["fit"] = None
        omega = _target(args.omega_c, args.t_table, "omega-c")
        zeta = _target(args.zeta_c, args.t_table, "zeta-c")
        coeffs = rigid_coefficients(vehicle, traj, t)
        _warn_below_divergence(coeffs, omega, args.omega_c)
        try:
            sched = design_schedule(coeffs, omega_c=omega, zeta_c=zeta, law=law, **kwargs)
        except InputError as exc:  # name the options that set the design
            given = " ".join(f"--{k} {' '.join(f'{x:g}' for x in v)}" for k, v in
                             (("omega-c", args.omega_c), ("zeta-c", args.zeta_c)))
            raise InputError(f"--law {law} {given}: {exc}") from None
    return sched, law
