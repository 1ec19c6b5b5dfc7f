"""The sign-off's sampled open loops of a vehicle, a gain schedule and a filter file, for export.

:func:`signoff_loops` builds the nominal loops exactly as
:func:`lvctl.signoff.vehicle_signoff` (``lvctl stability``) does: the filter file's
sensor blend applied to the vehicle, the flexible plant at the slices
(:func:`lvctl.models.linear_models`, no load outputs), the exact ZOH plant and the
bilinear filters at the control period with the file's prewarp
(:func:`lvctl.signoff.loops.sampled_loops`), broken at ``beta_cmd`` (input ``v``, output
``L``, closed loop ``L / (1 + L)``). :func:`lvctl.models.write_linear_models` writes
them (discrete, ``sample_time_s`` the control period).

References
----------
Mori (1999), section 5, eq. 26 and Fig. 5 (the sampled loop, bilinear filters).
"""

from __future__ import annotations

import math

import numpy as np

from lvctl.design.filter_file import FilterFile
from lvctl.errors import InputError
from lvctl.models import linear_models, slice_data
from lvctl.signoff.loops import SampledLoops, sampled_loops
from lvctl.signoff.options import SignoffOptions

__all__ = ["signoff_loops"]


def signoff_loops(vehicle, gains, t_s, *, filter_file: FilterFile | None = None,
                  sample_time_s: float | None = None, delay_s: float = 0.0, trajectory=None,
                  n_modes: int | None = None, slosh: bool = True) -> SampledLoops:
    """The nominal sampled open loops the sign-off checks, at the slices ``t_s``.

    Parameters
    ----------
    vehicle : lvctl.Vehicle
    gains : GainSchedule, Gains or array_like (n, 4)
        Autopilot gains (a schedule is read at ``t_s``).
    t_s : array_like
        Slice times, s.
    filter_file : FilterFile, optional
        Forward and channel filters, prewarp and sensor blend; None: no filter.
    sample_time_s : float, optional
        Control period (default: the filter file's, else
        :attr:`lvctl.signoff.SignoffOptions.sample_time_s`, as ``lvctl stability``).
    delay_s : float
        Computation delay, s.
    trajectory : optional
        Trajectory of the slices (default: the vehicle's nominal).
    n_modes : int, optional
        Bending modes kept (default: the vehicle's).
    slosh : bool
        Keep the slosh masses.

    Returns
    -------
    lvctl.signoff.loops.SampledLoops

    Raises
    ------
    InputError
        Bad times or period, a filter section above the Nyquist limit of the period.

    References
    ----------
    Mori (1999), section 5 and eq. 26.
    """
    ff = filter_file
    t = np.atleast_1d(np.asarray(t_s, dtype=float))
    if t.size < 1 or not np.all(np.isfinite(t)):
        raise InputError(f"signoff_loops: slice times {t_s!r} must be finite")
    T = sample_time_s if sample_time_s is not None else (
        ff.sample_time_s if ff is not None and ff.sample_time_s else SignoffOptions.sample_time_s)
    if isinstance(T, bool) or not isinstance(T, (int, float)) or not math.isfinite(T) or T <= 0:
        raise InputError(f"signoff_loops: sample_time_s = {T!r} must be a finite number > 0")
    if ff is not None:
        ff.check_sampling(T)
        vehicle = ff.flown_on(vehicle)
    sd = slice_data(vehicle, t, n_modes=n_modes, slosh=slosh, loads=False, trajectory=trajectory)
    return sampled_loops(linear_models(sd), gains,
                         filter=ff.forward_filter() if ff is not None else None,
                         channel_filters=ff.channel_filters() if ff is not None else None,
                         sample_time_s=float(T), delay_s=delay_s,
                         prewarp_hz=ff.prewarp_hz if ff is not None else None)
