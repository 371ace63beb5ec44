"""Campaigns on a Dask cluster (issue 12): the same arguments and the same result as
:func:`trowel.campaign`, bit for bit, whatever the number of workers and chunks.

The brick range is split into chunks; each chunk is one GIL-released Rust call on a worker
(:func:`trowel._trowel.campaign_chunk`), which returns its presses. The driver folds every press
into the cells' online statistics in brick order (:func:`trowel._trowel.campaign_result`), the
same fold a local campaign runs, so the reduction order is fixed and independent of how the
bricks were chunked or scheduled.

:func:`calibrate` sends each step's candidate points of a plant fit to the workers, one task per
point (:func:`trowel._trowel.calibrate_point`): every point's campaign uses the fit's one seed, so
the fit is the local one bit for bit.

Without ``client=``, a :class:`distributed.LocalCluster` of worker processes on this machine is
started for the call and closed after it. For several machines, start ``dask scheduler`` on one
and ``dask worker tcp://SCHEDULER:8786`` on each (every worker needs ``trowel`` installed), then
pass ``client=distributed.Client("tcp://SCHEDULER:8786")``.
"""

from __future__ import annotations

import contextlib
from typing import Any, Dict, Iterator, List, Optional, Sequence, Tuple, Union

from . import MAIN_JOB, PAPER, _trowel
from .types import CampaignResult, FitReport, Method, TargetCell

#: Chunks per worker thread when ``chunk_bricks`` is not given: enough that uneven chunks (a
#: brick out of reach presses longer) still balance, few enough that the scheduler's 1-3 ms per
#: chunk stays far below a chunk's work (docs/BENCHMARKS.md).
CHUNKS_PER_THREAD = 4


def _chunks(runs: int, chunk_bricks: int) -> List[range]:
    if chunk_bricks < 1:
        raise ValueError(f"chunk_bricks must be at least 1, got {chunk_bricks}")
    return [range(lo, min(lo + chunk_bricks, runs)) for lo in range(0, runs, chunk_bricks)]


def _chunk_bricks(client, runs: int, chunk_bricks: Optional[int]) -> int:
    if chunk_bricks is not None:
        return int(chunk_bricks)
    threads = max(1, sum(client.nthreads().values()))
    return max(1, -(-runs // (CHUNKS_PER_THREAD * threads)))


def _run_chunk(methods: List[str], forces: List[float], first: int, count: int,
               config: Optional[str], scenario: Dict[str, Any]) -> List[dict]:
    # Imported on the worker: the function is shipped by reference, the module is installed.
    from trowel import _trowel as native

    return native.campaign_chunk(methods, forces, first, count, config, **scenario)


@contextlib.contextmanager
def _client(client) -> Iterator[Any]:
    if client is not None:
        yield client
        return
    from distributed import Client, LocalCluster

    with LocalCluster(processes=True, threads_per_worker=1, dashboard_address=None) as cluster:
        with Client(cluster) as local:
            yield local


def _submit(client, methods: List[str], forces: List[float], runs: int, chunk_bricks: Optional[int],
            config: Optional[str], scenario: Dict[str, Any]):
    size = _chunk_bricks(client, runs, chunk_bricks)
    return [client.submit(_run_chunk, methods, forces, r.start, len(r), config, scenario, pure=False)
            for r in _chunks(runs, size)]


def _assemble(methods: List[str], forces: List[float], chunks: List[List[dict]],
              config: Optional[str]) -> CampaignResult:
    # Chunks arrive in brick order, each in (brick, method, force) order: the local fold's order,
    # which Rust folds and reorders exactly as a local campaign does.
    result = _trowel.campaign_result(methods, forces, [p for chunk in chunks for p in chunk])
    return {"scenario": config or "default", **result}


def campaign(methods: Sequence[Method] = tuple(MAIN_JOB["methods"]),
             forces: Sequence[float] = tuple(MAIN_JOB["forces_n"]), runs: int = MAIN_JOB["runs"],
             client=None, chunk_bricks: Optional[int] = None,
             config: Optional[str] = MAIN_JOB["scenario"], oracle_reach: bool = False,
             **scenario) -> CampaignResult:
    """:func:`trowel.campaign` on a Dask cluster: the same arguments (plus ``client`` and
    ``chunk_bricks``, by default about four chunks per worker thread) and the same result, bit
    for bit, for any number of workers and chunks."""
    methods_, forces_ = list(methods), [float(f) for f in forces]
    scenario = {**scenario, "oracle_reach": bool(oracle_reach)}
    _trowel.campaign_chunk(methods_, forces_, 0, 0, config, **scenario)  # validates here, not on a worker
    with _client(client) as c:
        futures = _submit(c, methods_, forces_, int(runs), chunk_bricks, config, scenario)
        return _assemble(methods_, forces_, c.gather(futures), config)


def sweep(grid: Sequence[Dict[str, Any]], methods: Sequence[Method] = tuple(MAIN_JOB["methods"]),
          forces: Sequence[float] = (PAPER["f_d"],), runs: int = MAIN_JOB["runs"], client=None,
          chunk_bricks: Optional[int] = None, config: Optional[str] = MAIN_JOB["scenario"],
          **scenario) -> List[CampaignResult]:
    """One campaign per point of ``grid`` (each a dict of scenario keys over ``scenario``, for
    example ``{"mortar_mismatch": 0.2, "thickness_mean_mm": 2.8}``), every chunk of every point
    submitted at once; returns the results in grid order, each equal to :func:`campaign`'s."""
    methods_, forces_ = list(methods), [float(f) for f in forces]
    points = [{**scenario, **point} for point in grid]
    for point in points:
        _trowel.campaign_chunk(methods_, forces_, 0, 0, config, **point)
    with _client(client) as c:
        pending = [_submit(c, methods_, forces_, int(runs), chunk_bricks, config, point) for point in points]
        return [_assemble(methods_, forces_, c.gather(futures), config) for futures in pending]


def _calibrate_point(cells: List[dict], keys: List[str], point: List[float], runs: int,
                     config: Optional[str], scenario: Dict[str, Any]) -> Optional[List[Tuple[float, float]]]:
    from trowel import _trowel as native

    return native.calibrate_point(cells, keys, point, runs, config, **scenario)


def calibrate(targets: Union[str, Sequence[TargetCell]], fit: Sequence[str], config: Optional[str] = None,
              runs: int = 40, max_iterations: int = 20, out: Optional[str] = None, client=None,
              **scenario) -> FitReport:
    """:func:`trowel.calibrate` with each Levenberg-Marquardt step's candidate points (the
    Jacobian's columns together) evaluated on a Dask cluster, one task per point: the same
    arguments and the same fit, bit for bit."""
    keys = list(fit)

    def evaluate_batch(cells: List[dict], points: List[List[float]]):
        futures = [c.submit(_calibrate_point, cells, keys, p, int(runs), config, scenario, pure=False)
                   for p in points]
        return c.gather(futures)

    with _client(client) as c:
        return _trowel.calibrate(targets, keys, config, runs, max_iterations, out, evaluate_batch, **scenario)
