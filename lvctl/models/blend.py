"""Blended rate gyros: a second gyro whose weight cancels a bending mode's slope.

A rate gyro at station ``x`` measures ``q = theta' + sum_i phi_i'(x) eta_i'``. Two gyros
blended as ``(1 - w) q_1 + w q_2`` keep the rigid rate and see mode ``i`` with the slope
``(1 - w) phi_i'(x_1) + w phi_i'(x_2)``; the weight

    w(t) = -phi_k'(x_1, t) / (phi_k'(x_2, t) - phi_k'(x_1, t))

removes mode ``k`` from the rate measurement at every flight time (sensor blending, a
standard way to keep a bending mode out of a measurement without filter lag). The
weights are a table of the flight software; the analysis flies the table, interpolated,
on every dispersion, and ``Dispersion(blend_weight=)`` models their error.

References
----------
Mori (1999), eq. 7 (modal slopes at the sensors); Jang et al. (Ares-I flight control
over slices and dispersions, the requirements this design is checked against).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from lvctl.errors import InputError
from lvctl.models.slices import structural_modes_at
from lvctl.vehicle import RateBlend

__all__ = ["null_mode_blend", "with_rate_blend"]


def null_mode_blend(vehicle, station_m: float, t_s, *, mode: int = 1):
    """Blend weights of a second rate gyro at ``station_m`` that cancel bending ``mode``.

    Parameters
    ----------
    vehicle : lvctl.Vehicle
        Its ``sensors.rate_gyro_m`` is the first gyro.
    station_m : float
        Station of the second gyro (on the body, not the first gyro's).
    t_s : array_like
        Flight times of the weight table (increasing).
    mode : int
        Bending mode to cancel (1 = first).

    Returns
    -------
    lvctl.vehicle.RateBlend

    Raises
    ------
    InputError
        A station off the body or equal to the first gyro's, a mode the vehicle does
        not have, or a time where the two stations have the same slope (no blend
        cancels the mode there).

    References
    ----------
    Mori (1999), eq. 7.
    """
    x1, x2 = float(vehicle.sensors.rate_gyro_m), float(station_m)
    L = vehicle.geometry.length_m
    if not (np.isfinite(x2) and 0.0 <= x2 <= L) or abs(x2 - x1) < 1e-6:
        raise InputError(f"rate blend station_m = {station_m!r}: must lie on the body "
                         f"[0, {L}] m and differ from rate_gyro_m = {x1}")
    t = np.atleast_1d(np.asarray(t_s, dtype=float))
    if t.ndim != 1 or t.size < 1 or np.any(np.diff(t) <= 0) or not np.all(np.isfinite(t)):
        raise InputError(f"rate blend t_s = {t_s!r}: need increasing finite times")
    w = np.empty(t.size)
    for k, tk in enumerate(t):
        m = structural_modes_at(vehicle, float(tk))
        n_modes = m.freq_hz.size
        if not (1 <= int(mode) <= n_modes):
            raise InputError(f"rate blend mode = {mode!r}: vehicle {vehicle.name!r} has "
                             f"{n_modes} bending modes")
        s1, s2 = m.slope(np.array([x1, x2]))[int(mode) - 1]
        if abs(s2 - s1) < 1e-9 * max(abs(s1), abs(s2), 1e-12):
            raise InputError(f"rate blend: at t = {tk:g} s mode {mode} has the same slope at "
                             f"{x1} m and {x2} m; no weight cancels it")
        w[k] = -s1 / (s2 - s1)
    return RateBlend(station_m=x2, t_s=tuple(float(x) for x in t),
                     weight=tuple(float(x) for x in w))


def with_rate_blend(vehicle, blend):
    """Copy of ``vehicle`` whose rate measurement is ``blend`` (None: the first gyro only).

    Parameters
    ----------
    vehicle : lvctl.Vehicle
    blend : lvctl.vehicle.RateBlend or None

    Returns
    -------
    lvctl.Vehicle

    Raises
    ------
    InputError
        The second gyro is off the body.
    """
    if blend is not None:
        L = vehicle.geometry.length_m
        if not (0.0 <= blend.station_m <= L):
            raise InputError(f"rate_blend.station_m = {blend.station_m!r}: off the body "
                             f"[0, {L}] m of vehicle {vehicle.name!r}")
    return dataclasses.replace(vehicle,
                               sensors=dataclasses.replace(vehicle.sensors, rate_blend=blend))
