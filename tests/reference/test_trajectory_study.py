"""studies/h1_pitch_program.py: the H-I style program of Mori (1999) Fig. 4.

Mori's numbers and their precision (issue 20): the kick-turn window 8-12 s is an input
here (the optimiser's bounds), so it is checked as such; "the zero-lift turn is executed
for about 90 s" is taken as 90 +/- 5 s, which lvctl's durations miss: the test pins
lvctl's values (regression, 1e-4 relative on the optimum, 110 intervals) and checks the
deviation the study prints. The winter alpha_w uses a representative wind, not Mori's
data (not comparable): pinned as lvctl's value.
"""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "studies"))

import h1_pitch_program  # noqa: E402


REG = 1e-4  # lvctl's optimum (110 intervals), not Mori's numbers
CASES = ("calm", "winter", "winter_q20")
#: lvctl's values at 110 intervals
ZERO_LIFT_S = {"calm": 97.117101, "winter": 98.333056, "winter_q20": 86.125055}
KICK_END_TO_ZL_END_S = {"calm": 105.818251, "winter": 105.077235, "winter_q20": 92.661195}


def _printed(out, label):
    line = next(x for x in out.splitlines() if x.startswith(label))
    return line


def test_h1_pitch_program_study(capsys):
    from lvctl.vehicle import load_vehicle

    r = h1_pitch_program.main(n_intervals=110)
    out = capsys.readouterr().out
    assert "Mori 1999" in out and "zero-lift phase duration" in out and "Mori's sign" in out
    # input: the kick-start bounds are Mori's 8-12 s window, and the optimum sits on the
    # lower bound, so "inside the window" is the bound read back, not a result
    m = load_vehicle("h1_class").mission
    assert (m.kick_start_min_s, m.kick_start_max_s) == (8.0, 12.0), "Mori s.3: 8-12 s (input)"
    for case in CASES:
        assert r.kick_start_s[case] == pytest.approx(8.0, abs=1e-5), \
            f"{case}: the optimum sits on the lower kick-start bound (input read back)"
        # orbit injection met (mission: 180 x 250 km)
        sol = getattr(r, case)
        assert abs(sol.final["perigee_m"] - 180e3) < 1e-3 * 180e3 * 1e-3
        assert abs(sol.final["apogee_m"] - 250e3) < 1e-3 * 250e3 * 1e-3
        zl = sol.in_phase("zero_lift")
        assert np.degrees(np.abs(sol.nodes["alpha_rad"][zl])).max() < 0.05
    assert "basis: input (bounds = Mori's 8-12 s window" in _printed(out, "kick-turn start")
    # Mori s.3: "the zero-lift turn is executed for about 90 s": 90 +/- 5 s. lvctl's
    # durations (its end rule: q down to 10 % / 20 % of the peak) are pinned and the
    # deviation the study prints is checked; the verdict follows the +/- 5 s
    for label, ours, reg in (("zero-lift phase duration", r.zero_lift_duration_s, ZERO_LIFT_S),
                             ("kick end to zero-lift end", r.kick_end_to_zero_lift_end_s,
                              KICK_END_TO_ZL_END_S)):
        line = _printed(out, label)
        devs = [float(x) for x in line.split("deviation ")[1].split(" s ")[0].split(" / ")]
        for case, dev in zip(CASES, devs, strict=True):
            assert ours[case] == pytest.approx(reg[case], rel=REG), \
                f"{label}, {case}: lvctl's optimum (not Mori's number)"
            assert dev == pytest.approx(ours[case] - 90.0, abs=0.05), \
                f"{label}, {case}: printed deviation from Mori's 'about 90 s'"
        verdicts = ["reproduced" if abs(ours[c] - 90.0) <= 5.0 else "not reproduced"
                    for c in CASES]
        want = verdicts[0] if len(set(verdicts)) == 1 else " / ".join(verdicts)
        assert line.rstrip().endswith(f"basis: {want}"), (label, want)
    # ending the zero-lift turn at 20 % of the peak q instead of 10 % ends it earlier, at
    # the q fraction it was asked for (the rule, to the re-solve tolerance of 1e-3). The
    # zero-lift *start* is the start rule's: where q first reaches 25 % of its peak (before
    # the rule, two local optima 0.95 kg apart started it at 24 s or at the end of the
    # first segment, 36.95 s, after a transition flying 5-7 deg of alpha through high q).
    for case in CASES:
        sol = getattr(r, case)
        q = sol.nodes["q_Pa"]
        q_start = float(np.interp(sol.times["t_zero_lift_start_s"], sol.nodes["t_s"], q))
        assert abs(q_start / q.max() - 0.25) < 1e-3 * 2, (case, q_start / q.max())
    for case, frac in (("winter", 0.1), ("winter_q20", 0.2)):
        sol = getattr(r, case)
        q = sol.nodes["q_Pa"]
        t_end = sol.times["t_zero_lift_end_s"]
        q_end = float(np.interp(t_end, sol.nodes["t_s"], q))
        assert abs(q_end / q.max() - frac) < 1e-3 * 2, (case, q_end / q.max())
    assert r.winter_q20.times["t_zero_lift_end_s"] < r.winter.times["t_zero_lift_end_s"] - 5.0
    # winter westerly over an eastward launch is a tailwind: lvctl's alpha_w < 0 and the
    # zero-lift attitude lies above the Earth-relative flight path (theta > gamma)
    assert abs(r.alpha_w_peak_deg["calm"]) < 1e-9, "calm: no wind, alpha_w = 0 (input)"
    # Mori: alpha_w "nearly 10 deg" in winter; ours comes from a representative wind, not
    # his Fig. 3 data (not comparable): lvctl's value pinned, the printed deviation checked
    aw = r.alpha_w_peak_deg["winter"]
    assert aw == pytest.approx(-7.0297071, rel=REG), "lvctl's winter alpha_w (invented wind)"
    line = _printed(out, "alpha_w peak, Mori's sign")
    assert float(line.split("deviation (winter) ")[1].split()[0]) == pytest.approx(
        -aw - 10.0, abs=0.005), "printed deviation from Mori's ~10 deg"
    assert "not comparable (representative winter wind" in line
    zl = r.winter.in_phase("zero_lift")
    n = r.winter.nodes
    assert np.all(n["theta_rad"][zl] >= n["gamma_rad"][zl] - 1e-6)
    # the peak lies at the jet core of the representative profile (lvctl's value)
    assert r.alpha_w_peak_altitude_m["winter"] == pytest.approx(10538.423, rel=REG)
