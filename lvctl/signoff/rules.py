"""The one rule of "requirement met": every check as a normalised slack.

The filter search (:func:`lvctl.design.search_filter`), the co-design
(:func:`lvctl.design.codesign`) and the sign-off (:func:`lvctl.signoff.check_slice`)
score a loop through these functions only, so that a design the search scores as
meeting is a design ``lvctl stability`` passes, and the reverse. Each check is a
slack, ``>= 0`` when met:

========================  ==================================================
check                     slack
========================  ==================================================
closed-loop stability     ``inf`` when every root but an accepted drift root is
                          stable, else ``-1 - 10 max Re s`` (rad/s)
every phase crossover     ``|GM| / gain_margin_db - 1``
every gain crossover      ``|PM| / phase_margin_deg - 1``
bending mode (policy)     gain ``(mode_gain_db - peak_db) / |mode_gain_db|``,
                          phase ``1 - |phase - centre| / half_width``, either:
                          the larger
delay margin (optional)   ``tau / min_delay_margin_s - 1``
disk margin (optional)    ``alpha / min_disk_margin - 1``
========================  ==================================================

**Divergence** (one rule, :func:`closed_loop`): a closed-loop root ``s`` (``log(z) /
T`` for a sampled loop) is unstable when ``Re s >= 0``, unless it is the drift root: real
(``|Im s| <= 1e-9 (1 + |s|)``) with ``|s| <= drift_tolerance_rad_s``. When a drift root
is accepted, the crossovers in the drift band, at or below ``drift_tolerance_rad_s / 2 pi``
Hz (among them the DC phase crossover, ``L(0) = -1`` by design), are not margins
(:func:`counted_gain`, :func:`counted_phase`).

References
----------
Mori (1999), section 5 and eq. 21 (drift-minimum law: neutral drift root);
Jang et al., Ares-I bending filter design (requirements: 6 dB, 30 deg, gain or phase
stabilised bending modes).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvctl.signoff.requirements import Requirements

__all__ = ["ClosedLoopCheck", "closed_loop", "drift_mask", "real_mask", "roots_s",
           "stability_slack",
           "counted_gain", "counted_phase", "gm_slack", "pm_slack", "mode_slack",
           "delay_slack", "disk_slack", "grid_slack"]

_DB = 20.0 / np.log(10.0)


def roots_s(poles, sample_time_s: float | None) -> np.ndarray:
    """Closed-loop roots in the s-plane: ``log(z) / T`` for a sampled loop (``T > 0``)."""
    r = np.asarray(poles, dtype=complex)
    if sample_time_s:
        with np.errstate(divide="ignore"):
            return np.log(r) / sample_time_s
    return r


def real_mask(s) -> np.ndarray:
    """True for a real root: ``|Im s| <= 1e-9 (1 + |s|)`` (eigenvalue round-off)."""
    s = np.asarray(s, dtype=complex)
    return np.abs(s.imag) <= 1e-9 * (1.0 + np.abs(s))


def drift_mask(s, tolerance_rad_s: float) -> np.ndarray:
    """True for a drift root: real and ``|s| <= tolerance_rad_s``."""
    s = np.asarray(s, dtype=complex)
    return (np.abs(s) <= tolerance_rad_s) & real_mask(s)


@dataclass(frozen=True)
class ClosedLoopCheck:
    """Closed-loop stability of a stack of loops under the drift rule.

    Attributes
    ----------
    stable : ndarray of bool, shape (n_loops,)
        Every root stable but an accepted drift root.
    worst_real_rad_s : ndarray
        Largest ``Re s`` of the roots other than the drift root (``-inf`` if none).
    drift_present : ndarray of bool
        A drift root was accepted.
    drift_root_rad_s : ndarray
        The accepted drift root nearest 0 (real part); nan when none.
    """

    stable: np.ndarray
    worst_real_rad_s: np.ndarray
    drift_present: np.ndarray
    drift_root_rad_s: np.ndarray


def closed_loop(s, requirements: Requirements) -> ClosedLoopCheck:
    """Apply the divergence rule to closed-loop roots ``s`` of shape (n_loops, n_roots).

    Parameters
    ----------
    s : array_like, complex, shape (n_loops, n_roots) or (n_roots,)
        s-plane roots (:func:`roots_s`); ``-inf`` for a root at ``z = 0``.
    requirements : Requirements
        Its ``drift_tolerance_rad_s``.

    Returns
    -------
    ClosedLoopCheck
    """
    s = np.atleast_2d(np.asarray(s, dtype=complex))
    drift = drift_mask(s, requirements.drift_tolerance_rad_s)
    with np.errstate(invalid="ignore"):
        worst = np.where(drift, -np.inf, s.real).max(axis=1, initial=-np.inf)
        near = np.where(drift, np.abs(s), np.inf)
    k = np.argmin(near, axis=1)
    rows = np.arange(s.shape[0])
    present = drift.any(axis=1)
    root = np.where(present, s[rows, k].real, np.nan)
    return ClosedLoopCheck(stable=worst < 0, worst_real_rad_s=worst, drift_present=present,
                           drift_root_rad_s=root)


def stability_slack(check: ClosedLoopCheck) -> np.ndarray:
    """``inf`` for a stable loop, else ``-1 - 10 max Re s`` (rad/s): always < -1."""
    with np.errstate(invalid="ignore"):
        return np.where(check.stable, np.inf, -1.0 - 10.0 * check.worst_real_rad_s)


def _per_loop(drift_present, f):
    d = np.asarray(drift_present, dtype=bool)
    return d.reshape(d.shape + (1,) * (f.ndim - d.ndim))


def counted_gain(freq_hz, drift_present, requirements: Requirements) -> np.ndarray:
    """Gain crossovers that are margins: all, or above the drift band with a drift root."""
    f = np.asarray(freq_hz, dtype=float)
    return ~_per_loop(drift_present, f) | (f > requirements.drift_band_hz)


def counted_phase(freq_hz, drift_present, requirements: Requirements) -> np.ndarray:
    """Phase crossovers that are margins: all, or above the drift band with a drift root.

    The band holds the DC crossover ``L(0) = -1`` that the drift-minimum law puts there.
    """
    f = np.asarray(freq_hz, dtype=float)
    return ~_per_loop(drift_present, f) | (f > requirements.drift_band_hz)


def gm_slack(gm_db, requirements: Requirements):
    """``|GM| / gain_margin_db - 1``."""
    return np.abs(gm_db) / requirements.gain_margin_db - 1.0


def pm_slack(pm_deg, requirements: Requirements):
    """``|PM| / phase_margin_deg - 1`` (``PM`` the angular distance from -1, either side)."""
    return np.abs(pm_deg) / requirements.phase_margin_deg - 1.0


def _wrap(a):
    return (np.asarray(a, dtype=float) + 180.0) % 360.0 - 180.0


def mode_slack(peak_db, phase_deg, requirements: Requirements, policy: str):
    """Slack of a mode's peak: gain, phase, or the better of the two (``"either"``).

    Returns
    -------
    (slack, gain_slack, phase_slack)
    """
    lo, hi = requirements.phase_window_deg
    sg = (requirements.mode_gain_db - np.asarray(peak_db, dtype=float)) / \
        abs(requirements.mode_gain_db)
    sp = 1.0 - np.abs(_wrap(np.asarray(phase_deg, dtype=float) - 0.5 * (lo + hi))) / \
        (0.5 * (hi - lo))
    s = {"gain": sg, "phase": sp, "either": np.maximum(sg, sp)}[policy]
    return s, sg, sp


def delay_slack(delay_margin_s, requirements: Requirements):
    """``tau / min_delay_margin_s - 1``; ``inf`` when not required."""
    if requirements.min_delay_margin_s <= 0:
        return np.full(np.shape(delay_margin_s), np.inf)
    return np.asarray(delay_margin_s, dtype=float) / requirements.min_delay_margin_s - 1.0


def disk_slack(disk_margin, requirements: Requirements):
    """``alpha / min_disk_margin - 1``; ``inf`` when not required."""
    if requirements.min_disk_margin <= 0:
        return np.full(np.shape(disk_margin), np.inf)
    return np.asarray(disk_margin, dtype=float) / requirements.min_disk_margin - 1.0


def grid_slack(L, Lw, freq_hz, requirements: Requirements, *, drift_present,
               policies=None) -> np.ndarray:
    """Worst slack of each loop from its response on a grid (the search's evaluation).

    Crossings are located between grid points by linear interpolation of ``ln|L|``
    (gain crossovers) and of ``Im L`` (phase crossovers, where ``Re L < 0``); a grid
    starting at 0 Hz catches the DC phase crossover.

    Parameters
    ----------
    L : ndarray, shape (n_loops, n_freq), complex
        Loop response (``1 + L = 0``) on the increasing grid ``freq_hz``.
    Lw : ndarray, shape (n_loops, n_modes, n_window), complex
        Response on a fine grid about each checked mode (its peak is the largest ``|L|``).
    freq_hz : ndarray, shape (n_freq,)
    requirements : Requirements
    drift_present : ndarray of bool, shape (n_loops,)
        From :func:`closed_loop`.
    policies : sequence of str, optional
        Policy of each mode of ``Lw`` (default ``requirements.bending_policy``).

    Returns
    -------
    ndarray, shape (n_loops,)
        The smallest slack over every counted crossover, each mode, and the delay and
        disk margins when required; ``inf`` when there is nothing to check.
    """
    req = requirements
    f = np.asarray(freq_hz, dtype=float)
    L = np.atleast_2d(L)
    with np.errstate(divide="ignore", invalid="ignore"):
        g = np.log(np.abs(L))
        ph = np.degrees(np.angle(L))
    g0, g1 = g[:, :-1], g[:, 1:]
    gc = (g0 * g1 <= 0) & (g0 != g1)
    t = np.where(gc, g0 / np.where(gc, g0 - g1, 1.0), 0.0)
    fc = f[:-1] + t * np.diff(f)
    gc &= counted_gain(fc, drift_present, req)
    pm = _wrap(180.0 + ph[:, :-1] + t * _wrap(ph[:, 1:] - ph[:, :-1]))
    s = [np.where(gc, pm_slack(pm, req), np.inf).min(axis=1)]
    im0, im1 = L[:, :-1].imag, L[:, 1:].imag
    pc = (im0 * im1 <= 0) & ((L[:, :-1].real < 0) | (L[:, 1:].real < 0)) & (im0 != im1)
    pc |= (f[:-1] == 0.0) & (im0 == 0.0) & (L[:, :-1].real < 0)  # on the real axis at DC
    tp = np.where(pc & (im0 != im1), im0 / np.where(im0 != im1, im0 - im1, 1.0), 0.0)
    fp = f[:-1] + tp * np.diff(f)
    pc &= counted_phase(fp, drift_present, req)
    gx = -(g0 + tp * (g1 - g0)) * _DB
    s.append(np.where(pc, gm_slack(gx, req), np.inf).min(axis=1))
    if Lw.shape[1]:
        k = np.argmax(np.abs(Lw), axis=2)
        pk = np.take_along_axis(Lw, k[..., None], axis=2)[..., 0]
        pol = [req.bending_policy] * Lw.shape[1] if policies is None else list(policies)
        cols = [mode_slack(_DB * np.log(np.abs(pk[:, j])), np.degrees(np.angle(pk[:, j])),
                           req, pol[j])[0] for j in range(Lw.shape[1])]
        s.append(np.min(cols, axis=0))
    if req.min_delay_margin_s > 0:
        w = 2.0 * np.pi * fc
        tau = np.where(gc & (w > 0), np.radians(pm % 360.0) / np.where(w > 0, w, 1.0), np.inf)
        s.append(delay_slack(tau.min(axis=1), req))
    if req.min_disk_margin > 0:
        keep = counted_gain(f, drift_present, req) & (f > 0)
        with np.errstate(all="ignore"):
            q = np.nanmax(np.where(keep, np.abs((1 - L) / (1 + L)), 0.0), axis=1)
            alpha = np.where(q > 0, 2.0 / q, np.inf)
        s.append(disk_slack(alpha, req))
    return np.minimum.reduce(s)
