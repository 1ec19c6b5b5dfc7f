"""Sign-off loops of saturn_v_class against independently built python-control loops."""

from __future__ import annotations

import control
import numpy as np
import pytest

from lvctl import examples
from lvctl.autopilot import design_schedule, rigid_coefficients
from lvctl.filters import bilinear, lag_1, lead_lag, notch, realise
from lvctl.models import linearize
from lvctl.stability import loop_response, margins, sampled_loop
from lvctl.signoff.slices import SignoffSpec, slice_margins
from lvctl.signoff.requirements import Requirements
from lvctl.signoff.loops import MEASUREMENTS, plant_modes, sampled_loops

T = 0.025
T_S = np.array([30.0, 75.0, 130.0])


@pytest.fixture(scope="module")
def case():
    v = examples.load("saturn_v_class")
    c = rigid_coefficients(v, v.nominal, T_S)
    sched = design_schedule(c, omega_c=0.8, zeta_c=0.5, law="drift-minimum",
                            accelerometer_station_m=v.sensors.accelerometer_m, fit=None)
    lm = linearize(v, T_S, n_modes=1)
    return v, sched, lm


def _reference_loop(lm, k, gains, F, H_acc, delay_s=0.0):
    """Plant slice + digital law built with python-control, then ``sampled_loop``."""
    P = lm.statespace(k)
    P = control.ss(P.A, P.B[:, :1], P.C, P.D[:, :1], inputs=["beta_cmd"],
                   outputs=list(P.output_labels), states=list(P.state_labels))
    a0, a1, g2, b0 = gains
    Fd = realise(bilinear(F, T))
    Hd = realise(bilinear(H_acc, T))
    chan = [control.ss([], [], [], [[a0]], T), control.ss([], [], [], [[a1]], T),
            control.series(Hd, control.ss([], [], [], [[g2]], T)),
            control.ss([], [], [], [[b0]], T)]
    summ = control.append(*chan)  # diag(k_i H_i): 4 in, 4 out
    add = control.ss([], [], [], -np.ones((1, 4)), T)  # beta_c = -sum
    K = control.series(summ, add, Fd)
    K = control.ss(K.A, K.B, K.C, K.D, T, inputs=list(MEASUREMENTS), outputs=["beta_cmd"])
    Psel = control.ss(P.A, P.B, P.C[[list(P.output_labels).index(m) for m in MEASUREMENTS]],
                      np.zeros((4, 1)), inputs=["beta_cmd"], outputs=list(MEASUREMENTS))
    return sampled_loop(Psel, K, delay_s=delay_s)


@pytest.mark.parametrize("delay_s", [0.0, 0.01])
def test_sampled_loops_equal_sampled_loop(case, delay_s):
    _, sched, lm = case
    F = control.series(notch(freq_hz=1.2, depth_db=-20.0, width_hz=0.4),
                       lead_lag(max_phase_deg=-20.0, at_hz=0.6))
    H = lag_1(pole_hz=0.3, zero_hz=1.5)
    sl = sampled_loops(lm, sched, filter=F, channel_filters={"a_acc": H}, sample_time_s=T,
                       delay_s=delay_s)
    f = np.geomspace(0.005, 19.9, 700)
    for k in range(len(T_S)):
        ref = _reference_loop(lm, k, sl.gains[k], F, H, delay_s)
        ours = loop_response(sl.statespace(k), f)
        theirs = control.frequency_response(ref, 2 * np.pi * f).complex.ravel()
        err = np.max(np.abs(ours - theirs) / np.abs(theirs))
        assert err < 1e-8, f"slice {k}: batched loop differs from sampled_loop by {err:.1e}"


def test_slice_margins_equal_margins_of_reference_loop(case):
    _, sched, lm = case
    F = notch(freq_hz=1.2, depth_db=-25.0, width_hz=0.5)
    H = lag_1(pole_hz=0.3, zero_hz=1.5)
    sl = sampled_loops(lm, sched, filter=F, channel_filters={"a_acc": H}, sample_time_s=T)
    res = slice_margins(sl)
    for k, s in enumerate(res.slices):
        ref = _reference_loop(lm, k, sl.gains[k], F, H)
        m = margins(ref)  # the reference loop, its own automatic grid
        ours = s.margins
        # the reference keeps the unobservable drift integrator z (a pole at z = 1), so
        # margins() cannot evaluate it at DC; ours leaves z out and reports L(0) < 0
        gm_ours = [x for x in ours.gain_margins_db if x[0] > 0]
        dc = [x for x in ours.gain_margins_db if x[0] == 0]
        if dc:
            L0 = control.frequency_response(ref, [2 * np.pi * 1e-9]).complex.ravel()[0]
            assert abs(-20 * np.log10(abs(L0)) - dc[0][1]) < 1e-4 and L0.real < 0
        assert len(gm_ours) == len(m.gain_margins_db)
        assert len(ours.phase_margins_deg) == len(m.phase_margins_deg)
        for (f1, g1), (f2, g2) in zip(gm_ours, m.gain_margins_db, strict=True):
            assert abs(g1 - g2) < 0.01 and abs(f1 - f2) < 1e-6 * max(f2, 1e-3), (k, f1, f2)
        for (f1, p1), (f2, p2) in zip(ours.phase_margins_deg, m.phase_margins_deg, strict=True):
            assert abs(p1 - p2) < 0.01 and abs(f1 - f2) < 1e-6 * max(f2, 1e-3), (k, f1, f2)
        # every crossover checked by python-control's own frequency response
        for f0, gm in ours.gain_margins_db:
            L = control.frequency_response(ref, [2 * np.pi * max(f0, 1e-9)]).complex.ravel()[0]
            assert abs(-20 * np.log10(abs(L)) - gm) < 0.01, "gain margin is -20 log|L(pc)|"
            assert L.real < 0 and abs(L.imag) < 1e-5 * abs(L), "phase crossover: L real < 0"
        for f0, pm in ours.phase_margins_deg:
            L = control.frequency_response(ref, [2 * np.pi * f0]).complex.ravel()[0]
            assert abs(abs(L) - 1) < 1e-8, "gain crossover: |L| = 1"
            ang = (np.degrees(np.angle(L)) + 180.0 + 180.0) % 360.0 - 180.0
            assert abs(((ang - pm) + 180) % 360 - 180) < 0.01


def test_mode_peaks_are_the_loop_maxima(case):
    _, sched, lm = case
    sl = sampled_loops(lm, sched, sample_time_s=T)
    res = slice_margins(sl)
    names, f_modes, _ = plant_modes(lm)
    assert names == ("bending_1", "slosh_lox_forward", "slosh_fuel_aft")
    for k, s in enumerate(res.slices):
        for j in range(len(names)):
            f0 = f_modes[k, j]
            ff = np.linspace(0.97 * f0, 1.03 * f0, 20001)  # independent dense search
            g = 20 * np.log10(np.abs(loop_response(sl.statespace(k), ff)))
            assert abs(s.mode_gain_db[j] - g.max()) < 0.05, (k, names[j], s.mode_gain_db[j],
                                                              g.max())


def test_plant_modes_match_in_vacuo_frequencies(case):
    _, _, lm = case
    _, f, z = plant_modes(lm)
    f1 = lm.slices.mode_omega_rad_s[:, 0] / (2 * np.pi)
    # each reported frequency is a plant eigenvalue; the coupled first bending mode
    # (slosh, engine inertia, aerodynamics) stays within 10 % of the free-free beam's
    for k in range(len(T_S)):
        lam = np.linalg.eigvals(lm.A[k])
        for fj, zj in zip(f[k], z[k], strict=True):
            s_ = -zj * 2 * np.pi * fj / np.sqrt(1 - zj**2) + 2j * np.pi * fj
            assert np.min(np.abs(lam - s_)) < 1e-9 * abs(s_)
    assert np.all(np.abs(f[:, 0] / f1 - 1) < 0.10)
    assert np.all((z[:, 0] > 0.005) & (z[:, 0] < 0.05)), "1 % structural damping, coupled"


def test_requirement_checks_flag_the_unfiltered_vehicle(case):
    _, sched, lm = case
    res = slice_margins(sampled_loops(lm, sched, sample_time_s=T))
    assert not res.meets
    msgs = " ".join(m for _, m in res.failures())
    assert "bending_1" in msgs, "unfiltered, the first bending mode is neither gain nor phase " \
                                "stabilised (rate gyro and accelerometer pick it up at +20 dB)"
    # a gain-policy requirement can only add failures
    strict = slice_margins(sampled_loops(lm, sched, sample_time_s=T),
                           spec=SignoffSpec(requirements=Requirements(bending_policy="gain")))
    assert len(strict.failures()) >= len(res.failures())


def test_filter_search_agrees_with_the_exact_signoff(case):
    from lvctl.filters import low_pass_1
    from lvctl.design.templates import saturn_template
    from lvctl.design.search import search_filter

    _, sched, lm = case
    chan = {"a_acc": low_pass_1(corner_hz=0.02)}
    sl = sampled_loops(lm, sched, sample_time_s=T, channel_filters=chan)
    res = search_filter([sl], saturn_template(), maxiter=2, popsize=3, seed=1)
    exact = slice_margins(sampled_loops(lm, sched, sample_time_s=T, channel_filters=chan,
                                        filter=res.filter))
    for k, s in enumerate(exact.slices):
        assert bool(res.stable[k]) == s.stable, "eigenvalue stability, drift root accepted"
        bound = min(s.min_abs_gm_db / 6.0 - 1.0, s.min_pm_deg / 30.0 - 1.0)
        # grid crossovers are interpolated: the search's slack is the exact one to ~1 %
        if s.stable:
            assert res.slack_per_loop[k] <= bound + 0.02, (k, res.slack_per_loop[k], bound)


def test_drift_root_of_the_drift_minimum_law(case):
    """The drift-minimum law puts a real root at s = 0 (Mori eq. 21); on the flexible
    sampled loop it sits within the tolerance, and only then is it accepted."""
    from lvctl.filters import low_pass_1

    _, sched, lm = case
    sl = sampled_loops(lm, sched, sample_time_s=T,
                       channel_filters={"a_acc": low_pass_1(corner_hz=0.02)},
                       filter=notch(freq_hz=1.25, depth_db=-30.0, width_hz=1.2))
    res = slice_margins(sl)
    strict = slice_margins(sl, spec=SignoffSpec(
        requirements=Requirements(drift_tolerance_rad_s=0.0)))
    for k, (s, s0) in enumerate(zip(res.slices, strict.slices, strict=True)):
        A, B, C = sl.A[k], sl.B[k], sl.C[k]
        s_roots = np.log(np.linalg.eigvals(A - B @ C).astype(complex)) / T  # 1 + L = 0
        real = s_roots[np.abs(s_roots.imag) < 1e-9]
        r0 = real[np.argmin(np.abs(real))].real
        assert abs(r0) < 5e-3, f"slice {k}: drift root {r0:.2e} rad/s"
        assert abs(s.drift_root_rad_s - r0) < 1e-9
        others_stable = np.all(np.delete(s_roots.real, np.argmin(np.abs(s_roots))) < 0)
        assert s.stable == bool(others_stable)
        if r0 >= 0:  # strict: a root on or right of the axis is not stable
            assert not s0.stable
