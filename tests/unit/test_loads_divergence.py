"""The one divergence rule of the loads (lvctl.loads.divergence), against closed forms."""

from types import SimpleNamespace

import numpy as np
import pytest

from lvctl.loads import AMPLIFICATION_LIMIT, divergence


def _model(growths, steps, dt=0.01):
    A = np.array([np.diag([g, -1.0]) for g in growths])
    return SimpleNamespace(A=A, slice_t_s=np.arange(len(growths), dtype=float) * 10.0,
                           slice_steps=np.asarray(steps), dt_s=dt)


def test_amplification_is_the_exponential_of_growth_times_duration():
    d = divergence(_model([0.0, 0.02, 0.5, -0.3], [100, 200, 600, 400]))
    # slices above the 5e-3 tolerance: 0.02 for 2 s and 0.5 for 6 s
    want = np.exp(0.02 * 2.0 + 0.5 * 6.0)
    assert [t for t, _ in d.slices] == [10.0, 20.0]
    assert abs(d.amplification - want) < 1e-9 * want
    assert want > AMPLIFICATION_LIMIT and d.diverges and d.worst == (20.0, 0.5)
    d2 = divergence(_model([0.5], [200]))  # the same rate for 2 s: exp(1) is bounded
    assert abs(d2.amplification - np.e) < 1e-12 and not d2.diverges


def test_slow_drift_root_is_bounded_not_divergent():
    d = divergence(_model([0.004, 0.01], [1000, 1000]))  # 0.004 is under the tolerance
    assert d.slices == ((10.0, 0.01),)
    assert abs(d.amplification - np.exp(0.1)) < 1e-12
    assert d.amplification < AMPLIFICATION_LIMIT and not d.diverges


def test_stable_model_has_no_growing_slice():
    d = divergence(_model([-0.1, -2.0], [10, 10]))
    assert d.slices == () and d.amplification == 1.0 and not d.diverges and d.worst is None


def test_the_loads_use_the_signoff_divergence_rule():
    # one rule: a complex pair with Re s = +1e-3 grows (the old rule's 5e-3 floor hid it);
    # a real root at +1e-3 is the drift root and does not
    from types import SimpleNamespace

    from lvctl.loads import divergence

    def block(re, im):
        return np.array([[re, im], [-im, re]])

    A = np.stack([block(1e-3, 2.0), np.diag([1e-3, -1.0]), block(-0.1, 1.0)])
    m = SimpleNamespace(A=A, slice_t_s=np.array([10.0, 11.0, 12.0]),
                        slice_steps=np.array([100, 100, 100]), dt_s=0.01)
    d = divergence(m)
    assert [t for t, _ in d.slices] == [10.0], d.slices
    assert d.slices[0][1] == pytest.approx(1e-3, abs=1e-12)
    assert d.amplification == pytest.approx(np.exp(1e-3 * 1.0), rel=1e-12)
