"""Forward-filter template for a loop whose first bending mode needs no phase shift.

With the rate gyros blended against the first bending mode
(:func:`lvctl.models.null_mode_blend`) the mode reaches the loop only through the
attitude gyro and arrives inside the phase window, so the filter no longer has to lag
it by 100-200 deg (the resonant low-pass of
:func:`~lvctl.design.templates.saturn_template`). What remains is to
gain-stabilise the higher modes and the actuator resonance: a second-order low-pass,
two notches and one lead/lag section near the rigid crossover.

References
----------
Mori (1999), section 5 (lead/lag compensation, attenuation of the higher modes);
Jang et al. (Ares-I bending filters over slices and dispersions).
"""

from __future__ import annotations
from lvctl.design.filter_file import FilterSection
from lvctl.design.filter_search import FilterParam, FilterTemplate
from lvctl.design.templates import lead_lag_sections

__all__ = ["gain_template", "gain_sections"]


def gain_template():
    """Low-pass, two notches and a lead/lag (parameters of :func:`gain_sections`).

    Returns
    -------
    lvctl.filters.FilterTemplate
        Parameters ``lp_hz, lp_damping, notch1_hz, notch1_depth_db, notch1_width_hz,
        notch2_hz, notch2_depth_db, notch2_width_hz, lead_deg, lead_hz``.

    References
    ----------
    Mori (1999), section 5.
    """
    params = (
        FilterParam("lp_hz", 1.2, 9.0), FilterParam("lp_damping", 0.2, 1.0),
        FilterParam("notch1_hz", 2.0, 9.0),
        FilterParam("notch1_depth_db", -40.0, -3.0, log=False),
        FilterParam("notch1_width_hz", 0.3, 5.0),
        FilterParam("notch2_hz", 3.0, 9.5),
        FilterParam("notch2_depth_db", -40.0, -3.0, log=False),
        FilterParam("notch2_width_hz", 0.3, 5.0),
        FilterParam("lead_deg", -60.0, 60.0, log=False), FilterParam("lead_hz", 0.1, 3.0),
    )

    return FilterTemplate.from_sections(params, gain_sections, name="gain_bending")


def gain_sections(params: dict) -> tuple:
    """Filter-file sections of a :func:`gain_template` parameter set.

    Parameters
    ----------
    params : dict

    Returns
    -------
    tuple of lvctl.design.filter_file.FilterSection
        Same cascade as the template's ``build``.
    """
    p = {k: float(v) for k, v in params.items()}
    out = [FilterSection("low_pass_2", {"freq_hz": p["lp_hz"], "damping": p["lp_damping"]})]
    for k in ("notch1", "notch2"):
        out.append(FilterSection("notch", {"freq_hz": p[f"{k}_hz"],
                                           "depth_db": p[f"{k}_depth_db"],
                                           "width_hz": p[f"{k}_width_hz"]}))
    return tuple(out) + lead_lag_sections(p, ("lead",))
