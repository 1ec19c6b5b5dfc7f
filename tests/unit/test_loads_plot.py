"""Load plots write image files."""

import numpy as np
import pytest

from lvctl.errors import InputError
from lvctl.loads import StationEnvelope
from lvctl.plot.loads import plot_envelope, plot_exceedance, plot_time_histories


def test_plots_write_png(tmp_path):
    t = np.linspace(0, 10, 101)
    p1 = plot_time_histories(t, {"M_a": np.sin(t)[None], "alpha": np.cos(t)}, tmp_path / "h.png")
    env = StationEnvelope(names=("a", "b"), x_m=np.array([10.0, 20.0]),
                          upper=np.array([2.0, 1.0]), lower=np.array([-1.0, -0.5]),
                          peq_min_N=np.array([-5.0, -3.0]))
    p2 = plot_envelope(env, tmp_path / "e.png", title="t")
    p3 = plot_exceedance({"x": np.arange(20.0)}, tmp_path / "x.png", markers={"syn": 15.0})
    for p in (p1, p2, p3):
        assert p.stat().st_size > 1000 and p.read_bytes()[:4] == b"\x89PNG"
    with pytest.raises(InputError):
        plot_time_histories(t, {"a": t}, tmp_path / "bad.png", names=["b"])
    with pytest.raises(InputError):
        plot_exceedance({}, tmp_path / "bad.png")
