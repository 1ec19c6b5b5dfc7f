"""The zero-lift start rule and the shortest program step, on any vehicle (issue 18, item 3).

Before the rule, the optimiser's transition after the kick (up to 30 s) flew the angle of
attack the kick built up, and more, into high q: saturn_v_class 7.4 deg above a quarter of
its peak q in calm air, h1_class 5.4 deg up to 99 % of its peak; the zero-lift start
snapped onto a throttle breakpoint and the centre-engine cut-off ramp of saturn_v_class
(0.05 s) was a step of its own. Each test shows the rule doing it: the same problem with the
rule off flies what the rule forbids.
"""

import math

import numpy as np
import pytest

from lvctl.cli.main import main
from lvctl.errors import InputError
from lvctl.trajectory import AscentOptions, optimise_ascent
from lvctl.vehicle import load_vehicle

ZL_TOL_RAD = math.radians(1e-6)


def _steps(sol) -> np.ndarray:
    """Durations of the program's steps (neighbouring intervals of equal rate merged)."""
    t = sol.grid["t_s"]
    r = sol.grid["pitch_rate_cmd_rad_s"][:-1]
    edges = [t[0]] + [t[k] for k in range(1, r.size) if abs(r[k] - r[k - 1]) > 1e-12] + [t[-1]]
    return np.diff(edges)


def _alpha_above(sol, fraction=0.25) -> float:
    n = sol.nodes
    high = n["q_Pa"] > fraction * n["q_Pa"].max()
    return float(np.max(np.abs(n["alpha_rad"][high])))


@pytest.fixture(scope="module")
def saturn():
    v = load_vehicle("saturn_v_class")
    ruled = optimise_ascent(v, options=AscentOptions(n_intervals=60))
    free = optimise_ascent(v, options=AscentOptions(n_intervals=60,
                                                    zero_lift_start_q_fraction=None,
                                                    min_step_s=0.0))
    return ruled, free


def test_alpha_is_zero_wherever_q_is_above_a_quarter_of_its_peak(saturn):
    ruled, free = saturn
    assert _alpha_above(ruled) < ZL_TOL_RAD, "alpha = 0 wherever q > q_max / 4"
    n = ruled.nodes
    q_start = float(np.interp(ruled.times["t_zero_lift_start_s"], n["t_s"], n["q_Pa"]))
    # the re-solve on the peak q stops within 1e-3 of it (lvctl.trajectory.problem)
    assert q_start <= 0.25 * n["q_Pa"].max() * (1 + 2e-3), "the zero-lift start's q"
    # without the rule the optimum flies the kick's alpha into high q
    assert math.degrees(_alpha_above(free)) > 5.0
    # the rule costs propellant, never gains it (a constraint added to the same problem)
    assert ruled.final["mass_kg"] < free.final["mass_kg"]


def test_no_program_step_is_shorter_than_the_guidance_period(saturn):
    ruled, free = saturn
    assert _steps(ruled).min() >= 0.5 - 1e-9, "steps >= T_g = 20 x 0.025 s"
    # without it: the 0.05 s centre-engine cut-off ramp at 144.45 s is a step of its own
    assert _steps(free).min() == pytest.approx(0.05, abs=1e-9)


def test_h1_calm_obeys_both_rules_too():
    sol = optimise_ascent(load_vehicle("h1_class"), options=AscentOptions(n_intervals=60))
    assert _alpha_above(sol) < ZL_TOL_RAD
    assert _steps(sol).min() >= 0.5 - 1e-9


@pytest.mark.parametrize("field, value", [("zero_lift_start_q_fraction", 0.0),
                                          ("zero_lift_start_q_fraction", 1.0),
                                          ("zero_lift_start_q_fraction", "0.25"),
                                          ("min_step_s", -0.1), ("min_step_s", 10.0)])
def test_bad_rule_options_are_refused_by_name(field, value):
    with pytest.raises(InputError, match=field):
        AscentOptions(**{field: value})


@pytest.mark.parametrize("flag, value", [("--zero-lift-start-q-fraction", "1"),
                                         ("--zero-lift-start-q-fraction", "off"),
                                         ("--min-step-s", "-1")])
def test_cli_refuses_bad_rule_options(flag, value, tmp_path, capsys):
    out = tmp_path / "p.csv"
    with pytest.raises(SystemExit) as exc:
        main(["optimise-pitch", "h1_class", "--out", str(out), flag, value])
    err = capsys.readouterr().err
    assert exc.value.code == 2, err
    assert flag in err and value in err and "Traceback" not in err
    assert not out.exists()
