"""``python -m wsm campaign``: ``wsm campaign`` with the evaluations on a Dask cluster.

    python -m wsm campaign SCENARIO [--scheduler ADDRESS | --local-cluster N]
        [--algorithm NAME] [--evaluations N] [--seed S] [--out DIR] [--set KEY=VALUE ...]
        [--chunk-size K] [--quiet]
    python -m wsm campaign --resume DIR [--scheduler ADDRESS | --local-cluster N]
        [--evaluations N]

It writes (or continues) the run directory of ``wsm campaign``: either command resumes
the other's. ``--scheduler`` connects to a running ``dask scheduler`` (``tcp://host:8786``
or a scheduler file path ending in ``.json``); ``--local-cluster N`` (the default, N =
the cores of this machine) starts N single-threaded worker processes here. Needs the
``dask[distributed]`` package (``pip install wsm[dask]``). Exit status: 0 done, 1 error,
3 the scheduler lost (resumable), 130 interrupted (resumable).
"""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import signal
import sys
from pathlib import Path
from typing import Any, Optional, Sequence, Tuple

#: Exit status when the cluster was lost (the run directory is resumable).
EXIT_CLUSTER_LOST = 3
#: Exit status when a signal stopped the campaign (128 + SIGINT, as `wsm campaign`).
EXIT_INTERRUPTED = 130


def _override(item: str) -> Tuple[str, str]:
    key, eq, value = item.partition("=")
    if not eq or not key.strip():
        raise argparse.ArgumentTypeError("expected KEY=VALUE, e.g. conveyor.depth=0.9")
    return key.strip(), value.strip()


def _at_least_one(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"`{text}` is not a whole number") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"{n}: must be at least 1")
    return n


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m wsm", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    c = sub.add_parser(
        "campaign",
        help="a campaign with its evaluations on a Dask cluster (the run directory of "
        "`wsm campaign`)",
    )
    c.add_argument("scenario", nargs="?", help="scenario TOML, or a built-in name")
    where = c.add_mutually_exclusive_group()
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="address of a running dask scheduler, or its scheduler file (.json)")
    where.add_argument("--local-cluster", metavar="N", type=_at_least_one,
                       help="start N single-threaded worker processes on this machine "
                       "(default: one per core)")
    c.add_argument("--algorithm", help="algorithm name (default: the scenario's)")
    c.add_argument("--evaluations", type=_at_least_one,
                   help="evaluation budget (with --resume: raise the budget to this)")
    c.add_argument("--seed", type=int, help="RNG seed (default: the scenario's)")
    c.add_argument("--out", metavar="DIR",
                   help="run directory (default: runs/<scenario stem>-<algorithm>-<seed>)")
    c.add_argument("--resume", metavar="DIR", help="continue the campaign of this run directory")
    c.add_argument("--set", dest="overrides", metavar="KEY=VALUE", action="append",
                   type=_override, default=[], help="override a scenario value (repeatable)")
    c.add_argument("--chunk-size", type=_at_least_one,
                   help="candidates per Dask task (default: 4 tasks per worker thread)")
    c.add_argument("--quiet", action="store_true", help="no progress line per batch")
    return p


def _client(args: argparse.Namespace) -> Tuple[Any, Optional[Any]]:
    """The Dask client of the arguments, and the local cluster it started (if any)."""
    try:
        distributed: Any = importlib.import_module("distributed")
    except ImportError:
        raise SystemExit(
            "error: python -m wsm campaign needs Dask: pip install 'wsm[dask]' "
            "(or dask[distributed])"
        ) from None
    if args.scheduler:
        if args.scheduler.endswith(".json"):
            return distributed.Client(scheduler_file=args.scheduler), None
        return distributed.Client(args.scheduler), None
    n = args.local_cluster or os.cpu_count() or 1
    # Ctrl-C in a terminal reaches the whole process group: the worker processes are
    # started with SIGINT ignored (inherited), so that it stops the driver after its
    # batch instead of killing the workers in the middle of it.
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        cluster = distributed.LocalCluster(
            n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
            silence_logs=logging.ERROR,
        )
    finally:
        signal.signal(signal.SIGINT, previous)
    return distributed.Client(cluster), cluster


def _default_dir(scenario: Any, path: str, algorithm: Optional[str], seed: Optional[int]) -> str:
    campaign = scenario.to_dict().get("campaign", {})
    name = algorithm or campaign.get("algorithm", "mt-cma-me")
    s = campaign.get("seed", 1) if seed is None else seed
    return str(Path("runs") / f"{Path(path).stem}-{name}-{s}")


def _summary(campaign: Any, out: str) -> None:
    a = campaign.archive
    status = list(a.status)
    counts = {k: status.count(k) for k in ("suitable", "inaccurate", "terminated",
                                           "not_evaluated")}
    wall = campaign.wall_time or 0.0
    print(
        f"{campaign.algorithm}: {campaign.evaluations} evaluations in {wall:.1f} s, "
        + ", ".join(f"{v} {k.replace('_', ' ')}" for k, v in counts.items())
    )
    print(f"run directory {out}")


def campaign(args: argparse.Namespace) -> int:
    """Runs ``python -m wsm campaign``."""
    import wsm

    if args.resume:
        given = [n for n in ("scenario", "algorithm", "seed", "out") if getattr(args, n)]
        if given or args.overrides:
            raise SystemExit(
                f"error: --resume takes no {', '.join(given or ['--set'])}: the run "
                "directory holds them"
            )
        scenario, out = None, args.resume
    else:
        if not args.scenario:
            raise SystemExit("error: a scenario file is needed (or --resume DIR)")
        try:
            scenario = wsm.Scenario.from_toml(args.scenario, args.overrides or None)
        except ValueError as e:
            raise SystemExit(f"error: {e}") from None
        out = args.out or _default_dir(scenario, args.scenario, args.algorithm, args.seed)
    client, cluster = _client(args)
    try:
        c = wsm.distributed.run_campaign(
            scenario, client, algorithm=args.algorithm, evaluations=args.evaluations,
            seed=args.seed, chunk_size=args.chunk_size, progress=not args.quiet,
            out_dir=None if args.resume else out, resume=args.resume,
        )
    except wsm.distributed.ClusterLost as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_CLUSTER_LOST
    except KeyboardInterrupt as e:
        print(f"{e}" if str(e) else "interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except (ValueError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    _summary(c, out)
    return 0


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = _parser().parse_args(argv)
    commands = {"campaign": campaign}
    return commands[args.command](args)


if __name__ == "__main__":
    sys.exit(main())
