"""``lvctl loads``: fly the closed-loop flexible vehicle through an ensemble of winds.

Examples::

    lvctl loads saturn_v_class --sleeper-autopilot --winds 200 --seed 1 --out loads/
    lvctl loads saturn_v_class --schedule gains.csv --filter f.toml --winds profiles/ --out loads/
    lvctl loads my_vehicle.toml --winds 1000 --scheduler tcp://host:8786 --out loads/

The window starts by default when the dynamic pressure first reaches 10 % of its maximum
(the linear model needs some speed) and ends with the trajectory; the vehicle starts at
rest, so the winds fade in over ``--ramp-s`` seconds, which are left out of the peaks.
``--winds N`` draws N seeded SYNTHETIC profiles (von Karman, ``--sigma-m-s``,
``--length-m``) about the design mean wind; ``--winds DIR`` reads every CSV profile in a
folder (lvctl.env.wind.read_ensemble_dir). The design mean wind is the one the pitch
program was biased for (``--mean-wind CSV``, else the ``design_wind_m_s`` column that
``optimise-pitch --wind`` writes into ``--trajectory``, else calm air): the zero-lift
turn anticipates it, so each profile is flown less that mean (Ryan and Scoggins 1966).
The autopilot is the schedule CSV of ``--schedule`` (``GainSchedule.from_csv``) with the filters of
``--filter`` (none without it), or, with ``--sleeper-autopilot``, Sleeper's (1966)
attitude-attitude-rate law ``a0 = 0.501 - 0.002014 t``, ``a1 = 1.039 - 0.00449 t`` s with
his 0.239 Hz lag filter, designed for a Saturn V (``--no-lag`` leaves the lag out). No
other vehicle's design is flown without being asked for: one of the two is required.

Writes ``peaks.csv`` (peak magnitude of every output per profile), ``percentiles.csv``
(99 % and 99.8 %), ``envelope.csv`` (bending moment and equivalent axial load along the
stations), ``exceedance.png`` and ``envelope.png``.

Winds from other directions: ``--directions-deg 0,45,90`` (or ``--all-directions``, every
15 deg) flies every profile from each direction (docs/conventions.md: blowing from,
clockwise from the flight direction; 0 the in-plane profile as above): its in-plane part
through the pitch plane about the design mean wind, its crosswind through the yaw plane
(the yaw columns of the schedule, else the pitch gains), and writes beside the outputs
above ``directions.csv`` (peak resultant bending moment ``sqrt(M_pitch^2 + M_yaw^2)``,
each plane's peak and the equivalent axial load per direction and profile),
``directional_percentiles.csv`` (99 % and 99.8 % over profiles and directions) and
``directional_by_direction.csv``. A folder of measured speed/direction (or east/north)
soundings needs ``--azimuth-deg``, the launch azimuth: the pitch plane flies their
in-plane parts, and the directions turn each sounding's own directions (0: as measured).
"""

from __future__ import annotations

import argparse

from lvctl.cli._types import (
    SEED,
    count,
    output_folder,
    real,
    time_window,
)
import sys
from pathlib import Path

import numpy as np

from lvctl.core.limits import require_memory
from lvctl.env.wind.profile import MAX_WIND_M_S
from lvctl.errors import InputError
from lvctl.vehicle.schema import MAX_MODES

__all__ = ["register", "run"]

_RAMP_S = 5.0  # default --ramp-s; only a value given is checked against the window

_UNITS = (("M_", "_Nm"), ("q_alpha", "_Pa_rad"), ("a_acc", "_m_s2"), ("q_gyro", "_rad_s"),
          ("z_dot", "_m_s"), ("z", "_m"))


def _col(name: str) -> str:
    for prefix, unit in _UNITS:
        if name.startswith(prefix) if prefix.endswith("_") else name == prefix:
            return name + unit
    return name + "_rad"


def register(subparsers) -> None:
    """Add the ``loads`` sub-command."""
    p = subparsers.add_parser("loads", help="wind loads of the closed-loop flexible vehicle")
    p.add_argument("vehicle", help="bundled vehicle name or vehicle TOML file")
    p.add_argument("--winds", required=True,
                   help="folder of wind profile CSVs, or a number N of generated profiles "
                        "(about the design mean wind, see --mean-wind)")
    p.add_argument("--mean-wind", type=Path, metavar="CSV",
                   help="the design mean wind the pitch program was biased for (altitude_m, "
                        "wind_m_s); the loads are of each profile less this mean, and "
                        "generated profiles are drawn about it (default: the "
                        "design_wind_m_s column of --trajectory, else calm air)")
    p.add_argument("--out", type=Path, required=True, help="output folder")
    p.add_argument("--schedule", type=Path, help="gain schedule CSV (GainSchedule.to_csv)")
    p.add_argument("--trajectory", type=Path,
                   help="trajectory CSV to fly (e.g. from lvctl optimise-pitch; default: the "
                        "vehicle's [nominal])")
    p.add_argument("--sleeper-autopilot", action="store_true",
                   help="fly Sleeper's (1966) Saturn V gains and 0.239 Hz lag filter instead "
                        "of a --schedule")
    p.add_argument("--no-lag", action="store_true",
                   help="with --sleeper-autopilot: omit Sleeper's lag filter")
    p.add_argument("--filter", type=Path,
                   help="filter file (lvctl-filter TOML, e.g. from lvctl codesign) flown "
                        "with the schedule")
    p.add_argument("--seed", type=SEED, help="seed of generated profiles (default 1)")
    p.add_argument("--sigma-m-s", type=real(lo=0.0, hi=MAX_WIND_M_S),
                   help="generated profiles: sigma (m/s, at most the strongest credible "
                        f"wind, {MAX_WIND_M_S:g}; default 6)")
    p.add_argument("--length-m", type=real(lo=0.0, lo_open=True),
                   help="generated profiles: L (m, default 1500)")
    p.add_argument("--t-start", type=real(),
                   help="start time, s (default: when q first reaches 10 %% of max q)")
    p.add_argument("--t-end", type=real(), help="end time, s (default trajectory end)")
    p.add_argument("--dt", type=real(lo=0.0, lo_open=True), default=0.01, help="simulation step, s")
    p.add_argument("--ramp-s", type=real(lo=0.0),
                   help=f"fade the winds in over this time, left out of the peaks (s; default "
                        f"{_RAMP_S:g}; a value given must be shorter than the window)")
    p.add_argument("--n-modes", type=count(0, MAX_MODES),
                   help=f"bending modes kept (0 to {MAX_MODES}, the vehicle file's limit)")
    p.add_argument("--scheduler", help="Dask scheduler address (default in-process)")
    p.add_argument("--chunk-size", type=count(1, 1_000_000), help="profiles per chunk")
    p.add_argument("--progress", action="store_true", help="show a progress bar")
    p.add_argument("--azimuth-deg", type=real(lo=0.0, hi=360.0),
                   help="launch azimuth (deg clockwise from north) for a --winds folder of "
                        "measured speed/direction or east/north soundings")
    d = p.add_mutually_exclusive_group()
    d.add_argument("--directions-deg", type=_directions, metavar="LIST",
                   help="also fly every profile from these directions (deg, blowing from, "
                        "clockwise from the flight direction; for measured soundings a turn "
                        "of their own): resultant pitch-and-yaw loads, in-process")
    d.add_argument("--all-directions", action="store_true",
                   help="--directions-deg every 15 deg (0 to 345)")
    p.set_defaults(func=run)


def _directions(text: str) -> list[float]:
    parse = real(lo=-360.0, hi=360.0)
    items = text.split(",")
    if any(not x.strip() for x in items):
        raise argparse.ArgumentTypeError(f"{text!r}: an empty item between commas (give "
                                         "directions such as 0,45,90)")
    out = [parse(x) for x in items]
    if not 1 <= len(out) <= 360:
        raise argparse.ArgumentTypeError(f"{text!r}: 1 to 360 comma-separated directions")
    turn = np.mod(out, 360.0)
    for i in range(len(out)):
        for j in range(i + 1, len(out)):
            if min(abs(turn[i] - turn[j]), 360.0 - abs(turn[i] - turn[j])) < 1e-9:
                raise argparse.ArgumentTypeError(
                    f"{out[i]:g} and {out[j]:g} are the same direction (each counts once)")
    return out


def _require_memory(n_prof: int, n: int, args, t0: float, t1: float) -> None:
    """Refuse a run whose winds at every step would not fit in memory (before allocating)."""
    # the wind angle of attack of every profile at every step, and its working copy
    require_memory(2 * 8.0 * n_prof * (n + 1), f"--winds {args.winds} ({n_prof} profiles) x "
                   f"{n + 1} steps (--dt {args.dt:g} s over --t-start {t0:g} to --t-end "
                   f"{t1:g} s)")


def _design_mean(args):
    """The design mean wind ``(altitude_m, wind_m_s, label)`` or ``None`` (calm air)."""
    from lvctl.env.wind.measured import read_profile
    from lvctl.models import read_design_wind

    if args.mean_wind is not None:
        prof = read_profile(args.mean_wind)
        return prof.altitude_m, prof.wind_m_s, f"--mean-wind {args.mean_wind}"
    if args.trajectory is not None:
        got = read_design_wind(args.trajectory)
        if got is not None:
            return got[0], got[1], f"the design_wind_m_s of {args.trajectory}"
    return None


def _winds(args, mean):
    import numpy as np

    from lvctl.env.wind import (
        VonKarmanSpectrum,
        WindProfile,
        example_ensemble,
        generate_ensemble,
        read_ensemble_dir,
    )

    spec = str(args.winds)
    if spec.isdigit() and args.azimuth_deg is not None:
        raise InputError(f"--azimuth-deg is for a --winds folder of measured soundings; "
                         f"--winds {spec} generates in-plane profiles")
    if spec.isdigit():
        n = int(spec)
        if not 1 <= n <= 100_000:
            raise InputError(f"--winds {spec}: need 1 to 100000 generated profiles")
        base = example_ensemble()  # its altitude grid only (0 to 30 km)
        # the ensemble and its FFT work arrays: about 6 doubles a point (wind ensemble's)
        require_memory(6 * 8.0 * n * base.altitude_m.size,
                       f"--winds {n} generated profiles x {base.altitude_m.size} altitudes")
        mean_profile = None if mean is None else WindProfile(
            altitude_m=np.asarray(mean[0]), wind_m_s=np.asarray(mean[1]), label="design mean")
        return generate_ensemble(
            n, spectrum=VonKarmanSpectrum(sigma_m_s=args.sigma_m_s, length_m=args.length_m),
            altitude_m=base.altitude_m, mean=mean_profile, seed=args.seed,
            label=f"SYNTHETIC von Karman ensemble sigma {args.sigma_m_s} m/s, "
                  f"L {args.length_m} m, seed {args.seed}, about "
                  f"{'calm air' if mean is None else mean[2]}")
    path = Path(spec)
    if not path.is_dir():
        raise InputError(f"--winds {spec!r}: neither a number of profiles nor a folder")
    try:
        return read_ensemble_dir(path, azimuth_deg=args.azimuth_deg)
    except InputError as exc:
        if args.azimuth_deg is None and "launch azimuth" in str(exc):
            raise InputError(f"{exc}: give --azimuth-deg") from None
        raise


def _directional_winds(args, ens):
    """The winds of the directional run: the ensemble, or its soundings as vectors."""
    from lvctl.env.wind.measured import read_vector_profile

    if args.azimuth_deg is None:
        return ens
    files = sorted(p for p in Path(str(args.winds)).glob("*.csv") if p.is_file())
    return [read_vector_profile(f).resample(ens.altitude_m) for f in files]


def _diverges(model, what: str) -> bool:
    """Print the divergence check of one load model; ``True`` when it diverges."""
    from lvctl.loads import divergence

    div = divergence(model)
    if div.slices and not div.diverges:
        print(f"lvctl loads: warning: {what}slow growth at {len(div.slices)} slice(s) "
              f"(largest {div.worst[1]:.3g} 1/s); bounded amplification "
              f"{div.amplification:.3g} over the window", file=sys.stderr)
    elif div.diverges:
        t_w, g_w = div.worst
        print(f"lvctl loads: {what}the closed loop is unstable at {len(div.slices)} of "
              f"{div.n_slices} slices (e.g. t = {t_w:.2f} s, growth rate "
              f"{g_w:.3g} 1/s, amplification up to {div.amplification:.3g}): loads would "
              "diverge, nothing written. Check the design "
              "with lvctl stability, or give a --filter / --schedule that stabilises it.",
              file=sys.stderr)
        return True
    return False


def _write_directional(tmp: Path, dres, dpct, labels) -> None:
    """Write the directional tables into the output folder being built."""
    from lvctl.io import write_table

    n_d, n_p, _ = dres.peak_Nm.shape
    deg = np.degrees(dres.directions_rad)
    cols = {"direction_deg": np.repeat(deg, n_p), "profile": np.tile(np.arange(n_p), n_d)}
    for j, (st, _) in enumerate(dres.stations):
        cols[f"M_{st}_Nm"] = dres.peak_Nm[:, :, j].ravel()
        cols[f"t_M_{st}_s"] = dres.t_peak_s[:, :, j].ravel()
        cols[f"M_{st}_pitch_Nm"] = dres.pitch_peak_Nm[:, :, j].ravel()
        cols[f"M_{st}_yaw_Nm"] = dres.yaw_peak_Nm[:, :, j].ravel()
        cols[f"peq_min_{st}_N"] = dres.peq_min_N[:, :, j].ravel()
    write_table(tmp / "directions.csv", cols,
                comment="peak over the flight of the resultant bending moment "
                        "sqrt(M_pitch^2 + M_yaw^2) per direction (blowing from, clockwise "
                        "from the flight direction) and profile; each plane's own peak; "
                        "most compressive P - 4 M / D. Profiles: " + ";".join(labels[:50]))
    pc = {"percentile": np.array(dpct.percentiles)}
    for j, (st, _) in enumerate(dpct.stations):
        pc[f"M_{st}_Nm"] = dpct.moment_Nm[:, j]
        pc[f"peq_{st}_N"] = dpct.peq_N[:, j]
    write_table(tmp / "directional_percentiles.csv", pc,
                comment=f"over {n_p} profiles x {n_d} directions, each flight counted once")
    bd = {"direction_deg": deg}
    for j, (st, _) in enumerate(dpct.stations):
        for k, q in enumerate(dpct.percentiles):
            bd[f"M_{st}_p{q:g}_Nm".replace(".", "p")] = dpct.by_direction_Nm[k, :, j]
    write_table(tmp / "directional_by_direction.csv", bd,
                comment=f"percentiles over the {n_p} profiles at each direction")


def run(args: argparse.Namespace) -> int:
    """Run the loads analysis; return the exit code."""
    from lvctl.autopilot import GainSchedule
    from lvctl.io import atomic_write_dir, write_table
    from lvctl.loads import (
        directional_loads,
        directional_percentiles,
        load_model,
        percentile_loads,
        plane_models,
        simulate_ensemble,
        sleeper_autopilot,
        station_envelope,
    )
    from lvctl.loads.distributed import SchedulerError
    from lvctl.plot.loads import plot_envelope, plot_exceedance

    from lvctl.vehicle import load_vehicle

    output_folder(args.out, "--out")
    vehicle = load_vehicle(args.vehicle)
    if args.trajectory is not None:
        from lvctl.models import read_trajectory, require_powered_flight

        traj = read_trajectory(args.trajectory)
        require_powered_flight(vehicle, traj, args.trajectory)
        if traj.q_Pa is None and args.t_start is None:
            raise InputError(f"{args.trajectory}: no q_Pa column to start the window at 10 % "
                             "of maximum q: add it or give --t-start")
    else:
        traj = vehicle.nominal
    if traj is None:
        raise InputError(f"vehicle {vehicle.name!r} has no [nominal] trajectory to fly: give "
                         "--trajectory (lvctl optimise-pitch writes one)")
    if (args.schedule is None) == (not args.sleeper_autopilot):
        raise InputError("give the gain schedule to fly (--schedule CSV, written by lvctl "
                         "schedule or lvctl codesign) or --sleeper-autopilot (Sleeper's "
                         "Saturn V autopilot), not both and not neither")
    given = [f for f, v in (("--seed", args.seed), ("--sigma-m-s", args.sigma_m_s),
                            ("--length-m", args.length_m)) if v is not None]
    if given and not str(args.winds).isdigit():
        raise InputError(f"{', '.join(given)}: options of generated profiles (--winds N); "
                         f"--winds {args.winds} reads a folder of profiles")
    for k, v in (("seed", 1), ("sigma_m_s", 6.0), ("length_m", 1500.0)):
        if getattr(args, k) is None:
            setattr(args, k, v)
    if args.no_lag and not args.sleeper_autopilot:
        raise InputError("--no-lag leaves out Sleeper's lag filter: it goes with "
                         "--sleeper-autopilot (a --schedule flies the --filter given, or none)")
    if args.schedule is not None:
        if not args.schedule.is_file():
            raise InputError(f"--schedule {args.schedule}: no such file")
        gains = GainSchedule.from_csv(args.schedule)
        filters = None
    else:
        gains, filters = sleeper_autopilot()
        if args.no_lag:
            filters = None
        if args.filter is not None:
            raise InputError("--filter is flown with a --schedule, not with "
                             "--sleeper-autopilot")
    if args.filter is not None:
        from lvctl.design.filter_file import read_filter

        ffile = read_filter(args.filter)
        filters = ffile.filter_set()
        vehicle = ffile.flown_on(vehicle)  # the design's rate-gyro blend, if any
    t_nom = np.asarray(traj.t_s, dtype=float)
    start = None
    if traj.q_Pa is not None:
        q = np.asarray(traj.q_Pa, dtype=float)
        start = float(t_nom[np.argmax(q >= 0.1 * q.max())])
    t0, t1 = time_window(args, float(t_nom[0]), float(t_nom[-1]), start=start,
                         what=f"the trajectory {args.trajectory}" if args.trajectory
                         else f"the nominal trajectory of {vehicle.name}")
    if args.schedule is not None:
        gains.require_covers(t0, t1, args.schedule)
    n = int(np.floor((t1 - t0) / args.dt + 1e-9))
    if n < 1 or n > 10_000_000:
        raise InputError(f"--dt {args.dt:g} s over --t-start {t0:g} to --t-end {t1:g} s gives "
                         f"{n} steps (need 1 to 10000000)")
    mean = _design_mean(args)
    if str(args.winds).isdigit() and 1 <= int(str(args.winds)) <= 100_000:  # before
        _require_memory(int(str(args.winds)), n, args, t0, t1)          # generating them
    try:
        ens = _winds(args, mean)
    except InputError as exc:
        if mean is None:
            raise
        raise InputError(f"{mean[2]}: {exc}") from None
    _require_memory(int(np.atleast_2d(np.asarray(ens.wind_m_s)).shape[0]), n, args, t0, t1)
    if args.ramp_s is None:
        args.ramp_s = _RAMP_S
    elif args.ramp_s >= n * args.dt:
        raise InputError(f"--ramp-s {args.ramp_s:g} s is not shorter than the loads window "
                         f"--t-start {t0:g} to --t-end {t1:g} s ({n * args.dt:g} s): the "
                         "peaks leave the ramp out, so nothing would be measured")
    span = dict(gains=gains, filters=filters, t_span=(t0, t0 + n * args.dt),
                trajectory=traj if args.trajectory is not None else None,
                dt_s=args.dt, n_modes=args.n_modes)
    directions = (list(np.arange(0.0, 360.0, 15.0)) if args.all_directions
                  else args.directions_deg)
    if directions is None:
        model, planes = load_model(vehicle, **span), None
    else:
        planes = plane_models(vehicle, **span)
        model = planes.pitch
    if _diverges(model, "") or (planes is not None and _diverges(planes.yaw, "yaw plane: ")):
        return 1
    aw = model.alpha_w(ens, ramp_s=args.ramp_s,
                       bias=None if mean is None else (mean[0], mean[1]))
    labels = ens.labels or tuple(f"profile_{i}" for i in range(aw.shape[0]))
    try:
        res = simulate_ensemble(model, aw, scheduler=args.scheduler, chunk_size=args.chunk_size,
                                progress=args.progress, labels=labels, settle_s=args.ramp_s)
    except SchedulerError as exc:
        raise InputError(f"--scheduler {exc.address}: {exc.reason}") from None
    pct = percentile_loads(res, (99.0, 99.8))
    env = station_envelope(res)
    if planes is not None:
        if planes.yaw_gains_from == "the pitch gains":
            why = (f"{args.schedule} has no yaw columns a0_yaw, a1_yaw_s, g2_yaw_s2_per_m"
                   if args.schedule is not None else "Sleeper's autopilot, an axisymmetric "
                   "design")
            print(f"lvctl loads: note: the yaw plane flies the pitch gains ({why})",
                  file=sys.stderr)
        dres = directional_loads(
            planes, _directional_winds(args, ens),
            bias=None if mean is None else (mean[0], mean[1]),
            directions_rad=np.radians(directions), ramp_s=args.ramp_s, settle_s=args.ramp_s,
            azimuth_rad=None if args.azimuth_deg is None else np.radians(args.azimuth_deg),
            progress=args.progress, **({} if args.chunk_size is None
                                       else {"chunk_size": args.chunk_size}))
        dpct = directional_percentiles(dres, (99.0, 99.8))
    with atomic_write_dir(args.out) as tmp:
        cols = {"profile": np.arange(res.n_profiles)}
        cols.update({f"peak_{_col(nm)}": res.peak[:, i] for i, nm in enumerate(res.output_names)})
        write_table(tmp / "peaks.csv", cols, comment=f"{vehicle.name}: winds {ens.label}; "
                    f"design mean {'none' if mean is None else mean[2] + ' subtracted'}; "
                    "profiles in the order of the ensemble: " + ";".join(labels[:50]))
        write_table(tmp / "percentiles.csv",
                    {"percentile": np.array(pct.percentiles),
                     **{_col(nm): pct.values[:, i] for i, nm in enumerate(pct.output_names)}})
        write_table(tmp / "envelope.csv", {"station_m": env.x_m, "max_Nm": env.upper,
                                           "min_Nm": env.lower, "peq_min_N": env.peq_min_N},
                    comment="stations: " + ";".join(env.names))
        plot_exceedance({f"M_{s}": res.peak_of(f"M_{s}") for s in env.names},
                        tmp / "exceedance.png", xlabel="peak bending moment, N m",
                        title=f"{vehicle.name}: {res.n_profiles} profiles")
        plot_envelope(env, tmp / "envelope.png", title=vehicle.name)
        if planes is not None:
            _write_directional(tmp, dres, dpct, labels)
    for s in env.names:
        print(f"M_{s}: 99 % {pct.of(f'M_{s}', 99.0):.4g} N m, "
              f"99.8 % {pct.of(f'M_{s}', 99.8):.4g} N m")
    print("design mean wind: " + ("none (a calm-air pitch program: the profiles are flown "
                                  "whole; give --mean-wind for a biased one)" if mean is None
                                  else f"{mean[2]}, subtracted (the program anticipates it)"))
    if planes is not None:
        for j, (st, _) in enumerate(dpct.stations):
            k = int(np.argmax(dpct.by_direction_Nm[-1, :, j]))
            worst = float(np.degrees(dres.directions_rad[k]))
            print(f"resultant M_{st} over {dres.directions_rad.size} direction(s): 99 % "
                  f"{dpct.of(st, 99.0):.4g} N m, 99.8 % {dpct.of(st, 99.8):.4g} N m (worst "
                  f"direction {worst:g} deg)")
    print(f"alpha: 99.8 % {np.degrees(pct.of('alpha', 99.8)):.3f} deg; "
          f"{res.n_profiles} profiles, window {model.t_s[0]:.2f}-{model.t_s[-1]:.2f} s "
          f"-> {args.out}")
    return 0
