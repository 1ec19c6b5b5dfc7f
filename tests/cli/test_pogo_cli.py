"""``lvctl pogo`` in-process."""

from importlib.resources import files

import numpy as np

from lvctl.cli.main import main
from lvctl.io.table import read_table
from lvctl.pogo import resonant_bubble_frequency

H1 = str(files("lvctl.pogo") / "data" / "h1_feed.toml")


def test_cli_writes_tables_and_plots(tmp_path):
    out = tmp_path / "out"
    rc = main(["pogo", "h1", "--feed", H1, "--out", str(out), "--times", "3",
               "--map-times", "2", "--map-bubbles", "2"])
    assert rc == 0
    for name in ("PMP-1", "PMP-2", "MP"):
        t = read_table(out / f"stability_{name}.csv")
        assert t.meta["vehicle"] == "h1" and t.meta["mode"] == name
        assert t.n_rows == 3
        assert set(np.unique(t["unstable_poles"])) <= {0.0, 2.0, 4.0}
        m = read_table(out / f"map_{name}.csv")
        assert m.n_rows == 4
        assert (out / f"nyquist_{name}.png").stat().st_size > 1000
        assert (out / f"map_{name}.png").stat().st_size > 1000
    b = read_table(out / "bubble_frequencies.csv")
    # eq. 40 at the window centres' modal frequencies (PMP-1, PMP-2 at Table 1's 22 / 32 Hz)
    expect = resonant_bubble_frequency(b["modal_freq_hz"], b["transit_time_s"])
    np.testing.assert_allclose(b["resonant_bubble_freq_hz"], expect, rtol=1e-9)
    np.testing.assert_allclose(b["resonant_bubble_freq_hz"][:2], [22.49, 9.85], atol=0.01)


def test_cli_bad_feed_exits_2(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("[engine]\nthrust_coefficient = -1\n")
    rc = main(["pogo", "h1", "--feed", str(bad), "--out", str(tmp_path / "o"), "--no-plots"])
    assert rc == 2
    err = capsys.readouterr().err
    assert "engine.thrust_coefficient" in err and "bad.toml" in err
