"""Multirate guidance + control sign-off after the atmosphere (Mori eq. 27, Fig. 13).

A representative outer loop: **drift guidance by attitude command**. At every
guidance period ``T_g = N T_c`` the guidance computer turns the lateral drift
``z`` and its rate ``z_dot`` (from navigation; here the plant outputs) into an
attitude command

    theta_c[k] = -(k_z z + k_v z_dot)[k N],   k_z = omega_g^2 / a_x,  k_v = 2 zeta_g omega_g / a_x

held over ``T_g``; the digital control loop at ``T_c`` then flies
``beta_cmd = -F_d(z) [a0 (theta_gyro - theta_c) + a1 q_gyro + g2 a_acc + b0 alpha]``.
The gains place the drift pair of ``z'' = a_x theta`` (the translational
dynamics once the control loop holds ``theta = theta_c``, ``a_x = (T - X_a)/m``,
aerodynamic terms negligible after max q) at ``omega_g``, ``zeta_g``; the default
``omega_g = 0.1 rad/s`` is a decade below the rigid control frequency, as a
guidance loop must be. Why this law: Mori's outer loop of Fig. 13 feeds an
attitude command to the control loop from position / velocity errors; drift
(normal velocity and displacement) is the quantity that loop regulates in the
pitch plane, and a PD law is the simplest one that has a guidance crossover
whose margins can be signed off. It is a stand-in for the real guidance
(e.g. iterative guidance), not that guidance.

The closed loop is lifted over one guidance period by
:func:`lvctl.stability.multirate_closed_loop` (exact ZOH plant, both holds).

References
----------
.. [1] Mori, H., "Control system design of flexible-body launch vehicles",
   Control Engineering Practice 7 (1999), eq. 27 and Fig. 13.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import control
import numpy as np

from lvctl.errors import InputError
from lvctl.stability.multirate import multirate_closed_loop
from lvctl.signoff.loops import MEASUREMENTS, controller, digital_filter, gain_matrix

__all__ = ["DriftGuidance", "GuidanceSlice", "inner_controller", "guidance_law",
           "guidance_signoff"]


@dataclass(frozen=True)
class DriftGuidance:
    """Drift guidance by attitude command (see the module docstring).

    Attributes
    ----------
    n_ratio : int
        ``N = T_g / T_c``.
    omega_rad_s, damping : float
        Drift pair placed by the guidance gains.
    """

    n_ratio: int = 20
    omega_rad_s: float = 0.1
    damping: float = 0.7

    def __post_init__(self):
        if int(self.n_ratio) != self.n_ratio or self.n_ratio < 1:
            raise InputError(f"DriftGuidance: n_ratio={self.n_ratio!r} must be an integer >= 1")
        if not (self.omega_rad_s > 0 and self.damping > 0):
            raise InputError(f"DriftGuidance: omega_rad_s={self.omega_rad_s!r} and "
                             f"damping={self.damping!r} must be > 0")


@dataclass(frozen=True)
class GuidanceSlice:
    """Multirate result at one slice.

    Attributes
    ----------
    t_s : float
    spectral_radius : float
        Of the closed loop lifted over ``T_g`` (< 1: stable).
    stable : bool
    gm_db : tuple of (freq_hz, gm_db)
        Guidance open-loop gain margins (loop broken at ``theta_c``, at ``T_g``).
    pm_deg : tuple of (freq_hz, pm_deg)
    k_z, k_v : float
        Guidance gains (rad/m, rad s/m).
    result : lvctl.stability.MultirateResult
    """

    t_s: float
    spectral_radius: float
    stable: bool
    gm_db: tuple
    pm_deg: tuple
    k_z: float
    k_v: float
    result: object = field(repr=False, compare=False, default=None)

    @property
    def min_abs_gm_db(self) -> float:
        """Smallest ``|GM|`` of the guidance loop (``inf`` if none)."""
        return min((abs(g) for _, g in self.gm_db), default=math.inf)

    @property
    def min_pm_deg(self) -> float:
        """Smallest ``|PM|`` of the guidance loop (``inf`` if none)."""
        return min((abs(p) for _, p in self.pm_deg), default=math.inf)


def inner_controller(gains_row, *, sample_time_s: float, filter=None,
                     channel_filters: dict | None = None,
                     prewarp_hz: float | None = None) -> control.StateSpace:
    """Digital control law with an attitude-command input, at ``T_c``.

    ``beta_cmd = -F_d [a0 (H_0 theta_gyro - theta_c) + a1 H_1 q_gyro + g2 H_2 a_acc
    + b0 H_3 alpha]``.

    Parameters
    ----------
    gains_row : array_like, shape (4,)
        ``a0, a1_s, g2_s2_per_m, b0``.
    sample_time_s : float
    filter : control.TransferFunction, optional
        Forward bending filter.
    channel_filters : dict, optional
        Per-measurement filters.
    prewarp_hz : float, optional

    Returns
    -------
    control.StateSpace
        Discrete, inputs ``theta_c`` and the four measurements, output ``beta_cmd``.

    References
    ----------
    Mori (1999), eq. 26 and Fig. 13.
    """
    T = float(sample_time_s)
    g = np.asarray(gains_row, dtype=float).reshape(1, 4)
    _, *fwd = digital_filter(filter, T, prewarp_hz=prewarp_hz)
    chan = {m: digital_filter(h, T, prewarp_hz=prewarp_hz)[1:]
            for m, h in (channel_filters or {}).items() if h is not None}
    Ak, Bk, Ck, Dk = (x[0] for x in controller(g, chan, fwd))
    Af, Bf, Cf, Df = fwd
    nh = Ak.shape[0] - Af.shape[0]
    b_c = np.zeros((Ak.shape[0], 1))
    b_c[nh:] = Bf * g[0, 0]  # +a0 theta_c enters the summing junction
    d_c = Df * g[0, 0]
    return control.ss(Ak, np.hstack([b_c, Bk]), Ck, np.hstack([d_c, Dk]), T,
                      inputs=["theta_c", *MEASUREMENTS], outputs=["beta_cmd"])


def guidance_law(axial_accel_m_s2: float, guidance: DriftGuidance, T_g: float):
    """Static drift guidance at ``T_g``: ``theta_c = -(k_z z + k_v z_dot)``.

    Parameters
    ----------
    axial_accel_m_s2 : float
        ``a_x = (T - X_a) / m`` of the slice.
    guidance : DriftGuidance
    T_g : float
        Guidance period, s.

    Returns
    -------
    law : control.StateSpace
        Inputs ``z``, ``z_dot``; output ``theta_c``.
    k_z, k_v : float
    """
    ax = float(axial_accel_m_s2)
    if not ax > 0:
        raise InputError(f"guidance: axial acceleration {ax!r} m/s^2 must be > 0")
    kz = guidance.omega_rad_s**2 / ax
    kv = 2 * guidance.damping * guidance.omega_rad_s / ax
    law = control.ss(np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((1, 0)), [[-kz, -kv]], T_g,
                     inputs=["z", "z_dot"], outputs=["theta_c"])
    return law, kz, kv


def guidance_signoff(
    plant,
    gains,
    *,
    guidance: DriftGuidance | None = None,
    sample_time_s: float = 0.025,
    filter=None,
    channel_filters: dict | None = None,
    prewarp_hz: float | None = None,
    delay_s: float = 0.0,
    computation_delay: bool = False,
) -> tuple[GuidanceSlice, ...]:
    """Multirate guidance + control loop at every slice of ``plant``.

    Parameters
    ----------
    plant : lvctl.models.LinearModels
        Slices after the atmosphere (e.g. ``q < 5 kPa``).
    gains : GainSchedule, Gains or array_like (n, 4)
    guidance : DriftGuidance, optional
    sample_time_s : float
        Control period ``T_c``.
    filter, channel_filters, prewarp_hz :
        As for :func:`~lvctl.signoff.loops.sampled_loops`.
    delay_s : float
        Inner computation delay.
    computation_delay : bool
        Guidance command used one control period late.

    Returns
    -------
    tuple of GuidanceSlice

    References
    ----------
    Mori (1999), eq. 27 and Fig. 13.
    """
    guidance = DriftGuidance() if guidance is None else guidance
    T_c = float(sample_time_s)
    T_g = guidance.n_ratio * T_c
    t = np.asarray(plant.t_s, dtype=float)
    g = gain_matrix(gains, t)
    ax = plant.slices.axial_accel_m_s2
    out = []
    for k in range(t.size):
        inner = inner_controller(g[k], sample_time_s=T_c, filter=filter,
                                 channel_filters=channel_filters, prewarp_hz=prewarp_hz)
        outer, kz, kv = guidance_law(ax[k], guidance, T_g)
        res = multirate_closed_loop(plant.statespace(k), inner, outer, delay_s=delay_s,
                                    computation_delay=computation_delay)
        gm = res.guidance_margins
        out.append(GuidanceSlice(
            t_s=float(t[k]), spectral_radius=res.spectral_radius, stable=bool(res.stable),
            gm_db=gm.gain_margins_db if gm else (), pm_deg=gm.phase_margins_deg if gm else (),
            k_z=kz, k_v=kv, result=res))
    return tuple(out)
