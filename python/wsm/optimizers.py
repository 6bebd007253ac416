"""Ask/tell optimisers over a scenario's population grid.

The optimisers of crates/mtme (Multi-Task MAP-Elites and its baselines) behind the same
state machine as ``wsm campaign``: :meth:`Optimizer.ask` proposes a batch of candidates
(genomes in [0, 1]^10 × morphology indices), you evaluate them any way you like — locally
with :func:`wsm.evaluate_batch`, on a Dask cluster (:mod:`wsm.distributed`), with your own
cost — and :meth:`Optimizer.tell` hands back the results in batch order. Driven with
:func:`wsm.evaluate_batch`, the loop::

    opt = wsm.optimizers.MTME(scenario, seed=3, budget=200)
    while True:
        genomes, tasks = opt.ask()
        if len(tasks) == 0:
            break
        opt.tell(wsm.evaluate_batch(scenario, genomes, tasks))
    campaign = opt.campaign()

gives exactly the archive and log of ``wsm.run_campaign(scenario, "mtme", 200, 3)``.
"""

from __future__ import annotations

from typing import Any, Callable, Dict, Mapping, NamedTuple, Optional, Tuple, Union

import numpy as np

from . import _native
from ._campaign import Algorithm, Archive, Campaign, campaign_settings
from ._evaluate import BatchResult, evaluate_batch
from ._scenario import Scenario, as_scenario
from ._util import FloatArray, IntArray, PathLike, boolean, f64

__all__ = ["Optimizer", "MTME", "Random", "CmaSingle", "CmaAll", "TellReport"]

_METADATA = ("f_perf", "f_ergo", "eps_p", "eps_r", "simulated", "termination", "error")


class TellReport(NamedTuple):
    """What one :meth:`Optimizer.tell` did."""

    #: Evaluations told.
    evaluations: int
    #: Archive improvements (new elites, strict improvements).
    improvements: int
    #: Failed evaluations (error set or non-finite cost).
    errors: int
    #: Tournament size used to produce the batch (MTME variation batches only).
    t_size: Optional[int]


class Optimizer:
    """An ask/tell optimiser of ``algorithm`` over the population grid of ``scenario``,
    with RNG ``seed`` and an evaluation ``budget`` (``None``: the scenario's
    ``[campaign]`` defaults). ``algorithm`` is ``"mtme"``, ``"random"``,
    ``"cma-single"``, ``"cma-all"`` or a dict of settings with an ``"algorithm"`` key;
    keyword ``settings`` are added to it (e.g. ``batch_size=20``).

    The optimiser state is deterministic: the same seed and the same told results give
    the same batches. Optimisers pickle (their complete state, generator included).
    """

    _ALGORITHM: Optional[str] = None

    def __init__(
        self,
        scenario: Union[Scenario, PathLike],
        algorithm: Optional[Algorithm] = None,
        seed: Optional[int] = None,
        budget: Optional[int] = None,
        **settings: Any,
    ) -> None:
        s = as_scenario(scenario)
        a, n, k = campaign_settings(s, algorithm, budget, seed)
        if settings:
            a = {"algorithm": a} if isinstance(a, str) else dict(a)
            a.update(settings)
        self._o = _native.Optimizer(s._s, a, k, n)
        self._scenario: Optional[Scenario] = None

    @classmethod
    def _wrap(cls, native: "_native.Optimizer") -> "Optimizer":
        self = cls.__new__(cls)
        self._o = native
        self._scenario = None
        return self

    # ------------------------------------------------------------------ ask/tell

    def ask(self) -> Tuple[FloatArray, IntArray]:
        """The next batch: ``(genomes, tasks)``, shapes ``(n, 10)`` and ``(n,)`` — genome
        ``i`` is to be evaluated on morphology ``tasks[i]`` of the scenario's grid. Asking
        again before :meth:`tell` returns the same batch. An empty batch means the
        campaign is finished (budget spent); the last batch is truncated to the budget."""
        return self._o.ask()

    def tell(
        self,
        results: Union[BatchResult, Any],
        feasible: Any = None,
        metadata: Optional[Union[Mapping[str, Any], BatchResult]] = None,
    ) -> TellReport:
        """Records the results of the pending batch (or of its first ``n`` candidates), in
        batch order.

        ``results`` is the :class:`~wsm.BatchResult` of :func:`wsm.evaluate_batch` on the
        asked batch, or an array of costs f_suit (lower is better) with ``feasible`` the
        flags of the performance constraint and, optionally, ``metadata``: a dict of
        per-candidate arrays among ``f_perf``, ``f_ergo``, ``eps_p`` [m], ``eps_r``
        [deg], ``simulated`` [s] (∞/NaN: not measured), ``termination``, ``error`` (str
        or None), kept with the elites. Non-finite costs count as failed evaluations.
        """
        if self._o.pending == 0:
            raise ValueError(
                "tell() without a pending batch: call ask() first (an empty ask() means the "
                "campaign is finished)"
            )
        if isinstance(results, BatchResult):
            if feasible is not None or metadata is not None:
                raise ValueError("tell(batch_result) takes no feasible/metadata arguments")
            _check_batch(self._o.ask(), results)
            meta: Dict[str, Any] = {k: getattr(results, k) for k in _METADATA}
            cost, feas = results.f_suit, results.feasible
        else:
            if feasible is None:
                raise ValueError("tell(costs, feasible, metadata=None): feasible is required")
            cost = f64(results, "costs")
            if cost.ndim != 1:
                raise ValueError(f"costs must be 1-D, got shape {cost.shape}")
            feas = boolean(feasible, "feasible")
            if isinstance(metadata, BatchResult):
                metadata = {k: getattr(metadata, k) for k in _METADATA}
            meta = dict(metadata or {})
            unknown = set(meta) - set(_METADATA)
            if unknown:
                raise ValueError(
                    f"unknown metadata {sorted(unknown)}; known: {', '.join(_METADATA)}"
                )
        n = cost.shape[0]
        inf = np.full(n, np.inf)

        def col(name: str, default: Any) -> Any:
            v = meta.get(name)
            return default if v is None else f64(v, name)

        def strings(name: str) -> Any:
            v = meta.get(name)
            if v is None:
                return [None] * n
            return [None if x is None else str(x) for x in v]

        r = self._o.tell(
            cost,
            feas,
            col("f_perf", inf),
            col("f_ergo", np.zeros(n)),
            col("eps_p", inf),
            col("eps_r", inf),
            col("simulated", np.zeros(n)),
            strings("termination"),
            strings("error"),
        )
        return TellReport(r["evaluations"], r["improvements"], r["errors"], r["t_size"])

    def run(
        self,
        evaluate: Optional[Callable[[FloatArray, IntArray], BatchResult]] = None,
        threads: Optional[int] = None,
    ) -> Campaign:
        """Asks, evaluates and tells until the budget is spent; returns the campaign.
        ``evaluate(genomes, tasks)`` defaults to :func:`wsm.evaluate_batch` on the
        scenario with ``threads`` threads."""
        if evaluate is None:
            s = self.scenario

            def evaluate(g: FloatArray, t: IntArray) -> BatchResult:
                return evaluate_batch(s, g, t, threads=threads)

        while True:
            genomes, tasks = self.ask()
            if len(tasks) == 0:
                break
            self.tell(evaluate(genomes, tasks))
        return self.campaign()

    # ----------------------------------------------------------------- state

    @property
    def name(self) -> str:
        """Algorithm name."""
        return self._o.name

    @property
    def evaluations(self) -> int:
        """Evaluations told so far."""
        return self._o.evaluations

    @property
    def budget(self) -> int:
        """Evaluation budget."""
        return self._o.budget

    @property
    def finished(self) -> bool:
        """Whether the campaign is over."""
        return self._o.finished

    @property
    def pending(self) -> int:
        """Number of candidates asked and not yet told."""
        return self._o.pending

    @property
    def n_tasks(self) -> int:
        """Number of morphologies."""
        return self._o.n_tasks

    @property
    def scenario(self) -> Scenario:
        """The resolved scenario (``[campaign]`` set to this optimiser's algorithm,
        budget and seed): evaluations on it equal those on the original scenario."""
        if self._scenario is None:
            self._scenario = Scenario.from_toml_str(self._o.scenario_toml, "<optimizer>")
        return self._scenario

    @property
    def archive(self) -> Archive:
        """The current archive (with the exact genomes)."""
        return self.campaign().archive

    @property
    def log(self) -> Dict[str, Any]:
        """The per-batch log so far (see :attr:`wsm.Campaign.log`)."""
        return self._o.log()

    def campaign(self) -> Campaign:
        """The campaign so far as a :class:`~wsm.Campaign` (archive, log, save())."""
        return Campaign(self._o.campaign())

    def checkpoint(self) -> str:
        """The complete optimiser state as JSON (the ``checkpoint.json`` format)."""
        return self._o.checkpoint()

    @classmethod
    def from_checkpoint(cls, scenario: Union[Scenario, PathLike], checkpoint: str) -> "Optimizer":
        """Restores an optimiser from :meth:`checkpoint` text (or the ``checkpoint.json``
        of a run directory, with its ``resolved_scenario.toml`` as ``scenario``)."""
        s = as_scenario(scenario)
        if not isinstance(checkpoint, str):
            raise ValueError("checkpoint must be the JSON text of a checkpoint")
        return cls._wrap(_native.Optimizer.from_checkpoint(s._s, checkpoint))

    def __reduce__(self) -> Tuple[Any, Tuple[Any, ...]]:
        return (_restore, (type(self), self._o.scenario_toml, self.checkpoint()))

    def __repr__(self) -> str:
        return (
            f"{type(self).__name__}(algorithm={self.name!r}, evaluations={self.evaluations}"
            f"/{self.budget}, pending={self.pending})"
        )


def _restore(cls: type, scenario_toml: str, checkpoint: str) -> Optimizer:
    s = Scenario.from_toml_str(scenario_toml, "<pickle>")
    return cls._wrap(_native.Optimizer.from_checkpoint(s._s, checkpoint))  # type: ignore[attr-defined]


def _check_batch(asked: Tuple[FloatArray, IntArray], results: BatchResult) -> None:
    """The results must be those of the asked batch (or of a prefix of it)."""
    genomes, tasks = asked
    n = len(results)
    if n > len(tasks) or not (
        np.array_equal(results.tasks, tasks[:n]) and np.array_equal(results.genomes, genomes[:n])
    ):
        raise ValueError(
            "these results are not those of the pending batch (evaluate the genomes and "
            "tasks of ask(), in order)"
        )


class _Named(Optimizer):
    def __init__(
        self,
        scenario: Union[Scenario, PathLike],
        seed: Optional[int] = None,
        budget: Optional[int] = None,
        **settings: Any,
    ) -> None:
        super().__init__(scenario, self._ALGORITHM, seed, budget, **settings)


class MTME(_Named):
    """Multi-Task MAP-Elites (Mouret & Maguire, GECCO 2020). Settings: ``batch_size``
    (100), ``init_batch_size`` (100), ``init_fill_fraction`` (0.1), ``sigma_iso``
    (0.01), ``sigma_line`` (0.2), ``tournament_sizes`` ([1, 10, 50, 100, 500])."""

    _ALGORITHM = "mtme"


class Random(_Named):
    """Random search: uniform genomes on uniform tasks. Setting: ``batch_size``."""

    _ALGORITHM = "random"


class CmaSingle(_Named):
    """One CMA-ES per morphology, the budget split evenly. Settings: ``cma`` (dict:
    ``sigma0``, ``initial_mean``, ``population``, ``bounds``), ``batch_size``."""

    _ALGORITHM = "cma-single"


class CmaAll(_Named):
    """One CMA-ES on the mean cost over all morphologies (one behaviour for everyone).
    Settings: ``sigma0``, ``initial_mean``, ``population``, ``bounds``."""

    _ALGORITHM = "cma-all"
