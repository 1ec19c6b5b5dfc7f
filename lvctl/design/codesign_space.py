"""Search space and result of the schedule + filter co-design.

See :mod:`lvctl.design.codesign`.

References
----------
Mori (1999), section 5, Fig. 6; Jang et al. (Ares-I).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvctl.errors import InputError

__all__ = ["CodesignSpace", "CodesignResult"]


@dataclass(frozen=True)
class CodesignSpace:
    """What the co-design searches besides the filter template.

    Attributes
    ----------
    knots_t_s : tuple of float
        Times of the ``omega_c`` (and ``zeta_c``) table, increasing.
    omega_bounds_rad_s : tuple of float
        Bounds of ``omega_c`` at every knot.
    zeta_bounds : tuple of float
        Bounds of ``zeta_c``.
    zeta_per_knot : bool
        One ``zeta_c`` per knot (else one for the flight).
    accel_corner_bounds_hz : tuple of float or None
        Search the first-order accelerometer low-pass corner in these bounds (log);
        ``None`` keeps the fixed channel filters.
    rate_lowpass_bounds_hz : tuple of float or None
        Search a second-order low-pass on the rate gyro (Ryan's rate-gyro filter)
        with its frequency in these bounds (log) and damping in
        ``rate_damping_bounds``; ``None``: none.
    rate_damping_bounds : tuple of float
    """

    knots_t_s: tuple[float, ...]
    omega_bounds_rad_s: tuple[float, float] = (0.4, 1.4)
    zeta_bounds: tuple[float, float] = (0.35, 0.85)
    zeta_per_knot: bool = False
    accel_corner_bounds_hz: tuple[float, float] | None = (0.003, 0.05)
    rate_lowpass_bounds_hz: tuple[float, float] | None = None
    rate_damping_bounds: tuple[float, float] = (0.3, 1.0)

    def __post_init__(self):
        k = np.asarray(self.knots_t_s, dtype=float)
        if k.ndim != 1 or k.size < 1 or np.any(np.diff(k) <= 0) or not np.all(np.isfinite(k)):
            raise InputError(f"CodesignSpace: knots_t_s={self.knots_t_s!r} must be finite and "
                             "increasing")
        for name in ("omega_bounds_rad_s", "zeta_bounds", "accel_corner_bounds_hz",
                     "rate_lowpass_bounds_hz", "rate_damping_bounds"):
            b = getattr(self, name)
            if b is not None and not (0 < b[0] < b[1] and np.isfinite(b[1])):
                raise InputError(f"CodesignSpace: {name}={b!r} must be 0 < lo < hi")
        if self.zeta_bounds[1] >= 1:
            raise InputError(f"CodesignSpace: zeta_bounds={self.zeta_bounds!r} must be < 1")

    @property
    def n_schedule(self) -> int:
        """Number of schedule coordinates (``omega_c`` knots, ``zeta_c``, corner)."""
        n = len(self.knots_t_s)
        return (n + (n if self.zeta_per_knot else 1)
                + (self.accel_corner_bounds_hz is not None)
                + 2 * (self.rate_lowpass_bounds_hz is not None))

    def bounds(self) -> list[tuple[float, float]]:
        """Search bounds of the schedule coordinates (the corner as log10)."""
        n = len(self.knots_t_s)
        b = [tuple(self.omega_bounds_rad_s)] * n
        b += [tuple(self.zeta_bounds)] * (n if self.zeta_per_knot else 1)
        if self.accel_corner_bounds_hz is not None:
            b.append(tuple(np.log10(self.accel_corner_bounds_hz)))
        if self.rate_lowpass_bounds_hz is not None:
            b += [tuple(np.log10(self.rate_lowpass_bounds_hz)), tuple(self.rate_damping_bounds)]
        return b

    def decode(self, u) -> tuple[np.ndarray, np.ndarray, float | None]:
        """``(omega_c at knots, zeta_c at knots, accelerometer corner or None)``."""
        n = len(self.knots_t_s)
        w = np.asarray(u[:n], dtype=float)
        nz = n if self.zeta_per_knot else 1
        z = np.broadcast_to(np.asarray(u[n:n + nz], dtype=float), (n,)).copy()
        fc = float(10 ** u[n + nz]) if self.accel_corner_bounds_hz is not None else None
        return w, z, fc

    def rate_lowpass(self, u) -> tuple[float, float] | None:
        """``(freq_hz, damping)`` of the rate-gyro low-pass, or None."""
        if self.rate_lowpass_bounds_hz is None:
            return None
        i = self.n_schedule - 2
        return float(10 ** u[i]), float(u[i + 1])


@dataclass(frozen=True)
class CodesignResult:
    """Result of :func:`codesign`.

    Attributes
    ----------
    knots_t_s, omega_c_rad_s, zeta_c : ndarray
        The schedule target table (for ``lvctl schedule --t-table --omega-c --zeta-c``).
    accel_corner_hz : float or None
        Accelerometer low-pass corner (``None``: the fixed channel filters were used).
    rate_lowpass : tuple of float or None
        ``(freq_hz, damping)`` of the rate-gyro low-pass (``None``: not searched).
    filter_params : dict
        Template parameters of the forward filter.
    filter : control.TransferFunction
    worst_slack : float
        Over every slice x dispersion on the design grid (>= 0: every check met).
    slack_per_loop : ndarray
    stable : ndarray of bool
    n_evaluations : int
    stopped : str
        Empty when the search ran its budget of generations; else why it stopped early
        (``"time budget"``, ``"interrupted"``): the result is the best point found so far.
    interrupt : BaseException or None
        The interrupt (Ctrl-C, SIGTERM) that stopped the search, for the caller to
        re-raise once the best design is saved.
    """

    knots_t_s: np.ndarray
    omega_c_rad_s: np.ndarray
    zeta_c: np.ndarray
    accel_corner_hz: float | None
    rate_lowpass: tuple[float, float] | None
    filter_params: dict
    filter: object
    worst_slack: float
    slack_per_loop: np.ndarray
    stable: np.ndarray
    n_evaluations: int
    stopped: str = ""
    interrupt: BaseException | None = None

    def omega_rule(self):
        """``omega_c(t)``: linear between the knots, constant outside."""
        return lambda t: np.interp(t, self.knots_t_s, self.omega_c_rad_s)

    def zeta_rule(self):
        """``zeta_c(t)``: linear between the knots, constant outside."""
        return lambda t: np.interp(t, self.knots_t_s, self.zeta_c)
