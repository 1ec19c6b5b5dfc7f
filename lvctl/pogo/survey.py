"""The POGO survey of a feed configuration: every mode over its flight times.

For each structural mode of a feed (:func:`lvctl.pogo.load_feed`): the Nyquist verdict
and margins, the modal root continued from the structural pole, the unstable roots in
the band and the lumped-pencil damping at ``n_times`` times; the open loop at a few of
them (for plots); the stability map over time and bubble frequency; and the resonant
(Mori eq. 40) and critical bubble frequencies at the observed POGO time.

References
----------
Mori, H. (1999), section 6 and eq. 40.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvctl.errors import InputError
from lvctl.pogo.descriptor import mode_damping, pogo_pencil
from lvctl.pogo.maps import StabilityMap, critical_bubble_frequency, stability_map
from lvctl.pogo.modal_root import modal_root, unstable_roots_in_band
from lvctl.pogo.nyquist import pogo_nyquist
from lvctl.pogo.transfer import mori_open_loop, resonant_bubble_frequency

__all__ = ["ModeSurvey", "PogoSurvey", "pogo_survey"]

_COLUMNS = ("time_s", "modal_freq_hz", "bubble_freq_hz", "band_unstable_roots",
            "modal_damping", "modal_gain_margin", "unstable_poles", "gain_margin",
            "crossover_hz", "damping_lumped", "observed_pogo")
_SUMMARY = ("mode_index", "t_s", "modal_freq_hz", "transit_time_s", "bubble_freq_hz",
            "resonant_bubble_freq_hz", "critical_bubble_freq_hz", "gain_margin_at_critical")


@dataclass(frozen=True)
class ModeSurvey:
    """One mode's survey.

    Attributes
    ----------
    name : str
        Mode name.
    table : dict of str to ndarray
        The columns of ``stability_<mode>.csv`` (``crossover_hz`` -1 where the loop
        never crosses the positive real axis; margins capped at 1e12).
    lines : tuple of str
        Feed lines active at the first time.
    curves : tuple of (str, ndarray, ndarray)
        ``(label, freq_hz, open loop)`` at a few times (for the Nyquist plot).
    stability_map : StabilityMap
        Over time and bubble frequency (0.5-1.5 times the line's).
    """

    name: str
    table: dict
    lines: tuple
    curves: tuple
    stability_map: StabilityMap


@dataclass(frozen=True)
class PogoSurvey:
    """Every mode's survey and the bubble frequencies table (one row per mode)."""

    modes: tuple
    bubble_frequencies: dict


def pogo_survey(feed, *, n_times: int = 9, map_times: int = 7,
                map_bubbles: int = 13) -> PogoSurvey:
    """Survey every mode of ``feed`` (see the module docstring).

    Parameters
    ----------
    feed : lvctl.pogo.FeedSystem
        A loaded feed configuration with its modes.
    n_times : int
        Times per mode for the verdict table.
    map_times, map_bubbles : int
        Grid of the stability map.

    Returns
    -------
    PogoSurvey

    Raises
    ------
    lvctl.InputError
        For a count below 1.
    """
    for name, v in (("n_times", n_times), ("map_times", map_times),
                    ("map_bubbles", map_bubbles)):
        if int(v) != v or v < 1:
            raise InputError(f"{name} = {v!r} must be a whole number >= 1")
    summary = {k: [] for k in _SUMMARY}
    modes = []
    for im, mode in enumerate(feed.modes):
        t = np.linspace(mode.t_s[0], mode.t_s[-1], n_times)
        cols = {k: [] for k in _COLUMNS}
        curves = []
        for k, ti in enumerate(t):
            ms, lines = mode.at(ti), feed.active_lines(mode, ti)
            ny = pogo_nyquist([ms], lines, feed.engine)
            root = modal_root(ms, lines, feed.engine)
            nb = unstable_roots_in_band([ms], lines, feed.engine, 0.75 * ms.freq_hz,
                                        1.25 * ms.freq_hz)
            damp = mode_damping(pogo_pencil([ms], lines, feed.engine))[0].damping
            obs = mode.observed_pogo_s
            for key, v in zip(_COLUMNS, (ti, ms.freq_hz, lines[0].bubble_freq_hz, nb,
                                         root.damping, min(root.gain_margin, 1e12),
                                         ny.unstable_poles, min(ny.gain_margin, 1e12),
                                         ny.crossover_hz,
                                         damp, float(obs is not None and obs[0] <= ti <= obs[1])),
                              strict=True):
                cols[key].append(v)
            if k % max(1, n_times // 4) == 0:
                f = np.linspace(0.7 * ms.freq_hz, 1.3 * ms.freq_hz, 600)
                curves.append((f"t = {ti:.0f} s", f,
                               mori_open_loop(2j * np.pi * f, ms, lines, feed.engine)))
        table = {k: np.asarray(v, dtype=float) for k, v in cols.items()}
        table["crossover_hz"] = np.nan_to_num(table["crossover_hz"], nan=-1.0)
        obs = mode.observed_pogo_s
        tc = float(np.mean(obs)) if obs else float(t[n_times // 2])
        ms, lines = mode.at(tc), feed.active_lines(mode, tc)
        ln = lines[0]
        try:
            fbar = resonant_bubble_frequency(ms.freq_hz, ln.transit_time_s)
        except InputError:
            fbar = float("nan")
        fcrit, gcrit = critical_bubble_frequency(ms, lines, feed.engine, n=60)
        for key, v in zip(_SUMMARY, (im, tc, ms.freq_hz, ln.transit_time_s, ln.bubble_freq_hz,
                                     fbar, fcrit, gcrit), strict=True):
            summary[key].append(v)
        fb = ln.bubble_freq_hz * np.linspace(0.5, 1.5, map_bubbles)
        smap = stability_map(feed, mode.name, np.linspace(mode.t_s[0], mode.t_s[-1], map_times),
                             fb)
        modes.append(ModeSurvey(mode.name, table,
                                tuple(x.name for x in feed.active_lines(mode, t[0])),
                                tuple(curves), smap))
    summ = {k: np.asarray(v, dtype=float) for k, v in summary.items()}
    summ["resonant_bubble_freq_hz"] = np.nan_to_num(summ["resonant_bubble_freq_hz"], nan=-1.0)
    return PogoSurvey(tuple(modes), summ)
