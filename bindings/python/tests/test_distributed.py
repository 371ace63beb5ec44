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


def test_a_calibration_on_the_cluster_is_the_local_one_bit_for_bit(client):
    # Two keys: each Jacobian sends its two candidate points to the workers at once.
    truth = dict(config="paper_experiment", plant="axis", thickness_distribution="normal", thickness_min_mm=1.5,
                 thickness_max_mm=4.2)
    measured = trowel.campaign(["constant", "feedforward"], [7.0, 9.0], runs=20, seed=5, thickness_mean_mm=2.8,
                               thickness_std_mm=0.3, **truth)
    cells = [dict(method=c["method"], f_d_n=c["f_d_n"], mean_n=c["f_max_mean_n"], std_n=c["f_max_std_n"], n=20)
             for c in measured["cells"]]
    keys = ["thickness.mean_mm", "thickness.std_mm"]
    start = dict(thickness_mean_mm=2.5, thickness_std_mm=0.2, **truth)
    local = trowel.calibrate(cells, keys, runs=20, **start)
    remote = trowel.calibrate(cells, keys, runs=20, client=client, **start)
    assert exact(remote) == exact(local)
    assert local["evaluations"] >= 1 + 2 + 1 + 2  # start, a Jacobian, a step, a Jacobian
    # The workers ran the points: what one returns is the prediction the fit reports.
    fitted = [k["value"] for k in local["keys"]]
    point = td._calibrate_point(cells, keys, fitted, 20, start.pop("config"), start)
    assert [v for cell in point for v in cell] == [r["predicted_n"] for r in local["residuals"]]


def test_a_failing_evaluator_raises_its_own_error():
    cells = [dict(method="constant", f_d_n=8.0, mean_n=8.0, std_n=0.5, n=10)]

    def broken(cells, points):
        raise ZeroDivisionError("worker lost")

    with pytest.raises(ZeroDivisionError, match="worker lost"):
        trowel._trowel.calibrate(cells, ["thickness.mean_mm"], "paper_experiment", 10, 5, None, broken,
                                 plant="axis")
    with pytest.raises(trowel.TrowelError, match="one prediction per candidate point"):
        trowel._trowel.calibrate(cells, ["thickness.mean_mm"], "paper_experiment", 10, 5, None,
                                 lambda cells, points: [], plant="axis")
    with pytest.raises(trowel.TrowelError, match="2 values for 1 keys"):
        trowel._trowel.calibrate_point(cells, ["thickness.mean_mm"], [2.5, 0.3], 10, "paper_experiment",
                                       plant="axis")
