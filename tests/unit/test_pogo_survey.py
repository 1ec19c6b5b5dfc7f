"""The POGO survey in the library (lvctl.pogo.pogo_survey), row by row against its parts."""

import numpy as np
import pytest

from lvctl import InputError
from lvctl.pogo import load_feed, pogo_nyquist, pogo_survey, resonant_bubble_frequency
from lvctl.pogo.vehicle_modes import bundled_feed_path


@pytest.fixture(scope="module")
def feed():
    return load_feed(bundled_feed_path("saturn_v_class"))


def test_survey_rows_are_the_analyses_at_those_times(feed):
    s = pogo_survey(feed, n_times=5, map_times=3, map_bubbles=4)
    assert [m.name for m in s.modes] == [m.name for m in feed.modes]
    for ms, mode in zip(s.modes, feed.modes, strict=True):
        t = np.linspace(mode.t_s[0], mode.t_s[-1], 5)
        np.testing.assert_array_equal(ms.table["time_s"], t)
        for k in (0, 4):
            ny = pogo_nyquist([mode.at(t[k])], feed.active_lines(mode, t[k]), feed.engine)
            assert ms.table["unstable_poles"][k] == ny.unstable_poles
            assert ms.table["gain_margin"][k] == min(ny.gain_margin, 1e12)
        assert ms.stability_map.gain_margin.shape == (3, 4)
    # Mori eq. 40 at the survey's time, one row per mode
    b = s.bubble_frequencies
    assert b["mode_index"].size == len(feed.modes)
    for i, mode in enumerate(feed.modes):
        ms = mode.at(b["t_s"][i])
        ln = feed.active_lines(mode, b["t_s"][i])[0]
        try:
            want = resonant_bubble_frequency(ms.freq_hz, ln.transit_time_s)
        except InputError:
            want = -1.0
        assert b["resonant_bubble_freq_hz"][i] == want


def test_survey_rejects_bad_counts(feed):
    with pytest.raises(InputError, match="n_times"):
        pogo_survey(feed, n_times=0)
