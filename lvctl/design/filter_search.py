"""Bending-filter optimisation across flight: many frozen-time loops, one filter.

Given SISO loops broken at the actuator command (``1 + L = 0``), one per time
slice and dispersion, each with its rigid-body band and bending-mode windows,
choose the parameters of a filter template so that the worst normalised
requirement slack (:mod:`lvctl.signoff.requirements`) over every loop is as
large as possible, up to ``margin_target``, and, among filters reaching it, the
phase lag of the filter at the rigid-body crossover is least:

    J(p) = -min(worst_slack(p), margin_target) + lag_weight * max_lag_deg(p) / 90

The loops' responses are computed once on a frequency grid with the batched
engine :func:`lvctl.stability.freqresp.freqresp_systems`; each candidate filter
then costs one polynomial evaluation on the grid and a vectorised margin
evaluation. The optimiser is :func:`scipy.optimize.differential_evolution`
(the objective is non-smooth: minima over crossings, windows and loops).
Discrete loops (all at one ``dt``) are filtered by the bilinear digital filter,
so the design includes the frequency warping.

References
----------
Jang et al., Ares-I bending filter design (optimisation over time slices and
dispersions); Mori (1999), section 5 and eq. 26.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import control
import numpy as np
import scipy.optimize

from lvctl.core.options import resolve_options
from lvctl.design.options import WindowSearchOptions
from lvctl.errors import InputError
from lvctl.filters.digital import bilinear, realise
from lvctl.stability.filtered import closed_loop_stable, filter_response
from lvctl.signoff.requirements import LoopMargins, MarginEvaluator, ModeWindow, Requirements
from lvctl.stability.freqresp import freqresp_systems
from lvctl.filters.prototypes import cascade, lead_lag, low_pass_1, low_pass_2, notch

__all__ = [
    "FrozenLoop",
    "FilterParam",
    "FilterTemplate",
    "low_pass_notch_template",
    "FilterDesign",
    "optimise_filter",
]


@dataclass(frozen=True)
class FrozenLoop:
    """One frozen-time loop broken at the actuator command.

    Attributes
    ----------
    loop : control.StateSpace
        SISO, ``1 + L = 0`` convention (continuous, or discrete at the control period).
    t_s : float
        Flight time of the slice.
    dispersion : str
        Label of the dispersion case.
    rigid_band_hz : tuple of float
        Band in which rigid-body crossovers are sought.
    modes : tuple of ModeWindow
        Flexible-mode windows of this loop (same names and order for every loop).
    """

    loop: control.StateSpace
    t_s: float
    dispersion: str
    rigid_band_hz: tuple[float, float]
    modes: tuple[ModeWindow, ...]


@dataclass(frozen=True)
class FilterParam:
    """One tunable filter parameter with bounds (searched in log scale if ``log``).

    Attributes
    ----------
    name : str
    lo, hi : float
    log : bool
    """

    name: str
    lo: float
    hi: float
    log: bool = True

    def __post_init__(self):
        if not (self.lo < self.hi) or (self.log and self.lo <= 0):
            raise InputError(
                f"FilterParam {self.name!r}: bad bounds lo={self.lo!r}, hi={self.hi!r}"
            )


@dataclass(frozen=True)
class FilterTemplate:
    """A parametric filter: ``build(**params) -> control.TransferFunction``.

    Attributes
    ----------
    params : tuple of FilterParam
    build : callable
        Continuous SISO filter from keyword parameters.
    name : str
    sections : callable, optional
        ``sections(params) -> tuple of lvctl.design.filter_file.FilterSection``: the same
        cascade as filter-file sections (for writing the designed filter).
    """

    params: tuple[FilterParam, ...]
    build: Callable[..., control.TransferFunction]
    name: str = "filter"
    sections: Callable[[dict], tuple] | None = None

    @classmethod
    def from_sections(cls, params, sections: Callable[[dict], tuple], *,
                      name: str) -> FilterTemplate:
        """A template whose filter is the cascade of ``sections(params)`` (file sections).

        Parameters
        ----------
        params : sequence of FilterParam
        sections : callable
            ``sections(params) -> tuple of lvctl.design.filter_file.FilterSection``.
        name : str

        Returns
        -------
        FilterTemplate
            ``build`` and ``sections`` describe the same filter by construction.
        """
        def build(**p) -> control.TransferFunction:

            return cascade(*(sec.build() for sec in sections(p)), name="bending_filter")

        return cls(params=tuple(params), build=build, name=name, sections=sections)

    def to_params(self, u: np.ndarray) -> dict[str, float]:
        """Map search coordinates (log10 where ``log``) to parameter values."""
        return {p.name: float(10**x if p.log else x) for p, x in zip(self.params, u, strict=True)}

    def bounds(self) -> list[tuple[float, float]]:
        """Search bounds (log10 where ``log``)."""
        return [(np.log10(p.lo), np.log10(p.hi)) if p.log else (p.lo, p.hi) for p in self.params]


def low_pass_notch_template(
    *,
    low_pass_hz: tuple[float, float] = (0.8, 8.0),
    damping: tuple[float, float] = (0.2, 1.0),
    notch_hz: Sequence[tuple[float, float]] = (),
    depth_db: tuple[float, float] = (-30.0, -3.0),
    width_hz: tuple[float, float] = (0.1, 3.0),
    lead_deg: tuple[float, float] | None = None,
    lead_hz: tuple[float, float] = (0.1, 1.0),
    lag_hz: tuple[float, float] | None = None,
) -> FilterTemplate:
    """Second-order low-pass, optional notches, lead/lag and first-order lag sections.

    Parameters
    ----------
    low_pass_hz, damping : tuple of float
        Bounds of the low-pass natural frequency (Hz) and damping ratio.
    notch_hz : sequence of tuple of float
        Frequency bounds of each notch (one notch per entry).
    depth_db, width_hz : tuple of float
        Bounds of every notch's depth (dB, negative) and half-depth width (Hz).
    lead_deg : tuple of float, optional
        Bounds of the lead (+) / lag (-) section's extreme phase; None: no section.
    lead_hz : tuple of float
        Bounds of the lead section's centre frequency.
    lag_hz : tuple of float, optional
        Bounds of the break frequency of a first-order lag ``1/(1 + s/w)`` (Sleeper's
        forward-loop filter, 0.239 Hz); None: no such section.

    Returns
    -------
    FilterTemplate

    References
    ----------
    Mori (1999), section 5 (lead, lag and low-pass shaping of the flexible modes);
    Sleeper (1966) (0.239 Hz lag filter).
    """
    params = [FilterParam("low_pass_hz", *low_pass_hz), FilterParam("damping", *damping)]
    for i, b in enumerate(notch_hz):
        params += [FilterParam(f"notch{i + 1}_hz", *b),
                   FilterParam(f"notch{i + 1}_depth_db", *depth_db, log=False),
                   FilterParam(f"notch{i + 1}_width_hz", *width_hz)]
    if lead_deg is not None:
        params += [FilterParam("lead_deg", *lead_deg, log=False), FilterParam("lead_hz", *lead_hz)]
    if lag_hz is not None:
        params += [FilterParam("lag_hz", *lag_hz)]
    n_notch = len(notch_hz)

    def build(**p) -> control.TransferFunction:
        parts = [low_pass_2(freq_hz=p["low_pass_hz"], damping=p["damping"])]
        for i in range(n_notch):
            parts.append(notch(freq_hz=p[f"notch{i + 1}_hz"], depth_db=p[f"notch{i + 1}_depth_db"],
                               width_hz=p[f"notch{i + 1}_width_hz"]))
        if lead_deg is not None and abs(p["lead_deg"]) > 1e-3:
            parts.append(lead_lag(max_phase_deg=p["lead_deg"], at_hz=p["lead_hz"]))
        if lag_hz is not None:
            parts.append(low_pass_1(corner_hz=p["lag_hz"]))
        return cascade(*parts, name="bending_filter")

    return FilterTemplate(params=tuple(params), build=build, name="low_pass_notch")


@dataclass(frozen=True)
class FilterDesign:
    """Result of :func:`optimise_filter`.

    Attributes
    ----------
    params : dict
        Optimal parameter values.
    filter : control.TransferFunction
        Continuous filter.
    digital : control.TransferFunction or None
        Bilinear digital filter at the loops' ``dt`` (None for continuous loops).
    table : dict of str to ndarray
        Per loop: ``time_s``, ``dispersion`` (index into ``dispersions``),
        ``gm_db``, ``pm_deg``, ``crossover_hz``, ``filter_lag_deg``, per mode
        ``<mode>_peak_db`` and ``<mode>_phase_deg``, ``other_peak_db``, ``worst_slack``,
        ``closed_loop_stable`` (1/0, from eigenvalues), ``unfiltered_worst_slack``.
    dispersions : tuple of str
    margins, unfiltered : LoopMargins
        Filtered and unfiltered margins on the grid.
    freq_hz : ndarray
        Grid.
    loop_response, filter_resp : ndarray
        Unfiltered loop responses (n_loops, n_freq) and filter response (n_freq,).
    worst_slack : float
        Minimum over loops and requirements (>= 0: all met on the grid).
    meets : bool
        ``worst_slack >= 0`` and every closed loop stable.
    n_evaluations : int
    requirements : Requirements
    """

    params: dict
    filter: control.TransferFunction
    digital: control.TransferFunction | None
    table: dict
    dispersions: tuple
    margins: LoopMargins
    unfiltered: LoopMargins
    freq_hz: np.ndarray
    loop_response: np.ndarray = field(repr=False)
    filter_resp: np.ndarray = field(repr=False)
    worst_slack: float
    meets: bool
    n_evaluations: int
    requirements: Requirements


def _grid(loops: Sequence[FrozenLoop], dt: float | None, n_freq: int) -> np.ndarray:
    """Half the points over the rigid bands, half from there to Nyquist (or 3x the windows)."""
    lo = min(fl.rigid_band_hz[0] for fl in loops)
    r_hi = max(fl.rigid_band_hz[1] for fl in loops)
    w_hi = max(m.hi_hz for fl in loops for m in fl.modes)
    f_top = 3.0 * w_hi if dt is None else 0.4999 / dt
    f_lo = max(lo, 1e-3)
    n1 = max(n_freq // 2, 10)
    grid = np.unique(np.concatenate([np.geomspace(f_lo, r_hi, n1),
                                     np.geomspace(r_hi, f_top, n_freq - n1 + 1)]))
    return np.concatenate([[0.0], grid]) if lo <= 0 else grid


def _mode_peaks(systems, mlo, mhi, n_fine):
    """Frequency and response of each loop's largest gain in each mode window (fine grid)."""
    S, nm = mlo.shape
    fpk = np.empty((S, nm))
    Lpk = np.empty((S, nm), dtype=complex)
    rows = np.arange(S)
    for j in range(nm):
        ff = np.geomspace(mlo[:, j].min(), mhi[:, j].max(), int(n_fine))
        Lf = freqresp_systems(systems, ff)[:, :, 0, 0]
        win = (ff[None, :] >= mlo[:, j : j + 1]) & (ff[None, :] <= mhi[:, j : j + 1])
        k = np.argmax(np.where(win, np.abs(Lf), -np.inf), axis=1)
        fpk[:, j], Lpk[:, j] = ff[k], Lf[rows, k]
    return fpk, Lpk


def _check(loops: Sequence[FrozenLoop]) -> float | None:
    if not loops:
        raise InputError("optimise_filter: no loops given")
    names = tuple(m.name for m in loops[0].modes)
    dts = set()
    for i, fl in enumerate(loops):
        if not isinstance(fl.loop, control.StateSpace) or not fl.loop.issiso():
            raise InputError(f"loop {i} (t_s={fl.t_s}): must be a SISO control.StateSpace")
        if tuple(m.name for m in fl.modes) != names:
            raise InputError(f"loop {i} (t_s={fl.t_s}): modes {[m.name for m in fl.modes]} differ "
                             f"from loop 0's {list(names)}")
        dts.add(fl.loop.dt)
    if len(dts) != 1:
        raise InputError(f"optimise_filter: loops have different dt {sorted(map(str, dts))}")
    dt = dts.pop()
    return None if dt in (0, None) else float(dt)


def optimise_filter(loops: Sequence[FrozenLoop], template: FilterTemplate, *,
                    options: WindowSearchOptions | None = None, **changes) -> FilterDesign:
    """Choose filter parameters that meet the requirements on every loop.

    Parameters
    ----------
    loops : sequence of FrozenLoop
        Time slices times dispersions.
    template : FilterTemplate
        Parametric filter and bounds.
    options : WindowSearchOptions, optional
        Requirements, objective, grids and search budget.
    **changes
        Fields of :class:`WindowSearchOptions` overriding ``options``.

    Returns
    -------
    FilterDesign

    References
    ----------
    Jang et al. (Ares-I bending filter optimisation); Mori (1999), section 5, eq. 26.
    """
    o = resolve_options(WindowSearchOptions, options, changes, where="optimise_filter")
    requirements, margin_target, lag_weight = o.requirements, o.margin_target, o.lag_weight
    prewarp_hz, n_freq, n_fine = o.prewarp_hz, o.n_freq, o.n_fine
    maxiter, popsize, seed = o.maxiter, o.popsize, o.seed
    loops = list(loops)
    dt = _check(loops)
    f = _grid(loops, dt, int(n_freq))
    S = len(loops)
    modes = loops[0].modes
    L = freqresp_systems([fl.loop for fl in loops], f)[:, :, 0, 0]
    band = np.array([fl.rigid_band_hz for fl in loops], dtype=float)
    mlo = np.array([[m.lo_hz for m in fl.modes] for fl in loops], dtype=float).reshape(S, -1)
    mhi = np.array([[m.hi_hz for m in fl.modes] for fl in loops], dtype=float).reshape(S, -1)
    ev = MarginEvaluator(f, rigid_band_hz=band, modes=modes, mode_lo_hz=mlo, mode_hi_hz=mhi,
                         requirements=requirements)
    with np.errstate(divide="ignore"):
        gL, pL = np.log(np.abs(L)), np.degrees(np.angle(L))
    fpk, Lpk = _mode_peaks([fl.loop for fl in loops], mlo, mhi, n_fine)
    with np.errstate(divide="ignore"):
        gpk, ppk = np.log(np.abs(Lpk)), np.degrees(np.angle(Lpk))
    unf = ev(gL, pL, gpk, ppk)
    xo0 = np.where(np.isnan(unf.crossover_hz), np.nanmedian(unf.crossover_hz), unf.crossover_hz)
    n_eval = 0

    def margins_with(filt):
        H = filter_response(filt, f, sample_time_s=dt, prewarp_hz=prewarp_hz)
        Hp = filter_response(filt, fpk.ravel(), sample_time_s=dt,
                             prewarp_hz=prewarp_hz).reshape(fpk.shape)
        with np.errstate(divide="ignore"):
            return ev(gL + np.log(np.abs(H))[None, :], pL + np.degrees(np.angle(H))[None, :],
                      gpk + np.log(np.abs(Hp)), ppk + np.degrees(np.angle(Hp))), H

    def objective(u):
        nonlocal n_eval
        n_eval += 1
        try:
            filt = template.build(**template.to_params(u))
            lm, _ = margins_with(filt)
            Hx = filter_response(filt, xo0, sample_time_s=dt, prewarp_hz=prewarp_hz)
        except InputError:
            return 10.0
        worst = float(lm.worst.min())
        lag = float(np.max(-np.degrees(np.angle(Hx))))
        return -min(worst, margin_target) + lag_weight * lag / 90.0

    res = scipy.optimize.differential_evolution(
        objective, template.bounds(), maxiter=int(maxiter), popsize=int(popsize), seed=seed,
        tol=1e-8, polish=False, init="sobol",
    )
    params = template.to_params(res.x)
    filt = template.build(**params)
    digital = None if dt is None else bilinear(filt, dt, prewarp_hz=prewarp_hz)
    lm, H = margins_with(filt)
    xo = np.where(np.isnan(lm.crossover_hz), xo0, lm.crossover_hz)
    lag = -np.degrees(np.angle(filter_response(filt, xo, sample_time_s=dt, prewarp_hz=prewarp_hz)))
    f_ss = control.ss(filt) if digital is None else realise(digital)
    stable = np.array([closed_loop_stable(fl.loop, f_ss)[0] for fl in loops])
    disp = tuple(dict.fromkeys(fl.dispersion for fl in loops))
    table = {
        "time_s": np.array([fl.t_s for fl in loops], dtype=float),
        "dispersion": np.array([disp.index(fl.dispersion) for fl in loops], dtype=float),
        "gm_db": lm.gm_db, "pm_deg": lm.pm_deg, "crossover_hz": lm.crossover_hz,
        "filter_lag_deg": lag,
    }
    for j, name in enumerate(lm.mode_names):
        table[f"{name}_peak_db"] = lm.mode_peak_db[:, j]
        table[f"{name}_phase_deg"] = lm.mode_phase_deg[:, j]
    table["other_peak_db"] = lm.other_peak_db
    table["worst_slack"] = lm.worst
    table["closed_loop_stable"] = stable.astype(float)
    table["unfiltered_worst_slack"] = unf.worst
    worst = float(lm.worst.min())
    return FilterDesign(
        params=params, filter=filt, digital=digital, table=table, dispersions=disp, margins=lm,
        unfiltered=unf, freq_hz=f, loop_response=L, filter_resp=H, worst_slack=worst,
        meets=bool(worst >= 0 and stable.all()), n_evaluations=n_eval, requirements=requirements,
    )
