import control
import numpy as np
import pytest

from lvctl.errors import InputError
from lvctl.signoff.requirements import ModeWindow, Requirements, evaluate_margins
from lvctl.design.synthetic import SyntheticVehicle, synthetic_loop
from lvctl.stability.freqresp import freqresp_systems

RIGID = SyntheticVehicle(bending_hz=(), bending_damping=(), bending_gain=(), attitude_slope=(),
                         rate_slope=(), slosh_hz=(), slosh_damping=(), slosh_coupling=())


def test_rigid_margins_match_python_control():
    loop = synthetic_loop(RIGID)
    f = np.concatenate([[0.0], np.geomspace(1e-4, 5.0, 40000)])
    L = freqresp_systems([loop], f)[:, :, 0, 0]
    m = evaluate_margins(L, f, rigid_band_hz=(0.0, 5.0), modes=())
    gm, pm, _sm, wpc, wgc, _wms = control.stability_margins(loop, returnall=True)
    gm_db = 20 * np.log10(np.asarray(gm))
    k = np.argmin(np.abs(gm_db))
    assert abs(m.gm_db[0] - gm_db[k]) < 0.01, "smallest |GM| as python-control (0.01 dB)"
    assert abs(m.pm_deg[0] - np.min(pm)) < 0.01, "smallest PM as python-control (0.01 deg)"
    assert abs(m.crossover_hz[0] - np.max(wgc) / (2 * np.pi)) < 1e-4
    # the aerodynamically unstable vehicle has a low-frequency crossover with |L| > 1
    assert m.gm_db[0] < 0


def test_mode_peak_gain_and_phase_closed_form():
    # L = K w^2/(s^2 + 2 zeta w s + w^2) plus nothing else: peak K/(2 zeta sqrt(1 - zeta^2))
    K, zeta, w = 0.3, 0.02, 2 * np.pi * 2.0
    sys = control.ss(control.tf([K * w * w], [1, 2 * zeta * w, w * w]))
    f = np.geomspace(0.5, 8.0, 200001)
    L = freqresp_systems([sys], f)[:, :, 0, 0]
    m = evaluate_margins(L, f, rigid_band_hz=(0.5, 0.6), modes=[ModeWindow("b", 1.5, 2.5)])
    peak = 20 * np.log10(K / (2 * zeta * np.sqrt(1 - zeta**2)))
    assert abs(m.mode_peak_db[0, 0] - peak) < 1e-4
    wr = w * np.sqrt(1 - 2 * zeta**2)
    ph = np.degrees(np.angle(K * w * w / (w * w - wr**2 + 2j * zeta * w * wr)))
    assert abs(m.mode_phase_deg[0, 0] - ph) < 0.05
    # peak 17.5 dB > -6: not gain stabilised; phase ~ -89 deg: outside (-60, 60)
    assert not m.mode_gain_ok[0, 0] and not m.mode_phase_ok[0, 0]
    assert m.slack[0, 2] == pytest.approx(max((-6 - peak) / 6, 1 - abs(ph) / 60), abs=1e-3)
    wide = evaluate_margins(L, f, rigid_band_hz=(0.5, 0.6), modes=[ModeWindow("b", 1.5, 2.5)],
                            requirements=Requirements(phase_window_deg=(-120.0, 0.0)))
    assert wide.mode_phase_ok[0, 0], "a stated window (-120, 0) accepts -89 deg"


def test_policy_and_outside_windows():
    K, zeta, w = 0.1, 0.05, 2 * np.pi * 2.0
    sys = control.ss(control.tf([K * w * w], [1, 2 * zeta * w, w * w]))
    f = np.geomspace(0.5, 8.0, 4000)
    L = freqresp_systems([sys], f)[:, :, 0, 0]
    # peak 0 dB (K/(2 zeta) = 1), phase -90: fails gain; "phase" policy fails, too
    for policy in ("gain", "phase", "either"):
        m = evaluate_margins(L, f, rigid_band_hz=(0.5, 0.6), modes=[ModeWindow("b", 1.5, 2.5,
                                                                                policy)])
        assert m.worst[0] < 0
    # without a window the same resonance is caught by the outside-windows check
    m = evaluate_margins(L, f, rigid_band_hz=(0.5, 0.6), modes=[ModeWindow("x", 5.0, 6.0)])
    assert abs(m.other_peak_db[0] - 20 * np.log10(K / (2 * zeta * np.sqrt(1 - zeta**2)))) < 0.01
    assert m.slack[0, -1] < 0


def test_bad_windows():
    with pytest.raises(InputError):
        ModeWindow("b", 2.0, 1.0)
    with pytest.raises(InputError):
        ModeWindow("b", 1.0, 2.0, "maybe")
    with pytest.raises(InputError):
        Requirements(phase_window_deg=(10.0, -10.0))
    f = np.geomspace(0.1, 1.0, 10)
    with pytest.raises(InputError):
        evaluate_margins(np.ones((1, 10)), f, rigid_band_hz=(0.1, 1.0),
                         modes=[ModeWindow("b", 5.0, 6.0)])
