"""studies/h1_pitch_program.py: the H-I style program of Mori (1999) Fig. 4 runs and is sane."""

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "studies"))

import h1_pitch_program  # noqa: E402


def test_h1_pitch_program_study(capsys):
    r = h1_pitch_program.main(n_intervals=110)
    out = capsys.readouterr().out
    assert "Mori 1999" in out and "zero-lift phase duration" in out and "Mori's sign" in out
    for case in ("calm", "winter", "winter_q20"):
        # Mori section 3: kick turn 8-12 s after lift-off
        assert 8.0 - 1e-6 <= r.kick_start_s[case] <= 12.0 + 1e-6
        # orbit injection met (mission: 180 x 250 km)
        sol = getattr(r, case)
        assert abs(sol.final["perigee_m"] - 180e3) < 1e-3 * 180e3 * 1e-3
        assert abs(sol.final["apogee_m"] - 250e3) < 1e-3 * 250e3 * 1e-3
        zl = sol.in_phase("zero_lift")
        assert np.degrees(np.abs(sol.nodes["alpha_rad"][zl])).max() < 0.05
    # "about 90 s" of zero-lift turn: within a factor band (our q-fraction rule is ours)
    assert 50.0 < r.zero_lift_duration_s["winter"] < 130.0
    assert 50.0 < r.kick_end_to_zero_lift_end_s["winter"] < 130.0
    # ending the zero-lift turn at 20 % of the peak q instead of 10 % ends it earlier, at
    # the q fraction it was asked for (the rule, to the re-solve tolerance of 1e-3). The
    # zero-lift *start* is a local choice of the optimiser (two local optima 0.95 kg apart
    # start it at 24 s or at the end of the first segment, 36.95 s; see issue 20), so the
    # duration is not compared.
    for case, frac in (("winter", 0.1), ("winter_q20", 0.2)):
        sol = getattr(r, case)
        q = sol.nodes["q_Pa"]
        t_end = sol.times["t_zero_lift_end_s"]
        q_end = float(np.interp(t_end, sol.nodes["t_s"], q))
        assert abs(q_end / q.max() - frac) < 1e-3 * 2, (case, q_end / q.max())
    assert r.winter_q20.times["t_zero_lift_end_s"] < r.winter.times["t_zero_lift_end_s"] - 5.0
    # winter westerly over an eastward launch is a tailwind: lvctl's alpha_w < 0 and the
    # zero-lift attitude lies above the Earth-relative flight path (theta > gamma)
    assert abs(r.alpha_w_peak_deg["calm"]) < 1e-3
    assert -15.0 < r.alpha_w_peak_deg["winter"] < -4.0
    zl = r.winter.in_phase("zero_lift")
    n = r.winter.nodes
    assert np.all(n["theta_rad"][zl] >= n["gamma_rad"][zl] - 1e-6)
    # the peak lies near the jet core of the profile (11-12 km): between 5 and 16 km
    assert 5e3 < r.alpha_w_peak_altitude_m["winter"] < 16e3
