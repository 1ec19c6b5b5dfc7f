"""Batched frequency responses of many state-space systems at many frequencies.

``G(x) = C (x I - A)^-1 B + D`` at ``x = j 2 pi f`` (continuous) or
``x = exp(j 2 pi f dt)`` (discrete) for a stack of systems of equal dimensions
(time slices of a flight, dispersions).

Method (``method="auto"``): each ``A`` is balanced (diagonal similarity) and
diagonalised, ``A = V diag(lambda) V^-1`` (block by block when the sparsity
pattern is block triangular, as in series connections: the eigenvalues of a
lightly damped bending block are then accurate relative to that block, not to
the stiffest part of the loop), so that
``G(x) = sum_i r_i / (x - lambda_i) + D`` with residues
``r_i = (C V)_i (V^-1 B)_i``; one batched matrix product then gives every
frequency of every slice. Partial fractions can lose accuracy in two ways,
both detected and repaired:

* an ill-conditioned eigenvector matrix (nearly defective ``A``, e.g. cascaded
  identical filters): the slice is evaluated by direct solves instead;
* cancellation between the terms where ``|G|`` is much smaller than
  ``sum_i |r_i| / |x - lambda_i|`` (steep roll-off far above the poles, deep
  notches): the estimated relative rounding error
  ``eps * cond(V) * sum_i |r_i|/|x - lambda_i| / |G|`` is computed for every
  point and the points above ``rtol`` are recomputed by direct solves of the
  balanced ``(x I - A) X = B``.

Near a lightly damped pole the partial-fraction form keeps full relative
accuracy: the dominant term ``r_i/(x - lambda_i)`` is one division, whose
error is that of ``lambda_i`` relative to the distance ``|x - lambda_i|``, the
same conditioning any method (including a direct solve) has there.

References
----------
Mori (1999), section 5: stability examined in time slices with Bode and
Nyquist plots of the frequency response.
"""

from __future__ import annotations

from collections.abc import Sequence

import control
import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.csgraph

from lvctl.errors import InputError

__all__ = ["freqresp_batch", "freqresp_systems", "eval_points"]

_EPS = np.finfo(float).eps
_COND_LIMIT = 1e8
#: counts from the last call of :func:`freqresp_batch` (diagnostics for benchmarks)
_STATS: dict[str, int] = {}
_CHUNK_ELEMENTS = 2**18


def eval_points(freq_hz, *, sample_time_s: float | None = None) -> np.ndarray:
    """Complex evaluation points ``j 2 pi f`` or ``exp(j 2 pi f dt)``.

    Parameters
    ----------
    freq_hz : array_like, shape (n_freq,)
        Frequencies, Hz (finite, >= 0).
    sample_time_s : float, optional
        Sampling period for discrete systems.

    Returns
    -------
    ndarray, shape (n_freq,), complex

    References
    ----------
    Mori (1999), eq. 26 (``z = exp(s T)``).
    """
    f = np.asarray(freq_hz, dtype=float)
    if f.ndim != 1 or f.size == 0 or not np.all(np.isfinite(f)) or np.any(f < 0):
        raise InputError(f"freq_hz must be a non-empty 1-D array of finite values >= 0, got {f!r}")
    w = 2.0 * np.pi * f
    if sample_time_s is None:
        return 1j * w
    dt = float(sample_time_s)
    if not np.isfinite(dt) or dt <= 0:
        raise InputError(f"sample_time_s must be finite and > 0, got {sample_time_s!r}")
    return np.exp(1j * w * dt)


def _as_stack(name: str, X, ndim_tail: int = 2) -> np.ndarray:
    try:
        arr = np.asarray(X, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a real numeric array") from None
    if arr.ndim == ndim_tail:
        arr = arr[None]
    if arr.ndim != ndim_tail + 1:
        raise InputError(f"{name} must have shape (n_slices, rows, cols), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))[0]
        raise InputError(f"{name} has a non-finite entry at index {tuple(int(i) for i in bad)}")
    return arr


def _balance(A, B, C):
    """Balance every A by a diagonal similarity (LAPACK gebal, scaling only)."""
    Ab, Bb, Cb = A.copy(), B.copy(), C.copy()
    for k in range(A.shape[0]):
        _, (sc, _perm) = scipy.linalg.matrix_balance(A[k], permute=False, separate=True)
        Ab[k] = A[k] * (1.0 / sc)[:, None] * sc[None, :]
        Bb[k] = B[k] / sc[:, None]
        Cb[k] = C[k] * sc[None, :]
    return Ab, Bb, Cb


def _bmm(X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """Batched ``X @ Y`` for thin ``Y`` without BLAS threads (einsum's own loops).

    Threaded BLAS on many tiny products was erratic on a shared 2-core machine
    (0.3 to 3 s for the same sweep); einsum keeps it steady.
    """
    return np.einsum("sfn,snk->sfk", X, Y, optimize=False)


def _resolvent_diag(x: np.ndarray, lam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``1/(x_f - lambda_i)`` and its modulus, with real arithmetic (faster than complex ``/``)."""
    dr = x.real[None, :, None] - lam.real[:, None, :]
    di = x.imag[None, :, None] - lam.imag[:, None, :]
    den = dr * dr
    den += di * di
    out = np.empty(den.shape, dtype=complex)
    out.real = dr / den
    out.imag = -di / den
    return out, 1.0 / np.sqrt(den)


def _zero_markov_count(Ab, Bb, Cb, q_max: int = 2) -> np.ndarray:
    """Number of leading Markov parameters ``C A^k B`` that vanish to rounding, per slice."""
    S = Ab.shape[0]
    q = np.zeros(S, dtype=int)
    alive = np.ones(S, dtype=bool)
    normA = np.linalg.norm(Ab, axis=(1, 2))
    scale = np.linalg.norm(Cb, axis=(1, 2)) * np.linalg.norm(Bb, axis=(1, 2))
    X = Bb.copy()
    for k in range(q_max):
        Mk = np.linalg.norm(Cb @ X, axis=(1, 2))
        zero = Mk <= 1e3 * _EPS * scale * normA**k
        alive &= zero
        q[alive] = k + 1
        if not alive.any():
            break
        X = Ab @ X
    return q


def _triangular_blocks(Ab: np.ndarray) -> list[np.ndarray] | None:
    """State blocks making every A block upper triangular (strongly connected components).

    Series connections (filter -> actuator -> vehicle -> sensors) give a block
    triangular ``A``; eigenvalues of each diagonal block are then computed apart,
    accurate relative to that block instead of to the whole (stiff) matrix. The
    pattern is the union over slices. Returns None for a single block.
    """
    pattern = np.any(Ab != 0, axis=0)
    ncomp, lab = scipy.sparse.csgraph.connected_components(
        scipy.sparse.csr_matrix(pattern), directed=True, connection="strong"
    )
    if ncomp == 1:
        return None
    dep = np.zeros((ncomp, ncomp), dtype=bool)  # dep[c, d]: block c reads states of d
    ii, jj = np.nonzero(pattern)
    dep[lab[ii], lab[jj]] = True
    np.fill_diagonal(dep, False)
    waiting = dep.sum(axis=0)  # blocks that read d and are not yet placed
    order, ready = [], [c for c in range(ncomp) if waiting[c] == 0]
    while ready:
        c = ready.pop()
        order.append(c)
        for d in np.flatnonzero(dep[c]):
            waiting[d] -= 1
            if waiting[d] == 0:
                ready.append(d)
    return [np.flatnonzero(lab == c) for c in order]


def _block_eig(Ap: np.ndarray, sizes: list[int]) -> tuple[np.ndarray, np.ndarray]:
    """Eigen-decomposition of block upper-triangular matrices, block by block.

    Eigenvalues of block ``k`` come from its diagonal block; the eigenvector has
    zeros below block ``k`` and, above it, solves ``(A_bb - lambda I) v_b =
    -sum_c A_bc v_c`` upwards (raises LinAlgError when ``lambda`` is also an
    eigenvalue of ``A_bb``).
    """
    S, n, _ = Ap.shape
    starts = np.cumsum([0] + list(sizes))
    lam = np.empty((S, n), dtype=complex)
    V = np.zeros((S, n, n), dtype=complex)
    for k in range(len(sizes)):
        a, b = starts[k], starts[k + 1]
        lk, Uk = np.linalg.eig(Ap[:, a:b, a:b])
        lam[:, a:b] = lk
        V[:, a:b, a:b] = Uk
        for c in range(k - 1, -1, -1):
            ca, cb = starts[c], starts[c + 1]
            rhs = -(Ap[:, ca:cb, cb:b] @ V[:, cb:b, a:b])  # (S, nb_c, m_k)
            M = Ap[:, None, ca:cb, ca:cb] - lk[:, :, None, None] * np.eye(cb - ca)
            V[:, ca:cb, a:b] = np.linalg.solve(M, rhs.transpose(0, 2, 1)[..., None])[
                ..., 0
            ].transpose(0, 2, 1)
    V /= np.linalg.norm(V, axis=1, keepdims=True)
    return lam, V


def _direct(Ab, Bb, Cb, D, x, chunk: int = 256) -> np.ndarray:
    """``C (x I - A)^-1 B + D`` by LU solves, one system, points ``x``."""
    n = Ab.shape[0]
    out = np.empty((x.size, Cb.shape[0], Bb.shape[1]), dtype=complex)
    eye = np.eye(n)
    for lo in range(0, x.size, chunk):
        xs = x[lo : lo + chunk]
        M = xs[:, None, None] * eye - Ab
        try:
            X = np.linalg.solve(M, np.broadcast_to(Bb, (xs.size,) + Bb.shape))
            out[lo : lo + chunk] = Cb @ X + D
        except np.linalg.LinAlgError:
            for i in range(xs.size):
                try:
                    out[lo + i] = Cb @ np.linalg.solve(M[i], Bb) + D
                except np.linalg.LinAlgError:  # evaluation exactly at a pole
                    out[lo + i] = complex(np.inf, np.nan)
    return out


def freqresp_batch(
    A,
    B,
    C,
    D,
    freq_hz,
    *,
    sample_time_s: float | None = None,
    method: str = "auto",
    rtol: float = 1e-10,
) -> np.ndarray:
    """Frequency responses of a stack of state-space systems.

    Parameters
    ----------
    A : array_like, shape (n_slices, n, n)
    B : array_like, shape (n_slices, n, n_in)
    C : array_like, shape (n_slices, n_out, n)
    D : array_like, shape (n_slices, n_out, n_in)
        The systems (a single system may be given without the slice axis).
    freq_hz : array_like, shape (n_freq,)
        Frequencies, Hz.
    sample_time_s : float, optional
        Sampling period: the systems are discrete and are evaluated at
        ``z = exp(j 2 pi f sample_time_s)``. Default: continuous, ``s = j 2 pi f``.
    method : {"auto", "direct"}
        ``"auto"``: modal (partial-fraction) evaluation with per-point error
        estimate and direct-solve repair (module notes); ``"direct"``: LU solve
        at every point (slow reference).
    rtol : float
        Estimated relative error above which a point is recomputed directly.

    Returns
    -------
    ndarray, shape (n_slices, n_freq, n_out, n_in), complex

    References
    ----------
    Mori (1999), section 5 (time-slice frequency responses).
    """
    A = _as_stack("A", A)
    S, n, n2 = A.shape
    if n != n2 or n == 0:
        raise InputError(f"A must be square with n >= 1 per slice, got {A.shape}")
    B = _as_stack("B", B)
    C = _as_stack("C", C)
    D = _as_stack("D", D)
    m, p = B.shape[2], C.shape[1]
    for name, arr, shape in (("B", B, (S, n, m)), ("C", C, (S, p, n)), ("D", D, (S, p, m))):
        if arr.shape != shape:
            raise InputError(
                f"{name} must have shape {shape} to match A {A.shape}, got {arr.shape}"
            )
    if method not in ("auto", "direct"):
        raise InputError(f"method must be 'auto' or 'direct', got {method!r}")
    x = eval_points(freq_hz, sample_time_s=sample_time_s)
    F = x.size
    Ab, Bb, Cb = _balance(A, B, C)
    out = np.empty((S, F, p, m), dtype=complex)
    if method == "direct":
        for k in range(S):
            out[k] = _direct(Ab[k], Bb[k], Cb[k], D[k], x)
        return out

    blocks = _triangular_blocks(Ab)
    lam = V = None
    if blocks is not None:
        perm = np.concatenate(blocks)
        Ab, Bb, Cb = Ab[:, perm][:, :, perm], Bb[:, perm], Cb[:, :, perm]
        try:
            lam, V = _block_eig(Ab, [b.size for b in blocks])
        except np.linalg.LinAlgError:  # an eigenvalue shared by two blocks
            lam = V = None
    if lam is None:
        lam, V = np.linalg.eig(Ab)
    cond = np.linalg.cond(V)
    bad_slice = ~np.isfinite(cond) | (cond > _COND_LIMIT)
    if bad_slice.any():
        V[bad_slice] = np.eye(n)
        cond[bad_slice] = 1.0
    Vinv = np.linalg.inv(V)
    Ct = Cb @ V  # (S, p, n)
    Bt = Vinv @ Bb  # (S, n, m)
    res = (Ct.transpose(0, 2, 1)[:, :, :, None] * Bt[:, :, None, :]).reshape(S, n, p * m)
    # error scale of each residue: |C| |V| and |V^-1| |B| bound the rounding of C V and
    # V^-1 B entry by entry (a weakly coupled mode's residue is small, its error is not)
    aCt = np.abs(Cb) @ np.abs(V)
    aBt = np.abs(Vinv) @ np.abs(Bb)
    absres = np.ascontiguousarray(
        (aCt.transpose(0, 2, 1)[:, :, :, None] * aBt[:, :, None, :]).reshape(S, n, p * m)
    )
    # rounding of the partial-fraction sum: about eps * sum|terms| / |G| (measured ratio
    # of actual error to this estimate <= 2 on flexible-vehicle loops); a poorly
    # conditioned eigenvector matrix inflates it further
    scale = 4.0 * _EPS * np.maximum(1.0, cond / 1e3)
    # second form for the roll-off: with the q leading Markov parameters C A^k B zero,
    # G - D = x^-q sum_i r_i lambda_i^q / (x - lambda_i), free of that cancellation
    # (q <= 2: a larger q amplified the eigen-data errors, measured up to 4e-9 at q = 6)
    q = _zero_markov_count(Ab, Bb, Cb)
    lam_q = lam ** q[:, None]
    res_q = res * lam_q[:, :, None]
    absres_q = absres * np.abs(lam_q)[:, :, None]
    redo = np.zeros((S, F), dtype=bool)
    Dflat = D.reshape(S, 1, p * m)
    absD = np.abs(Dflat)
    step = max(1, int(_CHUNK_ELEMENTS // (F * n)))  # slices per chunk: keep temporaries in cache
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for lo in range(0, S, step):
            sl = slice(lo, min(S, lo + step))
            R, absR = _resolvent_diag(x, lam[sl])  # (k, F, n): 1/(x - lambda_i)
            G = _bmm(R, res[sl]) + Dflat[sl]
            est = scale[sl, None, None] * (_bmm(absR, absres[sl]) + absD[sl]) / np.abs(G)
            worst = est.max(axis=2)
            qs = q[sl]
            if qs.any():
                xq = x[None, :] ** -qs[:, None]  # (k, F)
                Gq = xq[:, :, None] * _bmm(R, res_q[sl]) + Dflat[sl]
                bq = np.abs(xq)[:, :, None] * _bmm(absR, absres_q[sl]) + absD[sl]
                worst_q = (scale[sl, None, None] * bq / np.abs(Gq)).max(axis=2)
                use_q = worst_q < worst
                G = np.where(use_q[:, :, None], Gq, G)
                worst = np.where(use_q, worst_q, worst)
            out[sl] = G.reshape(-1, F, p, m)
            redo[sl] = ~(worst <= rtol)  # NaN-safe: non-finite estimates are redone
    redo[bad_slice] = True
    _STATS["redone_points"] = int(redo.sum())
    _STATS["points"] = int(redo.size)
    for k in np.flatnonzero(redo.any(axis=1)):
        idx = np.flatnonzero(redo[k])
        out[k, idx] = _direct(Ab[k], Bb[k], Cb[k], D[k], x[idx])
    return out


def freqresp_systems(
    systems: Sequence[control.StateSpace], freq_hz, *, method: str = "auto", rtol: float = 1e-10
) -> np.ndarray:
    """Frequency responses of a list of :class:`control.StateSpace` systems.

    All systems must share state, input and output dimensions and the time base
    (continuous, or discrete with one ``dt``).

    Parameters
    ----------
    systems : sequence of control.StateSpace
        The systems (e.g. one per time slice).
    freq_hz : array_like, shape (n_freq,)
        Frequencies, Hz.
    method : {"auto", "direct"}
        See :func:`freqresp_batch`.
    rtol : float
        See :func:`freqresp_batch`.

    Returns
    -------
    ndarray, shape (n_slices, n_freq, n_out, n_in), complex

    References
    ----------
    Mori (1999), section 5.
    """
    systems = list(systems)
    if not systems:
        raise InputError("freqresp_systems: empty list of systems")
    for i, s in enumerate(systems):
        if not isinstance(s, control.StateSpace):
            raise InputError(f"freqresp_systems: system {i} is not a control.StateSpace: {s!r}")
    dts = {s.dt for s in systems}
    shapes = {(s.nstates, s.ninputs, s.noutputs) for s in systems}
    if len(dts) != 1:
        raise InputError(f"freqresp_systems: systems have different dt: {sorted(map(str, dts))}")
    if len(shapes) != 1:
        raise InputError(f"freqresp_systems: systems differ in (states, inputs, outputs): {shapes}")
    dt = dts.pop()
    if dt is True:
        raise InputError("freqresp_systems: discrete systems need a numeric dt, got dt=True")
    dt_s = None if dt in (0, None) else float(dt)
    stack = [np.stack([np.asarray(getattr(s, k), dtype=float) for s in systems]) for k in "ABCD"]
    return freqresp_batch(*stack, freq_hz, sample_time_s=dt_s, method=method, rtol=rtol)
