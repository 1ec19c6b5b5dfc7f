"""Slosh-damping requirement of a fixed design (lvctl.signoff.slosh)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from lvctl import examples
from lvctl.errors import InputError
from lvctl.design.filter_file import read_filter
from lvctl.signoff.slosh import slosh_damping_requirement
from lvctl.vehicle import with_slosh_damping

BAFFLED = Path(examples.__file__).parent / "saturn_v_filter_baffled.toml"


@pytest.fixture(scope="module")
def design():
    v = examples.load("saturn_v_class")
    ff = read_filter(BAFFLED)
    g = ff.schedule.design(v, np.linspace(1.0, 150.45, 60))
    return v, ff, g


def test_slosh_peak_scales_as_one_over_damping(design):
    # a lightly damped pole pair peaks as 1 / (2 zeta): doubling the damping of the
    # phase-stabilised aft slosh halves its peak loop gain (to the zero's influence)
    from lvctl.models import linear_models, slice_data
    from lvctl.stability.freqresp import freqresp_batch
    from lvctl.signoff.loops import plant_modes, sampled_loops

    v, ff, g = design
    peaks = []
    for z in (0.005, 0.01):
        lm = linear_models(slice_data(with_slosh_damping(v, z), np.array([60.0]), loads=False))
        lo = sampled_loops(lm, g, filter=ff.forward_filter(), channel_filters=ff.channel_filters())
        names, f_hz, _ = plant_modes(lm)
        j = names.index("slosh_fuel_aft")
        f = f_hz[0, j] * np.linspace(0.9, 1.1, 4001)
        L = freqresp_batch(lo.A[0], lo.B[0], lo.C[0], lo.D[0], f, sample_time_s=lo.dt)[0, :, 0, 0]
        peaks.append(np.abs(L).max())
    assert peaks[0] > 1.5, "the aft slosh is a large (phase-stabilised) circle at 0.5 %"
    assert peaks[0] / peaks[1] == pytest.approx(2.0, rel=0.1), "peak ~ 1 / zeta"


def test_requirement_brackets_the_least_passing_damping(design):
    v, ff, g = design
    t = np.linspace(30.0, 120.0, 3)
    opts = dict(filter=ff.forward_filter(), channel_filters=ff.channel_filters(), guidance=None)
    r = slosh_damping_requirement(v, g, t, lower=0.002, upper=0.05, rtol=0.2, **opts)
    assert r.damping is not None and r.signoff is not None and r.signoff.meets
    lo, hi = r.bracket
    assert hi == r.damping and hi / lo - 1 <= 0.2, "bisection stops within rtol"
    for z, ok, n_ok, n in r.evaluated:
        assert ok == (z >= hi), f"damping {z}: every evaluated point above passes, below fails"
        assert 0 <= n_ok <= n == t.size
    assert "slosh damping" in r.table()


def test_requirement_reports_unreachable_and_bad_bracket(design):
    v, ff, g = design
    # without the bending filter no damping helps (bending 1 is not stabilised)
    r = slosh_damping_requirement(v, g, np.array([60.0]), upper=0.05, guidance=None)
    assert r.damping is None and len(r.evaluated) == 1 and not r.evaluated[0][1]
    with pytest.raises(InputError, match="lower < upper"):
        slosh_damping_requirement(v, g, np.array([60.0]), lower=0.05, upper=0.01)
    with pytest.raises(InputError, match="no slosh"):
        slosh_damping_requirement(examples.load("uniform_beam"), g, np.array([60.0]))


def test_study_prints_sleeper_beside_ours(capsys):
    import importlib.util
    import sys

    root = Path(__file__).resolve().parents[2]
    spec = importlib.util.spec_from_file_location("saturn_v_slosh_damping",
                                                  root / "studies" / "saturn_v_slosh_damping.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod
    spec.loader.exec_module(mod)
    res = mod.main(n_slices=4, dispersions=False, requirement_rtol=0.3)
    out = capsys.readouterr().out
    assert res["design_damping"] == 0.02
    assert res["baffled"].meets, "the baffled design meets at its design damping"
    assert not res["baffled_at_sleeper"].meets, "and relies on it: not at Sleeper's 0.005"
    req = res["requirement"]
    assert req.damping is not None and 0.005 < req.damping <= 0.02
    assert "Sleeper 1966, p. 17" in out and f"{req.damping:.4f}" in out
