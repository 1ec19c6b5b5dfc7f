"""The wind study runs and reproduces the numbers the papers state in their text."""

import importlib.util
import math
import sys
from pathlib import Path

import pytest


def _study():
    path = Path(__file__).resolve().parents[2] / "studies" / "wind_profiles.py"
    spec = importlib.util.spec_from_file_location("wind_profiles_study", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


def test_wind_study_numbers(capsys):
    r = _study().main()
    out = capsys.readouterr().out
    assert "Mori" in out and "Baron" in out
    # Mori (1999) s.3: 95 % wind on the 2.45-sigma ellipse; 1 - exp(-2.45^2/2) = 0.9503
    assert r.ellipse_sigma_95 == pytest.approx(2.45, abs=0.003)
    assert r.ellipse_probability_245 == pytest.approx(0.95, abs=5e-4)
    assert sorted(r.mori_peaks_km) == list(range(2, 16))
    assert r.mori_peak_is_extreme[9], "the 9 km design peak (Mori Fig. 7) is the extreme"
    # Baron (1961): 100 ft/s at 35,000 ft over Lambda = 10,000 ft -> shear 0.02 1/s
    assert r.reversal_peak_m_s == pytest.approx(100 * 0.3048, rel=1e-12)
    assert r.reversal_shear_1_s == pytest.approx(0.02, rel=1e-9)
    # envelope: peak on the shipped 95 % envelope plateau, +9 m/s gust (file provenance)
    assert r.envelope_peak_m_s == pytest.approx(76.0)
    assert r.envelope_peak_gust_m_s == pytest.approx(85.0)
    assert math.isfinite(r.turbulence_psd_peak_hz) and r.turbulence_psd_peak_hz > 0
