"""Export of the linear models (.mat, .npz) and of the filters' difference equations (CSV).

References are independent of the writers: the .mat is read with ``scipy.io.loadmat``
and compared with ``LinearModels.statespace``; the exported coefficients are run with
``scipy.signal.lfilter`` against the sign-off's own discretised filter (its state-space
matrices stepped by ``control.forced_response``) and against ``scipy.signal.cont2discrete``
(bilinear, with the prewarp folded into the sample period).
"""

from __future__ import annotations

import csv
import dataclasses
import math

import control
import numpy as np
import pytest
import scipy.io
import scipy.signal

from lvctl import examples
from lvctl.autopilot import design_schedule, rigid_coefficients
from lvctl.design import (
    FilterFile,
    FilterSection,
    filter_coefficients,
    read_filter,
    signoff_loops,
)
from lvctl.errors import InputError
from lvctl.models import (
    linear_models,
    load_linear_models,
    read_linear_models,
    slice_data,
    write_linear_models,
)
from lvctl.signoff import vehicle_signoff
from lvctl.signoff.loops import digital_filter, sampled_loops
from lvctl.signoff.vehicle_loops import open_loops

FILTER = examples.path("saturn_v_class").parent / "saturn_v_filter.toml"
NAMES = ("state_names", "input_names", "output_names")


@pytest.fixture(scope="module")
def vehicle():
    return examples.load("saturn_v_class")


@pytest.fixture(scope="module")
def plant(vehicle):
    return linear_models(slice_data(vehicle, np.linspace(1.0, 150.45, 5)))


def _close(a, b, tol=1e-12):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape
    assert np.max(np.abs(a - b), initial=0.0) <= tol * max(1.0, np.max(np.abs(b), initial=0.0))


def _same_system(got: control.StateSpace, ref: control.StateSpace):
    for m in "ABCD":
        _close(getattr(got, m), getattr(ref, m))
    assert got.state_labels == ref.state_labels
    assert got.input_labels == ref.input_labels
    assert got.output_labels == ref.output_labels
    assert got.dt == ref.dt


# -- linear models -------------------------------------------------------------------------

def test_mat_read_with_loadmat_gives_the_statespace_of_every_slice(plant, tmp_path):
    p = write_linear_models(tmp_path / "plant.mat", plant, meta={"vehicle": "saturn_v_class"})
    m = scipy.io.loadmat(p)  # MATLAB's view: no lvctl reader involved
    names = {k: [str(c[0]) for c in m[k].ravel()] for k in NAMES}
    assert names["input_names"] == ["beta_cmd", "alpha_w"]
    assert names["state_names"] == list(plant.state_names)
    assert names["output_names"] == list(plant.output_names)
    _close(m["t_s"].ravel(), plant.t_s)
    assert m["A"].shape == (len(plant), len(plant.state_names), len(plant.state_names))
    assert float(m["sample_time_s"].ravel()[0]) == 0.0
    assert str(m["format"][0]) == "lvctl-linear-models" and str(m["vehicle"][0]) == \
        "saturn_v_class"
    for k in range(len(plant)):
        got = control.ss(m["A"][k], m["B"][k], m["C"][k], m["D"][k], states=names["state_names"],
                         inputs=names["input_names"], outputs=names["output_names"])
        _same_system(got, plant.statespace(k))


@pytest.mark.parametrize("ext", ["npz", "mat"])
def test_reader_gives_named_statespaces_equal_to_the_plant(plant, tmp_path, ext):
    p = write_linear_models(tmp_path / f"plant.{ext}", plant)
    systems = read_linear_models(p)
    assert len(systems) == len(plant)
    for k, s in enumerate(systems):
        ref = plant.statespace(k)
        _same_system(s, ref)
        assert s.name == ref.name and s.isctime(strict=True)
    em = load_linear_models(p)
    _close(em.t_s, plant.t_s)
    assert em.description == "" and em.meta == {}


def test_npz_needs_no_pickle_and_holds_the_same_arrays(plant, tmp_path):
    p = write_linear_models(tmp_path / "plant.npz", plant, description="open-loop plant")
    with np.load(p, allow_pickle=False) as z:
        assert z["state_names"].dtype.kind == "U"
        assert list(z["output_names"]) == list(plant.output_names)
        for k in "ABCD":
            _close(z[k], getattr(plant, k))
        _close(z["t_s"], plant.t_s)
        assert str(z["description"]) == "open-loop plant"


def test_single_slice_and_a_rigid_plant_keep_their_shapes(vehicle, tmp_path):
    lm = linear_models(slice_data(vehicle, np.array([75.0]), n_modes=0, slosh=False,
                                  loads=False))
    for ext in ("mat", "npz"):
        (s,) = read_linear_models(write_linear_models(tmp_path / f"one.{ext}", lm))
        _same_system(s, lm.statespace(0))


def test_sampled_open_loops_of_the_signoff_export_as_discrete_systems(plant, vehicle, tmp_path):
    t = plant.t_s
    gains = design_schedule(rigid_coefficients(vehicle, vehicle.nominal, t), omega_c=0.8,
                            zeta_c=0.5, law="drift-minimum",
                            accelerometer_station_m=vehicle.sensors.accelerometer_m)
    ff = read_filter(FILTER)
    loops = sampled_loops(plant, gains, filter=ff.forward_filter(),
                          channel_filters=ff.channel_filters(), sample_time_s=0.025)
    systems = read_linear_models(write_linear_models(tmp_path / "L.mat", loops, name="L"))
    for k, s in enumerate(systems):
        ref = loops.statespace(k)
        for m in "ABCD":
            _close(getattr(s, m), getattr(ref, m))
        assert s.dt == 0.025 and s.input_labels == ["v"] and s.output_labels == ["L"]
    cont = open_loops(plant, gains, filters=ff.filter_set())  # a LoopSet: named states
    for k, s in enumerate(read_linear_models(write_linear_models(tmp_path / "Lc.npz", cont))):
        _same_system(s, cont.statespace(k))


def test_signoff_loops_are_the_loops_vehicle_signoff_checks(vehicle, tmp_path):
    t = np.array([30.0, 90.0])
    gains = design_schedule(rigid_coefficients(vehicle, vehicle.nominal, t), omega_c=0.8,
                            zeta_c=0.5, law="attitude")
    ff = dataclasses.replace(read_filter(FILTER), prewarp_hz=1.0)
    so = vehicle_signoff(vehicle, gains, t, filter=ff.forward_filter(),
                         channel_filters=ff.channel_filters(), sample_time_s=0.025,
                         delay_s=0.004, prewarp_hz=ff.prewarp_hz, guidance=None)
    ref = so.control["nominal"].loops
    got = signoff_loops(vehicle, gains, t, filter_file=ff, delay_s=0.004)
    assert got.dt == ref.dt == 0.025 and got.delay_s == ref.delay_s
    for m in "ABCD":
        _close(getattr(got, m), getattr(ref, m))
    with pytest.raises(InputError, match="sample_time_s = 0.2"):
        signoff_loops(vehicle, gains, t, filter_file=ff, sample_time_s=0.2)


def test_model_file_errors_name_the_file(plant, tmp_path):
    with pytest.raises(InputError, match=r"plant\.txt.*'\.txt'.*\.mat or \.npz"):
        write_linear_models(tmp_path / "plant.txt", plant)
    assert not (tmp_path / "plant.txt").exists()
    with pytest.raises(InputError, match="nothere.npz: no such file"):
        load_linear_models(tmp_path / "nothere.npz")
    np.savez(tmp_path / "other.npz", A=np.zeros((1, 1, 1)))
    with pytest.raises(InputError, match="other.npz: format = ''"):
        read_linear_models(tmp_path / "other.npz")
    (tmp_path / "junk.mat").write_bytes(b"not a mat file")
    with pytest.raises(InputError, match="junk.mat: not a readable mat file"):
        read_linear_models(tmp_path / "junk.mat")
    (tmp_path / "junk.npz").write_bytes(b"PK\x03\x04 truncated")
    with pytest.raises(InputError, match="junk.npz: not a readable npz file"):
        read_linear_models(tmp_path / "junk.npz")
    with pytest.raises(InputError, match="meta keys"):
        write_linear_models(tmp_path / "x.npz", plant, meta={"A": "clash"})


# -- filter coefficients -------------------------------------------------------------------

def _csv_rows(path):
    """The coefficient rows of the CSV, read with the csv module (no lvctl reader)."""
    with open(path, newline="") as fh:
        rows = [r for r in csv.reader(fh) if r and not r[0].startswith("#")]
    head, body = rows[0], [[float(x) for x in r] for r in rows[1:]]
    return [dict(zip(head, r, strict=True)) for r in body]


def _run_rows(rows, code, u):
    y = np.asarray(u, dtype=float)
    sel = [r for r in rows if r["channel_code"] == code]
    assert sel, f"no rows for channel {code}"
    for r in sel:
        n = sum(1 for k in r if k[0] == "b" and k[1:].isdigit()) - 1
        b = [r[f"b{i}"] for i in range(n + 1)]
        a = [r[f"a{i}"] for i in range(n + 1)]
        assert a[0] == 1.0
        y = scipy.signal.lfilter(b, a, y)
    return y


def _cont2discrete(ff, sections, T):
    """Independent discretisation: bilinear with the prewarp folded into the period."""
    if ff.prewarp_hz is None:
        T_eff = T
    else:
        w = 2 * math.pi * ff.prewarp_hz
        T_eff = 2 * math.tan(w * T / 2) / w  # 2 / T_eff = w / tan(w T / 2)
    out = []
    for sec in sections:
        tf = sec.build()
        num, den, _ = scipy.signal.cont2discrete((tf.num[0][0], tf.den[0][0]), T_eff,
                                                 method="bilinear")
        out.append((np.ravel(num), np.ravel(den)))
    return out


@pytest.mark.parametrize("form", ["sections", "biquads"])
@pytest.mark.parametrize("prewarp_hz", [None, 1.2])
def test_coefficients_reproduce_the_filter_the_signoff_flies(tmp_path, form, prewarp_hz):
    ff = dataclasses.replace(read_filter(FILTER), prewarp_hz=prewarp_hz)
    fc = filter_coefficients(ff, form=form)
    T = fc.sample_time_s
    assert T == 0.025
    rows = _csv_rows(fc.to_csv(tmp_path / "c.csv"))
    u = np.random.default_rng(7).standard_normal(3000)
    t = np.arange(u.size) * T
    for code, filt, sections in ((0, ff.forward_filter(), ff.forward),
                                 (3, ff.channel_filters()["a_acc"], ff.channels["a_acc"])):
        y = _run_rows(rows, code, u)
        # the sign-off's discretised filter: the matrices it closes the loop with
        _, Af, Bf, Cf, Df = digital_filter(filt, T, prewarp_hz=prewarp_hz)
        ref = control.forced_response(control.ss(Af, Bf, Cf, Df, T), T=t, U=u).outputs
        scale = np.max(np.abs(ref))
        assert scale > 1e-3
        assert np.max(np.abs(y - ref)) <= 1e-9 * scale
        # an independent bilinear map of every section (scipy), run the same way
        yi = u.copy()
        for num, den in _cont2discrete(ff, sections, T):
            yi = scipy.signal.lfilter(num, den, yi)
        assert np.max(np.abs(y - yi)) <= 1e-9 * scale
        if prewarp_hz is not None:  # prewarped: exact at prewarp_hz
            z = np.exp(2j * np.pi * prewarp_hz * T)
            hd = np.prod([np.polyval(r["b"][::-1], 1 / z) / np.polyval(r["a"][::-1], 1 / z)
                          for r in _pairs(rows, code)])
            hc = control.evalfr(filt, 2j * np.pi * prewarp_hz)
            assert abs(hd - hc) <= 1e-9 * abs(hc)


def _pairs(rows, code):
    out = []
    for r in rows:
        if r["channel_code"] == code:
            n = sum(1 for k in r if k[0] == "b" and k[1:].isdigit())
            out.append({"b": np.array([r[f"b{i}"] for i in range(n)]),
                        "a": np.array([r[f"a{i}"] for i in range(n)])})
    return out


def test_csv_layout_units_and_rows(tmp_path):
    ff = read_filter(FILTER)
    fc = filter_coefficients(ff)
    p = fc.to_csv(tmp_path / "c.csv")
    text = p.read_text()
    assert "# sample_time_s: 0.025" in text and "# prewarp_hz: none" in text
    assert "# channel_code: 0 forward, 1 theta_gyro, 2 q_gyro, 3 a_acc, 4 alpha" in text
    rows = _csv_rows(p)
    head = list(rows[0])
    assert head[:5] == ["channel_code", "section_index", "stage_index", "order",
                        "sample_time_s"]
    assert head[5:] == ["b0", "b1", "b2", "a0", "a1", "a2"]
    # one row per section per channel, in file order
    assert [(r["channel_code"], r["section_index"]) for r in rows] == [
        (0, i) for i in range(len(ff.forward))] + [(3, 0)]
    assert [r["order"] for r in rows] == [2, 2, 2, 1, 1, 1]
    assert all(r["sample_time_s"] == 0.025 and r["a0"] == 1.0 for r in rows)
    # lower orders padded with zeros
    assert rows[3]["b2"] == 0.0 and rows[3]["a2"] == 0.0


def test_sample_time_default_and_override(tmp_path):
    ff = read_filter(FILTER)
    fast = filter_coefficients(ff, sample_time_s=0.01)
    assert fast.sample_time_s == 0.01 and all(r.sample_time_s == 0.01 for r in fast.rows)
    de = digital_filter(ff.forward[0].build(), 0.01)[0]
    _close(fast.rows[0].b, np.ravel(de.num[0][0]) / np.ravel(de.den[0][0])[0])
    # a file without sample_time_s: the sign-off's default period
    bare = dataclasses.replace(ff, sample_time_s=None)
    assert filter_coefficients(bare).sample_time_s == 0.025


def test_a_high_order_section_splits_into_biquads():
    wn = 2 * np.pi * np.array([0.8, 2.0])
    den = np.polymul([1, 2 * 0.3 * wn[0], wn[0] ** 2], [1, 2 * 0.5 * wn[1], wn[1] ** 2])
    sec = FilterSection("tf", {"num": [float(wn[0] ** 2 * wn[1] ** 2)],
                               "den": [float(x) for x in den]})
    ff = FilterFile(name="fourth", forward=(sec,), sample_time_s=0.02)
    one = filter_coefficients(ff)
    bq = filter_coefficients(ff, form="biquads")
    assert [r.order for r in one.rows] == [4]
    assert [(r.section, r.stage) for r in bq.rows] == [(0, 0), (0, 1)]
    assert all(len(r.b) == 3 for r in bq.rows)
    u = np.random.default_rng(3).standard_normal(2000)
    y1 = scipy.signal.lfilter(one.rows[0].b, one.rows[0].a, u)
    y2 = u
    for r in bq.rows:
        y2 = scipy.signal.lfilter(r.b, r.a, y2)
    assert np.max(np.abs(y1 - y2)) <= 1e-9 * np.max(np.abs(y1))


def test_filter_coefficient_errors_name_the_file_and_value():
    ff = read_filter(FILTER)
    with pytest.raises(InputError, match=r"saturn_v_filter\.toml.*7\.86 Hz.*sample_time_s = 0\.2"):
        filter_coefficients(ff, sample_time_s=0.2)
    with pytest.raises(InputError, match=r"saturn_v_filter\.toml.*prewarp_hz.*got 30"):
        filter_coefficients(dataclasses.replace(ff, prewarp_hz=30.0))
    with pytest.raises(InputError, match=r"sample_time_s = -1"):
        filter_coefficients(ff, sample_time_s=-1.0)
    with pytest.raises(InputError, match=r"form = 'direct'"):
        filter_coefficients(ff, form="direct")
    with pytest.raises(InputError, match="no section"):
        filter_coefficients(FilterFile(name="empty", path="empty.toml"))
