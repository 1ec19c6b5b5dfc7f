"""Vehicle loops against python-control's interconnect of the same blocks."""

import control
import numpy as np
import pytest

from lvctl import examples
from lvctl.autopilot import Gains
from lvctl.filters import low_pass_1
from lvctl.models import linearize
from lvctl.signoff.vehicle_loops import FilterSet, closed_loops, open_loops


@pytest.fixture(scope="module")
def setup():
    v = examples.load("saturn_v_class")
    plant = linearize(v, np.array([40.0, 75.0]), n_modes=2)
    gains = Gains(a0=[0.9, 1.1], a1_s=[0.8, 0.9], g2_s2_per_m=[0.01, 0.02], b0=[0.0, 0.1])
    filters = FilterSet(rate=low_pass_1(corner_hz=2.0), forward=low_pass_1(corner_hz=0.239))
    return plant, gains, filters


def _reference(plant, gains, filters, k):
    sysp = plant.statespace(k)
    law = gains.control_law(k, rate_filter=filters.rate, forward_filter=filters.forward)
    K = law.state_space(name="law")
    P = control.ss(sysp.A, sysp.B, sysp.C, sysp.D, inputs=list(sysp.input_labels),
                   outputs=list(sysp.output_labels), name="plant")
    return P, K


def test_open_loop_at_beta_cmd_matches_interconnect(setup):
    plant, gains, filters = setup
    loops = open_loops(plant, gains, filters=filters)
    f = np.logspace(-2, 1, 40)
    for k in range(len(loops)):
        P, K = _reference(plant, gains, filters, k)
        meas = control.ss([], [], [], np.eye(4), inputs=["theta_gyro", "q_gyro", "a_acc", "alpha"],
                          outputs=["theta_err", "q", "a_acc_in", "alpha_in"], name="meas")
        K2 = control.ss(K.A, K.B, K.C, K.D, inputs=["theta_err", "q", "a_acc_in", "alpha_in"],
                        outputs=["beta_c"], name="law")
        ol = control.interconnect([P, meas, K2], inplist=["plant.beta_cmd"], outlist=["law.beta_c"],
                                  check_unused=False,
                                  connections=[["meas.theta_gyro", "plant.theta_gyro"],
                                               ["meas.q_gyro", "plant.q_gyro"],
                                               ["meas.a_acc", "plant.a_acc"],
                                               ["meas.alpha", "plant.alpha"],
                                               ["law.theta_err", "meas.theta_err"],
                                               ["law.q", "meas.q"],
                                               ["law.a_acc_in", "meas.a_acc_in"],
                                               ["law.alpha_in", "meas.alpha_in"]])
        ref = -control.frequency_response(ol, 2 * np.pi * f).complex.ravel()
        ours = control.frequency_response(loops.statespace(k), 2 * np.pi * f).complex.ravel()
        np.testing.assert_allclose(ours, ref, rtol=1e-9, atol=1e-14)


def test_breaking_at_a_measurement_gives_the_same_closed_loop(setup):
    plant, gains, filters = setup
    a = open_loops(plant, gains, filters=filters)
    b = open_loops(plant, gains, filters=filters, break_at="q_gyro")
    cl = closed_loops(plant, gains, filters=filters)
    for k in range(len(a)):
        # closing L/(1+L) at either point gives the poles of the closed loop
        ref = np.sort_complex(np.linalg.eigvals(cl.A[k]))
        for loop in (a, b):
            s = loop.statespace(k)
            closed = control.feedback(s, 1)
            got = np.sort_complex(np.linalg.eigvals(closed.A))
            np.testing.assert_allclose(got, ref, rtol=1e-7, atol=1e-9)


def test_closed_loop_matches_interconnect(setup):
    plant, gains, filters = setup
    cl = closed_loops(plant, gains, filters=filters)
    f = np.logspace(-2, 1, 30)
    for k in range(len(cl)):
        P, K = _reference(plant, gains, filters, k)
        K2 = control.ss(K.A, K.B, K.C, K.D, inputs=["theta_gyro", "q_gyro", "a_acc", "alpha"],
                        outputs=["beta_cmd"], name="law")
        sys = control.interconnect([P, K2], inplist=["plant.alpha_w"],
                                   outlist=["plant.alpha", "plant.M_sta120", "law.beta_cmd"],
                                   check_unused=False)
        ref = control.frequency_response(sys, 2 * np.pi * f).complex
        full = cl.statespace(k)
        idx = [cl.output_names.index(n) for n in ("alpha", "M_sta120", "beta_cmd")]
        ours = control.frequency_response(full, 2 * np.pi * f).complex[idx]
        np.testing.assert_allclose(ours, ref, rtol=1e-8, atol=1e-6)
