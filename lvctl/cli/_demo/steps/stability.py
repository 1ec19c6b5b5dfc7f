"""Demo step: time-slice stability with the schedule and filter, and the guidance loop."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lvctl.cli._demo.common import Context, StepResult

__all__ = ["stability"]


def stability(ctx: Context) -> StepResult:
    """Sign off the sampled-data loop at slices; the multirate guidance loop after max q."""
    from lvctl.stability.signoff_design import DEFAULT_DISPERSIONS
    from lvctl.stability.signoff_guidance import DriftGuidance
    from lvctl.stability.signoff_run import vehicle_signoff, write_report

    v = ctx.products["vehicle"]
    sched = ctx.products["schedule"]
    ff = ctx.products["filter_file"]
    traj = ctx.products.get("trajectory")
    t_tab = np.asarray((traj or v.nominal).t_s, dtype=float)
    n = 12 if ctx.fast else 30
    t = np.linspace(max(2.0, t_tab[0]), min(t_tab[-1], sched.t_s[-1]), n)
    tg = ff.schedule
    wg = tg.guidance_omega_rad_s if tg is not None and tg.guidance_omega_rad_s else 0.1
    so = vehicle_signoff(v, sched, t, filter=ff.forward_filter(),
                         channel_filters=ff.channel_filters(),
                         sample_time_s=ff.sample_time_s or 0.025,
                         dispersions=() if ctx.fast else DEFAULT_DISPERSIONS,
                         trajectory=traj, guidance=DriftGuidance(omega_rad_s=wg))
    out = ctx.path("stability", "x").parent
    files = write_report(so, out)
    nom = so.nominal
    tab = nom.table()
    worst_gm = float(np.nanmin(tab["min_abs_gm_db"]))
    worst_pm = float(np.nanmin(tab["min_pm_deg"]))
    n_stable = int(np.sum(tab["stable"]))
    rows = ["| case | slices stable | slices meeting all | worst abs(GM) [dB] | worst PM [deg] |",
            "|---|---|---|---|---|"]
    for name, r in so.control.items():
        tb = r.table()
        rows.append(f"| {name} | {int(np.sum(tb['stable']))}/{len(r.slices)} | "
                    f"{int(np.sum(tb['meets']))}/{len(r.slices)} | "
                    f"{np.nanmin(tb['min_abs_gm_db']):.2f} | {np.nanmin(tb['min_pm_deg']):.1f} |")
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
    return StepResult(
        name="Stability", lines=tuple(lines), ok=so.meets,
        files=tuple(sorted(str(Path(p).relative_to(ctx.out)) for p in files)),
        summary=(("stability, nominal", f"{n_stable}/{n} slices stable, worst abs(GM) "
                  f"{worst_gm:.2f} dB, worst PM {worst_pm:.1f} deg"),
                 ("requirements met", "yes" if so.meets else "NO (see report)")),
    )
