"""Free-free lateral bending modes of a launch vehicle (Euler-Bernoulli beam FE)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from lvctl.errors import InputError, VehicleError
from lvctl.modes.fem import (
    PointMass,
    beam_matrices,
    build_mesh,
    hermite_basis,
    lowest_modes,
    validate_point_masses,
    validate_section_table,
)

__all__ = ["ModeSet", "beam_modes"]


@dataclass(frozen=True, eq=False)
class ModeSet:
    """Elastic bending modes of a free-free beam, plus its rigid-body properties.

    Mode shapes are normalised to unit deflection at the gimbal, ``phi_i(0) = +1``
    (Sleeper's normalisation), deflection positive along ``+z``; slopes are positive
    when the nose side of the section turns toward ``+z``. The two rigid modes (not in
    the elastic set) are translation ``1`` and rotation about the centre of mass
    ``x - x_cg`` (:meth:`rigid_shape`).

    Attributes
    ----------
    frequencies_hz : ndarray, shape (n_modes,)
        Natural frequencies of the elastic modes, ascending.
    generalized_mass_kg : ndarray, shape (n_modes,)
        ``M_i = integral m phi_i^2 dx + sum m_k phi_i(x_k)^2 + sum J_k phi_i'(x_k)^2``.
    nodes_m : ndarray, shape (n_nodes,)
        Finite-element nodes.
    dofs : ndarray, shape (n_modes, n_nodes, 2)
        Normalised nodal deflection and slope of each mode.
    mass_kg, x_cg_m, inertia_kg_m2 : float
        Total mass, centre of mass, pitch inertia about the centre of mass (including
        the rotary inertias of point masses).
    x_table_m, m_table_kg_per_m : ndarray
        The mass table the modes were computed from (used by the load integrals).
    point_masses : tuple of PointMass
        Lumped masses and inertias.
    """

    frequencies_hz: np.ndarray
    generalized_mass_kg: np.ndarray
    nodes_m: np.ndarray
    dofs: np.ndarray
    mass_kg: float
    x_cg_m: float
    inertia_kg_m2: float
    x_table_m: np.ndarray
    m_table_kg_per_m: np.ndarray
    point_masses: tuple[PointMass, ...] = ()

    @property
    def n_modes(self) -> int:
        """Number of elastic modes."""
        return int(self.frequencies_hz.size)

    @property
    def omega_rad_s(self) -> np.ndarray:
        """Natural circular frequencies of the elastic modes."""
        return 2 * np.pi * self.frequencies_hz

    @property
    def length_m(self) -> float:
        """Body length (aft end to nose)."""
        return float(self.nodes_m[-1] - self.nodes_m[0])

    def _evaluate(self, x_m, deriv: int) -> np.ndarray:
        x = np.asarray(x_m, dtype=float)
        flat = np.atleast_1d(x).ravel()
        lo, hi = self.nodes_m[0], self.nodes_m[-1]
        bad = np.flatnonzero(~np.isfinite(flat) | (flat < lo - 1e-12) | (flat > hi + 1e-12))
        if bad.size:
            i = int(bad[0])
            raise InputError(f"station x_m[{i}] = {flat[i]!r} is outside the body [{lo}, {hi}]")
        e = np.clip(np.searchsorted(self.nodes_m, flat, side="right") - 1, 0, self.nodes_m.size - 2)
        h = self.nodes_m[e + 1] - self.nodes_m[e]
        xi = np.clip((flat - self.nodes_m[e]) / h, 0.0, 1.0)
        basis = hermite_basis(xi, h, deriv)  # (n_x, 4)
        d = self.dofs.reshape(self.n_modes, -1)
        idx = 2 * e[:, None] + np.arange(4)[None, :]  # (n_x, 4)
        vals = np.einsum("mxk,xk->mx", d[:, idx], basis)
        return vals.reshape((self.n_modes,) + x.shape)

    def shape(self, x_m) -> np.ndarray:
        """Mode deflections ``phi_i(x)``, Hermite-interpolated inside elements.

        Parameters
        ----------
        x_m : array_like
            Body stations (within the body).

        Returns
        -------
        ndarray
            Shape ``(n_modes,) + x.shape``.
        """
        return self._evaluate(x_m, 0)

    def slope(self, x_m) -> np.ndarray:
        """Mode slopes ``phi_i'(x)`` (per metre), shape ``(n_modes,) + x.shape``.

        Parameters
        ----------
        x_m : array_like
            Body stations.

        Returns
        -------
        ndarray
            Slopes.
        """
        return self._evaluate(x_m, 1)

    def curvature(self, x_m) -> np.ndarray:
        """Mode curvatures ``phi_i''(x)`` (per m^2; piecewise linear, converges as h^2).

        Parameters
        ----------
        x_m : array_like
            Body stations.

        Returns
        -------
        ndarray
            Curvatures, shape ``(n_modes,) + x.shape``.
        """
        return self._evaluate(x_m, 2)

    def rigid_shape(self, x_m) -> np.ndarray:
        """Rigid-mode deflections ``[1, x - x_cg]``, shape ``(2,) + x.shape``.

        Parameters
        ----------
        x_m : array_like
            Body stations.

        Returns
        -------
        ndarray
            Translation and rotation (about the centre of mass) shapes.
        """
        x = np.asarray(x_m, dtype=float)
        return np.stack([np.ones_like(x), x - self.x_cg_m])

    def rigid_slope(self, x_m) -> np.ndarray:
        """Rigid-mode slopes ``[0, 1]``, shape ``(2,) + x.shape``.

        Parameters
        ----------
        x_m : array_like
            Body stations.

        Returns
        -------
        ndarray
            Slopes of the translation and rotation modes.
        """
        x = np.asarray(x_m, dtype=float)
        return np.stack([np.zeros_like(x), np.ones_like(x)])

    @property
    def rigid_generalized_mass_kg(self) -> np.ndarray:
        """Generalized masses of the rigid modes: ``[mass_kg, inertia_kg_m2]``."""
        return np.array([self.mass_kg, self.inertia_kg_m2])


def _default_elements(n_modes: int) -> int:
    return max(24, 6 * (n_modes + 2))


def beam_modes(
    x_m: Sequence[float] | np.ndarray,
    EI_Nm2: Sequence[float] | np.ndarray,  # noqa: N803 (engineering symbol)
    m_kg_per_m: Sequence[float] | np.ndarray,
    *,
    n_modes: int,
    point_masses: Sequence[PointMass] | None = None,
    n_elements: int | None = None,
) -> ModeSet:
    """Free-free lateral bending modes from ``EI(x)`` and ``m(x)`` tables.

    Parameters
    ----------
    x_m : array_like, shape (n,)
        Body stations from the gimbal (forward positive), strictly increasing; the
        gimbal ``x = 0`` must be inside. Properties vary linearly between stations.
    EI_Nm2 : array_like, shape (n,)
        Bending stiffness at the stations (> 0).
    m_kg_per_m : array_like, shape (n,)
        Mass per unit length at the stations (> 0).
    n_modes : int
        Number of elastic modes returned (rigid modes excluded).
    point_masses : sequence of PointMass, optional
        Lumped masses with optional pitch rotary inertia.
    n_elements : int, optional
        Number of uniform Hermite elements; table stations, point-mass stations and the
        gimbal are added as nodes. Default ``max(24, 6 (n_modes + 2))`` (frequency error
        below 1e-5 for the requested modes on smooth tables). Above about 400 elements
        double precision limits the lowest frequencies to ~1e-6 relative.

    Returns
    -------
    ModeSet
        Frequencies, shapes normalised to ``phi_i(0) = +1``, generalized masses.

    Raises
    ------
    lvctl.InputError
        For a malformed table, point mass or option.
    lvctl.VehicleError
        When a mode has (numerically) no deflection at the gimbal and cannot be
        normalised there, or the beam has a mechanism.

    References
    ----------
    Mori (1999), eq. 2-3 (lateral beam equation, orthogonality, rigid modes
    ``Z_0 = 1``, ``Z_1 = x - x_cg``); Baron (1961), appendix C (normalisation to unit
    deflection at the aft end); Przemieniecki, *Theory of Matrix Structural Analysis*
    (1968), ch. 5 and 11 (Hermite beam element, consistent mass matrix).
    """
    if isinstance(n_modes, bool) or not isinstance(n_modes, (int, np.integer)) or n_modes < 1:
        raise InputError(f"n_modes must be a positive integer, got {n_modes!r}")
    x, cols = validate_section_table(x_m, {"EI_Nm2": EI_Nm2, "m_kg_per_m": m_kg_per_m})
    pms = validate_point_masses(point_masses, x[0], x[-1])
    if n_elements is None:
        n_elements = _default_elements(int(n_modes))
    elif isinstance(n_elements, bool) or not isinstance(n_elements, (int, np.integer)):
        raise InputError(f"n_elements must be a positive integer, got {n_elements!r}")
    elif n_elements < 1:
        raise InputError(f"n_elements must be a positive integer, got {n_elements!r}")
    req = np.concatenate([x, [0.0], [pm.x_m for pm in pms]])
    nodes = build_mesh(req, x[0], x[-1], int(n_elements))
    k, m = beam_matrices(nodes, x, cols["EI_Nm2"], cols["m_kg_per_m"], pms)
    rigid = np.zeros((2 * nodes.size, 2))
    rigid[0::2, 0] = 1.0
    rigid[0::2, 1] = nodes
    rigid[1::2, 1] = 1.0
    omega2, vec = lowest_modes(k, m, rigid, int(n_modes), what="beam_modes")
    i0 = int(np.flatnonzero(nodes == 0.0)[0])
    w0 = vec[2 * i0, :]
    peak = np.max(np.abs(vec[0::2, :]), axis=0)
    weak = np.flatnonzero(np.abs(w0) < 1e-6 * peak)
    if weak.size:
        raise VehicleError(
            f"beam_modes: mode {int(weak[0]) + 1} has a node at the gimbal (phi(0) = "
            f"{w0[weak[0]]:.3g} of its peak {peak[weak[0]]:.3g}); it cannot be normalised "
            "to phi(0) = 1"
        )
    vec = vec / w0[None, :]
    gen = np.einsum("im,ij,jm->m", vec, m, vec)
    dofs = vec.T.reshape(int(n_modes), nodes.size, 2)
    # rigid properties from the same mass matrix (exactly consistent with the modes)
    r0 = np.zeros(2 * nodes.size)
    r0[0::2] = 1.0
    r1 = np.zeros(2 * nodes.size)
    r1[0::2] = nodes
    r1[1::2] = 1.0
    mass = float(r0 @ m @ r0)
    x_cg = float(r0 @ m @ r1) / mass
    rc = r1 - x_cg * r0
    inertia = float(rc @ m @ rc)
    arrays = [np.sqrt(omega2) / (2 * np.pi), gen, nodes, dofs, x.copy(), cols["m_kg_per_m"].copy()]
    for a in arrays:
        a.setflags(write=False)
    return ModeSet(
        frequencies_hz=arrays[0],
        generalized_mass_kg=arrays[1],
        nodes_m=arrays[2],
        dofs=arrays[3],
        mass_kg=mass,
        x_cg_m=x_cg,
        inertia_kg_m2=inertia,
        x_table_m=arrays[4],
        m_table_kg_per_m=arrays[5],
        point_masses=pms,
    )
