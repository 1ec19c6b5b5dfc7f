"""``lvctl wind`` command line and the shipped synthetic example ensemble."""

import numpy as np
import pytest

from lvctl.cli.main import main
from lvctl.env.wind import (
    example_ensemble,
    example_vector_profiles,
    load_speed_envelope,
    read_ensemble,
    read_profile,
)
from lvctl.env.wind.envelope import DATA_DIR
from lvctl.env.wind.example import EXAMPLE_PATTERN, make_example_ensemble


def test_synth_writes_profile_peaking_at_request(tmp_path):
    out = tmp_path / "wind.csv"
    assert main(["wind", "synth", "--peak-km", "9", "--gust", "--out", str(out)]) == 0
    p = read_profile(out)
    i = int(np.argmax(p.wind_m_s))
    assert p.altitude_m[i] == pytest.approx(9000.0)
    assert p.wind_m_s[i] == pytest.approx(float(load_speed_envelope()(9000.0)) + 9.0)
    assert "peak_altitude_m" in p.meta
    out2 = tmp_path / "mori.csv"
    assert main(["wind", "synth", "--method", "mori", "--peak-km", "9", "--side", "low",
                 "--out", str(out2)]) == 0
    q = read_profile(out2)
    assert q.altitude_m[int(np.argmin(q.wind_m_s))] == pytest.approx(9000.0)


def test_synth_bad_percentile_exit_2(tmp_path, capsys):
    out = tmp_path / "w.csv"
    assert main(["wind", "synth", "--peak-km", "9", "--percentile", "99", "--out", str(out)]) == 2
    assert "95" in capsys.readouterr().err
    assert not out.exists()


def test_split_round_trip(tmp_path):
    src = sorted(DATA_DIR.glob(EXAMPLE_PATTERN))[0]
    d = tmp_path / "split"
    assert main(["wind", "split", str(src), "--azimuth-deg", "90", "--out", str(d)]) == 0
    u, f, t = (read_profile(d / f"{n}.csv") for n in ("unfiltered", "filtered", "turbulence"))
    np.testing.assert_allclose(f.wind_m_s + t.wind_m_s, u.wind_m_s, atol=1e-9)  # 12 digits


@pytest.mark.parametrize(
    "text, fragments",
    [
        ("altitude_m,speed_m_s,direction_deg\n0,1,10\n25,x,20\n25,1,1\n", ["speed_m_s", "line 3"]),
        ("altitude_m,speed_m_s,direction_deg\n0,1,10\n25,2,20\n20,1,1\n",
         ["altitude_m", "line 4"]),
        ("altitude_m,speed\n0,1\n25,2\n", ["speed_m_s"]),
        ("altitude_m,speed_m_s,direction_deg\n0,1,10\n25,2 m/s,20\n", ["speed_m_s", "line 3"]),
    ],
)
def test_split_malformed_exit_2_and_nothing_written(tmp_path, capsys, text, fragments):
    f = tmp_path / "bad.csv"
    f.write_text(text, encoding="utf-8")
    d = tmp_path / "out"
    assert main(["wind", "split", str(f), "--azimuth-deg", "90", "--out", str(d)]) == 2
    err = capsys.readouterr().err
    for frag in fragments:
        assert frag in err, f"{frag!r} not in {err!r}"
    assert not d.exists() or not any(d.iterdir())


def test_ensemble_command(tmp_path, capsys):
    d = tmp_path / "ens"
    assert main(["wind", "ensemble", "--n", "50", "--seed", "1", "--top-km", "6",
                 "--out", str(d)]) == 0
    e = read_ensemble(d / "ensemble.csv")
    assert e.wind_m_s.shape == (50, 161)
    assert "normality" in capsys.readouterr().out
    d2 = tmp_path / "ens2"
    assert main(["wind", "ensemble", "--n", "50", "--seed", "1", "--top-km", "6",
                 "--out", str(d2)]) == 0
    assert (d / "ensemble.csv").read_text() == (d2 / "ensemble.csv").read_text()


def test_wind_without_action_exit_2():
    assert main(["wind"]) == 2


def test_shipped_example_is_labelled_synthetic_and_reproducible():
    files = sorted(DATA_DIR.glob(EXAMPLE_PATTERN))
    assert len(files) == 8
    for f in files:
        assert f.read_text(encoding="utf-8").startswith("# SYNTHETIC")
    shipped = example_vector_profiles()
    fresh = make_example_ensemble()
    for a, b in zip(shipped, fresh, strict=True):
        np.testing.assert_allclose(a.east_m_s, b.east_m_s, atol=2e-3)  # 3-decimal rounding
        np.testing.assert_allclose(a.north_m_s, b.north_m_s, atol=2e-3)
    e = example_ensemble()
    assert e.wind_m_s.shape == (8, 561) and "SYNTHETIC" in e.label


def test_plot_and_flight_frequency_psd(tmp_path):
    from lvctl.io.table import read_table

    w = tmp_path / "w.csv"
    assert main(["wind", "synth", "--peak-km", "12", "--out", str(w)]) == 0
    assert main(["wind", "plot", str(w), "--out", str(tmp_path / "p.png"),
                 "--shear-out", str(tmp_path / "s.png")]) == 0
    assert (tmp_path / "p.png").stat().st_size > 1000 and (tmp_path / "s.png").exists()
    d = tmp_path / "e"
    assert main(["wind", "ensemble", "--n", "30", "--top-km", "4", "--ascent-speed-m-s", "480",
                 "--out", str(d)]) == 0
    t = read_table(d / "psd.csv")
    np.testing.assert_allclose(t["freq_hz"], 480.0 * t["k_cyc_m"], rtol=1e-9)
    np.testing.assert_allclose(t["psd_m2_s"], t["psd_m3_s2"] / 480.0, rtol=1e-9)


def test_wind_mean_writes_the_design_mean_optimise_pitch_reads(tmp_path, capsys):
    """``lvctl wind mean``: the in-plane mean of a folder of soundings (default the example
    soundings at azimuth 90 deg), a profile ``optimise-pitch --wind`` reads as it is."""
    import shutil

    import numpy as np

    from lvctl.cli.main import main as cli
    from lvctl.env.wind import example_ensemble, read_profile
    from lvctl.env.wind.envelope import DATA_DIR

    assert cli(["wind", "mean", "--out", str(tmp_path / "m.csv")]) == 0
    out = capsys.readouterr().out
    assert "SYNTHETIC example" in out and "holds its first value" in out
    got, want = read_profile(tmp_path / "m.csv"), example_ensemble().mean()
    np.testing.assert_allclose(got.altitude_m, want.altitude_m, rtol=0, atol=1e-9)
    np.testing.assert_allclose(got.wind_m_s, want.wind_m_s, rtol=0, atol=1e-9)
    d = tmp_path / "soundings"
    d.mkdir()
    for f in sorted(DATA_DIR.glob("wind_synthetic_example_*.csv")):
        shutil.copy(f, d / f.name)
    assert cli(["wind", "mean", str(d), "--azimuth-deg", "90", "--out",
                str(tmp_path / "m2.csv")]) == 0
    np.testing.assert_allclose(read_profile(tmp_path / "m2.csv").wind_m_s, want.wind_m_s,
                               rtol=0, atol=1e-9)
    capsys.readouterr()
    assert cli(["wind", "mean", str(d), "--out", str(tmp_path / "m3.csv")]) == 2
    err = capsys.readouterr().err
    assert "azimuth" in err and not (tmp_path / "m3.csv").exists()
