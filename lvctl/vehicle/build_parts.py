"""Components from which :mod:`lvctl.vehicle.build` builds a vehicle file.

Every component is a frozen dataclass with keyword-only fields in SI units; stations
``*_m`` are body stations from the first-stage gimbal plane, forward positive (the
vehicle file's). :func:`check_spec` reports every problem of a description at once,
each naming the component field (``tanks[1].load_kg``) and its value, as a
:class:`lvctl.errors.VehicleError`.

References
----------
.. [1] Abramson, H. N. (ed.), "The dynamic behavior of liquids in moving containers",
   NASA SP-106 (1966), chapter 6: the slosh model of a cylindrical tank.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from lvctl.errors import VehicleError
from lvctl.vehicle.equipment import Actuator, LoadStation, Sensors
from lvctl.vehicle.mission import Mission

__all__ = ["Engines", "StageSpec", "Tank", "MassItem", "ShellSegment", "Outline",
           "AeroTable", "VehicleSpec", "check_spec"]


@dataclass(frozen=True, kw_only=True)
class Engines:
    """The engines of one stage (identical engines).

    Attributes
    ----------
    count : int
        Number of engines.
    thrust_vac_N, thrust_sl_N : float
        Vacuum and sea-level thrust of one engine (``thrust_sl_N`` None: an upper stage).
    isp_vac_s, isp_sl_s : float
        Vacuum and sea-level specific impulse; the mass flow is ``thrust / (g0 Isp)``
        (both pairs must give the same flow within 5 %).
    gimballed : int
        How many of the engines gimbal (the gimballed share of the thrust).
    mass_kg : float
        Mass of one engine.
    gimbal_station_m : float
        Station of the gimbal plane.
    cg_aft_m : float
        Engine centre of mass aft of the gimbal.
    radius_of_gyration_m : float
        Of one engine about its own centre of mass (pitch).
    """

    count: int
    thrust_vac_N: float
    isp_vac_s: float
    mass_kg: float
    thrust_sl_N: float | None = None
    isp_sl_s: float | None = None
    gimballed: int | None = None
    gimbal_station_m: float = 0.0
    cg_aft_m: float = 0.0
    radius_of_gyration_m: float = 0.0


@dataclass(frozen=True, kw_only=True)
class StageSpec:
    """A propulsive stage: dry structure spread over its extent, and its engines.

    Attributes
    ----------
    name : str
        Stage name (tanks, masses and shell segments name it in ``stage``).
    aft_m, fwd_m : float
        Extent of the stage's structure along the body.
    structure_mass_kg : float
        Dry structure other than the engines and the shell segments (tank domes,
        thrust structure, avionics, insulation), uniform over ``[aft_m, fwd_m]``.
    engines : Engines
    coast_s : float
        Coast from burnout to separation (the next stage ignites then).
    """

    name: str
    aft_m: float
    fwd_m: float
    structure_mass_kg: float
    engines: Engines
    coast_s: float = 0.0


@dataclass(frozen=True, kw_only=True)
class Tank:
    """A cylindrical propellant tank drained by its stage's engines.

    The liquid fills the tank from its aft end; each tank of a stage supplies the
    stage's mass flow in proportion to its usable load (the loads fix the mixture
    ratio), down to ``residual_kg`` at burnout.

    Attributes
    ----------
    name, stage : str
        Tank name (the slosh table's) and the stage whose engines drain it.
    aft_m, fwd_m : float
        Stations of the tank's aft and forward ends.
    radius_m : float
        Inner radius.
    density_kg_m3, load_kg, residual_kg : float
        Propellant density, mass loaded and mass left at burnout.
    bulkhead_ratio : float, optional
        Aft bulkhead height over radius (ellipsoidal bottom): floors the slosh
        frequency at the bowl limit as the tank empties (Abramson; None: flat bottom).
    slosh_damping : float
        Damping ratio of the slosh mode (Sleeper's unbaffled Saturn V tanks: 0.005).
    """

    name: str
    stage: str
    aft_m: float
    fwd_m: float
    radius_m: float
    density_kg_m3: float
    load_kg: float
    residual_kg: float = 0.0
    bulkhead_ratio: float | None = None
    slosh_damping: float = 0.005


@dataclass(frozen=True, kw_only=True)
class MassItem:
    """A payload, upper stage or equipment mass, point (``aft_m == fwd_m``) or uniform.

    Attributes
    ----------
    name : str
    mass_kg : float
    aft_m, fwd_m : float
        Extent along the body (equal: a point mass).
    radius_m : float
        A uniform item is a thin shell of this radius for its pitch inertia,
        ``m (l^2/12 + r^2/2)``; 0: a line mass.
    stage : str, optional
        The stage it leaves with (None: it stays on to the end).
    """

    name: str
    mass_kg: float
    aft_m: float
    fwd_m: float
    radius_m: float = 0.0
    stage: str | None = None


@dataclass(frozen=True, kw_only=True)
class ShellSegment:
    """A cylindrical shell segment: bending and axial stiffness, and its own mass.

    ``EI = E pi r^3 t``, ``EA = 2 pi r t E``; running mass ``2 pi r t_m rho``.

    Attributes
    ----------
    aft_m, fwd_m : float
        Extent along the body; the segments must cover the body.
    radius_m : float
        Mid-surface radius.
    thickness_m : float
        Skin thickness, or the equivalent smeared thickness of a stiffened shell
        (isogrid, stringers) for stiffness.
    youngs_modulus_Pa, density_kg_m3 : float
        Material.
    mass_thickness_m : float, optional
        Thickness that carries the shell's mass (default ``thickness_m``); 0: the
        segment's mass is counted elsewhere (a stage's structure, a mass item).
    stage : str, optional
        The stage it leaves with (None: it stays on).
    """

    aft_m: float
    fwd_m: float
    radius_m: float
    thickness_m: float
    youngs_modulus_Pa: float
    density_kg_m3: float
    mass_thickness_m: float | None = None
    stage: str | None = None


@dataclass(frozen=True, kw_only=True)
class Outline:
    """The body's outer radius at stations (linear between), for slender-body aerodynamics.

    ``station_m`` increasing from the aft end; the last radius is the nose tip's (0
    for a pointed nose) and its station the body length.
    """

    station_m: tuple[float, ...]
    radius_m: tuple[float, ...]


@dataclass(frozen=True, kw_only=True)
class AeroTable:
    """Tabulated aerodynamics, instead of (``cn_alpha_per_rad``) or besides (``ca``) slender-body.

    Attributes
    ----------
    mach, ca : tuple of float
        Mach numbers and axial-force coefficient.
    cn_alpha_per_rad, x_cp_m : tuple of float, optional
        Normal-force slope and centre of pressure (None: slender-body from the outline,
        the same at every Mach).
    """

    mach: tuple[float, ...]
    ca: tuple[float, ...]
    cn_alpha_per_rad: tuple[float, ...] | None = None
    x_cp_m: tuple[float, ...] | None = None


@dataclass(frozen=True, kw_only=True)
class VehicleSpec:
    """A vehicle described by its components.

    Attributes
    ----------
    name, description : str
    stages : tuple of StageSpec
        In firing order.
    tanks, masses, shell : tuples of Tank, MassItem, ShellSegment
    outline : Outline
    aero : AeroTable
        Axial-force table (and optionally the normal-force tables).
    actuator, sensors, load_stations, mission
        Written to the file as given (the vehicle-file schema's classes).
    reference_diameter_m : float, optional
        Default: the outline's largest diameter.
    sources : tuple of (str, str)
        Where input numbers come from, ``(component field, source)`` pairs such as
        ``("stages[0].engines.thrust_vac_N", "[P] user's guide")``: written into the
        file's header beside the component they describe.
    """

    name: str
    stages: tuple[StageSpec, ...]
    tanks: tuple[Tank, ...]
    shell: tuple[ShellSegment, ...]
    outline: Outline
    aero: AeroTable
    actuator: Actuator
    sensors: Sensors
    masses: tuple[MassItem, ...] = ()
    load_stations: tuple[LoadStation, ...] = ()
    mission: Mission | None = None
    description: str = ""
    reference_diameter_m: float | None = None
    sources: tuple[tuple[str, str], ...] = ()


def _finite(v) -> bool:
    if not isinstance(v, int | float) or isinstance(v, bool):
        return False
    try:  # an integer beyond a float's range (10**400) is no finite number either
        return math.isfinite(float(v))
    except OverflowError:
        return False


_STATIONS = {"aft_m", "fwd_m", "gimbal_station_m"}
_POSITIVE = {"count", "thrust_vac_N", "isp_vac_s", "thrust_sl_N", "isp_sl_s", "radius_m",
             "thickness_m", "youngs_modulus_Pa", "density_kg_m3", "load_kg"}


def _numbers(obj, where: str, bad: list[str]) -> None:
    """Every number field finite; stations of any sign, the rest signed by name."""
    for f in fields(obj):
        v = getattr(obj, f.name)
        if v is None or isinstance(v, tuple) or hasattr(v, "__dataclass_fields__"):
            continue
        if str(f.type).replace(" ", "") in ("str", "str|None"):  # a name, a stage's name
            if not isinstance(v, str):
                bad.append(f"{where}.{f.name}: expected a string (got {v!r})")
            continue
        positive = f.name in _POSITIVE and not (f.name == "radius_m" and isinstance(obj, MassItem))
        if not _finite(v):
            r = repr(v)
            got = r if len(r) <= 40 else f"{r[:20]}... ({len(r)} characters)"
            bad.append(f"{where}.{f.name}: expected a finite number (got {got})")
        elif f.name not in _STATIONS and (v <= 0 if positive else v < 0):
            bad.append(f"{where}.{f.name}: must be {'positive' if positive else '>= 0'} "
                       f"(got {v!r})")


def _extent(obj, where: str, bad: list[str], L: float, point_ok: bool = False) -> None:
    if not _finite(obj.aft_m) or not _finite(obj.fwd_m):
        return
    if obj.fwd_m < obj.aft_m or (obj.fwd_m == obj.aft_m and not point_ok):
        bad.append(f"{where}.fwd_m: must be {'at or ' if point_ok else ''}forward of aft_m = "
                   f"{obj.aft_m:g} (got {obj.fwd_m!r})")
    for k in ("aft_m", "fwd_m"):
        v = getattr(obj, k)
        if not -1e-9 <= v <= L + 1e-9:
            bad.append(f"{where}.{k}: off the body [0, {L:g}] m of the outline (got {v!r})")


def _engines(e: Engines, where: str, bad: list[str]) -> None:
    _numbers(e, where, bad)
    if (e.thrust_sl_N is None) != (e.isp_sl_s is None):
        bad.append(f"{where}: give both thrust_sl_N and isp_sl_s, or neither")
    elif e.thrust_sl_N is not None and all(_finite(x) and x > 0 for x in (
            e.thrust_vac_N, e.isp_vac_s, e.thrust_sl_N, e.isp_sl_s)):  # each checked above
        vac = e.thrust_vac_N / e.isp_vac_s
        sl = e.thrust_sl_N / e.isp_sl_s if e.isp_sl_s > 0 else math.inf
        if abs(sl - vac) > 0.05 * vac:
            bad.append(f"{where}.isp_sl_s: thrust_sl_N / (g0 isp_sl_s) and thrust_vac_N / "
                       f"(g0 isp_vac_s) are more than 5 % apart: one engine has one mass flow "
                       f"(got {e.isp_sl_s!r})")
    if not isinstance(e.count, int) or e.count < 1:
        bad.append(f"{where}.count: must be a whole number >= 1 (got {e.count!r})")
    g = e.gimballed
    if g is not None and (not isinstance(g, int) or not 0 <= g <= e.count):
        bad.append(f"{where}.gimballed: must be a whole number in [0, count] (got {g!r})")


def _kinds(spec: VehicleSpec) -> list[str]:
    """Each component of the class its field asks for (a dict or None is no component)."""
    bad = [f"{key}: expected {kind.__name__}(...) (got {getattr(spec, key)!r:.80})"
           for key, kind in (("outline", Outline), ("aero", AeroTable), ("actuator", Actuator),
                             ("sensors", Sensors)) if not isinstance(getattr(spec, key), kind)]
    for key, kind in (("stages", StageSpec), ("tanks", Tank), ("masses", MassItem),
                      ("shell", ShellSegment), ("load_stations", LoadStation)):
        items = getattr(spec, key)
        if not isinstance(items, tuple | list):
            bad.append(f"{key}: expected a tuple of {kind.__name__} (got {items!r:.80})")
            continue
        bad += [f"{key}[{i}]: expected {kind.__name__}(...) (got {c!r:.80})"
                for i, c in enumerate(items) if not isinstance(c, kind)]
        bad += [f"stages[{i}].engines: expected Engines(...) (got {c.engines!r:.80})"
                for i, c in enumerate(items) if key == "stages" and isinstance(c, StageSpec)
                and not isinstance(c.engines, Engines)]
    if spec.mission is not None and not isinstance(spec.mission, Mission):
        bad.append(f"mission: expected Mission(...) or None (got {spec.mission!r:.80})")
    if not isinstance(spec.name, str) or not spec.name.strip():
        bad.append(f"name: expected the vehicle's name, a non-empty string (got {spec.name!r})")
    return bad


def check_spec(spec: VehicleSpec) -> None:
    """Raise :class:`VehicleError` listing every problem of ``spec`` (none: return).

    Parameters
    ----------
    spec : VehicleSpec
        The description to check.

    Raises
    ------
    VehicleError
        Each problem names the component field (``tanks[1].load_kg``) and its value.
    """
    bad = _kinds(spec)
    if bad:
        raise VehicleError(bad, path=spec.name if isinstance(spec.name, str) and spec.name
                           else "VehicleSpec")
    o = spec.outline
    try:
        xs, rs = tuple(o.station_m), tuple(o.radius_m)
    except TypeError:
        raise VehicleError([f"outline: station_m and radius_m must be sequences of numbers "
                            f"(got {o.station_m!r:.60}, {o.radius_m!r:.60})"],
                           path=spec.name) from None
    if len(xs) < 2 or len(xs) != len(rs):
        raise VehicleError([f"outline: needs two or more stations and one radius each (got "
                            f"{len(xs)} stations, {len(rs)} radii)"], path=spec.name)
    for k in range(len(xs)):
        if not (_finite(xs[k]) and _finite(rs[k])) or rs[k] < 0:
            bad.append(f"outline[{k}]: station and radius must be finite, the radius >= 0 "
                       f"(got {xs[k]!r}, {rs[k]!r})")
        elif k and xs[k] <= xs[k - 1]:
            bad.append(f"outline.station_m[{k}]: must increase (got {xs[k]!r})")
    if xs and _finite(xs[0]) and abs(xs[0]) > 1e-9:
        bad.append(f"outline.station_m[0]: the body starts at the gimbal plane, 0 (got {xs[0]!r})")
    L = float(xs[-1]) if _finite(xs[-1]) else math.inf
    names = [s.name for s in spec.stages]
    if not names:
        bad.append("stages: at least one stage is needed")
    for i, s in enumerate(spec.stages):
        _numbers(s, f"stages[{i}]", bad)
        _extent(s, f"stages[{i}]", bad, L)
        _engines(s.engines, f"stages[{i}].engines", bad)
        if not any(t.stage == s.name for t in spec.tanks):
            bad.append(f"stages[{i}].name: no tank names stage {s.name!r}: nothing to burn")
    if len(set(names)) != len(names):
        bad.append(f"stages: duplicate stage names {names}")
    for table, items in (("tanks", spec.tanks), ("masses", spec.masses), ("shell", spec.shell)):
        for i, c in enumerate(items):
            where = f"{table}[{i}]"
            _numbers(c, where, bad)
            _extent(c, where, bad, L, point_ok=table == "masses")
            st = getattr(c, "stage", None)
            if st is not None and st not in names:
                bad.append(f"{where}.stage: no stage named {st!r} (stages: {names})")
    for i, t in enumerate(spec.tanks):
        if not all(_finite(v) for v in (t.load_kg, t.density_kg_m3, t.radius_m, t.aft_m,
                                          t.fwd_m, t.residual_kg)) or t.radius_m <= 0 \
                or t.density_kg_m3 <= 0:
            continue
        h = t.load_kg / (t.density_kg_m3 * math.pi * t.radius_m**2)
        if h > t.fwd_m - t.aft_m + 1e-9:
            bad.append(f"tanks[{i}].load_kg: {t.load_kg:.6g} kg of density "
                       f"{t.density_kg_m3:g} kg/m^3 fills {h:.4g} m of a {t.fwd_m - t.aft_m:.4g} "
                       f"m tank of radius {t.radius_m:g} m (got {t.load_kg!r})")
        if not t.residual_kg < t.load_kg:
            bad.append(f"tanks[{i}].residual_kg: must be below load_kg = {t.load_kg:g} "
                       f"(got {t.residual_kg!r})")
        if t.bulkhead_ratio is not None and not 0 < t.bulkhead_ratio <= 1:
            bad.append(f"tanks[{i}].bulkhead_ratio: must lie in (0, 1] (got "
                       f"{t.bulkhead_ratio!r})")
        if not 0 < t.slosh_damping < 1:
            bad.append(f"tanks[{i}].slosh_damping: must lie in (0, 1) (got {t.slosh_damping!r})")
        r_body = _widest(xs, rs, t.aft_m, t.fwd_m)
        if r_body is not None and t.radius_m > r_body * (1 + 1e-9):
            bad.append(f"tanks[{i}].radius_m: wider than the body, whose outline is at most "
                       f"{r_body:g} m in radius over the tank's [{t.aft_m:g}, {t.fwd_m:g}] m "
                       f"(got {t.radius_m!r})")
    if not bad:
        _coverage(spec, L, bad)
    if bad:
        raise VehicleError(bad, path=spec.name)


def _widest(xs, rs, a: float, b: float) -> float | None:
    """The outline's largest radius over ``[a, b]`` (None: an outline not checked yet)."""
    if not all(_finite(x) for x in (*xs, *rs)) or any(
            x1 <= x0 for x0, x1 in zip(xs, xs[1:], strict=False)):
        return None
    pts = [float(math.fsum([r0, (r1 - r0) * (x - x0) / (x1 - x0)]))
           for x0, x1, r0, r1 in zip(xs, xs[1:], rs, rs[1:], strict=False)
           for x in (max(a, x0), min(b, x1)) if max(a, x0) <= min(b, x1)]
    return max(pts) if pts else None


def _coverage(spec: VehicleSpec, L: float, bad: list[str]) -> None:
    """The shell segments cover the body [0, L] without a gap."""
    segs = sorted((s.aft_m, s.fwd_m) for s in spec.shell)
    reach = 0.0
    for a, b in segs:
        if a > reach + 1e-9:
            break
        reach = max(reach, b)
    if reach < L - 1e-9:
        bad.append(f"shell: the segments leave the body uncovered from {reach:g} m (the "
                   f"body is [0, {L:g}] m): a beam needs stiffness everywhere")
