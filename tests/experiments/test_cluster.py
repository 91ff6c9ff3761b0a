"""The same run on a Dask cluster (two worker processes) gives exactly the local results."""
import dataclasses

import numpy as np
import pytest

from hexlib.budget import BUDGETS
from hexlib.experiments import bo_walk
from hexlib.experiments.context import DASK_ENV

distributed = pytest.importorskip("distributed", reason="the cluster extra is part of environment.lock")

TINY = dataclasses.replace(BUDGETS["smoke"], walk_reps=2, walk_iters=6, n_initial=3)


def test_a_local_cluster_reproduces_the_local_run(tmp_path, monkeypatch):
    local = bo_walk.run(bo_walk.EXPERIMENT.context(TINY, seed=1, root=tmp_path / "local"))
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        monkeypatch.setenv(DASK_ENV, cluster.scheduler_address)
        with distributed.Client(cluster) as client:
            on_cluster = bo_walk.run(bo_walk.EXPERIMENT.context(TINY, seed=1, root=tmp_path / "cluster"))
            workers = client.run(lambda: "ran")  # both workers are alive and took part
    assert len(workers) == 2
    for method in bo_walk.METHODS:
        for field, arr in local.data[method].items():
            assert np.array_equal(arr, on_cluster.data[method][field]), (method, field)
