"""Tests of lvctl.env.atmosphere against the U.S. Standard Atmosphere 1976 tables."""

import casadi as ca
import numpy as np
import pytest

from lvctl.env import SMOOTH_MAX_DEVIATION_PCT, atmosphere_casadi, atmosphere_function, us76
from lvctl.env.atmosphere import _PB, _smooth_grid
from lvctl.errors import InputError

# U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), Table I (geometric altitude), values as
# printed: h [m], T [K], p [Pa], rho [kg/m^3], a [m/s]; 5 significant figures. The density
# column was checked against a second transcription (PDAS "big table" rows at 5 km steps);
# transcriptions differ by one unit in the last digit of p (80 km: 1.0524 vs 1.0525), so
# the tolerance is one unit of the last printed digit.
TABLE_I = np.array(
    [
        [0.0, 288.150, 1.01325e5, 1.2250, 340.29],
        [1000.0, 281.651, 8.9876e4, 1.1117, 336.43],
        [5000.0, 255.676, 5.4048e4, 7.3643e-1, 320.55],
        [10000.0, 223.252, 2.6500e4, 4.1351e-1, 299.53],
        [11000.0, 216.774, 2.2700e4, 3.6480e-1, 295.15],
        [15000.0, 216.650, 1.2111e4, 1.9476e-1, 295.07],
        [20000.0, 216.650, 5.5293e3, 8.8910e-2, 295.07],
        [25000.0, 221.552, 2.5492e3, 4.0084e-2, 298.39],
        [30000.0, 226.509, 1.1970e3, 1.8410e-2, 301.71],
        [40000.0, 250.350, 2.8714e2, 3.9957e-3, 317.19],
        [50000.0, 270.650, 7.9779e1, 1.0269e-3, 329.80],
        [60000.0, 247.021, 2.1958e1, 3.0968e-4, 315.07],
        [70000.0, 219.585, 5.2209e0, 8.2829e-5, 297.06],
        [80000.0, 198.639, 1.0524e0, 1.8458e-5, 282.54],
        [86000.0, 186.867, 3.7338e-1, 6.9579e-6, 274.10],  # T = T_7 = 186.8673 K
    ]
)


def _last_digit_unit(v):
    return 10.0 ** (np.floor(np.log10(np.abs(v))) - 4)


def test_exact_form_reproduces_table_i():
    s = us76(TABLE_I[:, 0])
    assert np.all(np.abs(s.T_K - TABLE_I[:, 1]) <= 0.001 + 1e-9), "T to the printed 3 decimals"
    for got, want, name in ((s.p_Pa, TABLE_I[:, 2], "p"), (s.rho_kg_m3, TABLE_I[:, 3], "rho")):
        assert np.all(np.abs(got - want) <= _last_digit_unit(want)), f"{name} to 5 figures"
    assert np.all(np.abs(s.a_m_s - TABLE_I[:, 4]) <= 0.01), "a to the printed 2 decimals"


def test_kinetic_temperature_uses_the_table_8_molecular_weight_ratio():
    # standard: T = T_M * M/M0 between 80 and 86 km; T_7 = 186.8673 K at 86 km (eq. 24 ff.)
    assert abs(float(us76(86_000.0).T_K) - 186.8673) < 1e-3
    # 85 km: T_M = 188.893 K (as printed in transcriptions that list T_M), ratio 0.999694
    s85 = us76(85_000.0)
    assert abs(float(s85.T_K) - 188.893 * 0.999694) < 2e-3
    # p and rho at 85 km (PDAS transcription of Table I) do not depend on the ratio
    assert abs(float(s85.p_Pa) - 4.4568e-1) <= 1e-5
    assert abs(float(s85.rho_kg_m3) - 8.2195e-6) <= 1e-10


def test_layer_base_pressures_match_table_4():
    # U.S. Standard Atmosphere 1976, Table 4: P_b at H_b = 0, 11, 20, 32, 47, 51, 71 km'
    pb = [101325.0, 22632.06, 5474.889, 868.0187, 110.9063, 66.93887, 3.956420]
    assert np.allclose(_PB, pb, rtol=2e-7, atol=0)


def test_exact_form_is_vectorised_and_keeps_shape():
    h = np.array([[0.0, 1e4], [2e4, 8.6e4]])
    s = us76(h)
    assert s.T_K.shape == (2, 2) and s.rho_kg_m3.shape == (2, 2)
    assert float(us76(0.0).p_Pa) == 101325.0


def test_exact_form_satisfies_hydrostatics_and_gas_law():
    h = np.linspace(100.0, 85_000.0, 400)
    s = us76(h)
    g = 9.80665 * (6_356_766.0 / (6_356_766.0 + h)) ** 2
    dh = 0.05
    dp = (us76(h + dh).p_Pa - us76(h - dh).p_Pa) / (2 * dh)
    assert np.allclose(dp, -s.rho_kg_m3 * g, rtol=1e-6), "dp/dh = -rho g (standard eq. 31)"


@pytest.mark.parametrize("h", [-5001.0, 86_001.0, np.nan])
def test_out_of_range_altitudes_raise(h):
    with pytest.raises(InputError, match="h_m\\[1\\]"):
        us76(np.array([0.0, h]))


def test_isothermal_continuation_above_86_km():
    s = us76(np.array([86_000.0, 100_000.0]), extrapolate=True)
    assert np.isclose(s.T_K[1], s.T_K[0])
    # Table I at 100 km (the standard's diffusive upper atmosphere): p = 3.2011e-2 Pa,
    # rho = 5.604e-7 kg/m^3; the isothermal continuation is within a few per cent
    assert abs(s.p_Pa[1] / 3.2011e-2 - 1) < 0.05
    assert abs(s.rho_kg_m3[1] / 5.604e-7 - 1) < 0.05


def test_smooth_form_largest_deviation_over_0_to_86_km():
    h = np.arange(0.0, 86_000.0 + 0.1, 5.0)
    exact = us76(h)
    smooth = atmosphere_casadi(h.reshape(1, -1))
    worst = 0.0
    for name in ("T_K", "p_Pa", "rho_kg_m3", "a_m_s"):
        dev = np.abs(np.asarray(getattr(smooth, name)).ravel() / getattr(exact, name) - 1) * 100
        worst = max(worst, dev.max())
    bound = SMOOTH_MAX_DEVIATION_PCT
    assert worst < bound, f"stated bound {bound} %, got {worst}"
    assert worst > SMOOTH_MAX_DEVIATION_PCT / 10, "the stated bound is tight, not padded"


def test_smooth_form_derivatives_are_continuous_and_hydrostatic():
    h = ca.SX.sym("h")
    out = atmosphere_function()(h)
    d1 = ca.Function("d1", [h], [ca.vertcat(*[ca.jacobian(o, h) for o in out])])
    d2 = ca.Function("d2", [h], [ca.vertcat(*[ca.hessian(o, h)[0] for o in out])])
    knots = _smooth_grid()
    e = 1e-6
    for zk in knots[(knots > 0) & (knots < 130_000)]:
        a1, b1 = np.asarray(d1(zk - e)).ravel(), np.asarray(d1(zk + e)).ravel()
        a2, b2 = np.asarray(d2(zk - e)).ravel(), np.asarray(d2(zk + e)).ravel()
        scale1 = np.abs(a1) + 1e-12
        scale2 = np.abs(a2) + np.abs(a1) * 1e-3 + 1e-15
        assert np.all(np.abs(a1 - b1) <= 1e-6 * scale1), f"first derivative jumps at {zk} m"
        assert np.all(np.abs(a2 - b2) <= 1e-4 * scale2), f"second derivative jumps at {zk} m"
    # the gradient the optimiser sees is physical: dp/dh = -rho g within 0.2 % (the worst
    # point is at 86 km, where the T_M gradient changes from -2 K/km to 0)
    hs = np.linspace(0.0, 86_000.0, 1721)
    dp = np.array([float(d1(v)[1]) for v in hs])
    ex = us76(hs)
    g = 9.80665 * (6_356_766.0 / (6_356_766.0 + hs)) ** 2
    assert np.max(np.abs(dp / (-ex.rho_kg_m3 * g) - 1)) < 2e-3


def test_smooth_form_with_sx_mx_and_numbers():
    hs, hm = ca.SX.sym("h"), ca.MX.sym("h")
    fs = ca.Function("fs", [hs], [atmosphere_casadi(hs).rho_kg_m3])
    fm = ca.Function("fm", [hm], [atmosphere_casadi(hm).rho_kg_m3])
    for v in (0.0, 11_019.0, 50_000.0, 120_000.0, 200_000.0):
        num = float(atmosphere_casadi(v).rho_kg_m3)
        assert np.isclose(float(fs(v)), num, rtol=1e-14)
        assert np.isclose(float(fm(v)), num, rtol=1e-14)
        assert num > 0
