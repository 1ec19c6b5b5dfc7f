"""Slosh-damping requirement of a control design: the least damping the tanks must give.

Propellant slosh near the rigid-body crossover is phase-stabilised: each lightly
damped slosh mode draws a circle in the Nyquist plane whose diameter grows as
``1 / zeta``, and the phase margin at the circle's crossings of ``|L| = 1`` falls
with it. When no schedule and filter meet the margins with the tanks' own damping,
the requirement flows down to the tanks (baffles). This module finds, for a fixed
design, the least slosh damping ratio (the same in every tank) at which the full
sign-off (:func:`lvctl.signoff.run.vehicle_signoff`: every slice, every
dispersion, the guidance loop) passes, by bisection in ``log(zeta)``.

References
----------
Sleeper (1966), NASA TN D-3631, p. 17 (Saturn V slosh damping 0.005); Abramson (1966),
NASA SP-106, chapter 4 (damping of liquid motions, ring baffles); Mori (1999), section 5.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvctl.errors import InputError

__all__ = ["SloshDampingRequirement", "slosh_damping_requirement"]


@dataclass(frozen=True)
class SloshDampingRequirement:
    """Least slosh damping at which a design passes its sign-off.

    Attributes
    ----------
    damping : float or None
        Least damping ratio found that passes (the upper end of the final bracket);
        ``None`` when the design fails even at the upper bound.
    bracket : tuple of float
        ``(fails, passes)`` after the bisection (``fails`` is ``nan`` when the lower
        bound already passes).
    evaluated : tuple of (float, bool, int, int)
        Every damping tried: ``(damping, meets, slices meeting, slices)`` over every
        dispersion case.
    signoff : VehicleSignoff or None
        The sign-off at ``damping``.
    """

    damping: float | None
    bracket: tuple[float, float]
    evaluated: tuple[tuple[float, bool, int, int], ...]
    signoff: object = None

    def table(self) -> str:
        """The evaluated points as text, in increasing damping."""
        rows = ["slosh damping  meets  slices meeting"]
        for z, ok, n_ok, n in sorted(self.evaluated):
            rows.append(f"{z:13.4f}  {'yes' if ok else 'no ':5s}  {n_ok:3d} / {n}")
        return "\n".join(rows) + "\n"


def slosh_damping_requirement(vehicle, gains, t_s, *, lower: float = 0.002,
                              upper: float = 0.05, rtol: float = 0.05,
                              max_evaluations: int = 12, progress: bool = False,
                              **signoff) -> SloshDampingRequirement:
    """Least slosh damping ratio (every tank) at which a design passes the sign-off.

    Parameters
    ----------
    vehicle : lvctl.Vehicle
        With slosh masses.
    gains : GainSchedule, Gains or array
        The design's schedule (fixed: the targets do not depend on slosh).
    t_s : array_like
        Slice times.
    lower, upper : float
        Bracket of damping ratios, ``0 < lower < upper < 1``.
    rtol : float
        Stop when ``passes / fails - 1 <= rtol``.
    max_evaluations : int
        Sign-offs at most (including both bounds).
    progress : bool
        Print each evaluation.
    **signoff
        Options of :func:`lvctl.signoff.run.vehicle_signoff` (``filter``,
        ``channel_filters``, ``dispersions``, ``spec``, ``guidance``, ...).

    Returns
    -------
    SloshDampingRequirement

    Raises
    ------
    InputError
        A bad bracket or tolerance, or a vehicle without slosh masses.

    Notes
    -----
    Bisection assumes that more damping never hurts, which holds while the slosh
    modes are phase-stabilised circles (their diameter shrinks as ``1 / zeta``); the
    sign-off at the returned damping is kept so the claim is checked, not assumed.

    References
    ----------
    Sleeper (1966), p. 17; Abramson (1966), NASA SP-106, chapter 4.
    """
    from lvctl.signoff.run import vehicle_signoff
    from lvctl.vehicle import with_slosh_damping

    lo, hi = float(lower), float(upper)
    if not (0.0 < lo < hi < 1.0):
        raise InputError(f"slosh_damping_requirement: need 0 < lower < upper < 1, got "
                         f"lower={lower!r}, upper={upper!r}")
    if not (np.isfinite(rtol) and rtol > 0):
        raise InputError(f"slosh_damping_requirement: rtol={rtol!r} must be > 0")
    if int(max_evaluations) < 2:
        raise InputError(f"slosh_damping_requirement: max_evaluations={max_evaluations!r} "
                         "must be >= 2")
    if not vehicle.slosh:
        raise InputError(f"vehicle {vehicle.name!r} has no slosh masses")
    seen: list[tuple[float, bool, int, int]] = []
    runs: dict[float, object] = {}

    def run(z: float) -> bool:
        so = vehicle_signoff(with_slosh_damping(vehicle, z), gains, t_s, **signoff)
        n_ok, n = so.slices_meeting
        seen.append((z, bool(so.meets), n_ok, n))
        runs[z] = so
        if progress:
            print(f"  slosh damping {z:.4f}: {'meets' if so.meets else 'fails'} "
                  f"({n_ok}/{n} slices)", flush=True)
        return bool(so.meets)

    if not run(hi):
        return SloshDampingRequirement(damping=None, bracket=(hi, float("nan")),
                                       evaluated=tuple(seen))
    if run(lo):
        return SloshDampingRequirement(damping=lo, bracket=(float("nan"), lo),
                                       evaluated=tuple(seen), signoff=runs[lo])
    while hi / lo - 1.0 > rtol and len(seen) < int(max_evaluations):
        mid = float(np.sqrt(lo * hi))
        if run(mid):
            hi = mid
        else:
            lo = mid
    return SloshDampingRequirement(damping=hi, bracket=(lo, hi), evaluated=tuple(seen),
                                   signoff=runs[hi])
