"""A campaign with the evaluations on a Dask cluster (here a local one: worker processes
on this machine), checked against the same campaign run locally.

    python examples/distributed_campaign.py [--workers 2] [--evaluations 12] [--seed 1]

The optimiser runs in this process (ask/tell); each batch is split into chunks that the
workers evaluate (``client.map``), the scenario shipped as TOML text. The cluster must be
created under ``if __name__ == "__main__":`` since worker processes re-import this file.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

import wsm

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    from distributed import Client, LocalCluster

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--evaluations", type=int, default=12)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--chunk-size", type=int, default=None)
    args = ap.parse_args()

    scenario = wsm.Scenario.from_toml(ROOT / "assets" / "scenario_b.toml")
    scenario = scenario.with_population(heights=(1.60, 1.85, 2), bmis=(20.0, 28.0, 2))
    with LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        t0 = time.perf_counter()
        remote = wsm.distributed.run_campaign(scenario, client, "mtme", args.evaluations,
                                              args.seed, chunk_size=args.chunk_size,
                                              progress=True)
        t_remote = time.perf_counter() - t0
    t0 = time.perf_counter()
    local = wsm.run_campaign(scenario, "mtme", args.evaluations, args.seed, progress=False)
    t_local = time.perf_counter() - t0
    same = np.array_equal(remote.archive.genomes, local.archive.genomes, equal_nan=True) and \
        np.array_equal(remote.archive.f_suit, local.archive.f_suit, equal_nan=True)
    print(f"Dask: {t_remote:.1f} s, local: {t_local:.1f} s, identical archives: {same}")
    print(f"fail rate {100 * remote.fail_rate():.0f} %, statuses {remote.archive.status.tolist()}")


if __name__ == "__main__":
    main()
