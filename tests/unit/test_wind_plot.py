"""Wind plots render and are written atomically."""

import numpy as np

from lvctl.env.wind import VonKarmanSpectrum, envelope_profile, generate_ensemble
from lvctl.env.wind.profile import uniform_grid
from lvctl.plot.wind import plot_profiles, plot_psd, plot_shear


def test_plots_write_files(tmp_path):
    p = envelope_profile(9000.0, gust=True)
    fig = plot_profiles([p], envelopes=[("95 %", [0.0, 11000.0], [10.0, 76.0])],
                        path=tmp_path / "p.png")
    assert len(fig.axes) == 1 and len(fig.axes[0].lines) == 2
    plot_shear(p, path=tmp_path / "s.svg")
    s = VonKarmanSpectrum(2.0, 500.0)
    e = generate_ensemble(20, spectrum=s, altitude_m=uniform_grid(0, 5000, 25), seed=1)
    fig = plot_psd([("ens", e.psd())], target=s, ascent_speed_m_s=500.0, path=tmp_path / "f.png")
    x = fig.axes[0].lines[0].get_xdata()
    np.testing.assert_allclose(x, e.psd().k_cyc_m * 500.0)
    for n in ("p.png", "s.svg", "f.png"):
        assert (tmp_path / n).stat().st_size > 1000
    assert sorted(f.name for f in tmp_path.iterdir()) == ["f.png", "p.png", "s.svg"]
