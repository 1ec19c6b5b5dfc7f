"""Second-order (``M, D, K``) form of the POGO loop: several axial modes, several lines.

Coordinates (a mixed vector, as Hopkins & Davis): modal displacements ``u_i``;
per line the volume through the feedline ``V_s`` (``Q_s = V_s'``), the
accumulator volume ``V_a`` (if installed), the discharge volume ``V_d``
(``Q_d = V_d'``) and the suction pressure ``p_s``; the chamber pressure ``p_c``.
Rows (Mori 1999, eq. 28 and 31-36 with the lumped line, ``tau -> 0``)::

    u_i'' + 2 zeta_i w_i u_i' + w_i^2 u_i - g K_T,i p_c = 0            (28)
    L_l V_s'' - rho h sum_i U_i(x_t) u_i'' + p_s = 0                   (31-32)
    L_a V_a'' + R_a V_a' + K_a V_a - p_s = 0                           (33)
    C_b p_s' - V_s' + V_a' + V_d' - A_l sum_i U_i(x_p) u_i' = 0         (34)
    (L_p + L_d) V_d'' + (R_p + R_d) V_d' + p_c - a p_s = 0              (35)
    tau_c p_c' + p_c - sum_lines K V_d' = 0                            (36)

References
----------
.. [1] Mori, H., Control Engineering Practice 7 (1999), eq. 28-36.
.. [2] Hopkins, A. S. & Davis, W. F., NASA TM X-2610 (1972), eq. 24-25.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from lvctl.pogo.model import Engine, FeedLine, ModalState
from lvctl.stability.pencil import PencilModes, quadratic_eigen

__all__ = ["PogoPencil", "pogo_pencil", "pencil_feed_response", "pogo_modes", "ModeDamping"]


@dataclass(frozen=True)
class PogoPencil:
    """``M x'' + D x' + K x = 0`` of the POGO loop.

    Attributes
    ----------
    M, D, K : ndarray
        Coefficient matrices (unsymmetric; ``M`` singular: first-order rows).
    names : tuple of str
        Coordinate names: ``u:<mode>``, ``Vs:<line>``, ``Va:<line>``, ``Vd:<line>``,
        ``ps:<line>``, ``pc``.
    n_modes : int
        Number of structural coordinates (they come first).
    """

    M: np.ndarray
    D: np.ndarray
    K: np.ndarray
    names: tuple[str, ...]
    n_modes: int


def pogo_pencil(
    modes: Sequence[ModalState],
    lines: Sequence[FeedLine],
    engine: Engine,
    *,
    propulsion_gain: float = 1.0,
) -> PogoPencil:
    """Assemble the lumped-line POGO loop as a quadratic pencil.

    Parameters
    ----------
    modes : sequence of ModalState
        Axial modes at one flight time.
    lines : sequence of FeedLine
        Active lines (their ``transit_time_s`` is ignored: lumped line).
    engine : Engine
        Engine.
    propulsion_gain : float
        Factor on every thrust gain ``K_T,i``.

    Returns
    -------
    PogoPencil
        Matrices and coordinate names.

    References
    ----------
    Mori (1999), eq. 28, 31-36; Hopkins & Davis (1972), eq. 24.
    """
    names = [f"u:{m.name}" for m in modes]
    for ln in lines:
        names += [f"Vs:{ln.name}"]
        if ln.accumulator is not None:
            names += [f"Va:{ln.name}"]
        names += [f"Vd:{ln.name}", f"ps:{ln.name}"]
    names.append("pc")
    idx = {n: k for k, n in enumerate(names)}
    n = len(names)
    M, D, K = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
    ipc = idx["pc"]
    for i, m in enumerate(modes):
        w = m.omega_rad_s
        M[i, i], D[i, i], K[i, i] = 1.0, 2 * m.damping * w, w**2
        K[i, ipc] = -propulsion_gain * m.thrust_gain(engine)
    row = len(modes)
    for ln in lines:
        vs, vd, ps = idx[f"Vs:{ln.name}"], idx[f"Vd:{ln.name}"], idx[f"ps:{ln.name}"]
        M[row, vs], K[row, ps] = ln.inertance_kg_m4, 1.0
        for i, m in enumerate(modes):
            M[row, i] = -ln.density_kg_m3 * ln.tank_height_m * m.shape_tank[ln.name]
        row += 1
        if ln.accumulator is not None:
            va, acc = idx[f"Va:{ln.name}"], ln.accumulator
            M[row, va], D[row, va], K[row, va] = (
                acc.inertance_kg_m4, acc.resistance_Pa_s_m3, acc.stiffness_Pa_m3)
            K[row, ps] = -1.0
            row += 1
            D[row, va] = 1.0
        D[row, ps], D[row, vs], D[row, vd] = ln.cavitation_compliance_m3_Pa, -1.0, 1.0
        for i, m in enumerate(modes):
            D[row, i] = -ln.area_m2 * m.shape_pump[ln.name]
        row += 1
        M[row, vd], D[row, vd] = ln.discharge_inertance_kg_m4, ln.discharge_resistance_Pa_s_m3
        K[row, ipc], K[row, ps] = 1.0, -ln.pump_gain
        row += 1
        D[ipc, vd] = -engine.combustion_gain(ln)
    D[ipc, ipc], K[ipc, ipc] = engine.combustion_lag_s, 1.0
    return PogoPencil(M=M, D=D, K=K, names=tuple(names), n_modes=len(modes))


def pencil_feed_response(pencil: PogoPencil, s) -> np.ndarray:
    """``p_c / u''_i`` of the pencil's feed rows (structure rows removed).

    Prescribes ``u = e_i / s^2`` and solves the feed rows; the independent check
    of :func:`lvctl.pogo.transfer.feed_response` with ``lumped=True``.

    Parameters
    ----------
    pencil : PogoPencil
        From :func:`pogo_pencil`.
    s : complex or array_like
        Laplace variable (non-zero).

    Returns
    -------
    ndarray of complex, shape (n_s, n_modes)
        Chamber pressure per modal acceleration.
    """
    s = np.atleast_1d(np.asarray(s, dtype=complex))
    nm = pencil.n_modes
    f = slice(nm, None)
    out = np.empty((s.size, nm), dtype=complex)
    for k, sk in enumerate(s):
        a = sk**2 * pencil.M[f, f] + sk * pencil.D[f, f] + pencil.K[f, f]
        b = -(pencil.M[f, :nm] + pencil.D[f, :nm] / sk)  # times s^2 u with u = e_i / s^2
        out[k] = np.linalg.solve(a, b)[-1]
    return out


def unstable_root_count(roots: PencilModes, *, tol: float = 1e-9) -> int:
    """Right-half-plane roots counted with their conjugates (comparable to Nyquist's ``Z``).

    Parameters
    ----------
    roots : PencilModes
        Eigenvalues of a pencil.
    tol : float
        Real parts above this count as unstable.
    """
    ev = roots.eigenvalues
    bad = ev.real > tol * np.maximum(1.0, np.abs(ev))
    return int(np.sum(np.where(ev.imag[bad] > 1e-12 * np.abs(ev[bad]), 2, 1)))


def _equilibrate(M, D, K, sweeps: int = 4):
    """Row and column scaling of ``M, D, K`` (eigenvalues unchanged)."""
    r = np.ones(M.shape[0])
    c = np.ones(M.shape[1])
    A = np.abs(M) + np.abs(D) + np.abs(K)
    for _ in range(sweeps):
        B = A * r[:, None] * c[None, :]
        rr = np.sqrt(np.where(B.max(axis=1) > 0, B.max(axis=1), 1.0))
        r /= rr
        B = A * r[:, None] * c[None, :]
        cc = np.sqrt(np.where(B.max(axis=0) > 0, B.max(axis=0), 1.0))
        c /= cc
    S = np.diag(c)
    R = np.diag(r)
    return R @ M @ S, R @ D @ S, R @ K @ S


def pogo_modes(pencil: PogoPencil) -> PencilModes:
    """Closed-loop roots of the pencil (via :func:`lvctl.stability.quadratic_eigen`).

    Rows and columns are equilibrated first (pressures and volumes differ by ten
    orders of magnitude); participations refer to the scaled coordinates.

    Parameters
    ----------
    pencil : PogoPencil
        From :func:`pogo_pencil`.

    Returns
    -------
    PencilModes
        Roots, frequencies, damping ratios.
    """
    M, D, K = _equilibrate(pencil.M, pencil.D, pencil.K)
    return quadratic_eigen(M, D, K, names=pencil.names)


@dataclass(frozen=True)
class ModeDamping:
    """Closed-loop damping of one axial mode.

    Attributes
    ----------
    name : str
        Mode name.
    freq_hz : float
        Closed-loop frequency of the root the mode dominates.
    damping : float
        ``-Re(s)/|s|`` of that root.
    """

    name: str
    freq_hz: float
    damping: float


def mode_damping(pencil: PogoPencil, roots: PencilModes | None = None) -> list[ModeDamping]:
    """Damping of the oscillatory root each structural coordinate dominates.

    Parameters
    ----------
    pencil : PogoPencil
        The coupled pencil (:func:`pogo_pencil`).
    roots : PencilModes, optional
        Its eigenvalues, if already computed.
    """
    roots = roots if roots is not None else pogo_modes(pencil)
    osc = np.flatnonzero(roots.eigenvalues.imag > 1e-9)
    out = []
    for i in range(pencil.n_modes):
        k = osc[np.argmax(roots.participation[osc, i])]
        out.append(ModeDamping(pencil.names[i][2:], float(roots.frequencies_hz[k]),
                               float(roots.damping[k])))
    return out


__all__ += ["mode_damping", "unstable_root_count"]
