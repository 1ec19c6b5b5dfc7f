"""POGO modal data from the vehicle's beam: closed forms, normalisation, consistency."""

import dataclasses

import numpy as np
import pytest

from lvctl.errors import InputError, VehicleError
from lvctl.examples import load
from lvctl.models.slices import beam_running_mass
from lvctl.modes import axial_modes
from lvctl.pogo import Engine, FeedLine, loop_gain
from lvctl.pogo.vehicle_modes import default_mode_times, vehicle_pogo_modes

EA = 2.0e9  # N, uniform rod (the bundled uniform_beam has no EA_N)
L = 24.0  # uniform_beam length
STATIONS = {"lox": (10.0, 0.0), "fuel": (3.0, 1.5)}


def _uniform(*, gimbal_m: float = 0.0, damping: float | None = None):
    v = load("uniform_beam")
    b = v.structure.beam
    b = dataclasses.replace(b, EA_N=(EA,) * len(b.x_m),
                            damping=b.damping if damping is None else damping)
    stages = (dataclasses.replace(v.stages[0], gimbal_station_m=gimbal_m),)
    return dataclasses.replace(v, structure=dataclasses.replace(v.structure, beam=b),
                               stages=stages)


def test_uniform_rod_frequencies_shapes_and_generalized_mass():
    v = _uniform()
    t = [0.0, 50.0, 111.111111]
    modes = vehicle_pogo_modes(v, t, lines=STATIONS, n_modes=3, n_elements=400)
    for j, tj in enumerate(t):
        m_lin = v.at(tj).mass_kg / L  # uniform running mass consistent with the mass table
        c = np.sqrt(EA / m_lin)
        for n, mode in enumerate(modes, start=1):
            # free-free rod: f_n = n c / 2L, U_n = cos(n pi x / L), M_n = m L / 2
            # (linear elements over-estimate f by (n pi h / L)^2 / 24: 2.3e-5 for n = 3,
            # h = L / 400; M_n errs by about 4 times that)
            assert mode.freq_hz[j] == pytest.approx(n * c / (2 * L), rel=3e-5)
            assert mode.generalized_mass_kg[j] == pytest.approx(m_lin * L / 2, rel=1.2e-4)
            assert mode.shape_engine[j] == 1.0
            for name, (xt, xp) in STATIONS.items():
                assert mode.shape_tank[name][j] == pytest.approx(np.cos(n * np.pi * xt / L),
                                                                 abs=1e-6)
                assert mode.shape_pump[name][j] == pytest.approx(np.cos(n * np.pi * xp / L),
                                                                 abs=1e-6)
    assert [m.name for m in modes] == ["L1", "L2", "L3"]
    assert all(m.lines == ("lox", "fuel") for m in modes)


def test_normalised_at_the_engine_station():
    # engine (gimbal) 2 m forward of the rod end: U_n(x) / U_n(x_e), M_n / U_n(x_e)^2
    xe = 2.0
    v = _uniform(gimbal_m=xe)
    mode = vehicle_pogo_modes(v, [0.0], lines=STATIONS, n_modes=2, n_elements=400)
    m_lin = v.at(0.0).mass_kg / L
    for n, md in enumerate(mode, start=1):
        ce = np.cos(n * np.pi * xe / L)
        assert md.shape_engine[0] == pytest.approx(1.0, abs=1e-12)
        assert md.shape_tank["lox"][0] == pytest.approx(np.cos(n * np.pi * 10.0 / L) / ce,
                                                        abs=1e-6)
        assert md.generalized_mass_kg[0] == pytest.approx(m_lin * L / 2 / ce**2, rel=1e-4)


def test_loop_gain_invariant_under_mode_scaling():
    # K_T P = U_e C_T A_t / M (rho h U_t, A U_p ...) is invariant under U -> c U, M -> c^2 M:
    # the normalisation at the engine is a convention, not an approximation
    v = load("saturn_v_class")
    mode = vehicle_pogo_modes(v, [120.0], lines=STATIONS, n_modes=1)[0].at(120.0)
    c = -2.7
    scaled = dataclasses.replace(
        mode, shape_engine=c * mode.shape_engine,
        generalized_mass_kg=c**2 * mode.generalized_mass_kg,
        shape_tank={k: c * u for k, u in mode.shape_tank.items()},
        shape_pump={k: c * u for k, u in mode.shape_pump.items()})
    lines = [FeedLine("lox", 1141.0, 3.0, 0.03, 3e4, 0.73, 7.0, 1.5, 8e3, 9e5),
             FeedLine("fuel", 810.0, 2.0, 0.007, 6e3, 0.73, 18.0, 1.2, 1.6e4, 2e6)]
    eng = Engine(1.68, 3.26, 1770.0, 0.003)
    s = 2j * np.pi * np.linspace(1.0, 30.0, 50)
    np.testing.assert_allclose(loop_gain(s, [scaled], lines, eng), loop_gain(s, [mode], lines, eng),
                               rtol=1e-12)


def test_saturn_modes_consistent_with_running_mass_and_stiffness():
    v = load("saturn_v_class")
    t = 120.0
    md = vehicle_pogo_modes(v, [t], lines=STATIONS, n_modes=2)
    b = v.structure.beam
    m = beam_running_mass(v, t)
    ms = axial_modes(b.x_m, b.EA_N, m, n_modes=2)
    x = ms.nodes_m
    mx = np.interp(x, b.x_m, m)
    ea = np.interp(0.5 * (x[1:] + x[:-1]), b.x_m, b.EA_N)  # EA linear: exact on an element
    for i in range(2):
        u = ms.u[i]
        # direct integration of m U^2 (piecewise linear product, Simpson per element: exact)
        um, mm = 0.5 * (u[1:] + u[:-1]), 0.5 * (mx[1:] + mx[:-1])
        h = np.diff(x)
        gen = np.sum(h / 6 * (mx[:-1] * u[:-1] ** 2 + 4 * mm * um**2 + mx[1:] * u[1:] ** 2))
        assert md[i].generalized_mass_kg[0] == pytest.approx(gen, rel=1e-9)
        # Rayleigh quotient integral EA U'^2 / integral m U^2 = omega^2 for the FE eigenvector
        # (EA linear on each element: its mean times the constant slope squared is exact)
        k = np.sum(ea * (np.diff(u) / h) ** 2 * h)
        assert np.sqrt(k / gen) / (2 * np.pi) == pytest.approx(md[i].freq_hz[0], rel=1e-9)
        # the beam's own damping (Sleeper's 0.01) unless another is given
        assert md[i].damping[0] == b.damping
    # the total mass is the mass table's (beam_running_mass reconciles the two)
    assert ms.mass_kg == pytest.approx(v.at(t).mass_kg, rel=1e-6)


def test_modes_tracked_by_order_and_stiffen_as_propellant_burns():
    v = load("saturn_v_class")
    t = default_mode_times(v, n=6)
    assert t[0] == 0.0 and t[-1] == pytest.approx(150.45)
    l1, l2 = vehicle_pogo_modes(v, t, lines=STATIONS, n_modes=2, damping=0.02)
    assert np.all(l1.freq_hz < l2.freq_hz)
    assert np.all(np.diff(l1.freq_hz) > 0), l1.freq_hz  # lighter vehicle, same stiffness
    assert np.all(np.diff(l1.generalized_mass_kg) < 0)
    assert np.all(l1.damping == 0.02)
    # first mode: engine and LOX tank bottom move in phase (no node between them)
    assert np.all(l1.shape_tank["lox"] > 0)


def test_errors():
    v = load("saturn_v_class")
    with pytest.raises(InputError, match=r"'lox'.*tank_station_m = 120.0 is off the beam"):
        vehicle_pogo_modes(v, [10.0], lines={"lox": (120.0, 0.0)})
    with pytest.raises(VehicleError, match="t = 200"):
        vehicle_pogo_modes(v, [200.0], lines=STATIONS)
    with pytest.raises(InputError, match="strictly increasing"):
        vehicle_pogo_modes(v, [10.0, 5.0], lines=STATIONS)
    with pytest.raises(InputError, match="n_modes"):
        vehicle_pogo_modes(v, [10.0], lines=STATIONS, n_modes=0)
    no_ea = load("uniform_beam")
    with pytest.raises(VehicleError, match="EA_N"):
        vehicle_pogo_modes(no_ea, [0.0], lines=STATIONS)
    with pytest.raises(InputError, match="no tank_station_m"):
        vehicle_pogo_modes(v, [10.0], lines=[FeedLine("lox", 1141.0, 3.0, 0.03, 3e4, 0.73,
                                                      7.0, 1.5)])
