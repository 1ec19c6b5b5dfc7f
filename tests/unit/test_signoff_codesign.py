"""Co-design of schedule targets and bending filter (lvctl.design.codesign)."""

import numpy as np
import pytest

from lvctl import examples
from lvctl.autopilot import design_gains, rigid_coefficients
from lvctl.errors import InputError
from lvctl.filters import low_pass_1
from lvctl.signoff.requirements import Requirements
from lvctl.design.codesign import CodesignProblem, CodesignSpace, codesign
from lvctl.design.templates import DEFAULT_DISPERSIONS, dispersed_plants, saturn_template
from lvctl.signoff.loops import sampled_loops
from lvctl.design.search import _One, _Scorer

T = np.array([20.0, 75.0, 140.0])
TPL = saturn_template(second_lead=True)
P = {"low_pass_hz": 1.3, "damping": 0.25, "low_pass2_hz": 6.0, "damping2": 0.6,
     "notch_hz": 5.8, "notch_depth_db": -9.7, "notch_width_hz": 2.7,
     "lead_deg": -14.0, "lead_hz": 0.76, "lead2_deg": -11.0, "lead2_hz": 0.52}


@pytest.fixture(scope="module")
def vehicle():
    return examples.load("saturn_v_class")


def _u(tpl, params):
    return [np.log10(params[q.name]) if q.log else params[q.name] for q in tpl.params]


def test_tabulated_channels_equal_the_assembled_state_space_loops(vehicle):
    # independent path: the loop assembled in state space (sampled_loops) and scored
    # by the filter search's scorer (frequency response of the whole loop) against the
    # co-design's per-measurement tables L = F sum g_i H_i P_i
    space = CodesignSpace(knots_t_s=(0.0, 80.0, 160.0))
    w, z, fc = [0.7, 0.95, 0.75], 0.55, 0.007
    u = np.array(w + [z, np.log10(fc)] + _u(TPL, P))
    disp = DEFAULT_DISPERSIONS[:2]
    prob = CodesignProblem(vehicle, T, template=TPL, space=space, dispersions=disp)
    per, stable = prob.evaluate(u)
    coef = rigid_coefficients(vehicle, vehicle.nominal, T)
    g = design_gains(coef, omega_c=np.interp(T, space.knots_t_s, w), zeta_c=z,
                     law="drift-minimum", accelerometer_station_m=vehicle.sensors.accelerometer_m)
    G = np.column_stack([g.a0, g.a1_s, g.g2_s2_per_m, g.b0])
    np.testing.assert_allclose(prob.gains(u), G, rtol=1e-12, err_msg="same closed-form design")
    loops = [sampled_loops(lm, G, channel_filters={"a_acc": low_pass_1(corner_hz=fc)},
                           sample_time_s=0.025)
             for lm in dispersed_plants(vehicle, T, dispersions=disp).values()]
    flat = [_One(sl, k) for sl in loops for k in range(len(sl))]
    sc = _Scorer(flat, 0.025, Requirements(), prob.f)
    ref, ref_stable = sc.slack(TPL.build(**P))
    np.testing.assert_allclose(per, ref, rtol=1e-9, atol=1e-9,
                               err_msg="tabulated channels vs assembled loop (linear algebra)")
    np.testing.assert_array_equal(stable, ref_stable)


def test_search_does_not_lose_its_starting_point(vehicle):
    space = CodesignSpace(knots_t_s=(0.0, 160.0), accel_corner_bounds_hz=None)
    x0 = np.array([0.8, 0.8, 0.5] + _u(TPL, P))
    chan = {"a_acc": low_pass_1(corner_hz=0.007)}
    prob = CodesignProblem(vehicle, T[:2], template=TPL, space=space,
                           dispersions=DEFAULT_DISPERSIONS[:1], channel_filters=chan)
    start = prob.evaluate(x0)[0].min()
    r = codesign(vehicle, T[:2], template=TPL, space=space, dispersions=DEFAULT_DISPERSIONS[:1],
                 channel_filters=chan, x0=x0, maxiter=2, popsize=2, margin_target=1.0,
                 lag_weight=0.0)
    assert r.worst_slack >= start - 1e-12, "elitist search keeps the best point"
    assert r.omega_rule()(np.array([0.0, 160.0])) == pytest.approx(r.omega_c_rad_s)
    assert r.n_evaluations > 0


def test_bad_space_is_named():
    with pytest.raises(InputError, match="knots_t_s"):
        CodesignSpace(knots_t_s=(10.0, 5.0))
    with pytest.raises(InputError, match="zeta_bounds"):
        CodesignSpace(knots_t_s=(0.0,), zeta_bounds=(0.5, 1.2))


def test_outer_approximation_scores_every_slice(vehicle):
    # search on 2 of 4 slices, then add the worst of the rest: the result is scored on
    # all 4 slices and equals the problem's own evaluation there
    t = np.array([10.0, 60.0, 100.0, 140.0])
    space = CodesignSpace(knots_t_s=(0.0, 160.0), accel_corner_bounds_hz=None)
    chan = {"a_acc": low_pass_1(corner_hz=0.007)}
    x0 = np.array([0.8, 0.8, 0.5] + _u(TPL, P))
    disp = DEFAULT_DISPERSIONS[:1]
    r = codesign(vehicle, t, template=TPL, space=space, dispersions=disp, channel_filters=chan,
                 x0=x0, maxiter=1, popsize=1, polish_evaluations=10, design_slices=2,
                 refine_rounds=2)
    prob = CodesignProblem(vehicle, t, template=TPL, space=space, dispersions=disp,
                           channel_filters=chan)
    assert r.slack_per_loop.size == prob.n_loops == 4
    u = np.array(list(r.omega_c_rad_s) + [r.zeta_c[0]] + _u(TPL, r.filter_params))
    np.testing.assert_allclose(prob.evaluate(u)[0], r.slack_per_loop, rtol=1e-10, atol=1e-12,
                               err_msg="result scored on the full grid")
    sub, _ = prob.evaluate(u, loops=[1, 3])
    np.testing.assert_allclose(sub, r.slack_per_loop[[1, 3]], rtol=1e-12, atol=1e-12,
                               err_msg="a subset is the same loops")


@pytest.mark.parametrize("name", ["saturn", "allpass", "gain"])
def test_template_sections_are_the_filter_it_builds(name):
    # the filter file written from a design must be the filter that was scored
    from lvctl.design.codesign_job import TEMPLATES
    from lvctl.filters import cascade
    from lvctl.stability.filtered import filter_response

    tpl = TEMPLATES[name]()
    p = {q.name: (np.sqrt(q.lo * q.hi) if q.log else 0.5 * (q.lo + q.hi) + 7.0)
         for q in tpl.params}
    f = np.geomspace(0.01, 19.0, 400)
    a = filter_response(tpl.build(**p), f, sample_time_s=0.025)
    b = filter_response(cascade(*(s.build() for s in tpl.sections(p))), f, sample_time_s=0.025)
    np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-12, err_msg="same cascade")
