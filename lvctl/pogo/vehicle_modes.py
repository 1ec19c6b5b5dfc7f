"""Time-varying axial modal data for the POGO loop from the vehicle's beam model.

At each flight time the longitudinal (rod) modes of the vehicle's beam are
computed by :func:`lvctl.modes.axial_modes` from ``structure.beam.EA_N`` and the
running mass consistent with the mass table
(:func:`lvctl.models.slices.beam_running_mass`). The POGO loop needs per mode
(Mori 1999, eq. 28, 31, 34): the frequency, the damping, the generalized mass
``M_i``, and the shape at the engine ``U_i(x_e)`` (thrust application point, the
flying stage's gimbal station), at each line's tank outlet ``U_i(x_t)`` and pump
inlet ``U_i(x_p)``.

Normalisation: the loop depends on the modal data only through
``K_T P_i = U_i(x_e) C_T A_t / M_i (rho h U_i(x_t), A_l U_i(x_p), ...)``, which is
invariant under ``U_i -> c U_i, M_i -> c^2 M_i``; the feed files (and
:class:`lvctl.pogo.model.AxialMode`) use shapes normalised at the engine,
``U_i(x_e) = +1``, so the shapes are divided by ``U_i(x_e)`` and ``M_i`` by
``U_i(x_e)^2``. Displacement is positive forward (``+x``), as in
:mod:`lvctl.modes`, which is the sign eq. 31 (tank-bottom pressure rises with
forward acceleration) and eq. 28 (forward thrust) assume.

Modes are tracked by frequency order: the free-free modes of a rod (a
second-order Sturm-Liouville problem) are simple and their ``n``-th mode has
``n`` nodes at every flight time, so the ``n``-th frequency is the same mode
throughout the burn (they do not cross, unlike bending modes of a beam with
lumped masses).

References
----------
.. [1] Mori, H., Control Engineering Practice 7 (1999), eq. 9-12 (longitudinal
   modes, ``U_0 = 1``), eq. 28, 31, 34 (where the shapes enter the POGO loop).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace

import numpy as np

from lvctl.data import bundled_folder
from lvctl.errors import InputError, VehicleError
from lvctl.models.slices import beam_running_mass
from lvctl.pogo.config import FeedError
from lvctl.pogo.model import AxialMode, FeedLine, FeedSystem, VehicleModeSpec

__all__ = ["vehicle_pogo_modes", "feed_with_vehicle_modes", "default_mode_times", "BUNDLED_FEEDS",
           "bundled_feed_path"]


def _beam(vehicle):
    st = vehicle.structure
    if st is None or st.beam is None:
        raise VehicleError(f"vehicle {vehicle.name!r}: structure.beam: required for the "
                           "vehicle's axial modes (no beam model)")
    if st.beam.EA_N is None:
        raise VehicleError(f"vehicle {vehicle.name!r}: structure.beam.EA_N: required for the "
                           "vehicle's axial modes (no axial stiffness)")
    return st.beam


def default_mode_times(vehicle, *, n: int = 11) -> np.ndarray:
    """``n`` flight times over the powered flight covered by the beam's mass snapshots.

    From the first snapshot (or lift-off) to the last snapshot or the burnout of
    the stage flying then, whichever is earlier.

    Parameters
    ----------
    vehicle : lvctl.Vehicle
        A vehicle with a beam model.
    n : int
        Number of times.

    Returns
    -------
    ndarray
        Evenly spaced times (s).
    """
    beam = _beam(vehicle)
    tm = [bm.t_s for bm in beam.mass]
    last = vehicle.stages[vehicle.stage_index(tm[-1])]
    t0, t1 = max(vehicle.stages[0].t_ignition_s, tm[0]), min(last.t_burnout_s, tm[-1])
    if not t1 > t0:
        raise VehicleError(f"vehicle {vehicle.name!r}: structure.beam.mass covers {tm[0]}-"
                           f"{tm[-1]} s: no powered flight to tabulate")
    return np.linspace(t0, t1, n)


def _stations(lines) -> dict[str, tuple[float, float]]:
    if isinstance(lines, Mapping):
        out = {}
        for k, v in lines.items():
            try:
                xt, xp = (float(x) for x in v)
            except (TypeError, ValueError):
                raise InputError(f"vehicle_pogo_modes: lines[{k!r}] must be "
                                 f"(tank_station_m, pump_station_m), got {v!r}") from None
            out[str(k)] = (xt, xp)
        return out
    out = {}
    for ln in lines:
        if not isinstance(ln, FeedLine):
            raise InputError(f"vehicle_pogo_modes: lines must be FeedLine objects or a mapping "
                             f"name -> (tank_station_m, pump_station_m), got {ln!r}")
        if not ln.has_stations:
            raise InputError(f"vehicle_pogo_modes: line {ln.name!r} has no tank_station_m / "
                             "pump_station_m")
        out[ln.name] = (float(ln.tank_station_m), float(ln.pump_station_m))
    return out


def vehicle_pogo_modes(
    vehicle,
    t_s: Sequence[float] | np.ndarray,
    *,
    lines: Sequence[FeedLine] | Mapping[str, tuple[float, float]],
    n_modes: int = 1,
    damping: float | None = None,
    names: Sequence[str] = (),
    observed_pogo_s: Mapping[str, tuple[float, float]] | None = None,
    n_elements: int | None = None,
) -> tuple[AxialMode, ...]:
    """Axial modes of the vehicle per flight time, as the POGO loop takes them.

    Parameters
    ----------
    vehicle : lvctl.Vehicle
        Vehicle with ``structure.beam`` including ``EA_N``.
    t_s : array_like
        Flight times, strictly increasing, within the beam's mass snapshots.
    lines : sequence of FeedLine or mapping
        The lines of every mode's loop, with ``tank_station_m`` and
        ``pump_station_m``; or ``{name: (tank_station_m, pump_station_m)}``.
    n_modes : int
        Elastic modes kept, lowest first.
    damping : float, optional
        Structural damping ratio of every mode (default the beam's ``damping``).
    names : sequence of str
        Mode names (default ``L1``, ``L2``, ...).
    observed_pogo_s : mapping, optional
        Observed POGO window ``(t_start_s, t_end_s)`` by mode name.
    n_elements : int, optional
        Rod elements (default of :func:`lvctl.modes.axial_modes`).

    Returns
    -------
    tuple of AxialMode
        One per mode, tabulated at ``t_s``; shapes normalised to ``U_i(x_e) = 1``
        at the engine (the flying stage's gimbal station); ``lines`` set to the
        lines given.

    Raises
    ------
    VehicleError
        No beam or no ``EA_N``; a time outside the beam's snapshots; a node of a
        mode at the engine.
    InputError
        Bad times, counts or stations (off the beam).

    References
    ----------
    Mori (1999), eq. 9-12 and 28-34.
    """
    from lvctl.modes import axial_modes

    beam = _beam(vehicle)
    if isinstance(n_modes, bool) or not isinstance(n_modes, (int, np.integer)) or n_modes < 1:
        raise InputError(f"vehicle_pogo_modes: n_modes must be a positive integer, got {n_modes!r}")
    t = np.atleast_1d(np.asarray(t_s, dtype=float))
    if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise InputError(f"vehicle_pogo_modes: t_s must be finite and strictly increasing, "
                         f"got {np.asarray(t_s).tolist()!r}")
    names = tuple(names) or tuple(f"L{i + 1}" for i in range(n_modes))
    if len(names) != n_modes:
        raise InputError(f"vehicle_pogo_modes: {len(names)} names for {n_modes} modes")
    zeta = float(beam.damping if damping is None else damping)
    if not (np.isfinite(zeta) and zeta >= 0):
        raise InputError(f"vehicle_pogo_modes: damping must be >= 0, got {damping!r}")
    st = _stations(lines)
    if not st:
        raise InputError("vehicle_pogo_modes: no line given")
    x0, x1 = float(beam.x_m[0]), float(beam.x_m[-1])
    for name, xs in st.items():
        for key, x in zip(("tank_station_m", "pump_station_m"), xs, strict=True):
            if not (np.isfinite(x) and x0 - 1e-9 <= x <= x1 + 1e-9):
                raise InputError(f"vehicle_pogo_modes: line {name!r}: {key} = {x!r} is off the "
                                 f"beam of vehicle {vehicle.name!r} [{x0}, {x1}] m")
    keys = list(st)
    freq = np.zeros((n_modes, t.size))
    gm = np.zeros_like(freq)
    ue = np.zeros_like(freq)
    tank = {k: np.zeros_like(freq) for k in keys}
    pump = {k: np.zeros_like(freq) for k in keys}
    for j, tj in enumerate(t):
        m = beam_running_mass(vehicle, float(tj))
        ms = axial_modes(beam.x_m, beam.EA_N, m, n_modes=int(n_modes), n_elements=n_elements)
        f = ms.frequencies_hz
        if np.any(np.diff(f) <= 1e-9 * f[1:]):
            raise VehicleError(f"vehicle {vehicle.name!r}: repeated axial frequencies at t = "
                               f"{tj} s ({f.tolist()}): modes cannot be tracked by order")
        xe = min(max(float(vehicle.at(float(tj)).gimbal_station_m), x0), x1)
        pts = np.array([xe] + [st[k][0] for k in keys] + [st[k][1] for k in keys])
        u = ms.shape(pts)
        u_e = u[:, 0]
        if np.any(np.abs(u_e) < 1e-6 * np.max(np.abs(ms.u), axis=1)):
            i = int(np.argmin(np.abs(u_e)))
            raise VehicleError(f"vehicle {vehicle.name!r}: axial mode {i + 1} has a node at the "
                               f"engine (x = {xe} m) at t = {tj} s; it cannot be normalised there")
        u = u / u_e[:, None]
        freq[:, j] = f
        gm[:, j] = ms.generalized_mass_kg / u_e**2
        ue[:, j] = u[:, 0]
        for q, k in enumerate(keys):
            tank[k][:, j] = u[:, 1 + q]
            pump[k][:, j] = u[:, 1 + len(keys) + q]
    obs = dict(observed_pogo_s or {})
    for k in obs:
        if k not in names:
            raise InputError(f"vehicle_pogo_modes: observed_pogo_s names no mode {k!r} "
                             f"(modes: {list(names)})")
    out = []
    for i, name in enumerate(names):
        w = obs.get(name)
        out.append(AxialMode(
            name=name, t_s=t.copy(), freq_hz=freq[i], damping=np.full(t.size, zeta),
            generalized_mass_kg=gm[i], shape_engine=ue[i],
            shape_tank={k: tank[k][i] for k in keys}, shape_pump={k: pump[k][i] for k in keys},
            lines=tuple(keys),
            observed_pogo_s=None if w is None else (float(w[0]), float(w[1])),
        ))
    return tuple(out)


def feed_with_vehicle_modes(feed: FeedSystem, vehicle) -> FeedSystem:
    """The feed system with its modes from the vehicle when the file gives none.

    Parameters
    ----------
    feed : FeedSystem
        A parsed feed file. If it has ``[[modes]]`` it is returned unchanged.
    vehicle : lvctl.Vehicle
        The vehicle (beam with ``EA_N``).

    Returns
    -------
    FeedSystem
        With ``modes`` from :func:`vehicle_pogo_modes` as selected by
        ``feed.vehicle_modes`` (default: the first mode, every line with both
        stations, :func:`default_mode_times`).

    Raises
    ------
    FeedError
        No line has both stations, a station is off the vehicle's beam, a tank
        reaching past the stage that burns it (the next stage's gimbal plane, or the
        nose), or a ``vehicle_modes.t_s`` outside the beam's mass snapshots (naming
        the feed file, the field and the value).
    VehicleError
        The vehicle has no beam or no ``EA_N``.
    """
    if feed.modes:
        return feed
    spec = feed.vehicle_modes or VehicleModeSpec()
    chosen = spec.lines or tuple(ln.name for ln in feed.lines if ln.has_stations)
    if not chosen:
        raise FeedError(["lines: no line has tank_station_m and pump_station_m: the vehicle's "
                         "modes need them (or give [[modes]])"], feed.source)
    beam = _beam(vehicle)
    x0, x1 = float(beam.x_m[0]), float(beam.x_m[-1])
    problems = []
    for j, ln in enumerate(feed.lines):
        if ln.name not in chosen:
            continue
        for key in ("tank_station_m", "pump_station_m"):
            x = getattr(ln, key)
            if not x0 - 1e-9 <= x <= x1 + 1e-9:
                problems.append(f"lines[{j}].{key}: off the beam of vehicle {vehicle.name!r} "
                                f"[{x0}, {x1}] m (got {x!r})")
    t = spec.t_s if spec.t_s is not None else default_mode_times(vehicle)
    if not problems:
        problems += _tanks_in_stage(feed, vehicle, chosen, t)
    tm = (beam.mass[0].t_s, beam.mass[-1].t_s)
    out = np.flatnonzero((t < tm[0] - 1e-9) | (t > tm[1] + 1e-9))
    if out.size:
        i = int(out[0])
        problems.append(f"vehicle_modes.t_s[{i}]: outside the beam mass snapshots of vehicle "
                        f"{vehicle.name!r} [{tm[0]}, {tm[1]}] s (got {float(t[i])!r})")
    if problems:
        raise FeedError(problems, feed.source)
    modes = vehicle_pogo_modes(
        vehicle, t, lines=[feed.line(n) for n in chosen], n_modes=spec.n_modes,
        damping=spec.damping, names=spec.mode_names(), observed_pogo_s=spec.observed_pogo_s,
        n_elements=spec.n_elements,
    )
    return replace(feed, modes=modes)


def _tanks_in_stage(feed, vehicle, chosen, t_s) -> list[str]:
    """Problems of the chosen lines' tanks that reach past the stage burning over ``t_s``.

    A tank (outlet station plus its fullest height) must end below the next stage's
    gimbal plane, else below the nose.

    A feed file written for another vehicle (the Saturn V's 15 m LOX tank at 18.2 m on
    a vehicle whose second stage starts at 22 m) is refused, not silently flown.
    """
    t = np.asarray(t_s, dtype=float)
    lo, hi = float(t.min()), float(t.max())
    burning = [st for st in vehicle.stages if st.t_ignition_s <= hi and st.t_burnout_s >= lo]
    g = max((st.gimbal_station_m for st in burning), default=0.0)
    above = sorted((st.gimbal_station_m, st.name) for st in vehicle.stages
                   if st.gimbal_station_m > g + 1e-9)
    length = float(vehicle.geometry.length_m)
    top, what = ((above[0][0], f"the gimbal plane of stage {above[0][1]!r}") if above
                 else (length, "the nose"))
    out = []
    for j, ln in enumerate(feed.lines):
        if ln.name not in chosen:
            continue
        sched = feed.tank_height_schedule.get(ln.name)
        h = max([float(ln.tank_height_m)] + ([float(np.max(sched[1]))] if sched else []))
        x_top = float(ln.tank_station_m) + h
        if x_top > top + 1e-6 * max(1.0, top):
            out.append(f"lines[{j}].tank_station_m: the {ln.name!r} tank, "
                       f"{float(ln.tank_station_m):g} m + tank_height_m {h:g} m = {x_top:g} m, "
                       f"reaches past {what} of vehicle {vehicle.name!r} at {top:g} m "
                       f"(vehicle length {length:g} m; stage(s) burning at {lo:g}-{hi:g} s: "
                       f"{', '.join(st.name for st in burning) or 'none'}): a feed file for "
                       "another vehicle?")
    return out


BUNDLED_FEEDS = {"saturn_v_class": "saturn_v_feed.toml", "h1_class": "h1_feed.toml"}


def bundled_feed_path(vehicle_name: str) -> str | None:
    """Path of the bundled feed file of a bundled vehicle (``None`` if there is none).

    Parameters
    ----------
    vehicle_name : str
        ``"saturn_v_class"`` or ``"h1_class"``.

    Returns
    -------
    str or None
        The file in ``lvctl/pogo/data``.
    """
    name = BUNDLED_FEEDS.get(str(vehicle_name))
    return None if name is None else str(bundled_folder("feed") / name)
