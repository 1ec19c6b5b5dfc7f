"""Zero-lift-turn ascent optimisation (Mori 1999, section 3) on saturn_v_class.

Targets are a burnout state the vehicle reaches with a zero-lift turn (checked by
simulating one: 72.8 km, 2270 m/s, 34.4 deg at 150.3 s), coarse grids keep it fast.
"""

import math

import numpy as np
import pytest

from lvctl.errors import SolveError
from lvctl.trajectory import (
    AscentOptions,
    nominal_trajectory,
    optimise_ascent,
    read_pitch_program,
    simulate_ascent,
)
from lvctl.vehicle import load_vehicle

TARGET = {"target_altitude_m": 72_800.0, "target_speed_m_s": 2270.0, "target_gamma_rad": 0.6}
# a representative mean wind (tailwind, negative = air moving downrange) peaking at 11 km
WIND = ([0.0, 3000.0, 8000.0, 11000.0, 14000.0, 20000.0, 30000.0],
        [0.0, -5.0, -18.0, -25.0, -18.0, -8.0, 0.0])


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle("saturn_v_class")


@pytest.fixture(scope="module")
def calm(vehicle):
    return optimise_ascent(vehicle, options=AscentOptions(n_intervals=60, **TARGET))


@pytest.fixture(scope="module")
def windy(vehicle):
    return optimise_ascent(vehicle, wind=WIND, options=AscentOptions(n_intervals=60, **TARGET))


@pytest.mark.parametrize("case", ["calm", "windy"])
def test_zero_lift_phase_has_zero_angle_of_attack_at_every_node(case, request):
    sol = request.getfixturevalue(case)
    zl = sol.in_phase("zero_lift")
    assert zl.sum() > 20
    alpha = np.degrees(np.abs(sol.nodes["alpha_rad"][zl]))
    assert alpha.max() < 0.05, f"alpha to the air in the zero-lift turn up to {alpha.max()} deg"
    if case == "windy":
        aw = np.degrees(np.abs(sol.nodes["alpha_w_rad"][zl]))
        assert aw.max() > 1.0, "the mean wind must matter (alpha_w of degrees)"
        theta = sol.nodes["theta_rad"][zl]
        expect = sol.nodes["gamma_rad"][zl] - sol.nodes["alpha_w_rad"][zl]
        np.testing.assert_allclose(theta, expect, atol=math.radians(0.05))  # Mori eq. 17


@pytest.mark.parametrize("case", ["calm", "windy"])
def test_targets_met(case, request):
    f = request.getfixturevalue(case).final
    assert f["altitude_m"] == pytest.approx(TARGET["target_altitude_m"], rel=1e-6)
    assert f["speed_m_s"] == pytest.approx(TARGET["target_speed_m_s"], rel=1e-6)
    assert f["gamma_rad"] == pytest.approx(TARGET["target_gamma_rad"], rel=1e-6)


@pytest.mark.parametrize("case", ["calm", "windy"])
def test_step_program_flown_by_scipy_reproduces_burnout(case, request, vehicle):
    sol = request.getfixturevalue(case)
    sim = simulate_ascent(vehicle, sol.program, wind=WIND if case == "windy" else None)
    f = sol.final
    assert sim.t_s[-1] == pytest.approx(f["t_s"], abs=1e-9)
    for k, key in enumerate(("altitude_m", "downrange_m", "speed_m_s", "gamma_rad", "mass_kg")):
        assert sim.final[k] == pytest.approx(f[key], rel=1e-3), f"{key}: simulated vs optimised"


def test_limits_and_structure(calm, vehicle):
    n = calm.nodes
    mis = vehicle.mission
    assert n["q_Pa"].max() <= mis.max_q_Pa * (1 + 1e-9)
    assert np.abs(n["q_alpha_Pa_rad"]).max() <= mis.max_q_alpha_Pa_rad * (1 + 1e-9)
    assert n["axial_accel_m_s2"].max() <= mis.max_axial_accel_m_s2 * (1 + 1e-9)
    t = calm.times
    assert mis.kick_start_min_s - 1e-9 <= t["t_kick_s"] <= mis.kick_start_max_s + 1e-9
    assert t["t_kick_s"] < t["t_kick_end_s"] < t["t_zero_lift_start_s"] < t["t_zero_lift_end_s"]
    assert t["t_cutoff_s"] <= vehicle.stages[0].t_burnout_s + 1e-9
    # the zero-lift turn ends where q has fallen to 10 % of its peak (default rule)
    i = np.flatnonzero(np.isclose(n["t_s"], t["t_zero_lift_end_s"]))[0]
    assert n["q_Pa"][i] == pytest.approx(0.1 * n["q_Pa"].max(), rel=1e-3)
    # vertical rise: attitude and flight-path angle at 90 deg
    vert = calm.in_phase("vertical")
    np.testing.assert_allclose(n["gamma_rad"][vert], 0.5 * math.pi, atol=1e-9)
    # kick: constant pitch rate
    kick = calm.in_phase("kick")
    rates = n["pitch_rate_cmd_rad_s"][kick][:-1]
    np.testing.assert_allclose(rates, -calm.kick_rate_rad_s, rtol=1e-9)


def test_csv_round_trip(calm, tmp_path):
    p = tmp_path / "pitch.csv"
    calm.to_csv(p)
    header = [ln for ln in p.read_text().splitlines() if not ln.startswith("#")][0].split(",")
    for col in ("time_s", "altitude_m", "speed_m_s", "gamma_deg", "theta_deg", "alpha_deg",
                "alpha_w_deg", "q_Pa", "pitch_rate_cmd_deg_s", "mass_kg"):
        assert col in header
    prog = read_pitch_program(p)
    np.testing.assert_allclose(prog.t_s, calm.program.t_s, rtol=1e-11)
    np.testing.assert_allclose(prog.theta_nodes_rad, calm.program.theta_nodes_rad, atol=1e-9)
    assert prog.t_kick_s == pytest.approx(calm.program.t_kick_s, rel=1e-12)
    q = tmp_path / "program.csv"
    calm.program.to_csv(q)
    np.testing.assert_allclose(read_pitch_program(q).pitch_rate_rad_s,
                               calm.program.pitch_rate_rad_s, atol=1e-11)


def test_nominal_trajectory_arrays(calm):
    nom = nominal_trajectory(calm)
    t = np.asarray(nom["t_s"])
    assert np.all(np.diff(t) > 0) and min(nom["speed_m_s"]) > 0
    assert set(nom) == {"t_s", "altitude_m", "speed_m_s", "gamma_rad", "mach", "q_Pa",
                        "downrange_m"}
    assert nom["altitude_m"][-1] == pytest.approx(TARGET["target_altitude_m"], rel=1e-6)


def test_infeasible_target_raises_solve_error(vehicle):
    with pytest.raises(SolveError) as err:
        optimise_ascent(vehicle, options=AscentOptions(
            n_intervals=40, max_iter=100, target_speed_m_s=4000.0, target_gamma_rad=0.6))
    e = err.value
    assert e.status and e.status != "Solve_Succeeded"
    assert isinstance(e.iterations, int) and e.iterations > 0
    assert "violated by" in e.worst_constraint
