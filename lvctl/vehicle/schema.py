"""The vehicle description: frozen dataclasses that are also the TOML schema.

A vehicle file is TOML in SI units. Each dataclass below is one TOML table; its
fields are the table's keys, their types the TOML types (``tuple[float, ...]`` is
an array), and field metadata the constraints the reader enforces. Cross-field
rules live in each class's ``_check``. Station coordinates ``*_m`` are body
stations measured from the (first-stage) gimbal plane, forward positive.

References
----------
.. [1] Sleeper, R. K. (1966), appendix B: the Saturn V class vehicle.
.. [2] Mori, H. (1999), section 2: flexible launch-vehicle model.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from lvctl.vehicle._reader import MAX_TEXT_CHARS, MODE_DAMPING, Problems, fmt_value
from lvctl.vehicle.engines import Engine

__all__ = [
    "Geometry",
    "MassTable",
    "Throttle",
    "Stage",
    "DistributedAero",
    "Aero",
    "BeamMass",
    "Beam",
    "ModeTable",
    "Structure",
    "G0_M_S2",
    "MAX_MODES",
]

G0_M_S2 = 9.80665  # standard gravity, for specific impulse
#: Most structural modes of one kind a vehicle keeps: ``structure.beam.n_modes``, the
#: bending (and the axial) tables of ``structure.modes`` or a ``modes_csv``, and every
#: command-line mode count (``--modes``, ``--n-modes``). A pitch autopilot sees the first
#: two to four bending modes (Saturn V: 1.1 to 5 Hz); the twentieth lies far above any
#: actuator and filter band, and each mode adds two states to every loop and load model.
MAX_MODES = 20

_INC = {"increasing": True}
_POS = {"positive": True}
_NONNEG = {"nonnegative": True}
_FRACTION = {"min": 0.0, "max": 1.0}


def _f(**meta) -> object:
    return field(metadata=meta)


def _opt(default=None, **meta) -> object:
    return field(default=default, metadata=meta)


def _same_length(obj, names, path: str, problems: Problems, n: int | None = None) -> None:
    lengths = {k: len(getattr(obj, k)) for k in names if getattr(obj, k) is not None}
    ref = n if n is not None else next(iter(lengths.values()), 0)
    for k, m in lengths.items():
        if m != ref:
            problems.add(f"{path}.{k}", f"has {m} entries but {names[0]} has {ref}")


def _rows(obj, name: str, n_rows: int, n_cols: int, path: str, problems: Problems) -> None:
    rows = getattr(obj, name)
    if len(rows) != n_rows:
        problems.add(f"{path}.{name}", f"has {len(rows)} rows, expected {n_rows}")
        return
    for i, r in enumerate(rows):
        if len(r) != n_cols:
            problems.add(f"{path}.{name}[{i}]", f"has {len(r)} entries, expected {n_cols}")


@dataclass(frozen=True)
class Geometry:
    """Overall dimensions.

    Attributes
    ----------
    length_m : float
        Body length from the gimbal plane to the nose.
    diameter_m : float
        Reference diameter (used by the equivalent axial load ``P +/- 4M/D``).
    reference_area_m2 : float
        Aerodynamic reference area ``S``.
    """

    length_m: float = _f(positive=True)
    diameter_m: float = _f(positive=True)
    reference_area_m2: float = _f(positive=True)


@dataclass(frozen=True)
class MassTable:
    """Mass properties of the whole stack versus flight time during one stage.

    Attributes
    ----------
    t_s : tuple of float
        Flight times (strictly increasing).
    mass_kg, x_cg_m, pitch_inertia_kg_m2 : tuple of float
        Total mass, centre-of-mass station and pitch inertia about the centre of
        mass (engines included) at each time.
    yaw_inertia_kg_m2, roll_inertia_kg_m2 : tuple of float, optional
        Yaw inertia (default: the pitch inertia, an axisymmetric vehicle) and roll
        inertia about the roll axis (needed by the roll axis only; no default).
    """

    t_s: tuple[float, ...] = _f(increasing=True, nonnegative=True)
    mass_kg: tuple[float, ...] = _f(positive=True)
    x_cg_m: tuple[float, ...] = _f()
    pitch_inertia_kg_m2: tuple[float, ...] = _f(positive=True)
    yaw_inertia_kg_m2: tuple[float, ...] | None = _opt(positive=True)
    roll_inertia_kg_m2: tuple[float, ...] | None = _opt(positive=True)

    def _check(self, path: str, problems: Problems) -> None:
        _same_length(self, ("t_s", "mass_kg", "x_cg_m", "pitch_inertia_kg_m2",
                            "yaw_inertia_kg_m2", "roll_inertia_kg_m2"), path, problems)


@dataclass(frozen=True)
class Throttle:
    """Thrust fraction versus flight time (engine-out and throttle events).

    Linear between points; a step is two points a small time apart.
    """

    t_s: tuple[float, ...] = _f(increasing=True, nonnegative=True)
    fraction: tuple[float, ...] = _f(min=0.0, max=1.5)

    def _check(self, path: str, problems: Problems) -> None:
        _same_length(self, ("t_s", "fraction"), path, problems)


@dataclass(frozen=True)
class Stage:
    """One propulsive stage and the stack it flies.

    Attributes
    ----------
    name : str
        Stage name.
    t_ignition_s, t_burnout_s : float
        Flight times of ignition and burnout; the first stage ignites at 0.
    thrust_vac_N, isp_vac_s : float
        Vacuum thrust (all engines, throttle 1) and specific impulse.
    mass : MassTable
        Stack mass properties from ignition to separation.
    t_separation_s : float, optional
        End of the coast after burnout (default: burnout).
    thrust_sl_N, isp_sl_s : float, optional
        Sea-level thrust and specific impulse; thrust varies with ambient
        pressure as ``T = T_vac - (T_vac - T_sl) p / p_sl``.
    gimballed_fraction : float
        Share of the thrust that is gimballed (Sleeper: 0.8).
    gimbal_station_m : float
        Station of this stage's gimbal plane.
    engine_mass_kg, engine_inertia_kg_m2, engine_cg_aft_m : float
        Gimballed engines' mass, pitch inertia about the gimbal and centre-of-mass
        distance aft of the gimbal (tail-wags-dog).
    throttle : Throttle, optional
        Thrust fraction versus time.
    engines : tuple of Engine
        The engines at their positions (:mod:`lvctl.vehicle.engines`; roll and mixing).
    """

    name: str = _f()
    t_ignition_s: float = _f(nonnegative=True)
    t_burnout_s: float = _f(positive=True)
    thrust_vac_N: float = _f(positive=True)
    isp_vac_s: float = _f(positive=True)
    mass: MassTable = _f()
    t_separation_s: float | None = _opt(nonnegative=True)
    thrust_sl_N: float | None = _opt(nonnegative=True)
    isp_sl_s: float | None = _opt(positive=True)
    gimballed_fraction: float = _opt(1.0, **_FRACTION)
    gimbal_station_m: float = _opt(0.0)
    engine_mass_kg: float = _opt(0.0, nonnegative=True)
    engine_inertia_kg_m2: float = _opt(0.0, nonnegative=True)
    engine_cg_aft_m: float = _opt(0.0, nonnegative=True)
    throttle: Throttle | None = _opt()
    engines: tuple[Engine, ...] = _opt((), allow_empty=True)

    @property
    def t_end_s(self) -> float:
        """End of the stage: separation, or burnout without a coast."""
        return self.t_separation_s if self.t_separation_s is not None else self.t_burnout_s

    @property
    def mass_flow_vac_kg_s(self) -> float:
        """Propellant mass flow at throttle 1, ``T_vac / (g0 Isp_vac)``."""
        return self.thrust_vac_N / (G0_M_S2 * self.isp_vac_s)

    def throttle_at(self, t_s: np.ndarray | float) -> np.ndarray:
        """Thrust fraction at flight times ``t_s`` (zero outside the burn)."""
        t = np.asarray(t_s, dtype=float)
        if self.throttle is None:
            f = np.ones_like(t)
        else:
            f = np.interp(t, self.throttle.t_s, self.throttle.fraction)
        return np.where((t >= self.t_ignition_s) & (t <= self.t_burnout_s), f, 0.0)

    def _check(self, path: str, problems: Problems) -> None:
        if self.t_burnout_s <= self.t_ignition_s:
            problems.add(
                f"{path}.t_burnout_s",
                f"must be after t_ignition_s = {fmt_value(self.t_ignition_s)}",
                self.t_burnout_s,
            )
        if self.t_separation_s is not None and self.t_separation_s < self.t_burnout_s:
            problems.add(
                f"{path}.t_separation_s",
                f"must not be before t_burnout_s = {fmt_value(self.t_burnout_s)}",
                self.t_separation_s,
            )
        if (self.thrust_sl_N is None) != (self.isp_sl_s is None):
            problems.add(path, "give both thrust_sl_N and isp_sl_s, or neither")
        if self.thrust_sl_N is not None and self.thrust_sl_N > self.thrust_vac_N:
            problems.add(
                f"{path}.thrust_sl_N",
                f"exceeds thrust_vac_N = {fmt_value(self.thrust_vac_N)}",
                self.thrust_sl_N,
            )
        if self.isp_sl_s is not None and self.isp_sl_s > self.isp_vac_s:
            problems.add(
                f"{path}.isp_sl_s",
                f"exceeds isp_vac_s = {fmt_value(self.isp_vac_s)} (ambient pressure only "
                "lowers a nozzle's specific impulse)",
                self.isp_sl_s,
            )
        t = self.mass.t_s
        tol = 1e-6
        if t[0] > self.t_ignition_s + tol or t[-1] < self.t_end_s - tol:
            problems.add(
                f"{path}.mass.t_s",
                f"must cover the stage from {self.t_ignition_s} s to {self.t_end_s} s",
                (t[0], t[-1]),
            )
        if self.throttle is not None:
            tt = self.throttle.t_s
            if tt[0] > self.t_ignition_s + tol or tt[-1] < self.t_burnout_s - tol:
                problems.add(
                    f"{path}.throttle.t_s",
                    f"must cover the burn from {self.t_ignition_s} s to {self.t_burnout_s} s",
                    (tt[0], tt[-1]),
                )
        m = np.asarray(self.mass.mass_kg)
        if np.any(np.diff(m) > 1e-9 * m[0]):
            i = int(np.argmax(np.diff(m) > 1e-9 * m[0])) + 1
            problems.add(f"{path}.mass.mass_kg[{i}]", "mass must not increase in flight", m[i])
        # mass rate of each table segment (>= 0.5 s long; shorter ones are jettisons)
        # against thrust / (g0 Isp), within 5 %
        tm = np.asarray(t)
        for k in range(len(tm) - 1):
            a, b = max(tm[k], self.t_ignition_s), min(tm[k + 1], self.t_burnout_s)
            if b - a < 0.5 or tm[k + 1] - tm[k] < 0.5:
                continue
            tg = np.linspace(a, b, 201)
            model = np.trapezoid(self.throttle_at(tg), tg) / (b - a) * self.mass_flow_vac_kg_s
            ma, mb = np.interp([a, b], tm, m)
            rate = (ma - mb) / (b - a)
            if model > 0 and abs(rate - model) > 0.05 * model:
                problems.add(
                    f"{path}.mass.mass_kg[{k + 1}]",
                    f"falls at {rate:.6g} kg/s between {tm[k]:g} s and {tm[k + 1]:g} s but "
                    f"thrust_vac_N / (g0 isp_vac_s) gives {model:.6g} kg/s (more than 5 % apart)",
                )
                break


@dataclass(frozen=True)
class DistributedAero:
    """Normal-force slope distributed over body stations (Sleeper's concentrated loads).

    ``cn_alpha_per_rad[i][j]`` is the normal-force-slope share at Mach ``i`` acting
    at station ``station_m[j]``, referred to the vehicle reference area.
    """

    station_m: tuple[float, ...] = _f(increasing=True)
    cn_alpha_per_rad: tuple[tuple[float, ...], ...] = _f()


@dataclass(frozen=True)
class Aero:
    """Aerodynamic coefficients versus Mach number.

    Give either the totals ``cn_alpha_per_rad`` and ``x_cp_m`` or a ``distributed``
    table (the totals then follow from it). ``clp_per_rad`` is the roll-damping
    derivative ``C_lp`` (roll torque over ``q S D`` per radian of ``p D / 2V``; negative
    damps; default 0: no aerodynamic roll damping).
    """

    mach: tuple[float, ...] = _f(increasing=True, nonnegative=True)
    ca: tuple[float, ...] = _f(nonnegative=True)
    cn_alpha_per_rad: tuple[float, ...] | None = _opt(nonnegative=True)
    x_cp_m: tuple[float, ...] | None = _opt()
    distributed: DistributedAero | None = _opt()
    clp_per_rad: float = _opt(0.0)

    def _check(self, path: str, problems: Problems) -> None:
        _same_length(self, ("mach", "ca", "cn_alpha_per_rad", "x_cp_m"), path, problems)
        totals = self.cn_alpha_per_rad is not None or self.x_cp_m is not None
        if totals == (self.distributed is not None):
            problems.add(path, "give either cn_alpha_per_rad and x_cp_m, or distributed")
        elif totals and (self.cn_alpha_per_rad is None or self.x_cp_m is None):
            problems.add(path, "cn_alpha_per_rad and x_cp_m go together")
        if self.distributed is not None:
            _rows(
                self.distributed,
                "cn_alpha_per_rad",
                len(self.mach),
                len(self.distributed.station_m),
                f"{path}.distributed",
                problems,
            )

    @cached_property
    def totals(self) -> tuple[np.ndarray, np.ndarray]:
        """``(cn_alpha_per_rad, x_cp_m)`` per Mach point, from totals or the distribution."""
        if self.distributed is None:
            return np.asarray(self.cn_alpha_per_rad), np.asarray(self.x_cp_m)
        c = np.asarray(self.distributed.cn_alpha_per_rad)
        x = np.asarray(self.distributed.station_m)
        cn = c.sum(axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            xcp = np.where(cn > 0, (c * x).sum(axis=1) / np.where(cn > 0, cn, 1.0), x.mean())
        return cn, xcp


@dataclass(frozen=True)
class BeamMass:
    """Running mass of the beam model at one flight time."""

    t_s: float = _f(nonnegative=True)
    m_kg_per_m: tuple[float, ...] = _f(nonnegative=True)


@dataclass(frozen=True)
class Beam:
    """Beam properties from which lvctl computes the modes per flight time.

    Attributes
    ----------
    x_m : tuple of float
        Stations of the property tables (the finite-element nodes).
    EI_Nm2 : tuple of float
        Bending stiffness at the nodes.
    mass : tuple of BeamMass
        Running mass at the nodes at several flight times (interpolated between).
    EA_N : tuple of float, optional
        Axial stiffness (for longitudinal modes).
    n_modes : int
        Elastic bending modes kept.
    damping : float
        Structural damping ratio of every mode.
    """

    x_m: tuple[float, ...] = _f(increasing=True)
    EI_Nm2: tuple[float, ...] = _f(positive=True)
    mass: tuple[BeamMass, ...] = _f()
    EA_N: tuple[float, ...] | None = _opt(positive=True)
    n_modes: int = _opt(3, min=1, max=MAX_MODES)
    damping: float = _opt(0.01, **MODE_DAMPING)

    def _check(self, path: str, problems: Problems) -> None:
        _same_length(self, ("x_m", "EI_Nm2", "EA_N"), path, problems)
        for i, bm in enumerate(self.mass):
            if not any(m > 0.0 for m in bm.m_kg_per_m):
                problems.add(f"{path}.mass[{i}].m_kg_per_m", "zero everywhere: a beam "
                             "without mass has no modes", bm.m_kg_per_m)
            if len(bm.m_kg_per_m) != len(self.x_m):
                problems.add(
                    f"{path}.mass[{i}].m_kg_per_m",
                    f"has {len(bm.m_kg_per_m)} entries but x_m has {len(self.x_m)}",
                )
            if i and bm.t_s <= self.mass[i - 1].t_s:
                problems.add(f"{path}.mass[{i}].t_s", "must increase strictly", bm.t_s)


@dataclass(frozen=True)
class ModeTable:
    """A precomputed structural mode versus flight time.

    ``shape[k][j]`` and ``slope_per_m[k][j]`` are the mode's deflection (unity at
    the gimbal, ``x = 0``) and slope at station ``x_m[j]`` at time ``t_s[k]``.
    """

    name: str = _f()
    t_s: tuple[float, ...] = _f(increasing=True, nonnegative=True)
    freq_hz: tuple[float, ...] = _f(positive=True)
    generalized_mass_kg: tuple[float, ...] = _f(positive=True)
    damping: tuple[float, ...] = _f(**MODE_DAMPING)
    x_m: tuple[float, ...] = _f(increasing=True)
    shape: tuple[tuple[float, ...], ...] = _f()
    slope_per_m: tuple[tuple[float, ...], ...] = _f()
    kind: str = _opt("bending", choices=("bending", "axial"))

    def _check(self, path: str, problems: Problems) -> None:
        _same_length(self, ("t_s", "freq_hz", "generalized_mass_kg", "damping"), path, problems)
        for name in ("shape", "slope_per_m"):
            _rows(self, name, len(self.t_s), len(self.x_m), path, problems)


@dataclass(frozen=True)
class Structure:
    """Beam properties, precomputed modal tables, or a modal-data CSV (one of the three).

    Attributes
    ----------
    beam : Beam, optional
        Beam properties from which lvctl computes the modes.
    modes : tuple of ModeTable, optional
        Precomputed modal tables.
    modes_csv : str, optional
        A modal-data CSV (:mod:`lvctl.vehicle.modal_csv`), relative to the vehicle file.
        Input only: loading reads it into ``modes`` (and leaves this None), so a loaded
        vehicle written back holds its modes inline.
    """

    beam: Beam | None = _opt()
    modes: tuple[ModeTable, ...] | None = _opt()
    modes_csv: str | None = _opt(max_chars=MAX_TEXT_CHARS)

    def _check(self, path: str, problems: Problems) -> None:
        given = [k for k in ("beam", "modes", "modes_csv") if getattr(self, k) is not None]
        if len(given) != 1:
            problems.add(path, "give one of beam, modes or modes_csv"
                         + (f" (given: {', '.join(given)})" if given else ""))
        if isinstance(self.modes_csv, str) and not self.modes_csv.strip():
            problems.add(f"{path}.modes_csv", "must name a CSV file", self.modes_csv)
        if isinstance(self.modes, tuple) and self.modes and not any(
                getattr(m, "kind", "bending") == "bending" for m in self.modes):
            problems.add(f"{path}.modes", "no bending mode (every mode is axial): the "
                         "pitch-plane model needs at least one bending mode")
        if isinstance(self.modes, tuple):
            for kind in ("bending", "axial"):
                of_kind = [i for i, m in enumerate(self.modes)
                           if getattr(m, "kind", "bending") == kind]
                if len(of_kind) > MAX_MODES:
                    i = of_kind[MAX_MODES]
                    problems.add(f"{path}.modes[{i}]", f"{len(of_kind)} {kind} modes, more "
                                 f"than {MAX_MODES} (the most a vehicle keeps, as "
                                 "structure.beam.n_modes)", getattr(self.modes[i], "name", i))
