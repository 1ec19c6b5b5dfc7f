"""Demo step: the wind-biased zero-lift-turn pitch program."""

from __future__ import annotations

import numpy as np

from lvctl.cli._demo.common import Context, StepResult

__all__ = ["trajectory"]


def trajectory(ctx: Context) -> StepResult:
    """Optimise the pitch program with a design mean wind; write CSV and plot."""
    from lvctl.env.wind import example_ensemble
    from lvctl.models import TrajectoryTable
    from lvctl.plot.trajectory import plot_ascent
    from lvctl.trajectory import AscentOptions, nominal_trajectory, optimise_ascent

    v = ctx.products["vehicle"]
    if ctx.trajectory:
        return _given(ctx, v)
    wind = example_ensemble().mean()  # the design (monthly-mean) wind: synthetic example
    opts = AscentOptions(n_intervals=60 if ctx.fast else 100)
    sol = optimise_ascent(v, wind=wind, options=opts)
    csv = ctx.path("trajectory", "pitch.csv")
    sol.to_csv(csv, wind=(wind.altitude_m, wind.wind_m_s))
    png = ctx.path("trajectory", "pitch_program.png")
    plot_ascent(sol, path=png, title=f"{v.name}: zero-lift turn with the design mean wind")
    nom = nominal_trajectory(sol)
    ctx.products["trajectory"] = TrajectoryTable(
        t_s=np.asarray(nom["t_s"]), altitude_m=np.asarray(nom["altitude_m"]),
        speed_m_s=np.asarray(nom["speed_m_s"]), gamma_rad=np.asarray(nom["gamma_rad"]),
        mach=np.asarray(nom["mach"]), q_Pa=np.asarray(nom["q_Pa"]), path=str(csv))
    ctx.products["ascent"] = sol
    ctx.products["design_wind"] = (np.asarray(wind.altitude_m), np.asarray(wind.wind_m_s))
    f, tm = sol.final, sol.times
    q = np.asarray(nom["q_Pa"])
    k = int(np.argmax(q))
    lines = [
        f"Vertical rise, kick turn {tm['t_kick_s']:.2f}-{tm['t_kick_end_s']:.2f} s at "
        f"{np.degrees(sol.kick_rate_rad_s):.3f} deg/s, zero-lift turn (theta = gamma - alpha_w) "
        f"to {tm['t_zero_lift_end_s']:.1f} s, then free steering; IPOPT "
        f"{sol.stats.get('return_status')} in {sol.stats.get('iterations')} iterations.",
        "",
        f"Burnout at {f['t_s']:.2f} s: {f['altitude_m'] / 1e3:.2f} km, {f['speed_m_s']:.1f} m/s, "
        f"gamma {np.degrees(f['gamma_rad']):.2f} deg; max q {q[k]:,.0f} Pa at "
        f"{nom['t_s'][k]:.1f} s. The design mean wind is the mean of lvctl's synthetic "
        "example ensemble.",
    ]
    return StepResult(
        name="Pitch program", lines=tuple(lines), files=(ctx.rel(csv), ctx.rel(png)),
        summary=(("pitch program", f"kick at {tm['t_kick_s']:.1f} s, zero lift to "
                  f"{tm['t_zero_lift_end_s']:.0f} s -> trajectory/pitch.csv"),
                 ("burnout", f"{f['altitude_m'] / 1e3:.1f} km, {f['speed_m_s']:.0f} m/s"),
                 ("max q", f"{q[k]:,.0f} Pa at {nom['t_s'][k]:.1f} s")),
    )


def _given(ctx: Context, v) -> StepResult:
    """The pitch program given with ``--trajectory`` (checked against the vehicle)."""
    import shutil

    from lvctl.models import read_design_wind, read_trajectory, with_trajectory

    traj = read_trajectory(ctx.trajectory)
    ctx.products["design_wind"] = read_design_wind(ctx.trajectory)  # None: calm-air program
    nominal = with_trajectory(v, traj).nominal  # raises when beyond the powered flight
    ctx.products["trajectory"] = traj
    csv = ctx.path("trajectory", "pitch.csv")
    shutil.copyfile(ctx.trajectory, csv)
    q = np.asarray(nominal.q_Pa)
    k = int(np.argmax(q))
    t = np.asarray(nominal.t_s)
    lines = (f"The pitch program given with `--trajectory {ctx.trajectory}` "
             f"({t[0]:g}-{t[-1]:g} s); max q {q[k]:,.0f} Pa at {t[k]:.1f} s.",)
    return StepResult(name="Pitch program", lines=lines, files=(ctx.rel(csv),),
                      summary=(("pitch program", f"given: {ctx.trajectory}"),
                               ("max q", f"{q[k]:,.0f} Pa at {t[k]:.1f} s")))
