"""Test of the mode-shape plot."""

import numpy as np

from lvctl.modes import beam_modes
from lvctl.plot.modes import plot_modes


def test_plot_modes_writes_a_png_with_one_line_per_mode(tmp_path):
    ms = beam_modes([0.0, 20.0], [1e8, 1e8], [300.0, 300.0], n_modes=3)
    out = tmp_path / "modes.png"
    fig = plot_modes(ms, path=out, stations={"rate gyro": 12.0})
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    ax0, ax1 = fig.axes[:2]
    lines = [ln for ln in ax0.get_lines() if len(ln.get_xdata()) > 2]
    assert len(lines) == 3
    # the plotted curves are the mode shapes, normalised to 1 at the gimbal
    assert np.allclose([ln.get_ydata()[0] for ln in lines], 1.0)
