"""A campaign on a Dask cluster of two worker processes (``LocalCluster(processes=True)``)
gives exactly the archive and log of the same campaign run locally."""

from __future__ import annotations

import logging
import pickle

import numpy as np
import pytest

import wsm
from conftest import SMALL_BUDGET, SMALL_MTME, SMALL_SEED

distributed = pytest.importorskip("distributed")

BUDGET, SEED, CHUNK = SMALL_BUDGET, SMALL_SEED, 3


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
        silence_logs=logging.ERROR,
    )
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_dask_campaign_equals_the_local_one(small_scenario, small_campaign, client):
    """small_scenario and small_campaign (conftest): the short scenario without seed
    behaviours, and its campaign of SMALL_MTME, 12 evaluations, seed 7, run locally."""
    remote = wsm.distributed.run_campaign(small_scenario, client, algorithm=SMALL_MTME,
                                          evaluations=BUDGET, seed=SEED, chunk_size=CHUNK)
    local = small_campaign
    a, b = remote.archive, local.archive
    for f in ("height", "bmi", "f_suit", "f_perf", "f_ergo", "eps_p", "eps_r", "parameters",
              "found_at", "genomes"):
        assert np.array_equal(getattr(a, f), getattr(b, f), equal_nan=True), f
    assert list(a.status) == list(b.status)
    assert list(a.termination) == list(b.termination)
    for k in local.log:
        assert np.array_equal(remote.log[k], local.log[k], equal_nan=True), k
    assert remote.evaluations == BUDGET and remote.finished
    assert remote.log["batch_evaluations"].tolist() == [4, 4, 4]
    # The evaluations ran on the workers: 3 batches of 4 in chunks of 3 → 6 chunks.
    # (a lambda: pickled by value, the workers cannot import this test module)
    infos = client.run(lambda: __import__("wsm.distributed").distributed._scenario.cache_info())
    calls = {w: i.hits + i.misses for w, i in infos.items()}
    assert len(calls) == 2 and sum(calls.values()) == 6, calls


def test_evaluate_chunk_takes_any_array_like(small_scenario):
    """What a worker runs, called locally with lists and a Fortran-ordered array: the
    inputs go through np.require, and the result pickles."""
    text = small_scenario.to_toml()
    # Stances that put the tall workers into the belt: the first step ends (fast).
    g = np.asfortranarray([[0.028, 0.124, 0.671, 0.647, 0.615, 0.384, 0.997, 0.981, 0.686, 0.65],
                           [0.688, 0.389, 0.135, 0.721, 0.525, 0.31, 0.486, 0.889, 0.934, 0.358]])
    assert not g.flags.c_contiguous
    r = wsm.distributed.evaluate_chunk(text, g, [2, 3])
    assert len(r) == 2 and r.genomes.flags.c_contiguous
    assert r.status.tolist() == ["terminated", "terminated"]
    assert r.termination.tolist() == ["conveyor_collision"] * 2
    assert r.f_suit.tolist() == [2000.0, 2000.0]
    back = pickle.loads(pickle.dumps(r))
    assert np.array_equal(back.f_suit, r.f_suit) and back.termination.tolist() == \
        r.termination.tolist()
    with pytest.raises(ValueError, match="out of range"):
        wsm.distributed.evaluate_chunk(text, g, [4, 0])
