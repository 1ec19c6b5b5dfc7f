"""Bending-filter design for a vehicle across flight: slices times dispersions.

Builds the frozen-time sampled-data loops of a vehicle (exact ZOH plant at
``T_c``, digital channel filters, the gain schedule) for every slice and every
dispersion of the structural, slosh and aerodynamic data, and hands them to
:func:`lvctl.design.optimise_filter`, which chooses the forward-path filter
(implemented by the bilinear transform, so the warping is part of the design).

A dispersion scales the slice data of :func:`lvctl.models.slice_data` before the
exact linearisation: bending frequencies and damping, slosh frequencies and
damping, and the aerodynamic normal-force slope (rigid and modal terms together).

References
----------
.. [1] Jang, J.-W. et al., Ares-I bending filter design: filters optimised over
   time slices and dispersions of bending frequency, damping, slosh and
   aerodynamics.
.. [2] Mori, H. (1999), section 5 and eq. 26.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from lvctl.errors import InputError
from lvctl.core.options import resolve_options
from lvctl.design.options import FilterDesignOptions
from lvctl.signoff.dispersions import DEFAULT_DISPERSIONS, Dispersion, with_blend_errors
from lvctl.signoff.loops import SampledLoops, sampled_loops
from lvctl.design.filter_file import FilterSection
from lvctl.design.filter_search import FilterParam, FilterTemplate, FrozenLoop, optimise_filter
from lvctl.models import linear_models, slice_data
from lvctl.signoff.requirements import ModeWindow

__all__ = ["Dispersion", "DEFAULT_DISPERSIONS", "with_blend_errors", "design_cases",
           "dispersed_plants", "design_windows", "design_loops", "saturn_template",
           "saturn_sections", "allpass_template", "allpass_sections", "lead_lag_sections",
           "design_bending_filter"]


def design_cases(filter_file, dispersions, *, blend_error: float | None = None) -> tuple:
    """The dispersion cases a design is signed off on.

    ``dispersions`` unchanged, or, when ``filter_file`` blends rate gyros, also each
    with the blend weights off by -/+ ``blend_error`` (default: the file's
    ``[design] blend_error``, else 0.1; :func:`with_blend_errors`).

    Parameters
    ----------
    filter_file : lvctl.design.filter_file.FilterFile or None
    dispersions : sequence of Dispersion
    blend_error : float, optional

    Returns
    -------
    tuple of Dispersion
    """
    base = tuple(dispersions)
    if filter_file is None or filter_file.rate_blend is None or not base:
        return base
    e = blend_error
    if e is None:
        e = filter_file.design.get("blend_error", 0.1)
        e = e if isinstance(e, (int, float)) and not isinstance(e, bool) else 0.1
    return with_blend_errors(base, e)


def dispersed_plants(vehicle, t_s, *, dispersions: Sequence[Dispersion] = DEFAULT_DISPERSIONS,
                     n_modes: int | None = None, trajectory=None) -> dict:
    """Linear models of every dispersion at the slices ``t_s``.

    Parameters
    ----------
    vehicle : lvctl.Vehicle
    t_s : array_like
    dispersions : sequence of Dispersion
    n_modes : int, optional
    trajectory : optional

    Returns
    -------
    dict of str to lvctl.models.LinearModels
    """
    sd = slice_data(vehicle, np.atleast_1d(np.asarray(t_s, dtype=float)), n_modes=n_modes,
                    trajectory=trajectory, loads=False)
    return {d.name: linear_models(d.apply(sd)) for d in dispersions}


def design_windows(loops: SampledLoops, k: int, *, width: float = 0.12, slosh: bool = True):
    """Mode windows of slice ``k`` (+/- ``width`` about each coupled mode frequency).

    A lightly damped mode keeps ``|L| > 1`` within about ``zeta 10^(peak_db/20)`` of its
    frequency, so a phase-stabilised mode of +20 dB at 1 % damping needs +/- 10 %.
    """
    nyq = 0.5 / loops.dt
    out = []
    for name, f in zip(loops.mode_names, loops.mode_freq_hz[k], strict=True):
        if name.startswith("slosh") and not slosh:
            continue
        lo, hi = (1 - width) * f, min((1 + width) * f, 0.995 * nyq)
        if lo < hi:
            out.append(ModeWindow(name, lo, hi))
    return tuple(out)


def design_loops(plants: dict, gains, *, sample_time_s: float = 0.025, delay_s: float = 0.0,
                 channel_filters: dict | None = None, rigid_band_hz: float = 0.3,
                 slosh_windows: bool = True) -> list:
    """Frozen loops (:class:`lvctl.filters.FrozenLoop`) of every slice and dispersion.

    Parameters
    ----------
    plants : dict of str to LinearModels
        From :func:`dispersed_plants`.
    gains : GainSchedule, Gains or array
    sample_time_s, delay_s : float
    channel_filters : dict, optional
        Fixed per-measurement filters.
    rigid_band_hz : float
        Upper edge of the band where every crossover must have the rigid margins.
    slosh_windows : bool
        Add a window per slosh mode (gain or phase stabilised).

    Returns
    -------
    list of FrozenLoop
    """
    out = []
    names = None
    for label, lm in plants.items():
        sl = sampled_loops(lm, gains, sample_time_s=sample_time_s, delay_s=delay_s,
                           channel_filters=channel_filters)
        for k in range(len(sl)):
            win = design_windows(sl, k, slosh=slosh_windows)
            if names is None:
                names = [w.name for w in win]
            if [w.name for w in win] != names:
                raise InputError(f"design_loops: slice {sl.t_s[k]:g} s of {label!r} has modes "
                                 f"{[w.name for w in win]} (a mode beyond Nyquist?), expected "
                                 f"{names}")
            out.append(FrozenLoop(loop=sl.statespace(k), t_s=float(sl.t_s[k]), dispersion=label,
                                  rigid_band_hz=(0.0, float(rigid_band_hz)), modes=win))
    return out


def saturn_template(*, second_lead: bool = False):
    """Forward-filter template used for ``saturn_v_class``.

    A second-order low-pass that phase-stabilises the first bending mode (about
    -150 deg at 1.1-1.6 Hz, little lag at the slosh and rigid frequencies), a second
    low-pass for the actuator resonance, a notch over the third mode (4-8 Hz) and a
    lead/lag section near the rigid crossover; optionally a second lead/lag section
    (slosh band, 0.2-1 Hz).

    Parameters
    ----------
    second_lead : bool
        Add the second lead/lag section.

    Returns
    -------
    lvctl.filters.FilterTemplate
    """
    params = [
        FilterParam("low_pass_hz", 0.5, 1.5), FilterParam("damping", 0.1, 0.8),
        FilterParam("low_pass2_hz", 2.0, 9.0), FilterParam("damping2", 0.2, 1.0),
        FilterParam("notch_hz", 4.0, 8.0), FilterParam("notch_depth_db", -30.0, -3.0, log=False),
        FilterParam("notch_width_hz", 0.3, 4.0),
        FilterParam("lead_deg", -60.0, 60.0, log=False), FilterParam("lead_hz", 0.1, 1.2),
    ]
    if second_lead:
        params += [FilterParam("lead2_deg", -60.0, 60.0, log=False),
                   FilterParam("lead2_hz", 0.2, 1.0)]

    return FilterTemplate.from_sections(params, saturn_sections, name="saturn_bending")


def allpass_template():
    """Forward-filter template with a second-order all-pass for the first bending mode.

    Phase stabilisation of a lightly damped first mode needs a large phase shift at
    the mode (here about -150 deg) and little at the rigid crossover an octave or
    three below. A resonant low-pass gives the shift but also a gain peak between the
    crossover and the mode, where the loop is near -180 deg; the all-pass
    ``(s^2 - 2 zeta w s + w^2) / (s^2 + 2 zeta w s + w^2)`` (unity gain, phase
    ``-2 atan(2 zeta r / (1 - r^2))``, -180 deg at ``w``) gives the shift without the
    gain. Then a low-pass for the higher modes and the actuator resonance, a notch
    over the third mode and two lead/lag sections.

    Returns
    -------
    lvctl.filters.FilterTemplate
        Parameters ``ap_hz, ap_damping, low_pass2_hz, damping2, notch_hz,
        notch_depth_db, notch_width_hz, lead_deg, lead_hz, lead2_deg, lead2_hz``.

    References
    ----------
    Mori (1999), section 5 (phase stabilisation of the first bending mode).
    """
    params = (
        FilterParam("ap_hz", 0.5, 2.5), FilterParam("ap_damping", 0.15, 1.2),
        FilterParam("low_pass2_hz", 1.5, 9.0), FilterParam("damping2", 0.2, 1.0),
        FilterParam("notch_hz", 3.0, 8.0), FilterParam("notch_depth_db", -30.0, -3.0, log=False),
        FilterParam("notch_width_hz", 0.3, 4.0),
        FilterParam("lead_deg", -60.0, 60.0, log=False), FilterParam("lead_hz", 0.1, 1.5),
        FilterParam("lead2_deg", -60.0, 60.0, log=False), FilterParam("lead2_hz", 0.2, 3.0),
    )

    return FilterTemplate.from_sections(params, allpass_sections, name="allpass_bending")


def allpass_sections(params: dict) -> tuple:
    """Filter-file sections of an :func:`allpass_template` parameter set.

    Parameters
    ----------
    params : dict

    Returns
    -------
    tuple of lvctl.design.filter_file.FilterSection
    """
    p = {k: float(v) for k, v in params.items()}
    out = [FilterSection("biquad", {"zero_hz": p["ap_hz"], "zero_damping": -p["ap_damping"],
                                    "pole_hz": p["ap_hz"], "pole_damping": p["ap_damping"]}),
           FilterSection("low_pass_2", {"freq_hz": p["low_pass2_hz"], "damping": p["damping2"]}),
           FilterSection("notch", {"freq_hz": p["notch_hz"], "depth_db": p["notch_depth_db"],
                                   "width_hz": p["notch_width_hz"]})]
    return tuple(out) + lead_lag_sections(p)


def design_bending_filter(vehicle, gains, t_s, *, template=None,
                          channel_filters: dict | None = None,
                          options: FilterDesignOptions | None = None, **changes):
    """Optimise the forward bending filter of ``vehicle`` over slices x dispersions.

    Scores candidates by the Ares-I mode windows (:func:`optimise_filter`); the
    sign-off's own rule is :func:`lvctl.design.search_filter` (``lvctl filter-design
    --method signoff``, the default there).

    Parameters
    ----------
    vehicle : lvctl.Vehicle
    gains : GainSchedule, Gains or array
    t_s : array_like
        Slice times.
    template : lvctl.filters.FilterTemplate, optional
        Default :func:`saturn_template`.
    channel_filters : dict, optional
        Fixed per-measurement filters (e.g. the accelerometer low-pass).
    options : FilterDesignOptions, optional
        Dispersions, sample time, delay, modes, rigid band, requirements, search budget.
    **changes
        Fields of :class:`FilterDesignOptions` overriding ``options``.

    Returns
    -------
    lvctl.filters.FilterDesign

    References
    ----------
    Jang et al. (Ares-I); Mori (1999), section 5, eq. 26.
    """
    o = resolve_options(FilterDesignOptions, options, changes, where="design_bending_filter")
    plants = dispersed_plants(vehicle, t_s, dispersions=o.dispersions, n_modes=o.n_modes)
    loops = design_loops(plants, gains, sample_time_s=o.sample_time_s, delay_s=o.delay_s,
                         channel_filters=channel_filters, rigid_band_hz=o.rigid_band_hz)
    return optimise_filter(loops, saturn_template() if template is None else template,
                           requirements=o.requirements, maxiter=o.maxiter,
                           popsize=o.popsize, seed=o.seed)


def saturn_sections(params: dict) -> tuple:
    """Filter-file sections of a :func:`saturn_template` parameter set.

    Parameters
    ----------
    params : dict
        ``FilterDesign.params`` of a design with :func:`saturn_template`.

    Returns
    -------
    tuple of lvctl.design.filter_file.FilterSection
        Same cascade as the template's ``build``.
    """
    p = {k: float(v) for k, v in params.items()}
    out = [FilterSection("low_pass_2", {"freq_hz": p["low_pass_hz"], "damping": p["damping"]}),
           FilterSection("low_pass_2", {"freq_hz": p["low_pass2_hz"], "damping": p["damping2"]}),
           FilterSection("notch", {"freq_hz": p["notch_hz"], "depth_db": p["notch_depth_db"],
                                   "width_hz": p["notch_width_hz"]})]
    return tuple(out) + lead_lag_sections(p)


def lead_lag_sections(p: dict, keys=("lead", "lead2")) -> tuple:
    """``lead_lag`` file sections of the ``<key>_deg`` / ``<key>_hz`` parameters present.

    A section of less than 1e-3 deg is left out (it is the identity to the search).

    Parameters
    ----------
    p : dict
        Template parameters (floats).
    keys : sequence of str

    Returns
    -------
    tuple of lvctl.design.filter_file.FilterSection
    """
    return tuple(FilterSection("lead_lag", {"max_phase_deg": p[f"{k}_deg"],
                                            "at_hz": p[f"{k}_hz"]})
                 for k in keys if f"{k}_deg" in p and abs(p[f"{k}_deg"]) > 1e-3)
