"""What differs between the runs of one flight: dispersions, winds, failures, margins.

References
----------
.. [1] Hanson, J. M. and Beard, B. B. (2010), "Applying Monte Carlo simulation to launch
   vehicle design and requirements analysis", NASA TP-2010-216447 (dispersed runs).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from lvctl.errors import InputError

__all__ = ["RunSet"]


@dataclass(frozen=True, eq=False)
class RunSet:
    """What differs between the runs of one :func:`fly` (every array has the run axis last).

    Attributes
    ----------
    n : int
        Number of runs.
    p_scale, p_offset : ndarray, shape (n_par, n), optional
        Factors and offsets on the flexible model's parameters (dispersions).
    mass_scale, thrust_scale, isp_scale, cn_scale : ndarray, shape (n,)
        Lift-off mass, thrust, specific impulse and ``C_N_alpha`` factors.
    misalign_rad : ndarray, shape (n,)
        Thrust misalignment (pitch plane).
    rate_limit_scale : ndarray, shape (n,)
        Factor on the actuator rate limit.
    stuck_at_s : ndarray, shape (n,)
        Actuator stuck from this time (inf: never).
    engine_out_at_s, engine_out_thrust_loss, engine_out_control_loss : ndarray, shape (n,)
        An engine out: from this time the thrust and the gimballed (control) thrust drop by
        these fractions.
    sensor_bias : ndarray, shape (4, n)
        Biases of ``theta_gyro`` (rad), ``q_gyro`` (rad/s), ``a_acc`` (m/s^2), ``alpha``.
    sensor_noise : ndarray, shape (4, n)
        Standard deviations of white noise per sample on the same measurements.
    gain_factor : ndarray, shape (n,)
        Factor on the actuator command from ``margin_from_s`` (time-domain margins).
    extra_delay_s : ndarray, shape (n,)
        Pure delay added to the command from ``margin_from_s``.
    margin_from_s : ndarray, shape (n,)
        When the gain factor and extra delay start (0: the whole flight).
    kick_rad : ndarray, shape (n,)
        An attitude-command pulse of this size over ``kick_duration_s`` from
        ``margin_from_s`` (excites the loop for the time-domain margins).
    kick_duration_s : float
    wind_altitude_m : ndarray, shape (n_alt,), optional
        Altitudes of the wind profiles.
    wind_m_s : ndarray, shape (n_alt, n), optional
        In-plane wind of each run (positive uprange: a headwind); None: calm.
    gust_m_s : ndarray, shape (n_t, n), optional
        Wind added at the samples (gusts, turbulence in flight time).
    crosswind_m_s : ndarray, shape (n_alt, n), optional
        Crosswind of each run along ``+y`` (docs/conventions.md) on ``wind_altitude_m``,
        flown by the yaw plane of a three-axis plan (``FlightOptions(axes="all")``); None:
        none. A pitch-only plan ignores it.
    crosswind_gust_m_s : ndarray, shape (n_t, n), optional
        Crosswind added at the samples (three-axis plans).
    roll_torque_Nm : ndarray, shape (n,)
        Disturbance roll torque (about ``+x``) from ``roll_torque_from_s`` (three-axis plans).
    roll_misalign_rad : ndarray, shape (n,)
        Thrust misalignment in roll (three-axis plans): the gimballed engines' thrust
        tilted tangentially by this angle over the whole flight, a roll torque
        ``T_c r_bar epsilon_r`` (the torque of a roll deflection ``epsilon_r``), the roll
        plane's counterpart of ``misalign_rad``.
    roll_torque_from_s : ndarray, shape (n,)
        When the roll torque starts (0: the whole flight).
    seed : int
        Seed of the sensor noise.
    run_id : ndarray of int, shape (n,)
        Index of each run in its whole set (default ``0 .. n-1``): the sensor noise of a
        run is drawn from ``(seed, run_id)``, so it does not depend on how the runs are
        cut into chunks.
    """

    n: int = 1
    p_scale: np.ndarray | None = None
    p_offset: np.ndarray | None = None
    mass_scale: np.ndarray | None = None
    thrust_scale: np.ndarray | None = None
    isp_scale: np.ndarray | None = None
    cn_scale: np.ndarray | None = None
    misalign_rad: np.ndarray | None = None
    rate_limit_scale: np.ndarray | None = None
    stuck_at_s: np.ndarray | None = None
    engine_out_at_s: np.ndarray | None = None
    engine_out_thrust_loss: np.ndarray | None = None
    engine_out_control_loss: np.ndarray | None = None
    sensor_bias: np.ndarray | None = None
    sensor_noise: np.ndarray | None = None
    gain_factor: np.ndarray | None = None
    extra_delay_s: np.ndarray | None = None
    margin_from_s: np.ndarray | None = None
    kick_rad: np.ndarray | None = None
    kick_duration_s: float = 0.5
    wind_altitude_m: np.ndarray | None = None
    wind_m_s: np.ndarray | None = None
    gust_m_s: np.ndarray | None = None
    seed: int = 0
    crosswind_m_s: np.ndarray | None = None
    crosswind_gust_m_s: np.ndarray | None = None
    roll_torque_Nm: np.ndarray | None = None
    roll_torque_from_s: np.ndarray | None = None
    roll_misalign_rad: np.ndarray | None = None
    run_id: np.ndarray | None = None

    _ONES = ("mass_scale", "thrust_scale", "isp_scale", "cn_scale", "rate_limit_scale",
             "gain_factor")
    _ZEROS = ("misalign_rad", "engine_out_thrust_loss", "engine_out_control_loss",
              "extra_delay_s", "margin_from_s", "kick_rad", "roll_torque_Nm",
              "roll_torque_from_s", "roll_misalign_rad")
    _INF = ("stuck_at_s", "engine_out_at_s")

    def __post_init__(self):
        n = int(self.n)
        if n < 1:
            raise InputError(f"RunSet: n = {self.n!r} must be >= 1")
        for name in self._ONES + self._ZEROS + self._INF:
            v = getattr(self, name)
            fill = 1.0 if name in self._ONES else (0.0 if name in self._ZEROS else math.inf)
            arr = np.full(n, fill) if v is None else np.broadcast_to(
                np.asarray(v, dtype=float), (n,)).copy()
            if name not in self._INF and not np.all(np.isfinite(arr)):
                raise InputError(f"RunSet: {name} must be finite")
            object.__setattr__(self, name, arr)
        for name in ("sensor_bias", "sensor_noise"):
            v = getattr(self, name)
            arr = np.zeros((4, n)) if v is None else np.broadcast_to(
                np.asarray(v, dtype=float).reshape(4, -1), (4, n)).copy()
            object.__setattr__(self, name, arr)
        rid = np.arange(n) if self.run_id is None else np.asarray(self.run_id, dtype=int)
        if rid.shape != (n,):
            raise InputError(f"RunSet: run_id must have {n} entries")
        object.__setattr__(self, "run_id", rid)
        if self.wind_m_s is not None:
            w = np.asarray(self.wind_m_s, dtype=float)
            h = np.asarray(self.wind_altitude_m, dtype=float)
            if w.ndim == 1:
                w = np.repeat(w[:, None], n, axis=1)
            if h.ndim != 1 or w.shape != (h.size, n) or np.any(np.diff(h) <= 0):
                raise InputError(f"RunSet: wind_m_s must be (n_alt, {n}) over increasing "
                                 f"wind_altitude_m, got {w.shape} over {h.shape}")
            object.__setattr__(self, "wind_m_s", w)
            object.__setattr__(self, "wind_altitude_m", h)
        if self.crosswind_m_s is not None:
            w = np.asarray(self.crosswind_m_s, dtype=float)
            h = np.asarray(self.wind_altitude_m if self.wind_altitude_m is not None else [],
                           dtype=float)
            if w.ndim == 1:
                w = np.repeat(w[:, None], n, axis=1)
            if h.ndim != 1 or w.shape != (h.size, n) or h.size < 2 or np.any(np.diff(h) <= 0) \
                    or not np.all(np.isfinite(w)):
                raise InputError(f"RunSet: crosswind_m_s must be finite (n_alt, {n}) over "
                                 f"increasing wind_altitude_m, got {w.shape} over {h.shape}")
            object.__setattr__(self, "crosswind_m_s", w)
            object.__setattr__(self, "wind_altitude_m", h)

    def take(self, idx) -> RunSet:
        """The runs ``idx`` (for chunks on several workers)."""
        idx = np.asarray(idx)
        kw = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name == "n":
                kw["n"] = int(idx.size)
            elif isinstance(v, np.ndarray) and f.name not in ("wind_altitude_m",):
                kw[f.name] = v[..., idx]
            else:
                kw[f.name] = v
        return RunSet(**kw)
