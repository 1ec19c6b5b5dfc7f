"""A generation of the co-design search scored on several cores (worker processes).

Differential evolution scores its whole population before it updates it (scipy's
``updating="deferred"``), so the candidates of a generation are independent: they are
shared out over worker processes forked from the search with the problem already built
(its tabulated plant responses are inherited, not pickled), and the scores come back in
the population's order. The search therefore returns the same design, to the bit, for any
number of workers, 1 (in-process) included.

The workers ignore SIGINT (a Ctrl-C at the terminal reaches the whole process group: the
search itself stops and writes its best design so far) and are terminated with the pool
(SIGTERM with its default action: the command line's handler is not inherited).

References
----------
Storn, R. and Price, K. (1997), "Differential evolution", J. Global Optimization 11:
the generation-wise (synchronous) variant.
"""

from __future__ import annotations

import multiprocessing
import os
import signal

import numpy as np

from lvctl.autopilot.design import InfeasibleDesignError
from lvctl.errors import InputError

__all__ = ["GenerationPool", "resolve_workers", "score"]

_PROBLEM = None  # the problem a forked worker scores (set before the pool forks)


def resolve_workers(workers: int) -> int:
    """Worker count: ``-1`` every core this process may run on, else ``workers >= 1``."""
    if isinstance(workers, bool) or not isinstance(workers, int | np.integer):
        raise InputError(f"codesign: workers={workers!r} must be an integer (-1: every core)")
    if workers == -1:
        try:
            return max(1, len(os.sched_getaffinity(0)))
        except AttributeError:  # not on Linux
            return max(1, os.cpu_count() or 1)
    if workers < 1 or workers > 1024:
        raise InputError(f"codesign: workers={workers!r} must be -1 (every core) or 1 to 1024")
    return int(workers)


def score(prob, u, active, margin_target: float, lag_weight: float) -> float:
    """The co-design objective of the point ``u`` on the loops ``active`` (10: infeasible).

    ``-min(worst slack, margin_target) + lag_weight * lag(0.15 Hz) / 90``
    (:class:`lvctl.design.options.CodesignOptions`).
    """
    try:
        per, _ = prob.evaluate(u, active)
    except (InfeasibleDesignError, np.linalg.LinAlgError):
        return 10.0
    return (-min(float(per.min()), margin_target)
            + lag_weight * max(prob.lag_deg(u), 0.0) / 90.0)


def _task(args) -> float:
    u, active, margin_target, lag_weight = args
    return score(_PROBLEM, u, active, margin_target, lag_weight)


def _quiet_worker() -> None:
    # a Ctrl-C stops the search, not its workers; the pool's terminate() (SIGTERM) ends
    # them without the command line's handler (inherited through fork), so no traceback
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


class GenerationPool:
    """Scores lists of candidates in ``workers`` processes (in-process for 1).

    Use as a context manager: the processes end with it, also on an interrupt.
    """

    def __init__(self, prob, workers: int):
        self.prob = prob
        self.workers = resolve_workers(workers)
        self._pool = None

    def __enter__(self) -> GenerationPool:
        if self.workers > 1:
            global _PROBLEM
            _PROBLEM = self.prob
            try:
                ctx = multiprocessing.get_context("fork")
            except ValueError:  # no fork on this platform: score in-process
                self.workers = 1
            else:
                self._pool = ctx.Pool(self.workers, initializer=_quiet_worker)
        return self

    def __exit__(self, *exc) -> None:
        global _PROBLEM
        if self._pool is not None:
            self._pool.terminate()
            self._pool.join()
            self._pool = None
        _PROBLEM = None

    def scores(self, points, active, margin_target: float, lag_weight: float) -> list[float]:
        """The objective of every point, in their order."""
        if self._pool is None:
            return [score(self.prob, u, active, margin_target, lag_weight) for u in points]
        tasks = [(np.asarray(u, dtype=float), active, margin_target, lag_weight)
                 for u in points]
        chunk = max(1, len(tasks) // (4 * self.workers))
        return self._pool.map(_task, tasks, chunksize=chunk)
