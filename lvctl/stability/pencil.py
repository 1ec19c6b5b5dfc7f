"""Eigenvalues of second-order matrix systems ``M x'' + D x' + K x = 0``.

References
----------
.. [1] Hopkins, A. S. & Davis, W. F., "Interaction of the Space Shuttle control system
   with pogo", 1972:
   structure, feedline, engine and control assembled as a quadratic pencil on a
   mixed state vector; closed-loop frequencies and damping from its roots.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from lvctl.errors import InputError

__all__ = ["PencilModes", "quadratic_eigen"]


@dataclass(frozen=True)
class PencilModes:
    """Roots of a quadratic pencil, one per oscillatory mode or real root.

    Attributes
    ----------
    eigenvalues : ndarray of complex, shape (n_roots,)
        Roots ``s``; of a conjugate pair only the one with ``Im(s) >= 0`` is kept.
    frequencies_hz : ndarray
        ``|s| / (2 pi)`` (undamped natural frequency).
    damping : ndarray
        ``-Re(s) / |s|`` (negative: unstable). ``nan`` for a root at ``s = 0``.
    participation : ndarray, shape (n_roots, n_coordinates)
        Share of each coordinate in the root's eigenvector (rows sum to 1).
    names : tuple of str
        Coordinate names.
    """

    eigenvalues: np.ndarray
    frequencies_hz: np.ndarray
    damping: np.ndarray
    participation: np.ndarray
    names: tuple[str, ...]

    @property
    def stable(self) -> bool:
        """True when every root has a negative real part."""
        return bool(np.all(self.eigenvalues.real < 0))

    def dominant(self, name: str) -> int:
        """Index of the root in which coordinate ``name`` participates most."""
        j = self.names.index(name)
        return int(np.argmax(self.participation[:, j]))


def quadratic_eigen(
    M: np.ndarray,
    D: np.ndarray,
    K: np.ndarray,
    *,
    names: Sequence[str] | None = None,
) -> PencilModes:
    """Solve ``(s^2 M + s D + K) v = 0``.

    Parameters
    ----------
    M, D, K : ndarray, shape (n, n)
        Mass, damping and stiffness; need not be symmetric (feedback makes them
        unsymmetric). ``M`` may be singular (algebraic coordinates): the
        generalized eigenproblem is solved and infinite roots dropped.
    names : sequence of str, optional
        Coordinate names (default ``x0, x1, ...``).

    Returns
    -------
    PencilModes
        Roots sorted by frequency.

    Notes
    -----
    Linearised as the companion pencil
    ``A = [[0, I], [-K, -D]]``, ``B = [[I, 0], [0, M]]``, ``A w = s B w`` with
    ``w = [v, s v]``.
    """
    M, D, K = (np.atleast_2d(np.asarray(a, dtype=float)) for a in (M, D, K))
    n = M.shape[0]
    for label, a in (("M", M), ("D", D), ("K", K)):
        if a.shape != (n, n):
            raise InputError(f"quadratic_eigen: {label} has shape {a.shape}, expected {(n, n)}")
        if not np.all(np.isfinite(a)):
            raise InputError(f"quadratic_eigen: {label} has non-finite entries")
    names = tuple(names) if names is not None else tuple(f"x{i}" for i in range(n))
    if len(names) != n:
        raise InputError(f"quadratic_eigen: {len(names)} names for {n} coordinates")
    eye, zero = np.eye(n), np.zeros((n, n))
    A = np.block([[zero, eye], [-K, -D]])
    B = np.block([[eye, zero], [zero, M]])
    w, vr = scipy.linalg.eig(A, B)
    finite = np.isfinite(w)
    w, vr = w[finite], vr[:, finite]
    keep = w.imag >= -1e-12 * np.maximum(1.0, np.abs(w))
    w, vr = w[keep], vr[:n, keep]
    mag = np.abs(w)
    with np.errstate(invalid="ignore", divide="ignore"):
        zeta = np.where(mag > 0, -w.real / mag, np.nan)
    part = np.abs(vr) ** 2
    part = part / np.maximum(part.sum(axis=0, keepdims=True), np.finfo(float).tiny)
    order = np.lexsort((w.real, mag))
    return PencilModes(
        eigenvalues=w[order],
        frequencies_hz=mag[order] / (2 * np.pi),
        damping=zeta[order],
        participation=part[:, order].T,
        names=names,
    )
