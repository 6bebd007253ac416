"""Ask/tell optimisers over a scenario's population grid.

The optimisers of crates/mtme behind the same state machine as ``wsm campaign``
(:class:`Optimizer`, from the extension): :meth:`Optimizer.ask` proposes a batch of
candidates (genomes in [0, 1]^10 × morphology indices; the scenario's seed behaviours
first), you evaluate them any way you like — locally with :func:`wsm.evaluate_batch`, on
a Dask cluster (:mod:`wsm.distributed`), with your own cost — and :meth:`Optimizer.tell`
hands back the results in batch order. Driven with :func:`wsm.evaluate_batch`, the
loop::

    opt = wsm.optimizers.MTME(scenario, seed=3, budget=200)
    while True:
        genomes, tasks = opt.ask()
        if len(tasks) == 0:
            break
        opt.tell(wsm.evaluate_batch(scenario, genomes, tasks))
    campaign = opt.campaign()

gives exactly the archive and log of ``wsm.run_campaign(scenario, "mtme", 200, 3)``.
One class per algorithm name of :data:`wsm.ALGORITHMS` (:data:`CLASSES`), each taking
that algorithm's settings as keywords.
"""

from __future__ import annotations

from typing import Any, Dict, Optional, Type, TypeVar

from . import _native
from ._native import Optimizer, TellReport
from ._util import ScenarioLike

__all__ = [
    "CLASSES",
    "CmaAll",
    "CmaRestarts",
    "CmaSingle",
    "MTME",
    "MtCmaMe",
    "Optimizer",
    "Random",
    "TellReport",
]

_T = TypeVar("_T", bound="_Named")


class _Named(Optimizer):
    """An :class:`Optimizer` of one algorithm: ``Cls(scenario, seed=None, budget=None,
    **settings)``."""

    _ALGORITHM = ""

    def __new__(
        cls: Type[_T],
        scenario: ScenarioLike,
        seed: Optional[int] = None,
        budget: Optional[int] = None,
        **settings: Any,
    ) -> _T:
        return super().__new__(cls, scenario, cls._ALGORITHM, seed, budget, **settings)


class MTME(_Named):
    """Multi-Task MAP-Elites (Mouret & Maguire, GECCO 2020). Settings: ``batch_size``
    (100), ``init_batch_size`` (100), ``init_fill_fraction`` (0.1), ``sigma_iso``
    (0.01), ``sigma_line`` (0.2), ``tournament_sizes`` ([1, 10, 50, 100, 500])."""

    _ALGORITHM = "mtme"


class MtCmaMe(_Named):
    """Multi-task CMA-ME: CMA-ES emitters per task, transfers of elites to neighbouring
    tasks, MTME's iso+line variation and random candidates. Settings: ``batch_size``
    (100), ``initial_random`` (100), ``cma_emitters`` (6), ``cma`` (dict),
    ``transfer_share`` (0.2), ``transfer_neighbours`` (8), ``iso_line_share`` (0.1),
    ``sigma_iso``, ``sigma_line``, ``tournament_sizes``."""

    _ALGORITHM = "mt-cma-me"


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


class CmaRestarts(_Named):
    """Per morphology: Latin-hypercube starts, CMA-ES runs and IPOP restarts. Settings:
    ``starts``, ``local_runs``, ``cma`` (dict), ``max_population``, ``batch_size``."""

    _ALGORITHM = "cma-restarts"


#: The optimiser class of each algorithm name of :data:`wsm.ALGORITHMS`.
CLASSES: Dict[str, Type[Optimizer]] = {
    c._ALGORITHM: c for c in (MtCmaMe, MTME, Random, CmaSingle, CmaAll, CmaRestarts)
}
assert sorted(CLASSES) == sorted(_native.ALGORITHMS), "one class per algorithm"
