"""Coupled pogo-control model (Hopkins & Davis 1972)."""

import control
import numpy as np
import pytest

from lvctl.errors import InputError
from lvctl.pogo import (
    ControlSystem,
    CoupledModel,
    StructuralMode,
    assemble_coupled,
    interaction_coefficient,
    interaction_table,
    representative_model,
    sweep,
)
from lvctl.stability.pencil import quadratic_eigen


def _roots(p):
    from lvctl.pogo.descriptor import _equilibrate
    return quadratic_eigen(*_equilibrate(p.M, p.D, p.K)).eigenvalues


def test_gimbal_loop_polynomial_is_hopkins_davis_eq15():
    # (0.016 s^2 + s + 45) beta: block 3/(1 + 0.016 s) closed by a feedback of 15
    p = assemble_coupled(representative_model(), pogo=False, control=True)
    b = p.names.index("beta")
    assert (p.M[b, b], p.D[b, b], p.K[b, b]) == pytest.approx((0.016, 1.0, 45.0), rel=1e-15)


def test_neither_without_reactions_gives_input_modes():
    m = representative_model()
    from dataclasses import replace
    m = replace(m, feedline=replace(m.feedline, reaction_forces=False))
    ev = _roots(assemble_coupled(m, pogo=False, control=False))
    for sm in m.modes[1:]:
        w = 2 * np.pi * sm.freq_hz
        s = complex(-sm.damping * w, w * np.sqrt(1 - sm.damping**2))
        assert np.min(np.abs(ev - s)) / abs(s) < 1e-9


def test_rigid_pitch_control_loop_matches_python_control():
    # rigid pitch only: I theta'' = -K_a theta + T x_cg beta (H&D eq. 1-2, 13-15 reduced)
    inertia, xcg, kaero, thrust = 5e9, 35.0, -2.5e8, 29.4e6
    co = ControlSystem(thrust_N=thrust, attitude_gain=1.0, rate_gain_s=0.6, rate_filter_s=0.05)
    model = representative_model()
    rigid = StructuralMode("A", 0.0, 0.0, inertia, lateral_gimbal=-xcg, rot_rate_gyro=1.0,
                           rot_attitude=1.0, aero_stiffness=kaero)
    model = CoupledModel(modes=(rigid,), feedline=model.feedline, engine=model.engine, control=co)
    p = assemble_coupled(model, pogo=False, control=True)
    ours = _roots(p)
    s = control.tf("s")
    plant = (thrust * xcg / inertia) / (s**2 + kaero / inertia)  # theta / beta
    servo = 45 / (0.016 * s**2 + s + 45)
    ctrl = co.attitude_gain + co.rate_gain_s * s / (1 + co.rate_filter_s * s)
    cl = control.feedback(plant * servo * ctrl, 1)
    ref = control.poles(cl)
    # the feedline rows add their own (passive) roots; every reference pole must be ours
    for r in ref:
        r = r if r.imag >= 0 else np.conj(r)  # PencilModes keeps Im(s) >= 0
        assert np.min(np.abs(ours - r)) / max(abs(r), 1.0) < 1e-7, r
    assert np.all(ref.real < 0)


def test_interaction_coefficient_definition():
    # H&D eq. 26-27: IC = 1 - zeta_PC / (zeta_P + zeta_C - zeta_0)
    assert interaction_coefficient(0.01, 0.008, 0.007, 0.005) == pytest.approx(1 - 0.005 / 0.005)
    assert interaction_coefficient(0.01, 0.012, 0.009, 0.0105) == pytest.approx(
        1 - 0.0105 / 0.011, rel=1e-12)
    # less stable than the linear combination -> positive
    assert interaction_coefficient(0.01, 0.012, 0.009, 0.010) > 0


def test_baseline_superposition_within_a_few_percent():
    t = interaction_table(representative_model())
    assert set(t.names) == {"S4", "S5", "S6", "S7", "F1", "F2"}
    # H&D baseline: "all interaction coefficients were 0.03 or less"
    assert np.max(np.abs(t.ic)) < 0.03, dict(zip(t.names, t.ic, strict=True))
    np.testing.assert_allclose(t.zeta_linear, t.zeta_p + t.zeta_c - t.zeta_0, rtol=1e-14)


def test_breakdown_near_crossing_pair_deviations_opposite():
    m = representative_model()
    sw = sweep(m, "feedline_freq", [1.0, 1.4], engine_gain=4.0)
    i5, i1 = sw.names.index("S5"), sw.names.index("F1")
    dev5 = sw.zeta_pc[:, i5] - sw.zeta_linear[:, i5]
    dev1 = sw.zeta_pc[:, i1] - sw.zeta_linear[:, i1]
    assert abs(dev5[1]) > 5 * abs(dev5[0]), "deviation grows near the S5/F1 crossing"
    # H&D fig. 25: the pair's interactions are equal in size and opposite in sign
    assert dev5[1] * dev1[1] < 0 and abs(dev5[1] + dev1[1]) < 0.1 * abs(dev5[1])


def test_sweep_rejects_bad_parameters():
    m = representative_model()
    with pytest.raises(InputError, match="parameter"):
        sweep(m, "bogus", [1.0])
    with pytest.raises(InputError, match="positive"):
        sweep(m, "engine_gain", [0.0])
    with pytest.raises(InputError, match="unknown"):
        sweep(m, "engine_gain", [1.0], nope=2.0)


def test_slosh_augmentation_is_the_two_mass_system():
    # one flexible mode (generalized mass M, shape phi at the attach point) and a slosh
    # mass m on a spring: M_tot = [[M + m phi^2, m phi], [m phi, m]], K = diag(M w^2, m ws^2)
    from dataclasses import replace

    from lvctl.pogo import SloshMode

    base = representative_model()
    mode = StructuralMode("S", 1.5, 0.0, 2e5, lateral_gimbal=1.0)
    sl = SloshMode("SL", 4e4, 0.6, 0.0, {"S": 0.7})
    fl = replace(base.feedline, reaction_forces=False)
    m = CoupledModel(modes=(mode,), feedline=fl, engine=base.engine, control=base.control,
                     slosh=(sl,))
    ev = _roots(assemble_coupled(m, pogo=False, control=False))
    w, ws, phi = 2 * np.pi * 1.5, 2 * np.pi * 0.6, 0.7
    mm = np.array([[2e5 + 4e4 * phi**2, 4e4 * phi], [4e4 * phi, 4e4]])
    kk = np.diag([2e5 * w**2, 4e4 * ws**2])
    import scipy.linalg
    lam = scipy.linalg.eigh(kk, mm, eigvals_only=True)
    for om in np.sqrt(lam):
        assert np.min(np.abs(ev - 1j * om)) / om < 1e-9


def test_engine_rows_give_the_engine_transfer_function():
    # solve the assembled engine rows for p_c with p_s prescribed
    p = assemble_coupled(representative_model(), pogo=True, control=False)
    en = representative_model().engine
    vd, pc, ps = p.names.index("Vd"), p.names.index("pc"), p.names.index("ps")
    rows = [int(np.flatnonzero(p.K[:, pc] == 1.0)[0])]  # eq. 35 row (p_c coefficient 1)
    rows.append(int(np.flatnonzero(p.D[:, pc] == en.combustion_lag_s)[0]))  # eq. 36 row
    for s in (0.5j, 2j * np.pi * 3.0, -1.0 + 20j):
        a = np.array([[s * s * p.M[r, vd] + s * p.D[r, vd] + p.K[r, vd],
                       s * s * p.M[r, pc] + s * p.D[r, pc] + p.K[r, pc]] for r in rows])
        b = -np.array([s * s * p.M[r, ps] + s * p.D[r, ps] + p.K[r, ps] for r in rows])
        x = np.linalg.solve(a, b)
        assert x[1] == pytest.approx(en.pc_over_ps(s), rel=1e-12)
    # nominal low-frequency gain 0.25 (H&D's preliminary engine is of that order)
    assert abs(en.pc_over_ps(1e-6j)) == pytest.approx(0.25, rel=1e-3)
