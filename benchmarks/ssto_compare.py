"""Side-by-side SSTO benchmark: lvctl (CasADi Opti + IPOPT) against dymos (SLSQP).

The problem is dymos's SSTO Earth example (``dymos/examples/ssto``): flat Earth,
exponential atmosphere, constant thrust, minimum time from rest to y = 185 km with
vx = 7796.6961 m/s and vy = 0, pitch angle theta the control. Both sides use the same
transcription, so they solve the same NLP (181 variables, 171 constraints at 10
segments of order 3):

* compressed Radau pseudospectral collocation, ``n_segments`` equal segments of
  ``order`` LGR nodes plus the segment end (:mod:`lvctl.trajectory.collocation`);
* the control at the LGR nodes, with value and rate continuity at segment boundaries
  (dymos's defaults for a control);
* the same bounds, boundary conditions, scaling references and initial guess.

The identity of the NLPs is checked, not assumed: at dymos's solution its own
collocation and continuity defects are compared with ours at the same point, and both
solutions are put into our constraints. Both times are wall times of one run each,
from building the problem to the solution (dymos's setup, coloring and report writing
included, as a user runs it); the optimiser-alone times are printed too.

The initial guess is the example's except for vx (0 to 7796.7 m/s instead of dymos's
default 1 m/s everywhere, which would also make vx(0) = 1 m/s) and vy (a hump peaking
at 1000 m/s instead of the example's [1e-6, 0]). With the example's vy, scipy's SLSQP
does not converge (iteration limit at 500 and 1000 iterations, 10 function evaluations
per iteration): the ODE's dynamic partial coloring is computed at the initial guess,
where vy is almost 0, so the drag terms d(vydot)/dvy and d(vydot)/dy fall below its
sparsity tolerance and are dropped from the Jacobian, and OpenMDAO's check_totals (cs)
shows wrong collocation-defect derivatives. With dense complex-step partials instead of
the coloring, SLSQP converges from the example's guess in 91 iterations, the same count
as scipy's SLSQP on our CasADi NLP with exact derivatives. The hump keeps dymos's
coloring (and so its speed) and gives the same guess to both sides.

Run: ``.venv/bin/python benchmarks/ascent.py --ssto-only``.
"""

from __future__ import annotations

import contextlib
import io
import os
import tempfile
import time
import warnings
from dataclasses import dataclass

import casadi as ca
import numpy as np

from lvctl.trajectory.collocation import radau_grid

__all__ = ["SstoResult", "ssto_lvctl", "ssto_dymos", "compare"]

# dymos SSTO Earth example constants (dymos/examples/ssto/launch_vehicle_ode.py)
G = 9.80665
RHO_REF = 1.225
H_SCALE = 8.44e3
CDA = 0.5 * 7.069
THRUST = 2.1e6
ISP = 265.2
M0 = 117_000.0
Y_F, VX_F = 1.85e5, 7796.6961
X0 = np.array([0.0, 0.0, 0.0, 1e-6, M0])  # x, y, vx, vy, m at lift-off (fixed)
REF = np.array([1e5, 1e5, 1e3, 1e3, 1e3])  # state ref (dymos example)
DEFECT_REF = np.array([1e4, 1e4, 1e3, 1e3, 1e2])  # defect_ref (dymos example)
THETA_MAX = 1.57
# vy guess (m/s at 0, T/2, T): not the example's [1e-6, 0], whose near-zero vy makes
# the ODE's dynamic partial coloring drop d(vydot)/dy and d(vydot)/dvy (see compare())
VY_GUESS = (1e-6, 1000.0, 0.0)
STATES = ("x", "y", "vx", "vy", "m")


@dataclass(frozen=True)
class SstoResult:
    """One solve of the SSTO problem.

    Attributes
    ----------
    t_f_s : float
        Optimal final time (the objective).
    wall_s : float
        Wall time from building the problem to the solution.
    status : str
        Solver status.
    iterations : int
        Optimiser iterations.
    states : numpy.ndarray
        ``(5, n_nodes)`` states at the state nodes.
    theta_rad : numpy.ndarray
        Control at the LGR nodes (segment by segment).
    solver_s : float
        Time in the optimiser (``Opti.solve``: CasADi builds the IPOPT problem and
        solves it; dymos: the driver's run time).
    """

    t_f_s: float
    wall_s: float
    status: str
    iterations: int
    states: np.ndarray
    theta_rad: np.ndarray
    solver_s: float = float("nan")


def _ode(x, theta):
    rho = RHO_REF * ca.exp(-x[1] / H_SCALE)
    return ca.vertcat(x[2], x[3],
                      (THRUST * ca.cos(theta) - 0.5 * CDA * rho * x[2] ** 2) / x[4],
                      (THRUST * ca.sin(theta) - 0.5 * CDA * rho * x[3] ** 2) / x[4] - G,
                      -THRUST / (G * ISP))


def _initial_guess(grid):
    """Return the dymos example's guess: linear in time, vx from 0 to VX_F, vy a hump."""
    s = grid.fraction
    z = np.zeros((5, s.size))
    z[0] = 1.15e5 * s
    z[1] = 1.85e5 * s
    z[2] = VX_F * s
    z[3] = np.interp(s, [0.0, 0.5, 1.0], VY_GUESS)
    z[4] = M0 + (1163.0 - M0) * s
    col = np.concatenate([s[k * grid.order:(k + 1) * grid.order]
                          for k in range(grid.n_segments)])
    return z, 1.5 + (-0.76 - 1.5) * col, 150.0


class _Nlp:
    """The Radau NLP in CasADi: defects and continuity as functions of (X, U, T)."""

    def __init__(self, n_segments: int, order: int):
        g = radau_grid(n_segments, order)
        self.grid = g
        n_col = n_segments * order
        # D_big maps the state nodes (columns of X) to d/dtau at every LGR node
        d_big = np.zeros((g.n_nodes, n_col))
        for k in range(n_segments):
            d_big[g.segment_columns(k), k * order:(k + 1) * order] = g.state_diff.T
        self.d_big = ca.DM(d_big)
        x, th = ca.SX.sym("x", 5), ca.SX.sym("theta")
        self.f = ca.Function("f", [x, th], [_ode(x, th)]).map(n_col)
        X, U, T = ca.MX.sym("X", 5, g.n_nodes), ca.MX.sym("U", 1, n_col), ca.MX.sym("T")
        self.defects = ca.Function("defects", [X, U, T], [self._defects(X, U, T)])
        self.continuity = ca.Function("continuity", [U], list(self._continuity(U)))

    def _defects(self, X, U, T):
        """Collocation defects ``D x - (dt/dtau) f`` (physical units, like dymos)."""
        g = self.grid
        rates = self.f(X[:, :-1], U)  # the LGR nodes are the first `order` of each segment
        return ca.mtimes(X, self.d_big) - g.dt_dtau_per_duration * T * rates

    def _continuity(self, U):
        """Control value and d/dtau jumps at the interior segment boundaries."""
        g = self.grid
        Us = ca.reshape(U, g.order, g.n_segments)  # column k: segment k
        end_v = ca.mtimes(ca.DM(g.control_interp[-1:]), Us)
        end_r = ca.mtimes(ca.DM(g.control_diff[-1:]), Us)
        start_r = ca.mtimes(ca.DM(g.control_diff[:1]), Us)
        return (Us[0, 1:] - end_v[0, :-1]), (start_r[0, 1:] - end_r[0, :-1])


def ssto_lvctl(n_segments: int = 10, order: int = 3, *, tol: float = 1e-10) -> SstoResult:
    """Solve the SSTO problem with CasADi Opti and IPOPT on the Radau grid.

    Parameters
    ----------
    n_segments, order : int
        Radau grid (dymos's ``num_segments`` and ``order``).
    tol : float
        IPOPT tolerance.

    Returns
    -------
    SstoResult
        Optimum, wall time and solver statistics (``solver_s``: IPOPT alone).
    """
    t0 = time.perf_counter()
    nlp = _Nlp(n_segments, order)
    g = nlp.grid
    n_col = g.n_segments * g.order
    opti = ca.Opti()
    Zf = opti.variable(5, g.n_nodes - 1)  # scaled states; the initial node is fixed
    U = opti.variable(1, n_col)
    Tr = opti.variable()  # duration / 100
    X = ca.horzcat(ca.DM(X0), Zf * ca.DM(REF))
    T = 100.0 * Tr
    opti.minimize(Tr)
    opti.subject_to(nlp.defects(X, U, T) / ca.DM(DEFECT_REF) == 0)
    dv, dr = nlp.continuity(U)
    opti.subject_to(dv == 0)
    opti.subject_to(dr == 0)
    opti.subject_to(Zf[1, -1] == Y_F / REF[1])
    opti.subject_to(Zf[2, -1] == VX_F / REF[2])
    opti.subject_to(Zf[3, -1] == 0.0)
    opti.subject_to(opti.bounded(-THETA_MAX, U, THETA_MAX))
    opti.subject_to(opti.bounded(0.1, Tr, 5.0))
    z, th, t_guess = _initial_guess(g)
    opti.set_initial(Zf, z[:, 1:] / REF[:, None])
    opti.set_initial(U, th)
    opti.set_initial(Tr, t_guess / 100.0)
    opti.solver("ipopt", {"expand": True, "print_time": False},
                {"print_level": 0, "sb": "yes", "tol": tol})
    t_solve = time.perf_counter()
    try:
        sol = opti.solve()
    except RuntimeError:  # report IPOPT's status and its last iterate, do not hide it
        sol = opti.debug
    t_solve = time.perf_counter() - t_solve
    stats = opti.stats()
    wall = time.perf_counter() - t0
    return SstoResult(t_f_s=100.0 * float(sol.value(Tr)), wall_s=wall,
                      status=str(stats["return_status"]), iterations=int(stats["iter_count"]),
                      solver_s=t_solve,
                      states=np.asarray(sol.value(X)), theta_rad=np.atleast_1d(sol.value(U)))


def _dymos_problem(om, dm, ode_class, n_segments, order, maxiter, tol, coloring_tol):
    p = om.Problem(model=om.Group(), name="lvctl_ssto")
    p.driver = om.ScipyOptimizeDriver(optimizer="SLSQP", tol=tol, maxiter=maxiter, disp=False)
    if coloring_tol is not None:
        p.driver.declare_coloring(tol=coloring_tol)
    traj = dm.Trajectory()
    phase = dm.Phase(ode_class=ode_class,
                     transcription=dm.Radau(num_segments=n_segments, order=order,
                                            compressed=True))
    traj.add_phase("phase0", phase)
    p.model.add_subsystem("traj", traj)
    phase.set_time_options(fix_initial=True, duration_bounds=(10, 500), duration_ref=100.0)
    for name, ref, dref in zip(STATES, REF, DEFECT_REF, strict=True):
        phase.add_state(name, fix_initial=True, ref=ref, defect_ref=dref,
                        rate_source=f"{name}dot")
    phase.add_control("theta", units="rad", lower=-THETA_MAX, upper=THETA_MAX,
                      targets=["theta"])
    phase.add_parameter("thrust", units="N", opt=False, val=THRUST, targets=["thrust"])
    phase.add_boundary_constraint("y", loc="final", equals=Y_F, linear=True)
    phase.add_boundary_constraint("vx", loc="final", equals=VX_F)
    phase.add_boundary_constraint("vy", loc="final", equals=0)
    phase.add_objective("time", loc="final", scaler=0.01)
    p.model.linear_solver = om.DirectSolver()
    p.setup(check=False)
    phase.set_time_val(initial=0.0, duration=150.0)
    phase.set_state_val("x", [0, 1.15e5])
    phase.set_state_val("y", [0, 1.85e5])
    phase.set_state_val("vx", [0, VX_F])  # the example leaves vx at 1 (so vx(0) = 1 m/s)
    phase.set_state_val("vy", VY_GUESS, time_vals=[0.0, 75.0, 150.0])
    phase.set_state_val("m", [M0, 1163])
    phase.set_control_val("theta", [1.5, -0.76])
    phase.set_parameter_val("thrust", 2.1, units="MN")
    return p


def ssto_dymos(n_segments: int = 10, order: int = 3, *, maxiter: int = 500,
               tol: float = 1e-10, coloring_tol: float | None = 1e-12,
               ) -> tuple[SstoResult, dict] | None:
    """Solve the same problem with dymos (Radau) and scipy's SLSQP.

    Parameters
    ----------
    n_segments, order : int
        Radau grid.
    maxiter : int
        SLSQP iteration limit.
    tol : float
        SLSQP ``ftol``.
    coloring_tol : float or None
        Tolerance of OpenMDAO's total-derivative coloring; None: no coloring.

    Returns
    -------
    (SstoResult, dict) or None
        The solve and dymos's own defects at its solution (``"defects:<state>"`` in
        physical units, ``"controls"``, ``"control_rates"`` continuity); None if dymos
        is not installed.
    """
    try:
        # OpenMDAO's deprecation notices on import (it installs its own warning filters)
        with warnings.catch_warnings(), contextlib.redirect_stderr(io.StringIO()):
            warnings.simplefilter("ignore")
            import dymos as dm
            import openmdao.api as om
            from dymos.examples.ssto.launch_vehicle_ode import LaunchVehicleODE
    except ImportError:
        return None
    cwd = os.getcwd()
    with tempfile.TemporaryDirectory(prefix="lvctl_dymos_") as tmp, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        os.chdir(tmp)  # dymos/OpenMDAO write reports and coloring files to the cwd
        log = io.StringIO()  # and print coloring reports: kept out of the benchmark output
        try:
            with contextlib.redirect_stdout(log):
                t0 = time.perf_counter()
                p = _dymos_problem(om, dm, LaunchVehicleODE, n_segments, order, maxiter,
                                   tol, coloring_tol)
                done = dm.run_problem(p, run_driver=True, simulate=False)
                wall = time.perf_counter() - t0
        finally:
            os.chdir(cwd)
    res = getattr(p.driver, "_scipy_optimize_result", None)
    ok = bool(getattr(done, "success", False)) and bool(getattr(res, "success", False))
    pre = "traj.phase0."
    out = {f"defects:{s}": p.get_val(f"{pre}collocation_constraint.defects:{s}").ravel()
           for s in STATES}
    out["controls"] = p.get_val(f"{pre}continuity_comp.defect_controls:theta").ravel()
    out["control_rates"] = p.get_val(
        f"{pre}continuity_comp.defect_control_rates:theta_rate").ravel()
    out["message"] = str(getattr(res, "message", ""))
    out["driver_s"] = float(getattr(getattr(p.driver, "result", None), "runtime", np.nan))
    states = np.vstack([p.get_val(f"{pre}states:{s}").ravel() for s in STATES])
    result = SstoResult(t_f_s=float(p.get_val(f"{pre}t_duration")[0]), wall_s=wall,
                        status="converged" if ok else "failed",
                        iterations=int(getattr(res, "nit", -1)), states=states,
                        theta_rad=p.get_val(f"{pre}controls:theta").ravel(),
                        solver_s=out["driver_s"])
    return result, out


def _scaled_violation(nlp: _Nlp, res: SstoResult) -> float:
    """Largest constraint violation of a solution in our NLP, scaled as both sides scale."""
    d = np.asarray(nlp.defects(res.states, res.theta_rad[None, :], res.t_f_s))
    v, r = (np.asarray(c).ravel() for c in nlp.continuity(res.theta_rad[None, :]))
    end = res.states[:, -1]
    bc = np.array([(end[1] - Y_F) / REF[1], (end[2] - VX_F) / REF[2], end[3] / REF[3]])
    ic = (res.states[:, 0] - X0) / REF
    return float(np.max(np.abs(np.concatenate(
        [(d / DEFECT_REF[:, None]).ravel(), v, r * nlp.grid.n_segments, bc, ic]))))


def compare(n_segments: int = 10, order: int = 3) -> dict | None:
    """Run both sides once and print times, ratio, optima and the NLP identity check.

    Parameters
    ----------
    n_segments, order : int
        Radau grid of both sides.

    Returns
    -------
    dict or None
        The printed numbers; None if dymos is not installed.
    """
    n_nodes = n_segments * order + 1
    n_var = 5 * (n_nodes - 1) + n_segments * order + 1
    n_con = 5 * n_segments * order + 2 * (n_segments - 1) + 3
    print(f"grid (both): compressed Radau, {n_segments} segments x order {order}, "
          f"{n_nodes} state nodes; NLP {n_var} variables, {n_con} constraints")
    lv = ssto_lvctl(n_segments, order)
    print(f"lvctl (CasADi Opti + IPOPT): t_f = {lv.t_f_s:.9f} s in {lv.wall_s:.3f} s "
          f"(IPOPT {lv.solver_s:.3f} s; {lv.status}, {lv.iterations} iterations)")
    out = ssto_dymos(n_segments, order)
    if out is None:
        print("dymos is not installed (optional: .venv/bin/pip install dymos): skipped")
        return None
    dy, dd = out
    print(f"dymos (Radau + scipy SLSQP):  t_f = {dy.t_f_s:.9f} s in {dy.wall_s:.3f} s "
          f"(driver {dy.solver_s:.3f} s; {dy.status}: {dd['message']}, "
          f"{dy.iterations} iterations)")
    nlp = _Nlp(n_segments, order)
    ours = np.asarray(nlp.defects(dy.states, dy.theta_rad[None, :], dy.t_f_s))
    theirs = np.vstack([dd[f"defects:{s}"] for s in STATES])
    v, r = (np.asarray(c).ravel() for c in nlp.continuity(dy.theta_rad[None, :]))
    same = max(float(np.max(np.abs((ours - theirs) / DEFECT_REF[:, None]))),
               float(np.max(np.abs(v - dd["controls"]))),
               float(np.max(np.abs(r * n_segments - dd["control_rates"]))))
    print(f"same NLP: at dymos's solution our defects and continuity constraints minus "
          f"dymos's own = {same:.1e} at most (scaled)")
    print(f"largest scaled constraint violation: lvctl {_scaled_violation(nlp, lv):.1e}, "
          f"dymos {_scaled_violation(nlp, dy):.1e}")
    ratio = dy.wall_s / lv.wall_s
    rel = abs(lv.t_f_s - dy.t_f_s) / abs(dy.t_f_s)
    print(f"ratio dymos / lvctl: {ratio:.1f} x (target >= 20 x: "
          f"{'met' if ratio >= 20 else 'NOT met'}); optimum relative difference "
          f"{rel:.1e} (target 1e-4: {'met' if rel <= 1e-4 else 'NOT met'})")
    print(f"optimiser alone (SLSQP driver / IPOPT): {dy.solver_s / lv.solver_s:.1f} x")
    return {"t_lvctl_s": lv.wall_s, "t_dymos_s": dy.wall_s, "ratio": ratio,
            "t_f_lvctl_s": lv.t_f_s, "t_f_dymos_s": dy.t_f_s, "relative_difference": rel,
            "same_nlp": same, "status_lvctl": lv.status, "status_dymos": dy.status}
