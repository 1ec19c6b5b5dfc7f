"""Rigid-body pitch-plane coefficients over time slices.

The lead's ``rigid_coefficients(vehicle, trajectory, t_s)`` builds a
:class:`RigidCoefficients` from a vehicle; everything else in
:mod:`lvctl.autopilot` works from this object alone.

References
----------
.. [1] Mori, H., "Control system design of flexible-body launch vehicles",
   Control Engineering Practice 7 (1999), eq. 6 and 17-19.
.. [2] Ryan, R. S. & Scoggins, J. R., "The use of wind shears in the design of
   aerospace vehicles", AGARD 1966, eq. 12a-12c.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from lvctl.errors import InputError


def _r(x: object) -> str:
    """Return ``repr`` of a numpy scalar as a plain float."""
    return repr(float(x))


__all__ = ["RigidCoefficients"]

_REQUIRED = ("Z_alpha", "Z_beta", "Z_theta", "mu_alpha", "mu_beta", "V_m_s", "q_Pa")


@dataclass(frozen=True, eq=False)
class RigidCoefficients:
    """Rigid pitch-plane coefficients in lvctl's conventions, one entry per time slice.

    ``z'' = Z_theta*theta + Z_alpha*alpha + Z_beta*beta``,
    ``theta'' = mu_alpha*alpha + mu_beta*beta``, ``alpha = theta - z'/V + alpha_w``.
    Scalars are broadcast to the number of slices; every field is stored as a
    1-D float array.

    Parameters
    ----------
    t_s : array-like
        Flight time of each slice (s), strictly increasing.
    Z_alpha : array-like
        ``q S C_Nalpha / m`` (m/s^2/rad), >= 0.
    Z_beta : array-like
        ``-T_c / m`` (m/s^2/rad), <= 0.
    Z_theta : array-like
        ``(T - X_a) / m``, axial acceleration (m/s^2).
    mu_alpha : array-like
        ``q S C_Nalpha (x_cp - x_cg) / I`` (1/s^2); > 0 is aerodynamically unstable.
    mu_beta : array-like
        ``T_c (x_cg - x_gimbal) / I`` (1/s^2), > 0.
    V_m_s : array-like
        Speed (m/s), > 0.
    q_Pa : array-like
        Dynamic pressure (Pa), >= 0.
    x_cg_m : array-like, optional
        Centre-of-mass station from the gimbal, forward positive (m); needed
        only for an accelerometer away from the centre of mass.

    Raises
    ------
    InputError
        A non-finite value, a length mismatch, ``V <= 0``, ``q < 0``, or a
        sign against lvctl's conventions (``Z_alpha < 0``, ``Z_beta > 0``,
        ``mu_beta <= 0``); the message names the field and the slice time.

    References
    ----------
    Mori (1999), eq. 6; Ryan & Scoggins (1966), eq. 12a-12b.
    """

    t_s: np.ndarray
    Z_alpha: np.ndarray
    Z_beta: np.ndarray
    Z_theta: np.ndarray
    mu_alpha: np.ndarray
    mu_beta: np.ndarray
    V_m_s: np.ndarray
    q_Pa: np.ndarray
    x_cg_m: np.ndarray | None = None

    def __post_init__(self) -> None:
        t = np.atleast_1d(np.asarray(self.t_s, dtype=float))
        if t.ndim != 1:
            raise InputError(f"RigidCoefficients: t_s must be 1-D, got shape {t.shape}")
        if not np.all(np.isfinite(t)):
            raise InputError(f"RigidCoefficients: t_s has a non-finite value {t.tolist()}")
        if t.size > 1 and np.any(np.diff(t) <= 0):
            i = int(np.nonzero(np.diff(t) <= 0)[0][0]) + 1
            raise InputError(
                "RigidCoefficients: t_s must increase strictly, "
                f"got {_r(t[i])} after {_r(t[i - 1])}"
            )
        object.__setattr__(self, "t_s", t)
        n = t.size
        for f in fields(self):
            if f.name == "t_s":
                continue
            v = getattr(self, f.name)
            if v is None:
                continue
            a = np.asarray(v, dtype=float)
            if a.ndim == 0:
                a = np.full(n, float(a))
            a = np.atleast_1d(a)
            if a.shape != (n,):
                raise InputError(
                    f"RigidCoefficients: {f.name} has shape {a.shape}, expected ({n},) like t_s"
                )
            bad = ~np.isfinite(a)
            if bad.any():
                i = int(np.nonzero(bad)[0][0])
                raise InputError(
                    f"RigidCoefficients: {f.name} = {_r(a[i])} at t = {_r(t[i])} s is not finite"
                )
            a = a.copy()
            a.setflags(write=False)
            object.__setattr__(self, f.name, a)
        t.setflags(write=False)
        self._check("V_m_s", self.V_m_s <= 0, "must be > 0")
        self._check("q_Pa", self.q_Pa < 0, "must be >= 0")
        self._check("Z_alpha", self.Z_alpha < 0, "must be >= 0 (Z_alpha = q S C_Nalpha / m)")
        self._check("Z_beta", self.Z_beta > 0, "must be <= 0 (Z_beta = -T_c / m)")
        self._check(
            "mu_beta", (self.mu_beta == 0) & (self.Z_beta == 0),
            ": there is no gimballed thrust at that time (a coast, after burnout, or a "
            "stage that does not gimbal), so the autopilot has no control there to design "
            "or analyse; mu_beta = T_c (x_cg - x_gimbal) / I must be > 0",
        )
        self._check(
            "mu_beta", self.mu_beta <= 0, "must be > 0 (mu_beta = T_c (x_cg - x_gimbal) / I: "
            "a centre of mass at or aft of the gimbal turns the control around)"
        )

    def _check(self, name: str, bad: np.ndarray, what: str) -> None:
        if np.any(bad):
            i = int(np.nonzero(bad)[0][0])
            v = float(getattr(self, name)[i])
            raise InputError(
                f"RigidCoefficients: {name} = {v!r} at t = {_r(self.t_s[i])} s"
                f"{'' if what.startswith(':') else ' '}{what} "
                "in lvctl's conventions (docs/develop.md)"
            )

    def __len__(self) -> int:
        """Return the number of time slices."""
        return int(self.t_s.size)

    def slice(self, index: int) -> RigidCoefficients:
        """Return the coefficients of one time slice as a one-slice object."""
        n = len(self)
        if not -n <= index < n:
            raise InputError(f"RigidCoefficients: slice index {index} outside 0..{n - 1}")
        i = index % n
        kw = {}
        for f in fields(self):
            v = getattr(self, f.name)
            kw[f.name] = None if v is None else v[i : i + 1]
        return RigidCoefficients(**kw)

    @property
    def Lambda(self) -> np.ndarray:
        """``mu_beta*Z_alpha - mu_alpha*Z_beta`` (1/s^4 m): the drift-coupling determinant."""
        return self.mu_beta * self.Z_alpha - self.mu_alpha * self.Z_beta

    def accelerometer_sensitivity(
        self, accelerometer_station_m: float | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Return ``(Z_alpha_acc, Z_beta_acc)``: what an accelerometer senses per alpha and beta.

        At station ``x_a`` the body-normal specific force is
        ``a_acc = Z_alpha*alpha + Z_beta*beta + (x_a - x_cg)*theta''``, so
        ``Z_alpha_acc = Z_alpha + l*mu_alpha`` and ``Z_beta_acc = Z_beta + l*mu_beta``
        with ``l = x_a - x_cg``.

        Parameters
        ----------
        accelerometer_station_m : float, optional
            Body station from the gimbal, forward positive; ``None`` is the centre of mass.

        Returns
        -------
        tuple of ndarray

        Raises
        ------
        InputError
            A station is given but ``x_cg_m`` is not known.
        """
        if accelerometer_station_m is None:
            return self.Z_alpha, self.Z_beta
        xa = float(accelerometer_station_m)
        if not np.isfinite(xa):
            raise InputError(f"accelerometer_station_m = {xa!r} is not finite")
        if self.x_cg_m is None:
            raise InputError(
                "accelerometer_station_m given but RigidCoefficients.x_cg_m is missing: "
                "the lever arm x_acc - x_cg is unknown"
            )
        lever = xa - self.x_cg_m
        return self.Z_alpha + lever * self.mu_alpha, self.Z_beta + lever * self.mu_beta
