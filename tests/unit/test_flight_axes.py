"""Three-axis flight (``FlightOptions(axes="all")``): yaw plane, roll axis, engine mixing.

Each flight is short (a few seconds of flight time past the event), the saturn_v_class
shipped blended design along its ``[nominal]`` (calm air, the zero-lift command).
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla

from lvctl.autopilot import roll_gains, with_axes
from lvctl.design.filter_file import read_filter
from lvctl.errors import InputError
from lvctl.examples import path as example_path
from lvctl.flight import DigitalLaw, RunSet, flight_plan, fly, pitch_plan_from_nominal
from lvctl.flight.job import turn_winds
from lvctl.flight.lateral import require_three_axes
from lvctl.flight.lateral_fly import LateralFlight
from lvctl.models import linearize, roll_parameters, yaw_plane
from lvctl.models.flight import TrajectoryTable
from lvctl.signoff.loops import gain_matrix
from lvctl.vehicle import load_vehicle


@pytest.fixture(scope="module")
def design():
    """saturn_v_class, its shipped blended filter, a three-axis schedule, the nominal's command."""
    v = load_vehicle("saturn_v_class")
    ff = read_filter(example_path("saturn_v_class").with_name("saturn_v_filter_blended.toml"))
    fv = ff.flown_on(v)
    t = np.linspace(1.0, 150.0, 40)
    pitch_s = ff.schedule.design(fv, t)
    yaw_s = ff.schedule.design(yaw_plane(fv), t)
    roll = roll_gains(fv, t, omega_rad_s=pitch_s.omega_c_rad_s, zeta=pitch_s.zeta_c)
    return v, ff, pitch_plan_from_nominal(v), pitch_s, with_axes(pitch_s, yaw=yaw_s, roll=roll)


def test_calm_three_axis_flight_is_the_pitch_flight_and_leaves_yaw_and_roll_at_zero(design):
    """No crosswind, no roll torque: the lateral axes see no input, so they stay exactly at
    rest and the mixing realises the pitch command unchanged (B P = I, no engine at its
    limit): every pitch output and peak equals the pitch-only flight's (asked 1e-9)."""
    v, ff, pitch, _, s3 = design
    one = fly(flight_plan(v, pitch, s3, filter=ff, t_end_s=25.0))
    three = fly(flight_plan(v, pitch, s3, filter=ff, t_end_s=25.0, axes="all"))
    for nm, a in one.outputs.items():
        np.testing.assert_allclose(three.outputs[nm], a, rtol=1e-9, atol=1e-12, err_msg=nm)
    for nm, a in one.peaks.items():
        np.testing.assert_allclose(three.peaks[nm], a, rtol=1e-9, err_msg=nm)
    for nm in ("psi_rad", "beta_yaw_rad", "alpha_y_rad", "y_m", "phi_rad", "p_rad_s",
               "beta_roll_rad", "M_sta120_yaw"):
        assert np.all(three.peaks[nm] == 0.0), nm
    for nm in ("psi_gyro", "y_m", "phi_rad", "beta_roll", "beta_yaw_cmd"):
        assert np.all(three.outputs[nm] == 0.0), nm
    np.testing.assert_allclose(three.peaks["q_alpha_total_Pa_rad"], one.peaks["q_alpha_Pa_rad"],
                               rtol=1e-12)
    np.testing.assert_allclose(three.peaks["M_sta120_resultant"], one.peaks["M_sta120"],
                               rtol=1e-12)
    assert np.all(three.time_on_limits_s["mixing"] == 0.0)
    assert "psi_rad" not in one.peaks and "mixing" not in one.time_on_limits_s


def test_crosswind_pulse_matches_a_linear_time_varying_yaw_plane_simulation(design):
    """A 1 m/s crosswind (along +y) for 0.5 s at 70 s against an independent simulation:
    ``lvctl.models.linearize`` of the yaw-plane vehicle at every sample along the flight's
    own trajectory (its altitude, speed, Mach and q), ZOH-discretised by ``expm`` over each
    period, closed by the same digital law with the schedule's yaw gains, driven by
    ``alpha_w,y = w_y / V``.

    Tolerance 1 % of the peak: the flight takes the centre of pressure (and the modal
    aerodynamic distribution) at the program's Mach number at that time, the linearisation
    at the flight's. The flight's Mach is 0.45 % off the program's here, which moves
    ``x_cp`` by 0.044 m of the 12.4-13.6 m arm to the centre of mass: 0.35 % of
    ``mu_alpha`` (the measured difference is 0.47 %). Integration (RK4, ``omega h <= 0.5``) and the
    coefficients' linear variation over a period are far below that.
    """
    v, ff, pitch, _, s3 = design
    t0, window = 70.0, 4.0
    plan = flight_plan(v, pitch, s3, filter=ff, t_end_s=t0 + window, axes="all",
                       guidance=None)
    T, ts = plan.sample_time_s, plan.t_s
    gust = np.where((ts >= t0 - 1e-9) & (ts < t0 + 0.5 - 1e-9), 1.0, 0.0)[:, None]
    res = fly(plan, RunSet(n=1, crosswind_gust_m_s=gust))
    o = {k: a[:, 0] for k, a in res.outputs.items()}
    ks = np.arange(int(round(t0 / T)), ts.size)
    traj = TrajectoryTable(t_s=res.t_s, altitude_m=o["altitude_m"], speed_m_s=o["speed_m_s"],
                           gamma_rad=o["gamma_rad"], mach=o["mach"], q_Pa=o["q_Pa"])
    lm = linearize(yaw_plane(plan.vehicle), ts[ks], trajectory=traj, loads=False)
    oi = {n: i for i, n in enumerate(lm.output_names)}
    law = DigitalLaw(plan.channels, plan.forward, 1)
    G = gain_matrix(s3.for_axis("yaw"), ts[ks])
    nx = lm.A.shape[1]
    x, u_prev, psi, drift = np.zeros(nx), np.zeros(2), [], []
    for j, k in enumerate(ks):
        y = lm.C[j] @ x + lm.D[j] @ u_prev  # the inputs held over the last period
        psi.append(x[0])
        drift.append(x[2])
        if j == ks.size - 1:
            break
        e = np.array([y[oi["theta_gyro"]], y[oi["q_gyro"]], y[oi["a_acc"]], y[oi["alpha"]]])
        u = law.step(e[:, None], G[j])[0]
        M = np.zeros((nx + 2, nx + 2))
        M[:nx, :nx] = 0.5 * (lm.A[j] + lm.A[j + 1]) * T
        M[:nx, nx:] = 0.5 * (lm.B[j] + lm.B[j + 1]) * T
        E = sla.expm(M)
        u_prev = np.array([u, gust[k, 0] / o["speed_m_s"][k]])
        x = E[:nx, :nx] @ x + E[:nx, nx:] @ u_prev
    psi, drift = np.array(psi), np.array(drift)
    assert np.max(np.abs(psi)) > 1e-4  # a response to compare (0.12 mrad)
    assert np.max(np.abs(o["psi_rad"][ks] - psi)) < 0.01 * np.max(np.abs(psi))
    assert np.max(np.abs(o["y_m"][ks] - drift)) < 0.01 * np.max(np.abs(drift))
    # the convention: a crosswind along +y is a positive wind angle of attack, w_y / V
    k1 = ks[1]
    assert o["alpha_y"][k1] == pytest.approx(1.0 / o["speed_m_s"][k1 - 1], rel=0.02)
    assert np.all(o["psi_rad"][: ks[0] + 1] == 0.0)  # nothing before the pulse
    pk = res.peaks  # the resultant's peak: at least each plane's, at most their root-sum-square
    assert max(pk["M_sta120"][0], pk["M_sta120_yaw"][0]) <= pk["M_sta120_resultant"][0]
    assert pk["M_sta120_resultant"][0] <= np.hypot(pk["M_sta120"][0], pk["M_sta120_yaw"][0])


def _rigid_roll(plan, s3, o, ks, torque_of, x0=None):
    """The rigid roll closed loop written out (states ``phi, p, beta_r, beta_r', beta_r''``,
    the third-order actuator, tail-wags-dog, ``T_c r_bar`` from the flight's thrust),
    ZOH-discretised by ``expm``, closed by ``beta_r_c = -(a0_roll phi + a1_roll_s p)``,
    driven over the samples ``ks`` by the torque ``torque_of(T_c r_bar)`` (N m per
    sample) from the state ``x0`` (default rest); the roll angle at the samples."""
    T, ts = plan.sample_time_s, plan.t_s
    P, sd = roll_parameters(plan.vehicle, ts[ks])
    thrust = o["net_axial_N"][ks] + o["axial_aero_N"][ks]
    Tr = P[2] / np.asarray(sd.thrust_N) * thrust
    torque = torque_of(Tr)
    G = gain_matrix(s3.for_axis("roll"), ts[ks])

    def A_of(j):
        inertia, _, _, mr, Kr, we, ze = P[:, j]
        a = np.zeros((5, 5))
        a[0, 1] = 1.0
        a[2, 3] = a[3, 4] = 1.0
        a[4, 2:] = [-Kr * we**2, -(2 * Kr * ze * we + we**2), -(Kr + 2 * ze * we)]
        a[1, 2], a[1, 4] = Tr[j] / inertia, mr / inertia  # T_r beta + m_r beta''
        b = np.zeros((5, 2))
        b[4, 0] = Kr * we**2
        b[1, 1] = 1.0 / inertia
        return a, b

    x, phi = (np.zeros(5) if x0 is None else np.array(x0, dtype=float)), []
    for j in range(ks.size):
        phi.append(x[0])
        if j == ks.size - 1:
            break
        u = -(G[j, 0] * x[0] + G[j, 1] * x[1])
        (a0, b0), (a1, b1) = A_of(j), A_of(j + 1)
        M = np.zeros((7, 7))
        M[:5, :5], M[:5, 5:] = 0.5 * (a0 + a1) * T, 0.5 * (b0 + b1) * T
        E = sla.expm(M)
        x = E[:5, :5] @ x + E[:5, 5:] @ np.array([u, 0.5 * (torque[j] + torque[j + 1])])
    return np.array(phi)


def test_roll_torque_step_matches_an_independent_rigid_roll_simulation(design):
    """A 2e5 N m roll torque from 30 s, no roll filter: the flight's roll against the rigid
    roll closed loop written out in :func:`_rigid_roll`.

    Tolerance 1e-5 of the peak (3.5e-7 measured): the model is linear but for
    ``sin(beta_r)`` (beta_r about 1e-3 rad: 1e-7), the coefficients are linear over a
    period in the flight and their period mean here (second order in ``T``), and the
    flight's RK4 (``omega h <= 0.5`` on the servo's fastest pole) against the exact
    exponential.
    """
    v, ff, pitch, _, s3 = design
    t0, window, torque = 30.0, 3.0, 2.0e5
    plan = flight_plan(v, pitch, s3, filter=ff, t_end_s=t0 + window, axes="all",
                       roll_filter="none")
    res = fly(plan, RunSet(n=1, roll_torque_Nm=torque, roll_torque_from_s=t0))
    o = {k: a[:, 0] for k, a in res.outputs.items()}
    ks = np.arange(int(round(t0 / plan.sample_time_s)), plan.t_s.size)
    phi = _rigid_roll(plan, s3, o, ks, lambda Tr: np.full(Tr.size, torque))
    assert phi[-1] > 0.01  # the torque rolls the vehicle the positive way (about +x)
    assert np.max(np.abs(o["phi_rad"][ks] - phi)) < 1e-5 * np.max(np.abs(phi))  # 3.5e-7 seen
    assert np.all(o["phi_rad"][: ks[0] + 1] == 0.0)


def test_roll_misalignment_is_the_torque_of_a_roll_deflection(design):
    """A thrust misalignment in roll ``epsilon_r`` over the whole flight is the torque
    ``T_c r_bar epsilon_r`` of a roll deflection ``epsilon_r`` (the roll plane's
    counterpart of the pitch misalignment): the flight's roll against :func:`_rigid_roll`
    driven by that torque from lift-off, to the torque test's tolerance; and a run
    without it does not roll."""
    v, ff, pitch, _, s3 = design
    eps = 1.0e-3
    plan = flight_plan(v, pitch, s3, filter=ff, t_end_s=5.0, axes="all", roll_filter="none")
    res = fly(plan, RunSet(n=2, roll_misalign_rad=[eps, 0.0]), snapshot_at_s=2.0)
    snap = res.extra["snapshot"]  # the reference starts from the flight's roll state at 2 s
    o = {k: a[:, 0] for k, a in res.outputs.items()}
    ks = np.arange(snap.k, plan.t_s.size)
    phi = _rigid_roll(plan, s3, o, ks, lambda Tr: eps * Tr, x0=snap.lateral[1][:, 0])
    assert phi[-1] > phi[0] > 0.0  # a positive misalignment rolls the vehicle about +x
    assert np.max(np.abs(o["phi_rad"][ks] - phi)) < 1e-5 * np.max(np.abs(phi))
    assert np.all(res.outputs["phi_rad"][:, 1] == 0.0), "no misalignment, no roll"


def test_roll_misalignment_is_drawn_from_the_dispersion_file(design, tmp_path):
    from lvctl.flight import draw_runs, read_dispersions

    v, ff, pitch, _, s3 = design
    f = tmp_path / "d.toml"
    f.write_text('format = "lvctl-dispersions"\nversion = 1\n[offsets]\n'
                 'roll_misalignment_rad = { kind = "uniform", half_width = 0.002 }\n')
    plan = flight_plan(v, pitch, s3, filter=ff, t_end_s=5.0, axes="all")
    runs, draws = draw_runs(read_dispersions(f), plan, 50, seed=3)
    r = draws["roll_misalignment_rad"]
    assert r[0] == 0.0 and np.all(np.abs(r) <= 0.002) and np.unique(r).size == 50
    np.testing.assert_array_equal(runs.roll_misalign_rad, r)
    # a unit slip (degrees for radians) is refused, naming the file and the entry
    f.write_text('format = "lvctl-dispersions"\nversion = 1\n[offsets]\n'
                 'roll_misalignment_rad = { kind = "normal", sigma = 0.5 }\n')
    with pytest.raises(InputError, match="roll_misalignment_rad"):
        read_dispersions(f)


def test_mixing_scales_a_command_past_the_limits_keeping_its_direction(design):
    """Run 0 within the limits flies its commands as they are; run 1 (a large roll
    attitude, a large pitch command) drives an engine past its limit: the realised pitch,
    yaw and roll commands are the laws' scaled by one factor, the most deflected engine
    sits exactly on its limit, and ``B d`` of the engines' deflections is the realised
    command (Durham 1993)."""
    v, ff, pitch, _, s3 = design
    plan = flight_plan(v, pitch, s3, filter=ff, t_end_s=12.0, axes="all")
    runs = RunSet(n=2)
    n_par = plan.P.shape[0]
    lat = LateralFlight(plan, runs, plan.t_s, np.array([0]), p_scale=np.ones((n_par, 2)),
                        p_offset=np.zeros((n_par, 2)), rate_limit_rad_s=np.full(2, 0.1),
                        n_buffer=3, q_floor_Pa=0.0)
    lat.yr[0] = [1e-3, 400.0]  # roll attitude (rad): run 1 far off (through the forward filter)
    u_p = np.array([0.01, 0.089])  # the pitch limit is 0.0901 rad
    real_p = lat.command(400, float(plan.t_s[400]), u_p)
    c = lat.cmd
    real = np.stack([real_p, lat.ybuf[0], lat.rbuf[0]])
    mix = plan.lateral.mixers[0]
    assert real_p[0] == u_p[0] and np.array_equal(real[:, 0], c[:, 0]) and lat.scale[0] == 1
    s = lat.scale[1]
    assert 0.0 < s < 1.0
    np.testing.assert_allclose(real[:, 1], s * c[:, 1], rtol=1e-14)
    d_z, d_y = mix.deflections(c[:, 1])
    d = np.concatenate([d_z, d_y])
    assert np.max(np.abs(d)) == pytest.approx(mix.position_limit_rad, rel=1e-12)
    np.testing.assert_allclose(mix.effectiveness @ d, real[:, 1], rtol=1e-12, atol=1e-15)
    assert np.max(np.abs(mix.allocation @ c[:, 1])) > mix.position_limit_rad


def test_three_axes_refused_without_roll_data_or_gains(design):
    v, ff, pitch, pitch_s, _ = design
    with pytest.raises(InputError, match="lvctl schedule --axes all"):
        flight_plan(v, pitch, pitch_s, filter=ff, t_end_s=12.0, axes="all")
    h1 = load_vehicle("h1_class")
    with pytest.raises(InputError, match=r"stages.engines.*roll_inertia_kg_m2"):
        require_three_axes(h1, [1.0], pitch_s)
    with pytest.raises(InputError, match="axes"):
        flight_plan(v, pitch, pitch_s, axes="yaw")


def test_three_axis_flight_continues_from_a_snapshot(design):
    """A snapshot keeps the yaw and roll states, laws, delay lines and guidance: the flight
    continued from it ends where the uninterrupted one does (to rounding)."""
    v, ff, pitch, _, s3 = design
    plan = flight_plan(v, pitch, s3, filter=ff, t_end_s=22.0, axes="all", delay_s=0.03)
    gust = np.where((plan.t_s >= 12.0) & (plan.t_s < 13.0), 3.0, 0.0)[:, None]
    runs = RunSet(n=2, crosswind_gust_m_s=np.hstack([gust, -gust]),
                  roll_torque_Nm=[5e4, -2e4], roll_torque_from_s=[8.0, 14.0])
    full = fly(plan, runs)
    snap = fly(plan, runs, t_end_s=15.0, snapshot_at_s=15.0).extra["snapshot"]
    assert snap.lateral is not None
    cont = fly(plan, runs, start=snap)
    for nm in ("psi_rad", "y_m", "phi_rad", "theta_gyro", "altitude_m", "beta_yaw", "beta_roll"):
        np.testing.assert_allclose(cont.outputs[nm][-1], full.outputs[nm][-1], rtol=1e-9,
                                   atol=1e-15, err_msg=nm)
    assert np.all(np.abs(full.final["phi_rad"]) > 0) and np.all(np.abs(full.final["y_m"]) > 0)


def test_winds_turned_to_a_direction_split_into_the_two_planes():
    """docs/conventions.md: from ``d`` a deviation ``W`` is ``W cos d`` uprange (about the
    design mean) and ``W sin d`` along ``+y``; the nominal keeps the mean, in the plane."""
    mean = np.array([0.0, -20.0, -50.0])
    dev = np.array([[3.0, -1.0], [10.0, 4.0], [-6.0, 8.0]])
    w = np.column_stack([mean, mean[:, None] + dev])
    for d in (0.0, 90.0, 30.0, -90.0):
        along, cross = turn_winds(w, d)
        r = np.radians(d)
        np.testing.assert_allclose(along[:, 1:], mean[:, None] + dev * np.cos(r), atol=1e-12)
        np.testing.assert_allclose(cross[:, 1:], dev * np.sin(r), atol=1e-12)
        assert np.array_equal(along[:, 0], mean) and np.all(cross[:, 0] == 0.0)
    assert np.array_equal(turn_winds(w, 0.0)[0], w)  # a headwind direction changes nothing
    along, cross = turn_winds(w, [90.0, 180.0])  # one direction per profile
    np.testing.assert_allclose(cross[:, 1:], dev * [1.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(along[:, 1:], mean[:, None] + dev * [0.0, -1.0], atol=1e-12)
