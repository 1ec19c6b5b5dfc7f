"""Benchmark: linearising the flexible model at 150 time slices.

``saturn_v_class`` with 10 bending modes and 2 slosh masses (31 states). Timed:

* lvctl: one mapped CasADi call giving exact Jacobians at every slice;
* baseline (same process, same model): a loop over python-control's numerical
  ``control.linearize`` of a ``control.nlsys`` wrapping the same CasADi functions;
* the modal data (beam finite elements per slice) that both need, reported apart.

Target (issue 3): the 150 linearisations in under 0.5 s on the 2-core machine.
Run: ``OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/linearize.py``.
"""

from __future__ import annotations

import time

import control
import numpy as np

from lvctl import examples
from lvctl.models import flex_model_for, linear_models, slice_data
from lvctl.models.flex import pack_parameters


def main(n_slices: int = 150, n_modes: int = 10) -> dict:
    v = examples.load("saturn_v_class")
    t = np.linspace(2.0, 150.0, n_slices)
    t0 = time.perf_counter()
    sd = slice_data(v, t, n_modes=n_modes)
    t_data = time.perf_counter() - t0
    fm = flex_model_for(sd)
    linear_models(sd)  # warm-up: builds and caches the CasADi functions
    reps = 5
    t0 = time.perf_counter()
    for _ in range(reps):
        lm = linear_models(sd)
    t_ours = (time.perf_counter() - t0) / reps
    P = pack_parameters(sd)
    nx = len(fm.state_names)
    t0 = time.perf_counter()
    ref = []
    for k in range(n_slices):
        p = P[:, k]
        sys = control.nlsys(
            lambda tt, x, u, params, p=p: np.asarray(fm.f(x, u, p)).ravel(),
            lambda tt, x, u, params, p=p: np.asarray(fm.h(x, u, p)).ravel(),
            states=nx, inputs=2, outputs=len(fm.output_names))
        ref.append(control.linearize(sys, np.zeros(nx), np.zeros(2)))
    t_base = time.perf_counter() - t0
    err = max(np.abs(ref[k].A - lm.A[k]).max() / np.abs(lm.A[k]).max() for k in range(n_slices))
    print(f"linearize: {n_slices} slices, {nx} states, {len(fm.output_names)} outputs")
    print(f"  lvctl (mapped CasADi Jacobians):         {t_ours * 1e3:8.1f} ms")
    print(f"  baseline (control.linearize per slice):  {t_base * 1e3:8.1f} ms")
    print(f"  ratio baseline / lvctl:                  {t_base / t_ours:8.1f} x")
    print(f"  modal data + coefficients (slice_data):  {t_data * 1e3:8.1f} ms")
    print(f"  lvctl total incl. modal data:            {(t_data + t_ours) * 1e3:8.1f} ms "
          f"(target < 500 ms for the linearisations)")
    print(f"  largest relative difference of A:        {err:.2e} (finite differences)")
    return {"t_lvctl_s": t_ours, "t_baseline_s": t_base, "t_data_s": t_data,
            "ratio": t_base / t_ours, "n_states": nx}


if __name__ == "__main__":
    main()
