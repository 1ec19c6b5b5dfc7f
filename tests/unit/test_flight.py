"""The nonlinear flight: the joined model, the nominal flight, seeded runs, time-domain margins."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from lvctl.autopilot import design_schedule, rigid_coefficients
from lvctl.design.filter_file import read_filter
from lvctl.env.wind import example_ensemble
from lvctl.errors import InputError
from lvctl.examples import path as example_path
from lvctl.flight import (
    RunSet,
    draw_runs,
    example_dispersions_path,
    flight_plan,
    fly,
    monte_carlo,
    read_dispersions,
    read_pitch_plan,
    td_margins,
)
from lvctl.models import read_trajectory, with_trajectory
from lvctl.models.ascent import ascent_model
from lvctl.trajectory import AscentOptions, optimise_ascent
from lvctl.vehicle import load_vehicle

DATA = Path(__file__).resolve().parents[1] / "data"


def _design(name, tmp, *, calm=False, n_intervals=60):
    """A program optimised through the demo's design mean wind (or calm), its schedule and
    filter."""
    v = load_vehicle(name)
    wind = None if calm else example_ensemble().mean()
    sol = optimise_ascent(v, wind=wind, options=AscentOptions(n_intervals=n_intervals))
    csv = Path(tmp) / f"{name}_pitch.csv"
    sol.to_csv(csv, wind=None if calm else (wind.altitude_m, wind.wind_m_s))
    pp = read_pitch_plan(csv)
    vt = with_trajectory(v, read_trajectory(csv))
    t = np.linspace(max(float(pp.t_s[1]), 1.0), min(float(pp.t_s[-1]), v.controlled_end_s), 30)
    ff = None
    if name == "saturn_v_class":
        ff = read_filter(example_path(name).with_name("saturn_v_filter_blended.toml"))
    elif name == "atlas_v_401_class":
        ff = read_filter(DATA / "atlas_v_401_codesign_best.toml")
    if ff is not None and ff.schedule is not None:
        sched = ff.schedule.design(ff.flown_on(vt), t)
    else:
        sched = design_schedule(rigid_coefficients(vt, None, t), omega_c=0.8, zeta_c=0.5,
                                law="drift-minimum",
                                accelerometer_station_m=v.sensors.accelerometer_m)
    return v, pp, sched, ff, csv


@pytest.fixture(scope="module")
def saturn(tmp_path_factory):
    return _design("saturn_v_class", tmp_path_factory.mktemp("saturn"))


def test_joined_model_is_the_ascent_model_at_zero_angle_between_body_and_velocity(saturn):
    """With theta = gamma, no gimbal and no modes, the flight's translation is the optimiser's.

    Closed form: ``d = theta - gamma = 0`` makes the flexible model's normal force
    ``m a_x sin(theta_rel) + N_alpha alpha`` equal to the ascent's ``F_A sin d + N cos d``
    exactly; the speed and flight-path-angle rates must agree to rounding (1e-9).
    """
    v, pp, sched, ff, _ = saturn
    plan = flight_plan(v, pp, sched, n_modes=0, slosh=False, compile=False, t_end_s=60.0)
    am = ascent_model(plan.vehicle, wind=pp.design_wind)
    rhs = plan.kernels.rhs
    from lvctl.flight.simulate import _aero_intervals

    for t, h, V, gam, wnd in ((20.0, 800.0, 150.0, 1.3, 8.0), (55.0, 9000.0, 480.0, 1.1, -12.0)):
        X = np.zeros(plan.model.n_states)
        m = plan.vehicle.at(t).mass_kg
        X[:6] = [h, 2000.0, V, gam, m, gam]
        p = plan.parameters_at(t)
        p[plan.index["m"]] = m  # the model's rigid mass equal to the state's
        prop = plan.prop_at(t, 0.0)
        mach = float(am.outputs(X[:5], gam, prop, wnd)[1])
        env = np.array([1.0, 0.0, 0.0, 1.0, 1.0, gam])
        xdot, _ = rhs(X, 0.0, wnd, p, prop, env, _aero_intervals(plan, np.array([mach])),
                      plan.constants)
        ref = np.asarray(am.dynamics(X[:5], gam, prop, wnd)).ravel()
        got = np.asarray(xdot).ravel()[:5]
        np.testing.assert_allclose(got, ref, rtol=1e-9, atol=1e-12,
                                   err_msg="h, s, V, gamma, m rates: closed form at d = 0")


def _burnout_check(v, pp, sched, ff, **kw):
    plan = flight_plan(v, pp, sched, filter=ff, compile=False, **kw)
    runs = (RunSet(n=1) if pp.design_wind is None else
            RunSet(n=1, wind_altitude_m=pp.design_wind[0], wind_m_s=pp.design_wind[1]))
    res = fly(plan, runs, record_every_s=5.0)
    assert math.isnan(res.lost_at_s[0]), f"the nominal {v.name} was lost"
    tg = pp.state_at(res.t_end_s)
    f = res.final
    dh = f["altitude_m"][0] / tg["altitude_m"] - 1
    dv = f["speed_m_s"][0] / tg["speed_m_s"] - 1
    dg = math.degrees(f["gamma_rad"][0] - tg["gamma_rad"])
    # the requirement: 0.5 % in altitude and speed, 0.2 deg in flight-path angle
    assert abs(dh) < 5e-3 and abs(dv) < 5e-3 and abs(dg) < 0.2, (v.name, dh, dv, dg)
    return dh, dv, dg


def test_nominal_flight_reaches_the_programs_burnout_state_saturn(saturn):
    """Full flexible model, shipped filter and its schedule, the design mean wind."""
    v, pp, sched, ff, _ = saturn
    _burnout_check(v, pp, sched, ff)


@pytest.mark.slow  # the saturn case above runs the same code in the default run
@pytest.mark.parametrize("name", ["h1_class", "atlas_v_401_class"])
def test_nominal_flight_reaches_the_programs_burnout_state(name, tmp_path):
    """h1 (no shipped bending filter: rigid with slosh) and atlas (its co-designed filter).

    With uniform_beam (Baron's beam, no mission to fly) these are the bundled vehicles.
    """
    v, pp, sched, ff, _ = _design(name, tmp_path)
    kw = {"n_modes": 0} if ff is None else {}
    _burnout_check(v, pp, sched, ff, **kw)


@pytest.mark.slow  # the saturn design-wind case runs the same code in the default run
@pytest.mark.parametrize("name", ["saturn_v_class", "h1_class", "atlas_v_401_class"])
def test_nominal_flight_in_calm_air_reaches_the_programs_burnout_state(name, tmp_path):
    """The issue's wording: calm air, every bundled vehicle, the default 120-interval program.

    Before the optimiser's zero-lift start rule, atlas_v_401_class missed by 0.69 % in
    altitude (its calm program flew 9 deg of alpha at half the peak q; docs/flight.md).
    """
    v, pp, sched, ff, _ = _design(name, tmp_path, calm=True, n_intervals=120)
    kw = {"n_modes": 0} if ff is None else {}
    _burnout_check(v, pp, sched, ff, **kw)


def test_runs_are_independent_of_chunks_workers_and_repeat(saturn):
    """Seeded runs: the same numbers in one chunk or many, and on a second call (byte-equal)."""
    v, pp, sched, ff, _ = saturn
    plan = flight_plan(v, pp, sched, filter=ff, t_end_s=12.0)
    runs, draws = draw_runs(read_dispersions(example_dispersions_path()), plan, 7, seed=5)
    a = monte_carlo(plan, runs, draws=draws, chunk_runs=7, workers=1)
    b = monte_carlo(plan, runs, draws=draws, chunk_runs=3, workers=1)
    for k in a.flights.peaks:
        assert a.flights.peaks[k].tobytes() == b.flights.peaks[k].tobytes(), k
    for k in a.flights.final:
        assert a.flights.final[k].tobytes() == b.flights.final[k].tobytes(), k
    c = monte_carlo(plan, runs, draws=draws, chunk_runs=3, workers=1)
    assert c.flights.outputs["beta"].tobytes() == b.flights.outputs["beta"].tobytes()
    # the nominal run is the nominal flight: run 0 draws nothing
    nom = fly(plan, RunSet(n=1), record_every_s=0.5)
    assert nom.final["altitude_m"][0] == a.flights.final["altitude_m"][0]
    # the dispersed runs differ from it
    assert np.unique(a.flights.final["altitude_m"]).size == 7


def test_dask_run_equals_the_local_run(saturn):
    """The chunks on a Dask cluster give the local numbers bit for bit."""
    distributed = pytest.importorskip("dask.distributed")
    v, pp, sched, ff, _ = saturn
    plan = flight_plan(v, pp, sched, filter=ff, t_end_s=6.0)
    runs, draws = draw_runs(read_dispersions(example_dispersions_path()), plan, 4, seed=2)
    local = monte_carlo(plan, runs, chunk_runs=2, workers=1)
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=1,
                            dashboard_address=None) as client:
        remote = monte_carlo(plan, runs, chunk_runs=2, scheduler=client)
    for k in local.flights.peaks:
        assert local.flights.peaks[k].tobytes() == remote.flights.peaks[k].tobytes(), k


@pytest.mark.slow  # tests/cli/test_fly_cli.py checks the same at 100 s in the default run
def test_time_domain_margins_frozen_equal_the_signoff(saturn):
    """Frozen coefficients: within 0.3 dB and 5 % of the delay (the issue's tolerance)."""
    v, pp, sched, ff, _ = saturn
    plan = flight_plan(v, pp, sched, filter=ff)
    tab = td_margins(plan, [60.0], time_varying=False, grid_points=16)
    r = tab.rows[0]
    assert not r.notes
    assert abs(r.gm_td_low_db - r.gm_fd_low_db) < 0.3, (r.gm_td_low_db, r.gm_fd_low_db)
    assert abs(r.gm_td_high_db - r.gm_fd_high_db) < 0.3, (r.gm_td_high_db, r.gm_fd_high_db)
    assert abs(r.delay_td_s / r.delay_fd_s - 1) < 0.05, (r.delay_td_s, r.delay_fd_s)
    # the margins are real ones: the loop is conditionally stable with a finite delay margin
    assert r.gm_fd_low_db < -3 and r.gm_fd_high_db > 3 and 0 < r.delay_fd_s < 1


def test_time_varying_margins_along_the_flight(saturn):
    """Along the flight at 100 s: the ~1 Hz crossings fit in the 50 s left and are found
    (a coarse search, 8 candidates); the 33-s rigid crossing does not fit and says so."""
    v, pp, sched, ff, _ = saturn
    plan = flight_plan(v, pp, sched, filter=ff)
    r = td_margins(plan, [100.0], grid_points=8, rounds=1, window_periods=4.0,
                   min_window_s=20.0).rows[0]
    assert 0 < r.delay_td_tv_s < 2.0 and 0 < r.gm_td_high_tv_db < 40.0
    assert math.isnan(r.gm_td_low_tv_db)
    assert any("needs" in n and "flight ends" in n for n in r.notes)


def test_growth_rate_reads_the_mode_at_the_crossing():
    """Matrix pencil on sums of damped sinusoids and a slow real root: exact rates (1e-6)."""
    from lvctl.flight.identify import mode_growth_rate as _growth

    T = 0.025
    t = np.arange(0.0, 120.0, T)
    for sig in (-0.05, -0.005, 0.0, 0.004, 0.05):
        u = (np.exp(sig * t) * np.sin(2 * np.pi * 0.3 * t + 0.4)
             + 3.0 * np.exp(0.002 * t)  # a slowly growing drift root, far larger
             + 0.5 * np.exp(-0.2 * t) * np.cos(2 * np.pi * 1.7 * t))
        got = _growth(u[:, None], T, 0.3)[0]
        assert abs(got - sig) < 1e-6, (sig, got)


def test_bad_flight_inputs_are_named(saturn, tmp_path):
    v, pp, sched, ff, _ = saturn
    with pytest.raises(InputError, match="delay_s"):
        flight_plan(v, pp, sched, delay_s=1.0, compile=False)
    with pytest.raises(InputError, match="outside the flight"):
        td_margins(flight_plan(v, pp, sched, compile=False, t_end_s=30.0), [200.0])
    bad = tmp_path / "pitch.csv"
    bad.write_text("time_s,altitude_m\n0,0\n1,1\n")
    with pytest.raises(InputError, match="pitch.csv"):
        read_pitch_plan(bad)
    with pytest.raises(InputError, match="wind_m_s"):
        RunSet(n=2, wind_altitude_m=[0.0, 1.0], wind_m_s=np.zeros((3, 2)))
    with pytest.raises(InputError, match="gain_factor"):
        dataclasses.replace(RunSet(n=2), gain_factor=np.array([1.0, np.nan]))


def test_compiled_and_virtual_machine_agree(saturn):
    """The compiled flight kernel and CasADi's virtual machine: the same flight (1e-9)."""
    v, pp, sched, ff, _ = saturn
    a = fly(flight_plan(v, pp, sched, filter=ff, t_end_s=15.0, compile=False))
    pb = flight_plan(v, pp, sched, filter=ff, t_end_s=15.0, compile=True)
    assert pb.kernels.compiled and not a.compiled, "one of each"
    b = fly(pb)
    for k in a.final:
        np.testing.assert_allclose(b.final[k], a.final[k], rtol=1e-9, atol=1e-9, err_msg=k)
    np.testing.assert_allclose(b.outputs["beta"], a.outputs["beta"], rtol=0, atol=1e-12)



def test_equivalent_axial_load_peaks_against_the_loads_equations(saturn):
    """The flight's most compressive equivalent axial load at each station equals Mori eq.
    16 and 23 evaluated independently (lvctl.loads.equations: the beam's mass ahead of the
    station, the flight's thrust and axial aerodynamic force, its bending moment) on the
    recorded samples, 1e-9; it carries the axial compression beyond 4 |M| / D."""
    from lvctl.loads.equations import axial_force, equivalent_axial_load, mass_above

    v, pp, sched, ff, _ = saturn
    plan = flight_plan(v, pp, sched, filter=ff, t_end_s=70.0, coefficient_step_s=2.0)
    res = fly(plan, RunSet(n=1))
    veh = plan.vehicle
    o = res.outputs
    D = veh.geometry.diameter_m
    x0 = float(veh.structure.beam.x_m[0])
    ls = veh.load_stations
    assert ls and all(f"Peq_{s.name}" in res.peaks for s in ls)
    for s in ls:
        grid = plan.grid_s[plan.grid_s >= plan.pitch.t_s[0]]
        share = np.array([mass_above(veh, float(t), [s.station_m])[0]
                          / mass_above(veh, float(t), [x0])[0] for t in grid])
        sh = np.interp(res.t_s, grid, share)
        m = o["mass_kg"][:, 0]
        thrust = o["net_axial_N"][:, 0] + o["axial_aero_N"][:, 0]
        P = np.array([axial_force(thrust[i], o["axial_aero_N"][i, 0], m[i], sh[i] * m[i])[0, 0]
                      for i in range(m.size)])
        comp, _ = equivalent_axial_load(P, o[f"M_{s.name}"][:, 0], D)
        want = float(comp.min())
        got = float(res.peaks[f"Peq_{s.name}"][0])
        assert got == pytest.approx(want, rel=1e-9), s.name
        assert got < float(P.min()) < 0  # compression, the bending adds to it


def test_rate_limited_servo_does_not_wind_up(saturn):
    """Driven hard onto its rate limit (gain x8 from 30 s and an attitude kick), the servo's
    rate state stays on the limit: the gimbal leaves it as soon as the servo turns back.

    Before, only the gimbal's rate was clipped and the rate state integrated on: 1.4 to
    2.5 times the limit in this flight, an extra lag after every reversal. Bound: the
    limit itself, to rounding (the state is projected onto it after each step)."""
    from lvctl.flight.model import state_index

    v, pp, sched, ff, _ = saturn
    plan = flight_plan(v, pp, sched, filter=ff, compile=False, t_end_s=34.0)
    runs = RunSet(n=1, gain_factor=[8.0], margin_from_s=[30.0], kick_rad=[0.02])
    i = state_index(plan.model, "beta_dot")
    for t in (31.0, 32.0, 33.0):
        res = fly(plan, runs, snapshot_at_s=t, record_every_s=0.025)
        rate = float(res.extra["snapshot"].X[i, 0])
        assert abs(rate) <= plan.rate_limit_rad_s * (1 + 1e-12), (t, rate)
    assert res.time_on_limits_s["rate"][0] > 1.0, "the flight is really on the rate limit"
