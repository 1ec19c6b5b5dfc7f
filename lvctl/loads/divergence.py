"""Whether a load model's closed loop diverges over its window (one rule, in the library).

A frozen slice whose closed loop the sign-off's divergence rule calls unstable
(:func:`lvctl.signoff.rules.closed_loop`: a root with ``Re s >= 0`` other than the drift
root) grows; what matters for the loads is how much over the time it is flown. The bound
``exp(sum_k max(growth_k, 0) * duration_k)`` over the growing slices is the largest
amplification of the state over the window: a slow divergence (a drift root) over a
short time does not spoil the loads, a fast one does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvctl.signoff import rules
from lvctl.signoff.requirements import Requirements

__all__ = ["Divergence", "divergence", "AMPLIFICATION_LIMIT"]

#: amplification over the window above which the loads would diverge
AMPLIFICATION_LIMIT = 10.0


@dataclass(frozen=True)
class Divergence:
    """Growing slices of a load model and the amplification bound over its window.

    Attributes
    ----------
    slices : tuple of (float, float)
        ``(t_s, growth_rad_s)`` of each slice growing faster than the tolerance.
    amplification : float
        ``exp(sum growth * duration)`` over those slices (capped at ``exp(700)``).
    n_slices : int
        Slices of the model.
    """

    slices: tuple
    amplification: float
    n_slices: int

    @property
    def diverges(self) -> bool:
        """True when the amplification exceeds :data:`AMPLIFICATION_LIMIT`."""
        return bool(self.slices) and self.amplification > AMPLIFICATION_LIMIT

    @property
    def worst(self) -> tuple[float, float] | None:
        """The fastest-growing slice ``(t_s, growth_rad_s)``, or None."""
        return max(self.slices, key=lambda r: r[1]) if self.slices else None


def divergence(model, *, requirements: Requirements | None = None) -> Divergence:
    """The growing slices of ``model`` and their amplification bound over its window.

    A slice grows when the divergence rule of the sign-off
    (:func:`lvctl.signoff.rules.closed_loop`) calls its closed loop unstable: a root
    with ``Re s >= 0`` other than the drift root (real, ``|s| <=
    drift_tolerance_rad_s``); its growth rate is the largest such real part.

    Parameters
    ----------
    model : lvctl.loads.LoadModel
        Frozen closed loops ``A[k]`` flown for ``slice_steps[k] * dt_s`` each.
    requirements : lvctl.signoff.Requirements, optional
        Its drift tolerance (default 5e-3 rad/s, the sign-off's).

    Returns
    -------
    Divergence
    """
    req = Requirements() if requirements is None else requirements
    roots = np.linalg.eigvals(np.asarray(model.A, dtype=float))
    cl = rules.closed_loop(roots, req)
    out, expo = [], 0.0
    for k, t in enumerate(model.slice_t_s):
        if not cl.stable[k]:
            growth = float(max(cl.worst_real_rad_s[k], 0.0))
            out.append((float(t), growth))
            expo += growth * float(model.slice_steps[k]) * model.dt_s
    return Divergence(tuple(out), float(np.exp(min(expo, 700.0))), int(model.slice_t_s.size))
