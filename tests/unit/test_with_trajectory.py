"""models.flight.with_trajectory: a pitch program becomes the vehicle's [nominal]."""

import numpy as np
import pytest

from lvctl import examples
from lvctl.errors import InputError
from lvctl.models import TrajectoryTable, with_trajectory


def test_own_nominal_round_trips_exactly():
    v = examples.load("saturn_v_class")
    n = v.nominal
    traj = TrajectoryTable(t_s=np.asarray(n.t_s), altitude_m=np.asarray(n.altitude_m),
                           speed_m_s=np.asarray(n.speed_m_s), gamma_rad=np.asarray(n.gamma_rad),
                           mach=np.asarray(n.mach), q_Pa=np.asarray(n.q_Pa), path="own.csv")
    w = with_trajectory(v, traj)
    for k in ("t_s", "altitude_m", "speed_m_s", "gamma_rad", "mach", "q_Pa"):
        np.testing.assert_allclose(getattr(w.nominal, k), getattr(n, k), rtol=1e-12, atol=0,
                                   err_msg=f"{k}: interpolation at the table's own times")
    assert w.stages == v.stages and w.name == v.name


def test_missing_columns_come_from_the_atmosphere_and_the_climb_rate():
    v = examples.load("saturn_v_class")
    n = v.nominal
    traj = TrajectoryTable(t_s=np.asarray(n.t_s), altitude_m=np.asarray(n.altitude_m),
                           speed_m_s=np.asarray(n.speed_m_s), path="bare.csv")
    w = with_trajectory(v, traj)
    # the [nominal] was flown in the same US 1976 atmosphere without wind: q = rho V^2 / 2
    np.testing.assert_allclose(w.nominal.q_Pa, n.q_Pa, rtol=2e-3,
                               err_msg="q from US76 (the table's 8 digits, no wind)")
    # sin(gamma) = h'/V by differences on a 1 s grid; arcsin is ill-conditioned near the
    # vertical (1 deg there), so compare below 80 deg: 0.2 deg at the centre-engine cut-off
    err = np.degrees(np.abs(np.asarray(w.nominal.gamma_rad) - np.asarray(n.gamma_rad)))
    below = np.degrees(n.gamma_rad) < 80.0
    assert below.sum() > 100 and err[below].max() < 0.25, err[below].max()


def test_beyond_the_powered_flight_names_the_file():
    v = examples.load("saturn_v_class")
    traj = TrajectoryTable(t_s=np.array([0.0, 400.0]), altitude_m=np.array([0.0, 9e4]),
                           speed_m_s=np.array([1.0, 3000.0]), path="long.csv")
    with pytest.raises(InputError, match=r"long\.csv: the trajectory runs 0-400 s"):
        with_trajectory(v, traj)
