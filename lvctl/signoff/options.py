"""Options of :func:`lvctl.signoff.vehicle_signoff` (defaults named here only).

References
----------
Mori (1999), section 5 (25 ms digital autopilot, time slices) and Fig. 13 (guidance
loop after the atmosphere).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from lvctl.core.options import require_int, require_real
from lvctl.errors import InputError
from lvctl.signoff.checks import SignoffSpec
from lvctl.signoff.guidance import DriftGuidance

__all__ = ["SignoffOptions"]


@dataclass(frozen=True)
class SignoffOptions:
    """How a vehicle is signed off (all keyword, all optional).

    Attributes
    ----------
    sample_time_s : float
        Control period.
    delay_s : float
        Computation delay.
    prewarp_hz : float, optional
        Bilinear prewarping frequency of the digital filters.
    n_modes : int, optional
        Bending modes kept (default: the vehicle's).
    slosh : bool
        Keep the slosh masses.
    dispersions : sequence of Dispersion
        Cases signed off besides the nominal (default none).
    spec : SignoffSpec
        Requirements (:class:`lvctl.signoff.Requirements`) and reporting band.
    guidance : DriftGuidance or None
        Outer loop checked after max q; None: not checked.
    guidance_q_Pa : float
        Slices after max q with dynamic pressure below this are "after the atmosphere".
    """

    sample_time_s: float = 0.025
    delay_s: float = 0.0
    prewarp_hz: float | None = None
    n_modes: int | None = None
    slosh: bool = True
    dispersions: Sequence = ()
    spec: SignoffSpec = field(default_factory=SignoffSpec)
    guidance: DriftGuidance | None = field(default_factory=DriftGuidance)
    guidance_q_Pa: float = 2000.0

    def __post_init__(self):
        if self.spec is None:
            object.__setattr__(self, "spec", SignoffSpec())
        object.__setattr__(self, "dispersions", tuple(self.dispersions or ()))
        require_real("vehicle_signoff", "sample_time_s", self.sample_time_s, lo=0.0,
                     strict=True)
        for name in ("delay_s", "guidance_q_Pa"):
            require_real("vehicle_signoff", name, getattr(self, name), lo=0.0)
        if self.prewarp_hz is not None:
            require_real("vehicle_signoff", "prewarp_hz", self.prewarp_hz, lo=0.0, strict=True)
        if self.n_modes is not None:
            require_int("vehicle_signoff", "n_modes", self.n_modes, 0)
        if not isinstance(self.spec, SignoffSpec):
            raise InputError(f"vehicle_signoff: spec={self.spec!r} is not a SignoffSpec")
        if self.guidance is not None and not isinstance(self.guidance, DriftGuidance):
            raise InputError(f"vehicle_signoff: guidance={self.guidance!r} is not a "
                             "DriftGuidance or None")
