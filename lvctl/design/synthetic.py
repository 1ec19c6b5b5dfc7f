"""A synthetic family of flexible launch-vehicle pitch loops for filter design.

Frozen-time pitch-plane plant in lvctl's conventions (``docs/develop.md``):
rigid body (``theta``, ``theta'``, drift rate ``z'``), slosh modes driven by the
lateral acceleration, free-free bending modes excited by the gimballed thrust,
a third-order actuator (first-order lag times a second-order servo), attitude
and rate gyros that see the local bending slope, optional second-order rate-gyro
dynamics. The plant input is the gimbal command ``beta_c``; its outputs are the
sensed ``theta_m`` and ``rate_m``. The loop broken at the actuator command with
the attitude and rate gains is ``L = a0 theta_m/beta_c + a1 rate_m/beta_c``
(closed-loop characteristic equation ``1 + L = 0`` for
``beta_c = -(a0 theta_m + a1 rate_m)``).

The numbers are plausible Saturn V class values (docs/conventions.md0:
first bending mode about 1.2 Hz, structural damping 0.01, slosh about 0.4 Hz,
engine lag ``K_r = 20 /s``), not a reproduction of any published vehicle.

References
----------
Mori (1999), eq. 6-7 (rigid and modal equations); Sleeper (1966), appendix B
(Saturn V class data).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import control
import numpy as np

from lvctl.errors import InputError
from lvctl.design.filter_search import FrozenLoop
from lvctl.signoff.requirements import ModeWindow

__all__ = [
    "SyntheticVehicle",
    "synthetic_plant",
    "synthetic_loop",
    "synthetic_family",
    "synthetic_design_loops",
]

_TWO_PI = 2.0 * np.pi


@dataclass(frozen=True)
class SyntheticVehicle:
    """Parameters of one frozen-time synthetic pitch loop (SI units).

    Attributes
    ----------
    mu_alpha, mu_beta : float
        Pitch aerodynamic and control moment coefficients, 1/s^2.
    z_theta : float
        Axial acceleration coupling ``(T - X_a)/m``, m/s^2.
    z_alpha, z_beta : float
        Lateral force coefficients, m/s^2 per rad.
    v_m_s : float
        Speed, m/s.
    a0, a1 : float
        Attitude gain (-) and rate gain (s).
    bending_hz, bending_damping, bending_gain, attitude_slope, rate_slope : tuple
        Per bending mode: frequency, damping ratio, thrust excitation
        ``T_c phi_i(0)/M_i`` (m/s^2 per rad), mode slope at the attitude and at
        the rate gyro (rad/m).
    slosh_hz, slosh_damping, slosh_coupling : tuple
        Per slosh mode: frequency, damping ratio, pitch coupling (1/(m s^2)).
    actuator_lag_s, actuator_hz, actuator_damping : float
        Actuator first-order lag and servo mode.
    rate_gyro_hz : float or None
        Rate-gyro natural frequency (damping 0.7); None for an ideal gyro.
    """

    mu_alpha: float = 0.12
    mu_beta: float = 0.9
    z_theta: float = 15.0
    z_alpha: float = 4.0
    z_beta: float = -20.0
    v_m_s: float = 500.0
    a0: float = 1.2
    a1: float = 1.1
    bending_hz: tuple = (1.2, 3.0)
    bending_damping: tuple = (0.01, 0.01)
    bending_gain: tuple = (18.0, 12.0)
    attitude_slope: tuple = (0.02, -0.03)
    rate_slope: tuple = (0.03, -0.04)
    slosh_hz: tuple = (0.4, 0.45)
    slosh_damping: tuple = (0.01, 0.01)
    slosh_coupling: tuple = (0.0006, 0.0004)
    actuator_lag_s: float = 0.05
    actuator_hz: float = 8.14
    actuator_damping: float = 0.5
    rate_gyro_hz: float | None = None


def synthetic_plant(v: SyntheticVehicle) -> control.StateSpace:
    """Plant from gimbal command ``beta_c`` to sensed ``theta_m`` and ``rate_m``.

    Parameters
    ----------
    v : SyntheticVehicle
        Parameters.

    Returns
    -------
    control.StateSpace
        Continuous, input ``beta_c``, outputs ``theta_m``, ``rate_m``.

    References
    ----------
    Mori (1999), eq. 6-7.
    """
    nb, ns = len(v.bending_hz), len(v.slosh_hz)
    for name in ("bending_damping", "bending_gain", "attitude_slope", "rate_slope"):
        if len(getattr(v, name)) != nb:
            raise InputError(f"SyntheticVehicle.{name} needs {nb} entries (one per bending mode)")
    for name in ("slosh_damping", "slosh_coupling"):
        if len(getattr(v, name)) != ns:
            raise InputError(f"SyntheticVehicle.{name} needs {ns} entries (one per slosh mode)")
    gyro = 0 if v.rate_gyro_hz is None else 2
    n = 3 + 2 * ns + 2 * nb + 3 + gyro
    A = np.zeros((n, n))
    B = np.zeros((n, 1))
    C = np.zeros((2, n))
    ith, iq, iz = 0, 1, 2
    isl = 3
    ib = isl + 2 * ns
    ia = ib + 2 * nb  # actuator: lag state u1, beta, beta'
    ibeta = ia + 1
    # alpha = theta - z'/V ; rows of alpha and beta as functions of the state
    alpha = np.zeros(n)
    alpha[ith], alpha[iz] = 1.0, -1.0 / v.v_m_s
    beta = np.zeros(n)
    beta[ibeta] = 1.0
    a_acc = v.z_alpha * alpha + v.z_beta * beta  # body-normal specific force at the c.g.
    zdd = a_acc.copy()
    zdd[ith] += v.z_theta
    A[ith, iq] = 1.0
    A[iq] = v.mu_alpha * alpha + v.mu_beta * beta
    A[iz] = zdd
    for j in range(ns):
        w = _TWO_PI * v.slosh_hz[j]
        k = isl + 2 * j
        A[k, k + 1] = 1.0
        A[k + 1, k] = -w * w
        A[k + 1, k + 1] = -2 * v.slosh_damping[j] * w
        A[k + 1] -= a_acc  # the slosh mass is driven by the lateral specific force
        A[iq, k] += v.slosh_coupling[j] * w * w
    for i in range(nb):
        w = _TWO_PI * v.bending_hz[i]
        k = ib + 2 * i
        A[k, k + 1] = 1.0
        A[k + 1, k] = -w * w
        A[k + 1, k + 1] = -2 * v.bending_damping[i] * w
        A[k + 1, ibeta] += v.bending_gain[i]
        C[0, k] = v.attitude_slope[i]
    kr = 1.0 / v.actuator_lag_s
    wa = _TWO_PI * v.actuator_hz
    A[ia, ia] = -kr
    B[ia, 0] = kr
    A[ibeta, ibeta + 1] = 1.0
    A[ibeta + 1, ia] = wa * wa
    A[ibeta + 1, ibeta] = -wa * wa
    A[ibeta + 1, ibeta + 1] = -2 * v.actuator_damping * wa
    C[0, ith] = 1.0
    rate = np.zeros(n)
    rate[iq] = 1.0
    for i in range(nb):
        rate[ib + 2 * i + 1] = v.rate_slope[i]
    if gyro:
        ig = ia + 3
        wg = _TWO_PI * v.rate_gyro_hz
        A[ig, ig + 1] = 1.0
        A[ig + 1, ig] = -wg * wg
        A[ig + 1, ig + 1] = -2 * 0.7 * wg
        A[ig + 1] += wg * wg * rate
        C[1, ig] = 1.0
    else:
        C[1] = rate
    return control.StateSpace(
        A, B, C, np.zeros((2, 1)), inputs=["beta_c"], outputs=["theta_m", "rate_m"],
        name="synthetic_plant",
    )


def synthetic_loop(v: SyntheticVehicle, *,
                   sample_time_s: float | None = None) -> control.StateSpace:
    """SISO loop broken at the actuator command, ``L = [a0, a1] P``.

    Parameters
    ----------
    v : SyntheticVehicle
        Parameters.
    sample_time_s : float, optional
        Control period: the plant is sampled with a zero-order hold (exact
        aliasing) and the gains act on the samples.

    Returns
    -------
    control.StateSpace
        Input ``beta_c``, output ``L`` (continuous, or discrete at ``sample_time_s``).

    References
    ----------
    Mori (1999), Fig. 5 (control law) and section 5 (sampled-data loops).
    """
    P = synthetic_plant(v)
    if sample_time_s is not None:
        P = control.c2d(P, float(sample_time_s), "zoh")
    K = np.array([[v.a0, v.a1]])
    return control.StateSpace(P.A, P.B, K @ P.C, K @ P.D, P.dt, inputs=["beta_c"], outputs=["L"],
                              name="synthetic_loop")


def synthetic_family(
    n_slices: int,
    *,
    dispersions: tuple = (1.0,),
    t_end_s: float = 150.0,
    base: SyntheticVehicle | None = None,
    bending_growth: float = 0.4,
) -> list[tuple[float, float, SyntheticVehicle]]:
    """Vehicles along a flight: ``(t_s, dispersion, vehicle)`` per slice and dispersion.

    Dynamic pressure (and so ``mu_alpha``, ``z_alpha``) peaks at 60 % of the
    flight; bending frequencies rise by ``bending_growth`` (40 %) as propellant burns; each
    dispersion factor ``d`` multiplies every bending frequency by ``d`` and
    every slosh frequency by ``sqrt(d)``.

    Parameters
    ----------
    n_slices : int
        Number of time slices.
    dispersions : tuple of float
        Bending-frequency factors.
    t_end_s : float
        Flight time covered, s.
    base : SyntheticVehicle, optional
        Vehicle at lift-off.
    bending_growth : float
        Relative rise of the bending frequencies from the first to the last slice.

    Returns
    -------
    list of (float, float, SyntheticVehicle)

    References
    ----------
    Jang et al. (Ares-I bending filter design across time slices and dispersions).
    """
    if int(n_slices) < 1:
        raise InputError(f"n_slices must be >= 1, got {n_slices!r}")
    b = base or SyntheticVehicle()
    out = []
    for t in np.linspace(0.0, t_end_s, int(n_slices)):
        q = np.exp(-(((t / t_end_s) - 0.6) / 0.25) ** 2)
        grow = 1.0 + bending_growth * t / t_end_s
        for d in dispersions:
            out.append((
                float(t),
                float(d),
                replace(
                    b,
                    mu_alpha=b.mu_alpha * (0.2 + 0.8 * q) / 1.0,
                    z_alpha=b.z_alpha * (0.2 + 0.8 * q),
                    mu_beta=b.mu_beta * grow,
                    bending_hz=tuple(f * grow * d for f in b.bending_hz),
                    slosh_hz=tuple(f * np.sqrt(d) for f in b.slosh_hz),
                ),
            ))
    return out


def synthetic_design_loops(
    n_slices: int,
    *,
    dispersions: tuple = (0.9, 1.0, 1.1),
    sample_time_s: float | None = 0.025,
    bending_growth: float = 0.25,
    base: SyntheticVehicle | None = None,
):
    """Frozen loops of the synthetic family ready for :func:`optimise_filter`.

    Rigid band ``[0, 0.7 f_1]``; mode windows ``[0.85 f_i, 1.2 f_i]`` around each
    (dispersed) bending frequency, policy "either".

    Parameters
    ----------
    n_slices : int
        Time slices.
    dispersions : tuple of float
        Bending-frequency factors.
    sample_time_s : float or None
        Control period (25 ms, Mori's H-I value); None for continuous loops.
    bending_growth : float
        Rise of the bending frequencies over the flight.
    base : SyntheticVehicle, optional
        Vehicle at lift-off.

    Returns
    -------
    list of lvctl.design.filter_search.FrozenLoop

    References
    ----------
    Mori (1999), section 5 (25 ms control period); Jang et al. (dispersions).
    """
    out = []
    for t, d, v in synthetic_family(n_slices, dispersions=dispersions, base=base,
                                    bending_growth=bending_growth):
        modes = tuple(ModeWindow(f"bending_{i + 1}", 0.85 * fb, 1.2 * fb)
                      for i, fb in enumerate(v.bending_hz))
        out.append(FrozenLoop(loop=synthetic_loop(v, sample_time_s=sample_time_s), t_s=t,
                              dispersion=f"x{d:g}",
                              rigid_band_hz=(0.0, 0.7 * v.bending_hz[0]), modes=modes))
    return out
