"""Campaigns on a Dask cluster.

The optimiser runs on the driver (ask/tell, :mod:`wsm.optimizers`); each batch is split
into chunks evaluated on the workers with ``client.map`` of :func:`evaluate_chunk`, the
scenario shipped as its TOML text. Evaluations are pure functions of (scenario, genome,
morphology) and results are told in batch order, so a distributed campaign gives exactly
the archive of :func:`wsm.run_campaign` with the same seed, whatever the cluster.

Dask is not imported by this module: pass any ``distributed.Client``. With a
``LocalCluster(processes=True)`` in a script, create the cluster under
``if __name__ == "__main__":`` (worker processes are spawned and re-import the script).
"""

from __future__ import annotations

import functools
import math
import sys
from typing import Any, List, Optional

from . import _native
from ._campaign import Algorithm
from ._evaluate import evaluate_batch
from ._util import ScenarioLike, optional_threads
from .optimizers import Optimizer

__all__ = ["run_campaign", "evaluate_chunk"]


@functools.lru_cache(maxsize=8)
def _scenario(text: str) -> _native.Scenario:
    """The scenario of ``text``, parsed once per worker process."""
    return _native.Scenario.from_toml_str(text, "<distributed>")


def evaluate_chunk(
    scenario_toml: str, genomes: Any, tasks: Any, threads: Optional[int] = 1
) -> _native.BatchResult:
    """Evaluates a chunk of candidates on a worker: ``genomes`` (n, 10) on morphologies
    ``tasks`` (n,) of the scenario given as TOML text, on ``threads`` threads (default 1:
    one Dask worker thread, one evaluation thread). See :func:`wsm.evaluate_batch`."""
    return evaluate_batch(_scenario(scenario_toml), genomes, tasks, threads=threads)


def _worker_threads(client: Any) -> int:
    """Total number of worker threads of the cluster (at least 1)."""
    try:
        return max(1, int(sum(client.nthreads().values())))
    except Exception:  # noqa: BLE001 - any client-like object without nthreads()
        return 1


def run_campaign(
    scenario: ScenarioLike,
    client: Any,
    algorithm: Optional[Algorithm] = None,
    evaluations: Optional[int] = None,
    seed: Optional[int] = None,
    chunk_size: Optional[int] = None,
    threads_per_chunk: Optional[int] = 1,
    progress: bool = False,
) -> _native.Campaign:
    """Runs a campaign with the evaluations on a Dask cluster.

    ``client`` is a ``distributed.Client``; ``algorithm``, ``evaluations`` and ``seed``
    as in :func:`wsm.run_campaign` (``None``: the scenario's ``[campaign]`` defaults).
    Each batch is split into chunks of ``chunk_size`` candidates (default: the batch
    spread evenly over the cluster's worker threads), each evaluated on
    ``threads_per_chunk`` threads of its worker (None: all its cores). ``progress``
    prints one line per batch on stderr. Returns the :class:`~wsm.Campaign`, identical to
    a local run with the same seed.
    """
    s = _native.as_scenario(scenario)
    opt = Optimizer(s, algorithm, seed, evaluations)
    text = s.to_toml()
    threads = optional_threads(threads_per_chunk)
    if chunk_size is not None and (
        isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1
    ):
        raise ValueError(f"chunk_size must be a positive integer or None, got {chunk_size!r}")
    while True:
        genomes, tasks = opt.ask()
        n = len(tasks)
        if n == 0:
            break
        size = chunk_size or math.ceil(n / _worker_threads(client))
        starts = list(range(0, n, size))
        futures = client.map(
            evaluate_chunk,
            [text] * len(starts),
            [genomes[i : i + size] for i in starts],
            [tasks[i : i + size] for i in starts],
            [threads] * len(starts),
            pure=False,
        )
        parts: List[_native.BatchResult] = client.gather(futures)
        report = opt.tell(_native.BatchResult.concatenate(parts))
        if progress:
            print(
                f"{opt.evaluations}/{opt.budget} evaluations, {report.improvements} "
                f"improvements, fail rate {100 * opt.log['fail_rate'][-1]:.0f} %",
                file=sys.stderr,
            )
    return opt.campaign()
