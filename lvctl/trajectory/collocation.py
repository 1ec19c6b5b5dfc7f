"""Radau pseudospectral collocation: nodes, weights and Lagrange matrices.

The Legendre-Gauss-Radau (LGR) transcription of an optimal-control phase, segment by
segment: in each segment of the normalised interval ``tau in [-1, 1]`` the state is a
polynomial of degree ``order`` through the ``order`` LGR nodes plus the segment end
``tau = +1``, and the dynamics are collocated at the LGR nodes::

    D @ x_seg = (dt / dtau) * f(x_col, u_col)

with ``D`` the ``order x (order + 1)`` differentiation matrix below. Adjacent segments
share their boundary node ("compressed"). The control is given at the LGR nodes of each
segment (a polynomial of degree ``order - 1``); its values and rates at the segment ends
follow from :func:`lagrange_matrices`.

This is the discretisation used by dymos's ``Radau`` transcription, so an NLP built on
:class:`RadauGrid` at the same segment count and order is the same NLP as dymos's.

References
----------
Garg, D. et al. (2010), "A unified framework for the numerical solution of optimal
control problems using pseudospectral methods", Automatica 46, pp. 1843-1851
(LGR nodes, differentiation matrix, collocation conditions).
Abramowitz, M. and Stegun, I. (1964), Handbook of Mathematical Functions, 25.4.31
(Radau quadrature weights).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.polynomial import legendre

from lvctl.errors import InputError

__all__ = ["lgr_nodes", "lagrange_matrices", "RadauGrid", "radau_grid"]


def lgr_nodes(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Legendre-Gauss-Radau nodes and weights on ``[-1, 1)``.

    Parameters
    ----------
    n : int
        Number of nodes (>= 1); the first node is ``-1``.

    Returns
    -------
    tau : numpy.ndarray
        The ``n`` nodes, increasing: the roots of ``P_{n-1}(tau) + P_n(tau)``.
    weights : numpy.ndarray
        Quadrature weights: the rule is exact for polynomials of degree ``2 n - 2``.

    References
    ----------
    Abramowitz and Stegun (1964), 25.4.31: ``w_0 = 2 / n**2``,
    ``w_i = (1 - tau_i) / (n**2 P_{n-1}(tau_i)**2)``.
    """
    if not isinstance(n, (int, np.integer)) or n < 1:
        raise InputError(f"lgr_nodes: number of nodes n must be an integer >= 1, got {n!r}")
    n = int(n)
    if n == 1:
        return np.array([-1.0]), np.array([2.0])
    c = np.zeros(n + 1)
    c[n - 1] = c[n] = 1.0
    tau = np.sort(legendre.legroots(c).real)
    tau[0] = -1.0
    # one Newton step on the interior roots for full accuracy
    dc = legendre.legder(c)
    tau[1:] -= legendre.legval(tau[1:], c) / legendre.legval(tau[1:], dc)
    p_nm1 = legendre.legval(tau, np.eye(n)[n - 1])
    w = (1.0 - tau) / (n**2 * p_nm1**2)
    w[0] = 2.0 / n**2
    return tau, w


def lagrange_matrices(nodes, points) -> tuple[np.ndarray, np.ndarray]:
    """Interpolation and differentiation matrices of the Lagrange basis on ``nodes``.

    Parameters
    ----------
    nodes : array_like
        Distinct interpolation nodes ``x_j`` (length ``m``).
    points : array_like
        Evaluation points ``s_i`` (length ``k``), any, nodes included.

    Returns
    -------
    L : numpy.ndarray
        ``(k, m)``, ``L[i, j] = l_j(s_i)``: values at the points of the polynomial of
        degree ``m - 1`` through ``(x_j, y_j)`` are ``L @ y``.
    D : numpy.ndarray
        ``(k, m)``, ``D[i, j] = l_j'(s_i)``: its derivative at the points is ``D @ y``.

    References
    ----------
    Garg et al. (2010) (differentiation matrix of the Lagrange basis).
    """
    x = np.asarray(nodes, dtype=float).ravel()
    s = np.asarray(points, dtype=float).ravel()
    m = x.size
    if m < 1 or np.unique(x).size != m or not np.all(np.isfinite(x)):
        raise InputError(f"lagrange_matrices: nodes must be distinct and finite, got {x!r}")
    if not np.all(np.isfinite(s)):
        raise InputError(f"lagrange_matrices: points must be finite, got {s!r}")
    diff = x[:, None] - x[None, :]
    np.fill_diagonal(diff, 1.0)
    denom = np.prod(diff, axis=1)  # prod_{k != j} (x_j - x_k)
    ds = s[:, None] - x[None, :]  # (k, m): s_i - x_k
    L = np.empty((s.size, m))
    D = np.zeros((s.size, m))
    for j in range(m):
        others = [q for q in range(m) if q != j]
        L[:, j] = np.prod(ds[:, others], axis=1) / denom[j]
        for r in others:
            rest = [q for q in others if q != r]
            D[:, j] += np.prod(ds[:, rest], axis=1) / denom[j]
    return L, D


@dataclass(frozen=True)
class RadauGrid:
    """A compressed Radau transcription grid on the normalised phase ``[0, 1]``.

    Attributes
    ----------
    n_segments, order : int
        Number of equal segments and LGR nodes per segment.
    tau_seg : numpy.ndarray
        ``order + 1`` nodes of one segment on ``[-1, 1]``: the LGR nodes and ``+1``.
    fraction : numpy.ndarray
        ``n_segments * order + 1`` state nodes as fractions of the phase duration.
    state_diff : numpy.ndarray
        ``(order, order + 1)``: d/dtau at the LGR nodes of the state polynomial through
        ``tau_seg``.
    control_interp, control_diff : numpy.ndarray
        ``(order + 1, order)``: value and d/dtau at ``tau_seg`` of the control polynomial
        through the LGR nodes (rows ``0`` and ``-1`` are the segment ends).
    dt_dtau_per_duration : float
        ``dt / dtau`` in a segment divided by the phase duration: ``1 / (2 n_segments)``.
    """

    n_segments: int
    order: int
    tau_seg: np.ndarray
    fraction: np.ndarray
    state_diff: np.ndarray
    control_interp: np.ndarray
    control_diff: np.ndarray
    dt_dtau_per_duration: float

    @property
    def n_nodes(self) -> int:
        """Number of state nodes (segment boundaries shared)."""
        return self.n_segments * self.order + 1

    def segment_columns(self, k: int) -> slice:
        """Columns of the state nodes of segment ``k`` (``order + 1`` of them)."""
        return slice(k * self.order, (k + 1) * self.order + 1)


def radau_grid(n_segments: int, order: int) -> RadauGrid:
    """Build the compressed Radau grid of ``n_segments`` equal segments.

    Parameters
    ----------
    n_segments : int
        Number of segments (>= 1).
    order : int
        LGR nodes per segment (>= 1).

    Returns
    -------
    RadauGrid
        Nodes and matrices.

    References
    ----------
    Garg et al. (2010) (the Radau transcription, applied segment by segment).
    """
    for name, v in (("n_segments", n_segments), ("order", order)):
        if not isinstance(v, (int, np.integer)) or v < 1:
            raise InputError(f"radau_grid: {name} must be an integer >= 1, got {v!r}")
    tau_c, _ = lgr_nodes(order)
    tau_s = np.append(tau_c, 1.0)
    _, d_state = lagrange_matrices(tau_s, tau_c)
    l_ctrl, d_ctrl = lagrange_matrices(tau_c, tau_s)
    frac = [(k + 0.5 * (tau_s[:-1] + 1.0)) / n_segments for k in range(n_segments)]
    frac = np.append(np.concatenate(frac), 1.0)
    return RadauGrid(n_segments=int(n_segments), order=int(order), tau_seg=tau_s,
                     fraction=frac, state_diff=d_state, control_interp=l_ctrl,
                     control_diff=d_ctrl, dt_dtau_per_duration=0.5 / n_segments)
