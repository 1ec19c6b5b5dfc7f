"""Requirement checks of one slice of the stability sign-off.

The limits are :class:`lvctl.signoff.Requirements` (issue 7 defaults); see
:mod:`lvctl.signoff.slices` for what is checked and why.

References
----------
.. [1] Mori, H. (1999), section 5 (gain and phase stabilisation of flexible modes).
.. [2] Jang, J.-W. et al., Ares-I bending filter design (requirements).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from lvctl.errors import InputError

__all__ = ["SignoffSpec", "SliceMargins", "check_slice"]

_POLICIES = ("either", "gain", "phase")


@dataclass(frozen=True)
class SignoffSpec:
    """Requirements of the sign-off.

    Attributes
    ----------
    requirements : lvctl.signoff.Requirements
        Gain / phase margins and mode stabilisation limits.
    bending_policy : {"either", "gain", "phase"}
        Accepted stabilisation of each bending mode.
    check_slosh : bool
        Also require each slosh mode to be gain or phase stabilised (it is always
        covered by the crossover margins).
    min_delay_margin_s : float
        Required delay margin (0: not checked).
    min_disk_margin : float
        Required balanced disk margin ``alpha`` (0: not checked).
    rigid_fraction : float
        Rigid band for reporting: below this fraction of the lowest bending frequency.
    drift_tolerance_rad_s : float
        A real closed-loop root with ``|s| <=`` this is the drift root (the
        drift-minimum law places it at 0, Mori eq. 21): accepted as stable (time
        constant >= 1/tolerance, default 200 s, longer than a first-stage flight); its
        DC crossover (``L(0) = -1``) and gain crossovers below ``tolerance / 2 pi`` Hz
        are not counted as margins. 0: strict.
    """

    requirements: object = None
    bending_policy: str = "either"
    check_slosh: bool = False
    min_delay_margin_s: float = 0.0
    min_disk_margin: float = 0.0
    rigid_fraction: float = 0.7
    drift_tolerance_rad_s: float = 5e-3

    def __post_init__(self):
        if self.requirements is None:
            from lvctl.signoff.requirements import Requirements

            object.__setattr__(self, "requirements", Requirements())
        if self.bending_policy not in _POLICIES:
            raise InputError(f"SignoffSpec: bending_policy={self.bending_policy!r} is not one of "
                             f"{_POLICIES}")
        if not (0 < self.rigid_fraction <= 1):
            raise InputError(f"SignoffSpec: rigid_fraction={self.rigid_fraction!r} not in (0, 1]")
        if self.min_delay_margin_s < 0 or self.min_disk_margin < 0 or \
                self.drift_tolerance_rad_s < 0:
            raise InputError("SignoffSpec: min_delay_margin_s, min_disk_margin and "
                             "drift_tolerance_rad_s must be >= 0")


@dataclass(frozen=True)
class SliceMargins:
    """Margins and requirement checks of one slice.

    Attributes
    ----------
    t_s : float
    gm_low_db, gm_low_hz : float
        Rigid-body low-frequency (gain-reduction, negative) margin; ``-inf``/nan if none.
    gm_high_db, gm_high_hz : float
        Rigid-body high-frequency (gain-increase) margin in the rigid band; ``inf``/nan.
    pm_deg, pm_hz : float
        Smallest rigid-band phase margin and its crossover; ``inf``/nan if none.
    min_abs_gm_db : float
        Smallest ``|GM|`` over every phase crossover (``inf`` if none).
    min_pm_deg : float
        Smallest ``|PM|`` over every gain crossover (``inf`` if none).
    delay_margin_s, disk_margin, disk_gain_margin_db, disk_phase_margin_deg : float
    mode_names : tuple of str
    mode_freq_hz, mode_gain_db, mode_phase_deg : tuple of float
        Peak frequency, loop gain and phase of each mode.
    mode_status : tuple of str
        ``"gain"``, ``"phase"`` (stabilised that way) or ``"none"``.
    drift_root_rad_s : float
        Real closed-loop root within ``drift_tolerance_rad_s`` of 0 (the drift root the
        drift-minimum law puts at 0), as ``ln(z) / T``; nan if none.
    stable : bool
        Closed loop stable, a drift root within tolerance accepted.
    failures : tuple of str
        Requirements not met (empty when all are).
    margins : lvctl.stability.Margins
        The full margins of the slice.
    """

    t_s: float
    gm_low_db: float
    gm_low_hz: float
    gm_high_db: float
    gm_high_hz: float
    pm_deg: float
    pm_hz: float
    min_abs_gm_db: float
    min_pm_deg: float
    delay_margin_s: float
    disk_margin: float
    disk_gain_margin_db: float
    disk_phase_margin_deg: float
    mode_names: tuple[str, ...]
    mode_freq_hz: tuple[float, ...]
    mode_gain_db: tuple[float, ...]
    mode_phase_deg: tuple[float, ...]
    mode_status: tuple[str, ...]
    drift_root_rad_s: float
    stable: bool
    failures: tuple[str, ...]
    margins: object = field(repr=False, compare=False, default=None)

    @property
    def meets(self) -> bool:
        """All requirements met."""
        return not self.failures


def _wrap(a):
    return (a + 180.0) % 360.0 - 180.0


def _s_roots(m):
    r = np.asarray(m.closed_loop_poles, dtype=complex)
    if m.dt:
        with np.errstate(divide="ignore"):
            return np.log(r) / m.dt
    return r


def _drift_root(m, tol: float) -> float:
    """The real closed-loop root nearest 0 if within ``tol`` (rad/s), else nan."""
    s = _s_roots(m)
    near = s[(np.abs(s) <= tol) & (np.abs(s.imag) <= 1e-12 + 1e-9 * np.abs(s))]
    return float(near[np.argmin(np.abs(near))].real) if near.size else math.nan


def _stable_except_drift(m, tol: float) -> bool:
    """Stability from the delay-free roots, a drift root within ``tol`` accepted."""
    if m.delay_s > 0 and not m.dt:
        return bool(m.stable)
    s = _s_roots(m)
    drift = (np.abs(s) <= tol) & (np.abs(s.imag) <= 1e-12 + 1e-9 * np.abs(s))
    if m.dt:
        bad = (np.abs(np.asarray(m.closed_loop_poles)) >= 1.0) & ~drift
    else:
        bad = (s.real >= 0) & ~drift
    return not bool(np.any(bad))

def check_slice(m, *, t_s: float, mode_names, mode_freq_hz, bending_mask, rigid_hi_hz: float,
                spec: SignoffSpec, grid_response=None) -> SliceMargins:
    """Requirement checks of one slice from its :class:`~lvctl.stability.Margins`.

    Parameters
    ----------
    m : lvctl.stability.Margins
        Margins computed with ``peaks_hz=mode_freq_hz``.
    t_s : float
        Flight time.
    mode_names : sequence of str
    mode_freq_hz : sequence of float
        Peak frequencies (as passed to ``margins``).
    bending_mask : sequence of bool
        True for bending modes (checked), False for slosh.
    rigid_hi_hz : float
        Upper edge of the rigid band.
    spec : SignoffSpec
    grid_response : ndarray, optional
        Loop response on a grid above DC: when a drift root is accepted, the delay
        margin is the smallest per-crossover value and the disk margin is evaluated
        on this grid (at DC it is 0 by construction, ``L(0) = -1``).

    Returns
    -------
    SliceMargins
    """
    req = spec.requirements
    fails = []
    drift = _drift_root(m, spec.drift_tolerance_rad_s)
    stable = _stable_except_drift(m, spec.drift_tolerance_rad_s)
    if not stable:
        fails.append(f"closed loop unstable ({m.closed_loop_unstable} roots)")
    # the neutral drift root of the drift-minimum law puts L(0) = -1: its DC crossover
    # (|GM| ~ 0 dB at 0 Hz) is the design intent, not a margin
    gms = [(f, g) for f, g in m.gain_margins_db if not (f == 0.0 and math.isfinite(drift))]
    # ... and with it |L| crosses 1 within the drift band (|s| <= tolerance): not a margin
    f_drift = spec.drift_tolerance_rad_s / (2 * math.pi) if math.isfinite(drift) else 0.0
    pms = [(f, p) for f, p in m.phase_margins_deg if f > f_drift]
    for f, g in gms:
        if abs(g) < req.gain_margin_db:
            fails.append(f"|GM| {abs(g):.2f} dB < {req.gain_margin_db:g} at {f:.3f} Hz")
    for f, p in pms:  # angular distance of the crossing from -1, either side
        if abs(p) < req.phase_margin_deg:
            fails.append(f"|PM| {abs(p):.1f} deg < {req.phase_margin_deg:g} at {f:.3f} Hz")
    lo = [(f, g) for f, g in gms if g < 0 and f <= rigid_hi_hz]
    hi = [(f, g) for f, g in gms if g > 0 and f <= rigid_hi_hz]
    rp = [(f, p) for f, p in pms if f <= rigid_hi_hz]
    gl = max(lo, key=lambda x: x[1]) if lo else (math.nan, -math.inf)
    gh = min(hi, key=lambda x: x[1]) if hi else (math.nan, math.inf)
    pr = min(rp, key=lambda x: x[1]) if rp else (math.nan, math.inf)
    w_lo, w_hi = req.phase_window_deg
    centre = 0.5 * (w_lo + w_hi)
    status = []
    for name, (f, gdb, ph), bend in zip(mode_names, m.peaks, bending_mask, strict=True):
        g_ok = gdb <= req.mode_gain_db
        p_ok = abs(_wrap(ph - centre)) <= 0.5 * (w_hi - w_lo)
        st = "gain" if g_ok else ("phase" if p_ok else "none")
        status.append(st)
        policy = spec.bending_policy if bend else ("either" if spec.check_slosh else None)
        ok = {"gain": g_ok, "phase": p_ok, "either": g_ok or p_ok, None: True}[policy]
        if not ok:
            fails.append(f"{name} at {f:.3f} Hz neither {policy}-stabilised: gain {gdb:.1f} dB, "
                         f"phase {ph:.0f} deg")
    dm, alpha = float(m.delay_margin_s), float(m.disk_margin)
    if stable and not m.stable:  # only the accepted drift root made margins() call it unstable
        dm = min((tau for _, tau in m.delay_margins_s), default=math.inf)
        if grid_response is not None:
            with np.errstate(all="ignore"):
                q = np.nanmax(np.abs((1 - grid_response) / (1 + grid_response)))
            alpha = float(2.0 / q) if q > 0 else math.inf
    dgm = 20 * math.log10((2 + alpha) / (2 - alpha)) if alpha < 2 else math.inf
    dpm = math.degrees(2 * math.atan(alpha / 2))
    if spec.min_delay_margin_s > 0 and dm < spec.min_delay_margin_s:
        fails.append(f"delay margin {1e3 * dm:.1f} ms < "
                     f"{1e3 * spec.min_delay_margin_s:g} ms")
    if spec.min_disk_margin > 0 and alpha < spec.min_disk_margin:
        fails.append(f"disk margin {alpha:.3f} < {spec.min_disk_margin:g}")
    return SliceMargins(
        t_s=float(t_s), gm_low_db=float(gl[1]), gm_low_hz=float(gl[0]), gm_high_db=float(gh[1]),
        gm_high_hz=float(gh[0]), pm_deg=float(pr[1]), pm_hz=float(pr[0]),
        min_abs_gm_db=min((abs(g) for _, g in gms), default=math.inf),
        min_pm_deg=min((abs(p) for _, p in pms), default=math.inf),
        delay_margin_s=dm, disk_margin=alpha, disk_gain_margin_db=float(dgm),
        disk_phase_margin_deg=float(dpm),
        mode_names=tuple(mode_names), mode_freq_hz=tuple(float(p[0]) for p in m.peaks),
        mode_gain_db=tuple(float(p[1]) for p in m.peaks),
        mode_phase_deg=tuple(float(p[2]) for p in m.peaks), mode_status=tuple(status),
        drift_root_rad_s=drift, stable=bool(stable), failures=tuple(fails), margins=m,
    )
