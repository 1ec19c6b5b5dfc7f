"""lvctl.vehicle.build: a vehicle file from components, against closed forms."""

import dataclasses
import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.special import jnp_zeros

from lvctl import examples
from lvctl.errors import InputError, VehicleError
from lvctl.modes import beam_modes
from lvctl.vehicle import Actuator, Sensors, load_vehicle
from lvctl.vehicle._build_calc import Piece, mass_properties, shell_stiffness
from lvctl.vehicle.build import (
    AeroTable,
    Engines,
    MassItem,
    Outline,
    ShellSegment,
    StageSpec,
    Tank,
    VehicleSpec,
    build_vehicle,
)
from lvctl.vehicle.slosh import XI_1

G0 = 9.80665
ROOT = Path(__file__).resolve().parents[2]
L, R, T, E, RHO = 90.0, 5.0, 0.02, 70e9, 2800.0   # a Saturn-like single-tank cylinder
RHO_L = 400.0  # light, so the cylinder lifts off (T/W 1.2)
RT = R - 0.01  # tank radius


def _spec(*, load=None, tank=(0.0, L), shell_rho=RHO, masses=(), structure=0.0,
          engine_kg=0.0, **tank_kw) -> VehicleSpec:
    a, b = tank
    full = RHO_L * math.pi * RT**2 * (b - a)
    eng = Engines(count=5, thrust_vac_N=8.0e6, thrust_sl_N=7.0e6, isp_vac_s=300.0,
                  isp_sl_s=262.5, mass_kg=engine_kg, gimballed=4)
    return VehicleSpec(
        name="built_cylinder",
        stages=(StageSpec(name="S1", aft_m=0.0, fwd_m=L, structure_mass_kg=structure,
                          engines=eng),),
        tanks=(Tank(name="t", stage="S1", aft_m=a, fwd_m=b, radius_m=RT,
                    density_kg_m3=RHO_L, load_kg=full if load is None else load,
                    **tank_kw),),
        shell=(ShellSegment(aft_m=0.0, fwd_m=L, radius_m=R, thickness_m=T,
                            youngs_modulus_Pa=E, density_kg_m3=RHO,
                            mass_thickness_m=None if shell_rho else 0.0),),
        masses=masses,
        outline=Outline(station_m=(0.0, L - 10.0, L), radius_m=(R, R, 0.0)),
        aero=AeroTable(mach=(0.0, 5.0), ca=(0.3, 0.25)),
        actuator=Actuator(lag_rate_per_s=20.0, freq_hz=8.0, damping=0.3,
                          position_limit_rad=0.1, rate_limit_rad_s=0.1),
        sensors=Sensors(attitude_gyro_m=80.0, rate_gyro_m=60.0, accelerometer_m=40.0),
    )


@pytest.fixture(scope="module")
def full_cylinder():
    return build_vehicle(_spec())


def test_full_cylinder_mass_centre_and_inertia_closed_form(full_cylinder):
    m_shell = 2 * math.pi * R * T * RHO * L
    m_liq = RHO_L * math.pi * RT**2 * L
    mt = full_cylinder.vehicle.stages[0].mass
    want_i = m_shell * (L**2 / 12 + R**2 / 2) + m_liq * (L**2 / 12 + RT**2 / 4)
    assert mt.mass_kg[0] == pytest.approx(m_shell + m_liq, rel=1e-9)
    assert mt.x_cg_m[0] == pytest.approx(L / 2, rel=1e-9)
    assert mt.pitch_inertia_kg_m2[0] == pytest.approx(want_i, rel=1e-9)


def test_piece_inertia_thin_shell_and_solid_cylinder():
    m, ln, r = 1234.0, 7.0, 1.5
    shell = mass_properties([Piece("s", m, 2.0, 2.0 + ln, m * r**2 / 2)])
    solid = mass_properties([Piece("s", m, 2.0, 2.0 + ln, m * r**2 / 4)])
    assert shell == pytest.approx((m, 2.0 + ln / 2, m * (ln**2 / 12 + r**2 / 2)), rel=1e-14)
    assert solid[2] == pytest.approx(m * (ln**2 / 12 + r**2 / 4), rel=1e-14)


def test_thin_shell_stiffness_to_1e_12(full_cylinder):
    spec = _spec()
    x = np.linspace(0.0, L, 11)
    ei, ea, _ = shell_stiffness(spec, x)
    assert np.max(np.abs(ei / (E * math.pi * R**3 * T) - 1)) < 1e-12
    assert np.max(np.abs(ea / (2 * math.pi * R * T * E) - 1)) < 1e-12
    beam = full_cylinder.vehicle.structure.beam   # written with 10 significant digits
    assert np.allclose(beam.EI_Nm2, E * math.pi * R**3 * T, rtol=1e-9)


def test_draining_tank_centre_of_mass_path():
    # massless shell, one tank [10, 50] m, a 20 t point payload at 80 m
    a, b, mp, xp = 10.0, 50.0, 2.0e4, 80.0
    ms = 1.0e5  # stage structure, uniform over [0, L]
    spec = _spec(tank=(a, b), shell_rho=0.0, structure=ms,
                 masses=(MassItem(name="p", mass_kg=mp, aft_m=xp, fwd_m=xp),))
    v = build_vehicle(spec).vehicle
    st = v.stages[0]
    m0 = RHO_L * math.pi * RT**2 * (b - a)
    mdot = 5 * 8.0e6 / (G0 * 300.0)
    assert st.t_burnout_s == pytest.approx(m0 / mdot, rel=1e-9)
    t = np.asarray(st.mass.t_s)
    m = m0 - mdot * t
    h = (b - a) * m / m0
    want = (m * (a + h / 2) + mp * xp + ms * L / 2) / (m + mp + ms)
    assert np.allclose(st.mass.x_cg_m, want, rtol=1e-9)
    assert np.allclose(st.mass.mass_kg, m + mp + ms, rtol=1e-9, atol=1e-6)


def test_abramson_constant_is_the_first_zero_of_j1_prime():
    # Abramson (1966) ch. 6: xi_1 = 1.841, the first root of J1'(x) = 0
    assert XI_1 == pytest.approx(jnp_zeros(1, 1)[0], rel=1e-12)
    assert XI_1 == pytest.approx(1.8412, abs=1e-4)


def test_slosh_table_follows_abramson(full_cylinder):
    v = full_cylinder.vehicle
    s, mt = v.slosh[0], v.stages[0].mass
    t = np.asarray(s.t_s)
    tv, tsl = 4 * 0 + 5 * 8.0e6, 5 * 7.0e6
    a = (tv - (tv - tsl) * np.exp(-t / 40.0)) / np.interp(t, mt.t_s, mt.mass_kg)
    liq = RHO_L * math.pi * RT**2 * L * (1 - t / v.stages[0].t_burnout_s)
    h = np.maximum(liq / (RHO_L * math.pi * RT**2), 0.05)
    th = np.tanh(XI_1 * h / RT)
    omega = np.sqrt(a / RT * XI_1 * th)
    assert np.allclose(s.freq_hz, omega / (2 * math.pi), rtol=1e-8)
    frac = 2 * RT * th / (XI_1 * (XI_1**2 - 1) * h)
    assert np.allclose(s.mass_kg, liq * frac, rtol=1e-8, atol=1e-6)
    # deep tank (h/R = 18): frequency parameter omega^2 R / a -> xi_1 and mass fraction
    # -> (2 / (xi (xi^2 - 1))) R / h = 0.4546 R / h (Abramson)
    assert omega[0] ** 2 * RT / a[0] == pytest.approx(1.8412, rel=1e-4)
    assert s.mass_kg[0] / liq[0] == pytest.approx(0.4545 * RT / L, rel=2e-4)


def test_built_single_tank_bending_against_uniform_beam(full_cylinder):
    beam = full_cylinder.vehicle.structure.beam
    m = np.asarray(beam.mass[0].m_kg_per_m)
    assert np.allclose(m[1:-1], m[len(m) // 2], rtol=1e-9)  # uniform at lift-off
    modes = beam_modes(beam.x_m, beam.EI_Nm2, m, n_modes=2, n_elements=96)
    f = modes.frequencies_hz
    assert np.all(np.isfinite(f)) and np.all(f > 0)
    mu = (2 * math.pi * R * T * RHO * L + RHO_L * math.pi * RT**2 * L) / L
    f1 = 4.730040745**2 / (2 * math.pi) * math.sqrt(E * math.pi * R**3 * T / (mu * L**4))
    # the node-spread (trapezoid) ends carry half a node spacing's extra mass density
    assert f[0] == pytest.approx(f1, rel=0.02)
    for bm in beam.mass:   # every table: finite modes, mass equal to the mass table's
        ms = beam_modes(beam.x_m, beam.EI_Nm2, bm.m_kg_per_m, n_modes=2)
        assert np.all(np.isfinite(ms.frequencies_hz))
        total = np.trapezoid(bm.m_kg_per_m, beam.x_m)
        st = full_cylinder.vehicle.stages[0].mass
        assert total == pytest.approx(np.interp(bm.t_s, st.t_s, st.mass_kg), rel=1e-6)


def test_slender_body_cone_nose():
    v = build_vehicle(_spec()).vehicle
    cn, xcp = v.aero.totals
    assert cn == pytest.approx([2.0 * RT**0 * (R / R) ** 2] * 2, rel=1e-9)
    assert xcp == pytest.approx([L - 2 * 10.0 / 3] * 2, rel=1e-9)


def test_written_file_loads_back_equal(full_cylinder, tmp_path):
    path = full_cylinder.write(tmp_path / "v.toml")
    assert load_vehicle(path) == full_cylinder.vehicle
    text = path.read_text()
    lines = [ln for ln in text.splitlines() if "=" in ln and not ln.startswith("#")]
    number = [ln for ln in lines if ln.split("=", 1)[1].strip()[:1] in "0123456789-["]
    assert all("#" in ln for ln in number), "every number says where it came from"


def test_bundled_atlas_is_what_the_study_builds():
    spec = importlib.util.spec_from_file_location(
        "build_atlas", ROOT / "studies" / "build_atlas_v_401_class.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    assert mod.main()["text"] == examples.path("atlas_v_401_class").read_text()


@pytest.mark.parametrize("change, field", [
    (dict(load=1e9), r"tanks\[0\]\.load_kg: .*fills"),
    (dict(tank=(0.0, L + 5.0)), r"tanks\[0\]\.fwd_m: off the body"),
    (dict(residual_kg=-1.0), r"tanks\[0\]\.residual_kg: must be >= 0 \(got -1.0\)"),
    (dict(structure=math.nan), r"stages\[0\]\.structure_mass_kg: expected a finite number"),
])
def test_bad_components_name_the_field(change, field):
    with pytest.raises(VehicleError, match=field):
        build_vehicle(_spec(**change))


def test_shell_gap_and_unknown_stage_and_option():
    s = _spec()
    gap = dataclasses.replace(s, shell=(dataclasses.replace(s.shell[0], fwd_m=50.0),))
    with pytest.raises(VehicleError, match=r"shell: .*uncovered from 50 m"):
        build_vehicle(gap)
    other = dataclasses.replace(s, tanks=(dataclasses.replace(s.tanks[0], stage="S9"),))
    with pytest.raises(VehicleError, match=r"tanks\[0\]\.stage: no stage named 'S9'"):
        build_vehicle(other)
    with pytest.raises(InputError, match="unknown option"):
        build_vehicle(s, beam_node=3)
    eng = dataclasses.replace(s.stages[0].engines, isp_sl_s=200.0)
    bad = dataclasses.replace(s, stages=(dataclasses.replace(s.stages[0], engines=eng),))
    with pytest.raises(VehicleError, match=r"stages\[0\]\.engines\.isp_sl_s: .*5 %"):
        build_vehicle(bad)


def test_two_stages_drop_the_first():
    s = _spec(tank=(0.0, 40.0), masses=(MassItem(name="p", mass_kg=1e4, aft_m=85.0,
                                                 fwd_m=85.0),))
    up = Engines(count=1, thrust_vac_N=1.0e6, isp_vac_s=420.0, mass_kg=500.0)
    s2 = StageSpec(name="S2", aft_m=50.0, fwd_m=80.0, structure_mass_kg=3000.0, engines=up)
    s1 = dataclasses.replace(s.stages[0], fwd_m=45.0, coast_s=5.0, structure_mass_kg=2e4)
    t2 = Tank(name="t2", stage="S2", aft_m=52.0, fwd_m=78.0, radius_m=RT,
              density_kg_m3=RHO_L, load_kg=1.0e5)
    shell = (dataclasses.replace(s.shell[0], fwd_m=45.0, stage="S1"),
             dataclasses.replace(s.shell[0], aft_m=45.0))
    v = build_vehicle(dataclasses.replace(s, stages=(s1, s2), tanks=s.tanks + (t2,),
                                          shell=shell)).vehicle
    a, b = v.stages
    assert b.t_ignition_s == pytest.approx(a.t_burnout_s + 5.0)
    drop = a.mass.mass_kg[-1] - b.mass.mass_kg[0]
    shell1 = 2 * math.pi * R * T * RHO * 45.0
    assert drop == pytest.approx(2e4 + shell1, rel=1e-9)   # no residual, no engine mass
    assert b.mass.mass_kg[-1] == pytest.approx(b.mass.mass_kg[0] - 1.0e5, rel=1e-9)
