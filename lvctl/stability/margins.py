"""Classical and disk stability margins of SISO loops, with exact pure delays.

Convention: ``loop`` is the open loop ``L`` broken at one point, with the
loop closed by **negative** feedback, i.e. the closed loop is ``L / (1 + L)``
and the critical point of the Nyquist plot is ``-1``. (For lvctl's autopilot
``beta_c = -[a0 theta + ...]`` the loop is ``L = C(s) P(s)`` with the minus
sign of the control law taken out.)

References
----------
.. [1] Mori, H., "Control system design of flexible-body launch vehicles",
   Control Engineering Practice 7 (1999), section 5: stability examined in time
   slices with Nyquist / Bode diagrams, gain and phase stabilisation of modes.
.. [2] Seiler, P., Packard, A., Gahinet, P., "An introduction to disk margins",
   IEEE Control Systems Magazine 40(5), 2020, eq. (5)-(8): balanced disk margin
   ``alpha = 1 / ||S - I/2||_inf = 2 / ||(1 - L) / (1 + L)||_inf``.
.. [3] Walton, K., Marshall, J. E., "Direct method for TDS stability analysis",
   IEE Proc. D 134 (1987): roots of ``1 + L(s) exp(-s tau)`` reach the imaginary
   axis only at gain crossovers, at ``tau = (PM + 2 pi m) / omega``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import control
import numpy as np
import scipy.optimize

from lvctl.errors import InputError
from lvctl.stability.evaluator import LoopEvaluator, loop_response

__all__ = ["Margins", "margins", "loop_response", "LoopEvaluator"]

_TWO_PI = 2.0 * np.pi


@dataclass(frozen=True)
class Margins:
    """Stability margins of one SISO loop (closed loop ``L / (1 + L)``).

    Attributes
    ----------
    gain_margins_db : tuple of (freq_hz, gm_db)
        One per phase crossover (``L`` real and negative), ascending frequency.
        ``gm_db = -20 log10 |L|``: positive values are tolerable gain increases,
        negative values tolerable gain reductions (low-frequency margin of an
        aerodynamically unstable vehicle). A crossover at ``freq_hz = 0`` is the
        DC point of a loop without integrators.
    phase_margins_deg : tuple of (freq_hz, pm_deg)
        One per gain crossover (``|L| = 1``): ``180 + arg L`` in (-180, 180].
    delay_margins_s : tuple of (freq_hz, tau_s)
        Per gain crossover, the smallest extra delay ``wrap(PM, [0, 2 pi)) / omega``
        that puts that crossover on ``-1``.
    delay_margin_s : float
        Smallest extra delay that destabilises the loop (``inf`` without gain
        crossovers, ``0`` when the loop is already unstable).
    disk_margin : float
        Balanced disk margin ``alpha`` (Seiler et al. 2020); 0 when unstable.
    disk_gain_margin_db, disk_phase_margin_deg : float
        Gain range ``+/- 20 log10((2 + alpha) / (2 - alpha))`` and phase
        ``2 atan(alpha / 2)`` tolerated simultaneously.
    disk_freq_hz : float
        Frequency of ``max |S - T|``.
    peaks : tuple of (freq_hz, gain_db, phase_deg)
        Loop gain and phase at the requested peak frequencies (bending, slosh).
    open_loop_unstable : int
        Open-loop poles strictly outside the stability region.
    closed_loop_unstable : int
        Closed-loop roots outside it, with the delay.
    stable : bool
        Closed loop asymptotically stable (no marginal roots either).
    closed_loop_poles : ndarray
        Roots of the delay-free closed loop (s- or z-plane).
    delay_s, dt : float
        Delay applied; sampling period (0 for continuous loops).
    """

    gain_margins_db: tuple[tuple[float, float], ...]
    phase_margins_deg: tuple[tuple[float, float], ...]
    delay_margins_s: tuple[tuple[float, float], ...]
    delay_margin_s: float
    disk_margin: float
    disk_gain_margin_db: float
    disk_phase_margin_deg: float
    disk_freq_hz: float
    peaks: tuple[tuple[float, float, float], ...]
    open_loop_unstable: int
    closed_loop_unstable: int
    stable: bool
    closed_loop_poles: np.ndarray
    delay_s: float
    dt: float

    @property
    def upper_gain_margin_db(self) -> float:
        """Smallest positive gain margin (tolerable gain increase), ``inf`` if none."""
        pos = [g for _, g in self.gain_margins_db if g > 0]
        return min(pos) if pos else math.inf

    @property
    def lower_gain_margin_db(self) -> float:
        """Negative gain margin closest to 0 dB (tolerable reduction), ``-inf`` if none."""
        neg = [g for _, g in self.gain_margins_db if g < 0]
        return max(neg) if neg else -math.inf

    @property
    def phase_margin_deg(self) -> float:
        """Smallest phase margin over all gain crossovers, ``inf`` if none."""
        return min((p for _, p in self.phase_margins_deg), default=math.inf)


def _grid(ev: LoopEvaluator, poles, zeros, n_per_decade: int) -> np.ndarray:
    """Dense log grid in rad/s, refined near lightly damped poles/zeros and for delays."""
    roots = np.concatenate([poles, zeros]).astype(complex)
    if ev.discrete:
        roots = roots[np.abs(roots) > 1e-12]
        roots = np.log(roots) / ev.dt
    roots = roots[np.isfinite(roots) & (np.abs(roots) > 1e-12)]
    mags = np.abs(roots)
    lo = 0.01 * mags.min() if mags.size else 1e-3
    hi = 100.0 * mags.max() if mags.size else 1e3
    if ev.delay_s > 0:
        lo, hi = min(lo, 0.01 / ev.delay_s), max(hi, 100.0 / ev.delay_s)
    if ev.discrete:
        hi = np.pi / ev.dt
        lo = min(lo, 1e-3 * hi)
    else:  # a crossover beyond the dynamics' range (high gain, pure integrators)
        with np.errstate(all="ignore"):
            while hi < 1e12 and abs(ev.rational(np.array([hi]))[0]) >= 1:
                hi *= 10.0
    at = np.abs(np.concatenate([poles, zeros]) - (1.0 if ev.discrete else 0.0)) < 1e-9
    integrators = at[: len(poles)].sum() > at[len(poles) :].sum()  # |L| -> inf at DC
    with np.errstate(all="ignore"):
        while integrators and lo > 1e-12 and abs(ev.rational(np.array([lo]))[0]) <= 1:
            lo /= 10.0
    decades = max(np.log10(hi / lo), 1.0)
    parts = [np.logspace(np.log10(lo), np.log10(hi), int(decades * n_per_decade) + 1)]
    t = np.concatenate([-np.logspace(2, -3, 30), [0.0], np.logspace(-3, 2, 30)])
    for r in roots[roots.imag > 0]:
        sigma = max(abs(r.real), 1e-9 * abs(r))
        parts.append(r.imag + sigma * t)
    if ev.delay_s > 0:  # phase turns by omega*tau: keep >= 16 points per turn
        step = np.pi / (8.0 * ev.delay_s)
        parts.append(np.arange(step, min(hi, 2e5 * step), step))
    w = np.concatenate(parts)
    w = w[(w > 0) & (w <= hi)]
    return np.unique(w)


def _brent(f, a, b):
    # an endpoint may be undefined (a Tustin filter makes L = 0 at pi/dt): pull it in
    for c in (0.0, 1e-9, 1e-6):
        try:
            with np.errstate(all="ignore"):
                return scipy.optimize.brentq(f, a + c * (b - a), b - c * (b - a),
                                             xtol=1e-14 * max(1.0, b), rtol=1e-13, maxiter=200)
        except ValueError:
            continue
    return 0.5 * (a + b)


def _crossovers(ev, w, Lw, ignore_below_db):
    """Gain crossovers (|L|=1) and phase crossovers (L real < 0) on grid ``w``."""
    finite = np.isfinite(Lw) & (Lw != 0)
    logmag = np.full(w.shape, np.nan)
    logmag[finite] = np.log(np.abs(Lw[finite]))
    gains = []
    idx = np.nonzero(finite[:-1] & finite[1:] & (np.sign(logmag[:-1]) != np.sign(logmag[1:])))[0]
    for i in idx:
        gains.append(w[i] if logmag[i] == 0.0 else _brent(
            lambda x: np.log(abs(ev.rational(np.array([x]))[0])), w[i], w[i + 1]))
    sinph = np.where(finite, Lw.imag / np.where(finite, np.abs(Lw), 1.0), np.nan)
    phases = []
    idx = np.nonzero(finite[:-1] & finite[1:] & (np.sign(sinph[:-1]) != np.sign(sinph[1:]))
                     & ((Lw[:-1].real < 0) | (Lw[1:].real < 0)))[0]
    floor = 10 ** (ignore_below_db / 20)

    def h(x):
        v = ev(np.array([x]))[0]
        return v.imag / abs(v)

    for i in idx:
        x = w[i] if sinph[i] == 0 else _brent(h, w[i], w[i + 1])
        v = ev(np.array([x]))[0]
        if v.real < 0 and abs(v.imag) <= 1e-6 * abs(v) and abs(v) >= floor:
            phases.append(x)
    # endpoints where the Nyquist curve meets the real axis: DC and (sampled) Nyquist
    ends = [0.0] + ([np.pi / ev.dt] if ev.discrete else [])
    for x in ends:
        with np.errstate(all="ignore"):
            v = ev(np.array([x]))[0]
        if np.isfinite(v) and v.real < 0 and abs(v.imag) <= 1e-9 * abs(v) and abs(v) >= floor:
            phases.append(x)
    return np.unique(gains), np.unique(phases)


def _disk(ev, w, Lw):
    with np.errstate(all="ignore"):
        q = np.abs((1 - Lw) / (1 + Lw))
    q = np.where(np.isfinite(Lw), q, 1.0)
    i = int(np.nanargmax(q))
    a, b = w[max(i - 1, 0)], w[min(i + 1, w.size - 1)]

    def neg(x):
        v = ev(np.array([x]))[0]
        return -abs((1 - v) / (1 + v))

    res = scipy.optimize.minimize_scalar(neg, bounds=(a, b), method="bounded",
                                         options={"xatol": 1e-12 * b}) if b > a else None
    return (res.x, -res.fun) if res is not None and -res.fun > q[i] else (w[i], q[i])


def margins(
    loop,
    *,
    delay_s: float = 0.0,
    freq_hz: Sequence[float] | np.ndarray | None = None,
    peaks_hz: Sequence[float] = (),
    n_per_decade: int = 400,
    ignore_below_db: float = -100.0,
) -> Margins:
    """Every gain and phase crossover, delay and disk margins of a SISO loop.

    Parameters
    ----------
    loop : control.StateSpace or control.TransferFunction
        Open loop ``L`` (closed loop ``L / (1 + L)``, negative feedback),
        continuous or discrete (``dt > 0``).
    delay_s : float
        Pure delay in the loop, applied exactly as ``exp(-j omega tau)``. For a
        sampled loop it must be a whole number of periods (use
        :mod:`lvctl.stability.sampled` for fractional computation delays).
    freq_hz : array_like, optional
        Search grid (Hz) replacing the automatic one (log grid over the
        poles' and zeros' range, refined near lightly damped roots).
    peaks_hz : sequence of float
        Bending / slosh peak frequencies at which to report gain and phase.
    n_per_decade : int
        Density of the automatic grid.
    ignore_below_db : float
        Phase crossovers where ``|L|`` is below this are not reported
        (a delay makes infinitely many of them at high frequency).

    Returns
    -------
    Margins
        Frozen result.

    Notes
    -----
    Crossovers are bracketed on the grid by sign changes of ``log|L|`` and of
    ``Im L / |L|`` (no phase unwrapping needed) and refined with Brent's method.
    Stability with the delay counts the delay-free closed-loop roots and then the
    imaginary-axis crossings ``tau_km = (wrap(PM_k) + 2 pi m) / omega_k`` below
    ``delay_s``, each destabilising where ``|L|`` decreases through 1 and
    stabilising where it increases (Walton & Marshall 1987). A crossover the grid
    only touches (a double root) can be missed: pass a finer ``freq_hz``.

    References
    ----------
    Mori (1999), section 5; Seiler, Packard & Gahinet (2020), eq. (5)-(8);
    Walton & Marshall (1987).
    """
    ev = LoopEvaluator(loop, delay_s)
    if ev.discrete and delay_s > 0:  # exact and rational: z^-k
        k = delay_s / ev.dt
        if abs(k - round(k)) > 1e-9 * max(1.0, k):
            raise InputError(
                f"margins: delay_s={delay_s!r} is not a whole number of periods dt={ev.dt!r}"
                "; discretise fractional delays with lvctl.stability.sampled"
            )
        shift = control.tf([1.0], [1.0] + [0.0] * int(round(k)), ev.dt)
        ev = LoopEvaluator(loop * shift, 0.0)
    poles, zeros = (np.asarray(f(ev.loop)) for f in (control.poles, control.zeros))
    if freq_hz is None:
        w = _grid(ev, poles, zeros, int(n_per_decade))
    else:
        w = np.unique(_TWO_PI * np.asarray(freq_hz, dtype=float).ravel())
        if w.size < 2 or not np.all(np.isfinite(w)) or w[0] < 0:
            raise InputError(f"margins: freq_hz needs >= 2 finite values >= 0, got {freq_hz!r}")
        w = w[w > 0]
    with np.errstate(all="ignore"):
        Lw = ev(w)
    w_gc, w_pc = _crossovers(ev, w, Lw, ignore_below_db)
    L0_gc = ev.rational(w_gc) if w_gc.size else np.zeros(0, complex)
    L_gc = L0_gc * np.exp(-1j * w_gc * ev.delay_s)
    pm = np.degrees(np.angle(-L_gc))  # 180 + arg L, in (-180, 180]
    pm = np.where(pm <= -180.0, pm + 360.0, pm)
    tau_k = np.mod(np.radians(pm), _TWO_PI) / np.where(w_gc > 0, w_gc, np.inf)
    with np.errstate(all="ignore"):
        L_pc = ev(w_pc) if w_pc.size else np.zeros(0, complex)
    gm = -20.0 * np.log10(np.abs(L_pc))

    # stability with the delay: delay-free roots + axis crossings up to delay_s
    cl = ev.closed_loop_poles()
    n_unst, marginal = ev.unstable_count(cl)
    P, _ = ev.unstable_count(poles)
    if ev.delay_s > 0:
        if abs(ev.at_infinity()) >= 1:
            raise InputError("margins: |L(inf)| >= 1 with a delay: neutral-type loop")
        dlog = np.log(np.abs(ev.rational(w_gc * (1 + 1e-7)))) - np.log(np.abs(L0_gc))
        theta0 = np.mod(np.angle(-L0_gc), _TWO_PI)  # delay-free wrap(PM) in rad
        for wk, th, d in zip(w_gc, theta0, dlog, strict=True):
            taus = (th + _TWO_PI * np.arange(0, int(wk * ev.delay_s / _TWO_PI) + 2)) / wk
            hit = taus[taus <= delay_s * (1 + 1e-12)]
            marginal |= bool(np.any(np.isclose(hit, delay_s, rtol=1e-9, atol=0)))
            n_unst += int(np.sum(hit < delay_s * (1 - 1e-9))) * (2 if d < 0 else -2)
    stable = n_unst == 0 and not marginal
    dm = (float(tau_k.min()) if tau_k.size else math.inf) if stable else 0.0

    w_dm, q = _disk(ev, w, Lw)
    alpha = 2.0 / q if stable and q > 0 else 0.0
    dgm = 20 * np.log10((2 + alpha) / (2 - alpha)) if alpha < 2 else math.inf
    fp = np.asarray(peaks_hz, dtype=float).ravel()
    vp = ev(_TWO_PI * fp)
    peaks = zip(fp, 20 * np.log10(np.abs(vp)), np.degrees(np.angle(vp)), strict=True)

    def pairs(w_, v_):
        return tuple((float(x / _TWO_PI), float(y)) for x, y in zip(w_, v_, strict=True))

    return Margins(
        gain_margins_db=pairs(w_pc, gm),
        phase_margins_deg=pairs(w_gc, pm),
        delay_margins_s=pairs(w_gc, tau_k),
        delay_margin_s=dm,
        disk_margin=float(alpha),
        disk_gain_margin_db=float(dgm),
        disk_phase_margin_deg=float(np.degrees(2 * np.arctan(alpha / 2))),
        disk_freq_hz=float(w_dm / _TWO_PI),
        peaks=tuple(tuple(float(x) for x in p) for p in peaks),
        open_loop_unstable=P,
        closed_loop_unstable=int(max(n_unst, 0)),
        stable=bool(stable),
        closed_loop_poles=cl,
        delay_s=float(delay_s),
        dt=ev.dt,
    )
