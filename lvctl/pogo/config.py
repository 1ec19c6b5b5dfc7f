"""Reading and validating feed-system files (TOML).

Layout (see ``lvctl/pogo/data/h1_feed.toml``)::

    [engine]            thrust_coefficient, throat_area_m2, c_star_m_s, combustion_lag_s
    [[lines]]           name, density_kg_m3, tank_height_m, transit_time_s, inertance_kg_m4,
                        area_m2, bubble_freq_hz, pump_gain, discharge_inertance_kg_m4,
                        discharge_resistance_Pa_s_m3, combustion_gain_Pa_s_m3 (optional),
                        tank_station_m, pump_station_m (optional, both or neither)
      [lines.accumulator]      inertance_kg_m4, resistance_Pa_s_m3, stiffness_Pa_m3
      [lines.bubble_schedule]  t_s = [...], bubble_freq_hz = [...]
      [lines.tank_height_schedule]  t_s = [...], tank_height_m = [...]
    [[modes]]           name, t_s, freq_hz, damping, generalized_mass_kg, shape_engine,
                        lines (optional), observed_pogo_s (optional)
      [modes.shape_tank]  <line> = [...]       (one array per line, same length as t_s)
      [modes.shape_pump]  <line> = [...]
    [vehicle_modes]     (optional, instead of [[modes]]: the vehicle's axial modes)
                        n_modes, lines, t_s, damping, names, n_elements (all optional)
      [vehicle_modes.observed_pogo_s]  <mode name> = [t_start_s, t_end_s]

Without ``[[modes]]`` the modes come from the vehicle's beam model
(:func:`lvctl.pogo.vehicle_modes.feed_with_vehicle_modes`), read at each line's
``tank_station_m`` and ``pump_station_m``.

Every problem is reported with the file, the field path (``lines[0].transit_time_s``)
and the value; all problems of a file are collected in one :class:`FeedError`.

References
----------
.. [1] Mori, H., Control Engineering Practice 7 (1999), section 6 (the quantities).
"""

from __future__ import annotations

import math
import os
from typing import Any

import numpy as np

from lvctl.core.toml import read_toml
from lvctl.errors import InputError
from lvctl.pogo.model import (
    Accumulator,
    AxialMode,
    Engine,
    FeedLine,
    FeedSystem,
    VehicleModeSpec,
)

__all__ = ["FeedError", "load_feed", "parse_feed"]

# field: (kind, constraint, required)   kind: "num" | "str" | "arr"; constraint: ">0", ">=0", ""
_ENGINE = {
    "thrust_coefficient": ("num", ">0", True),
    "throat_area_m2": ("num", ">0", True),
    "c_star_m_s": ("num", ">0", True),
    "combustion_lag_s": ("num", ">=0", False),
}
_LINE = {
    "name": ("str", "", True),
    "density_kg_m3": ("num", ">0", True),
    "tank_height_m": ("num", ">=0", True),
    "transit_time_s": ("num", ">=0", True),
    "inertance_kg_m4": ("num", ">0", True),
    "area_m2": ("num", ">0", True),
    "bubble_freq_hz": ("num", ">0", True),
    "pump_gain": ("num", ">=0", True),
    "discharge_inertance_kg_m4": ("num", ">=0", False),
    "discharge_resistance_Pa_s_m3": ("num", ">=0", False),
    "combustion_gain_Pa_s_m3": ("num", ">0", False),
    "accumulator": ("table", "", False),
    "bubble_schedule": ("table", "", False),
    "tank_height_schedule": ("table", "", False),
    "tank_station_m": ("num", "", False),
    "pump_station_m": ("num", "", False),
}
_ACC = {
    "inertance_kg_m4": ("num", ">=0", True),
    "resistance_Pa_s_m3": ("num", ">=0", True),
    "stiffness_Pa_m3": ("num", ">0", True),
}
_SCHED = {"t_s": ("arr", "", True), "bubble_freq_hz": ("arr", ">0", True)}
_HSCHED = {"t_s": ("arr", "", True), "tank_height_m": ("arr", ">=0", True)}
_VMODES = {
    "n_modes": ("int", ">0", False),
    "lines": ("strs", "", False),
    "t_s": ("arr", ">=0", False),
    "damping": ("num", "[0,1)", False),
    "names": ("strs", "", False),
    "observed_pogo_s": ("table", "", False),
    "n_elements": ("int", ">0", False),
}
_MODE = {
    "name": ("str", "", True),
    "t_s": ("arr", "", True),
    "freq_hz": ("arr", ">0", True),
    "damping": ("arr", "[0,1)", True),
    "generalized_mass_kg": ("arr", ">0", True),
    "shape_engine": ("arr", "", True),
    "shape_tank": ("table", "", True),
    "shape_pump": ("table", "", True),
    "lines": ("strs", "", False),
    "observed_pogo_s": ("arr", ">=0", False),
}
_TOP = {"engine", "lines", "modes", "title", "source", "vehicle_modes"}


class FeedError(InputError):
    """A feed-system file is malformed; ``problems`` lists every problem found.

    Parameters
    ----------
    problems : list of str
        ``field.path: message (got value)``.
    path : str
        The file.
    """

    def __init__(self, problems: list[str], path: str = ""):
        self.problems = list(problems)
        self.path = path
        where = f"{path}: " if path else ""
        super().__init__("\n".join(where + p for p in self.problems))


def _has_none(d: dict) -> bool:
    return any(v is None for v in d.values())


def _fmt(v: object) -> str:
    t = repr(v)
    return t if len(t) <= 60 else t[:57] + "..."


class _Checker:
    def __init__(self) -> None:
        self.problems: list[str] = []

    def add(self, path: str, msg: str, value: object = None, *, show: bool = True) -> None:
        self.problems.append(f"{path}: {msg}" + (f" (got {_fmt(value)})" if show else ""))

    def _num(self, v: Any, path: str, cons: str) -> float | None:
        if isinstance(v, bool) or not isinstance(v, int | float):
            self.add(path, f"expected a number, found {type(v).__name__}", v)
            return None
        x = float(v)
        if not math.isfinite(x):
            self.add(path, "must be finite", v)
            return None
        if cons == ">0" and not x > 0:
            self.add(path, "must be positive", v)
            return None
        if cons == ">=0" and x < 0:
            self.add(path, "must not be negative", v)
            return None
        if cons == "[0,1)" and not 0 <= x < 1:  # a mode's damping ratio
            self.add(path, "must lie in [0, 1): a damping ratio of 1 or more is critically "
                     "damped or over-damped, no vibration mode", v)
            return None
        return x

    def table(self, data: Any, spec: dict, path: str) -> dict | None:
        if not isinstance(data, dict):
            self.add(path, "expected a table", data)
            return None
        out: dict[str, Any] = {}
        for k in data:
            if k not in spec:
                self.add(f"{path}.{k}", f"unknown key (known: {', '.join(sorted(spec))})",
                         show=False)
        for k, (kind, cons, req) in spec.items():
            fp = f"{path}.{k}"
            if k not in data:
                if req:
                    self.add(fp, "missing required field", show=False)
                continue
            v = data[k]
            if kind == "num":
                out[k] = self._num(v, fp, cons)
            elif kind == "int":
                if isinstance(v, bool) or not isinstance(v, int) or (cons == ">0" and v < 1):
                    self.add(fp, "expected a positive integer", v)
                    out[k] = None
                else:
                    out[k] = v
            elif kind == "str":
                if not isinstance(v, str) or not v:
                    self.add(fp, "expected a non-empty string", v)
                else:
                    out[k] = v
            elif kind == "strs":
                if not isinstance(v, list) or not all(isinstance(x, str) for x in v):
                    self.add(fp, "expected an array of strings", v)
                else:
                    out[k] = tuple(v)
            elif kind == "arr":
                out[k] = self.array(v, fp, cons)
            else:
                out[k] = v
        return out

    def array(self, v: Any, path: str, cons: str) -> np.ndarray | None:
        if not isinstance(v, list) or not v:
            self.add(path, "expected a non-empty array of numbers", v)
            return None
        vals = [self._num(x, f"{path}[{i}]", cons) for i, x in enumerate(v)]
        if any(x is None for x in vals):
            return None
        return np.array(vals, dtype=float)

    def increasing(self, a: np.ndarray | None, path: str) -> None:
        if a is not None:
            bad = np.flatnonzero(np.diff(a) <= 0)
            if bad.size:
                self.add(f"{path}[{bad[0] + 1}]", "must increase strictly", float(a[bad[0] + 1]))

    def same_length(self, a: np.ndarray | None, n: int, path: str) -> None:
        if a is not None and a.size != n:
            self.add(path, f"has {a.size} values, t_s has {n}", show=False)


def parse_feed(data: dict, *, path: str = "") -> FeedSystem:
    """Build a :class:`FeedSystem` from TOML data, collecting every problem.

    Parameters
    ----------
    data : dict
        Parsed TOML.
    path : str
        File name for messages.

    Returns
    -------
    FeedSystem
        The validated description.

    Raises
    ------
    FeedError
        With every problem (field path and value).
    """
    ck = _Checker()
    for k in data:
        if k not in _TOP:
            ck.add(k, f"unknown key (known: {', '.join(sorted(_TOP))})", show=False)
    eng = ck.table(data.get("engine"), _ENGINE, "engine") if "engine" in data else None
    if "engine" not in data:
        ck.add("engine", "missing required table", show=False)
    lines_raw = data.get("lines")
    if not isinstance(lines_raw, list) or not lines_raw:
        ck.add("lines", "expected at least one [[lines]] table", lines_raw)
        lines_raw = []
    lines, sched, hsched = [], {}, {}
    for j, raw in enumerate(lines_raw):
        lp = f"lines[{j}]"
        t = ck.table(raw, _LINE, lp)
        if t is None:
            continue
        acc = None
        if "accumulator" in t:
            a = ck.table(t.pop("accumulator"), _ACC, f"{lp}.accumulator")
            if a is not None and not _has_none(a):
                acc = Accumulator(**a)
        if "bubble_schedule" in t:
            b = ck.table(t.pop("bubble_schedule"), _SCHED, f"{lp}.bubble_schedule")
            if b is not None and not _has_none(b):
                ck.increasing(b["t_s"], f"{lp}.bubble_schedule.t_s")
                ck.same_length(b["bubble_freq_hz"], b["t_s"].size,
                               f"{lp}.bubble_schedule.bubble_freq_hz")
                if "name" in t:
                    sched[t["name"]] = (b["t_s"], b["bubble_freq_hz"])
        if "tank_height_schedule" in t:
            sp = f"{lp}.tank_height_schedule"
            b = ck.table(t.pop("tank_height_schedule"), _HSCHED, sp)
            if b is not None and not _has_none(b):
                ck.increasing(b["t_s"], f"{sp}.t_s")
                ck.same_length(b["tank_height_m"], b["t_s"].size, f"{sp}.tank_height_m")
                if "name" in t:
                    hsched[t["name"]] = (b["t_s"], b["tank_height_m"])
        if ("tank_station_m" in t) != ("pump_station_m" in t):
            have, miss = (("tank_station_m", "pump_station_m") if "tank_station_m" in t
                          else ("pump_station_m", "tank_station_m"))
            ck.add(f"{lp}.{miss}", f"missing (give both stations or neither; {have} is given)",
                   show=False)
        if _has_none(t) or not all(k in t for k, s in _LINE.items() if s[2]):
            continue
        if any(ln.name == t["name"] for ln in lines):
            ck.add(f"{lp}.name", "duplicate line name", t["name"])
            continue
        lines.append(FeedLine(**t, accumulator=acc))
    names = {ln.name for ln in lines}
    # names of lines that failed validation still count (no cascade of "no such line")
    declared = {r.get("name") for r in lines_raw if isinstance(r, dict)
                and isinstance(r.get("name"), str)}
    modes = []
    modes_raw = data.get("modes", [])
    if not isinstance(modes_raw, list):
        ck.add("modes", "expected [[modes]] tables", modes_raw)
        modes_raw = []
    for i, raw in enumerate(modes_raw):
        mp = f"modes[{i}]"
        t = ck.table(raw, _MODE, mp)
        if t is None or _has_none(t) or not all(k in t for k, s in _MODE.items() if s[2]):
            continue
        ck.increasing(t["t_s"], f"{mp}.t_s")
        n = t["t_s"].size
        for k in ("freq_hz", "damping", "generalized_mass_kg", "shape_engine"):
            ck.same_length(t[k], n, f"{mp}.{k}")
        shapes = {}
        for key in ("shape_tank", "shape_pump"):
            sp = f"{mp}.{key}"
            tab = t[key]
            if not isinstance(tab, dict):
                ck.add(sp, "expected a table of arrays by line name", tab)
                continue
            shapes[key] = {}
            for ln_name, arr in tab.items():
                if ln_name not in declared:
                    ck.add(f"{sp}.{ln_name}", f"no such line (lines: {sorted(declared)})",
                           show=False)
                    continue
                a = ck.array(arr, f"{sp}.{ln_name}", "")
                ck.same_length(a, n, f"{sp}.{ln_name}")
                shapes[key][ln_name] = a
        active = t.get("lines", ())
        for ln_name in active:
            if ln_name not in declared:
                ck.add(f"{mp}.lines", f"no such line {ln_name!r}", list(active))
        for ln_name in (active or tuple(names)):
            for key in ("shape_tank", "shape_pump"):
                if key in shapes and ln_name in names and ln_name not in shapes[key]:
                    ck.add(f"{mp}.{key}.{ln_name}", "missing (the mode's loop uses this line)",
                           show=False)
        obs = t.get("observed_pogo_s")
        if obs is not None and obs.size != 2:
            ck.add(f"{mp}.observed_pogo_s", "expected [t_start_s, t_end_s]", list(obs))
            obs = None
        if len(shapes) == 2:
            modes.append(AxialMode(
                name=t["name"], t_s=t["t_s"], freq_hz=t["freq_hz"], damping=t["damping"],
                generalized_mass_kg=t["generalized_mass_kg"], shape_engine=t["shape_engine"],
                shape_tank=shapes["shape_tank"], shape_pump=shapes["shape_pump"],
                lines=tuple(active),
                observed_pogo_s=None if obs is None else (float(obs[0]), float(obs[1])),
            ))
    vspec = None
    if "vehicle_modes" in data:
        if modes_raw:
            ck.add("vehicle_modes", "give either [[modes]] (modal data in the file) or "
                   "[vehicle_modes] (modes from the vehicle), not both", show=False)
        vspec = _vehicle_modes(ck, data["vehicle_modes"], lines_raw, declared)
    elif not modes_raw:
        vspec = VehicleModeSpec()
    if ck.problems:
        raise FeedError(ck.problems, path)
    if eng is None or _has_none(eng):
        raise FeedError(["engine: invalid"], path)
    return FeedSystem(lines=tuple(lines), engine=Engine(**eng), modes=tuple(modes),
                      bubble_schedule=sched, source=path, tank_height_schedule=hsched,
                      vehicle_modes=vspec)


def _vehicle_modes(
    ck: _Checker, raw: Any, lines_raw: list, declared: set
) -> VehicleModeSpec | None:
    """Validate ``[vehicle_modes]`` (the lines it names must carry both stations)."""
    t = ck.table(raw, _VMODES, "vehicle_modes")
    if t is None:
        return None
    n = t.get("n_modes", 1)
    if isinstance(n, int) and n > 50:
        ck.add("vehicle_modes.n_modes", "more than 50 axial modes (a feed analysis uses the "
               "first few)", n)
        n = 1
    for ln_name in t.get("lines", ()):
        if ln_name not in declared:
            ck.add("vehicle_modes.lines", f"no such line {ln_name!r}", list(t["lines"]))
            continue
        j = next(i for i, r in enumerate(lines_raw)
                 if isinstance(r, dict) and r.get("name") == ln_name)
        for key in ("tank_station_m", "pump_station_m"):
            if key not in lines_raw[j]:
                ck.add(f"lines[{j}].{key}", "required: vehicle_modes.lines uses this line",
                       show=False)
    if t.get("t_s") is not None:
        ck.increasing(t["t_s"], "vehicle_modes.t_s")
    names = t.get("names", ())
    if names and n is not None and len(names) != n:
        ck.add("vehicle_modes.names", f"has {len(names)} names, n_modes is {n}", list(names))
    if len(set(names)) != len(names):
        ck.add("vehicle_modes.names", "duplicate mode name", list(names))
    spec_names = names or tuple(f"L{i + 1}" for i in range(n or 0))
    obs = {}
    raw_obs = t.get("observed_pogo_s", {})
    if not isinstance(raw_obs, dict):
        ck.add("vehicle_modes.observed_pogo_s", "expected a table of [t_start_s, t_end_s] "
               "by mode name", raw_obs)
        raw_obs = {}
    for k, v in raw_obs.items():
        op = f"vehicle_modes.observed_pogo_s.{k}"
        if k not in spec_names:
            ck.add(op, f"no such mode (modes: {list(spec_names)})", show=False)
            continue
        a = ck.array(v, op, ">=0")
        if a is not None and (a.size != 2 or not a[1] > a[0]):
            ck.add(op, "expected [t_start_s, t_end_s] with t_end_s > t_start_s", list(a))
        elif a is not None:
            obs[k] = (float(a[0]), float(a[1]))
    if _has_none(t):
        return None
    return VehicleModeSpec(n_modes=n, lines=tuple(t.get("lines", ())), t_s=t.get("t_s"),
                           damping=t.get("damping"), names=tuple(names), observed_pogo_s=obs,
                           n_elements=t.get("n_elements"))


def load_feed(path: str | os.PathLike) -> FeedSystem:
    """Read and validate a feed-system TOML file.

    Parameters
    ----------
    path : str or PathLike
        The file.

    Returns
    -------
    FeedSystem
        The description.

    Raises
    ------
    FeedError
        On a missing file, TOML syntax error (with its line) or any invalid field.
    """
    p = os.fspath(path)
    data, problems = read_toml(p, what="feed file")
    if problems:
        raise FeedError(["file not found" if x == "no such file" else x for x in problems], p)
    return parse_feed(data, path=p)
