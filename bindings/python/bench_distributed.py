"""Dask speed-up from 1 to 2 worker processes by chunk size (docs/BENCHMARKS.md, "Campaigns at
scale"). Run: python bindings/python/bench_distributed.py 8 32 64 (after installing the wheel,
with dask and distributed); `... bench_distributed.py calibrate` times a plant fit on 1 and 2
workers instead. Not a test."""

import os
import sys
import time

os.environ["RAYON_NUM_THREADS"] = "1"  # one thread per worker process, set before trowel loads

import trowel  # noqa: E402
import trowel.distributed as td  # noqa: E402

ARGS = dict(methods=["feedback", "adaptive"], forces=[7.0, 8.0], runs=256, config="realistic", plant="axis")


def best_of_two(workers: int, chunk: int, expected) -> float:
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=workers, processes=True, threads_per_worker=1, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            best = float("inf")
            for _ in range(2):
                start = time.perf_counter()
                result = td.campaign(**ARGS, client=client, chunk_bricks=chunk)
                best = min(best, time.perf_counter() - start)
                assert result["cells"] == expected, "a distributed run differs from the local one"
            return best


FIT = dict(targets=os.path.join(os.path.dirname(__file__), "..", "..", "scenarios", "targets", "paper_open_loop.toml"),
           fit=["thickness.mean_mm", "thickness.std_mm", "mortar.mismatch"], runs=20, config="realistic", plant="arm")


def calibrate_on(workers: int, expected) -> float:
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=workers, processes=True, threads_per_worker=1, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            start = time.perf_counter()
            report = trowel.calibrate(**FIT, client=client)
            took = time.perf_counter() - start
            assert report == expected, "a fit on the cluster differs from the local one"
            return took


if __name__ == "__main__" and sys.argv[1:] == ["calibrate"]:
    start = time.perf_counter()
    local = trowel.calibrate(**FIT)
    here = time.perf_counter() - start
    one, two = calibrate_on(1, local), calibrate_on(2, local)
    print(f"calibrate ({local['evaluations']} evaluations): local, one thread {here:.2f} s; 1 worker {one:.2f} s, "
          f"2 workers {two:.2f} s, speedup {one / two:.2f}x", flush=True)
elif __name__ == "__main__":
    local = trowel.campaign(**ARGS)["cells"]
    for chunk in [int(a) for a in sys.argv[1:]] or [8, 32, 64]:
        one, two = best_of_two(1, chunk, local), best_of_two(2, chunk, local)
        print(f"{chunk} bricks per chunk: 1 worker {one:.2f} s, 2 workers {two:.2f} s, speedup {one / two:.2f}x",
              flush=True)
