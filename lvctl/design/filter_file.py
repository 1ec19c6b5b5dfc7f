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
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import control
import numpy as np

from lvctl.errors import InputError
from lvctl.filters import prototypes as _p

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
                        isinstance(x, (int, float)) and math.isfinite(x) for x in c)):
                    raise InputError(f"{where}.{nm} = {c!r}: need a list of finite numbers")
            if den[0] == 0 or len(num) > len(den):
                raise InputError(f"{where}: den = {den!r} must have a non-zero leading "
                                 f"coefficient and num = {num!r} no higher degree")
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


_LAWS = ("attitude", "drift-minimum", "load-relief")


@dataclass(frozen=True)
class ScheduleTargets:
    """Gain-schedule targets a filter was designed with (the ``[schedule]`` table).

    Attributes
    ----------
    law : {"attitude", "drift-minimum", "load-relief"}
    t_s, omega_c_rad_s, zeta_c : tuple of float
        Target table, linear between the times and constant outside.
    guidance_omega_rad_s : float or None
        Bandwidth of the drift guidance designed with this schedule (the outer loop
        must stay well inside the attitude loop); ``None``: the sign-off default.
    where : str
        Source, for messages.
    """

    law: str
    t_s: tuple
    omega_c_rad_s: tuple
    zeta_c: tuple
    guidance_omega_rad_s: float | None = None
    where: str = "schedule"

    def __post_init__(self):
        if self.law not in _LAWS:
            raise InputError(f"{self.where}.law = {self.law!r}: not one of {list(_LAWS)}")
        n = len(self.t_s)
        for k in ("t_s", "omega_c_rad_s", "zeta_c"):
            v = getattr(self, k)
            if (not isinstance(v, (list, tuple)) or len(v) != n or n == 0 or not all(
                    isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
                    for x in v)):
                raise InputError(f"{self.where}.{k} = {v!r}: need {max(n, 1)} finite numbers "
                                 "(as many as t_s)")
        t = np.asarray(self.t_s, dtype=float)
        if np.any(np.diff(t) <= 0):
            raise InputError(f"{self.where}.t_s = {list(self.t_s)!r} must increase")
        if min(self.omega_c_rad_s) <= 0:
            raise InputError(f"{self.where}.omega_c_rad_s = {list(self.omega_c_rad_s)!r} must be "
                             "> 0")
        if not all(0 < z < 1 for z in self.zeta_c):
            raise InputError(f"{self.where}.zeta_c = {list(self.zeta_c)!r} must lie in (0, 1)")
        g = self.guidance_omega_rad_s
        if g is not None and (isinstance(g, bool) or not isinstance(g, (int, float))
                              or not math.isfinite(g) or g <= 0):
            raise InputError(f"{self.where}.guidance_omega_rad_s = {g!r} must be a finite "
                             "number > 0")

    def omega_rule(self):
        """``omega_c(t)`` for :func:`lvctl.autopilot.design_schedule`."""
        from lvctl.autopilot import target_table

        return target_table(self.t_s, self.omega_c_rad_s, name=f"{self.where}.omega_c_rad_s")

    def zeta_rule(self):
        """``zeta_c(t)`` for :func:`lvctl.autopilot.design_schedule`."""
        from lvctl.autopilot import target_table

        return target_table(self.t_s, self.zeta_c, name=f"{self.where}.zeta_c")

    def design(self, vehicle, t_s, *, trajectory=None,
               accelerometer_station_m: float | None = None):
        """The gain schedule these targets give on ``vehicle`` at slices ``t_s``.

        The slice designs are kept unfitted: the targets were searched for them
        (a smoothing fit would move the achieved ``omega_c``).

        Parameters
        ----------
        vehicle : lvctl.Vehicle
        t_s : array_like
            Slice times.
        trajectory : optional
            As for :func:`lvctl.autopilot.rigid_coefficients` (default: nominal).
        accelerometer_station_m : float, optional
            Default: the vehicle's (unused by the attitude law).

        Returns
        -------
        lvctl.autopilot.GainSchedule
        """
        from lvctl.autopilot import design_schedule, rigid_coefficients

        station = None if self.law == "attitude" else (
            vehicle.sensors.accelerometer_m if accelerometer_station_m is None
            else accelerometer_station_m)
        return design_schedule(rigid_coefficients(vehicle, trajectory, t_s),
                               omega_c=self.omega_rule(), zeta_c=self.zeta_rule(),
                               law=self.law, accelerometer_station_m=station, fit=None)

    def to_dict(self) -> dict:
        """The TOML table."""
        d = {"law": self.law, "t_s": [float(x) for x in self.t_s],
             "omega_c_rad_s": [float(x) for x in self.omega_c_rad_s],
             "zeta_c": [float(x) for x in self.zeta_c]}
        if self.guidance_omega_rad_s is not None:
            d["guidance_omega_rad_s"] = float(self.guidance_omega_rad_s)
        return d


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
        from lvctl.models.blend import with_rate_blend

        return with_rate_blend(vehicle, self.rate_blend)

    def forward_filter(self) -> control.TransferFunction | None:
        """Continuous forward filter (None when it has no section)."""
        return _cascade(self.forward, f"{self.path or '<filter>'}: forward")

    def channel_filters(self) -> dict:
        """Continuous channel filters ``{measurement: TransferFunction}``."""
        return {m: _cascade(s, f"{self.path or '<filter>'}: channels.{m}")
                for m, s in self.channels.items() if s}

    def filter_set(self):
        """The filters as a :class:`lvctl.signoff.vehicle_loops.FilterSet` (continuous)."""
        from lvctl.signoff.vehicle_loops import FilterSet

        ch = self.channel_filters()
        unknown = sorted(set(ch) - {"theta_gyro", "q_gyro", "a_acc", "alpha"})
        if unknown:
            raise InputError(f"{self.path or '<filter>'}: channel filters {unknown} are not "
                             "measurements (theta_gyro, q_gyro, a_acc, alpha)")
        return FilterSet(forward=self.forward_filter(), attitude=ch.get("theta_gyro"),
                         rate=ch.get("q_gyro"), accel=ch.get("a_acc"), alpha=ch.get("alpha"))

    def validate(self) -> FilterFile:
        """Build every section (raises :class:`InputError` naming the field)."""
        self.forward_filter()
        self.channel_filters()
        return self


def _num(d, key, where, *, positive=True):
    v = d.get(key)
    if v is None:
        return None
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or (
            positive and v <= 0):
        raise InputError(f"{where}: {key} = {v!r} must be a finite number > 0")
    return float(v)


def _sections(lst, where):
    if not isinstance(lst, list) or not all(isinstance(x, dict) for x in lst):
        raise InputError(f"{where} must be an array of tables ([[...]]), got {lst!r}")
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
    try:
        data = tomllib.loads(p.read_text())
    except OSError as exc:
        raise InputError(f"{p}: cannot read filter file ({exc.strerror})") from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{p}: not valid TOML ({exc})") from None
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
    from lvctl.vehicle import RateBlend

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

    from lvctl.io import atomic_write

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
