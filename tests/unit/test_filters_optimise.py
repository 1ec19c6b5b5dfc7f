import control
import numpy as np
import pytest
from scipy.optimize import brentq

from lvctl.errors import InputError
from lvctl.filters import bilinear
from lvctl.design.filter_search import FrozenLoop, low_pass_notch_template, optimise_filter
from lvctl.design.synthetic import synthetic_design_loops
from lvctl.plot.filters import filter_bode_figure, filter_design_figure


@pytest.fixture(scope="module")
def design():
    # rigid pitch + 2 slosh + 2 bending modes (1.2 / 3.0 Hz, +25 % over flight, x0.9/1/1.1),
    # third-order actuator, 25 ms ZOH sampling: 6 slices x 3 dispersions
    loops = synthetic_design_loops(6)
    tpl = low_pass_notch_template(low_pass_hz=(1.0, 10.0), notch_hz=[(2.0, 6.0)],
                                  lead_deg=(-30.0, 45.0), lead_hz=(0.5, 4.0))
    return loops, optimise_filter(loops, tpl, maxiter=30, popsize=6, n_freq=500, n_fine=1000)


def test_unfiltered_fails_optimised_meets(design):
    loops, d = design
    assert d.unfiltered.worst.min() < -0.5, "the second bending mode is neither gain nor " \
                                            "phase stabilised without a filter"
    assert d.worst_slack >= 0 and d.meets
    assert np.all(d.table["pm_deg"] >= 30) and np.all(np.abs(d.table["gm_db"]) >= 6)


def test_closed_loops_stable_by_python_control(design):
    loops, d = design
    for fl in loops[::4]:
        cl = control.feedback(control.series(d.digital, fl.loop), 1)
        assert np.max(np.abs(cl.poles())) < 1.0, "filtered closed loop stable (control poles)"
    # independent phase margin of one slice: crossover by root finding on python-control's
    # response of the digital series loop
    fl = loops[0]
    sys = control.series(d.digital, fl.loop)

    def resp(f_hz):
        return sys(np.exp(2j * np.pi * f_hz * 0.025))

    fc = brentq(lambda f: abs(resp(f)) - 1.0, 0.5 * d.table["crossover_hz"][0],
                min(1.5 * d.table["crossover_hz"][0], fl.rigid_band_hz[1]), xtol=1e-12)
    pm = np.degrees(np.angle(-resp(fc)))
    assert abs(fc - d.table["crossover_hz"][0]) < 1e-3
    assert abs(pm - d.table["pm_deg"][0]) < 0.05, "grid-interpolated PM within 0.05 deg"


def test_digital_is_bilinear_of_continuous(design):
    _, d = design
    ref = bilinear(d.filter, 0.025)
    assert np.allclose(d.digital.num[0][0], ref.num[0][0], rtol=0, atol=1e-12)
    assert d.digital.dt == 0.025


def test_plots(design, tmp_path):
    _, d = design
    fig = filter_design_figure(d, path=tmp_path / "design.png")
    assert (tmp_path / "design.png").stat().st_size > 1000
    assert len(fig.axes) >= 4
    fig = filter_bode_figure(d.filter, sample_time_s=0.025, path=tmp_path / "bode.png")
    assert (tmp_path / "bode.png").stat().st_size > 1000


def test_input_checks():
    loops = synthetic_design_loops(2)
    tpl = low_pass_notch_template()
    bad = FrozenLoop(loop=control.ss(-1, 1, 1, 0), t_s=0.0, dispersion="x",
                     rigid_band_hz=(0.0, 0.5), modes=loops[0].modes)
    with pytest.raises(InputError):
        optimise_filter([loops[0], bad], tpl)
    renamed = FrozenLoop(loop=loops[1].loop, t_s=1.0, dispersion="x", rigid_band_hz=(0.0, 0.5),
                         modes=loops[1].modes[:1])
    with pytest.raises(InputError):
        optimise_filter([loops[0], renamed], tpl)


def test_loop_at_actuator_matches_synthetic_loop_and_channel_filter():
    from lvctl.filters import ryan_rate_gyro_filter
    from lvctl.stability.filtered import loop_at_actuator
    from lvctl.design.synthetic import SyntheticVehicle, synthetic_loop, synthetic_plant
    from lvctl.stability.freqresp import freqresp_systems

    v = SyntheticVehicle()
    P = synthetic_plant(v)
    f = np.geomspace(0.01, 20.0, 300)
    L = loop_at_actuator(P, {"theta_m": v.a0, "rate_m": v.a1})
    ref = synthetic_loop(v)
    G = freqresp_systems([L, ref], f)[:, :, 0, 0]
    assert np.allclose(G[0], G[1], rtol=1e-12, atol=0)
    T2 = ryan_rate_gyro_filter(b1_s=0.02, b2_s2=4e-4)
    Lf = loop_at_actuator(P, {"theta_m": v.a0, "rate_m": v.a1}, channel_filters={"rate_m": T2})
    s = 2j * np.pi * f
    Py = freqresp_systems([P], f)[0]  # (F, 2, 1)
    expect = v.a0 * Py[:, 0, 0] + v.a1 * Py[:, 1, 0] / (T2.den[0][0][0] * s**2
                                                      + T2.den[0][0][1] * s + 1)
    assert np.allclose(freqresp_systems([Lf], f)[0, :, 0, 0], expect, rtol=1e-10, atol=0)
    with pytest.raises(InputError):
        loop_at_actuator(P, {"nope": 1.0})


def test_template_builds_the_stated_cascade():
    from lvctl.filters import cascade, lead_lag, low_pass_1, low_pass_2, notch
    from lvctl.stability.filtered import filter_response

    tpl = low_pass_notch_template(notch_hz=[(2.0, 6.0)], lead_deg=(-30.0, 45.0),
                                  lag_hz=(0.1, 2.0))
    names = [p.name for p in tpl.params]
    assert names == ["low_pass_hz", "damping", "notch1_hz", "notch1_depth_db", "notch1_width_hz",
                     "lead_deg", "lead_hz", "lag_hz"]
    u = np.array([np.log10(3.0), np.log10(0.5), np.log10(4.0), -12.0, np.log10(1.0), 20.0,
                  np.log10(0.6), np.log10(0.239)])
    p = tpl.to_params(u)
    assert p["low_pass_hz"] == pytest.approx(3.0) and p["notch1_depth_db"] == -12.0
    ref = cascade(low_pass_2(freq_hz=3.0, damping=0.5),
                  notch(freq_hz=4.0, depth_db=-12.0, width_hz=1.0),
                  lead_lag(max_phase_deg=20.0, at_hz=0.6), low_pass_1(corner_hz=0.239))
    f = np.geomspace(0.01, 19.0, 200)
    assert np.allclose(filter_response(tpl.build(**p), f), filter_response(ref, f), rtol=1e-12)
