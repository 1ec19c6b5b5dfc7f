"""Benchmark: bending-filter optimisation over 50 time slices x 3 dispersions.

Synthetic flexible loops (rigid pitch, two slosh modes, two bending modes at
1.2 and 3.0 Hz rising 25 % over the flight, dispersions of the bending
frequencies x0.9 / x1.0 / x1.1, third-order actuator, 25 ms sampling with
zero-order hold). Template: second-order low-pass, one notch, one lead/lag.
Prints the time (target < 30 s), the worst slack before and after, and, as
the named baseline, the time per loop evaluation with python-control
(``control.frequency_response`` per loop per candidate) measured on a few
candidates in the same run, extrapolated to the evaluations the optimiser made.

Run: ``.venv/bin/python benchmarks/filter_design.py``
"""

from __future__ import annotations

import time

import control
import numpy as np

from lvctl.design.filter_search import low_pass_notch_template, optimise_filter
from lvctl.design.synthetic import synthetic_design_loops


def main() -> dict:
    t0 = time.perf_counter()
    loops = synthetic_design_loops(50)
    t_build = time.perf_counter() - t0
    tpl = low_pass_notch_template(low_pass_hz=(1.0, 10.0), notch_hz=[(2.0, 6.0)],
                                  lead_deg=(-30.0, 45.0), lead_hz=(0.5, 4.0))
    t0 = time.perf_counter()
    design = optimise_filter(loops, tpl)
    t_opt = time.perf_counter() - t0
    # baseline: one candidate evaluated by a loop over python-control on the same grid
    f = design.freq_hz
    t0 = time.perf_counter()
    for fl in loops[:10]:
        control.frequency_response(control.series(design.digital, fl.loop), 2 * np.pi * f)
    t_ctrl_one = (time.perf_counter() - t0) / 10 * len(loops)
    print(f"{len(loops)} loops ({loops[0].loop.nstates} states, dt = {loops[0].loop.dt} s), "
          f"{design.n_evaluations} filter evaluations")
    print(f"building loops: {t_build:.2f} s; optimisation: {t_opt:.2f} s "
          f"(target < 30 s: {'met' if t_opt < 30 else 'NOT met'})")
    print(f"worst slack unfiltered {design.unfiltered.worst.min():+.3f}, optimised "
          f"{design.worst_slack:+.3f}; closed loops stable: "
          f"{int(design.table['closed_loop_stable'].sum())}/{len(loops)}; meets: {design.meets}")
    print("filter:", {k: round(v, 4) for k, v in design.params.items()})
    print(f"baseline: one candidate through control.frequency_response on all loops "
          f"{t_ctrl_one:.2f} s -> {t_ctrl_one * design.n_evaluations:.0f} s for the whole "
          f"search (ratio {t_ctrl_one * design.n_evaluations / t_opt:.0f}x)")
    return {"t_opt_s": t_opt, "worst_slack": design.worst_slack, "meets": design.meets}


if __name__ == "__main__":
    main()
