"""Demo step: loads through the synthetic design winds and the seeded ensemble."""

from __future__ import annotations

import numpy as np

from lvctl.cli._demo.common import Context, StepResult

__all__ = ["loads"]


def loads(ctx: Context) -> StepResult:
    """Fly the closed-loop flexible vehicle through every wind; percentiles and envelopes."""
    from lvctl.env.wind import WindEnsemble
    from lvctl.io import write_table
    from lvctl.loads import load_model, percentile_loads, simulate_batch, station_envelope
    from lvctl.plot.loads import plot_envelope, plot_exceedance
    from lvctl.signoff.vehicle_loops import FilterSet

    v = ctx.products["vehicle"]
    ff = ctx.products.get("filter_file")
    sched = ctx.products["schedule"]
    traj = ctx.products.get("trajectory")
    fs = ff.filter_set() if ff is not None else FilterSet()
    if ff is not None:
        v = ff.flown_on(v)  # the design's rate-gyro blend
    q = np.asarray((traj or v.nominal).q_Pa, dtype=float)
    tq = np.asarray((traj or v.nominal).t_s, dtype=float)
    t0 = float(tq[np.argmax(q >= 0.2 * q.max())])
    t1 = float(tq[len(q) - 1 - np.argmax(q[::-1] >= 0.2 * q.max())])
    dt = 0.02 if ctx.fast else 0.01
    t0 = round(t0, 1)
    t1 = t0 + dt * np.floor((t1 - t0) / dt + 1e-9)
    model = load_model(v, gains=sched, filters=fs, t_span=(t0, t1), dt_s=dt, trajectory=traj)
    synth = ctx.products["synthetic_winds"]
    ens = ctx.products["ensemble"]
    h = ens.altitude_m
    syn = WindEnsemble(h, np.stack([p(h, extrapolate=True) for p in synth]),
                       label="synthetic design profiles")
    ramp = 5.0
    bias = ctx.products.get("design_wind")  # the mean the pitch program anticipates
    res_s = simulate_batch(model, model.alpha_w(syn, ramp_s=ramp, bias=bias), settle_s=ramp)
    res_e = simulate_batch(model, model.alpha_w(ens, ramp_s=ramp, bias=bias), settle_s=ramp)
    pct = percentile_loads(res_e, (99.0, 99.8))
    env = station_envelope(res_e)
    stations = [f"M_{s}" for s in env.names]
    cols = {"profile": np.arange(len(synth), dtype=float)}
    for nm in stations + ["alpha", "q_alpha"]:
        if nm in res_s.output_names:
            unit = "_Nm" if nm.startswith("M_") else ("_Pa_rad" if nm == "q_alpha" else "_rad")
            cols[f"peak_{nm}{unit}"] = res_s.peak_of(nm)
    p1 = ctx.path("loads", "synthetic_peaks.csv")
    write_table(p1, cols, comment="peak loads through the synthetic design winds, in the "
                "order of winds/synthetic_peak_*.csv")
    p2 = ctx.path("loads", "ensemble_percentiles.csv")
    write_table(p2, {"percentile": np.array(pct.percentiles),
                     **{f"{nm}{'_Nm' if nm.startswith('M_') else ''}": pct.values[:, i]
                        for i, nm in enumerate(pct.output_names)}})
    p3 = ctx.path("loads", "envelope.png")
    plot_envelope(env, p3, title=f"{v.name}: ensemble envelope")
    p4 = ctx.path("loads", "exceedance.png")
    plot_exceedance({s: res_e.peak_of(s) for s in stations}, p4,
                    xlabel="peak bending moment, N m", title=f"{res_e.n_profiles} profiles")
    files = [ctx.rel(p) for p in (p1, p2, p3, p4)]
    worst = {s: float(np.max(res_s.peak_of(s))) for s in stations}
    finite = all(np.all(np.isfinite(res_e.peak_of(s))) for s in stations)
    lines = [f"Closed-loop flexible vehicle with the gain schedule and the bending filter, "
             f"coefficients varying along the trajectory, {t0:.1f}-{t1:.1f} s at {dt * 1e3:.0f} ms "
             f"(winds faded in over {ramp:.0f} s): {res_s.n_profiles} synthetic design profiles "
             f"and {res_e.n_profiles} ensemble profiles, each flown less the design mean wind "
             f"the pitch program anticipates"
             f"{'' if bias is not None else ' (none: a calm-air program)'}.", "",
             "| station | worst synthetic [N m] | ensemble 99 % [N m] | ensemble 99.8 % [N m] |",
             "|---|---|---|---|"]
    for s in stations:
        lines.append(f"| {s} | {worst[s]:.4g} | {pct.of(s, 99.0):.4g} | {pct.of(s, 99.8):.4g} |")
    if not finite:
        lines.append("\nThe closed loop is unstable somewhere in the window: loads diverge.")
    top = max(stations, key=lambda s: worst[s])
    return StepResult(
        name="Wind loads", lines=tuple(lines), files=tuple(files), ok=finite,
        summary=(("worst load (synthetic winds)", f"{top} = {worst[top]:.3g} N m"),
                 ("99.8 % load (ensemble)", f"{top} = {pct.of(top, 99.8):.3g} N m"),
                 ("99.8 % alpha (ensemble)", f"{np.degrees(pct.of('alpha', 99.8)):.2f} deg")),
    )

