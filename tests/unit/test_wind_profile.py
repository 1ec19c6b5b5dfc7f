"""Measured profiles: projection sign, reading, validation, resampling, round trip."""

import numpy as np
import pytest

from lvctl.env.wind import (
    VectorWindProfile,
    WindProfile,
    in_plane_from_east_north,
    read_ensemble_dir,
    read_profile,
    read_vector_profile,
    write_profile,
)
from lvctl.errors import InputError


def _write(path, text):
    path.write_text(text, encoding="utf-8")
    return path


def test_headwind_is_positive_and_cos_law(tmp_path):
    # A wind blowing FROM the launch azimuth (a headwind) is +speed; from behind, -speed;
    # in general W cos(d - A) (Adelfang, NASA/CR-1999-209759: in-plane = W cos(theta - FA)).
    a = 90.0
    f = _write(tmp_path / "p.csv", "altitude_m,speed_m_s,direction_deg\n0,10,90\n100,10,270\n"
               "200,10,0\n300,20,150\n")
    p = read_profile(f, azimuth_deg=a)
    expect = np.array([10.0, -10.0, 0.0, 20.0 * np.cos(np.deg2rad(150.0 - a))])
    np.testing.assert_allclose(p.wind_m_s, expect, atol=1e-12)


def test_east_north_equals_speed_direction(tmp_path):
    # A wind from 225 deg (south-west) at 10 m/s moves toward north-east: u = v = 10/sqrt(2).
    f1 = _write(tmp_path / "a.csv", "altitude_m,speed_m_s,direction_deg\n0,10,225\n50,5,300\n")
    d = np.deg2rad(300.0)
    f2 = _write(tmp_path / "b.csv", f"altitude_m,east_m_s,north_m_s\n0,{10 / np.sqrt(2):.17g},"
                f"{10 / np.sqrt(2):.17g}\n50,{-5 * np.sin(d):.17g},{-5 * np.cos(d):.17g}\n")
    v1, v2 = read_vector_profile(f1), read_vector_profile(f2)
    np.testing.assert_allclose(v1.east_m_s, v2.east_m_s, atol=1e-12)
    np.testing.assert_allclose(v1.direction_deg, [225.0, 300.0], atol=1e-9)
    for az in (0.0, 37.0, 90.0, 200.0):
        np.testing.assert_allclose(v1.in_plane(az).wind_m_s, v2.in_plane(az).wind_m_s, atol=1e-12)


def test_projection_is_a_rotation():
    rng = np.random.default_rng(0)
    u, v = rng.normal(size=50), rng.normal(size=50)
    w, c = in_plane_from_east_north(u, v, 123.0)
    np.testing.assert_allclose(w**2 + c**2, u**2 + v**2, rtol=1e-12)


@pytest.mark.parametrize(
    "text, fragments",
    [
        ("altitude_m,speed_m_s\n0,1\n10,2\n", ["direction_deg", "east_m_s"]),
        ("altitude_m,speed_m_s,direction_deg\n0,1,10\n10,nan,20\n", ["speed_m_s", "line 3"]),
        ("altitude_m,speed_m_s,direction_deg\n0,1,10\n10,2,20\n10,3,20\n",
         ["altitude_m", "line 4", "increase"]),
        ("altitude_m,speed_m_s,direction_deg\n0,1,10\n10,950,20\n", ["speed_m_s", "line 3"]),
        ("altitude_m,speed_m_s,direction_deg\n0,1,10\n10,12 m/s,20\n",
         ["speed_m_s", "line 3", "12 m/s"]),
        ("altitude_m,speed_m_s,direction_deg\n0,1,10\n10,2,400\n", ["direction_deg", "line 3"]),
        ("altitude_m,east_m_s,north_m_s\n0,150,150\n10,2,4\n", ["east_m_s", "line 2"]),
        ("altitude_m,speed_m_s,direction_deg\n0,-1,10\n10,2,40\n", ["speed_m_s", "line 2"]),
    ],
)
def test_malformed_files_name_column_and_row(tmp_path, text, fragments):
    f = _write(tmp_path / "bad.csv", text)
    with pytest.raises(InputError) as exc:
        read_profile(f, azimuth_deg=90.0)
    msg = str(exc.value)
    for frag in fragments:
        assert frag in msg, f"{frag!r} missing from {msg!r}"


def test_vector_file_needs_azimuth_and_inplane_file_rejects_it(tmp_path):
    f = _write(tmp_path / "v.csv", "altitude_m,speed_m_s,direction_deg\n0,1,10\n10,2,20\n")
    with pytest.raises(InputError, match="azimuth"):
        read_profile(f)
    g = _write(tmp_path / "w.csv", "altitude_m,wind_m_s\n0,1\n10,2\n")
    with pytest.raises(InputError, match="already in-plane"):
        read_profile(g, azimuth_deg=10.0)


def test_resample_and_interpolation_are_linear():
    p = WindProfile([0.0, 100.0, 300.0], [0.0, 10.0, 0.0])
    r = p.resample(step_m=50.0)
    np.testing.assert_allclose(r.altitude_m, [0, 50, 100, 150, 200, 250, 300])
    np.testing.assert_allclose(r.wind_m_s, [0, 5, 10, 7.5, 5, 2.5, 0], atol=1e-12)
    np.testing.assert_allclose(p.shear([50.0, 150.0]), [0.1, -0.05])
    with pytest.raises(InputError, match="outside"):
        p(400.0)


def test_write_read_round_trip(tmp_path):
    rng = np.random.default_rng(2)
    h = np.arange(0.0, 1000.0, 25.0)
    p = WindProfile(h, rng.normal(size=h.size) * 10, label="rt", meta={"source": "test"})
    write_profile(tmp_path / "o.csv", p)
    q = read_profile(tmp_path / "o.csv")
    np.testing.assert_allclose(q.wind_m_s, p.wind_m_s, rtol=1e-11, atol=1e-11)
    np.testing.assert_array_equal(q.altitude_m, p.altitude_m)


def test_failed_write_leaves_no_file(tmp_path):
    p = WindProfile([0.0, 1.0], [1.0, 2.0])
    with pytest.raises(InputError):
        write_profile(tmp_path / "x.csv", p, extra={"bad_m_s": [1.0, 2.0, 3.0]})
    assert not (tmp_path / "x.csv").exists()
    assert list(tmp_path.iterdir()) == []


def test_ensemble_dir(tmp_path):
    for i, sp in enumerate((5.0, 7.0)):
        _write(tmp_path / f"s{i}.csv",
               f"altitude_m,speed_m_s,direction_deg\n0,{sp},90\n500,{sp},90\n1000,{sp},90\n")
    ens = read_ensemble_dir(tmp_path, azimuth_deg=90.0, step_m=100.0)
    assert ens.wind_m_s.shape == (2, 11)
    np.testing.assert_allclose(ens.wind_m_s[:, 0], [5.0, 7.0])
    v = VectorWindProfile([0.0, 1.0], [1.0, 1.0], [0.0, 0.0])
    assert np.allclose(v.in_plane(270.0).wind_m_s, 1.0)  # air moving east = headwind flying west


def test_crosswind_sign():
    # launching north (A = 0): a wind FROM the west (d = 270) blows toward the right (east):
    # crosswind +W = W sin(A - d); a headwind component of zero
    v = VectorWindProfile([0.0, 1.0], [5.0, 5.0], [0.0, 0.0])  # air moving east
    np.testing.assert_allclose(v.crosswind(0.0).wind_m_s, 5.0)
    np.testing.assert_allclose(v.in_plane(0.0).wind_m_s, 0.0, atol=1e-15)
    d, a = np.deg2rad(200.0), np.deg2rad(30.0)
    u, n = -7.0 * np.sin(d), -7.0 * np.cos(d)
    w, c = in_plane_from_east_north(u, n, 30.0)
    assert w == pytest.approx(7.0 * np.cos(d - a)) and c == pytest.approx(7.0 * np.sin(a - d))
    with pytest.raises(InputError, match="azimuth"):
        in_plane_from_east_north(u, n, float("nan"))
