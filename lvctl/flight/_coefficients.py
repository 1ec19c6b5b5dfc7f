"""Coefficient tables of the flight: the rows that scale with the flight, the RK4 step.

Shared by the pitch plan (:mod:`lvctl.flight.plan`) and the lateral axes
(:mod:`lvctl.flight.lateral`): the rows of the flexible model's parameters that the flight
recomputes from its state are stored as ratios (per unit ``N_alpha``, per unit thrust).

References
----------
.. [1] Mori (1999), eq. 6-8: the flexible model's coefficients.
"""

from __future__ import annotations

import math

import numpy as np

from lvctl.errors import InputError
from lvctl.flight.runs import RunSet

__all__ = ["_ratio_rows", "_steps_per_period", "_tc_apply", "_wind_at"]


def _ratio_rows(P: np.ndarray, idx: dict, Na: np.ndarray, thrust: np.ndarray) -> np.ndarray:
    """Rows that scale with the flight divided by their scale, held where it vanishes."""
    P = P.copy()
    ok = Na > 1e-9 * max(float(np.max(Na)), 1.0)
    if not np.any(ok):
        raise InputError("the trajectory has no dynamic pressure: nothing to fly through")
    first, last = int(np.flatnonzero(ok)[0]), int(np.flatnonzero(ok)[-1])
    for name in ("Qa", "LA"):
        rows = P[idx[name]]
        if rows.size == 0:
            continue
        r = np.where(ok, rows / np.where(ok, Na, 1.0), 0.0)
        r[:, :first] = r[:, first:first + 1]
        r[:, last + 1:] = r[:, last:last + 1]
        for j in np.flatnonzero(~ok):  # an interior gap: hold the previous ratio
            if first < j < last:
                r[:, j] = r[:, j - 1]
        P[idx[name]] = r
    P[idx["Tc"]] = P[idx["Tc"]] / np.maximum(thrust, 1e-9)
    return P


def _steps_per_period(sd, sample_time_s: float) -> int:
    """RK4 steps per period so that the fastest mode has ``omega h <= 0.5``."""
    kr, we, _ = sd.actuator
    fast = [float(kr), float(we)]
    if sd.n_modes:
        fast.append(float(np.max(sd.mode_omega_rad_s)))
    if sd.n_slosh:
        fast.append(float(np.max(sd.slosh_omega_rad_s)))
    return max(1, int(math.ceil(max(fast) * sample_time_s / 0.5)))


def _wind_at(runs: RunSet, h: np.ndarray) -> np.ndarray:
    """Each run's wind at its altitude (linear in altitude, held beyond the profile)."""
    if runs.wind_m_s is None:
        return np.zeros_like(h)
    return profiles_at(runs.wind_altitude_m, runs.wind_m_s, h)


def profiles_at(grid_m: np.ndarray, W: np.ndarray, h: np.ndarray) -> np.ndarray:
    """Column ``i`` of the profiles ``W`` (``(n_alt, n)`` on ``grid_m``) at altitude ``h[i]``.

    Linear in altitude, held beyond the grid; one fixed order of operations per run (a
    run's value does not depend on the chunk it flies in).
    """
    hc = np.clip(h, grid_m[0], grid_m[-1])
    j = np.clip(np.searchsorted(grid_m, hc, side="right") - 1, 0, grid_m.size - 2)
    f = (hc - grid_m[j]) / (grid_m[j + 1] - grid_m[j])
    cols = np.arange(h.size)
    return W[j, cols] * (1 - f) + W[j + 1, cols] * f


def _tc_apply(p: np.ndarray, row: slice, scale: np.ndarray) -> np.ndarray:
    """Parameters with the gimballed-fraction row scaled per run (engine out)."""
    if np.all(scale == 1.0):
        return p
    out = np.array(np.broadcast_to(p, (p.shape[0], scale.size)))
    out[row] = out[row] * scale
    return out
