"""Demo step: the gain schedule, exported to CSV."""

from __future__ import annotations

import numpy as np

from lvctl.cli._demo.common import Context, StepResult

__all__ = ["schedule"]


def schedule(ctx: Context) -> StepResult:
    """Design the gain schedule along the trajectory; write CSV and plot.

    The targets are those the shipped bending filter was co-designed with (its
    ``[schedule]`` table, ``lvctl codesign``); without one, drift-minimum at
    omega_c 0.8 rad/s, zeta_c 0.5.
    """
    from lvctl.autopilot import design_schedule, rigid_coefficients
    from lvctl.plot.autopilot import plot_schedule

    v = ctx.products["vehicle"]
    traj = ctx.products.get("trajectory")
    src = traj if traj is not None else v.nominal
    t_tab = np.asarray(src.t_s, dtype=float)
    n = 40 if ctx.fast else 150
    t = np.linspace(max(t_tab[0], 1.0), min(t_tab[-1], v.controlled_end_s), n)  # steered flight
    tg = ctx.products["design_filter"].schedule  # the vehicle's own design (step "design")
    if tg is not None:
        law = tg.law
        sched = tg.design(v, t, trajectory=traj)
        what = (f"{law} law, targets co-designed with the bending filter (its [schedule]: "
                f"omega_c {min(tg.omega_c_rad_s):.2f}-{max(tg.omega_c_rad_s):.2f} rad/s, "
                f"zeta_c {min(tg.zeta_c):.2f}-{max(tg.zeta_c):.2f})")
    else:
        law = "drift-minimum"
        sched = design_schedule(rigid_coefficients(v, traj, t), omega_c=0.8, zeta_c=0.5, law=law,
                                accelerometer_station_m=v.sensors.accelerometer_m)
        what = "drift-minimum law (Mori eq. 21), targets omega_c = 0.8 rad/s, zeta_c = 0.5"
    csv = ctx.path("autopilot", "gains.csv")
    sched.to_csv(csv)
    png = ctx.path("autopilot", "gains.png")
    plot_schedule(sched, png)
    ctx.products["schedule"] = sched
    dev = sched.deviations()
    k = [0, n // 2, n - 1]
    rows = ["| t [s] | a0 | a1 [s] | g2 [s^2/m] | omega [rad/s] | zeta | drift root [1/s] |",
            "|---|---|---|---|---|---|---|"]
    for i in k:
        rows.append(f"| {sched.t_s[i]:.1f} | {sched.a0[i]:.4f} | {sched.a1_s[i]:.4f} | "
                    f"{sched.g2_s2_per_m[i]:.5f} | {sched.omega_rad_s[i]:.4f} | "
                    f"{sched.zeta[i]:.4f} | {sched.drift_root_rad_s[i]:.2e} |")
    how = ("the slice designs (unfitted, as co-designed)" if tg is not None else
           "fitted with cvxpy (piecewise linear, bounded slope and curvature)")
    lines = [f"{what[0].upper()}{what[1:]}, at {n} slices, {how}.", ""] + rows + [
        "", f"Fitted gains against the targets: omega within {100 * dev['omega_rel']:.2f} %, "
        f"zeta within {dev['zeta']:.4f}, largest drift root {dev['drift_root_max_rad_s']:.2e} 1/s."]
    return StepResult(
        name="Autopilot gain schedule", lines=tuple(lines),
        files=(ctx.rel(csv), ctx.rel(png)),
        summary=(("gain schedule", f"{law}, {n} slices -> autopilot/gains.csv"),
                 ("a0 / a1 at max q", _at_max_q(sched, src)),
                 ("schedule omega error (max)", f"{100 * dev['omega_rel']:.2f} %")),
    )


def _at_max_q(sched, traj) -> str:
    q = np.asarray(traj.q_Pa, dtype=float) if getattr(traj, "q_Pa", None) is not None else None
    t = float(np.asarray(traj.t_s)[int(np.argmax(q))]) if q is not None else float(
        sched.t_s[len(sched.t_s) // 2])
    g = sched.at(t)
    a0, a1 = float(np.atleast_1d(g.a0)[0]), float(np.atleast_1d(g.a1_s)[0])
    return f"{a0:.3f} / {a1:.3f} s at {t:.1f} s"
