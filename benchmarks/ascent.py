"""Benchmark of the ascent optimiser.

1. The bundled problems: ``saturn_v_class`` (burnout target, >= 100 intervals) and
   ``h1_class`` (five propulsion segments to orbit): wall time of ``optimise_ascent``
   (warm start included) and of the IPOPT solve alone.
2. Side by side with dymos (optional: ``pip install dymos``) on dymos's SSTO Earth
   example (flat Earth, exponential atmosphere, minimum time to 185 km with
   vx = 7796.6961 m/s, vy = 0): the same dynamics, the same transcription (compressed
   Radau, 10 segments of order 3, 31 state nodes) and so the same NLP; dymos with
   scipy's SLSQP, ours with CasADi Opti/IPOPT (``benchmarks/ssto_compare.py``). Prints
   both times, the ratio, both optima and their relative difference, from one run.

Run: ``.venv/bin/python benchmarks/ascent.py`` (``--ssto-only``: only part 2).
"""

from __future__ import annotations

import argparse
import time

from ssto_compare import compare

from lvctl.trajectory import AscentOptions, optimise_ascent
from lvctl.vehicle import load_vehicle


def bundled() -> None:
    """Time the bundled ascent problems against the same optimiser without compiled kernels.

    Each problem runs three times in this process: (1) with the compiled derivative
    kernels, which the first time for a vehicle compiles them (a few seconds, then cached
    on disk: ``lvctl.trajectory.kernels``); (2) the same again (kernels loaded); (3) the
    baseline: the same optimiser with the kernels in CasADi's virtual machine
    (``compile_kernels=False``). The target (< 1 s, warm start included) is for run 2.
    """
    sat = load_vehicle("saturn_v_class")
    target = {"target_altitude_m": 72_800.0, "target_speed_m_s": 2270.0,
              "target_gamma_rad": 0.6}
    for name, veh, kw in (("saturn_v_class", sat, dict(n_intervals=120, **target)),
                          ("h1_class", load_vehicle("h1_class"), dict(n_intervals=150))):
        runs = {}
        for label, comp in (("compiled, run 1", True), ("compiled, run 2", True),
                            ("baseline VM", False)):
            t0 = time.perf_counter()
            sol = optimise_ascent(veh, options=AscentOptions(compile_kernels=comp, **kw))
            dt = time.perf_counter() - t0
            runs[label] = (dt, sol.final["mass_kg"])
            s = sol.stats
            print(f"{name:15s} {label:16s} {s['n_intervals']:4d} intervals: total {dt:6.2f} s "
                  f"(warm start {s['t_warm_start_s']:.2f} s, kernels {s['kernels']} "
                  f"{s['t_kernels_s']:.2f} s, IPOPT {s['t_solve_s']:.2f} s: {s['iterations']} "
                  f"iterations in {s['passes']} pass(es)), {s['return_status']}")
        (t2, m2), (tb, mb) = runs["compiled, run 2"], runs["baseline VM"]
        print(f"{name:15s} run 2 {t2:.2f} s ({'meets' if t2 < 1.0 else 'misses'} the 1 s "
              f"target); baseline VM / compiled = {tb / t2:.1f} x; final mass differs by "
              f"{abs(m2 - mb) / mb:.1e} (relative)")


def main(argv: list[str] | None = None) -> None:
    """Run both parts (or only the SSTO comparison) and print the numbers."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ssto-only", action="store_true", help="only the dymos comparison")
    args = ap.parse_args(argv)
    if not args.ssto_only:
        print("== bundled ascent problems (lvctl.trajectory.optimise_ascent) ==")
        bundled()
    print("== SSTO Earth (dymos example): same dynamics, same Radau NLP ==")
    compare(n_segments=10, order=3)


if __name__ == "__main__":
    main()
