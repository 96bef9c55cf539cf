"""Sweeps give the same numbers in one process, in a local pool and on a Dask cluster."""

import numpy as np
import pytest

from demembrane.analyses.sweep import sweep
from demembrane.membrane import MembraneSpec
from demembrane.parallel import map_points

OMEGAS = np.linspace(1.0, 6.0, 6)
ARGS = (MembraneSpec(3.0, mesh="dynamics"), 0.1, 0.1, 0.01, OMEGAS, 40.0)


def _square(x):
    return x * x


def test_map_points_keeps_order():
    assert map_points(_square, range(7), workers=2, progress=False) == [x * x for x in range(7)]


@pytest.fixture(scope="module")
def serial():
    return sweep(*ARGS, workers=1, progress=False)


def test_results_do_not_depend_on_worker_count(serial):
    pooled = sweep(*ARGS, workers=2, progress=False)
    for key in ("amplitude", "stretch_amplitude", "dominant_omega"):
        np.testing.assert_array_equal(getattr(pooled, key), getattr(serial, key))  # bitwise
    assert pooled.response == serial.response


def test_dask_local_cluster_matches_local_pool(serial):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        with distributed.Client(cluster) as client:
            on_dask = sweep(*ARGS, scheduler=client, progress=False)
            by_address = sweep(*ARGS, scheduler=cluster.scheduler_address, progress=False)
    for res in (on_dask, by_address):
        for key in ("amplitude", "stretch_amplitude", "dominant_omega"):
            np.testing.assert_array_equal(getattr(res, key), getattr(serial, key))


def test_bad_scheduler_is_an_input_error():
    from demembrane.errors import InputError

    with pytest.raises(InputError, match="scheduler"):
        map_points(
            _square, [1, 2], scheduler="tcp://127.0.0.1:1", progress=False, connect_timeout=1
        )
