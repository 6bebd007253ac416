"""Campaigns: a population-wide optimisation of the activity (:func:`run_campaign`); the
:class:`~wsm.Campaign` and :class:`~wsm.Archive` it returns are the extension's."""

from __future__ import annotations

from typing import Any, Mapping, Optional, Union

from . import _native
from ._util import PathLike, ScenarioLike, fspath, optional_threads

__all__ = ["run_campaign", "Algorithm"]

#: An algorithm: a name of :data:`wsm.ALGORITHMS` or a dict of settings with an
#: ``"algorithm"`` key, e.g. ``{"algorithm": "mtme", "batch_size": 20}`` (see crates/mtme
#: for the settings of each algorithm).
Algorithm = Union[str, Mapping[str, Any]]


def run_campaign(
    scenario: ScenarioLike,
    algorithm: Optional[Algorithm] = None,
    evaluations: Optional[int] = None,
    seed: Optional[int] = None,
    out_dir: Optional[PathLike] = None,
    threads: Optional[int] = None,
    progress: bool = True,
) -> _native.Campaign:
    """Runs a campaign: ``evaluations`` evaluations of ``algorithm`` (a name of
    :data:`wsm.ALGORITHMS` or a dict of settings) over the scenario's population grid
    with RNG ``seed``; ``None`` takes the scenario's ``[campaign]`` default. The
    scenario's seed behaviours (``[[search.seeds]]``) are evaluated first, as in ``wsm
    campaign``. Batches are evaluated in parallel on ``threads`` threads (None: all
    cores) with the GIL released; the result depends on the seed only.

    With ``out_dir``, exactly ``wsm campaign SCENARIO --out out_dir``: the run directory
    with ``resolved_scenario.toml``, ``checkpoint.json`` (resumable with
    ``wsm campaign --resume``), ``evaluations.csv``, archive, log, figures and the MCAP
    recordings of ``campaign.record`` (an existing campaign there is an error); Ctrl-C
    stops it after the current batch with its checkpoint written and raises
    :class:`KeyboardInterrupt` (``wsm campaign --resume out_dir`` continues it). Without,
    nothing is written, and Ctrl-C stops the campaign after the current batch
    (:class:`KeyboardInterrupt`). ``progress`` writes one line per batch to ``sys.stderr``
    (evaluations, fail rate, mean f_suit, elapsed time, ETA); warnings show in any case.
    """
    s = _native.as_scenario(scenario)
    out = None if out_dir is None else fspath(out_dir, "out_dir")
    return _native.run_campaign(
        s, algorithm, evaluations, seed, out, optional_threads(threads), bool(progress)
    )
