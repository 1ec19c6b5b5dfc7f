"""``lvctl pogo VEHICLE --feed FEED.toml --out DIR``: POGO stability tables and plots.

For every axial mode: Nyquist verdict, gain margin and closed-loop damping
(lumped-line pencil) against flight time, a stability map over flight time and
bubble frequency, Mori's resonant bubble frequency (eq. 40) and the critical
bubble frequency of the full model. The modal data come from the feed file's
``[[modes]]`` or, when it has none, from the vehicle's beam model (longitudinal
modes per flight time, :mod:`lvctl.pogo.vehicle_modes`; also written to
``vehicle_modes.csv``). ``VEHICLE`` is a vehicle file or bundled name, loaded
and validated; when the feed file gives the modes and ``VEHICLE`` names neither
a file nor a bundled vehicle, it is only recorded as a label. ``--feed`` may be
omitted for a bundled vehicle with a bundled feed file (``saturn_v_class``,
``h1_class``).

References
----------
.. [1] Mori, H., Control Engineering Practice 7 (1999), section 6.
"""

from __future__ import annotations

import argparse

from lvctl.cli._types import count
from pathlib import Path

import numpy as np

from lvctl.errors import InputError
from lvctl.io.atomic import atomic_write_dir
from lvctl.io.table import write_table

__all__ = ["register", "run"]


def register(subparsers) -> None:
    """Add the ``pogo`` sub-command."""
    p = subparsers.add_parser(
        "pogo", help="POGO stability (Mori 1999 section 6) from a feed-system file",
        description=__doc__.split("\n\n")[0],
    )
    p.add_argument("vehicle", metavar="VEHICLE", help="vehicle file or bundled vehicle name")
    p.add_argument("--feed", metavar="FEED.toml",
                   help="feed-system file (default: the bundled one of a bundled vehicle)")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory")
    p.add_argument("--times", type=count(1, 1000), default=9,
                   help="flight times per mode (default 9)")
    p.add_argument("--map-times", type=count(1, 1000), default=7,
                   help="map flight times (default 7)")
    p.add_argument("--map-bubbles", type=count(2, 1000), default=13,
                   help="map bubble points (default 13)")
    p.add_argument("--no-plots", action="store_true", help="write tables only")
    p.set_defaults(func=run)


def _positive_int(name: str, v: int) -> int:
    if v < 2:
        raise InputError(f"--{name}: must be at least 2 (got {v})")
    return v


def _feed_and_vehicle(args: argparse.Namespace):
    """Load the feed file and the vehicle; fill the modes from the vehicle if needed."""
    from lvctl import examples
    from lvctl.pogo.config import load_feed
    from lvctl.pogo.vehicle_modes import (
        BUNDLED_FEEDS,
        bundled_feed_path,
        feed_with_vehicle_modes,
    )
    from lvctl.vehicle import load_vehicle

    feed_path = args.feed
    if feed_path is None:
        feed_path = bundled_feed_path(args.vehicle)
        if feed_path is None:
            raise InputError(f"--feed: required (no bundled feed file for vehicle "
                             f"{args.vehicle!r}; bundled: {', '.join(BUNDLED_FEEDS)})")
    feed = load_feed(feed_path)
    resolvable = Path(args.vehicle).exists() or args.vehicle in examples.names()
    vehicle = load_vehicle(args.vehicle) if (resolvable or not feed.modes) else None
    source = "feed" if feed.modes else "vehicle"
    if not feed.modes:
        feed = feed_with_vehicle_modes(feed, vehicle)
    return feed, vehicle, str(feed_path), source


def _write_vehicle_modes(path: Path, feed, meta: dict) -> None:
    """Table of the vehicle's modal data (one row per time and mode)."""
    cols = {k: [] for k in ("mode_index", "time_s", "freq_hz", "damping",
                            "generalized_mass_kg", "shape_engine")}
    names = sorted({k for m in feed.modes for k in m.shape_tank})
    for k in names:
        cols[f"shape_tank_{k}"] = []
        cols[f"shape_pump_{k}"] = []
    for i, m in enumerate(feed.modes):
        for j, t in enumerate(m.t_s):
            for key, v in (("mode_index", i), ("time_s", t), ("freq_hz", m.freq_hz[j]),
                           ("damping", m.damping[j]),
                           ("generalized_mass_kg", m.generalized_mass_kg[j]),
                           ("shape_engine", m.shape_engine[j])):
                cols[key].append(v)
            for k in names:
                cols[f"shape_tank_{k}"].append(m.shape_tank[k][j])
                cols[f"shape_pump_{k}"].append(m.shape_pump[k][j])
    write_table(path, cols, meta=dict(meta, modes=",".join(m.name for m in feed.modes),
                                      shapes="normalised to 1 at the engine"),
                comment="lvctl pogo: axial modes of the vehicle's beam (lvctl.modes.axial_modes)")


def run(args: argparse.Namespace) -> int:
    """Run the survey (:func:`lvctl.pogo.survey.pogo_survey`) and write ``DIR``."""
    from lvctl.pogo.survey import pogo_survey

    n_t = _positive_int("times", args.times)
    n_mt = _positive_int("map-times", args.map_times)
    n_mb = _positive_int("map-bubbles", args.map_bubbles)
    feed, vehicle, feed_path, source = _feed_and_vehicle(args)
    base_meta = {"vehicle": args.vehicle, "feed": feed_path, "modes_from": source}
    if vehicle is not None:
        base_meta["vehicle_name"] = vehicle.name
    survey = pogo_survey(feed, n_times=n_t, map_times=n_mt, map_bubbles=n_mb)
    out = Path(args.out)
    with atomic_write_dir(out) as tmp:
        if source == "vehicle":
            _write_vehicle_modes(tmp / "vehicle_modes.csv", feed, base_meta)
            if not args.no_plots:
                from lvctl.plot.pogo import plot_axial_modes, save_figure
                save_figure(plot_axial_modes(feed.modes, title=f"axial modes of {vehicle.name}"),
                            tmp / "vehicle_modes.png")
        for ms in survey.modes:
            meta = dict(base_meta, mode=ms.name)
            write_table(tmp / f"stability_{ms.name}.csv", ms.table, meta=dict(
                meta, lines=",".join(ms.lines),
                band_unstable_roots="unstable roots within +/-25 % of the modal frequency",
                modal_damping="root continued from the structural pole (distributed line)",
                unstable_poles="Nyquist count over the whole axis (includes line harmonics)",
                crossover_hz="-1 where the loop never crosses the positive real axis"),
                comment="lvctl pogo: Nyquist verdict and margins (Mori 1999 section 6)")
            smap = ms.stability_map
            tt, bb = np.meshgrid(smap.t_s, smap.bubble_freq_hz, indexing="ij")
            write_table(tmp / f"map_{ms.name}.csv", {
                "time_s": tt.ravel(), "bubble_freq_hz": bb.ravel(),
                "band_unstable_roots": smap.band_unstable.ravel(),
                "modal_damping": smap.modal_damping.ravel(),
                "unstable_poles": smap.unstable_poles.ravel(),
                "gain_margin": np.minimum(smap.gain_margin.ravel(), 1e12),
            }, meta=dict(meta, line=smap.line), comment="lvctl pogo: stability map")
            if not args.no_plots:
                from lvctl.plot.pogo import plot_nyquist, plot_stability_map, save_figure
                curves = [(label, ol) for label, _, ol in ms.curves]
                save_figure(plot_nyquist(curves, title=f"OL(j omega), mode {ms.name}"),
                            tmp / f"nyquist_{ms.name}.png")
                save_figure(plot_stability_map(smap), tmp / f"map_{ms.name}.png")
        write_table(tmp / "bubble_frequencies.csv", survey.bubble_frequencies, meta=dict(
            base_meta, modes=",".join(m.name for m in feed.modes),
            resonant_bubble_freq_hz="Mori eq. 40 (-1: tan <= 0)"),
            comment="lvctl pogo: resonant (eq. 40) and critical bubble frequencies")
    shown = getattr(args, "shown_out", None) or out  # the demo's folder, not its temporary
    print(f"lvctl pogo: {len(feed.modes)} mode(s) from the {source} analysed, results in "
          f"{shown}")
    return 0
