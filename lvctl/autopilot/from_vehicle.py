"""Rigid-body coefficients of a vehicle along a trajectory."""

from __future__ import annotations

import numpy as np

from lvctl.autopilot.coefficients import RigidCoefficients
from lvctl.errors import InputError
from lvctl.models.slices import slice_data

__all__ = ["rigid_coefficients"]


def rigid_coefficients(vehicle, trajectory=None, t_s=None) -> RigidCoefficients:
    """Rigid pitch-plane coefficients of a vehicle at flight times.

    Parameters
    ----------
    vehicle : lvctl.Vehicle
        The vehicle.
    trajectory : object, optional
        ``None`` for the vehicle's nominal trajectory, an ``AscentSolution`` or any
        object with ``t_s``, ``altitude_m``, ``speed_m_s`` arrays.
    t_s : float or array_like, optional
        Flight times (default: the trajectory's own times).

    Returns
    -------
    RigidCoefficients
        ``Z_alpha = q S C_Nalpha / m``, ``Z_beta = -T_c / m``, ``Z_theta = (T - X_a)/m``,
        ``mu_alpha = q S C_Nalpha (x_cp - x_cg) / I``, ``mu_beta = T_c (x_cg - x_g) / I``
        with ``T_c`` the gimballed thrust at the ambient pressure.

    References
    ----------
    Mori (1999), eq. 6 and 17-19; docs/conventions.md (lvctl's conventions).
    """
    if t_s is None:
        traj = trajectory if trajectory is not None else vehicle.nominal
        if traj is None:
            raise InputError(f"vehicle {vehicle.name!r} has no nominal trajectory; "
                             "pass trajectory= or t_s=")
        t_s = np.asarray(traj.t_s, dtype=float)
    sd = slice_data(vehicle, np.atleast_1d(t_s), trajectory=trajectory, n_modes=0,
                    slosh=False, loads=False)
    try:
        return _coefficients(sd)
    except InputError as exc:  # name the vehicle and the span it can be steered in
        raise InputError(f"vehicle {vehicle.name!r} (gimballed thrust from 0 to "
                         f"{vehicle.controlled_end_s:g} s): {exc}") from None


def _coefficients(sd) -> RigidCoefficients:
    """The coefficients of slice data ``sd`` (:func:`lvctl.models.slices.slice_data`)."""
    m, inertia, xcg = sd.mass_kg, sd.inertia_kg_m2, sd.x_cg_m
    na, tc = sd.normal_force_slope_N, sd.control_thrust_N
    return RigidCoefficients(
        t_s=sd.t_s,
        Z_alpha=na / m,
        Z_beta=-tc / m,
        Z_theta=(sd.thrust_N - sd.axial_force_N) / m,
        mu_alpha=na * (sd.x_cp_m - xcg) / inertia,
        mu_beta=tc * (xcg - sd.x_gimbal_m) / inertia,
        V_m_s=sd.flight.speed_m_s,
        q_Pa=sd.flight.q_Pa,
        x_cg_m=xcg,
    )
