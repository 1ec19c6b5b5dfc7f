"""optimise_ascent through the ``lvctl wind synth`` design envelopes (issue "Any vehicle,
first time", item 4).

What solves now: h1_class through every 95 % envelope peaking from 6 to 15 km, with and
without the gust (before: 8, 12 km warm start "crashes for every kick rate", 10 km
Maximum_Iterations_Exceeded / Restoration_Failed), h1_class in calm air at the default
120 intervals (before: Restoration_Failed), saturn_v_class through the 6 km envelopes.
What cannot: saturn_v_class to its burnout target through the 8-15 km envelopes (the
zero-lift turn through the headwind costs more propellant than the stage has, or the
path is pushed flat past the q limit); the error says so in physical terms.
"""

import math

import numpy as np
import pytest

from lvctl.env.wind import envelope_profile
from lvctl.errors import SolveError
from lvctl.trajectory import AscentOptions, optimise_ascent
from lvctl.trajectory.grid import build_phases
from lvctl.trajectory.guess import wind_failure, zero_lift_starts
from lvctl.trajectory.options import resolve_targets
from lvctl.trajectory.segments import vehicle_segments
from lvctl.vehicle import load_vehicle

# alpha = 0 is a constraint at every zero-lift node (IPOPT constr_viol_tol 1e-9)
ZL_TOL_RAD = 1e-7


def _wind(peak_km, gust=False):
    p = envelope_profile(peak_km * 1e3, percentile=95.0, gust=gust, step_m=25.0)
    return p.altitude_m, p.wind_m_s


def _assert_zero_lift(sol):
    assert sol.stats["return_status"] in ("Solve_Succeeded", "Solved_To_Acceptable_Level")
    n = sol.nodes
    zl = np.asarray(sol.phase) == "zero_lift"
    assert zl.sum() > 10
    err = n["theta_rad"][zl] - (n["gamma_rad"][zl] - n["alpha_w_rad"][zl])
    assert np.max(np.abs(err)) < ZL_TOL_RAD
    # the wind is really anticipated: the zero-lift attitude departs from the path
    return float(np.max(np.abs(n["alpha_w_rad"][zl])))


@pytest.fixture(scope="module")
def h1():
    return load_vehicle("h1_class")


@pytest.fixture(scope="module")
def saturn():
    return load_vehicle("saturn_v_class")


@pytest.mark.parametrize("peak_km, gust", [(8.0, False), (10.0, False), (10.0, True),
                                           (12.0, False)])
def test_h1_solves_through_the_95_percent_envelopes(h1, peak_km, gust):
    # 8 and 12 km: the warm start's bracket, flown on the final grid, crashed (now each
    # bracket is checked there); 10 km: IPOPT failed with a two-interval zero-lift
    # sub-phase before the first segment boundary (now at least three). With the
    # zero-lift start rule, 10 and 12 km: no guess obeying the rule flies (alpha_w of
    # 6-12 deg below 3 km turns the path down): solved by the rule's continuation
    sol = optimise_ascent(h1, wind=_wind(peak_km, gust), options=AscentOptions(n_intervals=80))
    assert math.degrees(_assert_zero_lift(sol)) > 3.0
    assert abs(sol.final["perigee_m"] - 180e3) < 1.0
    _assert_start_rule(sol)


def _assert_start_rule(sol, fraction=0.25):
    """alpha = 0 wherever q is above ``fraction`` of its peak (the zero-lift start rule)."""
    n = sol.nodes
    high = n["q_Pa"] > fraction * n["q_Pa"].max()
    err = n["theta_rad"][high] - (n["gamma_rad"][high] - n["alpha_w_rad"][high])
    assert np.max(np.abs(err)) < ZL_TOL_RAD, "the zero-lift attitude wherever q > q_max / 4"


def test_h1_calm_solves_at_the_default_grid(h1):
    # 120 intervals: the warm start's bisection landed on a discontinuity of its aim and
    # the guess flown on the final grid fell back into the atmosphere (Restoration_Failed)
    sol = optimise_ascent(h1, options=AscentOptions(n_intervals=120))
    _assert_zero_lift(sol)
    _assert_start_rule(sol)


def test_saturn_solves_through_the_6_km_envelope(saturn):
    sol = optimise_ascent(saturn, wind=_wind(6.0, True), options=AscentOptions(n_intervals=60))
    assert math.degrees(_assert_zero_lift(sol)) > 5.0
    assert abs(sol.final["speed_m_s"] - 2273.4) < 1e-3


def test_saturn_12_km_envelope_is_explained_physically(saturn):
    # was: "no usable warm start (the simulated zero-lift turn crashes for every kick rate)"
    with pytest.raises(SolveError) as err:
        optimise_ascent(saturn, wind=_wind(12.0), options=AscentOptions(n_intervals=60))
    msg = str(err.value)
    for part in ("theta = gamma - alpha_w needs alpha_w up to", " km", "q alpha_w peaks",
                 "q-alpha limit", "q limit 36.0 kPa", "monthly-mean wind", "MEAN wind",
                 "--zero-lift-end-s", "--zero-lift-q-fraction"):
        assert part in msg, part
    assert err.value.status  # IPOPT's status is still carried, after the explanation
    assert msg.index("alpha_w") < msg.index("solver status")


@pytest.mark.slow
def test_saturn_10_km_gust_envelope_is_out_of_propellant(saturn):
    with pytest.raises(SolveError) as err:
        optimise_ascent(saturn, wind=_wind(10.0, True), options=AscentOptions(n_intervals=60))
    msg = str(err.value)
    assert "out of reach" in msg and "the propellant binds" in msg and "after burnout" in msg


def _fake_guess():
    t = np.linspace(0.0, 100.0, 11)
    x = np.vstack([t * 100.0, t, 10.0 * t + 1.0, np.full(11, 0.8), np.full(11, 8e5)])
    out = {"alpha_w_rad": np.full(11, math.radians(8.0)), "q_Pa": np.full(11, 3e4)}
    modes = ("vertical",) + ("zero_lift",) * 10
    return t, x, None, None, out, modes


def test_propellant_message_from_the_relaxed_optima(saturn):
    # the fast check of the code the slow test above runs end to end
    tg = resolve_targets(saturn, AscentOptions())
    seg = vehicle_segments(saturn, last_stage=tg.stage)[-1]
    v = tg.speed_m_s
    relaxed = [(0.97 * v, {"times": {"t_cutoff_s": seg.t1_s - 1.2}}),
               (0.985 * v, {"times": {"t_cutoff_s": seg.t1_s - 0.5}})]
    base = SolveError("ascent optimisation failed", status="Maximum_Iterations_Exceeded",
                      iterations=300)
    err = wind_failure("v", base, tg, _fake_guess(), relaxed=relaxed, segment=seg)
    msg = str(err)
    assert "out of reach" in msg and "after burnout" in msg
    assert "alpha_w up to 8.0 deg" in msg and "above the q-alpha limit" in msg
    assert err.status == "Maximum_Iterations_Exceeded" and err.iterations == 300
    near = [(0.97 * v, {"times": {"t_cutoff_s": seg.t1_s - 3.0}}),
            (0.985 * v, {"times": {"t_cutoff_s": seg.t1_s - 2.0}})]
    msg = str(wind_failure("v", base, tg, _fake_guess(), relaxed=near, segment=seg))
    assert "edge of what the stage can do" in msg
    # the q-alpha-limited program is an alternative only where the start rule was on
    alt = "the q-alpha-limited program (--zero-lift-start-q-fraction none"
    assert alt not in msg
    assert alt in str(wind_failure("v", base, tg, _fake_guess(), relaxed=near, segment=seg,
                                   start_rule=True))


@pytest.mark.slow  # the message's alternative is checked in the test above (25 s here)
def test_atlas_10_km_envelope_names_the_q_alpha_program_and_it_solves():
    # with the zero-lift start rule, no zero-lift turn through this envelope meets the
    # limits (alpha_w 7.8 deg at 10.2 km); the q-alpha-limited program it names does
    atlas = load_vehicle("atlas_v_401_class")
    with pytest.raises(SolveError) as err:
        optimise_ascent(atlas, wind=_wind(10.0), options=AscentOptions(n_intervals=60))
    assert "the q-alpha-limited program (--zero-lift-start-q-fraction none" in str(err.value)
    sol = optimise_ascent(atlas, wind=_wind(10.0), options=AscentOptions(
        n_intervals=60, zero_lift_start_q_fraction=None))
    assert math.degrees(_assert_zero_lift(sol)) > 3.0


def test_grid_gives_steered_phases_enough_intervals(h1, saturn):
    for veh in (h1, saturn):
        tg = resolve_targets(veh, AscentOptions())
        segs = vehicle_segments(veh, last_stage=tg.stage)
        times = {"t_kick_s": 10.0, "t_kick_end_s": 15.0, "t_zero_lift_start_s": 16.5,
                 "t_zero_lift_end_s": 95.0, "t_cutoff_s": segs[-1].t1_s}
        ph = build_phases(segs, times, n_intervals=120, fixed=set(), transition_max_s=30.0)
        for p in ph:
            t0, t1 = p.span(times)
            if p.mode == "transition":
                assert p.n >= 6  # sized for its longest duration, not the 1.5 s guess
            if p.mode in ("zero_lift", "free") and t1 - t0 > 0.5 and (
                    isinstance(p.t0, str) or isinstance(p.t1, str)):
                assert p.n >= 3


def test_zero_lift_start_policies():
    assert zero_lift_starts(15.0, 37.0, 1.0, 30.0) == [None, 10.0, 15.0, 20.0, pytest.approx(21.9)]
    assert zero_lift_starts(15.0, 144.0, 1.0, 30.0)[-1] == 30.0
