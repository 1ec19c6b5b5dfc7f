"""Benchmark: one generation of the co-design search on one core against every core.

atlas_v_401_class along its calm optimised program (``lvctl optimise-pitch``, 120
intervals), the problem of ``lvctl codesign``'s defaults (40 slices x 3 dispersions, the
allpass template, seven ``omega_c`` knots, one ``zeta_c``, the accelerometer corner, the
drift-minimum law). A population of the default size (8 per parameter, seeded) is scored
in-process (``workers=1``, the named baseline) and on every core
(:class:`lvctl.design.codesign_pool.GenerationPool`, pool start-up included): the scores
must be equal to the bit, the ratio is the speed-up of a generation. The default search's
time (the problem's set-up, 61 generations, the 3000-evaluation Nelder-Mead polish in one
process) is projected from these; the README's target: under 10 minutes on 2 cores.

Run: ``OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/codesign.py``
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

import numpy as np

from lvctl.design.codesign import CodesignProblem
from lvctl.design.codesign_pool import GenerationPool, resolve_workers
from lvctl.design.codesign_space import CodesignSpace
from lvctl.design.templates import DEFAULT_DISPERSIONS, allpass_template
from lvctl.models import read_trajectory, with_trajectory
from lvctl.trajectory import AscentOptions, optimise_ascent
from lvctl.vehicle import load_vehicle


def main() -> dict:
    v = load_vehicle("atlas_v_401_class")
    sol = optimise_ascent(v, options=AscentOptions())
    with tempfile.TemporaryDirectory() as d:
        csv = Path(d) / "pitch.csv"
        sol.to_csv(csv)
        vt = with_trajectory(v, read_trajectory(csv))
    t0, t1 = 1.0, min(float(vt.nominal.t_s[-1]), vt.controlled_end_s)
    space = CodesignSpace(knots_t_s=tuple(np.linspace(t0, t1, 7)),
                          accel_corner_bounds_hz=(0.003, 0.05))
    tic = time.perf_counter()
    prob = CodesignProblem(vt, np.linspace(t0, t1, 40), template=allpass_template(),
                           space=space, dispersions=DEFAULT_DISPERSIONS)
    t_setup = time.perf_counter() - tic
    lo, hi = np.array(prob.bounds()).T
    pop = lo + (hi - lo) * np.random.default_rng(0).random((8 * lo.size, lo.size))
    active = np.arange(prob.n_loops)
    cores = resolve_workers(-1)
    times, scores = {}, {}
    for w in (1, -1):
        tic = time.perf_counter()
        with GenerationPool(prob, w) as pool:
            scores[w] = pool.scores(list(pop), active, 0.2, 0.02)
        times[w] = time.perf_counter() - tic
    same = np.array(scores[1]).tobytes() == np.array(scores[-1]).tobytes()
    per_point = times[1] / len(pop)
    full = t_setup + 61 * times[-1] + 3000 * per_point
    print(f"atlas_v_401_class: {prob.n_loops} loops (40 slices x 3 dispersions), "
          f"{lo.size} parameters, a generation of {len(pop)}; {os.cpu_count()} CPUs "
          f"({cores} usable); problem set-up {t_setup:.1f} s")
    print(f"a generation: workers=1 (baseline) {times[1]:.2f} s, workers=-1 ({cores}) "
          f"{times[-1]:.2f} s: ratio {times[1] / times[-1]:.2f}x; the same scores: {same}")
    print(f"projected default lvctl codesign: about {full:.0f} s on {cores} cores "
          f"({t_setup + 61 * times[1] + 3000 * per_point:.0f} s on one; target < 600 s on 2)")
    return {"ratio": times[1] / times[-1], "same": same, "projected_s": full}


if __name__ == "__main__":
    main()
