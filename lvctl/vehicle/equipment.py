"""Vehicle-file schema, equipment: slosh tanks, actuator, sensors, load stations.

Part of the vehicle-file schema (:mod:`lvctl.vehicle.schema` holds geometry, stages,
aerodynamics and structure); validated the same way.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvctl.vehicle._reader import MODE_DAMPING, Problems
from lvctl.vehicle.schema import _f, _opt, _same_length

__all__ = ["Slosh", "Actuator", "RateBlend", "Sensors", "LoadStation", "MAX_BLEND_WEIGHT"]

#: Largest weight |w| of a blended rate gyro (here and in a filter file's
#: ``[rate_blend]``): a weight beyond the two gyros extrapolates their slopes and
#: multiplies each gyro's noise by |w|; beyond 5 the blend measures noise, not rate.
MAX_BLEND_WEIGHT = 5.0


@dataclass(frozen=True)
class Slosh:
    """A pendulum / spring-mass slosh model of one tank versus flight time."""

    name: str = _f()
    t_s: tuple[float, ...] = _f(increasing=True, nonnegative=True)
    mass_kg: tuple[float, ...] = _f(nonnegative=True)
    station_m: tuple[float, ...] = _f()
    freq_hz: tuple[float, ...] = _f(positive=True)
    damping: tuple[float, ...] = _f(**MODE_DAMPING)

    def _check(self, path: str, problems: Problems) -> None:
        _same_length(self, ("t_s", "mass_kg", "station_m", "freq_hz", "damping"), path, problems)


@dataclass(frozen=True)
class Actuator:
    """Third-order thrust-vector-control servo (Sleeper): a lag and an oscillatory pair.

    ``beta/beta_c = K_r w_e^2 / ((s + K_r)(s^2 + 2 zeta_e w_e s + w_e^2))``.
    """

    lag_rate_per_s: float = _f(positive=True)
    freq_hz: float = _f(positive=True)
    damping: float = _f(min=0.0, max=2.0)
    position_limit_rad: float = _f(positive=True)
    rate_limit_rad_s: float = _f(positive=True)

    def _check(self, path: str, problems: Problems) -> None:
        # an undamped servo (damping 0) has its oscillatory pair on the imaginary axis:
        # every loop through it is at best marginally stable, its frequency response is
        # infinite at freq_hz and no margin is defined; flown servos have 0.02 (Saturn V,
        # Sleeper) to 0.7, so 0 is a missing value, not a design
        if self.damping == 0.0:
            problems.add(f"{path}.damping", "0 is an undamped servo (poles on the imaginary "
                         "axis: no loop through it has a margin); give the servo's damping, "
                         "0.02 to 0.7 in flown TVC actuators", self.damping)


@dataclass(frozen=True)
class RateBlend:
    """A second rate gyro blended with the first by the flight software.

    The rate measurement is ``q = (1 - w(t)) q_1 + w(t) q_2``: ``q_1`` from the gyro at
    ``Sensors.rate_gyro_m``, ``q_2`` from the one at ``station_m``, the weight
    interpolated linearly in ``t_s`` (held at the ends). Both gyros see the same rigid
    rate, so the blend changes only what each bending mode contributes (its slope).
    """

    station_m: float = _f()
    t_s: tuple[float, ...] = _f(increasing=True, nonnegative=True)
    weight: tuple[float, ...] = _f(min=-MAX_BLEND_WEIGHT, max=MAX_BLEND_WEIGHT)

    def _check(self, path: str, problems: Problems) -> None:
        _same_length(self, ("t_s", "weight"), path, problems)

    def weight_at(self, t_s) -> np.ndarray:
        """Weight of the second gyro at flight times ``t_s``."""
        return np.interp(np.asarray(t_s, dtype=float), self.t_s, self.weight)


@dataclass(frozen=True)
class Sensors:
    """Sensor stations (and an optional blend of a second rate gyro)."""

    attitude_gyro_m: float = _f()
    rate_gyro_m: float = _f()
    accelerometer_m: float = _f()
    rate_blend: RateBlend | None = _opt()


@dataclass(frozen=True)
class LoadStation:
    """A station where bending moments are wanted."""

    name: str = _f()
    station_m: float = _f()

