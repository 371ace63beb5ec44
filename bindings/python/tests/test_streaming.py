"""Campaigns at scale through the CLI (issue 12): memory that does not grow with the run count,
a time limit that ends with partial statistics, and an MCAP log that survives SIGKILL."""

import json
import os
import signal
import subprocess
import sys
import time

from mcap.records import Channel, Message
from mcap.stream_reader import StreamReader

# A campaign of 10^14 bricks per cell: its brick list alone would need petabytes.
HUGE_RUNS = str(10**14)
RSS_LIMIT_MB = 200


def test_a_huge_campaign_stays_in_constant_memory_and_ends_partial(trowel_cli, tmp_path):
    # A fresh interpreter whose only child is the CLI, so RUSAGE_CHILDREN is the CLI's peak
    # (ru_maxrss, KiB on Linux) and nothing else this test session ran.
    wrapper = (
        "import resource, subprocess, sys\n"
        "out = subprocess.run(sys.argv[1:], capture_output=True, text=True, check=True)\n"
        "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)\n"
        "print(out.stdout)\n"
    )
    cmd = [trowel_cli, "campaign", "--plant", "axis", "--runs", HUGE_RUNS, "--max-seconds", "4", "--json"]
    out = subprocess.run([sys.executable, "-c", wrapper, *cmd], capture_output=True, text=True, check=True, timeout=120)
    peak_kib, stdout = out.stdout.split("\n", 1)
    peak_mb = int(peak_kib) / 1024
    assert peak_mb < RSS_LIMIT_MB, f"peak RSS {peak_mb:.0f} MB"
    report = json.loads(stdout)
    assert report["partial"] is True
    assert report["runs"] == 10**14
    assert 0 < report["bricks_done"] < 10**14
    for cell in report["cells"]:
        assert cell["runs"] == report["bricks_done"]
    # The constant-memory statistics against exact ones: the same bricks again, every press kept
    # in a table, and numpy's mean, standard deviation, bias, mean absolute error and quantiles of
    # every press.
    import numpy as np
    import pyarrow.parquet as pq

    n = min(report["bricks_done"], 2000)
    table = tmp_path / "presses.parquet"
    again = subprocess.run([trowel_cli, "campaign", "--plant", "axis", "--runs", str(n), "--out", str(table), "--json"],
                           capture_output=True, text=True, check=True, timeout=300)
    rows = pq.read_table(table).to_pandas()
    for cell in json.loads(again.stdout)["cells"]:
        mine = rows[(rows.method == cell["method"]) & (rows.f_d_n == cell["f_d_n"])]
        f = mine.f_max_n.to_numpy()
        assert len(f) == cell["runs"] == n, cell
        assert cell["unreach"] == mine.unreach.sum() and cell["faults"] == (mine.faults != "").sum()
        assert np.isclose(cell["f_max_mean_n"], f.mean(), rtol=1e-12)
        f_d = cell["f_d_n"]
        assert np.isclose(cell["bias_pct"], abs(f.mean() - f_d) / f_d * 100, rtol=1e-9, atol=1e-12)
        assert np.isclose(cell["mae_pct"], np.mean(np.abs(f - f_d)) / f_d * 100, rtol=1e-9)
        assert np.isclose(cell["f_max_std_n"], f.std(ddof=1), rtol=1e-9)
        for q, key in ((0.5, "f_max_p50_n"), (0.95, "f_max_p95_n"), (0.99, "f_max_p99_n")):
            # The sketch's stated accuracy: within 0.5 % of the value (between order statistics).
            lo, hi = np.quantile(f, q, method="lower"), np.quantile(f, q, method="higher")
            assert lo * (1 - 0.005) <= cell[key] <= hi * (1 + 0.005), (cell["method"], cell["f_d_n"], q, cell[key], lo, hi)


def test_a_killed_campaign_leaves_every_finished_chunk_readable(trowel_cli, tmp_path):
    log = tmp_path / "campaign.mcap"
    partial = tmp_path / "campaign.mcap.partial"
    proc = subprocess.Popen(
        [trowel_cli, "campaign", "--plant", "axis", "--methods", "feedback", "--forces-n", "8",
         "--runs", "100000", "--mcap", str(log)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            if partial.exists() and partial.stat().st_size > 200_000:
                break
            time.sleep(0.1)
        else:
            raise AssertionError("the log did not grow")
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
    assert not log.exists()
    summaries, messages, summary_channel = [], 0, None
    with open(partial, "rb") as fh:
        try:
            for record in StreamReader(fh, skip_magic=False).records:
                if isinstance(record, Channel) and record.topic == "/summary":
                    summary_channel = record.id
                elif isinstance(record, Message):
                    messages += 1
                    if record.channel_id == summary_channel:
                        summaries.append(json.loads(record.data))
        except Exception:  # the record the kill cut short: everything before it was read
            pass
    assert messages > 100
    # Each press closes its chunk, so whole presses were read, in brick order.
    bricks = [s["brick"] for s in summaries]
    assert len(bricks) >= 2, summaries[:2]
    # One method, one force: bricks 0, 1, 2, ... each once, none missing.
    assert bricks == list(range(len(bricks)))
    assert os.path.getsize(partial) > 200_000
