"""Dispersions of a vehicle's slice data: the cases the design and the sign-off fly.

A dispersion scales the slice data of :func:`lvctl.models.slice_data` before the
exact linearisation: bending frequencies and damping, slosh frequencies and damping,
the aerodynamic normal-force slope (rigid and modal terms together) and the rate-gyro
blend weights.

References
----------
.. [1] Jang, J.-W. et al., Ares-I bending filter design: filters optimised over
   time slices and dispersions of bending frequency, damping, slosh and
   aerodynamics.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from lvctl.errors import InputError

__all__ = ["Dispersion", "DEFAULT_DISPERSIONS", "with_blend_errors"]


@dataclass(frozen=True)
class Dispersion:
    """Multiplicative dispersion of the slice data.

    Attributes
    ----------
    name : str
    bending_freq, bending_damping, slosh_freq, slosh_damping, aero : float
        Scale factors (1: nominal).
    blend_weight : float
        Scale of the weight of a blended second rate gyro (the weights were computed
        from mode slopes that are themselves uncertain); no effect with one gyro.
    """

    name: str
    bending_freq: float = 1.0
    bending_damping: float = 1.0
    slosh_freq: float = 1.0
    slosh_damping: float = 1.0
    aero: float = 1.0
    blend_weight: float = 1.0

    def __post_init__(self):
        for f in dataclasses.fields(self)[1:]:
            v = getattr(self, f.name)
            if not (np.isfinite(v) and v > 0):
                raise InputError(f"Dispersion {self.name!r}: {f.name}={v!r} must be > 0")

    def apply(self, sd):
        """Scaled copy of a :class:`lvctl.models.SliceData`."""
        rate = sd.dphi_rate
        if self.blend_weight != 1.0 and sd.rate_blend_slopes is not None:
            s1, s2, w = sd.rate_blend_slopes
            wk = (self.blend_weight * w)[:, None]
            rate = (1.0 - wk) * s1 + wk * s2
        return dataclasses.replace(
            sd, dphi_rate=rate,
            mode_omega_rad_s=sd.mode_omega_rad_s * self.bending_freq,
            mode_damping=sd.mode_damping * self.bending_damping,
            slosh_omega_rad_s=sd.slosh_omega_rad_s * self.slosh_freq,
            slosh_damping=sd.slosh_damping * self.slosh_damping,
            normal_force_slope_N=sd.normal_force_slope_N * self.aero,
            mode_aero_N=sd.mode_aero_N * self.aero,
            load_aero_Nm=sd.load_aero_Nm * self.aero,
        )


#: Nominal and two corner cases: bending frequency -/+15 %, half the structural
#: damping, slosh frequency -/+10 %, aerodynamic normal force +/-10 %.
DEFAULT_DISPERSIONS = (
    Dispersion("nominal"),
    Dispersion("low", bending_freq=0.85, bending_damping=0.5, slosh_freq=0.9, aero=1.1),
    Dispersion("high", bending_freq=1.15, bending_damping=0.5, slosh_freq=1.1, aero=0.9),
)


def with_blend_errors(dispersions, error: float) -> tuple:
    """Each case also with the blend weights scaled by ``1 - error`` and ``1 + error``.

    Parameters
    ----------
    dispersions : sequence of Dispersion
    error : float
        Relative error of the rate-gyro blend weights, in ``[0, 1)``; 0 returns the
        cases unchanged.

    Returns
    -------
    tuple of Dispersion
        The cases, then ``<name>_w-`` and ``<name>_w+`` of each (3 x as many).
    """
    e = float(error)
    if not (np.isfinite(e) and 0.0 <= e < 1.0):
        raise InputError(f"blend error = {error!r}: must lie in [0, 1)")
    base = tuple(dispersions)
    if e == 0.0:
        return base
    out = list(base)
    for d in base:
        for tag, k in (("w-", 1.0 - e), ("w+", 1.0 + e)):
            out.append(dataclasses.replace(d, name=f"{d.name}_{tag}",
                                           blend_weight=d.blend_weight * k))
    return tuple(out)
