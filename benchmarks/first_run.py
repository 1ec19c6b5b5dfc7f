"""First runs: the ascent optimiser as a newcomer meets it, from an empty kernel cache.

Each case runs in a fresh Python process (nothing loaded in memory), timed end to end
(imports, vehicle, optimisation) with the peak resident memory of the process and its
compiler children:

1. ``cold cache``: an empty ``LVCTL_CACHE_DIR``: the first solve compiles the optimiser
   kernels (once per machine and CasADi version: they do not depend on the vehicle or
   the wind);
2. ``new wind``: ``saturn_v_class`` with a 281-point wind never seen, warm cache;
3. ``new vehicle``: a vehicle that is not bundled (``saturn_v_class`` with 12 % more
   reference area: numbers no file has), warm cache;
4. ``cached``: the same vehicle and wind as 2 again, warm cache;
5. ``baseline VM``: case 2 with the kernels in CasADi's virtual machine
   (``compile_kernels=False``), the named baseline; its ratio to case 2 is printed.

Run: ``.venv/bin/python benchmarks/first_run.py``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

_CASE = r"""
import json, resource, sys, time
t0 = time.perf_counter()
import numpy as np
from dataclasses import replace
from lvctl.trajectory import AscentOptions, optimise_ascent
from lvctl.vehicle import load_vehicle
kind, seed, compile_ = sys.argv[1], int(sys.argv[2]), sys.argv[3] == "1"
alt = np.linspace(0.0, 28000.0, 281)  # a 281-point jet-stream wind per seed
wind = (alt, -(20.0 + 2.0 * seed) * np.exp(-(((alt - 11000.0) / 4000.0) ** 2)))
veh = load_vehicle("saturn_v_class")
if kind == "new vehicle":  # numbers no file has: 12 % more reference area
    veh = replace(veh, name="saturn_variant",
                  geometry=replace(veh.geometry,
                                   reference_area_m2=1.12 * veh.geometry.reference_area_m2))
sol = optimise_ascent(veh, wind=wind, options=AscentOptions(compile_kernels=compile_))
dt = time.perf_counter() - t0
rss = max(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss,
          resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss) / 1024.0
print(json.dumps({"s": dt, "rss_MB": rss, "kernels": sol.stats["kernels"],
                  "t_kernels_s": sol.stats["t_kernels_s"], "mass_kg": sol.final["mass_kg"]}))
"""


def _run(kind: str, seed: int, cache: Path, compile_: bool = True) -> dict:
    env = dict(os.environ, LVCTL_CACHE_DIR=str(cache))
    env.pop("LVCTL_COMPILE_KERNELS", None)
    out = subprocess.run([sys.executable, "-c", _CASE, kind, str(seed), "1" if compile_ else "0"],
                         env=env, capture_output=True, text=True, cwd=ROOT)
    if out.returncode:
        raise SystemExit(f"{kind}: exit {out.returncode}\n{out.stderr[-3000:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    """Run the five cases and print one line each."""
    with tempfile.TemporaryDirectory(prefix="lvctl-bench-cache-") as tmp:
        cache = Path(tmp) / "kernels"
        rows = [("cold cache", _run("saturn", 1, cache)),
                ("new wind", _run("saturn", 2, cache)),
                ("new vehicle", _run("new vehicle", 3, cache)),
                ("cached", _run("saturn", 2, cache)),
                ("baseline VM", _run("saturn", 2, cache, compile_=False))]
    print("case          end to end   kernels (s, source)        peak memory")
    for label, r in rows:
        print(f"{label:12s} {r['s']:8.2f} s   {r['t_kernels_s']:6.2f} s {r['kernels']:16s} "
              f"{r['rss_MB']:8.0f} MB")
    new, vm = rows[1][1], rows[4][1]
    dm = abs(new["mass_kg"] - vm["mass_kg"]) / vm["mass_kg"]
    print(f"baseline VM / new wind (compiled, loaded) = {vm['s'] / new['s']:.2f} x end to end; "
          f"final mass differs by {dm:.1e} (relative)")


if __name__ == "__main__":
    main()
