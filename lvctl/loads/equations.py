"""Load equations: modal-acceleration bending moment, axial force and combined loads.

Bending moment at a station ``x_s`` by the modal-acceleration form, rigid and elastic
parts kept apart (Ryan & Scoggins (1966), eq. 6; Mori (1999), eq. 8)::

    M(x_s) = M_alpha(x_s) alpha + M_beta(x_s) beta          (rigid)
             + sum_i M_i(x_s) eta_i''                       (bending dynamics)
             + sum_j M_j(x_s) y_j''                         (sloshing)

``M_alpha`` and ``M_beta`` hold the direct aerodynamic or gimbal load and the inertia
relief of the rigid accelerations they cause (``a_cg = Z_alpha alpha + Z_beta beta``,
``theta'' = mu_alpha alpha + mu_beta beta``); ``M_j`` the slosh mass ahead of the
station and the rigid relief of its reaction. Every partial vanishes at both ends of
the body (proved in ``tests/unit/test_loads_equations.py``). Positive moments bend the nose
toward ``+z`` (docs/develop.md).

Axial force (Mori (1999), eq. 16; tension positive, compression negative)::

    P(x_s) = -[ X_a + (T - X_a) m_above(x_s) / m ] + sum_i P_i(x_s) u_i''

Equivalent axial load ``P_eq = P -/+ 4 |M| / D`` (Mori eq. 23) and the unit compressive
load (Ryan eq. 7, compression positive, per unit circumference)::

    N_c = F m_above / (m pi D) + X / (pi D) (1 - m_above / m) + 4 |M_B| / (pi D^2)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvctl.errors import InputError
from lvctl.models.flight import flight_conditions
from lvctl.models.slices import beam_running_mass, structural_modes_at

__all__ = [
    "BendingPartials",
    "bending_partials",
    "bending_moment",
    "mass_above",
    "axial_force",
    "equivalent_axial_load",
    "unit_compressive_load",
    "q_alpha",
    "envelope",
]


@dataclass(frozen=True, eq=False)
class BendingPartials:
    """Bending-moment partials at stations and flight times (time axis first).

    Attributes
    ----------
    t_s : ndarray, shape (n_t,)
    x_m : ndarray, shape (n_x,)
    alpha, beta : ndarray, shape (n_t, n_x)
        Rigid partials [N m / rad], rigid inertia relief included.
    modal : ndarray, shape (n_t, n_modes, n_x)
        Per bending-mode acceleration ``eta_i''`` [N m per m/s^2].
    slosh : ndarray, shape (n_t, n_slosh, n_x)
        Per slosh acceleration ``y_j''`` (relative to the tank), rigid relief included.
    aero_direct, translation, rotation : ndarray, shape (n_t, n_x)
        The pieces: moment per rad of the aerodynamic load ahead of the station and the
        inertia partials per unit body-normal cg acceleration and pitch acceleration.
    """

    t_s: np.ndarray
    x_m: np.ndarray
    alpha: np.ndarray
    beta: np.ndarray
    modal: np.ndarray
    slosh: np.ndarray
    aero_direct: np.ndarray
    translation: np.ndarray
    rotation: np.ndarray


def _aero_stations(vehicle, mach: float) -> tuple[np.ndarray, np.ndarray]:
    aero = vehicle.aero
    if aero.distributed is not None:
        table = np.asarray(aero.distributed.cn_alpha_per_rad)
        cn = np.array([np.interp(mach, aero.mach, table[:, j]) for j in range(table.shape[1])])
        return np.asarray(aero.distributed.station_m, dtype=float), cn
    cn_a, xcp, _ = vehicle.aero_at(mach)
    return np.array([float(xcp)]), np.array([float(cn_a)])


def _stations(vehicle, x_m) -> np.ndarray:
    x = np.atleast_1d(np.asarray(x_m, dtype=float))
    L = vehicle.geometry.length_m
    bad = np.flatnonzero(~np.isfinite(x) | (x < -1e-9) | (x > L + 1e-9))
    if x.ndim != 1 or bad.size:
        i = int(bad[0]) if bad.size else 0
        raise InputError(f"load station x_m[{i}] = {x.ravel()[i]!r} is outside the body [0, {L}] m")
    return np.clip(x, 0.0, L)


def bending_partials(vehicle, t_s, x_m, *, trajectory=None, n_modes: int | None = None,
                     slosh: bool = True) -> BendingPartials:
    """Bending-moment partials (Ryan eq. 6) of a vehicle with a beam model.

    Parameters
    ----------
    vehicle : lvctl.Vehicle
        Needs ``[structure.beam]`` (the inertia partials integrate its running mass).
    t_s : float or array_like
        Flight times (inside the trajectory).
    x_m : array_like
        Stations from the gimbal, forward positive.
    trajectory : object, optional
        Default the vehicle's nominal (see :func:`lvctl.models.flight.flight_conditions`).
    n_modes : int, optional
        Bending modes kept.
    slosh : bool
        Include the slosh partials.

    Returns
    -------
    BendingPartials

    References
    ----------
    Ryan & Scoggins (1966), eq. 3-6; Mori (1999), eq. 8.
    """
    from lvctl.modes import inertia_moment_partials

    if vehicle.structure is None or vehicle.structure.beam is None:
        raise InputError(f"vehicle {vehicle.name!r}: bending partials need [structure.beam]")
    xs = _stations(vehicle, x_m)
    fc = flight_conditions(vehicle, trajectory, t_s)
    S = vehicle.geometry.reference_area_m2
    out: dict[str, list] = {k: [] for k in ("a", "b", "m", "s", "LA", "LT", "LR")}
    for k, tk in enumerate(fc.t_s):
        ms = structural_modes_at(vehicle, float(tk), n_modes=n_modes).modeset
        st = vehicle.at(float(tk))
        m, xcg, inertia = ms.mass_kg, ms.x_cg_m, ms.inertia_kg_m2
        part = inertia_moment_partials(ms, xs)
        x_a, cn = _aero_stations(vehicle, float(fc.mach[k]))
        qS = fc.q_Pa[k] * S
        na = qS * cn.sum()
        xcp = float((cn * x_a).sum() / cn.sum()) if cn.sum() > 0 else xcg
        tc = st.gimballed_fraction * float(st.thrust_N(fc.pressure_Pa[k]))
        xg = st.gimbal_station_m
        la = qS * (np.clip(x_a[None, :] - xs[:, None], 0.0, None) @ cn)
        lt, lr = part.translation, part.rotation
        za, mua = na / m, na * (xcp - xcg) / inertia
        zb, mub = -tc / m, tc * (xcg - xg) / inertia
        direct_b = -tc * np.where(xg >= xs, xg - xs, 0.0)
        out["a"].append(la + lt * za + lr * mua)
        out["b"].append(direct_b + lt * zb + lr * mub)
        out["m"].append(part.eta)
        rows = []
        for tank in (st.slosh if slosh else ()):
            mj, xj = tank.mass_kg, tank.station_m
            arm = np.where(xj >= xs, xj - xs, 0.0)
            rows.append(-mj * arm - lt * mj / m - lr * mj * (xj - xcg) / inertia)
        out["s"].append(np.array(rows).reshape(len(rows), xs.size))
        out["LA"].append(la)
        out["LT"].append(lt)
        out["LR"].append(lr)
    a = {k: np.asarray(v, dtype=float) for k, v in out.items()}
    return BendingPartials(t_s=fc.t_s, x_m=xs, alpha=a["a"], beta=a["b"], modal=a["m"],
                           slosh=a["s"], aero_direct=a["LA"], translation=a["LT"],
                           rotation=a["LR"])


def bending_moment(partials: BendingPartials, k: int, *, alpha, beta, eta_ddot=None,
                   slosh_ddot=None) -> dict[str, np.ndarray]:
    """Evaluate Ryan's eq. 6 at slice ``k`` for time histories.

    Parameters
    ----------
    partials : BendingPartials
    k : int
        Index of the flight time in ``partials``.
    alpha, beta : array_like, shape (n,)
        Angle of attack and gimbal angle histories.
    eta_ddot : array_like, shape (n_modes, n), optional
    slosh_ddot : array_like, shape (n_slosh, n), optional

    Returns
    -------
    dict
        ``rigid``, ``elastic``, ``slosh`` and ``total``, each ``(n, n_x)``.

    References
    ----------
    Ryan & Scoggins (1966), eq. 6.
    """
    a = np.atleast_1d(np.asarray(alpha, dtype=float))
    b = np.atleast_1d(np.asarray(beta, dtype=float))
    rigid = a[:, None] * partials.alpha[k][None, :] + b[:, None] * partials.beta[k][None, :]
    el = np.zeros_like(rigid)
    sl = np.zeros_like(rigid)
    if eta_ddot is not None:
        e = np.atleast_2d(np.asarray(eta_ddot, dtype=float))
        el = e.T @ partials.modal[k][: e.shape[0]]
    if slosh_ddot is not None:
        y = np.atleast_2d(np.asarray(slosh_ddot, dtype=float))
        sl = y.T @ partials.slosh[k][: y.shape[0]]
    return {"rigid": rigid, "elastic": el, "slosh": sl, "total": rigid + el + sl}


def mass_above(vehicle, t_s: float, x_m) -> np.ndarray:
    """Mass ahead of (above) each station at a flight time, from the beam's running mass.

    Parameters
    ----------
    vehicle : lvctl.Vehicle
        With a ``[structure.beam]``.
    t_s : float
        Flight time.
    x_m : array_like
        Stations.

    Returns
    -------
    ndarray
        ``integral_{x_s}^{L} m dx`` [kg] (exact for the piecewise-linear running mass).
    """
    if vehicle.structure is None or vehicle.structure.beam is None:
        raise InputError(f"vehicle {vehicle.name!r}: mass_above needs [structure.beam]")
    xs = _stations(vehicle, x_m)
    xb = np.asarray(vehicle.structure.beam.x_m, dtype=float)
    mb = beam_running_mass(vehicle, float(t_s))
    pts = np.unique(np.concatenate([xb, xs]))
    mp = np.interp(pts, xb, mb)
    seg = 0.5 * np.diff(pts) * (mp[1:] + mp[:-1])
    tail = np.concatenate([np.cumsum(seg[::-1])[::-1], [0.0]])
    return tail[np.searchsorted(pts, xs)]


def axial_force(thrust_N, drag_N, mass_kg, m_above_kg, *, modal_partials=None,  # noqa: N803
                u_ddot=None) -> np.ndarray:
    """Axial force along the body (Mori eq. 16), tension positive, compression negative.

    Parameters
    ----------
    thrust_N, drag_N, mass_kg : float or array_like, shape (n_t,)
        Thrust at the gimbal, axial aerodynamic force at the nose, vehicle mass.
    m_above_kg : array_like, shape (n_x,) or (n_t, n_x)
        Mass ahead of each station (:func:`mass_above`).
    modal_partials : array_like, shape (n_modes, n_x), optional
        ``P_i(x)`` of :func:`lvctl.modes.axial_force_partials`.
    u_ddot : array_like, shape (n_t, n_modes), optional
        Longitudinal modal accelerations.

    Returns
    -------
    ndarray, shape (n_t, n_x)
        ``-[X_a + (T - X_a) m_above / m] + sum_i P_i u_i''`` for stations ahead of the
        gimbal (at the nose ``-X_a``, at the gimbal ``-T``).

    References
    ----------
    Mori (1999), eq. 13-16.
    """
    T = np.atleast_1d(np.asarray(thrust_N, dtype=float))[:, None]
    X = np.atleast_1d(np.asarray(drag_N, dtype=float))[:, None]
    m = np.atleast_1d(np.asarray(mass_kg, dtype=float))[:, None]
    ma = np.atleast_2d(np.asarray(m_above_kg, dtype=float))
    if np.any(m <= 0):
        raise InputError(f"axial_force: mass_kg must be positive, got {m.ravel().tolist()[:3]}")
    P = -(X + (T - X) * ma / m)
    if modal_partials is not None and u_ddot is not None:
        P = P + np.atleast_2d(np.asarray(u_ddot, dtype=float)) @ np.atleast_2d(modal_partials)
    return P


def equivalent_axial_load(P_N, M_Nm, diameter_m) -> tuple[np.ndarray, np.ndarray]:  # noqa: N803
    """Equivalent axial load ``P -/+ 4 |M| / D`` (Mori eq. 23, compression negative).

    Parameters
    ----------
    P_N : array_like
        Axial force (tension positive).
    M_Nm : array_like
        Bending moment.
    diameter_m : float or array_like
        Local diameter.

    Returns
    -------
    compression, tension : ndarray
        ``P - 4|M|/D`` (the most compressed fibre) and ``P + 4|M|/D``.

    References
    ----------
    Mori (1999), eq. 23.
    """
    D = np.asarray(diameter_m, dtype=float)
    if np.any(D <= 0):
        raise InputError(f"equivalent_axial_load: diameter_m must be positive, got {D!r}")
    b = 4.0 * np.abs(np.asarray(M_Nm, dtype=float)) / D
    P = np.asarray(P_N, dtype=float)
    return P - b, P + b


def unit_compressive_load(thrust_N, drag_N, mass_kg, m_above_kg, M_Nm, diameter_m):  # noqa: N803
    """Total unit compressive load ``N_c`` [N/m] (Ryan eq. 7, compression positive).

    Parameters
    ----------
    thrust_N, drag_N, mass_kg : float or array_like
        ``F``, ``X`` and ``m`` of Ryan's eq. 7.
    m_above_kg : array_like
        Mass supported above the station.
    M_Nm : array_like
        Bending moment (its magnitude loads the compressed fibre).
    diameter_m : float or array_like
        Local diameter ``D``.

    Returns
    -------
    ndarray
        ``F m_above/(m pi D) + X/(pi D) (1 - m_above/m) + 4|M|/(pi D^2)``.

    References
    ----------
    Ryan & Scoggins (1966), eq. 7.
    """
    D = np.asarray(diameter_m, dtype=float)
    if np.any(D <= 0):
        raise InputError(f"unit_compressive_load: diameter_m must be positive, got {D!r}")
    F = np.asarray(thrust_N, dtype=float)
    X = np.asarray(drag_N, dtype=float)
    m = np.asarray(mass_kg, dtype=float)
    r = np.asarray(m_above_kg, dtype=float) / m
    return (F * r / (np.pi * D) + X / (np.pi * D) * (1.0 - r)
            + 4.0 * np.abs(np.asarray(M_Nm, dtype=float)) / (np.pi * D**2))


def q_alpha(q_Pa, alpha_rad) -> np.ndarray:  # noqa: N803
    """Load indicator ``q * alpha`` [Pa rad] (Mori section 4: max q-alpha).

    Parameters
    ----------
    q_Pa : array_like
        Dynamic pressure.
    alpha_rad : array_like
        Angle of attack.
    """
    return np.asarray(q_Pa, dtype=float) * np.asarray(alpha_rad, dtype=float)


def envelope(values, *, axis=0) -> tuple[np.ndarray, np.ndarray]:
    """Upper and lower envelope of loads over time and/or profiles, per station.

    Parameters
    ----------
    values : array_like, shape (..., n_x)
        Loads with the station axis last.
    axis : int or tuple of int
        Axes reduced (default the first: time or profiles).

    Returns
    -------
    upper, lower : ndarray
        ``max`` and ``min`` over ``axis``.
    """
    v = np.asarray(values, dtype=float)
    return v.max(axis=axis), v.min(axis=axis)
