"""Statistics of ensemble loads: percentiles, exceedance curves, severe profiles.

References
----------
.. [1] Ryan & Scoggins (1966), section VI and Fig. 22: probability of a bending moment
   not being exceeded in flying through an ensemble; 99 % and 99.8 % values; ranking of
   severe profiles; the exceedance level of the synthetic profile.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvctl.errors import InputError
from lvctl.loads.simulate import LoadResult

__all__ = ["PercentileLoads", "percentile_loads", "exceedance_curve", "exceedance_level",
           "rank_profiles", "StationEnvelope", "station_envelope"]


@dataclass(frozen=True)
class PercentileLoads:
    """Percentile peak loads of an ensemble.

    Attributes
    ----------
    percentiles : tuple of float
    output_names : tuple of str
    values : ndarray, shape (n_percentiles, n_outputs)
        The peak magnitude not exceeded by that percentage of the profiles.
    """

    percentiles: tuple[float, ...]
    output_names: tuple[str, ...]
    values: np.ndarray

    def of(self, name: str, percentile: float) -> float:
        """Value of one output at one percentile."""
        if name not in self.output_names or percentile not in self.percentiles:
            raise InputError(f"no {name!r} at {percentile} %")
        return float(self.values[self.percentiles.index(percentile),
                                 self.output_names.index(name)])


def percentile_loads(result: LoadResult, percentiles=(99.0, 99.8)) -> PercentileLoads:
    """Peak-load percentiles over the profiles (linear interpolation between order statistics).

    Parameters
    ----------
    result : LoadResult
    percentiles : sequence of float
        In percent (Ryan: 99 and 99.8).

    Returns
    -------
    PercentileLoads
    """
    p = tuple(float(x) for x in percentiles)
    if any(not (0.0 <= x <= 100.0) for x in p):
        raise InputError(f"percentiles must lie in [0, 100], got {p}")
    vals = np.percentile(result.peak, p, axis=0)
    return PercentileLoads(percentiles=p, output_names=result.output_names,
                           values=np.atleast_2d(vals))


def exceedance_curve(values) -> tuple[np.ndarray, np.ndarray]:
    """Empirical exceedance probability of an ensemble of peaks (Ryan Fig. 22).

    Parameters
    ----------
    values : array_like, shape (n,)
        Peak of each profile.

    Returns
    -------
    level, probability : ndarray
        Sorted levels and the fraction of profiles exceeding each one strictly
        (``(n - i) / n`` for the ``i``-th smallest, no ties); ``1 - probability`` is
        Ryan's probability of not being exceeded.
    """
    v = np.sort(np.asarray(values, dtype=float).ravel())
    if v.size == 0 or not np.all(np.isfinite(v)):
        raise InputError("exceedance_curve: values must be finite and non-empty")
    greater = v.size - np.searchsorted(v, v, side="right")
    return v, greater / v.size


def exceedance_level(value: float, values) -> float:
    """Fraction of the ensemble's peaks above ``value`` (e.g. a synthetic profile's peak).

    Parameters
    ----------
    value : float
        The level.
    values : array_like
        The ensemble's peaks.
    """
    v = np.asarray(values, dtype=float).ravel()
    if v.size == 0:
        raise InputError("exceedance_level: empty ensemble")
    return float(np.count_nonzero(v > float(value)) / v.size)


def rank_profiles(result: LoadResult, name: str, *, n: int | None = None):
    """The most severe profiles for one output, worst first.

    Parameters
    ----------
    result : LoadResult
        An ensemble's results.
    name : str
        Output name (a load station's moment, ``alpha``, ...).
    n : int, optional
        How many (default: all).

    Returns
    -------
    list of (int, str, float)
        Profile index, label (``"#i"`` if unlabeled) and peak magnitude.
    """
    pk = result.peak_of(name)
    order = np.argsort(-pk, kind="stable")[: (pk.size if n is None else int(n))]
    return [(int(i), result.labels[i] if result.labels else f"#{i}", float(pk[i]))
            for i in order]


@dataclass(frozen=True)
class StationEnvelope:
    """Load envelope along the body.

    Attributes
    ----------
    names : tuple of str
    x_m : ndarray
        Station positions, sorted.
    upper, lower : ndarray
        Largest and smallest bending moment over flight and profiles (or the
        percentile of the per-profile extremes).
    peq_min_N : ndarray
        Most compressive equivalent axial load.
    """

    names: tuple[str, ...]
    x_m: np.ndarray
    upper: np.ndarray
    lower: np.ndarray
    peq_min_N: np.ndarray


def station_envelope(result: LoadResult, *, percentile: float | None = None) -> StationEnvelope:
    """Bending-moment envelope over the load stations of a result.

    Parameters
    ----------
    result : LoadResult
    percentile : float, optional
        Use this percentile of the per-profile extremes instead of the ensemble extreme.

    Returns
    -------
    StationEnvelope
    """
    if not result.stations:
        raise InputError("the result has no load stations")
    names, xs = zip(*result.stations, strict=True)
    idx = [result.output_names.index(f"M_{n}") for n in names]
    mx, mn, pq = result.max[:, idx], result.min[:, idx], result.peq_min_N
    if percentile is None:
        up, lo, pe = mx.max(0), mn.min(0), pq.min(0)
    else:
        q = float(percentile)
        up, lo, pe = (np.percentile(mx, q, 0), np.percentile(mn, 100 - q, 0),
                      np.percentile(pq, 100 - q, 0))
    order = np.argsort(xs)
    return StationEnvelope(names=tuple(names[i] for i in order), x_m=np.asarray(xs)[order],
                           upper=up[order], lower=lo[order], peq_min_N=pe[order])
