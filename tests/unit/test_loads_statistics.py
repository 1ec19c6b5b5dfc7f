"""Ensemble statistics and the Dask scale-out."""

import numpy as np
import pytest

from lvctl import examples
from lvctl.errors import InputError
from lvctl.loads import (
    exceedance_curve,
    exceedance_level,
    load_model,
    percentile_loads,
    rank_profiles,
    simulate_batch,
    simulate_ensemble,
    sleeper_autopilot,
    station_envelope,
)


@pytest.fixture(scope="module")
def run():
    v = examples.load("saturn_v_class")
    gains, filters = sleeper_autopilot()
    m = load_model(v, gains=gains, filters=filters, t_span=(60.0, 66.0), dt_s=0.02,
                   stations_m=[20.0, 50.0])
    rng = np.random.default_rng(11)
    aw = np.cumsum(rng.standard_normal((9, m.t_s.size)), axis=1) * 1e-4
    return m, aw, simulate_batch(m, aw, labels=[f"p{i}" for i in range(9)])


def test_exceedance_curve_counts_profiles():
    lev, p = exceedance_curve([3.0, 1.0, 2.0, 4.0])
    np.testing.assert_array_equal(lev, [1.0, 2.0, 3.0, 4.0])
    np.testing.assert_array_equal(p, [0.75, 0.5, 0.25, 0.0])
    assert exceedance_level(2.5, [3.0, 1.0, 2.0, 4.0]) == 0.5
    with pytest.raises(InputError):
        exceedance_curve([])


def test_percentiles_ranking_and_envelope(run):
    m, _, r = run
    pl = percentile_loads(r, (50.0, 99.0, 99.8))
    pk = r.peak_of("M_sta120")
    assert pl.of("M_sta120", 99.8) == pytest.approx(np.percentile(pk, 99.8))
    top = rank_profiles(r, "M_sta120", n=3)
    assert [t[2] for t in top] == sorted(pk, reverse=True)[:3]
    assert top[0][1] == f"p{int(np.argmax(pk))}"
    env = station_envelope(r)
    assert list(env.x_m) == sorted(env.x_m) and env.x_m.size == 4
    j = list(env.names).index("sta120")
    assert env.upper[j] == pytest.approx(r.max[:, r.output_names.index("M_sta120")].max())
    assert np.all(env.peq_min_N < 0), "equivalent axial loads are compressive"


def test_dask_run_equals_local_run(run):
    from dask.distributed import Client, LocalCluster

    m, aw, _ = run
    local = simulate_ensemble(m, aw, chunk_size=4)
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        dist = simulate_ensemble(m, aw, chunk_size=4, scheduler=client)
        by_address = simulate_ensemble(m, aw, chunk_size=4, scheduler=cluster.scheduler_address)
    np.testing.assert_array_equal(by_address.max, local.max)
    for k in ("max", "min", "t_max_s", "t_min_s", "peq_min_N"):
        np.testing.assert_array_equal(getattr(dist, k), getattr(local, k))
    whole = simulate_batch(m, aw)
    np.testing.assert_allclose(local.max, whole.max, rtol=1e-12,
                               atol=1e-12 * np.abs(whole.max).max())
    with pytest.raises(InputError, match="scheduler"):
        simulate_ensemble(m, aw, scheduler=42)
    with pytest.raises(InputError, match="chunk_size"):
        simulate_ensemble(m, aw, chunk_size=0)
