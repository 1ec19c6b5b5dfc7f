"""Options of the design searches: :func:`codesign` and :func:`design_bending_filter`.

Each function takes its options object and, for convenience, any field as a keyword
overriding it (:func:`lvctl.core.options.resolve_options`). The defaults are named
here only.

References
----------
Mori (1999), section 5 (25 ms digital autopilot); Jang et al. (Ares-I bending-filter
optimisation over slices and dispersions).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from lvctl.core.options import require_int, require_real
from lvctl.errors import InputError
from lvctl.signoff.dispersions import DEFAULT_DISPERSIONS
from lvctl.signoff.requirements import Requirements

__all__ = ["CodesignOptions", "FilterDesignOptions", "WindowSearchOptions"]

_LAWS = ("attitude", "drift-minimum", "load-relief")


def _check_search(where: str, opts) -> None:
    """Differential-evolution budget and requirements, shared by every search's options."""
    for name in ("maxiter", "popsize"):
        require_int(where, name, getattr(opts, name), 1)
    require_int(where, "seed", opts.seed)
    if not isinstance(opts.requirements, Requirements):
        raise InputError(f"{where}: requirements={opts.requirements!r} is not a "
                         "lvctl.signoff.Requirements")


@dataclass(frozen=True)
class CodesignOptions:
    """Options of :func:`lvctl.design.codesign` (all keyword, all optional).

    Attributes
    ----------
    law : {"drift-minimum", "attitude", "load-relief"}
        Control law of :func:`lvctl.autopilot.design_gains`.
    accelerometer_station_m : float, optional
        Default: the vehicle's accelerometer for the laws that use one.
    dispersions : sequence of Dispersion, optional
        Default :data:`~lvctl.signoff.DEFAULT_DISPERSIONS`.
    channel_filters : dict, optional
        Fixed per-measurement filters (the accelerometer's is replaced when the space
        searches its corner).
    sample_time_s : float
        Control period.
    requirements : lvctl.signoff.Requirements
        What "met" means (the sign-off's rule).
    margin_target, lag_weight : float
        Objective ``-min(worst slack, target) + lag_weight * lag(0.15 Hz) / 90``.
    n_freq : int
        Log grid points (:func:`lvctl.design.search.search_grid_hz`).
    maxiter, popsize, seed : int
        Differential evolution.
    x0 : sequence of float, optional
        A starting point (schedule coordinates then template coordinates) placed in
        the initial population with a cloud around it.
    polish_evaluations : int
        Then a Nelder-Mead search from the best point with this many evaluations
        (0: none).
    design_slices : int, optional
        Search on this many of the slices (evenly picked), every dispersion; default
        all.
    refine_rounds, add_per_round : int
        Outer approximation: after the search, evaluate every slice, add up to
        ``add_per_round`` loops worse than the design grid's worst, polish again;
        repeat up to ``refine_rounds`` times. The result is scored on every slice.
    progress : bool
        Print the best objective after each generation (to stderr), with the time
        taken and an estimate of the time left.
    time_budget_s : float, optional
        Stop the search (after the generation running, before polishing) once this
        much wall time has passed; the result is the best point so far and says so
        (``CodesignResult.stopped``).
    workers : int
        Processes scoring each generation (:mod:`lvctl.design.codesign_pool`): 1
        in-process (default), -1 every core. The design is the same for any count.
    """

    law: str = "drift-minimum"
    accelerometer_station_m: float | None = None
    dispersions: Sequence | None = None
    channel_filters: dict | None = None
    sample_time_s: float = 0.025
    requirements: Requirements = field(default_factory=Requirements)
    margin_target: float = 0.2
    lag_weight: float = 0.02
    n_freq: int = 1200
    maxiter: int = 60
    popsize: int = 10
    seed: int = 0
    x0: Sequence[float] | None = None
    polish_evaluations: int = 0
    design_slices: int | None = None
    refine_rounds: int = 0
    add_per_round: int = 6
    progress: bool = False
    time_budget_s: float | None = None
    workers: int = 1

    def __post_init__(self):
        if self.time_budget_s is not None:
            require_real("codesign", "time_budget_s", self.time_budget_s, lo=0.0, strict=True)
        if isinstance(self.workers, bool) or not isinstance(self.workers, int) or not (
                self.workers == -1 or 1 <= self.workers <= 1024):
            raise InputError(f"codesign: workers={self.workers!r} must be -1 (every core) or "
                             "1 to 1024")
        if self.requirements is None:
            object.__setattr__(self, "requirements", Requirements())
        if self.dispersions is None:
            object.__setattr__(self, "dispersions", DEFAULT_DISPERSIONS)
        object.__setattr__(self, "dispersions", tuple(self.dispersions))
        _check_search("codesign", self)
        require_real("codesign", "sample_time_s", self.sample_time_s, lo=0.0, strict=True)
        if self.law not in _LAWS:
            raise InputError(f"codesign: law={self.law!r} is not one of {_LAWS}")
        if not self.dispersions:
            raise InputError("codesign: dispersions is empty")
        require_int("codesign", "n_freq", self.n_freq, 16)
        for name in ("polish_evaluations", "refine_rounds", "add_per_round"):
            require_int("codesign", name, getattr(self, name), 0)
        if self.design_slices is not None:
            require_int("codesign", "design_slices", self.design_slices, 1)
        for name in ("margin_target", "lag_weight"):
            require_real("codesign", name, getattr(self, name), lo=0.0)


@dataclass(frozen=True)
class FilterDesignOptions:
    """Options of :func:`lvctl.design.design_bending_filter` (all keyword, all optional).

    Attributes
    ----------
    dispersions : sequence of Dispersion
        Plants the filter must stabilise (default nominal, low, high).
    sample_time_s, delay_s : float
        Control period and computation delay.
    n_modes : int, optional
        Bending modes kept (default: the vehicle's).
    rigid_band_hz : float
        Upper edge of the rigid band of the Ares-I windows.
    requirements : lvctl.signoff.Requirements
    maxiter, popsize, seed : int
        Differential evolution.
    """

    dispersions: Sequence = DEFAULT_DISPERSIONS
    sample_time_s: float = 0.025
    delay_s: float = 0.0
    n_modes: int | None = None
    rigid_band_hz: float = 0.3
    requirements: Requirements = field(default_factory=Requirements)
    maxiter: int = 40
    popsize: int = 10
    seed: int = 0

    def __post_init__(self):
        if self.requirements is None:
            object.__setattr__(self, "requirements", Requirements())
        object.__setattr__(self, "dispersions", tuple(self.dispersions))
        _check_search("design_bending_filter", self)
        require_real("design_bending_filter", "sample_time_s", self.sample_time_s, lo=0.0,
                     strict=True)
        if not self.dispersions:
            raise InputError("design_bending_filter: dispersions is empty")
        for name in ("delay_s", "rigid_band_hz"):
            require_real("design_bending_filter", name, getattr(self, name), lo=0.0)
        if self.n_modes is not None:
            require_int("design_bending_filter", "n_modes", self.n_modes, 0)


@dataclass(frozen=True)
class WindowSearchOptions:
    """Options of :func:`lvctl.design.optimise_filter` (all keyword, all optional).

    Attributes
    ----------
    requirements : lvctl.signoff.Requirements
        Margin requirements.
    margin_target : float
        Worst normalised slack beyond which the lag at crossover is traded.
    lag_weight : float
        Weight of the largest filter phase lag at the rigid crossover (per 90 deg).
    prewarp_hz : float, optional
        Prewarp frequency of the digital filter (discrete loops).
    n_freq : int
        Grid points (log-spaced: half over the rigid bands, half up to Nyquist).
    n_fine : int
        Points of the fine grid (per mode, over the union of its windows) on which
        each mode's resonance is located once.
    maxiter, popsize, seed : int
        Differential-evolution settings.
    """

    requirements: Requirements = field(default_factory=Requirements)
    margin_target: float = 0.2
    lag_weight: float = 0.05
    prewarp_hz: float | None = None
    n_freq: int = 800
    n_fine: int = 2000
    maxiter: int = 50
    popsize: int = 8
    seed: int = 0

    def __post_init__(self):
        if self.requirements is None:
            object.__setattr__(self, "requirements", Requirements())
        _check_search("optimise_filter", self)
        for name in ("n_freq", "n_fine"):
            require_int("optimise_filter", name, getattr(self, name), 1)
