"""Campaigns on a Dask cluster.

The optimiser runs on the driver (this process); each batch is split into chunks
evaluated on the workers with ``client.map`` of :func:`evaluate_chunk`, the scenario
shipped as its TOML text. Evaluations are pure functions of (scenario, genome,
morphology) and results are told in batch order, so a distributed campaign gives exactly
the archive of ``wsm campaign`` (and :func:`wsm.run_campaign`) with the same seed,
whatever the cluster, its size, or the workers lost on the way.

With ``out_dir`` (or ``resume``) the campaign writes the run directory of ``wsm
campaign`` — ``resolved_scenario.toml``, ``evaluations.csv``, the archive, map and report
after every batch, ``checkpoint.json``, the final recordings and report — through the
same driver (:class:`RunDriver`), so that ``wsm campaign --resume DIR`` continues a
directory of this module and :func:`run_campaign` ``(resume=DIR)`` one of ``wsm
campaign``.

Faults:

* a worker lost in the middle of a batch: the scheduler runs its chunks again on the
  other workers (a chunk is given up, as an evaluation error, once it has been on
  ``distributed.scheduler.allowed-failures`` + 1 workers that died: 3 + 1 by default);
  the archive is the same;
* an exception raised by a chunk on a worker: the chunk's evaluations are recorded as
  failed evaluations (``error`` set, the worst cost), as an evaluation that fails locally
  is — not a lost batch;
* the scheduler lost or unreachable while a batch is out: the batch is dropped, the
  campaign stops with the checkpoint of the batches told, and :class:`ClusterLost` says
  how to resume (the batch is asked again, identically).

Ctrl-C or SIGTERM on the driver stops the campaign after the batch in progress, with its
checkpoint (a second one stops at once, keeping the last checkpoint).

Dask is not imported by this module at import time: pass any ``distributed.Client``.
With a ``LocalCluster(processes=True)`` in a script, create the cluster under
``if __name__ == "__main__":`` (worker processes are spawned and re-import the script).
"""

from __future__ import annotations

import functools
import importlib
import math
import signal
import sys
import threading
import time
from typing import Any, Callable, Dict, Iterator, List, Optional, Tuple

import numpy as np

from . import _native
from ._campaign import Algorithm
from ._evaluate import evaluate_batch
from ._util import PathLike, ScenarioLike, fspath, optional_threads
from .optimizers import Optimizer

__all__ = ["ClusterLost", "RunDriver", "chunk_sizes", "evaluate_chunk", "run_campaign"]

#: The campaign of a run directory, asked and told one batch at a time (the driver of
#: ``wsm campaign``; see ``help(wsm.distributed.RunDriver)``).
RunDriver = _native.RunDriver

#: A chunk evaluator: ``(scenario_toml, genomes, tasks, threads) -> BatchResult``.
ChunkFunction = Callable[[str, Any, Any, Optional[int]], _native.BatchResult]

#: Chunks per worker thread and batch: small enough that the evaluations of different
#: lengths (an early termination is 10 times shorter than a completed activity) even out
#: over the threads, and that a lost worker costs little; each chunk costs the scheduler
#: about a millisecond, nothing next to seconds of evaluation.
CHUNKS_PER_THREAD = 4


class ClusterLost(RuntimeError):
    """The Dask scheduler was lost (or its workers all gone) during a batch: the campaign
    stopped with the checkpoint of the batches told; ``.out_dir`` resumes it."""

    def __init__(self, message: str, out_dir: Optional[str] = None) -> None:
        super().__init__(message)
        self.out_dir = out_dir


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


def chunk_sizes(n: int, threads: int, chunk_size: Optional[int] = None) -> List[int]:
    """The chunks of a batch of ``n`` candidates on ``threads`` worker threads: of
    ``chunk_size`` each, or by default ``CHUNKS_PER_THREAD`` chunks per thread (at least
    one candidate each), the last one shorter."""
    size = chunk_size or max(1, math.ceil(n / (CHUNKS_PER_THREAD * max(1, threads))))
    return [min(size, n - i) for i in range(0, n, size)]


def _failed_chunk(genomes: Any, tasks: Any, message: str) -> _native.BatchResult:
    """The results of a chunk whose evaluation raised: every candidate a failed
    evaluation (worst cost, infeasible, ``error`` = ``message``), as a local evaluation
    that fails."""
    n = len(tasks)
    return _native.BatchResult(
        genomes, tasks, np.full(n, np.inf), np.zeros(n, dtype=bool), error=[message] * n
    )


def _is_cluster_failure(exc: BaseException) -> bool:
    """Whether ``exc`` (raised by a future) is the cluster's, not the evaluation's: a
    cancelled future (the scheduler restarted or lost), a closed connection, a timeout."""
    import asyncio

    names = {c.__name__ for c in type(exc).__mro__}
    return bool(
        names & {"CancelledError", "FutureCancelledError", "CommClosedError", "TimeoutError"}
        or isinstance(exc, (asyncio.CancelledError, ConnectionError))
    )


def _evaluate_on_cluster(
    client: Any,
    text: str,
    genomes: Any,
    tasks: Any,
    chunk_size: Optional[int],
    threads: Optional[int],
    evaluate: ChunkFunction,
) -> List[_native.BatchResult]:
    """One batch on the cluster: its chunks' results in batch order. A chunk that
    raised, or was given up after killing workers, is a chunk of failed evaluations; a
    failure of the cluster itself raises :class:`ClusterLost` (without ``out_dir``)."""
    # The client given is Dask's: so is its package (untyped: Any).
    wait: Any = importlib.import_module("distributed").wait

    sizes = chunk_sizes(len(tasks), _worker_threads(client), chunk_size)
    starts = np.cumsum([0] + sizes[:-1]).tolist()
    gs = [genomes[s : s + k] for s, k in zip(starts, sizes)]
    ts = [tasks[s : s + k] for s, k in zip(starts, sizes)]
    try:
        futures = client.map(
            evaluate, [text] * len(gs), gs, ts, [threads] * len(gs), pure=False
        )
        wait(futures)
    except Exception as e:  # noqa: BLE001 - the scheduler is gone: the batch is lost
        raise ClusterLost(f"the Dask scheduler is unreachable ({type(e).__name__}: {e})") from e
    parts: List[_native.BatchResult] = []
    for f, g, t in zip(futures, gs, ts):
        if f.status == "finished":
            try:
                parts.append(f.result())
                continue
            except Exception as e:  # noqa: BLE001
                raise ClusterLost(
                    f"a result could not be fetched ({type(e).__name__}: {e})"
                ) from e
        exc = f.exception() if f.status == "error" else None
        if exc is None or _is_cluster_failure(exc):
            raise ClusterLost(
                f"a chunk of the batch was {f.status}"
                + ("" if exc is None else f" ({type(exc).__name__}: {exc})")
                + ": the scheduler was restarted or lost"
            )
        if type(exc).__name__ == "KilledWorker":
            message = f"worker error: the chunk was given up after killing workers ({exc})"
        else:
            message = f"worker error: {type(exc).__name__}: {exc}"
        parts.append(_failed_chunk(g, t, message))
    return parts


class _StopOnSignal:
    """While active (in the main thread only), the first Ctrl-C / SIGTERM asks ``stop``
    to stop after the batch in progress; a second one raises :class:`KeyboardInterrupt`
    at once (the last checkpoint is kept)."""

    SIGNALS = tuple(s for s in (signal.SIGINT, getattr(signal, "SIGTERM", None)) if s)

    def __init__(self, stop: Callable[[], None]) -> None:
        self.stop = stop
        self.fired = False
        self.previous: Dict[int, Any] = {}

    def _handle(self, signum: int, frame: Any) -> None:  # noqa: ARG002
        if self.fired:
            raise KeyboardInterrupt("second interrupt: stopped at once")
        self.fired = True
        self.stop()
        print(
            "\ninterrupt: finishing the batch in progress, then writing the checkpoint "
            "(interrupt again to stop at once, keeping the last checkpoint)",
            file=sys.stderr,
        )

    def __enter__(self) -> "_StopOnSignal":
        if threading.current_thread() is threading.main_thread():
            for s in self.SIGNALS:
                self.previous[s] = signal.signal(s, self._handle)
        return self

    def __exit__(self, *exc: Any) -> None:
        for s, h in self.previous.items():
            signal.signal(s, h)


def _batches(
    driver: Any,
    client: Any,
    text: str,
    chunk_size: Optional[int],
    threads: Optional[int],
    evaluate: ChunkFunction,
) -> Iterator[Tuple[float, float]]:
    """Asks, evaluates on the cluster and tells until the driver has nothing left to ask;
    yields, per batch, the driver's own time (ask + tell) and the cluster's [s]."""
    while True:
        t0 = time.perf_counter()
        genomes, tasks = driver.ask()
        if len(tasks) == 0:
            return
        t1 = time.perf_counter()
        parts = _evaluate_on_cluster(client, text, genomes, tasks, chunk_size, threads, evaluate)
        t2 = time.perf_counter()
        driver.tell(parts)
        yield (t1 - t0) + (time.perf_counter() - t2), t2 - t1


def run_campaign(
    scenario: Optional[ScenarioLike],
    client: Any,
    algorithm: Optional[Algorithm] = None,
    evaluations: Optional[int] = None,
    seed: Optional[int] = None,
    chunk_size: Optional[int] = None,
    threads_per_chunk: Optional[int] = 1,
    progress: bool = False,
    out_dir: Optional[PathLike] = None,
    resume: Optional[PathLike] = None,
    evaluate: Optional[ChunkFunction] = None,
) -> _native.Campaign:
    """Runs a campaign with the evaluations on a Dask cluster.

    ``client`` is a ``distributed.Client``; ``algorithm``, ``evaluations`` and ``seed``
    as in :func:`wsm.run_campaign` (``None``: the scenario's ``[campaign]`` defaults).
    Each batch is split into chunks of ``chunk_size`` candidates (default:
    ``CHUNKS_PER_THREAD`` chunks per worker thread), each evaluated on
    ``threads_per_chunk`` threads of its worker (None: all its cores). ``progress``
    prints one line per batch on stderr. ``evaluate``: the function the workers run on
    each chunk (default :func:`evaluate_chunk`; it must be importable on the workers).

    ``out_dir``: the campaign writes that run directory exactly as ``wsm campaign
    SCENARIO --out out_dir`` (an algorithm name with its default settings);
    ``resume``: continues the campaign of that run directory (written by either) from
    its checkpoint — ``scenario``, ``algorithm`` and ``seed`` are then ``None``, and
    ``evaluations`` raises the budget. Ctrl-C / SIGTERM stop it after the batch in
    progress with its checkpoint and raise :class:`KeyboardInterrupt`; a lost scheduler
    raises :class:`ClusterLost` after the checkpoint. Without either, nothing is
    written. Returns the :class:`~wsm.Campaign`, identical to a local run with the same
    seed.
    """
    threads = optional_threads(threads_per_chunk)
    if chunk_size is not None and (
        isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1
    ):
        raise ValueError(f"chunk_size must be a positive integer or None, got {chunk_size!r}")
    fn: ChunkFunction = evaluate or evaluate_chunk
    if out_dir is not None or resume is not None:
        return _run_in_directory(
            scenario, client, algorithm, evaluations, seed, chunk_size, threads, progress,
            out_dir, resume, fn,
        )
    if scenario is None:
        raise ValueError("a scenario is needed (or resume=DIR)")
    s = _native.as_scenario(scenario)
    opt = Optimizer(s, algorithm, seed, evaluations)
    text = s.to_toml()
    while True:
        genomes, tasks = opt.ask()
        if len(tasks) == 0:
            break
        parts = _evaluate_on_cluster(client, text, genomes, tasks, chunk_size, threads, fn)
        report = opt.tell(_native.BatchResult.concatenate(parts))
        if progress:
            print(
                f"{opt.evaluations}/{opt.budget} evaluations, {report.improvements} "
                f"improvements, fail rate {100 * opt.log['fail_rate'][-1]:.0f} %",
                file=sys.stderr,
            )
    return opt.campaign()


def _run_in_directory(
    scenario: Optional[ScenarioLike],
    client: Any,
    algorithm: Optional[Algorithm],
    evaluations: Optional[int],
    seed: Optional[int],
    chunk_size: Optional[int],
    threads: Optional[int],
    progress: bool,
    out_dir: Optional[PathLike],
    resume: Optional[PathLike],
    evaluate: ChunkFunction,
) -> _native.Campaign:
    """:func:`run_campaign` with a run directory (new or resumed)."""
    if resume is not None:
        if out_dir is not None or scenario is not None or algorithm is not None or seed is not None:
            raise ValueError("resume=DIR takes no scenario, out_dir, algorithm or seed")
        dir_ = fspath(resume, "resume")
        driver = RunDriver.resume(dir_, evaluations, bool(progress))
    else:
        if scenario is None:
            raise ValueError("a scenario is needed (or resume=DIR)")
        dir_ = fspath(out_dir, "out_dir")
        driver = RunDriver.create(
            _native.as_scenario(scenario), dir_, algorithm, evaluations, seed, bool(progress)
        )
    text = driver.scenario_toml
    lost: Optional[ClusterLost] = None
    with _StopOnSignal(driver.request_stop):
        try:
            for _ in _batches(driver, client, text, chunk_size, threads, evaluate):
                pass
        except ClusterLost as e:
            driver.request_stop()
            lost = e
        except BaseException:
            # A second signal, an error: the checkpoint of the batches told, no final
            # outputs, the lock released.
            driver.request_stop()
            driver.finish()
            raise
    campaign, interruption, problems = driver.finish()
    if lost is not None:
        raise ClusterLost(
            f"{lost}; the batch in progress is dropped. {interruption or ''} "
            f"(with --scheduler ADDRESS, or run_campaign(None, client, resume={dir_!r}))",
            dir_,
        ) from lost
    if interruption is not None:
        raise KeyboardInterrupt(interruption)
    if problems:
        raise OSError("; ".join(problems))
    return campaign
