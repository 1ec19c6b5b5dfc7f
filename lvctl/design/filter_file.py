"""Filter files (TOML): a forward bending filter and per-measurement channel filters.

Format (``version = 1``)::

    format = "lvctl-filter"
    version = 1
    name = "saturn_v_bending_filter"
    sample_time_s = 0.025        # optional: control period the filter was designed for
    prewarp_hz = 1.2             # optional: bilinear prewarp frequency

    [[forward]]                  # sections in series, in order
    kind = "low_pass_2"
    freq_hz = 0.9
    damping = 0.2

    [[channels.a_acc]]           # filter of one measurement (theta_gyro, q_gyro, a_acc, alpha)
    kind = "low_pass_2"
    freq_hz = 0.15
    damping = 0.7

    [schedule]                   # optional: the gain-schedule targets the filter was
    law = "attitude"             # designed with (lvctl codesign); lvctl schedule --targets
    t_s = [1.0, 75.0, 150.0]
    omega_c_rad_s = [0.6, 0.9, 0.6]
    zeta_c = [0.6, 0.6, 0.6]
    [design]                     # free information (numbers and strings), kept on rewrite

Section kinds and their fields (all frequencies in Hz):
``low_pass_1`` (corner_hz), ``low_pass_2`` (freq_hz, damping), ``notch`` (freq_hz,
depth_db, width_hz), ``lead_lag`` (max_phase_deg, at_hz), ``lag_1`` (pole_hz, zero_hz),
``lag_2`` (pole_hz, pole_damping, zero_hz, zero_damping), ``biquad`` (zero_hz,
zero_damping, pole_hz, pole_damping), ``tf`` (num, den: coefficients in ``s``,
highest power first). Every error names the file, the field and the value.

References
----------
Mori (1999), section 5 and eq. 26 (filters implemented by the bilinear transform).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import control
import numpy as np

from lvctl.core.toml import read_toml
from lvctl.core.limits import SAMPLE_TIME_RANGE_S
from lvctl.errors import InputError
from lvctl.filters import prototypes as _p
from lvctl.design.schedule_targets import ScheduleTargets
from lvctl.io import atomic_write
from lvctl.models.blend import with_rate_blend
from lvctl.signoff.vehicle_loops import FilterSet
from lvctl.vehicle import RateBlend
from lvctl.vehicle.equipment import MAX_BLEND_WEIGHT
from lvctl.vehicle._reader import MAX_NAME_CHARS, fmt_value, text_problem

__all__ = ["FilterSection", "FilterFile", "ScheduleTargets", "SECTION_KINDS", "read_filter",
           "write_filter"]

#: Section kind -> (required fields, builder).
SECTION_KINDS = {
    "low_pass_1": (("corner_hz",), _p.low_pass_1),
    "low_pass_2": (("freq_hz", "damping"), _p.low_pass_2),
    "notch": (("freq_hz", "depth_db", "width_hz"), _p.notch),
    "lead_lag": (("max_phase_deg", "at_hz"), _p.lead_lag),
    "lag_1": (("pole_hz", "zero_hz"), _p.lag_1),
    "lag_2": (("pole_hz", "pole_damping", "zero_hz", "zero_damping"), _p.lag_2),
    "biquad": (("zero_hz", "zero_damping", "pole_hz", "pole_damping"), _p.biquad),
    "tf": (("num", "den"), None),
}
_CHANNELS = ("theta_gyro", "q_gyro", "a_acc", "alpha")


@dataclass(frozen=True)
class FilterSection:
    """One series section: ``kind`` and its parameters.

    Attributes
    ----------
    kind : str
        A key of :data:`SECTION_KINDS`.
    params : dict
        Its fields.
    """

    kind: str
    params: dict

    def build(self, where: str = "section") -> control.TransferFunction:
        """Continuous transfer function of the section (errors name ``where``)."""
        if self.kind not in SECTION_KINDS:
            raise InputError(f"{where}.kind = {self.kind!r}: not one of {sorted(SECTION_KINDS)}")
        req, fn = SECTION_KINDS[self.kind]
        extra = sorted(set(self.params) - set(req))
        missing = [r for r in req if r not in self.params]
        if missing or extra:
            raise InputError(f"{where} (kind {self.kind!r}): missing fields {missing}, unknown "
                             f"fields {extra}; expected {list(req)}")
        if self.kind == "tf":
            num, den = self.params["num"], self.params["den"]
            for nm, c in (("num", num), ("den", den)):
                if (not isinstance(c, list) or not c or not all(
                        isinstance(x, (int, float)) and not isinstance(x, bool)
                        and math.isfinite(x) for x in c)):
                    raise InputError(f"{where}.{nm} = {c!r}: need a list of finite numbers")
            if len(den) - 1 > MAX_TF_ORDER:
                raise InputError(f"{where}.den: order {len(den) - 1}, above {MAX_TF_ORDER} "
                                 "(split the filter into sections)")
            if den[0] == 0 or len(num) > len(den):
                raise InputError(f"{where}: den = {den!r} must have a non-zero leading "
                                 f"coefficient and num = {num!r} no higher degree")
            if not any(num):
                raise InputError(f"{where}.num = {num!r}: all zero, a filter of zero gain "
                                 "(it opens the loop)")
            if den[-1] == 0:
                raise InputError(f"{where}.den = {den!r} ends in 0: a pole at s = 0 (an "
                                 "integrator, infinite gain at zero frequency) is no filter")
            with np.errstate(all="ignore"):
                scaled = np.asarray(num + den, dtype=float) / float(den[0])
            if not np.all(np.isfinite(scaled)):
                raise InputError(f"{where}: num = {num!r}, den = {den!r}: divided by the "
                                 f"leading coefficient den[0] = {den[0]!r} the coefficients "
                                 "overflow (scale them)")
            return control.tf(num, den)
        for k in req:
            v = self.params[k]
            if k == "zero_hz" and self.kind == "biquad" and v is None:
                continue
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise InputError(f"{where}.{k} = {v!r}: must be a finite number")
        try:
            return fn(**{k: float(v) for k, v in self.params.items()})
        except InputError as exc:
            raise InputError(f"{where} (kind {self.kind!r}, {self.params}): {exc}") from None


def _cascade(sections, where):
    if not sections:
        return None
    tfs = [s.build(f"{where}[{i}]") for i, s in enumerate(sections)]
    return _p.cascade(*tfs) if len(tfs) > 1 else tfs[0]


@dataclass(frozen=True)
class FilterFile:
    """A forward filter and channel filters, as read from / written to TOML.

    Attributes
    ----------
    name : str
    forward : tuple of FilterSection
    channels : dict of str to tuple of FilterSection
    sample_time_s, prewarp_hz : float or None
    design : dict
        Free information.
    schedule : ScheduleTargets or None
        The gain-schedule targets the filter was designed with.
    rate_blend : lvctl.vehicle.RateBlend or None
        A second rate gyro the design blends with the vehicle's (``[rate_blend]``:
        ``station_m``, ``t_s``, ``weight``); :meth:`flown_on` applies it.
    path : str
        Source file (for messages), ``""`` if built in memory.
    """

    name: str = "filter"
    forward: tuple = ()
    channels: dict = field(default_factory=dict)
    sample_time_s: float | None = None
    prewarp_hz: float | None = None
    design: dict = field(default_factory=dict)
    schedule: ScheduleTargets | None = None
    rate_blend: object = None
    path: str = ""

    def flown_on(self, vehicle):
        """``vehicle`` with this design's sensor blend (unchanged when it has none)."""
        if self.rate_blend is None:
            return vehicle
        t_end = float(vehicle.t_end_s)
        t = self.rate_blend.t_s
        k = next((j for j, x in enumerate(t) if x > t_end + 1e-6), None)
        if k is not None:
            raise InputError(f"{self.path or '<filter>'}: rate_blend.t_s[{k}] = {t[k]!r} s is "
                             f"beyond the flight of vehicle {vehicle.name!r} (it ends at "
                             f"{t_end:g} s): the blend table was made for another flight")
        try:
            return with_rate_blend(vehicle, self.rate_blend)
        except InputError as exc:
            raise InputError(f"{self.path or '<filter>'}: {exc}") from None

    def forward_filter(self) -> control.TransferFunction | None:
        """Continuous forward filter (None when it has no section)."""
        return _cascade(self.forward, f"{self.path or '<filter>'}: forward")

    def channel_filters(self) -> dict:
        """Continuous channel filters ``{measurement: TransferFunction}``."""
        return {m: _cascade(s, f"{self.path or '<filter>'}: channels.{m}")
                for m, s in self.channels.items() if s}

    def filter_set(self):
        """The filters as a :class:`lvctl.signoff.vehicle_loops.FilterSet` (continuous)."""
        ch = self.channel_filters()
        unknown = sorted(set(ch) - {"theta_gyro", "q_gyro", "a_acc", "alpha"})
        if unknown:
            raise InputError(f"{self.path or '<filter>'}: channel filters {unknown} are not "
                             "measurements (theta_gyro, q_gyro, a_acc, alpha)")
        return FilterSet(forward=self.forward_filter(), attitude=ch.get("theta_gyro"),
                         rate=ch.get("q_gyro"), accel=ch.get("a_acc"), alpha=ch.get("alpha"))

    def validate(self) -> FilterFile:
        """Build every section (raises :class:`InputError` naming the field).

        With a ``sample_time_s`` also checks every section against its Nyquist
        frequency (:meth:`check_sampling`).
        """
        where = self.path or "<filter>"
        bad = text_problem(str(self.name), max_chars=2 * MAX_NAME_CHARS)  # vehicle + suffix
        if bad:
            raise InputError(f"{where}: name = {fmt_value(self.name)}: {bad}")
        T = self.sample_time_s
        lo, hi = SAMPLE_TIME_RANGE_S
        if T is not None and not lo <= T <= hi:
            raise InputError(f"{where}: sample_time_s = {T!r} is outside [{lo:g}, {hi:g}] s: "
                             "2 Hz to 10 kHz, where flight computers run their control "
                             "loops (10 Hz to a few kHz)")
        e = self.design.get("blend_error", 0.0)
        if isinstance(e, bool) or not isinstance(e, (int, float)) or not 0 <= e <= MAX_BLEND_ERROR:
            raise InputError(f"{where}: design.blend_error = {e!r} must be a number in "
                             f"[0, {MAX_BLEND_ERROR:g}] (an error of the blend weights as a "
                             "fraction of them, as --blend-error)")
        self.forward_filter()
        self.channel_filters()
        if self.sample_time_s:
            self.check_sampling(self.sample_time_s)
        return self

    def check_sampling(self, sample_time_s: float, *, fraction: float = 0.9) -> None:
        """Every pole and zero of every section below ``fraction`` of Nyquist.

        A section whose corner is at or above the Nyquist frequency ``1 / (2 T)`` of
        the rate it runs at cannot be implemented at that rate (the bilinear map folds
        it back below Nyquist): such a design is refused, not signed off.

        Parameters
        ----------
        sample_time_s : float
            Rate the filters run at.
        fraction : float
            Largest accepted pole / zero frequency as a fraction of Nyquist.

        Raises
        ------
        InputError
            Naming the file, the section, its kind, the frequency and the rate.
        """
        nyq = 0.5 / float(sample_time_s)
        where = self.path or "<filter>"
        groups = [("forward", self.forward)] + [(f"channels.{m}", v)
                                               for m, v in self.channels.items()]
        for name, secs in groups:
            for i, sec in enumerate(secs):
                tf = sec.build(f"{where}: {name}[{i}]")
                roots = np.concatenate([np.atleast_1d(tf.poles()), np.atleast_1d(tf.zeros())])
                f = np.abs(roots[np.isfinite(roots)]) / (2 * np.pi)
                if f.size and f.max() >= fraction * nyq:
                    raise InputError(
                        f"{where}: {name}[{i}] ({sec.kind} {sec.params}): a pole or zero at "
                        f"{f.max():.4g} Hz is not below {100 * fraction:g} % of the Nyquist "
                        f"frequency {nyq:g} Hz of sample_time_s = {sample_time_s:g} s")


def _num(d, key, where, *, positive=True):
    v = d.get(key)
    if v is None:
        return None
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or (
            positive and v <= 0):
        raise InputError(f"{where}: {key} = {v!r} must be a finite number > 0")
    return float(v)


#: Largest ``[design] blend_error`` (fraction of the blend weights), as ``--blend-error``
#: of ``lvctl stability`` and ``lvctl codesign``: an error of 90 % of a weight is no
#: longer a tolerance of the table but a different blend.
MAX_BLEND_ERROR = 0.9

#: Most sections in one channel and highest order of a ``tf`` section: beyond them the
#: cascade's polynomials lose all precision (and no flight filter is that long).
MAX_SECTIONS = 24
MAX_TF_ORDER = 12


def _sections(lst, where):
    if not isinstance(lst, list) or not all(isinstance(x, dict) for x in lst):
        raise InputError(f"{where} must be an array of tables ([[...]]), got {lst!r}")
    if len(lst) > MAX_SECTIONS:
        raise InputError(f"{where}: {len(lst)} sections, more than {MAX_SECTIONS} (no flight "
                         "filter is that long; the cascade would lose all precision)")
    out = []
    for i, d in enumerate(lst):
        if "kind" not in d:
            raise InputError(f"{where}[{i}]: missing field 'kind'")
        out.append(FilterSection(str(d["kind"]), {k: v for k, v in d.items() if k != "kind"}))
    return tuple(out)


def read_filter(path: str | os.PathLike) -> FilterFile:
    """Read and validate a filter file.

    Parameters
    ----------
    path : path-like

    Returns
    -------
    FilterFile

    Raises
    ------
    InputError
        Unreadable or malformed TOML, wrong format / version, unknown keys, bad
        section fields; the message names the file, the field and the value.
    """
    p = Path(path)
    data, problems = read_toml(p, what="filter file")
    if problems:
        raise InputError("\n".join(f"{p}: {x}" for x in problems))
    if data.get("format") != "lvctl-filter":
        raise InputError(f"{p}: format = {data.get('format')!r}, expected 'lvctl-filter'")
    if data.get("version") != 1:
        raise InputError(f"{p}: version = {data.get('version')!r}, expected 1")
    known = {"format", "version", "name", "description", "sample_time_s", "prewarp_hz",
             "forward", "channels", "design", "schedule", "rate_blend"}
    unknown = sorted(set(data) - known)
    if unknown:
        raise InputError(f"{p}: unknown keys {unknown}")
    ch = data.get("channels", {})
    if not isinstance(ch, dict):
        raise InputError(f"{p}: channels must be a table, got {ch!r}")
    bad = sorted(set(ch) - set(_CHANNELS))
    if bad:
        raise InputError(f"{p}: channels.{bad[0]}: not a measurement {list(_CHANNELS)}")
    design = data.get("design", {})
    if not isinstance(design, dict):
        raise InputError(f"{p}: design must be a table, got {design!r}")
    sched = data.get("schedule")
    if sched is not None:
        if not isinstance(sched, dict):
            raise InputError(f"{p}: schedule must be a table, got {sched!r}")
        extra = sorted(set(sched) - {"law", "t_s", "omega_c_rad_s", "zeta_c",
                                     "guidance_omega_rad_s"})
        missing = sorted({"law", "t_s", "omega_c_rad_s", "zeta_c"} - set(sched))
        if extra or missing:
            raise InputError(f"{p}: schedule: missing fields {missing}, unknown fields {extra}")
        sched = ScheduleTargets(law=str(sched["law"]), where=f"{p}: schedule",
                                guidance_omega_rad_s=sched.get("guidance_omega_rad_s"), **{
            k: tuple(sched[k]) if isinstance(sched[k], list) else sched[k]
            for k in ("t_s", "omega_c_rad_s", "zeta_c")})
    blend = _rate_blend(data.get("rate_blend"), f"{p}: rate_blend")
    ff = FilterFile(
        name=str(data.get("name", p.stem)),
        forward=_sections(data.get("forward", []), f"{p}: forward"),
        channels={m: _sections(v, f"{p}: channels.{m}") for m, v in ch.items()},
        sample_time_s=_num(data, "sample_time_s", str(p)),
        prewarp_hz=_num(data, "prewarp_hz", str(p)),
        design=design, schedule=sched, rate_blend=blend, path=str(p),
    )
    return ff.validate()


def _rate_blend(d, where):
    """``[rate_blend]`` of a filter file as a RateBlend (None when absent)."""
    if d is None:
        return None

    if not isinstance(d, dict):
        raise InputError(f"{where} must be a table, got {d!r}")
    extra, missing = sorted(set(d) - {"station_m", "t_s", "weight"}), sorted(
        {"station_m", "t_s", "weight"} - set(d))
    if extra or missing:
        raise InputError(f"{where}: missing fields {missing}, unknown fields {extra}")
    x = d["station_m"]
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
        raise InputError(f"{where}.station_m = {x!r}: need a finite number")
    t, w = d["t_s"], d["weight"]
    for k, v in (("t_s", t), ("weight", w)):
        if (not isinstance(v, list) or not v or not all(
                isinstance(e, (int, float)) and not isinstance(e, bool) and math.isfinite(e)
                for e in v)):
            raise InputError(f"{where}.{k} = {v!r}: need a list of finite numbers")
    if len(t) != len(w):
        raise InputError(f"{where}: t_s has {len(t)} entries, weight {len(w)}")
    k = next((j for j, e in enumerate(w) if abs(e) > MAX_BLEND_WEIGHT), None)
    if k is not None:
        raise InputError(f"{where}.weight[{k}] = {w[k]!r}: beyond +/-{MAX_BLEND_WEIGHT:g}, the "
                         "bound of a vehicle file's sensors.rate_blend (a weight that large "
                         "multiplies the gyros' noise by it)")
    if any(b <= a for a, b in zip(t, t[1:], strict=False)):
        raise InputError(f"{where}.t_s = {t!r} must increase")
    return RateBlend(station_m=float(x), t_s=tuple(float(e) for e in t),
                     weight=tuple(float(e) for e in w))


def write_filter(path: str | os.PathLike, ff: FilterFile) -> Path:
    """Write a filter file atomically (validated first).

    Parameters
    ----------
    path : path-like
    ff : FilterFile

    Returns
    -------
    pathlib.Path
    """
    import tomli_w

    ff.validate()
    doc = {"format": "lvctl-filter", "version": 1, "name": ff.name}
    if ff.sample_time_s is not None:
        doc["sample_time_s"] = float(ff.sample_time_s)
    if ff.prewarp_hz is not None:
        doc["prewarp_hz"] = float(ff.prewarp_hz)
    doc["forward"] = [{"kind": s.kind, **s.params} for s in ff.forward]
    if ff.channels:
        doc["channels"] = {m: [{"kind": s.kind, **s.params} for s in v]
                           for m, v in ff.channels.items()}
    if ff.schedule is not None:
        doc["schedule"] = ff.schedule.to_dict()
    if ff.rate_blend is not None:
        b = ff.rate_blend
        doc["rate_blend"] = {"station_m": float(b.station_m), "t_s": [float(x) for x in b.t_s],
                             "weight": [float(x) for x in b.weight]}
    if ff.design:
        doc["design"] = dict(ff.design)
    with atomic_write(path) as fh:
        fh.write("# lvctl filter file (format lvctl-filter, version 1)\n")
        fh.write(tomli_w.dumps(doc))
    return Path(path)
