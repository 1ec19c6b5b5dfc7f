"""Stability requirements of a filtered loop and their evaluation on a frequency grid.

A frozen-time loop ``L`` is broken at the actuator command with the
characteristic equation ``1 + L = 0`` (negative feedback). Requirements
(defaults of issue 7, the Ares-I practice of Jang et al.):

* rigid body, within ``rigid_band_hz``: every gain margin (at each phase
  crossover, ``angle L = -180 deg``, including DC when ``L(0) < 0``) satisfies
  ``|GM| >= 6 dB`` (a low-frequency crossover of the aerodynamically unstable
  vehicle has ``|L| > 1``, a gain-reduction margin), and every phase margin at
  a gain crossover ``|L| = 1`` satisfies ``PM >= 30 deg``;
* above the rigid band and outside every mode window the loop is gain
  stabilised (``|L| <= -6 dB``: no unguarded crossover, e.g. from a filter's own
  resonance);
* each bending (or slosh) mode, within its window: **gain stabilised** when the
  peak loop gain is ``<= -6 dB``, or **phase stabilised** when the loop phase at
  the peak lies in ``phase_window_deg`` (default ``(-60, 60)``: a mode circle of
  large diameter ``D`` at phase ``phi`` meets the unit circle near
  ``phi +/- 90 deg``, so ``|phi| <= 60`` keeps both 30 deg from ``-180``).

Each requirement becomes a normalised slack (>= 0 when met): e.g.
``(PM - 30)/30``, ``(|GM| - 6)/6``, ``(-6 - peak_db)/6``, and for the phase
window ``1 - |phi - centre|/half_width``.

References
----------
Mori (1999), section 5 (time-slice stability, gain and phase stabilisation of
flexible modes); Jang et al., Ares-I bending filter design (requirements).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from lvctl.errors import InputError

__all__ = ["ModeWindow", "Requirements", "LoopMargins", "MarginEvaluator", "evaluate_margins"]

_POLICIES = ("gain", "phase", "either")


@dataclass(frozen=True)
class ModeWindow:
    """Frequency window of one flexible mode and how it must be stabilised.

    Attributes
    ----------
    name : str
        Mode name (e.g. ``"bending_1"``).
    lo_hz, hi_hz : float
        Window covering the mode's dispersed frequency.
    policy : {"either", "gain", "phase"}
        Which stabilisation is accepted.
    """

    name: str
    lo_hz: float
    hi_hz: float
    policy: str = "either"

    def __post_init__(self):
        if not (0 < self.lo_hz < self.hi_hz):
            raise InputError(f"ModeWindow {self.name!r}: need 0 < lo_hz < hi_hz, got "
                             f"lo_hz={self.lo_hz!r}, hi_hz={self.hi_hz!r}")
        if self.policy not in _POLICIES:
            raise InputError(f"ModeWindow {self.name!r}: policy must be one of {_POLICIES}, "
                             f"got {self.policy!r}")


@dataclass(frozen=True)
class Requirements:
    """What "requirement met" means: one model for the filter search, co-design and sign-off.

    :mod:`lvctl.signoff.rules` turns these limits into normalised slacks (>= 0 when
    met); :func:`lvctl.design.search_filter`, :func:`lvctl.design.codesign` and
    :func:`lvctl.signoff.check_slice` all score through it.

    Attributes
    ----------
    gain_margin_db : float
        ``|GM|`` at every phase crossover, dB.
    phase_margin_deg : float
        ``|PM|`` at every gain crossover, deg.
    mode_gain_db : float
        Gain stabilisation: peak loop gain at most this, dB.
    phase_window_deg : tuple of float
        Phase stabilisation: loop phase at the peak inside this window, deg.
    bending_policy : {"either", "gain", "phase"}
        Accepted stabilisation of each bending mode.
    check_slosh : bool
        Also require each slosh mode to be gain or phase stabilised (it is always
        covered by the crossover margins).
    min_delay_margin_s : float
        Required delay margin (0: not checked).
    min_disk_margin : float
        Required balanced disk margin ``alpha`` (0: not checked).
    drift_tolerance_rad_s : float
        A real closed-loop root with ``|s| <=`` this is the drift root (the
        drift-minimum law places it at 0, Mori eq. 21): accepted as stable (time
        constant >= 1/tolerance, default 200 s, longer than a first-stage flight); the
        crossovers in the drift band, at or below ``tolerance / 2 pi`` Hz (among them
        the DC phase crossover, ``L(0) = -1``), are then not margins. 0: strict.
    """

    gain_margin_db: float = 6.0
    phase_margin_deg: float = 30.0
    mode_gain_db: float = -6.0
    phase_window_deg: tuple[float, float] = (-60.0, 60.0)
    bending_policy: str = "either"
    check_slosh: bool = False
    min_delay_margin_s: float = 0.0
    min_disk_margin: float = 0.0
    drift_tolerance_rad_s: float = 5e-3

    def __post_init__(self):
        lo, hi = (float(x) for x in self.phase_window_deg)
        object.__setattr__(self, "phase_window_deg", (lo, hi))
        checks = (
            ("gain_margin_db", self.gain_margin_db > 0, "> 0"),
            ("phase_margin_deg", 0 < self.phase_margin_deg < 180, "in (0, 180)"),
            ("mode_gain_db", self.mode_gain_db < 0, "< 0"),
            ("phase_window_deg", lo < hi and hi - lo < 360, "LO < HI, HI - LO < 360"),
            ("min_delay_margin_s", self.min_delay_margin_s >= 0, ">= 0"),
            ("min_disk_margin", 0 <= self.min_disk_margin < 2, "in [0, 2)"),
            ("drift_tolerance_rad_s", self.drift_tolerance_rad_s >= 0, ">= 0"),
        )
        for name, ok, need in checks:
            value = getattr(self, name)
            if not ok or not np.all(np.isfinite(value)):
                raise InputError(f"Requirements: {name}={value!r} must be finite and {need}")
        if self.bending_policy not in _POLICIES:
            raise InputError(f"Requirements: bending_policy={self.bending_policy!r} is not one "
                             f"of {_POLICIES}")

    @property
    def drift_band_hz(self) -> float:
        """Upper edge of the drift band, ``drift_tolerance_rad_s / 2 pi`` (Hz)."""
        return self.drift_tolerance_rad_s / (2.0 * np.pi)


@dataclass(frozen=True)
class LoopMargins:
    """Margins of a stack of loops on a grid (one row per loop).

    Attributes
    ----------
    gm_db : ndarray, shape (n_loops,)
        Rigid-body gain margin of smallest magnitude (signed; negative at a
        low-frequency crossover with ``|L| > 1``); NaN when no phase crossover.
    pm_deg : ndarray
        Smallest rigid-body phase margin; NaN when no gain crossover.
    crossover_hz : ndarray
        Highest rigid-band gain crossover (``|L|`` falling through 1); NaN if none.
    other_peak_db : ndarray
        Peak loop gain above the rigid band outside every mode window (must be
        gain stabilised there; -inf if the grid has no such frequency).
    mode_peak_db, mode_phase_deg : ndarray, shape (n_loops, n_modes)
        Peak loop gain in each mode window and the phase there (wrapped).
    mode_gain_ok, mode_phase_ok : ndarray of bool, shape (n_loops, n_modes)
        Gain / phase stabilised.
    slack : ndarray, shape (n_loops, 3 + n_modes)
        Normalised slacks: GM, PM, one per mode (policy applied), then the gain
        outside the windows (capped at 1).
    worst : ndarray, shape (n_loops,)
        Minimum slack per loop (>= 0: requirements met).
    mode_names : tuple of str
    """

    gm_db: np.ndarray
    pm_deg: np.ndarray
    crossover_hz: np.ndarray
    other_peak_db: np.ndarray
    mode_peak_db: np.ndarray
    mode_phase_deg: np.ndarray
    mode_gain_ok: np.ndarray
    mode_phase_ok: np.ndarray
    slack: np.ndarray
    worst: np.ndarray
    mode_names: tuple


_DB = 20.0 / np.log(10.0)


def _wrap_deg(a):
    """Wrap to [-180, 180) (exact for |a| < 540 deg, the range met here; else modulo)."""
    a = np.asarray(a, dtype=float)
    if a.size and np.max(np.abs(a)) >= 540.0:
        return (a + 180.0) % 360.0 - 180.0
    a = np.where(a >= 180.0, a - 360.0, a)
    return np.where(a < -180.0, a + 360.0, a)


class MarginEvaluator:
    """Margins of many loops on one grid, with band and window masks precomputed.

    Works on the loop gain ``g = ln|L|`` and phase ``phi = angle(L)`` (deg) so that a
    series filter ``H`` is applied by adding ``ln|H|`` and ``angle(H)`` per column.

    Parameters
    ----------
    freq_hz : ndarray, shape (n_freq,)
        Increasing frequencies, Hz (may start at 0).
    rigid_band_hz : ndarray, shape (n_loops, 2)
        Band searched for rigid-body crossovers, per loop.
    modes : sequence of ModeWindow
        Mode names and policies (and windows unless overridden).
    mode_lo_hz, mode_hi_hz : ndarray, shape (n_loops, n_modes), optional
        Per-loop windows.
    requirements : Requirements
        Limits.
    """

    def __init__(self, freq_hz, *, rigid_band_hz, modes, mode_lo_hz=None, mode_hi_hz=None,
                 requirements: Requirements = Requirements()):
        f = np.asarray(freq_hz, dtype=float)
        band = np.asarray(rigid_band_hz, dtype=float)
        S = band.shape[0]
        band = band.reshape(S, 2)
        self.f, self.S, self.req, self.modes = f, S, requirements, tuple(modes)
        inb = (f[None, :] >= band[:, :1]) & (f[None, :] <= band[:, 1:])
        cols = np.flatnonzero(inb.any(axis=0))
        if cols.size < 2:
            raise InputError(f"rigid band {band.tolist()} holds fewer than 2 grid frequencies")
        self.rb = slice(int(cols[0]), int(cols[-1]) + 1)
        self.pair = inb[:, self.rb][:, :-1] & inb[:, self.rb][:, 1:]
        fr = f[self.rb]
        self.f0, self.df = fr[:-1], np.diff(fr)
        nm = len(self.modes)
        lo = (np.array([[m.lo_hz for m in self.modes]] * S) if mode_lo_hz is None
              else np.asarray(mode_lo_hz, dtype=float)).reshape(S, nm)
        hi = (np.array([[m.hi_hz for m in self.modes]] * S) if mode_hi_hz is None
              else np.asarray(mode_hi_hz, dtype=float)).reshape(S, nm)
        self.windows = []
        for j, m in enumerate(self.modes):
            win = (f[None, :] >= lo[:, j : j + 1]) & (f[None, :] <= hi[:, j : j + 1])
            if not win.any(axis=1).all():
                raise InputError(f"mode window {m.name!r} contains no grid frequency for some loop")
            c = np.flatnonzero(win.any(axis=0))
            sl = slice(int(c[0]), int(c[-1]) + 1)
            self.windows.append((sl, win[:, sl]))
        # everywhere above the rigid band and outside every mode window: gain stabilised
        other = f[None, :] > band[:, 1:]
        for sl, win in self.windows:
            other[:, sl] &= ~win
        c = np.flatnonzero(other.any(axis=0))
        self.other = None if c.size == 0 else (slice(int(c[0]), int(c[-1]) + 1),
                                               other[:, int(c[0]) : int(c[-1]) + 1])

    def __call__(self, g: np.ndarray, phase_deg: np.ndarray, peak_g: np.ndarray | None = None,
                 peak_phase_deg: np.ndarray | None = None) -> LoopMargins:
        """Evaluate margins from ``g = ln|L|`` and ``phase_deg = angle(L)`` (deg).

        Parameters
        ----------
        g : ndarray, shape (n_loops, n_freq)
        phase_deg : ndarray, shape (n_loops, n_freq)
        peak_g, peak_phase_deg : ndarray, shape (n_loops, n_modes), optional
            ``ln|L|`` and phase at each mode's resonance located on a fine grid
            (a 1 %-damped mode is narrower than most grids); used where larger
            than the grid's maximum in the window.

        Returns
        -------
        LoopMargins
        """
        req, S = self.req, self.S
        rows = np.arange(S)
        gr = g[:, self.rb]
        er = _wrap_deg(phase_deg[:, self.rb] + 180.0)  # phase from -180 deg
        g0, g1, e0, e1 = gr[:, :-1], gr[:, 1:], er[:, :-1], er[:, 1:]
        no_wrap = np.abs(e1 - e0) < 180.0
        with np.errstate(divide="ignore", invalid="ignore"):
            gc = self.pair & (g0 * g1 <= 0) & (g0 != g1)
            t = np.where(gc, g0 / (g0 - g1), 0.0)
            pm = np.where(no_wrap, e0 + t * (e1 - e0), np.where(t < 0.5, e0, e1))
            pm_min = np.where(gc, pm, np.inf).min(axis=1)
            fc = self.f0 + t * self.df
            xo = np.where(gc & (g0 > g1), fc, -np.inf).max(axis=1)
            pc = self.pair & (e0 * e1 <= 0) & no_wrap & ~((e0 == 0) & (e1 == 0))
            tp = np.where(pc & (e0 != e1), e0 / (e0 - e1), 0.0)
            gm = -(g0 + tp * (g1 - g0)) * _DB
            gm_abs = np.where(pc, np.abs(gm), np.inf)
            k = np.argmin(gm_abs, axis=1)
            gm_sel = np.where(np.isfinite(gm_abs[rows, k]), gm[rows, k], np.nan)
        pm_out = np.where(np.isfinite(pm_min), pm_min, np.nan)
        xo = np.where(np.isfinite(xo), xo, np.nan)
        # a missing gain crossover fails the phase margin (the loop never reaches unity in
        # the band); a missing phase crossover meets the gain margin
        s_gm = np.where(np.isnan(gm_sel), 1.0,
                        (np.abs(gm_sel) - req.gain_margin_db) / req.gain_margin_db)
        s_pm = np.where(np.isnan(pm_out), -1.0,
                        (pm_out - req.phase_margin_deg) / req.phase_margin_deg)
        nm = len(self.modes)
        peak_db, phase = np.empty((S, nm)), np.empty((S, nm))
        s_modes = np.empty((S, nm))
        gain_ok, phase_ok = np.empty((S, nm), dtype=bool), np.empty((S, nm), dtype=bool)
        w_lo, w_hi = req.phase_window_deg
        centre, half = 0.5 * (w_lo + w_hi), 0.5 * (w_hi - w_lo)
        for j, (m, (sl, win)) in enumerate(zip(self.modes, self.windows, strict=True)):
            gw = np.where(win, g[:, sl], -np.inf)
            kk = np.argmax(gw, axis=1)
            pk, ph = gw[rows, kk], phase_deg[:, sl][rows, kk]
            if peak_g is not None:
                use = peak_g[:, j] >= pk
                pk = np.where(use, peak_g[:, j], pk)
                ph = np.where(use, peak_phase_deg[:, j], ph)
            peak_db[:, j] = pk * _DB
            phase[:, j] = _wrap_deg(ph)
            sg = (req.mode_gain_db - peak_db[:, j]) / abs(req.mode_gain_db)
            sp = 1.0 - np.abs(_wrap_deg(phase[:, j] - centre)) / half
            gain_ok[:, j], phase_ok[:, j] = sg >= 0, sp >= 0
            s_modes[:, j] = {"gain": sg, "phase": sp, "either": np.maximum(sg, sp)}[m.policy]
        if self.other is None:
            other_db = np.full(S, -np.inf)
        else:
            sl, msk = self.other
            other_db = np.where(msk, g[:, sl], -np.inf).max(axis=1) * _DB
        s_other = np.minimum((req.mode_gain_db - other_db) / abs(req.mode_gain_db), 1.0)
        slack = np.column_stack([s_gm, s_pm, s_modes, s_other])
        return LoopMargins(
            gm_db=gm_sel, pm_deg=pm_out, crossover_hz=xo, other_peak_db=other_db,
            mode_peak_db=peak_db,
            mode_phase_deg=phase, mode_gain_ok=gain_ok, mode_phase_ok=phase_ok, slack=slack,
            worst=slack.min(axis=1), mode_names=tuple(m.name for m in self.modes),
        )


def evaluate_margins(
    L: np.ndarray,
    freq_hz: np.ndarray,
    *,
    rigid_band_hz: np.ndarray,
    modes: Sequence[ModeWindow],
    mode_lo_hz: np.ndarray | None = None,
    mode_hi_hz: np.ndarray | None = None,
    requirements: Requirements = Requirements(),
) -> LoopMargins:
    """Rigid-body margins and mode stabilisation of loops sampled on a grid.

    Crossings are located between grid points by linear interpolation of
    ``ln|L|`` and of the phase; the grid must resolve them. A phase crossover
    exactly at a grid point (e.g. DC with ``L(0) < 0``) counts.

    Parameters
    ----------
    L : ndarray, shape (n_loops, n_freq), complex
        Loop responses (``1 + L = 0`` convention).
    freq_hz : ndarray, shape (n_freq,)
        Increasing frequencies, Hz (may start at 0).
    rigid_band_hz : array_like, shape (n_loops, 2) or (2,)
        Band searched for rigid-body crossovers, per loop.
    modes : sequence of ModeWindow
        The modes (names and policies; windows unless overridden).
    mode_lo_hz, mode_hi_hz : ndarray, shape (n_loops, n_modes), optional
        Per-loop windows overriding those of ``modes``.
    requirements : Requirements
        Limits.

    Returns
    -------
    LoopMargins

    References
    ----------
    Mori (1999), section 5; Jang et al. (Ares-I requirements).
    """
    L = np.atleast_2d(np.asarray(L))
    band = np.broadcast_to(np.asarray(rigid_band_hz, dtype=float), (L.shape[0], 2))
    ev = MarginEvaluator(freq_hz, rigid_band_hz=band, modes=modes, mode_lo_hz=mode_lo_hz,
                         mode_hi_hz=mode_hi_hz, requirements=requirements)
    with np.errstate(divide="ignore"):
        return ev(np.log(np.abs(L)), np.degrees(np.angle(L)))
