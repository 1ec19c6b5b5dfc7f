"""Benchmark: batched frequency responses of a flexible-vehicle loop over flight.

150 time slices x 2000 frequencies of a SISO open loop broken at the actuator
command with 40 states (rigid body 3, two slosh modes 4, twelve bending modes
24, third-order actuator 3, second-order rate gyro 2, forward-path notch and
low-pass 4). Prints the time of :func:`lvctl.stability.freqresp.freqresp_systems`
and of a loop over ``control.frequency_response`` on the same systems, their
ratio, and the largest relative difference between the two.

Run: ``.venv/bin/python benchmarks/sweep.py``
"""

from __future__ import annotations

import time

import control
import numpy as np

from lvctl.filters import cascade, low_pass_2, notch
from lvctl.design.synthetic import SyntheticVehicle, synthetic_family, synthetic_loop
from lvctl.stability import freqresp as fr

N_SLICES = 150
N_FREQ = 2000


def build_loops() -> list[control.StateSpace]:
    nb = 12
    sign = (-1.0) ** np.arange(nb)
    base = SyntheticVehicle(
        bending_hz=tuple(np.geomspace(1.2, 22.0, nb)),
        bending_damping=(0.005,) * nb,
        bending_gain=tuple(np.linspace(18.0, 6.0, nb)),
        attitude_slope=tuple(0.02 * sign),
        rate_slope=tuple(0.03 * sign),
        rate_gyro_hz=25.0,
    )
    filt = control.ss(cascade(notch(freq_hz=1.5, depth_db=-15.0, width_hz=0.6),
                              low_pass_2(freq_hz=2.5, damping=0.5)))
    loops = []
    for _t, _d, v in synthetic_family(N_SLICES, base=base):
        loops.append(control.series(filt, synthetic_loop(v)))
    return loops


def main() -> dict:
    loops = build_loops()
    f = np.geomspace(0.01, 50.0, N_FREQ)
    print(f"{len(loops)} slices x {f.size} frequencies, {loops[0].nstates} states")
    fr.freqresp_systems(loops[:2], f[:10])  # warm-up (imports, LAPACK initialisation)
    t0 = time.perf_counter()
    G = fr.freqresp_systems(loops, f)
    t_batch = time.perf_counter() - t0
    stats = dict(fr._STATS)
    t0 = time.perf_counter()
    ref = np.stack([control.frequency_response(sys, 2 * np.pi * f).complex for sys in loops])
    t_ctrl = time.perf_counter() - t0
    rel = np.max(np.abs(G[:, :, 0, 0] - ref) / np.abs(ref))
    print(f"freqresp_systems:                    {t_batch:8.3f} s "
          f"({stats['redone_points']} of {stats['points']} points by direct solve)")
    print(f"loop over control.frequency_response: {t_ctrl:8.3f} s")
    print(f"ratio: {t_ctrl / t_batch:.1f}x faster; target < 0.5 s: "
          f"{'met' if t_batch < 0.5 else 'NOT met'}")
    print(f"max relative difference to python-control: {rel:.2e}")
    return {"t_batch_s": t_batch, "t_control_s": t_ctrl, "max_rel_diff": float(rel)}


if __name__ == "__main__":
    main()
