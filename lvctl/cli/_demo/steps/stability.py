"""Demo step: time-slice stability with the schedule and filter, and the guidance loop."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lvctl.cli._demo.common import Context, StepResult

__all__ = ["stability"]


def stability(ctx: Context) -> StepResult:
    """Sign off the sampled-data loop at slices; the multirate guidance loop after max q."""
    from lvctl.report.signoff import write_report

    v = ctx.products["vehicle"]
    sched = ctx.products["schedule"]
    ff = ctx.products["filter_file"]
    traj = ctx.products.get("trajectory")
    t_tab = np.asarray((traj or v.nominal).t_s, dtype=float)
    n = 12 if ctx.fast else 30
    t = np.linspace(max(2.0, t_tab[0]), min(t_tab[-1], sched.t_s[-1]), n)
    so = _signoff(ctx, ff.flown_on(v), ff, sched, t, traj)
    out = ctx.path("stability", "x").parent
    files = write_report(so, out)
    nom = so.nominal
    tab = nom.table()
    worst_gm = float(np.nanmin(tab["min_abs_gm_db"]))
    worst_pm = float(np.nanmin(tab["min_pm_deg"]))
    n_stable = int(np.sum(tab["stable"]))
    rows = ["| design, tanks | case | slices stable | slices meeting all | worst abs(GM) [dB] "
            "| worst PM [deg] |", "|---|---|---|---|---|---|"]
    zs = v.slosh[0].damping[0] if v.slosh else float("nan")
    blend = (f", rate gyros blended with one at {ff.rate_blend.station_m:g} m"
             if ff.rate_blend is not None else "")
    rows += _rows(so, f"{ff.name}{blend}, slosh damping {zs:g}")
    baffled = _baffled(ctx, v, t, traj)
    if baffled is not None:
        rows += _rows(baffled[1], f"baffled design, slosh damping {baffled[0]:g}")
    g = so.guidance
    if g:
        rho = max(float(gs.spectral_radius) for gs in g)
        n_ok = sum(bool(gs.stable) for gs in g)
        glines = [f"Multirate guidance loop (T_g = {so.guidance_law.n_ratio} x T_c) at "
                  f"{len(g)} slices after the atmosphere: {n_ok} stable, largest spectral "
                  f"radius {rho:.3f}."]
    else:
        glines = ["No slice after the atmosphere in the analysed window: guidance loop not run."]
    fails = sorted({msg.split(":")[0] for _, msg in nom.failures()})
    lines = [f"Sampled-data loop (ZOH, exact plant discretisation, 25 ms) broken at the "
             f"actuator command at {n} slices, requirements: rigid |GM| >= 6 dB, PM >= 30 deg, "
             "bending modes gain- or phase-stabilised.", ""] + rows + [""] + glines + [
        "", "Requirements not met (nominal): " + (", ".join(fails) if fails else "none") + "."]
    if baffled is not None:
        lines += ["", "With Sleeper's gyro stations and slosh damping (0.005) no design found "
                  "meets every margin. Two changes to the vehicle each fix that: a second rate "
                  "gyro blended against bending mode 1 (the design above), or baffled tanks. "
                  "The baffled-tank design with Sleeper's gyros (`saturn_v_filter_baffled.toml`, "
                  f"co-designed for slosh damping {baffled[0]:g}) "
                  + ("meets every requirement on these slices." if baffled[1].meets
                     else "does NOT meet every requirement on these slices.")]
    return StepResult(
        name="Stability", lines=tuple(lines), ok=so.meets,
        files=tuple(sorted(str(Path(p).relative_to(ctx.out)) for p in files)),
        summary=(("stability, nominal", f"{n_stable}/{n} slices stable, worst abs(GM) "
                  f"{worst_gm:.2f} dB, worst PM {worst_pm:.1f} deg"),
                 ("requirements met", "yes" if so.meets else "NO (see report)")),
    )


def _rows(so, label):
    out = []
    for name, r in so.control.items():
        tb = r.table()
        out.append(f"| {label} | {name} | {int(np.sum(tb['stable']))}/{len(r.slices)} | "
                   f"{int(np.sum(tb['meets']))}/{len(r.slices)} | "
                   f"{np.nanmin(tb['min_abs_gm_db']):.2f} | {np.nanmin(tb['min_pm_deg']):.1f} |")
    return out


def _signoff(ctx: Context, v, ff, sched, t, traj):
    """Sign-off of a design on ``v`` at slices ``t``, with the cases it is signed off on."""
    from lvctl.design.templates import DEFAULT_DISPERSIONS, design_cases
    from lvctl.signoff.guidance import DriftGuidance
    from lvctl.signoff.run import vehicle_signoff

    tg = ff.schedule
    wg = tg.guidance_omega_rad_s if tg is not None and tg.guidance_omega_rad_s else 0.1
    return vehicle_signoff(v, sched, t, filter=ff.forward_filter(),
                           channel_filters=ff.channel_filters(),
                           sample_time_s=ff.sample_time_s or 0.025,
                           dispersions=design_cases(ff, () if ctx.fast else DEFAULT_DISPERSIONS),
                           trajectory=traj, guidance=DriftGuidance(omega_rad_s=wg))


def _baffled(ctx: Context, v, t, traj):
    """Sign-off of the shipped baffled-tank design at its slosh damping (bundled vehicle)."""
    from lvctl import examples
    from lvctl.design.filter_file import read_filter
    from lvctl.vehicle import with_slosh_damping

    if not ctx.products.get("shipped_design"):  # designs shipped for the bundled vehicle only
        return None
    ff = read_filter(examples.path("saturn_v_class").with_name("saturn_v_filter_baffled.toml"))
    z = float(ff.design["slosh_damping"])
    tt = np.asarray((traj if traj is not None else v.nominal).t_s, dtype=float)
    sched = ff.schedule.design(v, np.linspace(max(tt[0], 1.0), tt[-1], 150), trajectory=traj)
    return z, _signoff(ctx, with_slosh_damping(v, z), ff, sched, t, traj)
