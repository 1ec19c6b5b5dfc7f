"""The computations of :mod:`lvctl.vehicle.build`: mass properties, beam tables, slosh, aero.

References
----------
.. [1] Abramson, H. N. (ed.), NASA SP-106 (1966), ch. 6: first lateral slosh mode of a
   flat-bottomed cylinder, ``omega^2 = (a / R) xi tanh(xi h / R)``, slosh mass fraction
   ``2 R tanh(xi h / R) / (xi (xi^2 - 1) h)``, ``xi = 1.8412``
   (:func:`lvctl.vehicle.slosh.cylinder_first_mode`).
.. [2] Munk, M. M. (1924), NACA Report 184; slender-body theory: the normal force per
   unit length is ``q alpha dS/dx``, so a nose of base area ``S_b`` has
   ``C_N_alpha = 2 S_b / S_ref`` per rad, at ``l - V / S_b`` from its tip (a cone: 2/3
   of its length).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lvctl.vehicle.build_parts import VehicleSpec
from lvctl.vehicle.schema import G0_M_S2
from lvctl.vehicle.slosh import cylinder_first_mode, domed_cylinder_first_mode

__all__ = ["Piece", "StageTimes", "stage_times", "pieces", "mass_properties",
           "running_mass", "shell_stiffness", "slosh_table", "slender_body_aero",
           "axial_accel"]


@dataclass(frozen=True)
class Piece:
    """A mass on the body: uniform over ``[aft_m, fwd_m]`` (a point when equal).

    ``lateral_inertia_kg_m2`` is its pitch inertia about its own centre from its
    radial extent (``m r^2/2`` thin shell, ``m r^2/4`` solid cylinder, ``m k^2``).
    """

    what: str
    mass_kg: float
    aft_m: float
    fwd_m: float
    lateral_inertia_kg_m2: float = 0.0


@dataclass(frozen=True)
class StageTimes:
    """Ignition, burnout and separation of a stage and its mass flow."""

    t_ignition_s: float
    t_burnout_s: float
    t_end_s: float
    mass_flow_kg_s: float
    usable_kg: float


def stage_times(spec: VehicleSpec) -> list[StageTimes]:
    """Each stage burns its tanks' usable propellant at ``n T_vac / (g0 Isp_vac)``."""
    out, t = [], 0.0
    for s in spec.stages:
        e = s.engines
        mdot = e.count * e.thrust_vac_N / (G0_M_S2 * e.isp_vac_s)
        usable = sum(k.load_kg - k.residual_kg for k in spec.tanks if k.stage == s.name)
        t_bo = t + usable / mdot
        out.append(StageTimes(t, t_bo, t_bo + s.coast_s, mdot, usable))
        t = t_bo + s.coast_s
    return out


def _present(spec: VehicleSpec, stage: str | None, index: int) -> bool:
    """A component of ``stage`` is on board during stage ``index``'s flight."""
    return stage is None or [s.name for s in spec.stages].index(stage) >= index


def liquid_kg(spec: VehicleSpec, tank_index: int, t_s: float, times: list[StageTimes]) -> float:
    """Propellant in a tank at ``t_s``: full, draining linearly in its stage's burn, residual."""
    k = spec.tanks[tank_index]
    st = times[[s.name for s in spec.stages].index(k.stage)]
    frac = min(max((t_s - st.t_ignition_s) / (st.t_burnout_s - st.t_ignition_s), 0.0), 1.0)
    return k.load_kg - frac * (k.load_kg - k.residual_kg)


def pieces(spec: VehicleSpec, t_s: float, index: int,
           times: list[StageTimes] | None = None) -> list[Piece]:
    """The masses on board at ``t_s`` during the flight of stage ``index``."""
    times = stage_times(spec) if times is None else times
    out = []
    for i, sh in enumerate(spec.shell):
        tm = sh.thickness_m if sh.mass_thickness_m is None else sh.mass_thickness_m
        m = 2 * math.pi * sh.radius_m * tm * sh.density_kg_m3 * (sh.fwd_m - sh.aft_m)
        if m > 0 and _present(spec, sh.stage, index):
            out.append(Piece(f"shell[{i}]", m, sh.aft_m, sh.fwd_m, m * sh.radius_m**2 / 2))
    for i, s in enumerate(spec.stages[index:], start=index):
        if s.structure_mass_kg > 0:
            out.append(Piece(f"stages[{i}].structure_mass_kg", s.structure_mass_kg,
                             s.aft_m, s.fwd_m))
        e = s.engines
        m, x = e.count * e.mass_kg, e.gimbal_station_m - e.cg_aft_m
        if m > 0:
            out.append(Piece(f"stages[{i}].engines", m, x, x, m * e.radius_of_gyration_m**2))
    for i, k in enumerate(spec.tanks):
        if not _present(spec, k.stage, index):
            continue
        m = liquid_kg(spec, i, t_s, times)
        h = m / (k.density_kg_m3 * math.pi * k.radius_m**2)
        if m > 0:
            out.append(Piece(f"tanks[{i}]", m, k.aft_m, k.aft_m + h, m * k.radius_m**2 / 4))
    for i, it in enumerate(spec.masses):
        if it.mass_kg > 0 and _present(spec, it.stage, index):
            lat = it.mass_kg * it.radius_m**2 / 2 if it.fwd_m > it.aft_m else 0.0
            out.append(Piece(f"masses[{i}]", it.mass_kg, it.aft_m, it.fwd_m, lat))
    return out


def mass_properties(ps: list[Piece]) -> tuple[float, float, float]:
    """``(mass, centre of mass, pitch inertia about it)`` of the pieces, exactly.

    A uniform piece of length ``l`` adds ``m l^2/12`` about its own centre; every
    piece adds its lateral inertia and ``m (x_c - x_cg)^2``.
    """
    m = np.array([p.mass_kg for p in ps])
    xc = np.array([(p.aft_m + p.fwd_m) / 2 for p in ps])
    ln = np.array([p.fwd_m - p.aft_m for p in ps])
    own = np.array([p.lateral_inertia_kg_m2 for p in ps])
    mass = float(m.sum())
    xcg = float((m * xc).sum() / mass)
    inertia = float((own + m * ln**2 / 12 + m * (xc - xcg) ** 2).sum())
    return mass, xcg, inertia


def _box(x: np.ndarray, a: float, b: float) -> np.ndarray:
    """Share of each node's tributary length inside ``[a, b]``."""
    h = np.gradient(x)
    lo, hi = x - h / 2, x + h / 2
    return np.clip((np.minimum(hi, b) - np.maximum(lo, a)) / h, 0.0, 1.0)


def running_mass(ps: list[Piece], x_m: np.ndarray) -> np.ndarray:
    """Running mass at the nodes ``x_m``: each piece spread over its extent.

    A piece shorter than the node spacing (a point mass, an engine aft of the gimbal)
    is spread over one node spacing at its station clipped to the body. Each piece's
    share is normalised so that the trapezoidal integral of ``m(x)`` is its mass.
    """
    x = np.asarray(x_m, float)
    dx = float(np.min(np.diff(x)))
    out = np.zeros_like(x)
    for p in ps:
        a, b = p.aft_m, p.fwd_m
        if b - a < dx:
            c = min(max((a + b) / 2, x[0]), x[-1])
            a, b = max(x[0], c - dx / 2), min(x[-1], c + dx / 2)
        w = _box(x, a, b)
        out += p.mass_kg * w / np.trapezoid(w, x)
    return out


def shell_stiffness(spec: VehicleSpec, x_m: np.ndarray) -> tuple[np.ndarray, np.ndarray, list]:
    """``EI = E pi r^3 t`` and ``EA = 2 pi r t E`` at the nodes, and which segments gave them.

    A node inside several segments takes their sum (concentric shells in parallel); a
    node on a joint only, the weaker side.
    """
    ei, ea, src = [], [], []
    for x in np.asarray(x_m, float):
        inner = [i for i, s in enumerate(spec.shell) if s.aft_m + 1e-9 < x < s.fwd_m - 1e-9]
        ends = [i for i, s in enumerate(spec.shell) if s.aft_m - 1e-9 <= x <= s.fwd_m + 1e-9]
        vals = {i: (spec.shell[i].youngs_modulus_Pa * math.pi * spec.shell[i].radius_m**3
                    * spec.shell[i].thickness_m,
                    2 * math.pi * spec.shell[i].radius_m * spec.shell[i].thickness_m
                    * spec.shell[i].youngs_modulus_Pa) for i in set(inner + ends)}
        use = inner if inner else [min(ends, key=lambda i: vals[i][0])]
        ei.append(sum(vals[i][0] for i in use))
        ea.append(sum(vals[i][1] for i in use))
        src.append(use)
    return np.asarray(ei), np.asarray(ea), src


def axial_accel(spec: VehicleSpec, index: int, t_s: np.ndarray, mass_kg: np.ndarray,
                pressure_decay_s: float) -> np.ndarray:
    """Thrust over mass, drag neglected; the ambient pressure ratio ``exp(-t / tau)``."""
    e = spec.stages[index].engines
    tv = e.count * e.thrust_vac_N
    tsl = e.count * e.thrust_sl_N if e.thrust_sl_N is not None else tv
    return (tv - (tv - tsl) * np.exp(-np.asarray(t_s) / pressure_decay_s)) / mass_kg


def slosh_table(spec: VehicleSpec, tank_index: int, t_s: np.ndarray, accel_m_s2: np.ndarray,
                times: list[StageTimes], min_fill_m: float) -> dict[str, np.ndarray]:
    """First-mode slosh mass, station and frequency of a tank at ``t_s`` (Abramson)."""
    k = spec.tanks[tank_index]
    liq = np.array([liquid_kg(spec, tank_index, t, times) for t in t_s])
    h = np.maximum(liq / (k.density_kg_m3 * math.pi * k.radius_m**2), min_fill_m)
    if k.bulkhead_ratio is None:
        mode = cylinder_first_mode(k.radius_m, h, accel_m_s2)
    else:
        mode = domed_cylinder_first_mode(k.radius_m, h, accel_m_s2,
                                         bulkhead_ratio=k.bulkhead_ratio)
    return {"mass_kg": liq * mode.mass_fraction,
            "station_m": k.aft_m + mode.height_above_bottom_m,
            "freq_hz": mode.freq_hz, "damping": np.full(len(t_s), k.slosh_damping),
            "fill_height_m": h}


def slender_body_aero(spec: VehicleSpec, reference_area_m2: float) -> list[tuple[float, float,
                                                                             int]]:
    """Slender-body normal-force slopes ``(station, cn_alpha_per_rad, outline segment)``.

    Each outline segment whose area changes (a nose, a flare, a boat-tail) carries
    ``2 (S_aft - S_fwd) / S_ref`` per rad (negative for a boat-tail), at
    ``l (r_f + 2 r_a) / (3 (r_f + r_a))`` aft of its forward end (Munk's ``l - V/S``
    for a frustum; 2/3 of a cone's length from its tip).
    """
    xs, rs = spec.outline.station_m, spec.outline.radius_m
    out = []
    for j in range(len(xs) - 1):
        xa, xf, ra, rf = xs[j], xs[j + 1], rs[j], rs[j + 1]
        if abs(ra - rf) < 1e-12:
            continue
        cn = 2 * math.pi * (ra**2 - rf**2) / reference_area_m2
        s_cp = (xf - xa) * (rf + 2 * ra) / (3 * (rf + ra))
        out.append((xf - s_cp, cn, j))
    return out
