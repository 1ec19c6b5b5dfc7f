"""The drift-guidance bandwidth of a co-designed schedule, chosen and checked.

The co-design search scores the attitude loops; the drift guidance (Mori Fig. 13, an outer
loop closed every ``T_g = N T_c`` after max q) rides on them. Recording no guidance
bandwidth left ``lvctl stability`` to fly its default 0.1 rad/s on whatever the search
had made of the attitude loop: a Falcon 9 class stage co-designed to ``omega_c`` of 0.40
rad/s late in flight was reported "meets the requirements" by ``codesign`` and then found
with an unstable guidance loop by ``stability`` (a newcomer's report, 2026-12-18).

The rule here is the bandwidth separation of cascaded loops: the guidance pair at a
seventh of the lowest ``omega_c`` the schedule flies after max q (the outer loop five to
ten times slower than the inner one; the shipped saturn_v_class design records 0.05 rad/s
against 0.35 rad/s at 130 s). It is then checked by the sign-off's own multirate guidance
check (:func:`lvctl.signoff.vehicle_signoff`, the slices after max q below its dynamic
pressure); while it fails, a derived bandwidth is halved, up to three times. A bandwidth
the user gave is checked, never changed.

References
----------
Mori (1999), eq. 27 and Fig. 13 (multirate drift guidance); Greensite (1970), ch. 5
(separation of the guidance and attitude bandwidths).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvctl.autopilot import rigid_coefficients
from lvctl.signoff.guidance import DriftGuidance
from lvctl.signoff.options import SignoffSpec
from lvctl.signoff.run import guidance_failures, vehicle_signoff

__all__ = ["GuidanceChoice", "pick_guidance", "SEPARATION"]

#: The guidance bandwidth as a fraction of the lowest ``omega_c`` after max q.
SEPARATION = 1.0 / 7.0
_HALVINGS = 3


@dataclass(frozen=True)
class GuidanceChoice:
    """The drift-guidance bandwidth recorded with a design, and its check.

    Attributes
    ----------
    omega_rad_s : float
    derived : bool
        From the schedule (:data:`SEPARATION`), else given.
    failures : tuple of (float, str)
        The guidance check's failures at that bandwidth (empty: met).
    note : str
        One line for the file's ``[design]`` record.
    """

    omega_rad_s: float
    derived: bool
    failures: tuple
    note: str

    @property
    def meets(self) -> bool:
        """The guidance loop meets the requirements at every slice checked."""
        return not self.failures


def pick_guidance(vehicle, schedule, filter_file, t_s, *, requirements,
                  sample_time_s: float, omega_rad_s: float | None = None) -> GuidanceChoice:
    """Choose (or check) the drift-guidance bandwidth of a schedule and filter.

    Parameters
    ----------
    vehicle : lvctl.Vehicle
        With the trajectory the design flies as its nominal.
    schedule : lvctl.autopilot.GainSchedule
    filter_file : lvctl.design.FilterFile
        The forward and channel filters (its ``[schedule]`` is not used).
    t_s : array_like
        The design's slices; those after max q are checked.
    requirements : lvctl.signoff.Requirements
    sample_time_s : float
    omega_rad_s : float, optional
        A bandwidth to check as given (default: derived, see the module docstring).

    Returns
    -------
    GuidanceChoice
    """
    t = np.asarray(t_s, dtype=float)
    q = np.asarray(rigid_coefficients(vehicle, vehicle.nominal, t).q_Pa, dtype=float)
    late = t[np.arange(t.size) > int(np.argmax(q))]
    derived = omega_rad_s is None
    if late.size == 0:
        w = float(omega_rad_s) if not derived else DriftGuidance().omega_rad_s
        return GuidanceChoice(w, derived, (), f"drift guidance omega {w:g} rad/s "
                              "(no slice after max q to check it on)")
    w_c = float(np.min(np.interp(late, schedule.t_s, schedule.omega_c_rad_s)))
    w = SEPARATION * w_c if derived else float(omega_rad_s)
    spec = SignoffSpec(requirements=requirements)
    for k in range(_HALVINGS + 1):
        so = vehicle_signoff(vehicle, schedule, late, filter=filter_file.forward_filter(),
                             channel_filters=filter_file.channel_filters(),
                             prewarp_hz=filter_file.prewarp_hz, sample_time_s=sample_time_s,
                             spec=spec, guidance=DriftGuidance(omega_rad_s=w), dispersions=None)
        fails = tuple(guidance_failures(so))
        if not fails or not derived or k == _HALVINGS:
            break
        w *= 0.5
    how = (f"{'a seventh' if k == 0 else f'a seventh / {2 ** k}'} of the lowest scheduled "
           f"omega_c after max q ({w_c:.3g} rad/s)" if derived else "given")
    worst = min((g.min_abs_gm_db for g in so.guidance), default=float("inf"))
    pm = min((g.min_pm_deg for g in so.guidance), default=float("inf"))
    state = (f"the guidance check passes ({len(so.guidance)} slices after max q; worst |GM| "
             f"{worst:.2f} dB, |PM| {pm:.1f} deg)" if not fails else
             f"the guidance check FAILS: {fails[0][1]} at {fails[0][0]:.1f} s")
    return GuidanceChoice(w, derived, fails, f"drift guidance omega {w:.3g} rad/s: {how}; "
                          f"{state}")
