"""``studies/saturn_v_pogo.py`` runs and shows what it claims."""

from pathlib import Path

import numpy as np
import pytest

from studyload import load_study

ROOT = Path(__file__).resolve().parents[2]


def test_saturn_v_pogo_study():
    mod = load_study("saturn_v_pogo")
    r = mod.main()
    t = r.t_s
    window = (t >= 110.0) & (t <= 140.0)  # Apollo 6 POGO, NASA SP-4204 ch. 20-3
    # the first mode stiffens as propellant burns, for both stiffnesses
    assert np.all(np.diff(r.f1_hz) > 0) and np.all(np.diff(r.f1_revised_hz) > 0)
    # a uniform factor on EA scales every rod frequency by its square root (exact for FE)
    np.testing.assert_allclose(r.f1_revised_hz, np.sqrt(r.ea_scale) * r.f1_hz, rtol=1e-9)
    assert r.f1_revised_hz[t == 125.0][0] == pytest.approx(5.3, rel=1e-9)
    # verdicts: a beam far above the flight's ~5.3 Hz (the bundled one at the time of
    # writing: 10.8 Hz at 125 s) misses the POGO; with the revised EA the first mode is
    # unstable throughout the Apollo 6 window and stable early in flight; the helium
    # prevalve accumulator (Apollo 8 fix) stabilises it everywhere
    if r.f1_at_ref_hz > 1.5 * 5.3:
        assert not np.any(r.band_unstable["bundled"])
    else:  # the vehicle's EA has been revised: the bundled beam is the revised one
        np.testing.assert_array_equal(r.band_unstable["bundled"][window], 1)
    assert np.all(r.band_unstable["revised"][window] == 1)
    assert np.all(r.band_unstable["revised"][t <= 40.0] == 0)
    assert not np.any(r.band_unstable["revised+helium"])
    # the band verdict agrees with the gain margin and the structural root's damping
    for key in r.band_unstable:
        unstable = r.band_unstable[key] > 0
        np.testing.assert_array_equal(unstable, r.gain_margin[key] < 1.0)
        np.testing.assert_array_equal(unstable, r.damping[key] < 0.0)
