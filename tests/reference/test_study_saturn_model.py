
import numpy as np

from studyload import load_study


def test_saturn_v_model_study_against_sleeper(capsys):
    r = load_study("saturn_v_model").main()
    out = capsys.readouterr().out
    assert "divergence root" in out and "paper" in out
    # Sleeper p. 17: 1.2 Hz first mode (coupled), within 10 %; slosh near 0.4 Hz, within 30 %
    assert abs(r["first bending, coupled [Hz]"] / 1.2 - 1) < 0.10
    assert abs(r["slosh, coupled [Hz] (aft)"] / 0.4 - 1) < 0.30
    assert abs(r["slosh, coupled [Hz] (fwd)"] / 0.4 - 1) < 0.30
    # max q 670 psf (32,080 Pa) within 3 % (reconstructed trajectory)
    assert abs(r["max q [Pa]"] / 32079.8 - 1) < 0.03
    assert np.isfinite(r["divergence root [1/s]"]) and r["divergence root [1/s]"] > 0


def test_saturn_reconstruction_study_matches_the_shipped_file():
    mod = load_study("reconstruct_saturn_v_class")
    r = mod.main()
    import tomllib

    ours, shipped = tomllib.loads(r["text"]), tomllib.loads(mod.OUT.read_text())
    # numbers equal to 1e-4 (solver tolerances of the regenerated nominal ascent);
    # a larger difference means the file was not regenerated after a change
    _close(ours, shipped, "")
    assert abs(r["burnout_speed_m_s"] / 2286.0 - 1) < 0.01, "Sleeper: about 7,500 ft/s"


def _close(a, b, path):
    import pytest

    if isinstance(a, dict):
        assert set(a) == set(b), path
        for k in a:
            _close(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _close(x, y, f"{path}[{i}]")
    elif isinstance(a, float):
        assert a == pytest.approx(b, rel=1e-4, abs=1e-3), path
    else:
        assert a == b, path
