"""Build a vehicle file from components: stages, engines, tanks, masses, shell, outline.

From a :class:`VehicleSpec` (:mod:`lvctl.vehicle.build_parts`) :func:`build_vehicle`
computes what a vehicle file holds and writes it as TOML with a comment beside every
number naming the component input it was computed from:

* mass, centre of mass and pitch inertia versus time as the tanks drain (each stage's
  flow ``n T_vac / (g0 Isp_vac)``, the tank levels falling from their aft ends);
* the beam: ``EI = E pi r^3 t``, ``EA = 2 pi r t E`` of the shell segments and the
  running mass (propellant included) at several times of the first stage's flight;
* the first slosh mode of each tank versus time (Abramson 1966);
* slender-body normal-force slopes of the outline (or a table given).

>>> from lvctl.vehicle.build import build_vehicle            # doctest: +SKIP
>>> built = build_vehicle(spec)                                # doctest: +SKIP
>>> built.write("my_vehicle.toml")                             # doctest: +SKIP

References
----------
.. [1] Abramson, H. N. (ed.), NASA SP-106 (1966), ch. 6: slosh of a cylindrical tank.
.. [2] Munk, M. M. (1924), NACA Report 184: slender-body normal force.
.. [3] Timoshenko, S. P., Gere, J. M., "Theory of elastic stability" (1961): thin
   circular tube, ``I = pi r^3 t``, ``A = 2 pi r t``.
"""

from __future__ import annotations

import dataclasses
import math
import os
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lvctl.core.options import resolve_options
from lvctl.errors import InputError
from lvctl.io.atomic import atomic_write
from lvctl.vehicle import _build_calc as calc
from lvctl.vehicle._reader import to_mapping
from lvctl.vehicle.build_parts import (
    AeroTable,
    Engines,
    MassItem,
    Outline,
    ShellSegment,
    StageSpec,
    Tank,
    VehicleSpec,
    check_spec,
)
from lvctl.vehicle.io import vehicle_from_mapping
from lvctl.vehicle.schema import G0_M_S2, MAX_MODES
from lvctl.vehicle.vehicle import Vehicle

__all__ = ["BuildOptions", "BuiltVehicle", "build_vehicle", "Engines", "StageSpec", "Tank",
           "MassItem", "ShellSegment", "Outline", "AeroTable", "VehicleSpec"]


@dataclass(frozen=True, kw_only=True)
class BuildOptions:
    """How :func:`build_vehicle` tabulates (all keyword, all optional).

    Attributes
    ----------
    table_dt_s : float
        Spacing of the mass and slosh tables (burnout and separation are added).
    beam_nodes : int
        Beam stations, uniform over the body.
    beam_times : int
        Running-mass tables over the first stage's flight (ignition to separation).
    n_modes : int
        Bending modes the file asks lvctl to compute.
    structural_damping : float
        Damping ratio of every bending mode.
    pressure_decay_s : float
        Ambient pressure ratio ``exp(-t / tau)`` of the thrust that drives the slosh
        frequencies (no trajectory exists yet; drag neglected).
    min_fill_m : float
        Smallest liquid depth in the slosh model (an empty tank's frequency is not 0).
    significant_digits : int
        Digits of the numbers written.
    """

    table_dt_s: float = 5.0
    beam_nodes: int = 49
    beam_times: int = 5
    n_modes: int = 3
    structural_damping: float = 0.01
    pressure_decay_s: float = 40.0
    min_fill_m: float = 0.05
    significant_digits: int = 10


#: ``option: (low, high, low included, high included, whole number)`` of BuildOptions:
#: a beam of more nodes or times than these, or tables finer than 10 ms, asks for
#: eigen-solves and tables far beyond any design study (a typing slip, refused first).
_OPTION_BOUNDS = {
    "table_dt_s": (0.01, 1.0e4, True, True, False),
    "beam_nodes": (3, 1000, True, True, True),
    "beam_times": (1, 100, True, True, True),
    "n_modes": (1, MAX_MODES, True, True, True),
    "structural_damping": (0.0, 1.0, True, False, False),
    "pressure_decay_s": (0.0, math.inf, False, False, False),
    "min_fill_m": (0.0, math.inf, False, False, False),
    "significant_digits": (6, 17, True, True, True),
}


def _check_options(opt: BuildOptions) -> None:
    """Raise :class:`InputError` naming every BuildOptions field out of its range."""
    bad = []
    for name, (lo, hi, lo_in, hi_in, whole) in _OPTION_BOUNDS.items():
        v = getattr(opt, name)
        kind_ok = (isinstance(v, int) if whole else isinstance(v, int | float)) \
            and not isinstance(v, bool)
        try:
            ok = kind_ok and math.isfinite(float(v)) and (lo <= v if lo_in else lo < v) \
                and (v <= hi if hi_in else v < hi)
        except OverflowError:
            ok = False
        if not ok:
            rng = f"{'[' if lo_in else '('}{lo:g}, {hi:g}{']' if hi_in else ')'}"
            bad.append(f"BuildOptions.{name} = {v!r}: must be "
                       f"{'a whole number' if whole else 'a number'} in {rng}")
    if bad:
        raise InputError("; ".join(bad))


@dataclass(frozen=True)
class BuiltVehicle:
    """A vehicle built from components.

    Attributes
    ----------
    vehicle : lvctl.Vehicle
        What the file loads as (built by reading ``text``).
    text : str
        The vehicle file, a comment beside every number.
    spec : VehicleSpec
    """

    vehicle: Vehicle
    text: str
    spec: VehicleSpec

    def write(self, path: str | os.PathLike) -> Path:
        """Write the vehicle file atomically; returns its path.

        Parameters
        ----------
        path : path-like
            Where to write.
        """
        path = Path(path)
        with atomic_write(path) as fh:
            fh.write(self.text)
        return path


class _Toml:
    """TOML lines, a comment beside each value."""

    def __init__(self, digits: int) -> None:
        self.lines: list[str] = []
        self.digits = digits

    def num(self, v: float) -> float:
        return float(f"{float(v):.{self.digits}g}")

    def fmt(self, v) -> str:
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, int):
            return str(v)
        if isinstance(v, float | np.floating):
            return repr(self.num(v))
        if isinstance(v, str):
            return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
        return "[" + ", ".join(self.fmt(x) for x in v) + "]"

    def comment(self, text: str) -> None:
        self.lines += [f"# {line}".rstrip() for line in text.strip("\n").splitlines()]

    def table(self, name: str, comment: str = "", array: bool = False) -> None:
        self.lines.append("")
        if comment:
            self.comment(comment)
        self.lines.append(f"[[{name}]]" if array else f"[{name}]")

    def kv(self, key: str, value, comment: str) -> None:
        line = f"{key} = {self.fmt(value)}"
        self.lines.append(f"{line}  # {comment}" if comment else line)

    def given(self, name: str, obj, source: str) -> None:
        """A schema table passed through as given."""
        items = to_mapping(obj).items()
        for k, v in items:
            if not isinstance(v, dict):
                self.kv(k, v, f"given: {source}.{k}")
        for k, v in items:
            if isinstance(v, dict):
                self.table(f"{name}.{k}")
                for k2, v2 in v.items():
                    self.kv(k2, v2, f"given: {source}.{k}.{k2}")


def _header(T: _Toml, spec: VehicleSpec) -> None:
    src = dict(spec.sources)
    T.comment(f"{spec.name}: built by lvctl.vehicle.build from the components below (SI "
              "units; stations from the gimbal plane, forward positive).\nEach number "
              "below says which component input it was computed from.\nComponents (and "
              "where their numbers come from):")
    groups = [("stages", spec.stages), ("tanks", spec.tanks), ("masses", spec.masses),
              ("shell", spec.shell)]
    for name, items in groups:
        for i, c in enumerate(items):
            parts = []
            for f in dataclasses.fields(c):
                v = getattr(c, f.name)
                if dataclasses.is_dataclass(v):
                    T.comment(f"  {name}[{i}].{f.name}: " + ", ".join(
                        f"{g.name}={getattr(v, g.name)!r}" for g in dataclasses.fields(v)
                        if getattr(v, g.name) is not None))
                    for g in dataclasses.fields(v):
                        note = src.get(f"{name}[{i}].{f.name}.{g.name}")
                        if note:
                            T.comment(f"    {f.name}.{g.name}: {note}")
                elif v is not None:
                    parts.append(f"{f.name}={v!r}")
            T.comment(f"  {name}[{i}]: " + ", ".join(parts))
            for key, note in src.items():
                if key.startswith(f"{name}[{i}].") and key.count(".") == 1:
                    T.comment(f"    {key.split('.', 1)[1]}: {note}")
    for key, note in src.items():
        if not key.startswith(("stages[", "tanks[", "masses[", "shell[")):
            T.comment(f"  {key}: {note}")


def _times(a: float, b: float, dt: float) -> list[float]:
    n = max(1, math.ceil((b - a) / dt - 1e-9))
    return [a + (b - a) * k / n for k in range(n + 1)]


def build_vehicle(spec: VehicleSpec, *, options: BuildOptions | None = None,
                  **changes) -> BuiltVehicle:
    """Build a vehicle file from components.

    Parameters
    ----------
    spec : VehicleSpec
        The components.
    options : BuildOptions, optional
        Table spacing, beam nodes and times, slosh settings.
    **changes
        Any :class:`BuildOptions` field by keyword.

    Returns
    -------
    BuiltVehicle
        The vehicle (as the written file loads) and the file text.

    Raises
    ------
    lvctl.errors.VehicleError
        For a component field that describes no vehicle (each problem names the field,
        e.g. ``tanks[0].load_kg``, and its value), or a built file that
        :func:`lvctl.vehicle.load_vehicle` refuses (naming the file's field).
    lvctl.errors.InputError
        For an unknown or bad option.

    References
    ----------
    Abramson (1966), NASA SP-106, ch. 6 (slosh); Munk (1924), NACA Report 184
    (slender-body normal force); Sleeper (1966), appendix B (the tables a vehicle
    file holds).
    """
    opt = resolve_options(BuildOptions, options, changes, where="build_vehicle")
    _check_options(opt)
    check_spec(spec)
    T = _Toml(opt.significant_digits)
    _header(T, spec)
    T.kv("schema_version", 1, "the vehicle-file schema this builder writes")
    T.kv("name", spec.name, "VehicleSpec.name")
    T.kv("description", spec.description or f"{spec.name} (built from components)", "")
    L = float(spec.outline.station_m[-1])
    D = spec.reference_diameter_m or 2 * max(spec.outline.radius_m)
    S = math.pi * D**2 / 4
    T.table("geometry")
    T.kv("length_m", L, "outline.station_m[-1] (the nose tip)")
    T.kv("diameter_m", D, "reference_diameter_m" if spec.reference_diameter_m
         else "outline: twice the largest radius")
    T.kv("reference_area_m2", S, "pi diameter^2 / 4")
    times = calc.stage_times(spec)
    tables = [_stage(T, spec, i, times, opt) for i in range(len(spec.stages))]
    _aero(T, spec, S)
    _beam(T, spec, times, opt)
    for i, k in enumerate(spec.tanks):
        j = [s.name for s in spec.stages].index(k.stage)
        tt, mass = tables[j]
        burn = tt <= times[j].t_burnout_s + 1e-9
        acc = calc.axial_accel(spec, j, tt[burn], mass[burn], opt.pressure_decay_s)
        tab = calc.slosh_table(spec, i, tt[burn], acc, times, opt.min_fill_m)
        T.table("slosh", array=True, comment=(
            f"tanks[{i}] ({k.name}): first lateral mode of a cylinder (Abramson 1966, SP-106 "
            "ch. 6), xi = 1.8412,\nfrom tanks[{i}].radius_m and the liquid depth h = liquid / "
            f"(density pi r^2) (at least {opt.min_fill_m:g} m),\nunder thrust / mass with "
            f"p/p_sl = exp(-t / {opt.pressure_decay_s:g} s) (drag neglected)").replace(
                "{i}", str(i)))
        T.kv("name", k.name, f"tanks[{i}].name")
        T.kv("t_s", tt[burn], f"stages[{j}] burn, every {opt.table_dt_s:g} s")
        T.kv("mass_kg", tab["mass_kg"], "liquid x 2 r tanh(xi h/r) / (xi (xi^2 - 1) h)")
        T.kv("station_m", tab["station_m"], f"tanks[{i}].aft_m + h - (2 r/xi) tanh(xi h/2r)")
        T.kv("freq_hz", tab["freq_hz"], "sqrt((a/r) xi tanh(xi h/r)) / 2 pi" + (
            f", floored at the bulkhead's bowl limit (bulkhead_ratio {k.bulkhead_ratio:g})"
            if k.bulkhead_ratio is not None else ""))
        T.kv("damping", tab["damping"], f"tanks[{i}].slosh_damping")
    T.table("actuator")
    T.given("actuator", spec.actuator, "actuator")
    T.table("sensors")
    T.given("sensors", spec.sensors, "sensors")
    for i, ls in enumerate(spec.load_stations):
        T.table("load_stations", array=True)
        T.given("load_stations", ls, f"load_stations[{i}]")
    if spec.mission is not None:
        T.table("mission")
        T.given("mission", spec.mission, "mission")
    text = "\n".join(T.lines).lstrip("\n") + "\n"
    vehicle = vehicle_from_mapping(tomllib.loads(text), source=f"{spec.name} (built)")
    return BuiltVehicle(vehicle=vehicle, text=text, spec=spec)


def _stage(T: _Toml, spec: VehicleSpec, i: int, times, opt: BuildOptions):
    s, st = spec.stages[i], times[i]
    e = s.engines
    g = e.count if e.gimballed is None else e.gimballed
    w = f"stages[{i}].engines"
    T.table("stages", array=True, comment=f"stages[{i}] ({s.name})")
    T.kv("name", s.name, f"stages[{i}].name")
    T.kv("t_ignition_s", st.t_ignition_s, "the previous stage's separation" if i else
         "lift-off")
    T.kv("t_burnout_s", st.t_burnout_s, f"ignition + usable propellant {st.usable_kg:.7g} kg "
         f"(tanks' load_kg - residual_kg) / flow {st.mass_flow_kg_s:.7g} kg/s")
    if s.coast_s > 0:
        T.kv("t_separation_s", st.t_end_s, f"burnout + stages[{i}].coast_s")
    T.kv("thrust_vac_N", e.count * e.thrust_vac_N, f"{w}.count x thrust_vac_N")
    T.kv("isp_vac_s", e.isp_vac_s, f"{w}.isp_vac_s (flow = thrust_vac_N / (g0 isp_vac_s))")
    if e.thrust_sl_N is not None:
        T.kv("thrust_sl_N", e.count * e.thrust_sl_N, f"{w}.count x thrust_sl_N")
        T.kv("isp_sl_s", e.isp_sl_s, f"{w}.isp_sl_s")
    T.kv("gimballed_fraction", g / e.count, f"{w}.gimballed / count")
    T.kv("gimbal_station_m", e.gimbal_station_m, f"{w}.gimbal_station_m")
    T.kv("engine_mass_kg", g * e.mass_kg, f"{w}.gimballed x mass_kg")
    T.kv("engine_inertia_kg_m2", g * e.mass_kg * (e.radius_of_gyration_m**2 + e.cg_aft_m**2),
         f"{w}: gimballed x mass_kg (radius_of_gyration_m^2 + cg_aft_m^2), about the gimbal")
    T.kv("engine_cg_aft_m", e.cg_aft_m, f"{w}.cg_aft_m")
    tt = _times(st.t_ignition_s, st.t_burnout_s, opt.table_dt_s)
    if st.t_end_s > st.t_burnout_s:
        tt.append(st.t_end_s)
    props = np.array([calc.mass_properties(calc.pieces(spec, t, i, times)) for t in tt])
    names = sorted({p.what for p in calc.pieces(spec, tt[0], i, times)})
    T.table("stages.mass", comment=(
        "sum of the components on board: " + ", ".join(names) + ";\ntanks drain from "
        f"their forward level at {st.mass_flow_kg_s:.7g} kg/s = {w}.count x thrust_vac_N / "
        f"(g0 {G0_M_S2} x isp_vac_s), shared by usable load;\ninertia: each piece m l^2/12 "
        "+ lateral (shell m r^2/2, liquid m r^2/4, engines m k^2) + m (x - x_cg)^2"))
    T.kv("t_s", [float(t) for t in tt], f"every {opt.table_dt_s:g} s, burnout"
         + (", separation" if st.t_end_s > st.t_burnout_s else ""))
    T.kv("mass_kg", props[:, 0], "sum of the pieces' masses")
    T.kv("x_cg_m", props[:, 1], "sum m x_c / sum m")
    T.kv("pitch_inertia_kg_m2", props[:, 2], "about the centre of mass")
    return np.asarray(tt), props[:, 0]


def _aero(T: _Toml, spec: VehicleSpec, S: float) -> None:
    a = spec.aero
    T.table("aero", comment="axial force: aero.ca as given" + (
        "" if a.cn_alpha_per_rad is not None else ";\nnormal force: slender body (Munk "
        "1924) of the outline, the same at every Mach: 2 (S_aft - S_fwd) / S_ref per rad\n"
        "on each segment whose area changes, at l (r_f + 2 r_a) / (3 (r_f + r_a)) aft of "
        "its forward end (a cone: 2/3 from the tip)"))
    T.kv("mach", [float(m) for m in a.mach], "given: aero.mach")
    T.kv("ca", [float(c) for c in a.ca], "given: aero.ca")
    if a.cn_alpha_per_rad is not None or a.x_cp_m is not None:
        T.kv("cn_alpha_per_rad", [float(c) for c in a.cn_alpha_per_rad or ()],
             "given: aero.cn_alpha_per_rad")
        T.kv("x_cp_m", [float(c) for c in a.x_cp_m or ()], "given: aero.x_cp_m")
        return
    terms = sorted(calc.slender_body_aero(spec, S))
    if not terms:
        raise InputError("outline: no segment changes area, so slender-body theory gives no "
                         "normal force; give aero.cn_alpha_per_rad and aero.x_cp_m")
    T.table("aero.distributed")
    T.kv("station_m", [t[0] for t in terms], "outline segments " + ", ".join(
        f"[{t[2]}]" for t in terms) + ": centres of pressure")
    T.kv("cn_alpha_per_rad", [[t[1] for t in terms] for _ in a.mach],
         "2 pi (r_aft^2 - r_fwd^2) / reference_area_m2; rows: Mach")


def _beam(T: _Toml, spec: VehicleSpec, times, opt: BuildOptions) -> None:
    L = float(spec.outline.station_m[-1])
    x = np.linspace(0.0, L, opt.beam_nodes)
    ei, ea, src = calc.shell_stiffness(spec, x)
    segs = sorted({i for s in src for i in s})
    T.table("structure.beam", comment=(
        "shell segments " + ", ".join(f"[{i}]" for i in segs) + ": EI = E pi r^3 t, "
        "EA = 2 pi r t E (youngs_modulus_Pa, radius_m,\nthickness_m); a node on a joint "
        "takes the weaker side"))
    T.kv("x_m", x, f"{opt.beam_nodes} stations over the outline's length")
    T.kv("EI_Nm2", ei, "E pi r^3 t of the shell segment(s) at each station")
    T.kv("EA_N", ea, "2 pi r t E of the shell segment(s) at each station")
    T.kv("n_modes", opt.n_modes, "BuildOptions.n_modes")
    T.kv("damping", opt.structural_damping, "BuildOptions.structural_damping")
    st = times[0]
    for t in np.linspace(st.t_ignition_s, st.t_end_s, opt.beam_times + 1)[
            : opt.beam_times + 1]:
        ps = calc.pieces(spec, float(t), 0, times)
        T.table("structure.beam.mass", array=True, comment=(
            "running mass of the pieces on board (each spread over its extent, a point "
            "mass over one node spacing;\nthe integral of each share is its mass), "
            "propellant at this time's tank levels"))
        T.kv("t_s", float(t), "first stage's flight, evenly spaced")
        T.kv("m_kg_per_m", calc.running_mass(ps, x), "kg/m at x_m")
