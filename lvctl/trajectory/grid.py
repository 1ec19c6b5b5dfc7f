"""The shooting grid: guidance phases over the propulsion segments and their intervals.

:func:`build_phases` cuts the propulsion segments at the guessed mode-switch times and
shares out the shooting intervals. Sharing them by duration alone starved the phases
where the solution is decided: a transition guessed 1.5 s long got two intervals and
the optimum stretched it to 30 s (15 s steps of free pitch rate where the q-alpha limit
acts); a zero-lift sub-phase between two propulsion-segment boundaries got one interval
(h1_class in calm air, 120 intervals: Restoration_Failed), and the zero-lift turn through
a jet got 5 s steps while the vacuum arc of the upper stage got the rest. The allocation
now gives the transition one interval per ``_TRANSITION_STEP_S`` of its longest allowed
duration, and every steered phase with a decision-time end at least ``_MIN_STEERED``
intervals. (Weighting the zero-lift turn by duration was tried: it bought nothing on the
bundled vehicles and cost IPOPT iterations.)

References
----------
Betts, J. T., *Practical Methods for Optimal Control Using Nonlinear Programming*
(2010), ch. 4 (grid refinement: intervals where the solution changes).
"""

from __future__ import annotations

import math

from lvctl.trajectory.phases import TIME_NAMES, Phase

__all__ = ["build_phases"]

_EARLY_STEP_S = 1.0  # vertical, kick and transition: at least one interval per second
_TRANSITION_STEP_S = 5.0  # ... and the transition one per 5 s of its longest duration
_MIN_STEERED = 3


def build_phases(segments, times: dict, *, n_intervals: int, fixed: set,
                 transition_max_s: float | None = None) -> list[Phase]:
    """Cut the segments at the mode-switch times and share out the intervals.

    Parameters
    ----------
    segments : sequence of Segment
        Up to the target burn (its last one holds the cutoff).
    times : dict
        Guess of each name in :data:`~lvctl.trajectory.phases.TIME_NAMES`.
    n_intervals : int
        Intervals shared by duration (each phase gets at least one; early and steered
        phases get the minimums of the module docstring).
    fixed : set of str
        Decision times held fixed (they become float boundaries).
    transition_max_s : float, optional
        Longest transition allowed (its intervals are sized for it).

    Returns
    -------
    list of Phase
    """
    tk, tke, tzs, tz, tf = (times[k] for k in TIME_NAMES)

    def mode_at(t):
        if t < tk:
            return "vertical"
        if t < tke:
            return "kick"
        if t < tzs:
            return "transition"
        if t < tz:
            return "zero_lift"
        return "free"

    marks = sorted(((times[k], k) for k in TIME_NAMES[:4]), key=lambda p: p[0])
    raw = []
    for seg in segments:
        if seg.t0_s >= tf - 1e-9:
            break
        cuts = [(seg.t0_s, seg.t0_s)] + [(v, (v if k in fixed else k)) for v, k in marks
                                         if seg.t0_s < v < seg.t1_s - 1e-9]
        end = min(seg.t1_s, tf)
        cuts.append((end, "t_cutoff_s" if abs(end - tf) < 1e-12 and "t_cutoff_s" not in fixed
                     else end))
        for (a, ta), (b, tb) in zip(cuts[:-1], cuts[1:], strict=True):
            mode = "coast" if seg.coast else mode_at(0.5 * (a + b))
            raw.append((mode, seg, ta, tb, b - a, seg.drop_kg if a == seg.t0_s else 0.0))

    total = sum(r[4] for r in raw)
    phases = []
    for mode, seg, ta, tb, dur, drop in raw:
        n = max(1, int(round(n_intervals * dur / total)))
        if mode in ("vertical", "kick", "transition"):  # low speed: the turn is most sensitive here
            n = max(n, int(math.ceil(dur / _EARLY_STEP_S)))
        if mode == "transition" and transition_max_s is not None:
            room = min(transition_max_s, seg.t1_s - seg.t0_s)
            n = max(n, int(math.ceil(room / _TRANSITION_STEP_S)))
        steered = mode in ("transition", "zero_lift", "free")
        if steered and (isinstance(ta, str) or isinstance(tb, str)) and dur > 0.5:
            n = max(n, _MIN_STEERED)
        phases.append(Phase(mode, seg, ta, tb, n, drop))
    return phases
