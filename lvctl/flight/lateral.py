"""Three-axis flight: the yaw plane and the roll axis flown beside the pitch flight.

``FlightOptions(axes="all")`` adds to a :class:`~lvctl.flight.plan.FlightPlan` a
:class:`LateralPlan`, flown by :mod:`lvctl.flight.lateral_fly` in step with the pitch
flight, one control period at a time:

* **the yaw plane** is the flexible model (:func:`lvctl.models.flex.build_flex_model`) on
  the yaw-plane data (:func:`lvctl.models.axes.yaw_plane`: yaw inertia,
  ``[structure_yaw]``, the tanks' lateral modes), states ``psi, psi', y, y'``, the yaw
  bending and slosh coordinates and the yaw actuator. It has no gravity term: the gravity
  turn belongs to the pitch plane (docs/three_axes.md). Its coefficients that depend on the
  flight are those of the pitch flight at the ends of each period (linear in between): the
  airspeed, ``N_alpha = q S C_N_alpha(M)`` (times the run's ``cn_alpha`` factor), the
  axial acceleration, the control thrust ``T_c = f_g T(p)`` and the modal and load
  partials per unit ``N_alpha``; the others (mass, yaw inertia, modes, slosh) vary with
  time as the pitch plane's. It is driven by the crosswind ``w_y`` (along ``+y``,
  docs/conventions.md) through ``alpha_w,y = w_y / V_a``. Small yaw angles: the model is
  the flexible model evaluated as in pitch (its ``sin``, ``atan``), but nothing of the yaw
  motion reaches the pitch flight (no sideslip drag, no crosswind in ``q``).
* **the roll axis** is :func:`lvctl.models.roll.roll_model` (rigid roll, aerodynamic roll
  damping ``L_p = -q S D^2 C_lp / (2 V_a)``, differential gimballing ``T_c r_bar``,
  tail-wags-dog, the actuator), driven by a disturbance torque of the run.
* **the flight software** runs three :class:`~lvctl.flight.software.DigitalLaw`: pitch
  (the plan's), yaw (the schedule's yaw columns, the pitch plane's filters; the drift
  guidance on ``y`` after max q, as in pitch) and roll (``a0_roll``, ``a1_roll_s``;
  the forward filter or none, as ``lvctl stability --roll-filter``).
* **the engine mixing** (:class:`lvctl.models.mixing.EngineMixer`) takes the three
  commands to the engines' deflections, scaled into the per-engine position limits
  keeping their direction, and back to the realised equivalent deflections
  ``B d`` that each axis's actuator is commanded.

References
----------
.. [1] Sleeper (1966), pp. 9-13: the single-plane equations (both planes).
.. [2] Mori (1999), eq. 6-8 and section 5: the flexible model, the digital loop.
.. [3] Greensite (1970), ch. 2: the rigid roll axis.
.. [4] Durham (1993), "Constrained control allocation", J. Guidance 16(4): the
   pseudo-inverse allocation and direction-preserving scaling.
"""

from __future__ import annotations

import hashlib
import os
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from lvctl.errors import InputError
from lvctl.flight._coefficients import _ratio_rows
from lvctl.flight.model import project_servo, servo_rates
from lvctl.models.axes import yaw_plane
from lvctl.models.flex import FlexModel, pack_parameters, parameter_index
from lvctl.models.linearize import flex_model_for
from lvctl.models.mixing import engine_mixer
from lvctl.models.roll import roll_model, roll_parameters
from lvctl.models.slices import slice_data
from lvctl.signoff.loops import digital_filter, gain_matrix
from lvctl.trajectory.kernel_cache import (
    cache_dir,
    compile_functions,
    folder_problem,
    load_library,
    note,
)

__all__ = ["AXES_FLOWN", "LateralPlan", "lateral_plan", "require_three_axes"]

#: Values of ``FlightOptions.axes``.
AXES_FLOWN = ("pitch", "all")
#: ``FlightOptions.roll_filter``: the roll command's filter.
ROLL_FILTERS = ("forward", "none")


@dataclass(frozen=True, eq=False)
class LateralPlan:
    """The yaw plane, the roll axis, their flight software and the mixing of a plan.

    Attributes
    ----------
    flex : FlexModel
        The yaw plane's flexible model (the pitch plane's structure).
    index : dict
        Rows of its parameter blocks (:func:`lvctl.models.flex.parameter_index`).
    P : ndarray, shape (n_par, n_grid)
        Yaw-plane parameters at the plan's coefficient slices, the flight's rows as
        ratios (as :attr:`FlightPlan.P`).
    roll_P : ndarray, shape (7, n_grid)
        Roll parameters (:data:`lvctl.models.roll.ROLL_PARAMETERS`) at the slices; row
        ``Tr`` per unit thrust, row ``Lp`` unused (from the flight: ``clp_factor``).
    clp_factor_m3 : float
        ``S D^2 C_lp / 2``: ``L_p = -q clp_factor / V_a``.
    grid_s : ndarray
        The coefficient slices (the plan's).
    yaw_gains, roll_gains : ndarray, shape (n_samples, 4)
        ``a0, a1_s, g2_s2_per_m, b0`` of each axis at the samples (roll: ``a0_roll``,
        ``a1_roll_s``, 0, 0).
    yaw_channels : dict
        Digital channel filters of the yaw law (the pitch plane's).
    yaw_forward, roll_forward : tuple
        Digital forward filters ``(A, B, C, D)``.
    mixers : dict of int to EngineMixer
        Each flying stage's mixing (every engine).
    stage_of_sample : ndarray of int, shape (n_samples,)
    period : casadi.Function
        One control period of both axes (see :func:`_lateral_period`).
    load_names : tuple of str
        The yaw plane's bending-moment outputs ``M_<station>``.
    roll_filter : str
    """

    flex: FlexModel
    index: dict
    P: np.ndarray
    roll_P: np.ndarray
    clp_factor_m3: float
    grid_s: np.ndarray
    yaw_gains: np.ndarray
    roll_gains: np.ndarray
    yaw_channels: dict
    yaw_forward: tuple
    roll_forward: tuple
    mixers: dict
    stage_of_sample: np.ndarray
    period: ca.Function
    load_names: tuple
    roll_filter: str = "forward"

    def at(self, t_s: float) -> tuple[np.ndarray, np.ndarray]:
        """Yaw and roll parameter columns at ``t_s`` (linear between the slices)."""
        g = self.grid_s
        j = int(np.clip(np.searchsorted(g, t_s, side="right") - 1, 0, g.size - 2))
        f = float(np.clip((t_s - g[j]) / (g[j + 1] - g[j]), 0.0, 1.0))
        return (self.P[:, j] * (1 - f) + self.P[:, j + 1] * f,
                self.roll_P[:, j] * (1 - f) + self.roll_P[:, j + 1] * f)


def require_three_axes(vehicle, t_s, schedule, where: str = "") -> None:
    """Raise one :class:`InputError` naming everything three-axis flight lacks.

    Parameters
    ----------
    vehicle : lvctl.Vehicle
    t_s : array_like
        Flight times the flight spans.
    schedule : GainSchedule
        Must hold yaw and roll gains.
    where : str
        The schedule's file, for the message.

    Raises
    ------
    lvctl.InputError
        No ``[[stages.engines]]``, no ``roll_inertia_kg_m2`` in a flown stage, or a
        schedule without yaw or roll columns.

    References
    ----------
    Greensite (1970), ch. 2: what the roll axis needs.
    """
    problems = []
    stages = sorted({vehicle.stage_index(float(t)) for t in np.atleast_1d(t_s)})
    for i in stages:
        st = vehicle.stages[i]
        try:
            engine_mixer(vehicle, i)
        except InputError as exc:
            problems.append(str(exc))
        if st.mass.roll_inertia_kg_m2 is None:
            problems.append(f"vehicle {vehicle.name!r}: stages[{i}].mass gives no "
                            "roll_inertia_kg_m2 (the roll axis needs it)")
    has = getattr(schedule, "has_axis", None)
    missing = [a for a in ("yaw", "roll") if not (callable(has) and has(a))]
    if missing:
        src = f"{where}: " if where else ""
        problems.append(f"{src}the gain schedule has no {' or '.join(missing)} gains; "
                        "lvctl schedule --axes all writes them")
    if problems:
        raise InputError("--axes all (three-axis flight) cannot fly: " + "; ".join(problems))


def lateral_plan(vehicle, *, slice_t_s, grid_s, t_s, schedule, sample_time_s,
                 n_modes, slosh, n_sub, pad, roll_filter="forward", channels=None,
                 forward=None, schedule_path="", compile=True) -> LateralPlan:
    """Build the yaw plane and the roll axis of a flight (see the module docstring).

    Parameters
    ----------
    vehicle : lvctl.Vehicle
        With the program's trajectory (and the filter's rate blend), as the plan's.
    slice_t_s : ndarray
        The coefficient slices along the trajectory.
    grid_s : ndarray
        The plan's grid (``slice_t_s``, with 0 first when the trajectory starts later).
    t_s : ndarray
        The sample instants.
    schedule : GainSchedule
        With yaw and roll columns (``lvctl schedule --axes all``).
    sample_time_s : float
    n_modes : int or None
    slosh : bool
    n_sub : int
        RK4 steps per part of a period (the pitch flight's).
    pad : bool
        Whether ``grid_s`` starts with the pad's column.
    roll_filter : {"forward", "none"}
    channels, forward : optional
        The pitch law's digital filters (the yaw law's; the roll law's forward filter).
    schedule_path : str
        For messages.
    compile : bool
        Compile the period function once into the kernel cache (as the pitch flight's);
        False, or ``LVCTL_COMPILE_KERNELS=0``: CasADi's virtual machine.

    Returns
    -------
    LateralPlan

    References
    ----------
    Mori (1999), eq. 6-8; Greensite (1970), ch. 2; Durham (1993).
    """
    if roll_filter not in ROLL_FILTERS:
        raise InputError(f"FlightOptions: roll_filter = {roll_filter!r} is not one of "
                         f"{list(ROLL_FILTERS)}")
    require_three_axes(vehicle, slice_t_s, schedule, schedule_path)
    yv = yaw_plane(vehicle)
    sd = slice_data(yv, slice_t_s, n_modes=n_modes, slosh=slosh, loads=True)
    fm = flex_model_for(sd)
    idx = parameter_index(fm.n_modes, fm.n_slosh, fm.n_loads)
    P = _ratio_rows(pack_parameters(sd), idx, np.asarray(sd.normal_force_slope_N),
                    np.asarray(sd.thrust_N))
    Pr, rsd = roll_parameters(vehicle, slice_t_s)
    Pr = Pr.copy()
    Pr[2] = Pr[2] / np.maximum(np.asarray(rsd.thrust_N), 1e-9)  # T_c r_bar per unit thrust
    Pr[1] = 0.0
    if pad:
        P = np.concatenate([P[:, :1], P], axis=1)
        Pr = np.concatenate([Pr[:, :1], Pr], axis=1)
    D = float(vehicle.geometry.diameter_m)
    S = float(vehicle.geometry.reference_area_m2)
    clp = S * D**2 * float(vehicle.aero.clp_per_rad) / 2.0
    t_lo, t_hi = float(np.min(schedule.t_s)), float(np.max(schedule.t_s))
    tc = np.clip(t_s, t_lo, t_hi)
    yg = gain_matrix(schedule.for_axis("yaw"), tc)
    rg = gain_matrix(schedule.for_axis("roll"), tc)
    T = float(sample_time_s)
    ident = digital_filter(None, T)[1:]
    fwd = forward if forward is not None else ident
    stage_of = np.array([vehicle.stage_index(float(t)) for t in t_s], dtype=int)
    mixers = {int(i): engine_mixer(vehicle, int(i)) for i in np.unique(stage_of)}
    loads = tuple(n for n in fm.output_names if n.startswith("M_"))
    return LateralPlan(flex=fm, index=idx, P=P, roll_P=Pr, clp_factor_m3=clp,
                       grid_s=np.asarray(grid_s, dtype=float), yaw_gains=yg, roll_gains=rg,
                       yaw_channels=dict(channels or {}), yaw_forward=fwd,
                       roll_forward=fwd if roll_filter == "forward" else ident,
                       mixers=mixers, stage_of_sample=stage_of,
                       period=_period(fm, int(n_sub), compile), load_names=loads,
                       roll_filter=roll_filter)


_MEMO: dict = {}


def _period(fm: FlexModel, n_sub: int, compile: bool) -> ca.Function:
    """The period function, compiled and cached on disk when possible (else the VM's)."""
    structure = (fm.n_modes, fm.n_slosh, fm.n_loads, tuple(fm.state_names),
                 tuple(fm.output_names), int(n_sub))
    if ("vm", structure) not in _MEMO:
        _MEMO[("vm", structure)] = _lateral_period(fm, n_sub)
    f = _MEMO[("vm", structure)]
    if not compile or os.environ.get("LVCTL_COMPILE_KERNELS", "1") == "0":
        return f
    h = hashlib.sha256(repr(structure).encode())
    here = Path(__file__).resolve().parent
    for src in (here / "lateral.py", here.parent / "models" / "flex.py",
                here.parent / "models" / "roll.py"):
        h.update(src.read_bytes())
    key = f"lateral_{h.hexdigest()[:20]}"
    if ("lib", key) in _MEMO:
        return _MEMO[("lib", key)]
    folder = cache_dir()
    lib, out, why = folder / f"lvk_{key}.so", None, ""
    try:
        folder.mkdir(parents=True, exist_ok=True, mode=0o700)
        why = folder_problem(folder)
    except OSError as exc:
        why = f"cannot create the kernel cache {folder} ({exc.strerror})"
    if not why:
        funcs = load_library(lib, ["lateral_period"]) if lib.exists() else None
        if funcs is None:
            note(f"compiling the yaw and roll flight model once into {folder}")
            built, why = compile_functions([f], key, folder)
            funcs = load_library(built, ["lateral_period"]) if built is not None else None
        out = None if funcs is None else funcs["lateral_period"]
    if out is None:
        note(f"{why or 'the compiled yaw and roll model did not load'}: it runs in "
             "CasADi's virtual machine (same results, slower)")
        out = f
    _MEMO[("lib", key)] = out
    return out


def _lateral_period(fm: FlexModel, n_sub: int) -> ca.Function:
    """One control period of the yaw plane and the roll axis (RK4, ``n_sub`` steps a part).

    ``(xy, xr, cy_a, cy_b, cr_a, cr_b, phi, aw, Ld, py0, py1, pr0, pr1, T, rate_lim, live0,
    live1) -> (xy_next, yy1, xr_next, yr1)``: the commands are ``c_a`` for the first
    fraction ``phi`` of the period and ``c_b`` after it (the computation delay); the
    parameters ``p`` and the actuators' ``live`` (0: stuck) linear over the period; the
    wind angle ``aw`` (its tangent) and the roll torque ``Ld`` held; the actuators' rates
    limited at ``rate_lim`` as the pitch flight's (no wind-up: ``servo_rates``,
    ``project_servo``).
    """
    nxy = len(fm.state_names)
    rf, rh, _ = roll_model()
    xy, xr = ca.SX.sym("xy", nxy), ca.SX.sym("xr", 5)
    cya, cyb, cra, crb, phi, aw, Ld, T, rl, l0, l1 = (ca.SX.sym(n) for n in (
        "cy_a", "cy_b", "cr_a", "cr_b", "phi", "aw", "Ld", "T", "rate_lim", "live0", "live1"))
    py0, py1 = ca.SX.sym("py0", fm.n_par), ca.SX.sym("py1", fm.n_par)
    pr0, pr1 = ca.SX.sym("pr0", 7), ca.SX.sym("pr1", 7)

    def rhs(x_y, x_r, cy, cr, s):
        p_y, p_r, live = py0 + s * (py1 - py0), pr0 + s * (pr1 - pr0), l0 + s * (l1 - l0)
        dy = fm.f(x_y, ca.vertcat(cy, aw), p_y)
        dy = ca.vertcat(dy[:nxy - 3],
                        servo_rates(x_y[nxy - 2], dy[nxy - 2], dy[nxy - 1], rl) * live)
        dr = rf(x_r, ca.vertcat(cr, Ld), p_r)
        dr = ca.vertcat(dr[:2], servo_rates(x_r[3], dr[3], dr[4], rl) * live)
        return dy, dr

    def rk4(x_y, x_r, s0, s1, cy, cr):
        hs = (s1 - s0) / n_sub
        for k in range(n_sub):
            a, h = s0 + k * hs, hs * T
            k1 = rhs(x_y, x_r, cy, cr, a)
            k2 = rhs(x_y + 0.5 * h * k1[0], x_r + 0.5 * h * k1[1], cy, cr, a + 0.5 * hs)
            k3 = rhs(x_y + 0.5 * h * k2[0], x_r + 0.5 * h * k2[1], cy, cr, a + 0.5 * hs)
            k4 = rhs(x_y + h * k3[0], x_r + h * k3[1], cy, cr, a + hs)
            x_y = project_servo(x_y + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]),
                                nxy - 2, rl)
            x_r = project_servo(x_r + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]), 3, rl)
        return x_y, x_r

    ya, ra = rk4(xy, xr, 0.0, phi, cya, cra)
    yn, rn = rk4(ya, ra, phi, 1.0, cyb, crb)
    yy1 = fm.h(yn, ca.vertcat(cyb, aw), py1)
    yr1 = rh(rn, ca.vertcat(crb, Ld), pr1)
    ins = [xy, xr, cya, cyb, cra, crb, phi, aw, Ld, py0, py1, pr0, pr1, T, rl, l0, l1]
    names = ["xy", "xr", "cy_a", "cy_b", "cr_a", "cr_b", "phi", "aw", "Ld", "py0", "py1",
             "pr0", "pr1", "T", "rate_lim", "live0", "live1"]
    return ca.Function("lvk_lateral_period", ins, [yn, yy1, rn, yr1], names,
                       ["xy_next", "yy1", "xr_next", "yr1"])
