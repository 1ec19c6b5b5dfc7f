"""Closed-form design of the rigid-body gains from a target pair.

The monic closed-loop characteristic polynomial ``s^3 + B2 s^2 + B1 s + B0``
(see :func:`lvctl.autopilot.mori_polynomials`) is affine in the equivalent
gains ``(a0, a1, b)`` of angle-of-attack feedback. Matching it to
``(s - r)(s^2 + 2 zeta_c omega_c s + omega_c^2)`` gives three linear equations
in ``(a0, a1, b, r)``; each law adds the fourth:

============== =========================================== ==================
law            fourth equation                              feedback
============== =========================================== ==================
attitude       ``b = 0``                                    gyros only
drift-minimum  ``r = 0`` (``B0 = 0``, Mori eq. 21)          accelerometer
load-relief    ``a0 = (1 - blend) * a0_attitude``           accelerometer
alpha          ``b = b0`` given (Ryan eq. 12d, 16-17)       alpha sensor
============== =========================================== ==================

The accelerometer realises ``b`` through ``g2 = b / (Z_alpha_acc - b*Z_beta_acc)``
with loop factor ``k = 1 + g2*Z_beta_acc = Z_alpha_acc / (Z_alpha_acc - b*Z_beta_acc)``
and physical gains ``a0 = k*a0_eq``, ``a1 = k*a1_eq``. One batched 4x4 solve
covers every slice.

References
----------
.. [1] Mori, H., "Control system design of flexible-body launch vehicles",
   Control Engineering Practice 7 (1999), eq. 20-22.
.. [2] Ryan, R. S. & Scoggins, J. R., "The use of wind shears in the design of
   aerospace vehicles", AGARD 1966, eq. 12-17.
"""

from __future__ import annotations

import dataclasses

from typing import Literal

import numpy as np

from lvctl.autopilot.closed_loop import closed_loop_roots
from lvctl.autopilot.coefficients import RigidCoefficients
from lvctl.autopilot.law import Gains
from lvctl.errors import InputError


def _r(x: object) -> str:
    """Return ``repr`` of a numpy scalar as a plain float."""
    return repr(float(x))


__all__ = ["LAWS", "InfeasibleDesignError", "design_gains", "broadcast_targets", "target_table"]

LAWS = ("attitude", "drift-minimum", "load-relief", "alpha")
Law = Literal["attitude", "drift-minimum", "load-relief", "alpha"]


class InfeasibleDesignError(InputError):
    """The targets cannot be met by the chosen law at some slice."""


def target_table(t_s: object, values: object, *, name: str = "target"):
    """Return a rule ``f(t)`` interpolating a target table linearly, clamped at the ends.

    Parameters
    ----------
    t_s : array-like
        Table times (s), strictly increasing.
    values : array-like
        Target values at ``t_s`` (e.g. ``omega_c`` in rad/s).
    name : str
        Used in error messages.

    Returns
    -------
    callable
        ``f(t) -> ndarray``, usable as ``omega_c=`` or ``zeta_c=``.

    Raises
    ------
    InputError
        Mismatched lengths, non-finite entries, or times not increasing.
    """
    t = np.atleast_1d(np.asarray(t_s, dtype=float))
    v = np.atleast_1d(np.asarray(values, dtype=float))
    if t.ndim != 1 or t.shape != v.shape or t.size == 0:
        raise InputError(f"{name} table: {t.shape} times but {v.shape} values")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(v))):
        raise InputError(f"{name} table has a non-finite entry")
    if np.any(np.diff(t) <= 0):
        i = int(np.nonzero(np.diff(t) <= 0)[0][0]) + 1
        raise InputError(f"{name} table: time {_r(t[i])} s does not increase (row {i + 1})")

    def rule(tq):
        return np.interp(tq, t, v)

    return rule


def broadcast_targets(coeffs: RigidCoefficients, omega_c: object, zeta_c: object):
    """Return ``(omega_c, zeta_c)`` as arrays over the slices of ``coeffs``, validated.

    Parameters
    ----------
    coeffs : RigidCoefficients
    omega_c, zeta_c : float, array-like or callable
        Target natural frequency (rad/s) and damping; a callable is evaluated at
        ``coeffs.t_s``.

    Returns
    -------
    tuple of ndarray

    Raises
    ------
    InputError
        A target that is not finite, ``omega_c <= 0`` or ``zeta_c`` outside (0, 1).
    """
    out = []
    for name, v in (("omega_c", omega_c), ("zeta_c", zeta_c)):
        if callable(v):
            v = v(coeffs.t_s)
        a = np.asarray(v, dtype=float)
        try:
            a = np.broadcast_to(a, coeffs.t_s.shape).astype(float)
        except ValueError:
            raise InputError(
                f"{name} has shape {a.shape}; expected a scalar or {coeffs.t_s.shape}"
            ) from None
        out.append(a)
    w, z = out
    for name, a, bad, what in (
        ("omega_c", w, ~np.isfinite(w) | (w <= 0), "must be finite and > 0 (rad/s)"),
        ("zeta_c", z, ~np.isfinite(z) | (z <= 0) | (z >= 1), "must lie in (0, 1)"),
    ):
        if np.any(bad):
            i = int(np.nonzero(bad)[0][0])
            raise InputError(f"t = {_r(coeffs.t_s[i])} s: {name} = {_r(a[i])} {what}")
    return w, z


def _solve(coeffs, w, z, row, rhs4, what):
    c = coeffs
    n = len(c)
    V = c.V_m_s
    lam_v = c.Lambda / V
    M = np.zeros((n, 4, 4))
    rhs = np.zeros((n, 4))
    M[:, 0, 1] = c.mu_beta
    M[:, 0, 2] = -c.Z_beta / V
    M[:, 0, 3] = 1.0
    rhs[:, 0] = 2 * z * w - c.Z_alpha / V
    M[:, 1, 0] = c.mu_beta
    M[:, 1, 1] = lam_v
    M[:, 1, 2] = c.mu_beta
    M[:, 1, 3] = 2 * z * w
    rhs[:, 1] = w**2 + c.mu_alpha
    M[:, 2, 0] = lam_v
    M[:, 2, 2] = -c.mu_beta * c.Z_theta / V
    M[:, 2, 3] = w**2
    rhs[:, 2] = -c.Z_theta * c.mu_alpha / V
    M[:, 3, :] = row
    rhs[:, 3] = rhs4
    # scale columns so the conditioning test is unit-free
    scale = np.max(np.abs(M), axis=1, keepdims=True)
    scale[scale == 0] = 1.0
    Ms = M / scale
    cond = np.linalg.cond(Ms)
    bad = ~np.isfinite(cond) | (cond > 1e12)
    if np.any(bad):
        i = int(np.nonzero(bad)[0][0])
        raise InfeasibleDesignError(
            f"t = {_r(c.t_s[i])} s: law {what!r} cannot place the pair at omega_c = {_r(w[i])} "
            f"rad/s, zeta_c = {_r(z[i])}: the gains are not determined (condition number "
            f"{cond[i]:.3g}; mu_beta = {_r(c.mu_beta[i])}, Lambda = {_r(c.Lambda[i])})"
        )
    x = np.linalg.solve(Ms, rhs[:, :, None])[:, :, 0] / scale[:, 0, :]
    return x


def _accelerometer(coeffs, x, station, law):
    """Realise the alpha gain with an accelerometer: return a0, a1, g2."""
    za, zb = coeffs.accelerometer_sensitivity(station)
    a0e, a1e, b = x[:, 0], x[:, 1], x[:, 2]
    d = za - b * zb
    tiny = np.abs(za) <= 1e-12 * (np.abs(zb) + np.abs(coeffs.Z_alpha) + 1e-300)
    nob = np.abs(b) <= 1e-12
    blind = tiny & ~nob
    if np.any(blind):
        i = int(np.nonzero(blind)[0][0])
        raise InfeasibleDesignError(
            f"t = {_r(coeffs.t_s[i])} s: law {law!r} needs alpha feedback b = {_r(b[i])} but the "
            f"accelerometer senses Z_alpha_acc = {_r(za[i])} per rad of alpha at this station"
        )
    with np.errstate(divide="ignore", invalid="ignore"):
        g2 = np.where(nob & tiny, 0.0, b / d)
        k = np.where(nob & tiny, 1.0, za / d)
    bad = ~np.isfinite(k) | (k <= 0)
    if np.any(bad):
        i = int(np.nonzero(bad)[0][0])
        raise InfeasibleDesignError(
            f"t = {_r(coeffs.t_s[i])} s: law {law!r} would need 1 + g2*Z_beta = {_r(k[i])} <= 0 "
            f"(alpha gain b = {_r(b[i])}, g2 = {_r(g2[i])} s^2/m, Z_beta_acc = {_r(zb[i])}, "
            f"Z_alpha_acc = {_r(za[i])}): the accelerometer loop would change sign; lower "
            "omega_c or move the accelerometer"
        )
    return k * a0e, k * a1e, g2


def design_gains(
    coeffs: RigidCoefficients,
    *,
    omega_c: object,
    zeta_c: object,
    law: Law,
    accelerometer_station_m: float | None = None,
    blend: float | None = None,
    b0: object | None = None,
    check_tol: float = 1e-6,
) -> Gains:
    """Design rigid-body gains at every slice of ``coeffs`` in closed form.

    Parameters
    ----------
    coeffs : RigidCoefficients
    omega_c : float, array-like or callable
        Target natural frequency of the rigid pair (rad/s), per slice or ``f(t_s)``.
    zeta_c : float, array-like or callable
        Target damping ratio of the pair, in (0, 1).
    law : {"attitude", "drift-minimum", "load-relief", "alpha"}
        See the module docstring.
    accelerometer_station_m : float, optional
        Accelerometer station (m from the gimbal, forward positive); centre of
        mass when omitted.
    blend : float, optional
        ``load-relief`` only: 0 is attitude hold, 1 (default) full load relief
        ``a0 = 0``.
    b0 : float or array-like, optional
        ``alpha`` only: angle-of-attack gain (rad/rad); the drift root follows.
    check_tol : float
        Relative tolerance of the final check that the achieved pair meets the
        targets (guards against ill-conditioned slices).

    Returns
    -------
    Gains
        With the closed-loop roots of the physical gains.

    Raises
    ------
    InputError
        Unknown law, bad targets, or options for the wrong law.
    InfeasibleDesignError
        The gains are not determined at a slice, or the accelerometer loop
        ``1 + g2*Z_beta`` would change sign; the message names the slice time.

    References
    ----------
    Mori (1999), eq. 20-22 (drift minimum ``B0 = 0``, load relief ``a0 = 0``);
    Ryan & Scoggins (1966), eq. 13-17.
    """
    if law not in LAWS:
        raise InputError(f"law = {law!r}; expected one of {list(LAWS)}")
    if blend is not None and law != "load-relief":
        raise InputError(f"blend is an option of law 'load-relief', not {law!r}")
    if b0 is not None and law != "alpha":
        raise InputError(f"b0 is an option of law 'alpha', not {law!r}")
    if law == "alpha" and b0 is None:
        raise InputError("law 'alpha' needs b0 (the angle-of-attack gain)")
    if law in ("attitude", "alpha") and accelerometer_station_m is not None:
        raise InputError(f"law {law!r} uses no accelerometer; drop accelerometer_station_m")
    w, z = broadcast_targets(coeffs, omega_c, zeta_c)
    n = len(coeffs)
    g2 = np.zeros(n)
    bgain = np.zeros(n)
    if law == "attitude":
        x = _solve(coeffs, w, z, [0, 0, 1, 0], 0.0, law)
        a0, a1 = x[:, 0], x[:, 1]
    elif law == "alpha":
        bb = np.broadcast_to(np.asarray(b0, dtype=float), (n,))
        if not np.all(np.isfinite(bb)):
            raise InputError(f"b0 = {b0!r} is not finite")
        x = _solve(coeffs, w, z, [0, 0, 1, 0], bb, law)
        a0, a1, bgain = x[:, 0], x[:, 1], bb.copy()
    elif law == "drift-minimum":
        x = _solve(coeffs, w, z, [0, 0, 0, 1], 0.0, law)
        x[:, 3] = 0.0
        a0, a1, g2 = _accelerometer(coeffs, x, accelerometer_station_m, law)
    else:
        bl = 1.0 if blend is None else float(blend)
        if not (np.isfinite(bl) and 0.0 <= bl <= 1.0):
            raise InputError(f"blend = {blend!r} must lie in [0, 1]")
        xa = _solve(coeffs, w, z, [0, 0, 1, 0], 0.0, "attitude")
        x = _solve(coeffs, w, z, [1, 0, 0, 0], (1.0 - bl) * xa[:, 0], law)
        if bl == 1.0:
            x[:, 0] = 0.0
        a0, a1, g2 = _accelerometer(coeffs, x, accelerometer_station_m, law)
        if bl == 1.0:
            a0 = np.zeros(n)
    g = Gains(
        a0=a0,
        a1_s=a1,
        g2_s2_per_m=g2,
        b0=bgain,
        t_s=coeffs.t_s,
        law=law,
        accelerometer_station_m=accelerometer_station_m,
        omega_c_rad_s=w,
        zeta_c=z,
    )
    g = dataclasses.replace(g, roots=closed_loop_roots(coeffs, g))
    bad = (np.abs(g.omega_rad_s - w) > check_tol * w) | (np.abs(g.zeta - z) > check_tol)
    if np.any(bad):
        i = int(np.nonzero(bad)[0][0])
        raise InfeasibleDesignError(
            f"t = {_r(coeffs.t_s[i])} s: law {law!r} reached "
            f"omega = {_r(g.omega_rad_s[i])} rad/s, "
            f"zeta = {_r(g.zeta[i])} instead of {_r(w[i])}, {_r(z[i])}: "
            "the slice is ill-conditioned"
        )
    return g
