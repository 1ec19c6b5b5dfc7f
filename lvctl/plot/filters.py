"""Plots of bending filters and of the loops they shape across flight.

References
----------
Mori (1999), section 5 (Bode plots in time slices; digital filters, eq. 26).
"""

from __future__ import annotations

import os

import control
import numpy as np
from matplotlib import colormaps, colors
from matplotlib.figure import Figure

from lvctl.stability.filtered import filter_response
from lvctl.design.filter_search import FilterDesign
from lvctl.plot.common import new_figure, save_figure

__all__ = ["filter_bode_figure", "filter_design_figure", "cm_scalar"]


def filter_bode_figure(
    filt: control.TransferFunction,
    *,
    sample_time_s: float | None = None,
    prewarp_hz: float | None = None,
    freq_hz=None,
    path: str | os.PathLike | None = None,
) -> Figure:
    """Bode plot of a continuous filter and, with ``sample_time_s``, of its bilinear digital form.

    Parameters
    ----------
    filt : control.TransferFunction
        Continuous SISO filter.
    sample_time_s : float, optional
        Sampling period of the digital version.
    prewarp_hz : float, optional
        Prewarp frequency of the digital version.
    freq_hz : array_like, optional
        Frequencies (default 0.01 Hz to Nyquist or 50 Hz).
    path : path-like, optional
        Save the figure there (atomically).

    Returns
    -------
    matplotlib.figure.Figure

    References
    ----------
    Mori (1999), eq. 26.
    """
    top = 50.0 if sample_time_s is None else 0.4999 / sample_time_s
    f = np.geomspace(0.01, top, 1000) if freq_hz is None else np.asarray(freq_hz, dtype=float)
    fig, ax = new_figure(2, 1, sharex=True, size_in=(7.0, 6.0))
    hc = filter_response(filt, f)
    ax[0, 0].semilogx(f, 20 * np.log10(np.abs(hc)), label="continuous")
    ax[1, 0].semilogx(f, np.degrees(np.angle(hc)), label="continuous")
    if sample_time_s is not None:
        hd = filter_response(filt, f, sample_time_s=sample_time_s, prewarp_hz=prewarp_hz)
        lab = f"digital, T = {sample_time_s * 1e3:g} ms"
        ax[0, 0].semilogx(f, 20 * np.log10(np.abs(hd)), "--", label=lab)
        ax[1, 0].semilogx(f, np.degrees(np.angle(hd)), "--", label=lab)
        for a in ax[:, 0]:
            a.axvline(1.0 / (8.0 * sample_time_s), color="0.6", lw=0.8, ls=":")
    ax[0, 0].set_ylabel("gain, dB")
    ax[1, 0].set_ylabel("phase, deg")
    ax[1, 0].set_xlabel("frequency, Hz")
    ax[0, 0].legend(loc="best")
    ax[0, 0].set_title(filt.name)
    for a in ax[:, 0]:
        a.grid(True, which="both", alpha=0.3)
    if path is not None:
        save_figure(fig, path)
    return fig


def filter_design_figure(design: FilterDesign, *, path: str | os.PathLike | None = None) -> Figure:
    """Filter Bode plot and loop gains of every slice before and after filtering.

    Parameters
    ----------
    design : FilterDesign
        Result of :func:`lvctl.design.optimise_filter`.
    path : path-like, optional
        Save the figure there (atomically).

    Returns
    -------
    matplotlib.figure.Figure

    References
    ----------
    Mori (1999), section 5; Jang et al. (Ares-I filter design across time slices).
    """
    f = design.freq_hz
    fp = f > 0
    L = design.loop_response[:, fp]
    LF = L * design.filter_resp[None, fp]
    t = design.table["time_s"]
    norm = colors.Normalize(vmin=float(t.min()), vmax=float(max(t.max(), t.min() + 1e-9)))
    cmap = colormaps["viridis"]
    fig, ax = new_figure(3, 1, sharex=True, size_in=(8.0, 9.0))
    h = design.filter_resp[fp]
    ax[0, 0].semilogx(f[fp], 20 * np.log10(np.abs(h)), color="k", label="gain, dB")
    ax2 = ax[0, 0].twinx()
    ax2.semilogx(f[fp], np.degrees(np.angle(h)), color="C3", label="phase, deg")
    ax[0, 0].set_ylabel("filter gain, dB")
    ax[0, 0].set_ylim(-60, max(20.0, float(np.max(20 * np.log10(np.abs(h)))) + 5))
    ax[0, 0].grid(True, which="both", alpha=0.3)
    ax2.set_ylabel("filter phase, deg", color="C3")
    ax[0, 0].set_title("bending filter" + (" (digital)" if design.digital is not None else ""))
    req = design.requirements
    for k in range(L.shape[0]):
        c = cmap(norm(t[k]))
        ax[1, 0].semilogx(f[fp], 20 * np.log10(np.abs(L[k])), color=c, lw=0.6)
        ax[2, 0].semilogx(f[fp], 20 * np.log10(np.abs(LF[k])), color=c, lw=0.6)
    for a, title in ((ax[1, 0], "loop gain, unfiltered"), (ax[2, 0], "loop gain, filtered")):
        a.axhline(0.0, color="k", lw=0.8)
        a.axhline(req.mode_gain_db, color="C3", lw=0.8, ls="--")
        a.set_ylabel("dB")
        a.set_title(title)
        a.set_ylim(-60, 40)
        a.grid(True, which="both", alpha=0.3)
    ax[2, 0].set_xlabel("frequency, Hz")
    sm = colormaps["viridis"]
    fig.colorbar(cm_scalar(sm, norm), ax=[ax[1, 0], ax[2, 0]], label="flight time, s")
    if path is not None:
        save_figure(fig, path)
    return fig


def cm_scalar(cmap, norm):
    """A ScalarMappable for a colour bar (no pyplot)."""
    from matplotlib.cm import ScalarMappable

    sm = ScalarMappable(norm=norm, cmap=cmap)
    sm.set_array([])
    return sm
