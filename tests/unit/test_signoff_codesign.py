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


def test_the_design_is_the_same_for_any_number_of_workers(vehicle):
    # a generation is scored as a whole (scipy's deferred updating): on two processes the
    # same scores come back in the same order, so the same design, to the bit
    space = CodesignSpace(knots_t_s=(1.0, 150.0), accel_corner_bounds_hz=None)
    kw = dict(template=TPL, space=space, dispersions=DEFAULT_DISPERSIONS[:1], maxiter=3,
              popsize=3, seed=4)
    one = codesign(vehicle, T[:2], workers=1, **kw)
    two = codesign(vehicle, T[:2], workers=2, **kw)
    assert one.worst_slack == two.worst_slack and one.n_evaluations == two.n_evaluations
    assert one.omega_c_rad_s.tobytes() == two.omega_c_rad_s.tobytes()
    assert one.zeta_c.tobytes() == two.zeta_c.tobytes()
    assert one.filter_params == two.filter_params
    assert one.slack_per_loop.tobytes() == two.slack_per_loop.tobytes()


@pytest.mark.parametrize("workers", [0, -2, 1.5, True])
def test_bad_worker_counts_are_refused_by_name(vehicle, workers):
    with pytest.raises(InputError, match="workers"):
        codesign(vehicle, T[:2], template=TPL, space=CodesignSpace(knots_t_s=(1.0, 150.0)),
                 workers=workers)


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


def test_guidance_bandwidth_is_a_seventh_of_the_late_omega_c_and_is_checked(vehicle):
    """The shipped blended design: a seventh of its lowest omega_c after max q passes the
    sign-off's guidance check; the rule gives the saturn_v_filter.toml design's hand-chosen
    0.05 rad/s (0.347 / 7); a bandwidth given is checked and never changed, and one too
    fast for the attitude loop fails."""
    from lvctl.design.filter_file import read_filter
    from lvctl.design.guidance_pick import SEPARATION, pick_guidance

    ff = read_filter(examples.path("saturn_v_class").with_name("saturn_v_filter_blended.toml"))
    vb = ff.flown_on(vehicle)
    t = np.linspace(1.0, 150.45, 40)
    sched = ff.schedule.design(vb, t)
    q = rigid_coefficients(vb, vb.nominal, t).q_Pa
    late = t[np.arange(t.size) > int(np.argmax(q))]
    want = SEPARATION * float(np.min(np.interp(late, sched.t_s, sched.omega_c_rad_s)))
    g = pick_guidance(vb, sched, ff, t, requirements=Requirements(), sample_time_s=0.025)
    assert g.derived and g.meets and g.omega_rad_s == pytest.approx(want, rel=1e-12)
    f0 = read_filter(examples.path("saturn_v_class").with_name("saturn_v_filter.toml"))
    tk = np.union1d(t, f0.schedule.t_s)  # slices at the knots: the 130 s one, 0.347 rad/s
    s0 = f0.schedule.design(vehicle, tk)
    lk = tk[tk > t[int(np.argmax(q))]]
    w0 = SEPARATION * float(np.min(np.interp(lk, s0.t_s, s0.omega_c_rad_s)))
    assert w0 == pytest.approx(f0.schedule.guidance_omega_rad_s, rel=0.01), \
        "the rule gives the 0.05 rad/s chosen by hand for saturn_v_filter.toml (0.0496)"
    fast = pick_guidance(vb, sched, ff, t, requirements=Requirements(), sample_time_s=0.025,
                         omega_rad_s=0.5)
    assert not fast.derived and fast.omega_rad_s == 0.5 and not fast.meets
    assert "FAILS" in fast.note
