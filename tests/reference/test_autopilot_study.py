"""The Ryan drift-root study runs and its shape checks hold; the plots render."""

import importlib.util
import sys
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from lvctl.autopilot import FitOptions, compare_laws, design_gains, design_schedule
from lvctl.plot.autopilot import plot_schedule, plot_wind_responses

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "unit"))  # shared fixtures
from test_autopilot_schedule import ascent  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


def _study():
    spec = importlib.util.spec_from_file_location(
        "ryan_drift_root", ROOT / "studies" / "ryan_drift_root.py"
    )
    mod = importlib.util.module_from_spec(spec)
    sys.modules["ryan_drift_root"] = mod  # dataclasses look their module up here
    spec.loader.exec_module(mod)
    return mod


def test_ryan_study_shapes(capsys):
    res = _study().main()
    out = capsys.readouterr().out
    assert "Ryan" in out and "ours" in out
    # calibrated to Ryan's gyro drift root A1 = -0.03 (eq. 23a)
    assert abs(res.eq23["gyro"]["A1"] + 0.03) < 1e-9
    assert abs(res.eq23["drift-minimum"]["A1"]) < 1e-9
    # Ryan's statements (section V.A) that our model reproduces
    for k in (
        "A1 rises with b0 at every omega_c",
        "gyro control (b0 = 0) keeps A1 < 0 at every omega_c",
        "A1 goes positive only past the drift-minimum b0 of that omega_c",
        "damping has little effect (spread over zeta 0.4-0.8 < 1/4 of the b0 spread)",
        "gyro (b0=0): A1 rises with omega_c at small omega_c",
        "drift minimum raises the transient amplitude (c)",
        "drift minimum lowers the quasi-steady alpha part (d)",
    ):
        assert res.claims[k], k
    # the damped frequency follows from 1.2 rad/s and 0.6 (Ryan prints 0.882)
    assert abs(res.eq23["gyro"]["omega_d"] - 1.2 * np.sqrt(1 - 0.36)) < 1e-9


def test_plots_render_and_save(tmp_path):
    c = ascent(30)
    s = design_schedule(c, omega_c=1.2, zeta_c=0.6, law="drift-minimum", fit=FitOptions(n_knots=6))
    fig = plot_schedule(s, tmp_path / "schedule.png")
    assert isinstance(fig, Figure) and len(fig.axes) == 5
    assert (tmp_path / "schedule.png").stat().st_size > 1000
    one = c.slice(15)
    laws = {
        k: design_gains(one, omega_c=1.2, zeta_c=0.6, law=k) for k in ("attitude", "drift-minimum")
    }
    fig2 = plot_wind_responses(
        compare_laws(one, laws), tmp_path / "wind.svg", M_alpha=0.3, M_beta=1.0
    )
    assert len(fig2.axes) == 3 and (tmp_path / "wind.svg").read_text().startswith("<?xml")
