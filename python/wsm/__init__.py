"""wsm — Workstation Suitability Maps, Python interface.

Does a workstation suit the *whole population* of its future workers? For every
morphology (height × BMI) a physics-based virtual human performs the activity under a QP
whole-body controller, Multi-Task MAP-Elites tunes the controller per morphology, and the
result is a suitability map.

* :class:`Scenario` — a scenario file (workstation, activity, population grid, search
  space): ``Scenario.from_toml``, ``Scenario.from_dict``; ``Scenario.from_toml("scenario_b")``
  loads a scenario built into the package (:data:`SCENARIOS`) from any folder.
* :func:`evaluate` — one behaviour of one worker (:class:`EvaluationResult`: costs,
  termination, time series as numpy arrays, optional MCAP recording).
* :func:`evaluate_batch` — genomes × morphologies in parallel (GIL released): a
  :class:`BatchResult`, what an optimiser's ``tell`` takes.
* :func:`run_campaign` — a whole campaign, as ``wsm campaign``; the :class:`Campaign` has
  the :class:`Archive` (best behaviour per morphology), the log, ``save``/``load``.
* :func:`write_report` — a run directory's ``report.html`` (one self-contained page).
* :mod:`wsm.optimizers` — ask/tell optimisers (one per name of :data:`ALGORITHMS`) that
  reproduce :func:`run_campaign` exactly; :mod:`wsm.distributed` — the same campaign with
  the evaluations on a Dask cluster; :mod:`wsm.plot` — matplotlib figures.
* :class:`HumanModel` — the scaled digital human model of the Rust crate ``dhm``
  (de Leva 1996 segment parameters, 21 bodies, a free-floating pelvis and 46 revolute
  DoFs) and its rigid-body algorithms, checked against Pinocchio.

The classes come from the Rust extension ``wsm._native`` (their docstrings are the
reference; ``help(wsm.Archive)``); this package adds argument conversion and the plots.

Units: SI throughout (m, kg, s, N, N·m, rad), except BMI [kg/m²] and angles reported in
degrees where the name says so (``eps_r``, ``back_flexion``). Genomes are the 10
optimised controller parameters normalised to [0, 1] on the scenario's search ranges.
Every array argument may be any array-like: it is converted with
``np.require(x, np.float64, ["C", "A"])`` (``int64`` for task indices). Every result is a
new array. Invalid arguments raise :class:`ValueError`; wsm-core's errors raise one of its
subclasses by kind: :class:`ScenarioError` (a scenario that is not valid),
:class:`CampaignError` (a campaign that cannot be run as asked), :class:`RunDirectoryError`
(a run directory that is not one, is busy, or whose files disagree); a file that cannot be
read or written raises :class:`OSError`.
"""


from . import _native
from ._campaign import run_campaign
from ._evaluate import evaluate, evaluate_batch, genome_of
from ._human import HumanModel
from ._native import (
    ALGORITHMS,
    PARAMETER_NAMES,
    SCENARIOS,
    Archive,
    BatchResult,
    Campaign,
    CampaignError,
    EvaluationResult,
    ParameterSpace,
    RunDirectoryError,
    Scenario,
    ScenarioError,
    write_report,
)

__all__ = [
    "ALGORITHMS",
    "Archive",
    "BatchResult",
    "Campaign",
    "CampaignError",
    "EvaluationResult",
    "HumanModel",
    "PARAMETER_NAMES",
    "SCENARIOS",
    "ParameterSpace",
    "RunDirectoryError",
    "Scenario",
    "ScenarioError",
    "__version__",
    "distributed",
    "evaluate",
    "evaluate_batch",
    "genome_of",
    "optimizers",
    "plot",
    "run_campaign",
    "write_report",
]

__version__: str = _native.__version__

from . import distributed, optimizers, plot  # noqa: E402  (they import the names above)
