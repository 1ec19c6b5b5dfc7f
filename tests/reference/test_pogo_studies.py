"""The POGO studies run and show what they claim."""

from pathlib import Path

import numpy as np

from studyload import load_study

ROOT = Path(__file__).resolve().parents[2]


def test_h1_pogo_study():
    r = load_study("h1_pogo").main()
    # Mori Table 1 (printed to 3 significant figures)
    for name, paper in {"PMP-1": 22.5, "PMP-2": 9.85, "MP": 17.7}.items():
        assert float(f"{r.resonant_hz[name]:.3g}") == paper
    # Table 2 bubble frequencies: unstable inside each POGO window, stable well outside
    assert all(r.inside_all_unstable.values()), r.inside_all_unstable
    assert all(r.outside_all_stable.values()), r.outside_all_stable
    # the LOX accumulator moves the critical bubble frequency far from eq. 40's value
    assert r.table1_lox_verdict == {"PMP-1": 0, "MP": 0}
    # critical bubble frequencies of the full model near Mori's fitted ones (reconstructed data)
    for name, paper, tol in (("PMP-1", 33.5, 0.02), ("PMP-2", 9.9, 0.2), ("MP", 23.8, 0.1)):
        assert abs(r.critical_hz[name] / paper - 1) < tol, (name, r.critical_hz[name])


def test_hopkins_pogo_control_study():
    r = load_study("hopkins_pogo_control").main()
    assert r.baseline_max_abs_ic < 0.03  # H&D: "all interaction coefficients were 0.03 or less"
    assert r.slosh_effect < 1e-3  # H&D: slosh "showed no significant effect"
    assert r.crossing_max_abs_dev > 5 * r.away_max_abs_dev  # breakdown near the crossing
    assert r.stable_stable_unstable_gains.size > 0
    k = np.searchsorted(r.engine_gain, r.stable_stable_unstable_gains[0])
    assert r.zeta_p_s5[k] > 0 and r.zeta_c_s5[k] > 0 and r.zeta_pc_s5[k] < 0
    assert r.control_gain_max_abs_ic < 0.1
