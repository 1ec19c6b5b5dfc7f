"""Time responses of the closed-loop flexible vehicle through wind profiles.

:func:`simulate_batch` flies many profiles at once: per slice the exact first-order-hold
discretisation (:mod:`lvctl.loads.discrete`), lifted into blocks of steps so that one
matrix product advances every profile; peaks are reduced on the fly (memory grows with
the number of profiles, not with their length). :func:`simulate_reference` is the plain
step-by-step recursion of one profile with the same discretisation, the reference the
batched run must equal to 1e-9.

References
----------
.. [1] Ryan & Scoggins (1966), section III (numerical integration through every profile).
.. [2] Baron (1961): time-varying coefficients along the trajectory.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvctl.errors import InputError
from lvctl.loads.discrete import block_operators, foh_discretise
from lvctl.loads.model import LoadModel

__all__ = ["LoadResult", "simulate_batch", "simulate_reference", "concat_results"]


@dataclass(frozen=True, eq=False)
class LoadResult:
    """Peak loads of every profile (profile axis first), optional time histories.

    Attributes
    ----------
    output_names : tuple of str
    max, min : ndarray, shape (n_profiles, n_outputs)
        Largest and smallest value of each output over the flight.
    t_max_s, t_min_s : ndarray, shape (n_profiles, n_outputs)
        Their times.
    stations : tuple of (str, float)
    peq_min_N : ndarray, shape (n_profiles, n_stations)
        Most compressive equivalent axial load ``min_t (P - 4|M|/D)`` (Mori eq. 23).
    nc_max_N_m : ndarray, shape (n_profiles, n_stations)
        Largest unit compressive load ``-min(P_eq)/(pi D)`` (Ryan eq. 7).
    t_s : ndarray
        The simulation grid.
    histories : dict of str to ndarray, or None
        ``(n_profiles, n_t)`` histories of the requested outputs.
    labels : tuple of str
        Profile labels (may be empty).
    """

    output_names: tuple[str, ...]
    max: np.ndarray
    min: np.ndarray
    t_max_s: np.ndarray
    t_min_s: np.ndarray
    stations: tuple[tuple[str, float], ...]
    peq_min_N: np.ndarray
    nc_max_N_m: np.ndarray
    t_s: np.ndarray
    histories: dict | None = None
    labels: tuple[str, ...] = ()

    @property
    def n_profiles(self) -> int:
        """Number of profiles."""
        return int(self.max.shape[0])

    @property
    def peak(self) -> np.ndarray:
        """Largest magnitude ``max(|max|, |min|)`` per profile and output."""
        return np.maximum(self.max, -self.min)

    def peak_of(self, name: str) -> np.ndarray:
        """Peak magnitude of one output for every profile."""
        if name not in self.output_names:
            raise InputError(f"no output {name!r}; known: {', '.join(self.output_names)}")
        return self.peak[:, self.output_names.index(name)]


def _ops_cache(model: LoadModel, block: int):
    Phi, G0, G1 = foh_discretise(model.A, model.B, model.dt_s)
    cache: dict = {}

    def get(s: int, n: int):
        key = (0 if model.frozen_at_s is not None else s, n)
        if key not in cache:
            cache[key] = block_operators(Phi[key[0]], G0[key[0]], G1[key[0]], model.C[key[0]],
                                         model.D[key[0]], n)
        return cache[key]

    return get, (Phi, G0, G1)


def _check_aw(model: LoadModel, alpha_w) -> np.ndarray:
    aw = np.atleast_2d(np.asarray(alpha_w, dtype=float))
    if aw.ndim != 2 or aw.shape[1] != model.t_s.size:
        raise InputError(f"alpha_w must be (n_profiles, {model.t_s.size}) on the model's grid; "
                         f"got shape {aw.shape}")
    if not np.all(np.isfinite(aw)):
        bad = np.argwhere(~np.isfinite(aw))[0]
        raise InputError(f"alpha_w[{bad[0]}, {bad[1]}] is not finite")
    return aw


def simulate_batch(
    model: LoadModel,
    alpha_w,
    *,
    block: int = 16,
    histories=None,
    progress: bool = False,
    times: bool = True,
    settle_s: float = 0.0,
    labels=(),
) -> LoadResult:
    """Fly every profile of ``alpha_w`` through the closed-loop model at once.

    Parameters
    ----------
    model : LoadModel
        From :func:`lvctl.loads.load_model`.
    alpha_w : array_like, shape (n_profiles, n_t)
        Wind angle of attack on ``model.t_s`` (:meth:`LoadModel.alpha_w`), linear between
        grid points.
    block : int
        Steps lifted into one matrix product (speed only; results agree to round-off).
    histories : sequence of str or True, optional
        Keep the time histories of these outputs (``True``: all).
    progress : bool
        Show a tqdm progress bar over slices.
    times : bool
        Record the times of the extremes (``False`` is faster; the times are then the
        grid start).
    settle_s : float
        Leave the first ``settle_s`` seconds out of the extremes (start transient; see
        ``LoadModel.alpha_w(ramp_s=)``). Histories are complete.
    labels : sequence of str
        Profile labels carried into the result.

    Returns
    -------
    LoadResult
    """
    from tqdm.auto import tqdm

    aw = _check_aw(model, alpha_w)
    if int(block) < 1:
        raise InputError(f"block = {block!r} must be >= 1")
    block = int(block)
    P = aw.shape[0]
    U = np.ascontiguousarray(aw.T)  # (n_t, P)
    ny, nx = model.C.shape[1], model.A.shape[1]
    keep = list(model.output_names) if histories is True else list(histories or ())
    hidx = [model.index(n) for n in keep]
    H = {n: np.empty((model.t_s.size, P)) for n in keep}
    present = [j for j, (name, _) in enumerate(model.stations)
               if f"M_{name}" in model.output_names]
    st_idx = [model.index(f"M_{model.stations[j][0]}") for j in present]
    axial = model.axial_N[:, present]
    D = model.diameter_m
    get, _ = _ops_cache(model, block)
    Z = np.zeros((nx + block + 1, P))  # [x_0; u_0..u_n] of the current block
    vmax = np.full((ny, P), -np.inf)
    vmin = np.full((ny, P), np.inf)
    kmax = np.zeros((ny, P), dtype=np.int64)
    kmin = np.zeros((ny, P), dtype=np.int64)
    peq = np.full((len(st_idx), P), np.inf)

    if not (settle_s >= 0 and np.isfinite(settle_s)):
        raise InputError(f"settle_s = {settle_s!r} must be >= 0")
    k_settle = min(int(np.ceil(settle_s / model.dt_s - 1e-9)), model.t_s.size - 1)

    def reduce(Y, k0):  # Y (n, ny, P)
        for n, j in zip(keep, hidx, strict=True):
            H[n][k0:k0 + Y.shape[0]] = Y[:, j, :]
        if k0 + Y.shape[0] <= k_settle:
            return
        if k0 < k_settle:
            Y, k0 = Y[k_settle - k0:], k_settle
        if times:
            for v_run, k_run, arg in ((vmax, kmax, np.argmax), (vmin, kmin, np.argmin)):
                i = arg(Y, axis=0)
                v = np.take_along_axis(Y, i[None], axis=0)[0]
                upd = v > v_run if arg is np.argmax else v < v_run
                v_run[upd] = v[upd]
                k_run[upd] = (i + k0)[upd]
        else:
            np.maximum(vmax, Y.max(axis=0), out=vmax)
            np.minimum(vmin, Y.min(axis=0), out=vmin)
        if st_idx:
            Pq = axial[k0:k0 + Y.shape[0], :, None] - (4.0 / D) * np.abs(Y[:, st_idx, :])
            np.minimum(peq, Pq.min(axis=0), out=peq)

    n_sl = model.slice_start.size
    for s in tqdm(range(n_sl), disable=not progress, desc="loads", unit="slice"):
        k = int(model.slice_start[s])
        left = int(model.slice_steps[s])
        while left > 0:
            n = min(block, left)
            op = get(s, n)
            Zb = Z[: nx + n + 1]
            Zb[nx:] = U[k:k + n + 1]
            R = op.W @ Zb
            reduce(R[: n * ny].reshape(n, ny, P), k)
            Z[:nx] = R[n * ny:]
            k += n
            left -= n
    X = Z[:nx]
    last = 0 if model.frozen_at_s is not None else n_sl - 1
    yN = model.C[last] @ X + model.D[last] @ U[-1:]
    reduce(yN[None], model.t_s.size - 1)
    t = model.t_s
    hist = {n: np.ascontiguousarray(H[n].T) for n in keep} if keep else None
    return LoadResult(
        output_names=model.output_names, max=vmax.T.copy(), min=vmin.T.copy(),
        t_max_s=t[kmax.T], t_min_s=t[kmin.T],
        stations=tuple(model.stations[j] for j in present),
        peq_min_N=peq.T.copy(), nc_max_N_m=-peq.T / (np.pi * D), t_s=t, histories=hist,
        labels=tuple(labels),
    )


def simulate_reference(model: LoadModel, alpha_w) -> dict[str, np.ndarray]:
    """One profile, step by step: ``x_{k+1} = Phi x_k + G0 u_k + G1 u_{k+1}``.

    Parameters
    ----------
    model : LoadModel
    alpha_w : array_like, shape (n_t,)

    Returns
    -------
    dict
        Every output's history ``(n_t,)`` and ``states`` ``(n_t, nx)``.
    """
    u = _check_aw(model, alpha_w)[0]
    Phi, G0, G1 = foh_discretise(model.A, model.B, model.dt_s)
    nt, nx = model.t_s.size, model.A.shape[1]
    X = np.zeros((nt, nx))
    Y = np.zeros((nt, model.C.shape[1]))
    sl = np.zeros(nt, dtype=int)
    for s in range(model.slice_start.size):
        k0 = int(model.slice_start[s])
        sl[k0:k0 + int(model.slice_steps[s])] = 0 if model.frozen_at_s is not None else s
    sl[-1] = sl[-2]
    x = np.zeros(nx)
    for k in range(nt):
        s = sl[k]
        X[k] = x
        Y[k] = model.C[s] @ x + model.D[s][:, 0] * u[k]
        if k + 1 < nt:
            x = Phi[s] @ x + G0[s][:, 0] * u[k] + G1[s][:, 0] * u[k + 1]
    out = {n: Y[:, i] for i, n in enumerate(model.output_names)}
    out["states"] = X
    return out


def concat_results(parts) -> LoadResult:
    """Join results of profile chunks (in order) into one.

    Parameters
    ----------
    parts : sequence of LoadResult
        Results of consecutive profile chunks, in order.
    """
    parts = list(parts)
    if not parts:
        raise InputError("concat_results: no results")
    f = parts[0]
    hist = None
    if f.histories:
        hist = {n: np.concatenate([p.histories[n] for p in parts]) for n in f.histories}
    cat = {k: np.concatenate([getattr(p, k) for p in parts]) for k in
           ("max", "min", "t_max_s", "t_min_s", "peq_min_N", "nc_max_N_m")}
    labels = tuple(lab for p in parts for lab in p.labels)
    return LoadResult(output_names=f.output_names, stations=f.stations, t_s=f.t_s,
                      histories=hist, labels=labels, **cat)
