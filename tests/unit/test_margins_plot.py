"""Stability plots: figures build from loops or responses, annotations carry the margins."""

import control
import numpy as np
import pytest

from lvctl.errors import InputError
from lvctl.plot.common import save_figure
from lvctl.plot.stability import bode_figure, nichols_figure, nyquist_figure
from lvctl.stability.margins import loop_response, margins

s = control.tf("s")
L0 = 2.0 * (1 + 0.8 * s) / (s**2 - 1.0) / (1 + 0.05 * s) / (1 + 0.02 * s)


@pytest.mark.parametrize("make", [bode_figure, nyquist_figure, nichols_figure])
def test_single_loop_annotated_and_saved(make, tmp_path):
    fig = make(L0)
    texts = [t.get_text() for ax in fig.axes for t in ax.texts]
    pm = margins(L0).phase_margins_deg[0][1]
    assert any(f"PM {pm:.1f} deg" in t for t in texts)
    out = tmp_path / "plot.png"
    save_figure(fig, out)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("make", [bode_figure, nyquist_figure, nichols_figure])
def test_many_slices_coloured_by_time(make):
    t = np.linspace(20.0, 120.0, 8)
    loops = [k * L0 for k in np.linspace(0.8, 1.6, t.size)]
    f = np.logspace(-2, 1.5, 300)
    fig = make([loop_response(L, f) for L in loops], freq_hz=f, t_s=t)
    cbar_axes = [ax for ax in fig.axes if ax.get_label() == "<colorbar>"]
    assert len(cbar_axes) == 1 and "flight time" in cbar_axes[0].get_ylabel()
    lines = fig.axes[0].get_lines()
    # first and last slice are drawn in the colormap's end colours
    rgba = {tuple(np.round(line.get_color(), 6)) for line in lines if len(line.get_xdata()) == 300}
    assert len(rgba) == t.size


def test_bad_plot_input():
    with pytest.raises(InputError, match="freq_hz"):
        bode_figure([np.ones(5, complex)])
    with pytest.raises(InputError, match="flight times"):
        bode_figure([L0, L0], t_s=[1.0])


def test_guidance_open_loop_nyquist_discrete():
    """The multirate guidance open loop (dt = T_g) plots up to its Nyquist frequency."""
    z = control.tf([1, 0], [1], 0.2)
    Lg = 0.3 * (z - 0.6) / ((z - 1) * (z - 0.4))
    fig = nyquist_figure(Lg)
    line = fig.axes[0].get_lines()[2]  # after unit circle and critical point
    f_max_hz = 1 / (2 * 0.2)
    resp = loop_response(Lg, [f_max_hz])[0]
    assert abs(line.get_xdata()[-1] - resp.real) < 1e-9
