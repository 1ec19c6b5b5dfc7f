"""M, D, K form of the POGO loop against the transfer-function form and Nyquist."""

import numpy as np
import pytest

from lvctl.pogo import (
    Accumulator,
    Engine,
    FeedLine,
    ModalState,
    feed_response,
    loop_gain,
    mode_damping,
    pencil_feed_response,
    pogo_modes,
    pogo_nyquist,
    pogo_pencil,
    unstable_root_count,
)

ENGINE = Engine(1.6, 0.13, 1720.0, 0.002)
LOX = FeedLine("lox", 1141.0, 4.0, 0.0026, 6.05e4, 0.049, 30.0, 1.3, 1.1e5, 3e7,
               accumulator=Accumulator(1e3, 1e5, 2e9))
FUEL = FeedLine("fuel", 810.0, 6.0, 0.0172, 4.5e5, 0.031, 9.9, 1.3, 1e5, 3e7)
M1 = ModalState("m1", 21.0, 0.02, 30000.0, 1.0, {"lox": 0.6, "fuel": 0.9},
                {"lox": 1.0, "fuel": 0.8})
M2 = ModalState("m2", 33.0, 0.015, 1500.0, 0.7, {"lox": -0.2, "fuel": 0.9},
                {"lox": 0.6, "fuel": 0.7})
M3 = ModalState("m3", 12.0, 0.01, 60000.0, 1.0, {"lox": 0.3, "fuel": 0.2},
                {"lox": 1.0, "fuel": 1.0})


def test_pencil_frequency_response_equals_transfer_function_lumped():
    s = 2j * np.pi * np.array([0.5, 5.0, 12.0, 21.0, 30.0, 75.0]) - 1.5
    pen = pogo_pencil([M1, M2, M3], [LOX, FUEL], ENGINE)
    np.testing.assert_allclose(pencil_feed_response(pen, s),
                               feed_response(s, [LOX, FUEL], ENGINE, [M1, M2, M3], lumped=True),
                               rtol=1e-9)


def test_zero_propulsion_gives_structural_roots():
    pen = pogo_pencil([M1, M2], [LOX, FUEL], ENGINE, propulsion_gain=0.0)
    roots = pogo_modes(pen).eigenvalues
    for m in (M1, M2):
        w, z = m.omega_rad_s, m.damping
        s = complex(-z * w, w * np.sqrt(1 - z * z))
        assert np.min(np.abs(roots - s)) / abs(s) < 1e-9


def test_roots_are_zeros_of_one_minus_loop_gain():
    pen = pogo_pencil([M1, M2], [LOX, FUEL], ENGINE, propulsion_gain=3.0)
    ev = pogo_modes(pen).eigenvalues
    ev = ev[np.abs(ev) > 1e-6]
    f = 1 - loop_gain(ev, [M1, M2], [LOX, FUEL], ENGINE, lumped=True, propulsion_gain=3.0)
    # 1 - L has poles at the open-loop roots; compare the residual with |L| nearby
    assert np.all(np.abs(f) < 1e-6), f"|1 - L(s_k)| = {np.abs(f)}"


@pytest.mark.parametrize("gain", [0.05, 0.5, 1.0, 3.0, 10.0])
def test_eigenvalues_agree_with_nyquist_verdict(gain):
    modes, lines = [M1, M2], [LOX, FUEL]
    pen = pogo_pencil(modes, lines, ENGINE, propulsion_gain=gain)
    n_eig = unstable_root_count(pogo_modes(pen))
    ny = pogo_nyquist(modes, lines, ENGINE, lumped=True, propulsion_gain=gain)
    assert n_eig == ny.unstable_poles, f"gain {gain}: eigen {n_eig}, Nyquist {ny.unstable_poles}"


def test_gain_margin_puts_a_root_on_the_axis():
    modes, lines = [M1], [LOX]
    ny = pogo_nyquist(modes, lines, ENGINE, lumped=True)
    assert np.isfinite(ny.gain_margin)
    pen = pogo_pencil(modes, lines, ENGINE, propulsion_gain=ny.gain_margin)
    r = pogo_modes(pen)
    k = np.argmin(np.abs(r.eigenvalues.real) + (np.abs(r.eigenvalues) < 1e-6))
    s = r.eigenvalues[k]
    assert abs(s.real) / abs(s) < 1e-4, "root at the gain margin should sit on the j axis"
    assert abs(s.imag / (2 * np.pi) - ny.crossover_hz) / ny.crossover_hz < 1e-3
    # one step either side flips the verdict
    below = pogo_nyquist(modes, lines, ENGINE, lumped=True, propulsion_gain=0.98 * ny.gain_margin)
    above = pogo_nyquist(modes, lines, ENGINE, lumped=True, propulsion_gain=1.02 * ny.gain_margin)
    assert below.unstable_poles == 0 and above.unstable_poles > 0


def test_mode_damping_per_mode():
    pen = pogo_pencil([M1, M2], [LOX, FUEL], ENGINE, propulsion_gain=0.0)
    d = {m.name: m for m in mode_damping(pen)}
    assert d["m1"].damping == pytest.approx(0.02, rel=1e-9)
    assert d["m2"].freq_hz == pytest.approx(33.0, rel=1e-9)


def test_statespace_matches_loop_gain_and_pencil():
    from lvctl.pogo.statespace import closed_loop_statespace, pogo_statespace

    modes, lines = [M1, M2, M3], [LOX, FUEL]
    sys = pogo_statespace(modes, lines, ENGINE, propulsion_gain=2.0)
    assert sys.input_labels == ["pc_in"] and sys.output_labels == ["pc"]
    f = np.array([0.7, 6.0, 12.0, 21.0, 33.0, 80.0])
    resp = np.array([complex(np.squeeze(sys(2j * np.pi * fk))) for fk in f])  # python-control
    np.testing.assert_allclose(resp, loop_gain(2j * np.pi * f, modes, lines, ENGINE,
                                               lumped=True, propulsion_gain=2.0), rtol=1e-9)
    cl = np.linalg.eigvals(closed_loop_statespace(sys).A)
    pen = pogo_modes(pogo_pencil(modes, lines, ENGINE, propulsion_gain=2.0)).eigenvalues
    pen = pen[np.abs(pen) > 1e-6]
    for s in pen:
        assert np.min(np.abs(cl - s)) / abs(s) < 1e-7, s


def test_statespace_rejects_algebraic_variables():
    from lvctl.errors import InputError
    from lvctl.pogo.statespace import pogo_statespace

    with pytest.raises(InputError, match="combustion_lag_s"):
        pogo_statespace([M1], [LOX], Engine(1.6, 0.13, 1720.0, 0.0))


@pytest.mark.parametrize("gain", [0.3, 1.0, 4.0])
def test_modal_root_lumped_equals_pencil_eigenvalue(gain):
    from lvctl.pogo import modal_root

    for m, others in ((M1, [M2]), (M2, [M1])):
        r = modal_root(m, [LOX, FUEL], ENGINE, others=others, lumped=True,
                       propulsion_gain=gain, max_gain=gain)
        ev = pogo_modes(pogo_pencil([M1, M2], [LOX, FUEL], ENGINE, propulsion_gain=gain))
        assert np.min(np.abs(ev.eigenvalues - r.s)) / abs(r.s) < 1e-9


def test_modal_gain_margin_is_where_the_root_crosses():
    from lvctl.pogo import modal_root

    r = modal_root(M1, [LOX], ENGINE, lumped=True, max_gain=50.0)
    assert np.isfinite(r.gain_margin)
    ev = pogo_modes(pogo_pencil([M1], [LOX], ENGINE, propulsion_gain=r.gain_margin)).eigenvalues
    assert np.min(np.abs(ev.real) / np.maximum(np.abs(ev), 1e-6) + (np.abs(ev) < 1e-6)) < 1e-6


@pytest.mark.parametrize("gain", [0.05, 1.0, 3.0, 10.0])
def test_band_count_equals_eigenvalues_in_band(gain):
    from lvctl.pogo import unstable_roots_in_band

    modes, lines = [M1, M2, M3], [LOX, FUEL]
    ev = pogo_modes(pogo_pencil(modes, lines, ENGINE, propulsion_gain=gain)).eigenvalues
    for lo, hi in ((8.0, 16.0), (16.0, 26.0), (26.0, 45.0), (1.0, 100.0)):
        n_eig = int(np.sum((ev.real > 0) & (ev.imag > 2 * np.pi * lo) & (ev.imag < 2 * np.pi * hi)))
        n_arg = unstable_roots_in_band(modes, lines, ENGINE, lo, hi, lumped=True,
                                       propulsion_gain=gain, sigma_max=2 * np.pi * 200)
        assert n_arg == n_eig, (gain, lo, hi)
