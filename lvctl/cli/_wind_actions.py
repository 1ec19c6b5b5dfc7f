"""The actions of ``lvctl wind`` (see :mod:`lvctl.cli.cmd_wind`)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lvctl.env.wind.ensemble import (
    check_normality,
    check_stationarity,
    generate_ensemble,
    write_ensemble,
)
from lvctl.env.wind.envelope import envelope_profile, shear_reversal
from lvctl.env.wind.example import example_ensemble, make_example_ensemble
from lvctl.env.wind.measured import (
    read_ensemble_dir,
    read_profile,
    read_vector_profile,
    write_profile,
)
from lvctl.env.wind.mori import band_statistics, mori_profile
from lvctl.env.wind.profile import uniform_grid
from lvctl.env.wind.spectrum import VonKarmanSpectrum
from lvctl.env.wind.split import RawinsondeResponse, split_profile
from lvctl.cli._types import output_folder
from lvctl.core.limits import require_memory
from lvctl.errors import InputError
from lvctl.io.atomic import atomic_outputs, atomic_write_dir
from lvctl.io.table import write_table

__all__: list[str] = []



#: The ``wind synth`` options of each method (any other given is refused by name) and
#: their defaults.
_SYNTH_OPTIONS = {"envelope": ("percentile", "gust"),
                  "mori": ("percentile", "azimuth_deg", "ensemble", "side"),
                  "reversal": ("wavelength_m", "max_m_s")}
_SYNTH_DEFAULTS = {"percentile": 95.0, "azimuth_deg": 90.0, "side": "high",
                   "wavelength_m": 3048.0, "max_m_s": 30.48}


def _synth(args) -> int:
    given = [k for k in ("percentile", "gust", "azimuth_deg", "ensemble", "side",
                         "wavelength_m", "max_m_s") if getattr(args, k) not in (None, False)]
    unused = [k for k in given if k not in _SYNTH_OPTIONS[args.method]]
    if unused:
        own = ", ".join("--" + k.replace("_", "-") for k in _SYNTH_OPTIONS[args.method])
        raise InputError(f"--{unused[0].replace('_', '-')}: not an option of --method "
                         f"{args.method} (its options: {own})")
    for k, v in _SYNTH_DEFAULTS.items():
        if getattr(args, k) is None:
            setattr(args, k, v)
    hp = args.peak_km * 1000.0
    if args.method == "envelope":
        prof = envelope_profile(hp, percentile=args.percentile, gust=args.gust, step_m=args.step_m)
    elif args.method == "mori":
        if args.ensemble is not None:
            ens = _vector_dir(args.ensemble)
        else:
            ens = make_example_ensemble(400)
        h = ens[0].altitude_m
        U = np.vstack([p.east_m_s for p in ens])
        V = np.vstack([p.north_m_s for p in ens])
        label = str(args.ensemble) if args.ensemble else "SYNTHETIC lvctl example model (400)"
        st = band_statistics(h, U, V, azimuth_deg=args.azimuth_deg, label=label)
        prof = mori_profile(st, peak_altitude_m=hp, probability=args.percentile / 100.0,
                            side=args.side)
    else:
        lo, hi = hp - args.wavelength_m, hp + args.wavelength_m
        prof = shear_reversal(uniform_grid(max(lo, 0.0), hi, args.step_m), peak_altitude_m=hp,
                              wavelength_m=args.wavelength_m, max_speed_m_s=args.max_m_s)
    write_profile(args.out, prof)
    i = int(np.argmax(np.abs(prof.wind_m_s)))
    print(f"{args.out}: {prof.label}; |wind| max {abs(prof.wind_m_s[i]):.2f} m/s at "
          f"{prof.altitude_m[i] / 1000:.3f} km")
    return 0


def _vector_dir(folder: Path):
    files = sorted(Path(folder).glob("*.csv"))
    if not files:
        raise InputError(f"{folder}: no .csv soundings")
    profs = [read_vector_profile(f) for f in files]
    lo = max(p.altitude_m[0] for p in profs)
    hi = min(p.altitude_m[-1] for p in profs)
    grid = uniform_grid(lo, hi, 25.0)
    return [p.resample(grid) for p in profs]


def _split(args) -> int:
    output_folder(args.out, "--out")
    prof = read_profile(args.profile, azimuth_deg=args.azimuth_deg)
    h0, h1 = float(prof.altitude_m[0]), float(prof.altitude_m[-1])
    n = int(np.floor((h1 - h0) / args.step_m + 1e-9)) + 1
    if n < 3:
        raise InputError(f"{args.profile}: altitudes {h0:g}-{h1:g} m at --step-m "
                         f"{args.step_m:g} give {n} point(s); the split needs at least 3 "
                         f"(a longer profile, or --step-m at most {(h1 - h0) / 2:g})")
    prof = prof.resample(step_m=args.step_m)
    res = split_profile(prof, response=RawinsondeResponse(args.averaging_m, args.shape))
    with atomic_write_dir(args.out) as tmp:
        write_profile(tmp / "unfiltered.csv", res.unfiltered)
        write_profile(tmp / "filtered.csv", res.filtered)
        write_profile(tmp / "turbulence.csv", res.turbulence)
    t = res.turbulence.wind_m_s
    print(f"{args.out}: unfiltered/filtered/turbulence.csv; turbulence rms {t.std():.3f} m/s")
    return 0


def _mean(args) -> int:
    """The in-plane mean of a folder of soundings (or of the example), written as a profile."""
    if args.soundings is None:
        ens = example_ensemble(azimuth_deg=90.0 if args.azimuth_deg is None else
                               args.azimuth_deg, step_m=args.step_m)
        what = "lvctl's SYNTHETIC example soundings (invented statistics, not climatology)"
    else:
        ens = read_ensemble_dir(args.soundings, azimuth_deg=args.azimuth_deg,
                                step_m=args.step_m)
        what = f"the soundings in {args.soundings}"
    mean = ens.mean()
    write_profile(args.out, mean)
    h0 = float(mean.altitude_m[0])
    print(f"{args.out}: the mean of {ens.n_profiles} profiles of {what}, "
          f"{h0:g}-{float(mean.altitude_m[-1]):g} m"
          + (f"; below {h0:g} m optimise-pitch holds its first value, "
             f"{float(mean.wind_m_s[0]):.3g} m/s, down to the pad" if h0 > 0 else ""))
    return 0


def _ensemble(args) -> int:
    if args.n < 1:
        raise InputError(f"--n must be >= 1, got {args.n}")
    output_folder(args.out, "--out")
    n_alt = (args.top_km - args.bottom_km) * 1000.0 / args.step_m + 1
    if args.top_km > args.bottom_km and n_alt < 2:
        raise InputError(f"--step-m {args.step_m:g}: longer than the band --bottom-km "
                         f"{args.bottom_km:g} to --top-km {args.top_km:g}; an ensemble needs "
                         "at least 2 altitudes")
    # the ensemble, its FFT work arrays and the CSV text: about 6 doubles a point
    require_memory(6 * 8.0 * args.n * max(n_alt, 1.0),
                   f"--n {args.n} profiles x {n_alt:.0f} altitudes (--bottom-km "
                   f"{args.bottom_km:g} to --top-km {args.top_km:g} at --step-m {args.step_m:g})")
    h = uniform_grid(args.bottom_km * 1000.0, args.top_km * 1000.0, args.step_m)
    spec = VonKarmanSpectrum(args.sigma_m_s, args.length_m, args.shape)
    mean = read_profile(args.mean) if args.mean is not None else None
    ens = generate_ensemble(args.n, spectrum=spec, altitude_m=h, mean=mean, seed=args.seed,
                            label=f"SYNTHETIC random ensemble ({args.shape}, seed {args.seed})")
    est = ens.psd(remove_mean=True)
    meta = {"sigma_m_s": args.sigma_m_s, "length_m": args.length_m, "shape": args.shape}
    cols = {"k_cyc_m": est.k_cyc_m, "psd_m3_s2": est.psd, "target_m3_s2": spec(est.k_cyc_m)}
    if args.ascent_speed_m_s is not None:
        f, sf = est.in_flight_frequency(args.ascent_speed_m_s)
        cols.update(freq_hz=f, psd_m2_s=sf, target_m2_s=spec(est.k_cyc_m) / args.ascent_speed_m_s)
        meta["ascent_speed_m_s"] = args.ascent_speed_m_s
    with atomic_write_dir(args.out) as tmp:
        write_ensemble(tmp / "ensemble.csv", ens)
        write_profile(tmp / "mean.csv", ens.mean())
        write_table(tmp / "psd.csv", cols, meta=meta,
                    comment="ensemble PSD (Hann, linear detrend) about the ensemble mean")
    msg = f"{args.out}: {ens.n_profiles} profiles x {h.size} altitudes"
    if ens.n_profiles >= 20:
        nc, sc = check_normality(ens), check_stationarity(ens)
        msg += (f"; normality rejected at {nc.fraction_rejected:.1%} of altitudes (alpha 5%), "
                f"stationarity Bartlett p = {sc.bartlett_p:.3f}")
    print(msg)
    return 0


def _plot(args) -> int:
    from lvctl.plot.wind import plot_profiles, plot_shear

    prof = read_profile(args.profile, azimuth_deg=args.azimuth_deg)
    with atomic_outputs() as outs:  # both figures or neither; one name asked twice refused
        plot_profiles(prof, title=str(args.profile.name), path=outs.path(args.out))
        if args.shear_out is not None:
            plot_shear(prof, title=str(args.profile.name), path=outs.path(args.shear_out))
    print(f"{args.out}: profile plot")
    return 0
