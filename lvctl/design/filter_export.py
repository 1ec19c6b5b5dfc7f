"""Difference-equation coefficients of every filter section, as the flight software runs them.

The sign-off (:func:`lvctl.signoff.loops.sampled_loops`) implements each continuous
filter of a filter file by the bilinear transform at the control period, prewarped at
the file's ``prewarp_hz`` (:func:`lvctl.signoff.loops.digital_filter`, Mori eq. 26).
Here every section of every channel goes through that same function, and its
discrete transfer function is written as the difference equation

    y[k] = b0 u[k] + b1 u[k-1] + ... + bn u[k-n] - a1 y[k-1] - ... - an y[k-n]

(``a0 = 1``). The sections of a channel run in series, in file order; their product is
the channel filter the sign-off flies (the bilinear map of a product is the product of
the maps). Channel filters act on their measurement before its gain; the forward
filter on the summed command. With ``form="biquads"`` every row is a second-order
section (a first-order section padded with zeros, a higher-order ``tf`` section split
by :func:`lvctl.filters.second_order_sections`), the form fixed-word-length flight
software runs.

The CSV (:meth:`FilterCoefficients.to_csv`, units in the header, every cell a number)
has one row per section (per biquad) per channel: ``channel_code`` (0 forward, 1
theta_gyro, 2 q_gyro, 3 a_acc, 4 alpha), ``section_index``, ``stage_index`` (biquad of
the section, 0 with ``form="sections"``), ``order``, ``sample_time_s``, ``b0..bN``,
``a0..aN`` (lower orders padded with zeros; ``N`` the highest order).

References
----------
Mori (1999), section 5 and eq. 26 (filters implemented by the bilinear transform).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lvctl.design.filter_file import FilterFile
from lvctl.errors import InputError
from lvctl.filters import DifferenceEquation, difference_equation, second_order_sections
from lvctl.io import write_table
from lvctl.signoff.loops import digital_filter
from lvctl.signoff.options import SignoffOptions

__all__ = ["CHANNEL_CODES", "SectionCoefficients", "FilterCoefficients", "filter_coefficients"]

#: Channel of a filter file -> its code in the CSV (the forward filter, then the
#: measurement filters in the order of the gains a0, a1, g2, b0).
CHANNEL_CODES = {"forward": 0, "theta_gyro": 1, "q_gyro": 2, "a_acc": 3, "alpha": 4}
_FORMS = ("sections", "biquads")


@dataclass(frozen=True)
class SectionCoefficients:
    """One difference equation: a section (or one biquad of a section) of a channel.

    Attributes
    ----------
    channel : str
        ``forward`` or a measurement (``theta_gyro``, ``q_gyro``, ``a_acc``, ``alpha``).
    section : int
        Index of the filter-file section in its channel.
    stage : int
        Biquad of the section (0 unless a section of order > 2 was split).
    kind : str
        Section kind in the filter file.
    b, a : tuple of float
        ``b[0..n]`` and ``a[0..n]`` in powers of ``z^-1``, ``a[0] = 1``.
    sample_time_s : float
        Period the equation runs at, s.
    """

    channel: str
    section: int
    stage: int
    kind: str
    b: tuple
    a: tuple
    sample_time_s: float

    @property
    def order(self) -> int:
        """Order ``n`` (highest non-zero delay of ``b`` or ``a``)."""
        nz = [i for i, (bi, ai) in enumerate(zip(self.b, self.a, strict=True))
              if bi != 0 or (i and ai != 0)]
        return max(nz, default=0)

    def difference_equation(self) -> DifferenceEquation:
        """As a :class:`lvctl.filters.DifferenceEquation` (for ``run_difference_equation``)."""
        return DifferenceEquation(b=np.array(self.b), a=np.array(self.a),
                                  dt_s=self.sample_time_s)


@dataclass(frozen=True)
class FilterCoefficients:
    """The difference equations of every section of a filter file at one sample period.

    Attributes
    ----------
    name : str
        Filter name (from the file).
    path : str
        Source file, ``""`` if built in memory.
    sample_time_s : float
        Control period, s.
    prewarp_hz : float or None
        Bilinear prewarp frequency (the file's), Hz; None: none.
    form : {"sections", "biquads"}
    rows : tuple of SectionCoefficients
        Forward channel first, then the measurement channels, each in file order.
    """

    name: str
    path: str
    sample_time_s: float
    prewarp_hz: float | None
    form: str
    rows: tuple

    def channels(self) -> tuple[str, ...]:
        """Channels that have sections, in row order."""
        return tuple(dict.fromkeys(r.channel for r in self.rows))

    def channel(self, name: str) -> tuple:
        """Rows of channel ``name`` (run in series, in order)."""
        if name not in CHANNEL_CODES:
            raise InputError(f"channel {name!r} is not one of {list(CHANNEL_CODES)}")
        return tuple(r for r in self.rows if r.channel == name)

    def table(self) -> dict:
        """Columns (names with units) of the coefficient table, one row per equation."""
        n = max((len(r.b) for r in self.rows), default=1) - 1
        cols = {"channel_code": [CHANNEL_CODES[r.channel] for r in self.rows],
                "section_index": [r.section for r in self.rows],
                "stage_index": [r.stage for r in self.rows],
                "order": [r.order for r in self.rows],
                "sample_time_s": [r.sample_time_s for r in self.rows]}
        for coef in ("b", "a"):
            for i in range(n + 1):
                cols[f"{coef}{i}"] = [getattr(r, coef)[i] if i < len(getattr(r, coef)) else 0.0
                                      for r in self.rows]
        return {k: np.asarray(v, dtype=float) for k, v in cols.items()}

    def to_csv(self, path: str | os.PathLike, *, meta: dict | None = None) -> Path:
        """Write the table with :func:`lvctl.io.write_table` (shortest round-trip digits).

        Parameters
        ----------
        path : path-like
        meta : dict, optional
            Extra ``# key: value`` lines.

        Returns
        -------
        pathlib.Path
        """
        secs = "; ".join(f"{r.channel}[{r.section}] {r.kind}" for r in self.rows if r.stage == 0)
        info = {"filter": self.name, "source": self.path or "(in memory)",
                "form": self.form, "sample_time_s": repr(float(self.sample_time_s)),
                "prewarp_hz": "none" if self.prewarp_hz is None else repr(float(self.prewarp_hz)),
                "channel_code": ", ".join(f"{c} {k}" for k, c in CHANNEL_CODES.items()),
                "equation": "y[k] = b0 u[k] + ... + bn u[k-n] - a1 y[k-1] - ... - an y[k-n] "
                            "(a0 = 1); the rows of a channel run in series in row order",
                "sections": secs, **(meta or {})}
        return write_table(path, self.table(), meta=info, fmt="{}",
                           comment="lvctl filter coefficients (bilinear, as the sign-off flies "
                                   "them)")


def _padded(c, n: int) -> tuple:
    c = [float(x) for x in c]
    return tuple(c + [0.0] * (n + 1 - len(c)))


def filter_coefficients(ff: FilterFile, *, sample_time_s: float | None = None,
                        form: str = "sections") -> FilterCoefficients:
    """Difference equations of every section of a filter file, as the sign-off flies them.

    Parameters
    ----------
    ff : FilterFile
        The filter (:func:`lvctl.design.read_filter`).
    sample_time_s : float, optional
        Control period (default: the file's ``sample_time_s``, else the sign-off's
        default :attr:`lvctl.signoff.SignoffOptions.sample_time_s`, 0.025 s, the rule of
        ``lvctl stability``). Every pole and zero must lie below 90 % of its Nyquist
        frequency (:meth:`FilterFile.check_sampling`, as the sign-off refuses).
    form : {"sections", "biquads"}
        One equation per filter-file section (of the section's order), or second-order
        sections only.

    Returns
    -------
    FilterCoefficients

    Raises
    ------
    InputError
        Bad ``sample_time_s`` or ``form``, a filter with no section, a section above
        the Nyquist limit or a prewarp frequency at or above Nyquist (naming the file).

    References
    ----------
    Mori (1999), eq. 26 (bilinear transformation of the compensating filters).
    """
    where = ff.path or "<filter>"
    if form not in _FORMS:
        raise InputError(f"{where}: form = {form!r} is not one of {list(_FORMS)}")
    T = sample_time_s if sample_time_s is not None else (
        ff.sample_time_s or SignoffOptions.sample_time_s)
    if (isinstance(T, bool) or not isinstance(T, (int, float, np.floating))
            or not math.isfinite(T) or T <= 0):
        raise InputError(f"{where}: sample_time_s = {T!r} must be a finite number > 0")
    T = float(T)
    ff.check_sampling(T)
    groups = [("forward", ff.forward)] + [(m, ff.channels[m]) for m in CHANNEL_CODES
                                          if m in ff.channels]
    rows = []
    for channel, sections in groups:
        for i, sec in enumerate(sections):
            label = f"{where}: {'forward' if channel == 'forward' else 'channels.' + channel}[{i}]"
            try:
                dig = digital_filter(sec.build(label), T, prewarp_hz=ff.prewarp_hz)[0]
            except InputError as exc:
                raise InputError(f"{label} ({sec.kind}) at sample_time_s = {T:g} s: "
                                 f"{exc}") from None
            de = difference_equation(dig)
            if form == "biquads" and de.order > 2:
                stages = [(s[:3], s[3:]) for s in second_order_sections(dig)]
            else:
                stages = [(de.b, de.a)]
            n = 2 if form == "biquads" else de.order
            rows += [SectionCoefficients(channel=channel, section=i, stage=j, kind=sec.kind,
                                         b=_padded(b, n), a=_padded(a, n), sample_time_s=T)
                     for j, (b, a) in enumerate(stages)]
    if not rows:
        raise InputError(f"{where}: the filter has no section (forward or channels) to export")
    return FilterCoefficients(name=ff.name, path=ff.path, sample_time_s=T,
                              prewarp_hz=ff.prewarp_hz, form=form, rows=tuple(rows))
