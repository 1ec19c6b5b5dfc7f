"""One requirement model: the searches and the sign-off score a loop by the same rule.

Closed forms for the rule (lvctl.signoff.rules), then agreement of the co-design's and
the filter search's grid evaluation with the sign-off's exact margins on a bundled
design, at drift tolerances just either side of a drift root, and of the two CLIs.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from lvctl import examples
from lvctl.cli.main import main as cli
from lvctl.design.codesign import CodesignProblem, CodesignSpace
from lvctl.design.filter_file import read_filter
from lvctl.design.search import _One, _Scorer
from lvctl.design.templates import DEFAULT_DISPERSIONS, dispersed_plants, saturn_template
from lvctl.errors import InputError
from lvctl.io import read_table
from lvctl.signoff import Requirements, SignoffSpec, rules
from lvctl.signoff.loops import sampled_loops
from lvctl.signoff.run import vehicle_signoff


def test_divergence_rule_closed_form():
    req = Requirements(drift_tolerance_rad_s=1e-3)
    s = np.array([[-1.0 + 2j, -1.0 - 2j, 5e-4],      # drift root accepted
                  [-1.0 + 2j, -1.0 - 2j, 2e-3],      # real, outside the tolerance: unstable
                  [-1.0, 1e-4 + 1e-4j, 1e-4 - 1e-4j],  # complex: never a drift root
                  [-0.5, -np.inf, -2e-4]])           # z = 0 root, stable drift root
    cl = rules.closed_loop(s, req)
    np.testing.assert_array_equal(cl.stable, [True, False, False, True])
    np.testing.assert_array_equal(cl.drift_present, [True, False, False, True])
    np.testing.assert_allclose(cl.worst_real_rad_s, [-1.0, 2e-3, 1e-4, -0.5], rtol=0, atol=0)
    assert cl.drift_root_rad_s[0] == 5e-4 and cl.drift_root_rad_s[3] == -2e-4
    assert math.isnan(cl.drift_root_rad_s[1])
    st = rules.stability_slack(cl)
    assert st[0] == math.inf and st[1] == pytest.approx(-1.0 - 10 * 2e-3, abs=1e-12)
    # a sampled loop: s = log(z) / T
    z = np.exp(np.array([5e-4, -0.3 + 1j]) * 0.025)
    np.testing.assert_allclose(rules.roots_s(z, 0.025), [5e-4, -0.3 + 1j], atol=1e-12)


def test_slack_formulas_and_counted_crossovers():
    req = Requirements()
    assert rules.gm_slack(-3.0, req) == pytest.approx(-0.5, abs=1e-12)
    assert rules.pm_slack(45.0, req) == pytest.approx(0.5, abs=1e-12)
    s, sg, sp = rules.mode_slack(-9.0, 170.0, req, "either")
    assert sg == pytest.approx(0.5, abs=1e-12) and sp == pytest.approx(1 - 170 / 60, abs=1e-12)
    assert s == sg
    assert rules.mode_slack(0.0, 30.0, req, "gain")[0] == pytest.approx(-1.0, abs=1e-12)
    assert rules.mode_slack(0.0, 30.0, req, "phase")[0] == pytest.approx(0.5, abs=1e-12)
    band = req.drift_band_hz
    assert band == pytest.approx(5e-3 / (2 * np.pi), rel=1e-15)
    f = np.array([0.0, 0.5 * band, band, 1.01 * band])
    np.testing.assert_array_equal(rules.counted_gain(f, True, req), [0, 0, 0, 1])
    np.testing.assert_array_equal(rules.counted_gain(f, False, req), [1, 1, 1, 1])
    per_loop = rules.counted_phase(np.stack([f, f]), np.array([True, False]), req)
    np.testing.assert_array_equal(per_loop, [[0, 0, 0, 1], [1, 1, 1, 1]])


def test_grid_slack_of_an_integrator_with_delay():
    # L(jw) = K exp(-j w tau) / (j w): gain crossover w = K, PM = 90 deg - K tau;
    # phase crossover w_p = pi / (2 tau), GM = -20 log10(K / w_p)
    K, tau = 2.0, 0.3
    f = np.concatenate([[0.0], np.geomspace(1e-3, 20.0, 200_001)])
    w = 2 * np.pi * f[1:]
    L = np.concatenate([[-1e12], K * np.exp(-1j * w * tau) / (1j * w)])[None]
    req = Requirements(phase_margin_deg=30.0, gain_margin_db=6.0)
    pm = 90.0 - math.degrees(K * tau)
    gm = -20 * math.log10(K / (math.pi / (2 * tau)))
    want = min(pm / 30 - 1, abs(gm) / 6 - 1)
    got = rules.grid_slack(L, np.zeros((1, 0, 1)), f, req, drift_present=np.array([False]))
    # linear interpolation between grid points 1e-4 apart in log: error ~1e-8 relative
    assert got[0] == pytest.approx(want, abs=1e-6), (got, pm, gm)
    # the delay margin of the crossing, PM / w_c, when required
    req_d = Requirements(min_delay_margin_s=0.1)
    got = rules.grid_slack(L, np.zeros((1, 0, 1)), f, req_d, drift_present=np.array([False]))
    tau_m = math.radians(pm) / K
    assert got[0] == pytest.approx(min(want, tau_m / 0.1 - 1), abs=1e-5)


def test_requirements_name_the_bad_field():
    with pytest.raises(InputError, match="drift_tolerance_rad_s=-1"):
        Requirements(drift_tolerance_rad_s=-1.0)
    with pytest.raises(InputError, match="bending_policy='both'"):
        Requirements(bending_policy="both")
    with pytest.raises(InputError, match="phase_margin_deg=nan"):
        Requirements(phase_margin_deg=float("nan"))
    with pytest.raises(InputError, match="requirements="):
        SignoffSpec(requirements={"gain_margin_db": 6})


@pytest.fixture(scope="module")
def shipped():
    v = examples.load("saturn_v_class")
    path = examples.path("saturn_v_class").with_name("saturn_v_filter.toml")
    ff = read_filter(path)
    t = np.linspace(1.0, float(v.nominal.t_s[-1]), 8)
    sched = ff.schedule.design(v, t, trajectory=v.nominal)
    so = vehicle_signoff(v, sched, t, filter=ff.forward_filter(),
                         channel_filters=ff.channel_filters(), guidance=None)
    return v, ff, path, t, sched, so


def _codesign_point(ff, path):
    from lvctl.design.codesign_job import start_point

    tpl = saturn_template(second_lead=True)
    space = CodesignSpace(knots_t_s=ff.schedule.t_s, omega_bounds_rad_s=(0.3, 1.4),
                          zeta_bounds=(0.35, 0.85), zeta_per_knot=True,
                          accel_corner_bounds_hz=(0.003, 0.05))
    return tpl, space, start_point(path, tpl, space, "drift-minimum")


def test_codesign_search_and_signoff_agree_near_the_drift_tolerance(shipped):
    v, ff, path, t, sched, so = shipped
    roots = np.array([s.drift_root_rad_s for s in so.nominal.slices])
    k = int(np.nanargmax(roots))
    r = roots[k]
    assert r > 0, "the shipped design's largest drift root is a slow divergence"
    tpl, space, u = _codesign_point(ff, path)
    for tol, accepted in ((r * (1 - 1e-3), False), (r * (1 + 1e-3), True)):
        req = Requirements(drift_tolerance_rad_s=tol)
        ref = vehicle_signoff(v, sched, t, filter=ff.forward_filter(),
                              channel_filters=ff.channel_filters(), guidance=None,
                              spec=SignoffSpec(requirements=req)).nominal
        exact = np.array([s.worst_slack for s in ref.slices])
        meets = np.array([s.meets for s in ref.slices])
        np.testing.assert_array_equal(exact >= 0, meets, "worst_slack >= 0 iff no failure")
        assert ref.slices[k].stable == accepted, (tol, r)
        if not accepted:
            assert any("slow drift outside drift_tolerance_rad_s" in f
                       for f in ref.slices[k].failures), ref.slices[k].failures
        prob = CodesignProblem(v, t, template=tpl, space=space, law="drift-minimum",
                               dispersions=DEFAULT_DISPERSIONS[:1], requirements=req)
        per, stable = prob.evaluate(u)
        np.testing.assert_array_equal(stable, [s.stable for s in ref.slices])
        np.testing.assert_array_equal(per >= 0, meets, f"codesign vs sign-off verdict, tol {tol}")
        # crossings interpolated on the search grid vs Brent-refined exact crossings
        np.testing.assert_allclose(per, exact, atol=2e-3, err_msg="codesign vs sign-off slack")
        # the filter search tries forward filters on the loop without one
        bare = sampled_loops(dispersed_plants(v, t, dispersions=DEFAULT_DISPERSIONS[:1])
                             ["nominal"], sched, channel_filters=ff.channel_filters(),
                             sample_time_s=ref.loops.dt)
        sc = _Scorer([_One(bare, j) for j in range(len(bare))], bare.dt, req, prob.f)
        got, st2 = sc.slack(ff.forward_filter())
        np.testing.assert_array_equal(got >= 0, meets, f"filter search vs sign-off, tol {tol}")
        np.testing.assert_allclose(got, exact, atol=2e-3, err_msg="search vs sign-off slack")


def test_codesign_and_stability_cli_agree(tmp_path, capsys):
    # the same requirement options on both commands, the same slices: the same verdict
    for tol in ("5e-3", "1e-5"):
        out, gains = tmp_path / f"f{tol}.toml", tmp_path / f"g{tol}.csv"
        common = ["--drift-tolerance-rad-s", tol, "--pm-deg", "25"]
        rc_c = cli(["codesign", "saturn_v_class", "--out", str(out), "--schedule-out",
                    str(gains), "--slices", "3", "--design-slices", "3", "--rounds", "0",
                    "--no-dispersions", "--knots", "1", "150.45", "--maxiter", "1",
                    "--popsize", "1", "--polish", "5", "--schedule-slices", "3", "--quiet",
                    "--law", "drift-minimum", *common])
        assert rc_c in (0, 1), capsys.readouterr().err
        rep = tmp_path / f"rep{tol}"
        rc_s = cli(["stability", "saturn_v_class", "--schedule", str(gains), "--filter",
                    str(out), "--slices", "3", "--no-guidance", "--no-plots", "--report",
                    str(rep), *common])
        text = capsys.readouterr().out
        assert rc_s == rc_c, f"tolerance {tol}: codesign exit {rc_c}, stability exit {rc_s}\n" \
                             f"{text}"
        design = read_filter(out).design
        assert design["meets"] == (rc_c == 0)
        if tol == "1e-5":
            tab = read_table(next(rep.glob("*margins*.csv")))
            assert rc_s == 1 and (tab.columns["stable"] == 0).any(), \
                "a 1e-5 rad/s tolerance rejects the drift roots of this law"
