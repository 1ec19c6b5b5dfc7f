"""Free-free longitudinal (axial) modes of a launch vehicle (linear rod elements)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from lvctl.errors import InputError, VehicleError
from lvctl.modes.fem import (
    GAUSS_W,
    GAUSS_X,
    PointMass,
    build_mesh,
    lowest_modes,
    rod_matrices,
    validate_point_masses,
    validate_section_table,
)

__all__ = ["AxialModeSet", "axial_modes", "axial_force_partials"]


@dataclass(frozen=True, eq=False)
class AxialModeSet:
    """Elastic longitudinal modes, normalised to ``U_i(0) = +1`` at the gimbal.

    Displacement is positive forward (``+x``). The rigid mode (uniform translation) is
    excluded.

    Attributes
    ----------
    frequencies_hz : ndarray, shape (n_modes,)
        Natural frequencies, ascending.
    generalized_mass_kg : ndarray, shape (n_modes,)
        ``integral m U_i^2 dx + sum m_k U_i(x_k)^2``.
    nodes_m : ndarray
        Nodes of the rod mesh.
    u : ndarray, shape (n_modes, n_nodes)
        Nodal displacements (linear between nodes).
    mass_kg : float
        Total mass.
    x_table_m, m_table_kg_per_m : ndarray
        Mass table used.
    point_masses : tuple of PointMass
        Lumped masses.
    """

    frequencies_hz: np.ndarray
    generalized_mass_kg: np.ndarray
    nodes_m: np.ndarray
    u: np.ndarray
    mass_kg: float
    x_table_m: np.ndarray
    m_table_kg_per_m: np.ndarray
    point_masses: tuple[PointMass, ...] = ()

    @property
    def omega_rad_s(self) -> np.ndarray:
        """Natural circular frequencies."""
        return 2 * np.pi * self.frequencies_hz

    def shape(self, x_m) -> np.ndarray:
        """Axial mode displacements ``U_i(x)``, shape ``(n_modes,) + x.shape``.

        Parameters
        ----------
        x_m : array_like
            Body stations.

        Returns
        -------
        ndarray
            Linear interpolation of the nodal values.
        """
        x = np.asarray(x_m, dtype=float)
        flat = np.atleast_1d(x).ravel()
        lo, hi = self.nodes_m[0], self.nodes_m[-1]
        bad = np.flatnonzero(~np.isfinite(flat) | (flat < lo - 1e-12) | (flat > hi + 1e-12))
        if bad.size:
            i = int(bad[0])
            raise InputError(f"station x_m[{i}] = {flat[i]!r} is outside the body [{lo}, {hi}]")
        vals = np.stack([np.interp(flat, self.nodes_m, ui) for ui in self.u])
        return vals.reshape((self.u.shape[0],) + x.shape)


def axial_modes(
    x_m: Sequence[float] | np.ndarray,
    EA_N: Sequence[float] | np.ndarray,  # noqa: N803 (engineering symbol)
    m_kg_per_m: Sequence[float] | np.ndarray,
    *,
    n_modes: int,
    point_masses: Sequence[PointMass] | None = None,
    n_elements: int | None = None,
) -> AxialModeSet:
    """Free-free longitudinal modes from ``EA(x)`` and ``m(x)`` tables.

    Parameters
    ----------
    x_m : array_like, shape (n,)
        Body stations from the gimbal, strictly increasing, containing ``x = 0``.
    EA_N : array_like, shape (n,)
        Axial stiffness (> 0), linear between stations.
    m_kg_per_m : array_like, shape (n,)
        Mass per unit length (> 0).
    n_modes : int
        Number of elastic modes.
    point_masses : sequence of PointMass, optional
        Lumped masses (their rotary inertia is ignored).
    n_elements : int, optional
        Uniform linear elements (plus table and point-mass stations). Default
        ``max(200, 60 n_modes)``: linear elements converge as ``h^2``.

    Returns
    -------
    AxialModeSet
        Modes normalised to ``U_i(0) = +1``.

    References
    ----------
    Mori (1999), eq. 10-11 (longitudinal beam equation, orthogonality, rigid mode
    ``U_0 = 1``).
    """
    if isinstance(n_modes, bool) or not isinstance(n_modes, (int, np.integer)) or n_modes < 1:
        raise InputError(f"n_modes must be a positive integer, got {n_modes!r}")
    x, cols = validate_section_table(x_m, {"EA_N": EA_N, "m_kg_per_m": m_kg_per_m}, what="rod")
    pms = validate_point_masses(point_masses, x[0], x[-1])
    if n_elements is None:
        n_elements = max(200, 60 * int(n_modes))
    elif isinstance(n_elements, bool) or not isinstance(n_elements, (int, np.integer)):
        raise InputError(f"n_elements must be a positive integer, got {n_elements!r}")
    elif n_elements < 1:
        raise InputError(f"n_elements must be a positive integer, got {n_elements!r}")
    req = np.concatenate([x, [0.0], [pm.x_m for pm in pms]])
    nodes = build_mesh(req, x[0], x[-1], int(n_elements))
    k, m = rod_matrices(nodes, x, cols["EA_N"], cols["m_kg_per_m"], pms)
    omega2, vec = lowest_modes(
        k, m, np.ones((nodes.size, 1)), int(n_modes), what="axial_modes"
    )
    i0 = int(np.flatnonzero(nodes == 0.0)[0])
    u0 = vec[i0, :]
    peak = np.max(np.abs(vec), axis=0)
    weak = np.flatnonzero(np.abs(u0) < 1e-6 * peak)
    if weak.size:
        raise VehicleError(
            f"axial_modes: mode {int(weak[0]) + 1} has a node at the gimbal; it cannot be "
            "normalised to U(0) = 1"
        )
    vec = vec / u0[None, :]
    gen = np.einsum("im,ij,jm->m", vec, m, vec)
    ones = np.ones(nodes.size)
    arrays = [np.sqrt(omega2) / (2 * np.pi), gen, nodes, vec.T.copy(), x.copy(),
              cols["m_kg_per_m"].copy()]
    for a in arrays:
        a.setflags(write=False)
    return AxialModeSet(
        frequencies_hz=arrays[0],
        generalized_mass_kg=arrays[1],
        nodes_m=arrays[2],
        u=arrays[3],
        mass_kg=float(ones @ m @ ones),
        x_table_m=arrays[4],
        m_table_kg_per_m=arrays[5],
        point_masses=pms,
    )


def axial_force_partials(modes: AxialModeSet, x_m) -> tuple[np.ndarray, np.ndarray]:
    """Axial-force partials of the inertia loads ahead of each station.

    The internal axial force (tension positive, compression negative as in Mori eq. 23)
    is ``P(x_s) = integral_{x_s}^{L} [f - m u''] dxi - sum_{x_k >= x_s} m_k u''(x_k)``.

    Parameters
    ----------
    modes : AxialModeSet
        Modes and their mass model.
    x_m : array_like, shape (n_s,)
        Stations.

    Returns
    -------
    eta : ndarray, shape (n_modes, n_s)
        ``P_i(x_s) = -integral m U_i - sum m_k U_i(x_k)`` [N per m/s^2 of ``eta_i''``].
    rigid : ndarray, shape (n_s,)
        Per unit rigid axial acceleration: minus the mass ahead of the station.

    References
    ----------
    Mori (1999), eq. 9 and 13-16 (axial force by the modal-acceleration form).
    """
    x0, x1 = float(modes.nodes_m[0]), float(modes.nodes_m[-1])
    xs = np.atleast_1d(np.asarray(x_m, dtype=float))
    bad = np.flatnonzero(~np.isfinite(xs) | (xs < x0) | (xs > x1))
    if bad.size:
        i = int(bad[0])
        raise InputError(f"station x_m[{i}] = {xs[i]!r} is outside the body [{x0}, {x1}]")
    pts = np.unique(np.concatenate([modes.nodes_m, modes.x_table_m, xs]))
    h = np.diff(pts)
    xg = (pts[:-1, None] + h[:, None] * GAUSS_X[None, :]).ravel()
    wg = (h[:, None] * GAUSS_W[None, :]).ravel() * np.interp(
        xg, modes.x_table_m, modes.m_table_kg_per_m
    )
    f = np.vstack([modes.shape(xg), np.ones_like(xg)]) * wg[None, :]
    per = f.reshape(f.shape[0], h.size, GAUSS_X.size).sum(axis=-1)
    tail = np.concatenate(
        [np.cumsum(per[:, ::-1], axis=1)[:, ::-1], np.zeros((f.shape[0], 1))], axis=1
    )
    vals = -tail[:, np.searchsorted(pts, xs)]
    eta, rigid = vals[:-1], vals[-1]
    for pm in modes.point_masses:
        ahead = pm.x_m >= xs
        u = modes.shape(np.array([pm.x_m]))[:, 0]
        eta = eta - pm.mass_kg * u[:, None] * ahead[None, :]
        rigid = rigid - pm.mass_kg * ahead
    return eta, rigid
