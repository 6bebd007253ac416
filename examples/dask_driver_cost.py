"""The Dask driver's own cost per batch (docs/experiments/2026-12-22-dask-driver.md).

Drives a campaign of scenario B (10 x 10 grid, batches of 100) through
``wsm.distributed.RunDriver`` with synthetic results (a cost computed from the genome, no
simulation), so that what is timed is the driver alone: ``ask``, ``tell`` (archive
update, ``evaluations.csv``, live archive/map/report, checkpoint), the pickling of a
batch's chunks and results, and Dask's round trip for the chunks of one batch (a
no-op task per chunk on a LocalCluster of 2 worker processes). Then one real evaluation of
scenario B for the comparison. Prints medians.

    python examples/dask_driver_cost.py [--batches 10] [--no-dask] [--no-eval]
"""

from __future__ import annotations

import argparse
import logging
import pickle
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any, Dict, List

import numpy as np

import wsm
from wsm.distributed import chunk_sizes


def synthetic(genomes: np.ndarray, tasks: np.ndarray) -> wsm.BatchResult:
    """Deterministic results shaped like real ones: a cost, C_perf for some, metadata."""
    n = len(tasks)
    f = 100.0 * ((genomes - 0.3) ** 2).sum(axis=1) + tasks
    feasible = f < 60.0
    return wsm.BatchResult(
        genomes, tasks, f, feasible, f_perf=f / 2, f_ergo=np.full(n, 0.4),
        eps_p=np.full(n, 0.01), eps_r=np.full(n, 3.0), simulated=np.full(n, 10.0),
    )


def drive(scenario: Any, out: Path, batches: int) -> Dict[str, List[float]]:
    d = wsm.distributed.RunDriver.create(scenario, out, evaluations=100 * batches, seed=1,
                                         progress=False)
    times: Dict[str, List[float]] = {"ask": [], "tell": []}
    while True:
        t0 = time.perf_counter()
        g, t = d.ask()
        t1 = time.perf_counter()
        if len(t) == 0:
            break
        results = synthetic(g, t)
        t2 = time.perf_counter()
        d.tell([results])
        t3 = time.perf_counter()
        times["ask"].append(t1 - t0)
        times["tell"].append(t3 - t2)
    d.request_stop()  # no final outputs (the recordings replay real evaluations)
    d.finish()
    return times


def noop(text: str, genomes: Any, tasks: Any, threads: Any) -> int:
    return len(tasks)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--batches", type=int, default=10)
    ap.add_argument("--no-dask", action="store_true")
    ap.add_argument("--no-eval", action="store_true")
    args = ap.parse_args()
    b = wsm.Scenario.from_toml("scenario_b")
    d = b.to_dict()
    d["campaign"]["record"] = []
    d["campaign"]["motions"] = False  # the final replay would simulate the synthetic elites
    with_cp = wsm.Scenario.from_dict(d)
    d["campaign"]["checkpoint_every"] = 10**8
    without_cp = wsm.Scenario.from_dict(d)
    med = statistics.median
    with tempfile.TemporaryDirectory() as tmp:
        for name, s in (("checkpoint every batch", with_cp), ("no checkpoint", without_cp)):
            t = drive(s, Path(tmp) / name.replace(" ", "_"), args.batches)
            print(f"{name}: ask {1e3 * med(t['ask']):.1f} ms, tell {1e3 * med(t['tell']):.1f} "
                  f"ms (median of {len(t['tell'])} batches of 100; first tell "
                  f"{1e3 * t['tell'][0]:.1f} ms)")
        cp = next(Path(tmp).glob("checkpoint_every_batch/checkpoint.json"))
        print(f"checkpoint.json: {cp.stat().st_size / 1e3:.0f} kB")
    # Serialisation of one batch: the chunks sent (scenario text, genomes, tasks) and
    # the results received, for 64 and 512 worker threads.
    text = with_cp.to_toml()
    opt = wsm.optimizers.MtCmaMe(with_cp, seed=1, budget=1000)
    g, t = opt.ask()
    opt.tell(synthetic(g, t))
    g, t = opt.ask()
    r = synthetic(g, t)
    for threads in (2, 64, 512):
        sizes = chunk_sizes(len(t), threads)
        starts = np.cumsum([0] + sizes[:-1])
        chunks = [(text, g[s:s + k], t[s:s + k], 1) for s, k in zip(starts, sizes)]
        reps = []
        for _ in range(5):
            t0 = time.perf_counter()
            blobs = [pickle.dumps(c) for c in chunks]
            back = pickle.loads(pickle.dumps(r))
            reps.append(time.perf_counter() - t0)
        size = sum(len(x) for x in blobs)
        print(f"{threads} threads: {len(chunks)} chunks, {size / 1e3:.0f} kB sent; pickling "
              f"chunks + results {1e3 * med(reps):.2f} ms ({len(back)} results)")
    if not args.no_dask:
        import distributed

        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                           dashboard_address=None, silence_logs=logging.ERROR)
        client = distributed.Client(cluster)
        for n_chunks in (4, 8, 100):
            sizes = chunk_sizes(len(t), 1, max(1, len(t) // n_chunks))
            starts = np.cumsum([0] + sizes[:-1])
            reps = []
            for _ in range(7):
                t0 = time.perf_counter()
                fs = client.map(noop, [text] * len(sizes), [g[s:s + k] for s, k in
                                                              zip(starts, sizes)],
                                [t[s:s + k] for s, k in zip(starts, sizes)],
                                [1] * len(sizes), pure=False)
                client.gather(fs)
                reps.append(time.perf_counter() - t0)
            print(f"Dask round trip of {len(sizes)} no-op chunks: {1e3 * med(reps):.1f} ms")
        client.close()
        cluster.close()
    if not args.no_eval:
        t0 = time.perf_counter()
        e = wsm.evaluate_batch(b, g[:2], t[:2], threads=1)
        wall = time.perf_counter() - t0
        sim = float(np.sum(e.simulated))
        print(f"scenario B on one thread: {wall:.2f} s for {sim:.2f} s of simulated activity "
              f"(2 evaluations), {10 * wall / max(sim, 1e-9):.2f} s per 10 s evaluation")


if __name__ == "__main__":
    main()
