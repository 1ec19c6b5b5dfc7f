"""``lvctl wind``: synthetic design profiles, profile splitting, random ensembles.

Examples::

    lvctl wind synth --peak-km 9 --gust --out wind.csv
    lvctl wind synth --method mori --peak-km 9 --azimuth-deg 90 --out mori.csv
    lvctl wind synth --method reversal --peak-km 10.668 --wavelength-m 3048 \
        --max-m-s 30.48 --out r.csv
    lvctl wind split PROFILE.csv --azimuth-deg 90 --out DIR
    lvctl wind ensemble --n 1000 --seed 1 --out DIR
    lvctl wind plot PROFILE.csv --out profile.png --shear-out shear.png
"""

from __future__ import annotations

import argparse
import sys

from lvctl.cli._types import SEED, count, figure_file, real
from lvctl.env.wind.profile import MAX_WIND_M_S
from pathlib import Path

__all__ = ["register", "run"]


def register(subparsers) -> None:
    """Add the ``wind`` sub-command and its actions."""
    p = subparsers.add_parser("wind", help="wind profiles: design profiles, split, ensembles")
    sub = p.add_subparsers(dest="wind_action", metavar="ACTION")

    s = sub.add_parser("synth", help="write a synthetic design wind profile (altitude_m,wind_m_s)")
    s.add_argument("--peak-km", type=real(lo=0.0, hi=100.0), required=True,
                   help="peak altitude, km")
    s.add_argument("--percentile", type=real(lo=0.0, lo_open=True, hi=99.99),
                   help="probability level, percent (envelope and mori; default 95)")
    s.add_argument("--gust", action="store_true", help="superimpose the 1-cosine gust (envelope)")
    s.add_argument("--method", choices=("envelope", "mori", "reversal"), default="envelope",
                   help="MSFC envelope, Mori's synthetic profile, or Baron's shear reversal")
    s.add_argument("--azimuth-deg", type=real(), help="launch azimuth (mori; default 90)")
    s.add_argument("--ensemble", type=Path, help="folder of measured soundings (mori)")
    s.add_argument("--side", choices=("high", "low"), help="mori level side (default high)")
    s.add_argument("--wavelength-m", type=real(lo=0.0, lo_open=True),
                   help="reversal wavelength (default 3048)")
    s.add_argument("--max-m-s", type=real(lo=0.0, hi=200.0),
                   help="reversal peak speed (default 30.48)")
    s.add_argument("--step-m",
                   type=real(lo=0.1), default=25.0, help="output altitude step")
    s.add_argument("--out", type=Path, required=True, help="output CSV")
    s.set_defaults(wind_func="_synth")

    sp = sub.add_parser("split", help="split a profile into filtered and turbulence parts")
    sp.add_argument("profile", type=Path, help="profile CSV")
    sp.add_argument("--azimuth-deg", type=real(), help="launch azimuth (vector files)")
    sp.add_argument("--step-m",
                    type=real(lo=0.1), default=25.0, help="resampling step")
    sp.add_argument("--averaging-m", type=real(lo=0.0, hi=1e5), default=600.0,
                    help="rawinsonde averaging")
    sp.add_argument("--shape", choices=("running-mean", "gaussian"), default="running-mean",
                    help="averaging kernel of the rawinsonde response")
    sp.add_argument("--out", type=Path, required=True, help="output folder")
    sp.set_defaults(wind_func="_split")

    e = sub.add_parser("ensemble", help="generate a seeded random ensemble with a target PSD")
    e.add_argument("--n", type=count(1, 1_000_000), default=1000, help="number of profiles")
    e.add_argument("--seed", type=SEED, default=1, help="seed (same seed, same ensemble)")
    e.add_argument("--sigma-m-s", type=real(lo=0.0, hi=MAX_WIND_M_S), default=2.0,
                   help=f"von Karman sigma (m/s, at most {MAX_WIND_M_S:g})")
    e.add_argument("--length-m",
                   type=real(lo=0.0, lo_open=True), default=500.0, help="von Karman scale L")
    e.add_argument("--shape", choices=("von-karman", "dryden"), default="von-karman",
                   help="turbulence spectrum")
    e.add_argument("--mean", type=Path, help="monthly-mean profile CSV (altitude_m,wind_m_s)")
    e.add_argument("--bottom-km", type=real(lo=-0.5, hi=100.0), default=2.0,
                   help="lowest altitude [km]")
    e.add_argument("--top-km", type=real(lo=0.0, lo_open=True, hi=100.0), default=16.0,
                   help="highest altitude [km]")
    e.add_argument("--step-m",
                   type=real(lo=0.1), default=25.0, help="altitude step [m]")
    e.add_argument("--ascent-speed-m-s", type=real(lo=0.0, lo_open=True),
                   help="also write the PSD in flight-time frequency for this ascent speed")
    e.add_argument("--out", type=Path, required=True, help="output folder")
    e.set_defaults(wind_func="_ensemble")

    mn = sub.add_parser("mean", help="the design mean wind of a folder of soundings (what "
                        "optimise-pitch --wind biases for)")
    mn.add_argument("soundings", type=Path, nargs="?",
                    help="folder of profile CSVs (in-plane, or vector with --azimuth-deg); "
                         "default: lvctl's SYNTHETIC example soundings")
    mn.add_argument("--azimuth-deg", type=real(), default=None,
                    help="launch azimuth, clockwise from north (vector soundings; default 90 "
                         "for the example)")
    mn.add_argument("--step-m", type=real(lo=0.1), default=25.0, help="altitude step")
    mn.add_argument("--out", type=Path, required=True, help="output CSV (altitude_m,wind_m_s)")
    mn.set_defaults(wind_func="_mean")

    pl = sub.add_parser("plot", help="plot a profile and its shear (PNG, PDF or SVG)")
    pl.add_argument("profile", type=Path, help="profile CSV")
    pl.add_argument("--azimuth-deg", type=real(), help="launch azimuth (vector files)")
    pl.add_argument("--out", type=figure_file, required=True, help="figure file (profile)")
    pl.add_argument("--shear-out", type=figure_file, help="figure file (shear)")
    pl.set_defaults(wind_func="_plot")
    p.set_defaults(func=run, wind_parser=p)


def run(args: argparse.Namespace) -> int:
    """Run the chosen ``wind`` action and return the exit code (2: no action given)."""
    func = getattr(args, "wind_func", None)
    if func is None:
        args.wind_parser.print_help(sys.stderr)
        return 2
    from lvctl.cli import _wind_actions  # the wind library, imported only when used

    return getattr(_wind_actions, func)(args)
