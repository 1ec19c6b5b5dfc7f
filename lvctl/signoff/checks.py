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
from lvctl.signoff import rules
from lvctl.signoff.requirements import Requirements

__all__ = ["SignoffSpec", "SliceMargins", "check_slice"]

@dataclass(frozen=True)
class SignoffSpec:
    """Settings of the sign-off: the requirements and the reporting band.

    Attributes
    ----------
    requirements : lvctl.signoff.Requirements
        What "met" means (margins, mode stabilisation and its policy, delay and disk
        margins, the drift tolerance): the same object the filter search and the
        co-design score against.
    rigid_fraction : float
        Rigid band for reporting: below this fraction of the lowest bending frequency.
    """

    requirements: Requirements = field(default_factory=Requirements)
    rigid_fraction: float = 0.7

    def __post_init__(self):
        if not isinstance(self.requirements, Requirements):
            raise InputError(f"SignoffSpec: requirements={self.requirements!r} is not a "
                             "lvctl.signoff.Requirements")
        if not (0 < self.rigid_fraction <= 1):
            raise InputError(f"SignoffSpec: rigid_fraction={self.rigid_fraction!r} not in (0, 1]")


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
    worst_slack : float
        Smallest normalised slack of every check (:mod:`lvctl.signoff.rules`); ``>= 0``
        exactly when ``failures`` is empty.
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
    worst_slack: float = math.inf
    margins: object = field(repr=False, compare=False, default=None)

    @property
    def meets(self) -> bool:
        """All requirements met."""
        return not self.failures


def check_slice(m, *, t_s: float, mode_names, mode_freq_hz, bending_mask, rigid_hi_hz: float,
                spec: SignoffSpec, grid_response=None, grid_hz=None) -> SliceMargins:
    """Requirement checks of one slice from its :class:`~lvctl.stability.Margins`.

    Every check is scored by :mod:`lvctl.signoff.rules`, the rule the filter search
    and the co-design use.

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
        Loop response on the grid ``grid_hz``: when a drift root is accepted the disk
        margin is evaluated on it above the drift band (at DC it is 0 by construction,
        ``L(0) = -1``).
    grid_hz : ndarray, optional
        Frequencies of ``grid_response``.

    Returns
    -------
    SliceMargins
    """
    req = spec.requirements
    fails, slacks = [], []
    cl = rules.closed_loop(rules.roots_s(m.closed_loop_poles, m.dt), req)
    if m.delay_s > 0 and not m.dt:  # a continuous loop with a delay: its own root count
        stable = bool(m.stable)
    else:
        stable = bool(cl.stable[0])
    drift_present = bool(cl.drift_present[0])
    drift = float(cl.drift_root_rad_s[0])
    if not stable:
        s_all = rules.roots_s(m.closed_loop_poles, m.dt)
        real = s_all[(s_all.real >= 0) & rules.real_mask(s_all)]
        slow = real[real.real <= max(10 * req.drift_tolerance_rad_s, 1e-2)]
        if slow.size and slow.size == int(np.sum(s_all.real >= 0)):
            fails.append(f"closed loop unstable: a real root at {float(slow.real.max()):+.3g} "
                         f"rad/s, a slow drift outside drift_tolerance_rad_s = "
                         f"{req.drift_tolerance_rad_s:g}")
        else:
            fails.append(f"closed loop unstable ({m.closed_loop_unstable} roots)")
        slacks.append(float(rules.stability_slack(cl)[0]) if not cl.stable[0] else -1.0)
    gms = [(f, g) for f, g in m.gain_margins_db if rules.counted_phase(f, drift_present, req)]
    pms = [(f, p) for f, p in m.phase_margins_deg if rules.counted_gain(f, drift_present, req)]
    for f, g in gms:
        slacks.append(float(rules.gm_slack(g, req)))
        if slacks[-1] < 0:
            fails.append(f"|GM| {abs(g):.2f} dB < {req.gain_margin_db:g} at {f:.3f} Hz")
    for f, p in pms:  # angular distance of the crossing from -1, either side
        slacks.append(float(rules.pm_slack(p, req)))
        if slacks[-1] < 0:
            fails.append(f"|PM| {abs(p):.1f} deg < {req.phase_margin_deg:g} at {f:.3f} Hz")
    lo = [(f, g) for f, g in gms if g < 0 and f <= rigid_hi_hz]
    hi = [(f, g) for f, g in gms if g > 0 and f <= rigid_hi_hz]
    rp = [(f, p) for f, p in pms if f <= rigid_hi_hz]
    gl = max(lo, key=lambda x: x[1]) if lo else (math.nan, -math.inf)
    gh = min(hi, key=lambda x: x[1]) if hi else (math.nan, math.inf)
    pr = min(rp, key=lambda x: x[1]) if rp else (math.nan, math.inf)
    status = []
    for name, (f, gdb, ph), bend in zip(mode_names, m.peaks, bending_mask, strict=True):
        policy = req.bending_policy if bend else ("either" if req.check_slosh else None)
        sm, sg, sp = rules.mode_slack(gdb, ph, req, policy or "either")
        status.append("gain" if sg >= 0 else ("phase" if sp >= 0 else "none"))
        if policy is not None:
            slacks.append(float(sm))
            if sm < 0:
                how = "gain- nor phase" if policy == "either" else f"not {policy}"
                fails.append(f"{name} at {f:.3f} Hz {'neither ' if policy == 'either' else ''}"
                             f"{how}-stabilised: gain {gdb:.1f} dB, phase {ph:.0f} deg")
    dm, alpha = float(m.delay_margin_s), float(m.disk_margin)
    if stable and not m.stable:  # only the accepted drift root made margins() call it unstable
        dm = min((tau for f, tau in m.delay_margins_s
                  if rules.counted_gain(f, drift_present, req)), default=math.inf)
        if grid_response is not None:
            f = np.asarray(grid_hz, dtype=float)
            keep = np.asarray(rules.counted_gain(f, drift_present, req)) & (f > 0)
            with np.errstate(all="ignore"):
                q = np.nanmax(np.abs((1 - grid_response[keep]) / (1 + grid_response[keep])))
            alpha = float(2.0 / q) if q > 0 else math.inf
    dgm = 20 * math.log10((2 + alpha) / (2 - alpha)) if alpha < 2 else math.inf
    dpm = math.degrees(2 * math.atan(alpha / 2))
    if req.min_delay_margin_s > 0:
        slacks.append(float(rules.delay_slack(dm, req)))
        if slacks[-1] < 0:
            fails.append(f"delay margin {1e3 * dm:.1f} ms < {1e3 * req.min_delay_margin_s:g} ms")
    if req.min_disk_margin > 0:
        slacks.append(float(rules.disk_slack(alpha, req)))
        if slacks[-1] < 0:
            fails.append(f"disk margin {alpha:.3f} < {req.min_disk_margin:g}")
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
        drift_root_rad_s=drift, stable=stable, failures=tuple(fails),
        worst_slack=min(slacks, default=math.inf), margins=m,
    )
