"""The dispersion file: what each run of a Monte Carlo flight may draw.

:func:`read_dispersions` reads and checks a dispersion file (TOML, ``format =
"lvctl-dispersions"``, ``version = 1``): a distribution ``{ kind = "normal", sigma = s }``
or ``{ kind = "uniform", half_width = h }`` per uncertain quantity (``[factors]`` relative,
``factor = 1 + draw``; ``[offsets]``, ``[sensor_bias]`` in the unit of their names), an
optional truncation ``clip_sigma`` (of the file or of an entry), white sensor noise
``[sensor_noise]`` (1-sigma per control sample) and ``[[failure]]`` cases, at most one a
run. ``lvctl/examples/dispersions.toml`` (:func:`example_dispersions_path`) shows every
key; :func:`lvctl.flight.dispersions.draw_runs` draws the runs of a flight from it.

References
----------
.. [1] Hanson, J. M. and Beard, B. B. (2010), "Applying Monte Carlo Simulation to Launch
   Vehicle Design and Requirements Analysis", NASA/TP-2010-216447, NASA Marshall Space
   Flight Center; J. Spacecraft and Rockets 49(1), 2012, doi:10.2514/1.52910: dispersed
   vehicle, environment and failure cases flown as one Monte Carlo set.
"""

from __future__ import annotations

import difflib
import math
import os
import types
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from scipy import special

from lvctl.core.toml import read_toml
from lvctl.data import bundled_folder
from lvctl.errors import InputError
from lvctl.vehicle._reader import MAX_TEXT_CHARS  # a vehicle file's limit on text

__all__ = ["FORMAT", "VERSION", "FACTORS", "OFFSETS", "SENSORS", "FAILURE_KINDS",
           "Distribution", "Failure", "DispersionSpec", "read_dispersions",
           "example_dispersions_path"]

FORMAT, VERSION = "lvctl-dispersions", 1
#: Relative factors (``[factors]``), in the order of their random streams.
FACTORS = ("mass", "inertia", "thrust", "isp", "cn_alpha", "mode_freq", "mode_damping",
           "mode_slope", "slosh_freq", "slosh_damping", "actuator_bandwidth")
#: Absolute offsets (``[offsets]``); ``*_length_fraction``: of ``geometry.length_m``.
OFFSETS = ("x_cg_m", "x_cp_m", "x_cg_length_fraction", "x_cp_length_fraction",
           "thrust_misalignment_rad", "roll_misalignment_rad")
#: Sensors of ``[sensor_bias]`` and ``[sensor_noise]``, in the rows of ``RunSet.sensor_bias``.
SENSORS = ("theta_gyro_rad", "q_gyro_rad_s", "a_acc_m_s2", "alpha_rad")
FAILURE_KINDS = ("actuator_stuck", "actuator_slow", "engine_out")
#: Largest plausible 1-sigma of each quantity: beyond it a value is a unit slip (degrees
#: for radians, percent for fractions) or describes no vehicle that is flown.
MAX_STD = {**dict.fromkeys(FACTORS, 0.5), "x_cg_length_fraction": 0.05,
           "x_cp_length_fraction": 0.10, "thrust_misalignment_rad": 0.035,
           "roll_misalignment_rad": 0.035,
           "theta_gyro_rad": 0.05, "q_gyro_rad_s": 0.05, "a_acc_m_s2": 2.0, "alpha_rad": 0.1}
#: Largest 1-sigma of the metre offsets, as a fraction of the vehicle's length.
MAX_LENGTH_FRACTION = {"x_cg_m": 0.05, "x_cp_m": 0.10}
_REACH = 10.0  # an untruncated normal factor must stay positive to 10 sigma
_CLIP = (1.0, 10.0, False, False, "a truncation in sigmas, e.g. 3")
_TOP = ("format", "version", "description", "clip_sigma", "factors", "offsets", "sensor_bias",
        "sensor_noise", "failure")
_SLOW = (0.0, 1.0, True, False, "a slower actuator: a factor in (0, 1]")
_RANGES = {"rate_limit_factor": _SLOW, "bandwidth_factor": _SLOW,
           "thrust_loss": (0.0, 1.0, True, True, "the share of the thrust lost, in (0, 1)"),
           "control_loss": (0.0, 1.0, False, False, "the share of the gimballed thrust lost")}
# keys of each failure kind, the required ones first (actuator_slow: one of its two)
_FAILURE_KEYS = {"actuator_stuck": (("t_s",), ()),
                 "actuator_slow": ((), ("rate_limit_factor", "bandwidth_factor")),
                 "engine_out": (("t_s", "thrust_loss", "control_loss"), ("engines",))}


def example_dispersions_path():
    """Path of the bundled example dispersion file ``lvctl/examples/dispersions.toml``.

    Returns
    -------
    pathlib.Path
    """
    return bundled_folder("design") / "dispersions.toml"


@dataclass(frozen=True)
class Distribution:
    """A zero-mean distribution of a dispersed quantity, in the quantity's unit.

    Attributes
    ----------
    kind : {"normal", "uniform"}
    scale : float
        ``sigma`` (normal, 1-sigma) or ``half_width`` (uniform).
    clip_sigma : float or None
        Normal only: truncated at ``+/- clip_sigma * sigma`` (drawn by inverting the
        truncated distribution function: nothing piles up at the bounds).
    """

    kind: str
    scale: float
    clip_sigma: float | None = None

    @property
    def std(self) -> float:
        """Standard deviation before truncation (``sigma``, ``half_width / sqrt(3)``)."""
        return self.scale if self.kind == "normal" else self.scale / math.sqrt(3.0)

    @property
    def bound(self) -> float:
        """Largest magnitude a draw can take (inf: an untruncated normal)."""
        if self.kind == "uniform":
            return self.scale
        return math.inf if self.clip_sigma is None else self.clip_sigma * self.scale

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` draws from ``rng`` (the first ``k`` do not depend on ``n``)."""
        if self.kind == "uniform":
            return self.scale * (2.0 * rng.random(n) - 1.0)
        if self.clip_sigma is None:
            return self.scale * rng.standard_normal(n)
        lo = special.ndtr(-self.clip_sigma)
        z = special.ndtri(lo + rng.random(n) * (1.0 - 2.0 * lo))
        return self.scale * np.clip(z, -self.clip_sigma, self.clip_sigma)


@dataclass(frozen=True)
class Failure:
    """One ``[[failure]]`` case (``index``: its position in the file; code ``index + 1``).

    ``actuator_stuck``: the gimbal stops at ``t_s``. ``actuator_slow``: ``rate_limit_factor``
    and ``bandwidth_factor`` on the actuator over the whole flight. ``engine_out``: from
    ``t_s`` the thrust and the gimballed thrust drop by ``thrust_loss`` and ``control_loss``
    (``engines``: the stage's engine count, for a stage that gimbals all its thrust).
    ``probability``: the chance a dispersed run gets it (1: ``runs = "all"``); ``t_s``:
    ``(earliest, latest)``, drawn uniformly.
    """

    kind: str
    probability: float
    t_s: tuple[float, float] | None = None
    thrust_loss: float = 0.0
    control_loss: float = 0.0
    engines: int | None = None
    rate_limit_factor: float = 1.0
    bandwidth_factor: float = 1.0
    name: str = ""
    index: int = 0

    @property
    def label(self) -> str:
        """A one-line description."""
        t = self.t_s
        bits = [] if t is None else [f"t {t[0]:g} s" if t[0] == t[1] else f"t {t[0]:g}-{t[1]:g} s"]
        if self.kind == "engine_out":
            bits.append(f"thrust -{100 * self.thrust_loss:g} %, control "
                        f"-{100 * self.control_loss:g} %")
        elif self.kind == "actuator_slow":
            bits.append(f"rate limit x{self.rate_limit_factor:g}, bandwidth "
                        f"x{self.bandwidth_factor:g}")
        bits.append("all runs" if self.probability == 1.0 else f"p {self.probability:g}")
        return f"{self.name or self.kind} ({', '.join(bits)})"


@dataclass(frozen=True, eq=False)
class DispersionSpec:
    """A checked dispersion file (:func:`read_dispersions`).

    Attributes
    ----------
    factors, offsets, sensor_bias : Mapping of str to Distribution
        By the names of :data:`FACTORS`, :data:`OFFSETS`, :data:`SENSORS` (read-only).
    sensor_noise : Mapping of str to float
        White-noise standard deviations per control sample (:data:`SENSORS`).
    failures : tuple of Failure
    clip_sigma : float or None
        The file's truncation of normal draws (an entry's own ``clip_sigma`` wins).
    description, path : str
    """

    factors: Mapping = field(default_factory=dict)
    offsets: Mapping = field(default_factory=dict)
    sensor_bias: Mapping = field(default_factory=dict)
    sensor_noise: Mapping = field(default_factory=dict)
    failures: tuple = ()
    clip_sigma: float | None = None
    description: str = ""
    path: str = "<dispersions>"

    def __post_init__(self):
        for name in ("factors", "offsets", "sensor_bias", "sensor_noise"):
            object.__setattr__(self, name, types.MappingProxyType(dict(getattr(self, name))))
        object.__setattr__(self, "failures", tuple(self.failures))

    def failure_legend(self) -> str:
        """The failure codes of the draws, e.g. ``"0 none; 1 engine_out (t 60 s, ...)"``."""
        return "; ".join(["0 none"] + [f"{f.index + 1} {f.label}" for f in self.failures])


class _Problems(list):
    def add(self, where: str, value, what: str) -> None:
        text = repr(value)
        self.append(f"{where} = {text if len(text) <= 60 else text[:57] + '...'}: {what}")

    def raise_any(self, source: str) -> None:
        if self:
            raise InputError("\n".join(f"{source}: {p}" for p in self))


def _unknown(table: Mapping, known, prefix: str, problems: _Problems) -> None:
    for key in (k for k in table if k not in known):
        near = difflib.get_close_matches(str(key), list(known), n=1)
        hint = f" (did you mean {near[0]!r}?)" if near else ""
        problems.add(f"{prefix}{key}", table[key], f"unknown key{hint}; known: {', '.join(known)}")


def _number(v, where: str, problems: _Problems, lo=None, hi=None, lo_open=False,
            hi_open=False, what="") -> float | None:
    """A finite number in the range, or None with a problem recorded."""
    what = f" ({what})" if what else ""
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
        problems.add(where, v, f"must be a finite number{what}")
    elif lo is not None and (v < lo or (lo_open and v == lo)):
        problems.add(where, v, f"must be {'>' if lo_open else '>='} {lo:g}{what}")
    elif hi is not None and (v > hi or (hi_open and v == hi)):
        problems.add(where, v, f"must be {'<' if hi_open else '<='} {hi:g}{what}")
    else:
        return float(v)
    return None


def _hint(name: str) -> str:
    if name.endswith(("_rad", "_rad_s")):
        return "radians: degrees given?"
    return "a fraction: 0.01 for 1 %" if name in FACTORS or "fraction" in name else "SI units"


def _reaches_zero(d: Distribution) -> str:
    """Why the factor ``1 + draw`` could be <= 0 ('' when it cannot)."""
    reach = d.bound if math.isfinite(d.bound) else _REACH * d.scale
    if reach < 1.0:
        return ""
    if d.kind == "uniform":
        return f"the factor 1 + draw reaches {1 - reach:.3g}: half_width must be below 1"
    if d.clip_sigma is None:
        return (f"without truncation the factor 1 + draw is <= 0 with probability "
                f"{float(special.ndtr(-1.0 / d.scale)):.2g} a run: give clip_sigma below "
                f"{1.0 / d.scale:.3g}")
    return (f"the factor 1 + draw reaches {1 - reach:.3g} at clip_sigma = {d.clip_sigma:g}: "
            "clip_sigma x sigma must be below 1")


def _section(data, name: str, names, problems: _Problems) -> Mapping:
    sec = data.get(name, {})
    if not isinstance(sec, Mapping):
        problems.add(name, sec, f"must be a table ([{name}])")
        return {}
    _unknown(sec, names, f"{name}.", problems)
    return sec


def _distributions(data, section: str, names, problems: _Problems, clip) -> dict:
    sec, out = _section(data, section, names, problems), {}
    for name in (k for k in names if k in sec):
        v, where, n0 = sec[name], f"{section}.{name}", len(problems)
        kind = v.get("kind") if isinstance(v, Mapping) else None
        if kind not in ("normal", "uniform"):
            problems.add(f"{where}.kind" if isinstance(v, Mapping) else where,
                         kind if isinstance(v, Mapping) else v,
                         'need a table { kind = "normal", sigma = ... } or '
                         '{ kind = "uniform", half_width = ... }')
            continue
        key = "sigma" if kind == "normal" else "half_width"
        _unknown(v, ("kind", key, "clip_sigma")[:3 if kind == "normal" else 2], f"{where}.",
                 problems)
        scale = _number(v.get(key), f"{where}.{key}", problems, lo=0.0,
                        what=f"the {kind} distribution's {key}")
        c = _number(v["clip_sigma"], f"{where}.clip_sigma", problems, *_CLIP) \
            if "clip_sigma" in v else clip
        if len(problems) > n0:
            continue
        d = Distribution(kind, scale, c if kind == "normal" else None)
        if d.std > MAX_STD.get(name, math.inf):
            problems.add(f"{where}.{key}", scale, f"a 1-sigma above {MAX_STD[name]:g} is not "
                                                  f"plausible ({_hint(name)})")
        elif section == "factors" and _reaches_zero(d):
            problems.add(f"{where}.{key}", scale, _reaches_zero(d))
        else:
            out[name] = d
    return out


def _failure(v, i: int, problems: _Problems) -> Failure | None:
    where, n0, kw = f"failure[{i}]", len(problems), {}
    if not isinstance(v, Mapping) or v.get("kind") not in FAILURE_KINDS:
        problems.add(f"{where}.kind", v.get("kind") if isinstance(v, Mapping) else v,
                     f"need a [[failure]] table of kind {', '.join(FAILURE_KINDS)}")
        return None
    kind = v["kind"]
    required, optional = _FAILURE_KEYS[kind]
    _unknown(v, ("kind", "name", "probability", "runs", *required, *optional), f"{where}.",
             problems)
    name = v.get("name", "")
    if not isinstance(name, str) or len(name) > 80 or "\n" in name:
        problems.add(f"{where}.name", name, "must be a one-line text of at most 80 characters")
    w = f"{where} ({kind})"
    if ("probability" in v) == ("runs" in v):
        problems.append(f'{w}: give one of probability (a fraction of the runs) and runs = "all"')
    elif "runs" in v:
        kw["probability"] = 1.0
        if v["runs"] != "all":
            problems.add(f"{where}.runs", v["runs"], 'must be "all" (else give probability)')
    else:
        kw["probability"] = _number(v["probability"], f"{where}.probability", problems, 0.0,
                                    1.0, True, False, "a fraction of the runs")
    for key in (k for k in required if k not in v):
        problems.append(f"{w}: needs {key}")
    if kind == "actuator_slow" and not set(optional) & set(v):
        problems.append(f"{w}: give rate_limit_factor and/or bandwidth_factor (in (0, 1])")
    for key in (k for k in (*required, *optional) if k in v):
        x, at = v[key], f"{where}.{key}"
        if key == "engines":
            if isinstance(x, bool) or not isinstance(x, int) or not 2 <= x <= 100:
                problems.add(at, x, "must be the stage's number of engines, 2 to 100 (a "
                                    "single engine cannot fly an engine out)")
            kw[key] = x
        elif key == "t_s":
            pair = x if isinstance(x, list) and len(x) == 2 else [x, x]
            t = [_number(y, at, problems, 0.0, what="a flight time in s, or a window "
                                                    "[earliest, latest]") for y in pair]
            if None not in t and t[1] < t[0]:
                problems.add(at, x, "the window must not end before it starts")
            kw[key] = tuple(t)
        else:
            kw[key] = _number(x, at, problems, *_RANGES[key])
    return Failure(kind=kind, name=name, index=i, **kw) if len(problems) == n0 else None


def _spec(data, source: str) -> DispersionSpec:
    """Check a parsed dispersion file (every problem at once, naming the file)."""
    if not isinstance(data, Mapping):
        raise InputError(f"{source}: not a table of keys")
    problems = _Problems()
    if data.get("format") != FORMAT:
        problems.add("format", data.get("format"), f"expected {FORMAT!r}")
    if isinstance(data.get("version"), bool) or data.get("version") != VERSION:
        problems.add("version", data.get("version"), f"expected {VERSION}")
    _unknown(data, _TOP, "", problems)
    desc = data.get("description", "")
    if not isinstance(desc, str):
        problems.add("description", desc, "must be text")
    elif len(desc) > MAX_TEXT_CHARS:
        problems.add("description", desc, f"{len(desc)} characters: at most "
                                          f"{MAX_TEXT_CHARS} (as a vehicle file's text)")
    clip = _number(data["clip_sigma"], "clip_sigma", problems, *_CLIP) \
        if "clip_sigma" in data else None
    factors = _distributions(data, "factors", FACTORS, problems, clip)
    offsets = _distributions(data, "offsets", OFFSETS, problems, clip)
    for q in ("x_cg", "x_cp"):
        if f"{q}_m" in offsets and f"{q}_length_fraction" in offsets:
            problems.append(f"offsets: give {q}_m or {q}_length_fraction, not both")
    bias = _distributions(data, "sensor_bias", SENSORS, problems, clip)
    sec = _section(data, "sensor_noise", SENSORS, problems)
    noise = {k: _number(sec[k], f"sensor_noise.{k}", problems, 0.0, MAX_STD[k],
                        what=f"a 1-sigma per sample, {_hint(k)}") for k in SENSORS if k in sec}
    raw, failures = data.get("failure", []), []
    if not isinstance(raw, list) or len(raw) > 100:
        problems.add("failure", raw, "must be an array of at most 100 tables ([[failure]])")
    else:
        failures = [f for i, v in enumerate(raw) if (f := _failure(v, i, problems)) is not None]
        total = sum(f.probability for f in failures)
        if total > 1.0 + 1e-12:
            problems.add("failure[*].probability", round(total, 12), "the probabilities add "
                         "up to more than 1 (a run flies at most one failure)")
    problems.raise_any(str(source))
    return DispersionSpec(factors=factors, offsets=offsets, sensor_bias=bias,
                          sensor_noise=noise, failures=tuple(failures), clip_sigma=clip,
                          description=desc, path=str(source))


def read_dispersions(path: str | os.PathLike) -> DispersionSpec:
    """Read and check a dispersion file (``format = "lvctl-dispersions"``).

    Parameters
    ----------
    path : path-like
        The TOML file (see the module docstring and :func:`example_dispersions_path`).

    Returns
    -------
    DispersionSpec

    Raises
    ------
    lvctl.InputError
        Every problem, one a line, naming the file, the field and the value: unreadable
        TOML, a wrong format or version, an unknown key, a value that is not a finite
        number, a negative or implausibly large sigma, a factor that could reach zero, a
        bad failure case, failure probabilities adding up to more than 1.

    References
    ----------
    Hanson and Beard (2010), NASA/TP-2010-216447: the dispersions of the vehicle and its
    environment as distributions, failures as cases of the same Monte Carlo set.
    """
    data, problems = read_toml(path, what="dispersion file")
    if problems:
        raise InputError("\n".join(f"{path}: {p}" for p in problems))
    return _spec(data, str(path))
