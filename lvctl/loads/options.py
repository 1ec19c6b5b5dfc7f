"""Options of :func:`lvctl.loads.load_model` (defaults named here only).

References
----------
Ryan & Scoggins (1966): closed-loop time-sliced wind loads of the flexible vehicle;
Baron (1961), appendix (analog model with ideal rigid-body sensors).
"""

from __future__ import annotations

from dataclasses import dataclass

from lvctl.core.options import require_int, require_real

__all__ = ["LoadModelOptions"]


@dataclass(frozen=True)
class LoadModelOptions:
    """How the closed-loop load model is built (all keyword, all optional).

    Attributes
    ----------
    dt_s : float
        Simulation step.
    slice_s : float
        Length of the coefficient slices (a whole number of steps); coefficients are
        those at each slice's midpoint.
    n_modes : int, optional
        Bending modes kept (default: the vehicle's).
    slosh : bool
        Keep the slosh masses.
    stations_m : sequence of float, optional
        Extra load stations (for load envelopes along the body).
    frozen_at_s : float, optional
        Hold the coefficients of this time over the whole window.
    ideal_sensors : bool
        Gyros and accelerometer see the rigid body only (no bending at their stations),
        as in Baron's analog model; the loads still include every mode.
    """

    dt_s: float = 0.01
    slice_s: float = 1.0
    n_modes: int | None = None
    slosh: bool = True
    stations_m: object = None
    frozen_at_s: float | None = None
    ideal_sensors: bool = False

    def __post_init__(self):
        for name in ("dt_s", "slice_s"):
            require_real("load_model", name, getattr(self, name), lo=0.0, strict=True)
        if self.n_modes is not None:
            require_int("load_model", "n_modes", self.n_modes, 0)
        if self.frozen_at_s is not None:
            require_real("load_model", "frozen_at_s", self.frozen_at_s)
