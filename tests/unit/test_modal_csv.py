"""Modal data from the user's own finite-element model: the modal CSV and ``modes_csv``.

The reference of the key test is lvctl's own beam model: the modes it computes for the
bundled ``saturn_v_class`` are exported to CSV, a vehicle identical but for
``[structure] modes_csv`` reads them back, and its slice coefficients and linear models
must equal the beam vehicle's. At the tabulated times the two are the same numbers
(the export samples the shapes at every station the model reads: gimbal, sensors,
aerodynamic stations, slosh masses), so they agree to rounding, checked at 1e-9.
Between tabulated times the tables are interpolated linearly while the beam is solved
again: the difference is the interpolation error, second order in the time step, which
the last test measures.
"""

from __future__ import annotations

import copy
import dataclasses
import tomllib
from pathlib import Path

import numpy as np
import pytest
import tomli_w

from lvctl import examples
from lvctl.errors import InputError, VehicleError
from lvctl.models import export_modes, linear_models, mode_tables, slice_data
from lvctl.models.modal_tables import model_stations
from lvctl.vehicle import (
    ModeTable,
    dump_vehicle,
    load_vehicle,
    read_modal_csv,
    vehicle_from_mapping,
    write_modal_csv,
)
from lvctl.vehicle.modal_csv import MODAL_COLUMNS

#: The beam's mass times inside the nominal trajectory (which starts at 1 s).
TABULATED_S = (37.5, 75.0, 112.5, 144.45, 150.45)


@pytest.fixture(scope="module")
def saturn():
    return load_vehicle("saturn_v_class")


@pytest.fixture(scope="module")
def saturn_modes(saturn):
    return mode_tables(saturn)


@pytest.fixture(scope="module")
def saturn_data():
    return tomllib.loads(examples.path("saturn_v_class").read_text())


@pytest.fixture(scope="module")
def csv_lines(saturn, tmp_path_factory):
    """The exported CSV: 3 comment lines, the header on line 4, 70 stations a time."""
    lines = export_modes(saturn, tmp_path_factory.mktemp("m") / "modes.csv").read_text()
    lines = lines.splitlines()
    assert lines[3] == ",".join(MODAL_COLUMNS)
    return lines


def _csv_vehicle(folder: Path, data: dict, csv_name: str = "modes.csv") -> Path:
    """The bundled vehicle's file with ``[structure] modes_csv`` instead of its beam."""
    d = copy.deepcopy(data)
    d["structure"] = {"modes_csv": csv_name}
    p = folder / "vehicle.toml"
    p.write_bytes(tomli_w.dumps(d).encode())
    return p


def _synthetic() -> tuple[ModeTable, ...]:
    rng = np.random.default_rng(3)
    x = (0.0, 2.5, 7.25, 10.0)
    t = (0.0, 12.5, 40.0)

    def table(shape):
        return tuple(tuple(float(v) for v in row) for row in rng.normal(size=shape))

    return (
        ModeTable(name="first, with a comma", t_s=t, freq_hz=(1.1, 1.2, 1.3),
                  generalized_mass_kg=(5e5, 4e5, 3e5), damping=(0.01, 0.0, 0.02),
                  x_m=x, shape=table((3, 4)), slope_per_m=table((3, 4))),
        ModeTable(name="axial_1", t_s=(5.0,), freq_hz=(17.3,), generalized_mass_kg=(1e-3,),
                  damping=(0.999,), x_m=(1.0, 9.0), shape=((1.0, -1 / 3),),
                  slope_per_m=((0.1, 1e-300),), kind="axial"),
    )


# ------------------------------------------------------------------------- round trip
def test_write_read_round_trip_is_equal(tmp_path):
    modes = _synthetic()
    p = write_modal_csv(modes, tmp_path / "m.csv", meta={"vehicle": "synthetic"})
    assert read_modal_csv(p) == modes
    text = p.read_text()
    assert text.splitlines()[2] == ",".join(MODAL_COLUMNS)
    assert "# vehicle: synthetic" in text and '"first, with a comma"' in text


def test_exported_beam_modes_round_trip(saturn, saturn_modes, tmp_path):
    p = export_modes(saturn, tmp_path / "m.csv")
    back = read_modal_csv(p)
    assert back == saturn_modes
    assert [m.name for m in back] == ["bending_1", "bending_2", "bending_3"]
    assert back[0].t_s == tuple(bm.t_s for bm in saturn.structure.beam.mass)
    # the model's stations are tabulated, the gimbal shape is Sleeper's +1
    x = np.asarray(back[0].x_m)
    for s in model_stations(saturn, back[0].t_s):
        assert np.min(np.abs(x - s)) < 1e-6, s
    assert all(row[0] == 1.0 for m in back for row in m.shape)
    n = sum(len(m.t_s) * len(m.x_m) for m in back)
    assert len(p.read_text().splitlines()) == n + 4  # 3 comment lines, the header, rows


def test_row_order_and_comments_do_not_matter(csv_lines, saturn_modes, tmp_path):
    # an FE tool may write all modes at one time, then the next time; comments and blank
    # lines anywhere are skipped, cells may carry spaces
    head, rows = csv_lines[:4], csv_lines[4:]
    by_time = sorted(rows, key=lambda r: float(r.split(",")[2]))  # stable: modes keep order
    spaced = [", ".join(r.split(",")) if i % 7 == 0 else r for i, r in enumerate(by_time)]
    text = ["# my FE model, run 12", ""] + head[3:] + spaced[:50] + ["# a note", ""] + spaced[50:]
    (tmp_path / "m.csv").write_text("\n".join(text) + "\n")
    assert read_modal_csv(tmp_path / "m.csv") == saturn_modes


# --------------------------------------------------------------- the key test: the model
def _fields(sd):
    return {f.name: getattr(sd, f.name) for f in dataclasses.fields(sd)
            if isinstance(getattr(sd, f.name), np.ndarray)}


def _assert_same(a, b, rtol):
    """Every array of two SliceData and their linear models agree within ``rtol``."""
    fa, fb = _fields(a), _fields(b)
    assert fa.keys() == fb.keys()
    for k in fa:
        x, y = np.asarray(fa[k], dtype=float), np.asarray(fb[k], dtype=float)
        assert x.shape == y.shape, k
        scale = float(np.max(np.abs(x))) if x.size else 0.0
        np.testing.assert_allclose(y, x, rtol=rtol, atol=rtol * scale, err_msg=k)
    la, lb = linear_models(a), linear_models(b)
    assert (la.state_names, la.input_names, la.output_names) == \
        (lb.state_names, lb.input_names, lb.output_names)
    for m in "ABCD":
        for k in range(la.t_s.size):  # each slice's matrix against its own largest entry
            x, y = getattr(la, m)[k], getattr(lb, m)[k]
            np.testing.assert_allclose(y, x, rtol=rtol, atol=rtol * float(np.max(np.abs(x))),
                                       err_msg=f"{m} at t = {la.t_s[k]} s")


@pytest.fixture(scope="module")
def csv_vehicle(saturn, saturn_data, tmp_path_factory):
    d = tmp_path_factory.mktemp("csv_vehicle")
    export_modes(saturn, d / "modes.csv")
    return load_vehicle(_csv_vehicle(d, saturn_data))


def test_csv_vehicle_is_the_beam_vehicle_but_for_its_structure(saturn, csv_vehicle,
                                                               saturn_modes):
    assert csv_vehicle.structure.beam is None and csv_vehicle.structure.modes_csv is None
    assert csv_vehicle.structure.modes == saturn_modes
    assert dataclasses.replace(csv_vehicle, structure=saturn.structure) == saturn


def test_csv_vehicle_has_the_beam_vehicles_linear_models_at_tabulated_times(saturn,
                                                                            csv_vehicle):
    # loads=False: bending-moment outputs integrate the beam's running mass, which modal
    # tables do not carry (they are computed for beam vehicles only)
    t = np.array(TABULATED_S)
    a = slice_data(saturn, t, loads=False)
    b = slice_data(csv_vehicle, t, loads=False)
    assert b.n_modes == 3 and b.n_slosh == 2
    _assert_same(a, b, rtol=1e-9)


def test_the_comparison_sees_a_small_error(saturn, saturn_data, saturn_modes, tmp_path):
    # the negative control: one frequency off by 1e-6 at one tabulated time fails the check
    m = saturn_modes[1]
    f = list(m.freq_hz)
    f[2] *= 1 + 1e-6
    modes = (saturn_modes[0], dataclasses.replace(m, freq_hz=tuple(f)), saturn_modes[2])
    write_modal_csv(modes, tmp_path / "modes.csv")
    w = load_vehicle(_csv_vehicle(tmp_path, saturn_data))
    t = np.array([75.0])
    with pytest.raises(AssertionError):
        _assert_same(slice_data(saturn, t, loads=False), slice_data(w, t, loads=False), 1e-9)


def test_between_tabulated_times_the_error_is_the_interpolation_error(saturn):
    # tables every h s from 40 to 60 s compared with the beam at the mid-points: linear
    # interpolation leaves an error of about h^2/8 |f''|, so halving h divides it by about 4
    def error(h):
        tab = np.arange(40.0, 60.0 + 1e-9, h)
        st = dataclasses.replace(saturn.structure, beam=None, modes=mode_tables(saturn, tab))
        w = dataclasses.replace(saturn, structure=st)
        mid = 0.5 * (tab[1:] + tab[:-1])
        a, b = slice_data(saturn, mid, loads=False), slice_data(w, mid, loads=False)
        e_omega = np.max(np.abs(b.mode_omega_rad_s / a.mode_omega_rad_s - 1))
        la, lb = linear_models(a), linear_models(b)
        e_a = np.max(np.abs(lb.A - la.A).max(axis=(1, 2)) / np.abs(la.A).max(axis=(1, 2)))
        return np.array([e_omega, e_a])

    e5, e25, e125 = error(5.0), error(2.5), error(1.25)
    assert np.all(e5 < 1e-4), e5  # small: the modes change slowly within 5 s
    for coarse, fine in ((e5, e25), (e25, e125)):
        ratio = coarse / fine
        assert np.all((ratio > 3.0) & (ratio < 5.0)), ratio


# ------------------------------------------------------------------------ bad CSVs
def _cell(lines, i, column, value):
    cells = lines[i].split(",")
    cells[MODAL_COLUMNS.index(column)] = value
    lines[i] = ",".join(cells)


def _swap_first_two_times(lines):
    a, b = lines[4:74], lines[74:144]  # 70 stations per time
    lines[4:144] = b + a


def _move_station(lines, i):
    """Move row ``i``'s station half-way to the previous row's (an untabulated station)."""
    a, b = (float(lines[k].split(",")[MODAL_COLUMNS.index("station_m")]) for k in (i - 1, i))
    _cell(lines, i, "station_m", repr(0.5 * (a + b)))


def _set(lines, new):
    lines[:] = new


# (name, edit of the exported CSV's lines, texts the message must hold); line numbers are
# the file's (1-based): the header is line 4, data rows start on line 5
BAD_CSV = [
    ("unknown kind", lambda ls: _cell(ls, 10, "kind", "torsion"), ["line 11", "'kind'",
                                                                   "'torsion'"]),
    ("nan shape", lambda ls: _cell(ls, 10, "shape", "nan"), ["line 11", "'shape'", "'nan'"]),
    ("infinite slope", lambda ls: _cell(ls, 20, "slope_per_m", "-inf"),
     ["line 21", "'slope_per_m'", "'-inf'", "finite"]),
    ("unit in a cell", lambda ls: _cell(ls, 10, "freq_hz", "1.1 Hz"),
     ["line 11", "'freq_hz'", "'1.1 Hz'", "not a number"]),
    ("negative frequency", lambda ls: _cell(ls, 4, "freq_hz", "-1.0"),
     ["line 5", "'freq_hz'", "'-1.0'", "positive"]),
    ("zero generalized mass", lambda ls: _cell(ls, 4, "generalized_mass_kg", "0"),
     ["line 5", "'generalized_mass_kg'", "'0'", "positive"]),
    ("damping above 1", lambda ls: _cell(ls, 4, "damping", "1.5"),
     ["line 5", "'damping'", "'1.5'", "[0, 1)"]),
    ("negative time", lambda ls: _cell(ls, 4, "time_s", "-2"), ["line 5", "'time_s'", "'-2'"]),
    ("empty mode name", lambda ls: _cell(ls, 6, "mode", ""), ["line 7", "'mode'", "empty"]),
    ("inconsistent frequency", lambda ls: _cell(ls, 10, "freq_hz", "1.5"),
     ["line 11", "'freq_hz'", "1.5", "line 5", "1.1030", "bending_1", "time_s = 0.0"]),
    ("inconsistent damping", lambda ls: _cell(ls, 80, "damping", "0.02"),
     ["line 81", "'damping'", "0.02", "line 75", "time_s = 37.5"]),
    ("kind changes within a mode", lambda ls: [_cell(ls, i, "kind", "axial")
                                               for i in range(74, 144)],
     ["line 75", "'kind'", "'axial'", "'bending'", "one kind per mode"]),
    ("missing station at a time", lambda ls: ls.pop(100),
     ["lines 75-143", "bending_1", "time_s = 37.5", "missing", "station_m"]),
    ("extra station at a time", lambda ls: _move_station(ls, 100),
     ["lines 75-144", "bending_1", "time_s = 37.5", "missing", "not at time_s = 0.0"]),
    ("times decrease", _swap_first_two_times,
     ["line 75", "'time_s'", "0.0 after 37.5", "bending_1", "increase"]),
    ("rows of one time apart", lambda ls: ls.insert(100, ls.pop(10)),
     ["'time_s'", "0.0 after 37.5", "together"]),
    ("stations decrease", lambda ls: _cell(ls, 10, "station_m", "200.0"),
     ["line 12", "'station_m'", "after 200.0", "increase strictly"]),
    ("one station", lambda ls: _set(ls, ls[:5]), ["bending_1", "1 station", "at least 2"]),
    ("ragged row", lambda ls: ls.__setitem__(8, ls[8] + ",3.0"),
     ["line 9", "10 cells", "header has 9"]),
    ("unknown column", lambda ls: ls.__setitem__(3, ls[3].replace("freq_hz", "freq_Hz")),
     ["line 4", "freq_Hz", "missing column", "freq_hz"]),
    ("duplicate column", lambda ls: ls.__setitem__(3, ls[3].replace("shape", "slope_per_m")),
     ["line 4", "duplicate", "slope_per_m"]),
    ("empty file", lambda ls: _set(ls, []), ["empty file", "no header"]),
    ("comments only", lambda ls: _set(ls, ls[:3]), ["empty file", "no header"]),
    ("header only", lambda ls: _set(ls, ls[:4]), ["no data rows"]),
]


@pytest.mark.parametrize("case", BAD_CSV, ids=[c[0] for c in BAD_CSV])
def test_bad_csv_names_file_line_column_and_value(case, csv_lines, tmp_path):
    _, edit, texts = case
    lines = list(csv_lines)
    edit(lines)
    p = tmp_path / "bad_modes.csv"
    p.write_text("\n".join(lines) + ("\n" if lines else ""))
    with pytest.raises(InputError) as err:
        read_modal_csv(p)
    msg = str(err.value)
    assert str(p) in msg and "Traceback" not in msg
    for t in texts:
        assert t in msg, f"{t!r} not in {msg!r}"


@pytest.mark.parametrize("content, says", [
    (b"mode,kind\n\xff\xfe,x\n", "not UTF-8"),
    (b"\xef\xbb\xbfmode,kind\n", "byte-order mark"),
    (",".join(MODAL_COLUMNS).encode() + b"\nb1,bending\x00\n", "line 2: a NUL byte"),
])
def test_unreadable_bytes_are_a_clear_error(content, says, tmp_path):
    p = tmp_path / "bytes.csv"
    p.write_bytes(content)
    with pytest.raises(InputError, match=says) as err:
        read_modal_csv(p)
    assert str(p) in str(err.value)


def test_missing_file_and_folder(tmp_path):
    with pytest.raises(InputError, match="no such file"):
        read_modal_csv(tmp_path / "none.csv")
    with pytest.raises(InputError, match="is a folder"):
        read_modal_csv(tmp_path)


def test_every_problem_is_reported_at_once(csv_lines, tmp_path):
    lines = list(csv_lines)
    # 6 times x 70 stations a mode: bending_1 on lines 5-424, bending_2 425-844, bending_3
    _cell(lines, 10, "kind", "torsion")      # bending_1, line 11
    _cell(lines, 500, "shape", "nan")        # bending_2, line 501
    _cell(lines, 600, "freq_hz", "9.9")      # bending_2: inconsistent at its time
    lines.pop(1000)                          # bending_3: a station missing
    p = tmp_path / "bad.csv"
    p.write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError) as err:
        read_modal_csv(p)
    msg = str(err.value)
    assert msg.startswith(f"3 problem(s) in {p}:"), msg
    assert "line 11" in msg and "'torsion'" in msg and "line 501" in msg and "'nan'" in msg
    assert "bending_3" in msg and "missing" in msg
    # bending_2's consistency is judged once its cells are right: no second message for it
    assert "9.9" not in msg


# --------------------------------------------------------------- the vehicle file
def test_modes_csv_is_relative_to_the_vehicle_file(saturn_data, saturn_modes, csv_lines,
                                                   tmp_path, monkeypatch):
    (tmp_path / "fe").mkdir()
    (tmp_path / "fe" / "modes.csv").write_text("\n".join(csv_lines) + "\n")
    p = _csv_vehicle(tmp_path, saturn_data, "fe/modes.csv")
    monkeypatch.chdir(tmp_path / "fe")  # not the vehicle's folder
    v = load_vehicle(p)
    assert v.structure.modes == saturn_modes
    out = dump_vehicle(v, tmp_path / "elsewhere" / "dumped.toml")  # modes inline
    assert "modes_csv" not in out.read_text()
    assert load_vehicle(out) == v
    # vehicle_from_mapping resolves against its base folder (default: the current one)
    d = tomllib.loads(p.read_text())
    assert vehicle_from_mapping(d, base=tmp_path).structure.modes == saturn_modes
    with pytest.raises(VehicleError, match="no such file"):
        vehicle_from_mapping(d, source="v.toml")


def _vehicle_error(folder, data, structure, csv_text=None) -> VehicleError:
    d = copy.deepcopy(data)
    d["structure"] = structure
    if csv_text is not None:
        (folder / "modes.csv").write_text(csv_text)
    p = folder / "vehicle.toml"
    p.write_bytes(tomli_w.dumps(d).encode())
    with pytest.raises(VehicleError) as err:
        load_vehicle(p)
    return err.value


def test_bad_csv_in_a_vehicle_names_vehicle_field_csv_line_and_value(saturn_data, csv_lines,
                                                                    tmp_path):
    lines = list(csv_lines)
    _cell(lines, 10, "kind", "torsion")
    _cell(lines, 12, "damping", "nan")
    err = _vehicle_error(tmp_path, saturn_data, {"modes_csv": "modes.csv"},
                         "\n".join(lines) + "\n")
    assert len(err.problems) == 2, err.problems
    for p, line, value in zip(err.problems, ("line 11", "line 13"), ("'torsion'", "'nan'"),
                              strict=True):
        assert p.startswith("structure.modes_csv: ") and str(tmp_path / "modes.csv") in p
        assert line in p and value in p
    assert all(s.startswith(str(tmp_path / "vehicle.toml")) for s in str(err).splitlines())


def test_csv_stations_off_the_body_name_the_csv_and_mode(saturn_data, csv_lines, tmp_path):
    lines = list(csv_lines)
    for i in range(4, len(lines)):  # shift every station 10 m forward: the nose is off
        _cell(lines, i, "station_m", repr(float(lines[i].split(",")[6]) + 10.0))
    err = _vehicle_error(tmp_path, saturn_data, {"modes_csv": "modes.csv"},
                         "\n".join(lines) + "\n")
    hit = [p for p in err.problems if "off the body" in p]
    assert hit and all(p.startswith(f"structure.modes_csv: {tmp_path / 'modes.csv'}: mode '")
                       for p in hit), err.problems
    assert any("bending_1" in p and "station_m[69]" in p and "106.01" in p for p in hit), hit


@pytest.mark.parametrize("structure, says", [
    ({"modes_csv": "modes.csv", "beam": None}, "give one of beam, modes or modes_csv"),
    ({"modes_csv": ""}, "structure.modes_csv: must name a CSV file"),
    ({"modes_csv": 3.0}, "structure.modes_csv: expected a string"),
    ({"modes_csv": "none.csv"}, "none.csv: no such file"),
    ({}, "give one of beam, modes or modes_csv"),
])
def test_modes_csv_field_errors(structure, says, saturn_data, csv_lines, tmp_path):
    if "beam" in structure:
        structure = dict(structure, beam=saturn_data["structure"]["beam"])
    err = _vehicle_error(tmp_path, saturn_data, structure, "\n".join(csv_lines) + "\n")
    assert any(says in p for p in err.problems), err.problems


# --------------------------------------------------------------- export and writer
@pytest.mark.parametrize("kwargs, says", [
    ({"t_s": [10.0, 5.0]}, "t_s[1] = 5 after 10"),
    ({"t_s": [10.0, 200.0]}, "t_s = 200 s is outside structure.beam.mass"),
    ({"t_s": [np.nan]}, "t_s[0] = nan"),
    ({"station_m": [0.0, 120.0]}, "station_m = 120 m is outside the structure"),
    ({"station_m": [3.0]}, "station_m: 1 value(s), at least 2"),
    ({"n_modes": 0}, "n_modes = 0"),
])
def test_mode_tables_bad_arguments(saturn, kwargs, says):
    with pytest.raises(InputError) as err:
        mode_tables(saturn, **kwargs)
    assert says in str(err.value)


def test_mode_tables_at_given_times_and_stations(saturn):
    modes = mode_tables(saturn, [30.0, 60.0], station_m=[0.0, 41.7576, 96.012], n_modes=2)
    assert [m.name for m in modes] == ["bending_1", "bending_2"]
    assert modes[0].t_s == (30.0, 60.0) and modes[0].x_m == (0.0, 41.7576, 96.012)
    from lvctl.models.slices import structural_modes_at
    ref = structural_modes_at(saturn, 60.0, n_modes=2)
    assert modes[1].freq_hz[1] == ref.freq_hz[1]
    assert modes[1].slope_per_m[1][1] == ref.slope(np.array([41.7576]))[1, 0]


def test_a_vehicle_without_structure_has_no_modes_to_export(saturn):
    with pytest.raises(InputError, match="no \\[structure\\]"):
        mode_tables(dataclasses.replace(saturn, structure=None))


@pytest.mark.parametrize("change, says", [
    ({"name": "#1"}, "leading '#'"),
    ({"name": " padded"}, "surrounding spaces"),
    ({"kind": "torsion"}, "kind 'torsion'"),
    ({"freq_hz": (1.0,)}, "freq_hz has 1 values for 3 times"),
    ({"shape": ((1.0,),)}, "shape is not 3 times x 4 stations"),
])
def test_writer_refuses_what_the_reader_would_not_read_back(change, says, tmp_path):
    m = dataclasses.replace(_synthetic()[0], **change)
    with pytest.raises(InputError, match=None) as err:
        write_modal_csv([m], tmp_path / "m.csv")
    assert says in str(err.value) and not (tmp_path / "m.csv").exists()


def test_writer_refuses_duplicate_names_and_no_modes(tmp_path):
    m = _synthetic()[0]
    with pytest.raises(InputError, match="duplicate mode name"):
        write_modal_csv([m, m], tmp_path / "m.csv")
    with pytest.raises(InputError, match="no modes"):
        write_modal_csv([], tmp_path / "m.csv")


def test_without_the_model_stations_the_shapes_are_interpolated_along_the_body(saturn):
    # why the export adds the sensor, aerodynamic and slosh stations to the FE nodes:
    # tabulated at the nodes only (2 m apart), the slopes at the gyros are interpolated
    # linearly between nodes and differ from the beam's by a fraction of a per cent
    from lvctl.models.slices import structural_modes_at

    nodes = structural_modes_at(saturn, 0.0).modeset.nodes_m
    st = dataclasses.replace(saturn.structure, beam=None,
                             modes=mode_tables(saturn, station_m=nodes))
    w = dataclasses.replace(saturn, structure=st)
    t = np.array([75.0])
    a, b = slice_data(saturn, t, loads=False), slice_data(w, t, loads=False)
    for k in ("dphi_rate", "dphi_att", "phi_acc", "phi_slosh"):
        x, y = getattr(a, k), getattr(b, k)
        err = np.max(np.abs(x - y)) / np.max(np.abs(x))
        assert 1e-4 < err < 2e-2, (k, err)
    np.testing.assert_array_equal(a.mode_omega_rad_s, b.mode_omega_rad_s)
