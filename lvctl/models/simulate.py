"""Nonlinear time-varying reference simulation of the flexible vehicle.

The same CasADi model as the linear analyses (:mod:`lvctl.models.flex`), with its
nonlinear kinematics (``sin(theta)``, ``sin(beta)``, ``atan`` of the drift), the
actuator position and rate limits, and coefficients that vary along the trajectory
(interpolated between slices), integrated with a compiled fixed-step Runge-Kutta
scheme. An optional linear controller (a ``control.StateSpace`` from named model
outputs to ``beta_cmd``) closes the loop.

References
----------
.. [1] Sleeper (1966), pp. 9-13: nonlinear planar equations, engine limits.
.. [2] Baron (1961): time-varying against frozen coefficients.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import casadi as ca
import control
import numpy as np

from lvctl.core.options import require_int, require_real, resolve_options
from lvctl.errors import InputError
from lvctl.models.flex import pack_parameters
from lvctl.models.linearize import flex_model_for
from lvctl.models.slices import slice_data

__all__ = ["FlexSimOptions", "SimulationResult", "simulate_flex"]


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """Time histories of a flexible-vehicle simulation.

    Attributes
    ----------
    t_s : ndarray, shape (n,)
    states : ndarray, shape (n, nx)
    outputs : dict of str to ndarray
        Every model output (``theta_gyro``, ``a_acc``, ``alpha``, ``beta``, ``M_<station>``,
        ...) and ``beta_cmd``, ``alpha_w``.
    state_names : tuple of str
    """

    t_s: np.ndarray
    states: np.ndarray
    outputs: dict
    state_names: tuple[str, ...]


@dataclass(frozen=True)
class FlexSimOptions:
    """Options of :func:`simulate_flex` (all keyword, all optional).

    Attributes
    ----------
    n_modes : int, optional
        Bending modes kept (default: the vehicle's).
    slosh : bool
        Keep the slosh masses.
    frozen_at_s : float, optional
        Freeze every coefficient at this flight time (Baron's frozen-coefficient
        comparison) instead of letting them vary along the trajectory.
    coefficient_step_s : float
        Spacing of the slices between which coefficients are interpolated.
    limits : bool
        Apply the actuator's position and rate limits.
    method : {"rk4", "cvodes"}
        Compiled fixed-step Runge-Kutta (inputs and coefficients linear over a step),
        or a ``casadi.integrator`` with SUNDIALS CVODES (variable-step BDF, inputs
        and coefficients held at their step-midpoint values).
    """

    n_modes: int | None = None
    slosh: bool = True
    frozen_at_s: float | None = None
    coefficient_step_s: float = 1.0
    limits: bool = True
    method: str = "rk4"

    def __post_init__(self):
        if self.method not in ("rk4", "cvodes"):
            raise InputError(f"simulate_flex: method must be 'rk4' or 'cvodes', got "
                             f"{self.method!r}")
        require_real("simulate_flex", "coefficient_step_s", self.coefficient_step_s, lo=0.0,
                     strict=True)
        if self.n_modes is not None:
            require_int("simulate_flex", "n_modes", self.n_modes, 0)


def simulate_flex(
    vehicle,
    t_s,
    *,
    alpha_w: Callable[[np.ndarray], np.ndarray] | np.ndarray | None = None,
    controller: control.StateSpace | None = None,
    beta_cmd: Callable[[np.ndarray], np.ndarray] | np.ndarray | None = None,
    trajectory=None,
    options: FlexSimOptions | None = None,
    **changes,
) -> SimulationResult:
    """Simulate the nonlinear flexible vehicle on a fixed time grid.

    Parameters
    ----------
    vehicle : lvctl.Vehicle
        The vehicle.
    t_s : array_like
        Uniform time grid (the integration step is its spacing).
    alpha_w : callable or array, optional
        Wind angle of attack at the grid times (default zero).
    controller : control.StateSpace, optional
        Continuous linear controller; its inputs are model output names (e.g.
        ``theta_gyro``, ``q_gyro``, ``a_acc``), its single output is ``beta_cmd``.
        Integrated with the same scheme as the vehicle.
    beta_cmd : callable or array, optional
        Open-loop command added to the controller's output.
    trajectory : object, optional
        Trajectory for the coefficients (default the vehicle's nominal).
    options : FlexSimOptions, optional
        Modes, slosh, frozen coefficients, coefficient spacing, limits, integrator.
    **changes
        Fields of :class:`FlexSimOptions` overriding ``options``.

    Returns
    -------
    SimulationResult
    """
    o = resolve_options(FlexSimOptions, options, changes, where="simulate_flex")
    n_modes, slosh, frozen_at_s = o.n_modes, o.slosh, o.frozen_at_s
    coefficient_step_s, limits, method = o.coefficient_step_s, o.limits, o.method
    t = np.asarray(t_s, dtype=float)
    if t.ndim != 1 or t.size < 2 or np.any(np.diff(t) <= 0):
        raise InputError("simulate_flex: t_s must be an increasing 1-D grid of >= 2 points")
    dt = float(t[1] - t[0])
    if not np.allclose(np.diff(t), dt, rtol=1e-9, atol=1e-12):
        raise InputError("simulate_flex: t_s must be uniformly spaced")
    n = t.size
    aw = _signal(alpha_w, t, "alpha_w")
    bc = _signal(beta_cmd, t, "beta_cmd")
    if frozen_at_s is not None:
        grid = np.array([float(frozen_at_s)])
    else:
        grid = np.unique(np.concatenate([
            np.arange(t[0], t[-1], coefficient_step_s), [t[-1]]]))
    sd = slice_data(vehicle, grid, trajectory=trajectory, n_modes=n_modes, slosh=slosh)
    fm = flex_model_for(sd)
    P = pack_parameters(sd)
    if frozen_at_s is not None:
        Pt = np.repeat(P, n, axis=1)
    else:
        Pt = np.stack([np.interp(t, grid, row) for row in P])
    nx = len(fm.state_names)
    # controller
    if controller is not None:
        ctl = controller
        names = list(ctl.input_labels)
        missing = [nm for nm in names if nm not in fm.output_names]
        if missing:
            raise InputError(f"controller inputs {missing} are not model outputs "
                             f"{list(fm.output_names)}")
        idx = [fm.output_names.index(nm) for nm in names]
        Ac, Bc, Cc, Dc = (np.asarray(m, dtype=float) for m in (ctl.A, ctl.B, ctl.C, ctl.D))
        if Dc.shape[0] != 1:
            raise InputError("controller must have one output (beta_cmd)")
    else:
        idx, Ac, Bc, Cc, Dc = [], np.zeros((0, 0)), np.zeros((0, 0)), np.zeros((1, 0)), None
    nc = Ac.shape[0]
    act = vehicle.actuator
    if method not in ("rk4", "cvodes"):
        raise InputError(f"simulate_flex: method must be 'rk4' or 'cvodes', got {method!r}")
    lims = (act.position_limit_rad if limits else None, act.rate_limit_rad_s if limits else None)
    step = (_rk4_step if method == "rk4" else _cvodes_step)(fm, idx, Ac, Bc, Cc, Dc, dt, *lims)
    X = np.zeros((n, nx + nc))
    Y = np.zeros((n, len(fm.output_names)))
    BC = np.zeros(n)
    xk = np.zeros(nx + nc)
    aw_next = np.append(aw[1:], aw[-1])
    bc_next = np.append(bc[1:], bc[-1])
    P_next = np.concatenate([Pt[:, 1:], Pt[:, -1:]], axis=1)
    for k in range(n):
        X[k] = xk
        xn, yk, bk = step.call([xk, aw[k], aw_next[k], bc[k], bc_next[k], Pt[:, k], P_next[:, k]])
        Y[k] = np.asarray(yk).ravel()
        BC[k] = float(bk)
        xk = np.asarray(xn).ravel()
    outs = {name: Y[:, i] for i, name in enumerate(fm.output_names)}
    outs["beta_cmd"] = BC
    outs["alpha_w"] = aw
    return SimulationResult(t_s=t, states=X[:, :nx], outputs=outs, state_names=fm.state_names)


def _signal(sig, t: np.ndarray, name: str) -> np.ndarray:
    if sig is None:
        return np.zeros_like(t)
    v = np.asarray(sig(t) if callable(sig) else sig, dtype=float)
    if v.shape != t.shape or not np.all(np.isfinite(v)):
        raise InputError(f"simulate_flex: {name} must be finite with the shape of t_s {t.shape}")
    return v


def _rk4_step(fm, idx, Ac, Bc, Cc, Dc, dt, pos_lim, rate_lim, *, rhs_only=False):
    """Compiled RK4 step of vehicle plus controller.

    Inputs ``(x, aw0, aw1, bo0, bo1, p0, p1)`` at the step's start and end (the
    midpoint takes their mean); returns ``(x_next, y0, beta_cmd0)``.
    """
    nx = len(fm.state_names)
    nc = Ac.shape[0]
    xa = ca.SX.sym("x", nx + nc)
    aw0, aw1, bo0, bo1 = (ca.SX.sym(nm) for nm in ("aw0", "aw1", "bo0", "bo1"))
    p0, p1 = ca.SX.sym("p0", fm.n_par), ca.SX.sym("p1", fm.n_par)

    def rhs(xx, aw, bo, p):
        xv, xc = xx[:nx], xx[nx:]
        # the measurements do not depend on beta_cmd directly (only through the actuator)
        meas_all = fm.h(xv, ca.vertcat(0, aw), p)
        meas = ca.vertcat(*[meas_all[i] for i in idx]) if idx else ca.SX(0, 1)
        cmd = bo
        dxc = ca.SX(0, 1)
        if Dc is not None:
            cmd = cmd + ca.mtimes(ca.DM(Dc), meas)
            if nc:
                cmd = cmd + ca.mtimes(ca.DM(Cc), xc)
                dxc = ca.mtimes(ca.DM(Ac), xc) + ca.mtimes(ca.DM(Bc), meas)
        if pos_lim is not None:
            cmd = ca.fmin(ca.fmax(cmd, -pos_lim), pos_lim)
        dx = fm.f(xv, ca.vertcat(cmd, aw), p)
        if rate_lim is not None:
            # the gimbal angle integrates the rate-limited servo rate
            dx[nx - 3] = ca.fmin(ca.fmax(xv[nx - 2], -rate_lim), rate_lim)
        return ca.vertcat(dx, dxc), fm.h(xv, ca.vertcat(cmd, aw), p), cmd

    awm, bom, pm = 0.5 * (aw0 + aw1), 0.5 * (bo0 + bo1), 0.5 * (p0 + p1)
    if rhs_only:
        return rhs, (xa, aw0, aw1, bo0, bo1, p0, p1), (awm, bom, pm)
    k1, y, cmd = rhs(xa, aw0, bo0, p0)
    k2 = rhs(xa + dt / 2 * k1, awm, bom, pm)[0]
    k3 = rhs(xa + dt / 2 * k2, awm, bom, pm)[0]
    k4 = rhs(xa + dt * k3, aw1, bo1, p1)[0]
    xn = xa + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return ca.Function("flex_rk4", [xa, aw0, aw1, bo0, bo1, p0, p1], [xn, y, cmd])


def _cvodes_step(fm, idx, Ac, Bc, Cc, Dc, dt, pos_lim, rate_lim) -> ca.Function:
    """One step of ``dt`` by CVODES, same signature and outputs as :func:`_rk4_step`."""
    rhs, (xa, aw0, aw1, bo0, bo1, p0, p1), (awm, bom, pm) = _rk4_step(
        fm, idx, Ac, Bc, Cc, Dc, dt, pos_lim, rate_lim, rhs_only=True)
    u = ca.SX.sym("u", 2 + fm.n_par)
    dx = rhs(xa, u[0], u[1], u[2:])[0]
    F = ca.integrator("flex_cvodes", "cvodes", {"x": xa, "p": u, "ode": dx}, 0.0, dt,
                      {"abstol": 1e-10, "reltol": 1e-9})
    _, y, cmd = rhs(xa, aw0, bo0, p0)
    xn = F(x0=xa, p=ca.vertcat(awm, bom, pm))["xf"]
    return ca.Function("flex_cvodes_step", [xa, aw0, aw1, bo0, bo1, p0, p1], [xn, y, cmd])
