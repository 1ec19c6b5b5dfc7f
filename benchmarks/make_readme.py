"""Regenerate ``benchmarks/README.md``: run every benchmark and record its output.

Each benchmark times lvctl against a named baseline run in the same process and
prints the ratio. Run: ``OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/make_readme.py``
(several minutes; ``ascent.py`` runs dymos if it is installed).
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent

#: script, what is timed, baseline, target
BENCHMARKS = [
    ("linearize.py", "150 slices of the 31-state flexible model linearised (mapped CasADi "
     "Jacobians)", "loop over python-control's numerical `linearize`", "< 0.5 s"),
    ("sweep.py", "150 slices x 2000 frequencies of a 40-state loop (batched frequency "
     "response)", "loop over python-control's `frequency_response`", "< 0.5 s, >= 20x"),
    ("schedule.py", "150-slice gain schedule designed and fitted", "per-slice numerical root "
     "placement (scipy) plus numpy fits", "< 0.2 s"),
    ("filter_design.py", "bending filter optimised over 50 slices x 3 dispersions",
     "none (absolute target)", "< 30 s"),
    ("ensemble.py", "1000 wind profiles, 150 s at 100 Hz, 31 states (batched exact "
     "discretisation)", "loops over `control.forced_response` and `solve_ivp`",
     "< 2 s, < 2 GB, >= 40x and >= 250x"),
    ("ascent.py", "bundled ascent problem, >= 100 intervals; dymos SSTO side by side",
     "dymos (optional dependency) on the same problem", "< 1 s, >= 20x, optimum 1e-4"),
    ("first_run.py", "first solves from an empty kernel cache, each in a fresh process: cold "
     "cache, new wind, new vehicle, cached", "the same solve in CasADi's virtual machine",
     "cold < 60 s and < 1 GB, new wind < 3 s"),
    ("flight.py", "1000 dispersed nonlinear flights of 150 s, 40 Hz digital autopilot, 31 "
     "states (lvctl.flight.monte_carlo on 2 workers); first run from an empty kernel cache",
     "loop over scipy's `solve_ivp` per control period; lvctl's single-flight `fly` (1e-9)",
     "< 60 s on 2 cores"),
    ("codesign.py", "co-design of atlas_v_401_class (40 slices x 3 dispersions, the "
     "defaults cut to 6 generations) on every core", "the same search in one process "
     "(`workers=1`), the same design to the bit", "the default search < 10 min on 2 cores"),
    ("three_axes.py", "three-axis sign-off of saturn_v_class at 50 slices with the multi-loop "
     "check; multi-loop disk margins (D-scaled mu) at 50 slices x 600 frequencies; first "
     "runs of `schedule --axes all` and `stability --axis all`", "scipy Nelder-Mead over "
     "log D per frequency (python-control's multi-loop `disk_margins` needs slycot)",
     "none (measured)"),
]


def main() -> str:
    """Run every benchmark; write and return the page."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MPLBACKEND="Agg")
    parts = ["# Benchmarks", "",
             "Speed is measured here, never in tests: each script times lvctl and a named "
             "baseline in the same process and prints the ratio. This page is regenerated "
             "by `benchmarks/make_readme.py`; numbers below are from its last run on the "
             "project's 2-core machine (shared, so expect some spread).", "",
             "Rerun one: `OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/<script>`.", "",
             "| benchmark | timed | baseline | target | latest result |",
             "|---|---|---|---|---|"]
    rows_at = len(parts)
    outputs = {}
    for script, what, base, target in BENCHMARKS:
        if not (HERE / script).exists():
            continue
        t0 = time.perf_counter()
        r = subprocess.run([sys.executable, str(HERE / script)], capture_output=True,
                           text=True, env=env, cwd=HERE.parent)
        dt = time.perf_counter() - t0
        out = (r.stdout + (r.stderr if r.returncode else "")).rstrip()
        parts += ["", f"## {script}", "", f"{what}. Baseline: {base}. Target: {target}. "
                  f"Whole script {dt:.0f} s, exit {r.returncode}.", "", "```text", out, "```"]
        outputs[script] = out
        print(f"{script}: {dt:.1f} s (exit {r.returncode})", file=sys.stderr)
    rows = []
    for script, what, base, target in BENCHMARKS:
        key = [ln.strip() for ln in outputs.get(script, "").splitlines()
               if "ratio" in ln.lower() or "faster" in ln.lower()]
        latest = "; ".join(key[:2]).replace("|", "/") if key else "see below"
        rows.append(f"| [`{script}`]({script}) | {what} | {base} | {target} | {latest} |")
    parts[rows_at:rows_at] = rows
    text = "\n".join(parts) + "\n"
    sys.path.insert(0, str(HERE.parent))
    from lvctl.io import atomic_write

    with atomic_write(HERE / "README.md") as fh:
        fh.write(text)
    return text


if __name__ == "__main__":
    main()
