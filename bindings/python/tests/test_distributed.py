"""trowel.distributed on a 2-worker LocalCluster of processes (issue 12): the same result as a
local campaign, bit for bit, whatever the chunking."""

import json

import pytest
from distributed import Client, LocalCluster

import trowel
import trowel.distributed as td

# Realistic mortar on the axis plant: fast, and every method has bricks out of reach at 6 N.
KW = dict(methods=["feedback", "adaptive", "constant"], forces=[6.0, 8.0], runs=6, config="realistic", plant="axis")


def exact(result) -> str:
    # json keeps every float's repr (and NaN), so equal strings mean bit-identical numbers.
    return json.dumps(result, sort_keys=True)


@pytest.fixture(scope="module")
def client():
    with LocalCluster(n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None) as cluster:
        with Client(cluster) as c:
            yield c


def test_a_distributed_campaign_is_the_local_one_bit_for_bit(client):
    local = trowel.campaign(**KW)
    for chunk_bricks in (1, 4, 6, 100):
        remote = td.campaign(client=client, chunk_bricks=chunk_bricks, **KW)
        assert exact(remote) == exact(local), f"chunks of {chunk_bricks} bricks"
    assert len(client.scheduler_info()["workers"]) == 2


def test_a_sweep_is_one_campaign_per_grid_point(client):
    grid = [{"mortar_mismatch": m, "thickness_mean_mm": t} for m in (0.0, 0.2) for t in (2.6, 3.0)]
    results = td.sweep(grid, methods=["feedback"], forces=[8.0], runs=4, client=client, chunk_bricks=3,
                       config="realistic", plant="axis")
    assert len(results) == 4
    for point, remote in zip(grid, results):
        local = trowel.campaign(methods=["feedback"], forces=[8.0], runs=4, config="realistic", plant="axis", **point)
        assert exact(remote) == exact(local), point


def test_bad_input_fails_before_anything_is_sent():
    with pytest.raises(ValueError, match="chunk_bricks"):
        td._chunks(10, 0)
    with pytest.raises(trowel.TrowelError):
        td.campaign(methods=["telepathy"], forces=[8.0], runs=2, client=object())


def test_without_a_client_it_starts_and_closes_a_local_cluster():
    kw = dict(methods=["constant", "feedback"], forces=[8.0], runs=3, config="paper", plant="axis")
    assert exact(td.campaign(**kw)) == exact(trowel.campaign(**kw))
