"""The rigid pitch loop closed by the control law.

States ``(theta, theta_dot, z_dot)``, input ``alpha_w``, outputs
``z_ddot_over_V, alpha, beta``. The algebraic loop of the accelerometer
(``a_acc`` contains ``Z_beta_acc*beta``) is solved exactly: with
``k = 1 + g2*Z_beta_acc`` the law is equivalent to angle-of-attack feedback
``beta = -(a0/k*theta + a1/k*theta' + (b0 + g2*Z_alpha_acc)/k*alpha)``.

References
----------
.. [1] Mori, H., "Control system design of flexible-body launch vehicles",
   Control Engineering Practice 7 (1999), eq. 18-22, Fig. 5.
.. [2] Ryan, R. S. & Scoggins, J. R., "The use of wind shears in the design of
   aerospace vehicles", AGARD 1966, eq. 12-13.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from lvctl.autopilot.coefficients import RigidCoefficients
from lvctl.autopilot.law import Gains
from lvctl.errors import InputError

__all__ = [
    "STATES",
    "OUTPUTS",
    "EffectiveGains",
    "MoriPolynomials",
    "effective_gains",
    "mori_polynomials",
    "closed_loop_matrices",
    "closed_loop_roots",
    "rigid_closed_loop",
    "order_roots",
]

STATES = ("theta", "theta_dot", "z_dot")
OUTPUTS = ("z_ddot_over_V", "alpha", "beta")


def _station(gains: Gains, accelerometer_station_m: float | None) -> float | None:
    return (
        gains.accelerometer_station_m
        if accelerometer_station_m is None
        else accelerometer_station_m
    )


def _check_sizes(coeffs: RigidCoefficients, gains: Gains) -> None:
    if len(gains) != len(coeffs) and 1 not in (len(gains), len(coeffs)):
        raise InputError(
            f"gains have {len(gains)} slices but the coefficients {len(coeffs)}: "
            "give one gain set or one per slice"
        )


@dataclass(frozen=True, eq=False)
class EffectiveGains:
    """The law reduced to angle-of-attack feedback ``beta = -(a0*theta + a1*theta' + b*alpha)``.

    Attributes
    ----------
    a0, a1_s, b : ndarray
        Equivalent gains (``a0/k``, ``a1/k``, ``(b0 + g2*Z_alpha_acc)/k``).
    k : ndarray
        Algebraic-loop factor ``1 + g2*Z_beta_acc``.
    """

    a0: np.ndarray
    a1_s: np.ndarray
    b: np.ndarray
    k: np.ndarray


def effective_gains(
    coeffs: RigidCoefficients, gains: Gains, *, accelerometer_station_m: float | None = None
) -> EffectiveGains:
    """Reduce accelerometer feedback to equivalent angle-of-attack feedback.

    Parameters
    ----------
    coeffs : RigidCoefficients
    gains : Gains
        One slice, or one per slice of ``coeffs``.
    accelerometer_station_m : float, optional
        Overrides ``gains.accelerometer_station_m``.

    Returns
    -------
    EffectiveGains

    Raises
    ------
    InputError
        ``1 + g2*Z_beta_acc`` vanishes (the loop is singular).

    References
    ----------
    Ryan & Scoggins (1966), section V.A ("easy to equate accelerometer feedback
    to angle-of-attack feedback").
    """
    _check_sizes(coeffs, gains)
    za, zb = coeffs.accelerometer_sensitivity(_station(gains, accelerometer_station_m))
    k = 1.0 + gains.g2_s2_per_m * zb
    bad = np.abs(k) < 1e-12
    if np.any(bad):
        i = int(np.nonzero(bad)[0][0])
        t = np.broadcast_to(coeffs.t_s, k.shape)[i]
        raise InputError(
            f"t = {t!r} s: 1 + g2*Z_beta = {float(k[i])!r}: the accelerometer loop is singular"
        )
    return EffectiveGains(
        a0=gains.a0 / k,
        a1_s=gains.a1_s / k,
        b=(gains.b0 + gains.g2_s2_per_m * za) / k,
        k=k,
    )


@dataclass(frozen=True, eq=False)
class MoriPolynomials:
    """Coefficients of the rigid closed-loop transfer functions per unit ``alpha_w'``.

    Rows are slices, columns descending powers of ``s`` (numpy / ``control``
    order). The denominator is monic: ``den = [1, B2, B1, B0]`` (Mori's
    ``B3 s^3 + B2 s^2 + B1 s + B0`` divided by ``B3``). Per unit ``alpha_w``
    each transfer function gains a factor ``s``.

    Attributes
    ----------
    den : ndarray, shape (n, 4)
        ``[1, B2, B1, B0]``; ``B0 = 0`` is the drift-minimum condition (eq. 21).
    z_ddot_over_V : ndarray, shape (n, 3)
        Numerator of ``(z''/V) / alpha_w'`` (equivalently ``(z'/V) / alpha_w``),
        eq. 20; its constant term equals ``B0``.
    alpha, beta : ndarray, shape (n, 3)
        Numerators of ``alpha / alpha_w'`` and ``beta / alpha_w'`` (eq. 22); their
        constant terms are ``mu_beta*a0/k`` and ``-mu_alpha*a0/k``, zero for load
        relief ``a0 = 0``.

    References
    ----------
    Mori (1999), eq. 20-22.
    """

    den: np.ndarray
    z_ddot_over_V: np.ndarray
    alpha: np.ndarray
    beta: np.ndarray


def mori_polynomials(
    coeffs: RigidCoefficients, gains: Gains, *, accelerometer_station_m: float | None = None
) -> MoriPolynomials:
    """Return the closed-form numerator and denominator coefficients (Mori eq. 20, 22).

    Parameters
    ----------
    coeffs : RigidCoefficients
    gains : Gains
    accelerometer_station_m : float, optional
        Overrides ``gains.accelerometer_station_m``.

    Returns
    -------
    MoriPolynomials

    Notes
    -----
    With ``n = Z_alpha - Z_beta*b``, ``m = mu_alpha - mu_beta*b`` and
    ``Lambda = mu_beta*Z_alpha - mu_alpha*Z_beta`` (equivalent gains ``a0, a1, b``)::

        B2 = mu_beta*a1 + n/V
        B1 = mu_beta*a0 - m + a1*Lambda/V
        B0 = (a0*Lambda + m*Z_theta)/V

    In physical gains at any accelerometer station,
    ``V k B0 = (a0 - g2*Z_theta)*Lambda + Z_theta*(mu_alpha - mu_beta*b0)``;
    Mori's eq. 21 is this times -1 with his sign of ``beta`` (his ``Z_beta = +T_c/M``,
    so his ``Lambda`` is minus ours).

    References
    ----------
    Mori (1999), eq. 20-22; Ryan & Scoggins (1966), eq. 13.
    """
    e = effective_gains(coeffs, gains, accelerometer_station_m=accelerometer_station_m)
    c = coeffs
    V = c.V_m_s
    lam = c.Lambda
    n = c.Z_alpha - c.Z_beta * e.b
    m = c.mu_alpha - c.mu_beta * e.b
    b2 = c.mu_beta * e.a1_s + n / V
    b1 = c.mu_beta * e.a0 - m + e.a1_s * lam / V
    b0 = (e.a0 * lam + m * c.Z_theta) / V
    ones = np.ones_like(b0)
    return MoriPolynomials(
        den=np.stack([ones, b2, b1, b0], axis=-1),
        z_ddot_over_V=np.stack([n / V * ones, lam * e.a1_s / V, b0], axis=-1),
        alpha=np.stack([ones, c.mu_beta * e.a1_s, c.mu_beta * e.a0], axis=-1),
        beta=-np.stack([e.b * ones, c.mu_alpha * e.a1_s, c.mu_alpha * e.a0], axis=-1),
    )


def closed_loop_matrices(
    coeffs: RigidCoefficients, gains: Gains, *, accelerometer_station_m: float | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Return stacked closed-loop ``(A, B, C, D)`` over slices.

    Built from the equations of motion and the law in physical gains, the
    accelerometer's algebraic loop solved per slice.

    Parameters
    ----------
    coeffs : RigidCoefficients
    gains : Gains
    accelerometer_station_m : float, optional
        Overrides ``gains.accelerometer_station_m``.

    Returns
    -------
    A : ndarray, shape (n, 3, 3)
    B : ndarray, shape (n, 3, 1)
    C : ndarray, shape (n, 3, 3)
    D : ndarray, shape (n, 3, 1)

    References
    ----------
    Mori (1999), eq. 6, 18-19, Fig. 5.
    """
    _check_sizes(coeffs, gains)
    c = coeffs
    za, zb = c.accelerometer_sensitivity(_station(gains, accelerometer_station_m))
    a0, a1, g2, b0 = gains.a0, gains.a1_s, gains.g2_s2_per_m, gains.b0
    V = c.V_m_s
    shape = np.broadcast(a0, V).shape
    n = shape[0]
    one = np.ones(n)
    zero = np.zeros(n)
    # alpha = C_a x + D_a w
    C_a = np.stack([one, zero, -1.0 / V * one], axis=-1)
    D_a = one
    k = 1.0 + g2 * zb
    if np.any(np.abs(k) < 1e-12):
        i = int(np.nonzero(np.abs(np.broadcast_to(k, shape)) < 1e-12)[0][0])
        raise InputError(
            f"t = {float(np.broadcast_to(c.t_s, shape)[i])!r} s: 1 + g2*Z_beta vanishes: "
            "the accelerometer loop is singular"
        )
    # beta = C_b x + D_b w, from beta = -(a0 th + a1 th' + b0 alpha + g2 (za alpha + zb beta))
    balpha = (b0 + g2 * za) * one
    C_b = (
        -(np.stack([a0 * one, a1 * one, zero], axis=-1) + balpha[:, None] * C_a)
        / (k * one)[:, None]
    )
    D_b = -balpha * D_a / (k * one)
    mua, mub = c.mu_alpha * one, c.mu_beta * one
    Za, Zb, Zt = c.Z_alpha * one, c.Z_beta * one, c.Z_theta * one
    row_q = mua[:, None] * C_a + mub[:, None] * C_b
    row_z = (
        Zt[:, None] * np.stack([one, zero, zero], axis=-1) + Za[:, None] * C_a + Zb[:, None] * C_b
    )
    A = np.stack([np.stack([zero, one, zero], axis=-1), row_q, row_z], axis=1)
    B = np.stack([zero, mua * D_a + mub * D_b, Za * D_a + Zb * D_b], axis=-1)[:, :, None]
    C = np.stack([row_z / (V * one)[:, None], C_a, C_b], axis=1)
    D = np.stack([B[:, 2, 0] / (V * one), D_a, D_b], axis=-1)[:, :, None]
    return A, B, C, D


def closed_loop_roots(
    coeffs: RigidCoefficients, gains: Gains, *, accelerometer_station_m: float | None = None
) -> np.ndarray:
    """Return the closed-loop roots per slice, ordered ``(pair +, pair -, real)``.

    The real root is the eigenvalue with the smallest imaginary part in magnitude
    (with three real roots: the one nearest zero, the drift root).

    Parameters
    ----------
    coeffs : RigidCoefficients
    gains : Gains
    accelerometer_station_m : float, optional

    Returns
    -------
    ndarray of complex, shape (n, 3)
    """
    A, _, _, _ = closed_loop_matrices(
        coeffs, gains, accelerometer_station_m=accelerometer_station_m
    )
    ev = np.linalg.eigvals(A)
    return order_roots(ev)


def order_roots(ev: np.ndarray) -> np.ndarray:
    """Order rows of three roots as ``(pair +, pair -, real)``."""
    ev = np.asarray(ev, dtype=complex)
    isreal = np.abs(ev.imag) <= 1e-12 * np.maximum(np.abs(ev), 1e-300)
    all_real = isreal.all(axis=1)
    # key: smallest |imag|; among all-real rows, smallest |value|
    key = np.where(all_real[:, None], np.abs(ev.real), np.abs(ev.imag))
    ir = np.argmin(key, axis=1)
    rows = np.arange(ev.shape[0])
    real = ev[rows, ir].real
    mask = np.ones(ev.shape, dtype=bool)
    mask[rows, ir] = False
    pair = ev[mask].reshape(-1, 2)
    swap = pair[:, 0].imag < pair[:, 1].imag
    pair = np.where(swap[:, None], pair[:, ::-1], pair)
    return np.column_stack([pair, real.astype(complex)])


def rigid_closed_loop(
    coeffs: RigidCoefficients,
    gains: Gains,
    *,
    accelerometer_station_m: float | None = None,
    index: int | None = None,
) -> control.StateSpace:
    """Return the rigid closed loop of one slice as a named ``control.StateSpace``.

    Parameters
    ----------
    coeffs : RigidCoefficients
    gains : Gains
    accelerometer_station_m : float, optional
        Accelerometer station (m from the gimbal); default
        ``gains.accelerometer_station_m``, else the centre of mass.
    index : int, optional
        Slice to take when ``coeffs`` or ``gains`` hold several.

    Returns
    -------
    control.StateSpace
        States ``theta, theta_dot, z_dot``; input ``alpha_w``; outputs
        ``z_ddot_over_V, alpha, beta``.

    Raises
    ------
    InputError
        Several slices and no ``index``.

    References
    ----------
    Mori (1999), eq. 18-22.
    """
    A, B, C, D = closed_loop_matrices(
        coeffs, gains, accelerometer_station_m=accelerometer_station_m
    )
    n = A.shape[0]
    if index is None:
        if n != 1:
            raise InputError(f"rigid_closed_loop: {n} slices; pass index= to choose one")
        index = 0
    if not -n <= index < n:
        raise InputError(f"rigid_closed_loop: index {index} outside 0..{n - 1}")
    return control.ss(
        A[index],
        B[index],
        C[index],
        D[index],
        states=list(STATES),
        inputs=["alpha_w"],
        outputs=list(OUTPUTS),
        name="rigid_loop",
    )
