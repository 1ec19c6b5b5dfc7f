"""Bending-filter search with the sign-off's own requirements as the objective.

:func:`lvctl.design.optimise_filter` scores a loop by the Ares-I style windows
(every crossover inside the rigid band with a signed phase margin, gain
stabilisation outside the mode windows). The sign-off
(:mod:`lvctl.signoff.slices`) instead accepts any crossover whose angular
distance from -1 is at least the phase margin and any phase crossover with
``|GM|`` at least the gain margin, and requires exact closed-loop stability; a
phase-stabilised slosh mode inside the rigid band is then admissible. This module
searches the same filter templates against exactly those checks:

* every gain crossover on the grid: slack ``|PM| / PM_req - 1``;
* every phase crossover: ``|GM| / GM_req - 1``;
* each bending mode: ``max(gain slack, phase slack)`` at its peak (fine window grid);
* closed-loop stability from the eigenvalues of the filtered discrete loop, a drift
  root within 5e-3 rad/s accepted as in the sign-off (penalty ``-1 - 10 max Re s``
  in rad/s when unstable).

The worst slack over loops and checks is maximised (differential evolution),
capped at ``margin_target``, minus a small weight on the filter's phase lag at
0.15 Hz (near the rigid crossover).

References
----------
Mori (1999), section 5; Jang et al. (Ares-I bending-filter optimisation over
slices and dispersions).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.optimize

from lvctl.errors import InputError
from lvctl.stability.freqresp import freqresp_batch

__all__ = ["SignoffSearch", "search_filter", "response_slack", "worst_root"]


@dataclass(frozen=True)
class SignoffSearch:
    """Result of :func:`search_filter`.

    Attributes
    ----------
    params : dict
    filter : control.TransferFunction
    worst_slack : float
        On the grid, over every loop (>= 0: every check met, every loop stable).
    slack_per_loop : ndarray
    stable : ndarray of bool
        Exact closed-loop stability per loop.
    n_evaluations : int
    """

    params: dict
    filter: object
    worst_slack: float
    slack_per_loop: np.ndarray
    stable: np.ndarray
    n_evaluations: int


def _wrap(a):
    return (a + 180.0) % 360.0 - 180.0


class _Scorer:
    def __init__(self, loops, dt, req, f, n_win=61, drift_tol=5e-3):
        self.dt, self.req, self.f, self.drift_tol = dt, req, f, drift_tol
        A = np.stack([lp.A for lp in loops])
        B = np.stack([lp.B for lp in loops])
        C = np.stack([lp.C for lp in loops])
        D = np.stack([lp.D for lp in loops])
        if np.any(D != 0):
            raise InputError("search_filter: loops must be strictly proper (D = 0)")
        self.A, self.B, self.C = A, B, C
        self.L0 = freqresp_batch(A, B, C, D, f, sample_time_s=dt)[:, :, 0, 0]
        self.windows = []
        for lp in loops:
            rows = []
            for fm, bend in zip(lp.mode_freq_hz, lp.bending, strict=True):
                if bend:
                    rows.append(np.linspace(0.97, 1.03, n_win) * fm)
            self.windows.append(np.array(rows))
        W = np.stack(self.windows)  # (S, nb, n_win)
        self.W = W
        S, nb, nw = W.shape
        Lw = np.empty((S, nb, nw), dtype=complex)
        for k in range(S):
            Lw[k] = freqresp_batch(A[k:k + 1], B[k:k + 1], C[k:k + 1], D[k:k + 1],
                                   W[k].ravel(), sample_time_s=dt)[0, :, 0, 0].reshape(nb, nw)
        self.Lw = Lw

    def slack(self, filt):
        from lvctl.filters import bilinear, realise
        from lvctl.stability.filtered import filter_response

        H = filter_response(filt, self.f, sample_time_s=self.dt)
        Hw = filter_response(filt, self.W.ravel(), sample_time_s=self.dt).reshape(self.W.shape)
        s_margins = response_slack(self.L0 * H[None, :], self.Lw * Hw, self.req)
        # exact stability of 1 + L F = 0 (D_L = 0): [[A - B Df C, B Cf], [-Bf C, Af]]
        fs = realise(bilinear(filt, self.dt))
        Af, Bf, Cf, Df = (np.asarray(m, dtype=float) for m in (fs.A, fs.B, fs.C, fs.D))
        S, n = self.A.shape[:2]
        nf = Af.shape[0]
        M = np.zeros((S, n + nf, n + nf))
        M[:, :n, :n] = self.A - Df[0, 0] * (self.B @ self.C)
        M[:, :n, n:] = self.B @ Cf[None]
        M[:, n:, :n] = -(Bf[None] @ self.C)
        M[:, n:, n:] = Af
        worst = worst_root(M, self.dt, drift_tol=self.drift_tol)
        s_stab = np.where(worst < 0, np.inf, -1.0 - 10.0 * worst)
        return np.minimum(s_margins, s_stab), worst < 0


def worst_root(M, sample_time_s: float, *, drift_tol: float = 5e-3) -> np.ndarray:
    """Largest real part (rad/s) of the closed-loop roots ``log(eig(M)) / dt``.

    A real root with ``|s| <= drift_tol`` (the drift root of the drift-minimum law)
    is accepted, as in the sign-off.

    Parameters
    ----------
    M : ndarray, shape (n_loops, n, n)
        Discrete closed-loop state matrices.
    sample_time_s : float
    drift_tol : float

    Returns
    -------
    ndarray, shape (n_loops,)
        Negative: stable.
    """
    with np.errstate(divide="ignore"):
        sr = np.log(np.linalg.eigvals(M).astype(complex)) / sample_time_s
    drift = (np.abs(sr) <= drift_tol) & (np.abs(sr.imag) <= 1e-9 + 1e-9 * np.abs(sr))
    return np.where(drift, -np.inf, sr.real).max(axis=1)


def response_slack(L, Lw, req) -> np.ndarray:
    """Worst normalised slack of each loop from its frequency response.

    Parameters
    ----------
    L : ndarray, shape (n_loops, n_freq)
        Loop response on an increasing frequency grid.
    Lw : ndarray, shape (n_loops, n_bending, n_window)
        Response on a fine grid about each bending mode.
    req : lvctl.signoff.Requirements

    Returns
    -------
    ndarray, shape (n_loops,)
        ``min`` over every gain crossover (``|PM| / PM_req - 1``), every phase
        crossover (``|GM| / GM_req - 1``) and each bending mode (best of its gain and
        phase slacks at the peak); ``inf`` when there is nothing to check.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        g = np.log(np.abs(L))
        ph = np.degrees(np.angle(L))
    g0, g1 = g[:, :-1], g[:, 1:]
    gc = (g0 * g1 <= 0) & (g0 != g1)
    t = np.where(gc, g0 / np.where(gc, g0 - g1, 1.0), 0.0)
    p0, p1 = ph[:, :-1], ph[:, 1:]
    dp = _wrap(p1 - p0)
    pm = np.abs(_wrap(180.0 + p0 + t * dp))
    s_pm = np.where(gc, pm / req.phase_margin_deg - 1.0, np.inf).min(axis=1)
    im0, im1 = L[:, :-1].imag, L[:, 1:].imag
    pc = (im0 * im1 <= 0) & ((L[:, :-1].real < 0) | (L[:, 1:].real < 0)) & (im0 != im1)
    tp = np.where(pc, im0 / np.where(pc, im0 - im1, 1.0), 0.0)
    gx = -(g0 + tp * (g1 - g0)) * 20.0 / np.log(10.0)
    s_gm = np.where(pc, np.abs(gx) / req.gain_margin_db - 1.0, np.inf).min(axis=1)
    if Lw.shape[1]:
        k = np.argmax(np.abs(Lw), axis=2)
        pk = np.take_along_axis(Lw, k[..., None], axis=2)[..., 0]
        gdb = 20 * np.log10(np.abs(pk))
        lo, hi = req.phase_window_deg
        sg = (req.mode_gain_db - gdb) / abs(req.mode_gain_db)
        sp = 1.0 - np.abs(_wrap(np.degrees(np.angle(pk)) - 0.5 * (lo + hi))) / (0.5 * (hi - lo))
        s_modes = np.maximum(sg, sp).min(axis=1)
    else:
        s_modes = np.full(L.shape[0], np.inf)
    return np.minimum.reduce([s_pm, s_gm, s_modes])


def search_filter(loops, template, *, requirements=None, margin_target: float = 0.2,
                  lag_weight: float = 0.02, n_freq: int = 1200, maxiter: int = 40,
                  popsize: int = 10, seed: int = 0) -> SignoffSearch:
    """Search the template's parameters against the sign-off checks on every loop.

    Parameters
    ----------
    loops : sequence of SampledLoops
        One per dispersion (all at the same ``dt``).
    template : lvctl.filters.FilterTemplate
    requirements : lvctl.signoff.Requirements, optional
    margin_target, lag_weight : float
        Objective ``-min(worst, target) + lag_weight * lag(0.15 Hz) / 90``.
    n_freq : int
        Grid points (log-spaced 2e-3 Hz to 0.999 Nyquist).
    maxiter, popsize, seed : int
        Differential-evolution settings.

    Returns
    -------
    SignoffSearch

    References
    ----------
    Mori (1999), section 5; Jang et al. (Ares-I).
    """
    from lvctl.signoff.requirements import Requirements
    from lvctl.stability.filtered import filter_response
    from lvctl.signoff.loops import SampledLoops

    req = Requirements() if requirements is None else requirements
    flat = []
    dts = set()
    for sl in loops:
        if not isinstance(sl, SampledLoops):
            raise InputError("search_filter: loops must be SampledLoops")
        dts.add(sl.dt)
        for k in range(len(sl)):
            flat.append(_One(sl, k))
    if len(dts) != 1:
        raise InputError(f"search_filter: loops at different dt {sorted(dts)}")
    dt = dts.pop()
    f = np.geomspace(2e-3, 0.999 * 0.5 / dt, int(n_freq))
    sc = _Scorer(flat, dt, req, f)
    n_eval = 0

    def objective(u):
        nonlocal n_eval
        n_eval += 1
        try:
            filt = template.build(**template.to_params(u))
            per, _ = sc.slack(filt)
            lag = -np.degrees(np.angle(filter_response(filt, [0.15], sample_time_s=dt)[0]))
        except (InputError, np.linalg.LinAlgError):
            return 10.0
        return -min(float(per.min()), margin_target) + lag_weight * max(lag, 0.0) / 90.0

    res = scipy.optimize.differential_evolution(objective, template.bounds(), maxiter=int(maxiter),
                                                popsize=int(popsize), seed=seed, tol=1e-8,
                                                polish=False, init="sobol")
    params = template.to_params(res.x)
    filt = template.build(**params)
    per, stable = sc.slack(filt)
    return SignoffSearch(params=params, filter=filt, worst_slack=float(per.min()),
                         slack_per_loop=per, stable=stable, n_evaluations=n_eval)


class _One:
    """Slice ``k`` of a SampledLoops as a single loop."""

    def __init__(self, sl, k):
        self.A, self.B, self.C, self.D = sl.A[k], sl.B[k], sl.C[k], sl.D[k]
        self.mode_freq_hz, self.mode_damping = sl.mode_freq_hz[k], sl.mode_damping[k]
        self.bending = sl.bending
