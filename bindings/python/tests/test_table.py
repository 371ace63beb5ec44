"""The per-press table: the CLI's Parquet file and the Python table hold the same rows."""

import subprocess

import numpy as np
import pyarrow.parquet as pq
import pytest

import trowel
from trowel.table import COLUMNS, presses_table

ARGS = dict(methods=["feedback", "constant"], forces=[6.0, 8.0], runs=4, config="realistic", plant="axis",
            oracle_reach=True)


def test_the_cli_parquet_and_the_python_table_agree(trowel_cli, tmp_path):
    path = tmp_path / "presses.parquet"
    subprocess.run([trowel_cli, "campaign", "--config", "realistic", "--plant", "axis", "--methods", "feedback,constant",
                    "--forces-n", "6,8", "--runs", "4", "--oracle-reach", "--out", str(path)], check=True, capture_output=True)
    assert not (tmp_path / "presses.parquet.partial").exists()
    from_cli = pq.read_table(path)
    assert from_cli.column_names == [c for c, _ in COLUMNS]
    assert from_cli.num_rows == 16
    table = presses_table(trowel.campaign(**ARGS))
    key = [("method", "ascending"), ("f_d_n", "ascending"), ("brick", "ascending")]
    assert from_cli.sort_by(key).equals(table.sort_by(key), check_metadata=False)
    # Out-of-reach bricks are rows too, marked by what the controller reported, with its range;
    # the oracle's reach is a separate diagnostic, and the two agree on which side F_d lies.
    rows = table.to_pylist()
    out = [r for r in rows if r["unreach"]]
    assert out and all(r["method"] == "feedback" and r["unreach_low_n"] < r["unreach_high_n"] for r in out)
    for r in out:
        assert not (r["unreach_low_n"] <= r["f_d_n"] <= r["unreach_high_n"])
    assert all(r["oracle_reach_low_n"] is not None for r in rows if r["method"] == "feedback")
    assert all(r["mortar_law"] == "relaxing" and r["mortar_tau_s"] == 5.0 for r in rows)


def test_the_pandas_frame_has_the_same_rows():
    result = trowel.campaign(methods=["constant"], forces=[8.0], runs=3, plant="axis", config=None)
    frame = presses_table(result, kind="pandas")
    assert list(frame.columns) == [c for c, _ in COLUMNS]
    assert list(frame["brick"]) == [0, 1, 2]
    assert frame["oracle_reach_low_n"].isna().all() and not frame["unreach"].any()


def test_pyarrow_reads_a_killed_campaigns_dataset(trowel_cli, tmp_path):
    """`--out DIR/` closes a part file every 1024 presses or 2 s; SIGKILL loses only the open one."""
    import signal
    import time

    import pyarrow.dataset as ds

    out = tmp_path / "presses"
    proc = subprocess.Popen([trowel_cli, "campaign", "--plant", "axis", "--methods", "constant", "--forces-n", "8",
                             "--runs", "1000000", "--threads", "1", "--json", "--out", f"{out}/"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 300
        while len(list(out.glob("part-*.parquet"))) < 2:
            assert time.monotonic() < deadline, "no two parts closed in 300 s"
            time.sleep(0.02)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    table = ds.dataset(out, format="parquet").to_table()
    assert table.column_names == [c for c, _ in COLUMNS]
    bricks = table.column("brick").to_pylist()
    assert len(bricks) >= 2 and bricks == list(range(len(bricks)))
    assert not (out / "_SUCCESS").exists()


def test_the_oracle_runs_only_when_asked_for():
    # The twin at 9 N: its thin bricks cannot reach it, so the clamp matters.
    args = dict(methods=["adaptive"], forces=[9.0], runs=6, plant="axis")
    plain, probed = trowel.campaign(**args), trowel.campaign(**args, oracle_reach=True)
    assert plain["cells"][0]["oracle_unreach"] is None
    assert all(p["oracle_reach"] is None for p in plain["presses"])
    assert probed["cells"][0]["oracle_unreach"] is not None
    assert all(p["oracle_reach"] is not None for p in probed["presses"])
    assert plain["cells"][0]["oracle_bound"] is None
    # The bound is F_d clamped to each brick's oracle reach, recomputed here by numpy.
    low = np.array([p["oracle_reach"]["low"] for p in probed["presses"]])
    high = np.array([p["oracle_reach"]["high"] for p in probed["presses"]])
    assert ((9.0 < low) | (9.0 > high)).any(), "a brick out of reach"
    nearest = np.clip(9.0, low, high)
    bound = probed["cells"][0]["oracle_bound"]
    assert bound["f_max_mean_n"] == pytest.approx(nearest.mean(), rel=1e-12)
    assert bound["f_max_std_n"] == pytest.approx(nearest.std(ddof=1), rel=1e-9)
    assert bound["mae_pct"] == pytest.approx(100 * np.abs(nearest - 9.0).mean() / 9.0, rel=1e-9)
    gaps = np.abs(np.array([p["summary"]["f_max_n"] for p in probed["presses"]]) - nearest)
    assert bound["gap_max_n"] == pytest.approx(gaps.max(), rel=1e-12)
    # The floors: the least bias is F_d's distance to [mean low, mean high]; the least spread,
    # by a brute-force scan of common targets t (the optimum clamps one t to every reach), is
    # at or above the floor, and within the floor's grid error of it.
    shortfall = max(low.mean() - 9.0, 9.0 - high.mean(), 0.0)
    assert bound["bias_floor_pct"] == pytest.approx(100 * shortfall / 9.0, abs=1e-12)
    t = np.linspace(0.0, 24.0, 240_001)
    least = np.clip(t[:, None], low, high).std(axis=1, ddof=1).min()
    assert bound["std_floor_n"] <= least <= bound["std_floor_n"] + 0.01
    # A diagnostic: the presses themselves are the same either way.
    assert [p["summary"]["f_max_n"] for p in plain["presses"]] == [p["summary"]["f_max_n"] for p in probed["presses"]]
