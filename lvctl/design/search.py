"""Bending-filter search scored by the sign-off's own rule.

:func:`lvctl.design.optimise_filter` scores a loop by the Ares-I style windows
(every crossover inside the rigid band with a signed phase margin, gain
stabilisation outside the mode windows). This module instead searches the filter
templates against exactly the checks of ``lvctl stability``: the one requirement
model :class:`lvctl.signoff.Requirements` scored by :mod:`lvctl.signoff.rules`
(every counted gain and phase crossover, each bending mode per its policy at its peak
on a fine window grid, the optional delay and disk margins, and closed-loop stability
from the eigenvalues of the filtered discrete loop under the one drift rule).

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
from lvctl.filters import bilinear, realise
from lvctl.signoff import rules
from lvctl.signoff.loops import SampledLoops
from lvctl.signoff.requirements import Requirements
from lvctl.stability.filtered import filter_response
from lvctl.stability.freqresp import freqresp_batch

__all__ = ["SignoffSearch", "search_filter", "search_grid_hz", "mode_windows"]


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


def search_grid_hz(sample_time_s: float, requirements: Requirements,
                   n_freq: int = 1200) -> np.ndarray:
    """Frequency grid of the searches: 0 Hz, then log-spaced to 0.999 Nyquist.

    It starts at half the drift band (``drift_tolerance_rad_s / 4 pi``, at most 2e-3 Hz)
    so that a crossover just above the band, which the sign-off counts, is seen; 0 Hz
    carries the DC phase crossover.
    """
    nyq = 0.5 / float(sample_time_s)
    band = requirements.drift_band_hz
    lo = min(2e-3, 0.5 * band) if band > 0 else min(2e-3, 1e-4 * nyq)
    return np.concatenate([[0.0], np.geomspace(lo, 0.999 * nyq, int(n_freq))])


class _Scorer:
    def __init__(self, loops, dt, req, f, n_win=61):
        self.dt, self.req, self.f = dt, req, f
        A = np.stack([lp.A for lp in loops])
        B = np.stack([lp.B for lp in loops])
        C = np.stack([lp.C for lp in loops])
        D = np.stack([lp.D for lp in loops])
        if np.any(D != 0):
            raise InputError("search_filter: loops must be strictly proper (D = 0)")
        self.A, self.B, self.C = A, B, C
        with np.errstate(all="ignore"):
            self.L0 = freqresp_batch(A, B, C, D, f, sample_time_s=dt)[:, :, 0, 0]
        self.W = np.stack([mode_windows(lp.mode_freq_hz, lp.bending, req, n_win)[0]
                           for lp in loops])  # (S, n_checked, n_win)
        self.policies = mode_windows(loops[0].mode_freq_hz, loops[0].bending, req, n_win)[1]
        S, nb, nw = self.W.shape
        Lw = np.empty((S, nb, nw), dtype=complex)
        for k in range(S if nb else 0):
            Lw[k] = freqresp_batch(A[k:k + 1], B[k:k + 1], C[k:k + 1], D[k:k + 1],
                                   self.W[k].ravel(), sample_time_s=dt)[0, :, 0, 0].reshape(nb, nw)
        self.Lw = Lw

    def slack(self, filt):
        H = filter_response(filt, self.f, sample_time_s=self.dt)
        Hw = (filter_response(filt, self.W.ravel(), sample_time_s=self.dt).reshape(self.W.shape)
              if self.W.size else np.ones(self.W.shape, dtype=complex))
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
        cl = rules.closed_loop(rules.roots_s(np.linalg.eigvals(M), self.dt), self.req)
        s_margins = rules.grid_slack(self.L0 * H[None, :], self.Lw * Hw, self.f, self.req,
                                     drift_present=cl.drift_present, policies=self.policies)
        return np.minimum(s_margins, rules.stability_slack(cl)), cl.stable


def mode_windows(mode_freq_hz, bending, requirements: Requirements, n_win: int = 61):
    """Fine grids (+/- 3 %) about the modes the requirements check, and their policies.

    Bending modes always (``requirements.bending_policy``); slosh modes with
    ``requirements.check_slosh`` (policy ``"either"``), as the sign-off checks them.

    Returns
    -------
    (ndarray, shape (n_checked, n_win), list of str)
    """
    rows, pol = [], []
    for fm, bend in zip(mode_freq_hz, bending, strict=True):
        if bend or requirements.check_slosh:
            rows.append(np.linspace(0.97, 1.03, n_win) * fm)
            pol.append(requirements.bending_policy if bend else "either")
    return np.array(rows).reshape(len(rows), n_win), pol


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
        Grid points (:func:`search_grid_hz`: 0 Hz, then log-spaced from below the drift
        band to 0.999 Nyquist).
    maxiter, popsize, seed : int
        Differential-evolution settings.

    Returns
    -------
    SignoffSearch

    References
    ----------
    Mori (1999), section 5; Jang et al. (Ares-I).
    """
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
    f = search_grid_hz(dt, req, n_freq)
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
