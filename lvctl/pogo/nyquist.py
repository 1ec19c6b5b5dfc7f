"""Nyquist verdict and gain margins of the POGO loop.

The loop gain ``L(s)`` (:func:`lvctl.pogo.transfer.loop_gain`) closes with
positive feedback: closed-loop poles are the zeros of ``F = 1 - L``. Along
``s = j omega`` with ``F(0) = F(j inf) = 1``, the number of right-half-plane
closed-loop poles is ``Z = P - Delta arg F / pi`` where ``Delta arg`` is taken
over ``omega`` from 0 to infinity and ``P`` is the number of unstable open-loop
poles (0 for a damped structure and a stable feed system).

References
----------
.. [1] Mori, H., Control Engineering Practice 7 (1999), eq. 29-30, Fig. 15 and 20.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from lvctl.errors import SolveError
from lvctl.pogo.model import Engine, FeedLine, ModalState
from lvctl.pogo.transfer import loop_gain

__all__ = ["NyquistResult", "frequency_grid", "pogo_nyquist"]


@dataclass(frozen=True)
class NyquistResult:
    """Loop gain on a frequency grid, its verdict and margins.

    Attributes
    ----------
    freq_hz : ndarray
        Frequency grid (after refinement).
    loop : ndarray of complex
        ``L(j omega)``.
    unstable_poles : int
        ``Z`` from the argument principle (with ``open_loop_unstable`` added).
    gain_margin : float
        Smallest factor on the propulsion gain that puts ``L`` through ``+1``
        (``inf`` if ``L`` never crosses the positive real axis); below 1: unstable.
    crossover_hz : float
        Frequency of that crossing (``nan`` if none).
    mode_gain_margin : dict of str to float
        Gain margin of the crossings nearest each mode's frequency.
    crossings_hz, crossing_gains : ndarray
        Every crossing of the positive real axis and the gain factor it needs.
    """

    freq_hz: np.ndarray
    loop: np.ndarray
    unstable_poles: int
    gain_margin: float
    crossover_hz: float
    mode_gain_margin: dict[str, float]
    crossings_hz: np.ndarray
    crossing_gains: np.ndarray

    def gain_margin_within(self, f_lo_hz: float, f_hi_hz: float) -> float:
        """Gain margin of the crossings with frequency in ``[f_lo_hz, f_hi_hz]``."""
        sel = (self.crossings_hz >= f_lo_hz) & (self.crossings_hz <= f_hi_hz)
        return float(np.min(self.crossing_gains[sel])) if np.any(sel) else float("inf")

    @property
    def stable(self) -> bool:
        """No closed-loop pole in the right half plane."""
        return self.unstable_poles == 0


def frequency_grid(
    centres_hz: Sequence[float], *, f_min_hz: float = 0.05, f_max_hz: float = 400.0,
    n: int = 3000, band: float = 0.2, n_band: int = 600,
) -> np.ndarray:
    """Logarithmic grid refined linearly within ``+/- band`` (relative) of each centre.

    Parameters
    ----------
    centres_hz : sequence of float
        Frequencies to refine about (modal frequencies).
    f_min_hz, f_max_hz : float
        Ends of the logarithmic grid.
    n : int
        Points of the logarithmic grid.
    band : float
        Relative half-width of each refined band.
    n_band : int
        Points per refined band.
    """
    parts = [np.geomspace(f_min_hz, f_max_hz, n)]
    for c in centres_hz:
        parts.append(np.linspace(c * (1 - band), c * (1 + band), n_band))
    f = np.unique(np.concatenate(parts))
    return f[(f >= f_min_hz) & (f <= f_max_hz)]


def pogo_nyquist(
    modes: Sequence[ModalState],
    lines: Sequence[FeedLine],
    engine: Engine,
    *,
    freq_hz: np.ndarray | None = None,
    lumped: bool = False,
    propulsion_gain: float = 1.0,
    open_loop_unstable: int = 0,
    max_step_rad: float = 0.3,
    max_refine: int = 40,
) -> NyquistResult:
    """Nyquist verdict, gain margin and per-mode margins of the POGO loop.

    Parameters
    ----------
    modes : sequence of ModalState
        Axial modes at one flight time.
    lines : sequence of FeedLine
        Active lines.
    engine : Engine
        Engine.
    freq_hz : ndarray, optional
        Grid (default :func:`frequency_grid` around the modal and bubble frequencies).
    lumped : bool
        Lumped feedline.
    propulsion_gain : float
        Factor on every thrust gain.
    open_loop_unstable : int
        Unstable poles of ``L`` (the feed system without structure), if any.
    max_step_rad : float
        The grid is refined until ``1 - L`` turns by less than this between samples.
    max_refine : int
        Refinement passes allowed.

    Returns
    -------
    NyquistResult
        Verdict and margins.

    References
    ----------
    Mori (1999), eq. 30 and Fig. 15 (Nyquist criterion around the modal frequency).
    """
    if freq_hz is None:
        centres = [m.freq_hz for m in modes] + [ln.bubble_freq_hz for ln in lines]
        freq_hz = frequency_grid(centres)
    f = np.asarray(freq_hz, dtype=float)

    def evaluate(fr: np.ndarray) -> np.ndarray:
        return loop_gain(2j * np.pi * fr, modes, lines, engine, lumped=lumped,
                         propulsion_gain=propulsion_gain)

    lg = evaluate(f)
    # refine where 1 - L turns by more than max_step between samples, so that the
    # phase increments (principal values) add up to the true winding
    for _ in range(max_refine):
        step = np.angle((1.0 - lg[1:]) / (1.0 - lg[:-1]))
        # intervals narrower than 1e-9 f are left: a closed-loop root on the axis
        k = np.flatnonzero((np.abs(step) > max_step_rad) & (np.diff(f) > 1e-9 * f[1:]))
        if k.size == 0:
            break
        fm = 0.5 * (f[k] + f[k + 1])
        f = np.insert(f, k + 1, fm)
        lg = np.insert(lg, k + 1, evaluate(fm))
    else:
        raise SolveError("pogo_nyquist: frequency grid refinement did not converge",
                         status=f"phase step above {max_step_rad} rad after {max_refine} passes")
    winding = float(np.sum(np.angle((1.0 - lg[1:]) / (1.0 - lg[:-1]))))
    z = open_loop_unstable - int(np.rint(winding / np.pi))
    # positive-real-axis crossings of L: sign change of Im L with Re L > 0
    im = lg.imag
    k = np.flatnonzero((np.signbit(im[:-1]) != np.signbit(im[1:])) & (im[:-1] != im[1:]))
    gm, fx = np.inf, np.nan
    cross_f, cross_g = [], []
    for i in k:
        t = im[i] / (im[i] - im[i + 1])
        re = lg.real[i] + t * (lg.real[i + 1] - lg.real[i])
        if re > 0:
            fc = f[i] + t * (f[i + 1] - f[i])
            cross_f.append(fc)
            cross_g.append(1.0 / re)
            if 1.0 / re < gm:
                gm, fx = 1.0 / re, fc
    per_mode = {}
    mf = np.array([m.freq_hz for m in modes])
    for m in modes:
        best = np.inf
        for fc, g in zip(cross_f, cross_g, strict=True):
            if np.argmin(np.abs(np.log(mf / fc))) == list(mf).index(m.freq_hz) and g < best:
                best = g
        per_mode[m.name] = best
    return NyquistResult(
        freq_hz=f, loop=lg, unstable_poles=z, gain_margin=float(gm * propulsion_gain),
        crossover_hz=float(fx), mode_gain_margin={k_: v * propulsion_gain
                                                  for k_, v in per_mode.items()},
        crossings_hz=np.array(cross_f), crossing_gains=np.array(cross_g) * propulsion_gain,
    )
