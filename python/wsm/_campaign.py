"""Campaigns: a population-wide optimisation of the activity, its archive (the best
behaviour of each morphology), its log, and run directories."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Union

import numpy as np
import numpy.typing as npt

from . import _native
from ._scenario import Scenario, as_scenario
from ._util import FloatArray, IntArray, PathLike, fspath, non_negative_int, optional_threads

__all__ = ["Archive", "Campaign", "run_campaign", "Algorithm"]

#: An algorithm: a name (``"mtme"``, ``"random"``, ``"cma-single"``, ``"cma-all"``) or a
#: dict of settings with an ``"algorithm"`` key, e.g. ``{"algorithm": "mtme",
#: "batch_size": 20}`` (see crates/mtme for the settings of each algorithm).
Algorithm = Union[str, Mapping[str, Any]]


def algorithm_arg(algorithm: Any) -> Union[str, Dict[str, Any]]:
    """``algorithm`` as the extension takes it (validated there)."""
    if isinstance(algorithm, str):
        return algorithm
    if isinstance(algorithm, Mapping):
        return dict(algorithm)
    raise ValueError(
        f"algorithm must be a name ({', '.join(_native.ALGORITHMS)}) or a dict of settings, "
        f"got {algorithm!r}"
    )


class Archive:
    """The best behaviour found for each morphology of the grid (heights outer, BMIs
    inner), as numpy arrays of length ``n`` (the number of morphologies):

    * ``height`` [m], ``bmi`` [kg/m²];
    * ``status``: ``"suitable"`` (M_p+: C_perf met), ``"inaccurate"`` (completed without
      C_perf), ``"terminated"`` (every behaviour tried ended early) or
      ``"not_evaluated"``;
    * ``f_suit``, ``f_perf``, ``f_ergo``, ``eps_p`` [m], ``eps_r`` [deg] of the elite
      (NaN when not evaluated; ∞ when not measured — a run directory stores both as
      ``null``, read back as NaN);
    * ``termination``: object array of the early-termination reason or ``None``;
    * ``parameters``: shape ``(n, 10)``, the elite's controller parameters in physical
      units (``parameter_names``);
    * ``found_at``: 1-based evaluation index at which the elite was found (0: none);
    * ``genomes``: shape ``(n, 10)``, the normalised genomes (exact for a campaign run
      in this process, recomputed from ``parameters`` for a loaded one).
    """

    __slots__ = (
        "height", "bmi", "status", "f_suit", "f_perf", "f_ergo", "eps_p", "eps_r",
        "termination", "parameters", "found_at", "genomes", "parameter_names", "heights",
        "bmis", "exact_genomes",
    )

    def __init__(
        self,
        d: Mapping[str, Any],
        parameter_names: List[str],
        parameter_bounds: FloatArray,
        heights: FloatArray,
        bmis: FloatArray,
    ) -> None:
        self.height: FloatArray = d["height"]
        self.bmi: FloatArray = d["bmi"]
        self.status: npt.NDArray[np.str_] = np.array(d["status"], dtype=str).reshape(-1)
        self.f_suit: FloatArray = d["f_suit"]
        self.f_perf: FloatArray = d["f_perf"]
        self.f_ergo: FloatArray = d["f_ergo"]
        self.eps_p: FloatArray = d["eps_p"]
        self.eps_r: FloatArray = d["eps_r"]
        term = np.empty(len(d["termination"]), dtype=object)
        term[:] = list(d["termination"])
        self.termination: npt.NDArray[np.object_] = term
        self.parameters: FloatArray = d["parameters"]
        self.found_at: IntArray = d["found_at"]
        self.exact_genomes: bool = d["genomes"] is not None
        if d["genomes"] is not None:
            self.genomes: FloatArray = d["genomes"]
        else:
            lo, hi = parameter_bounds[:, 0], parameter_bounds[:, 1]
            self.genomes = (self.parameters - lo) / (hi - lo)
        self.parameter_names: List[str] = list(parameter_names)
        self.heights: FloatArray = heights
        self.bmis: FloatArray = bmis

    def __len__(self) -> int:
        return int(self.height.shape[0])

    @property
    def suitable(self) -> npt.NDArray[np.bool_]:
        """Mask of the morphologies in M_p+ (C_perf met)."""
        return self.status == "suitable"

    def fail_rate(self) -> float:
        """Fraction of morphologies without a suitable behaviour (missing or not
        meeting C_perf)."""
        n = len(self)
        return float(np.count_nonzero(~self.suitable)) / n if n else 1.0

    def grid(self, values: Any) -> npt.NDArray[Any]:
        """Per-morphology ``values`` (length n, or a field name such as ``"f_ergo"``)
        reshaped to the map's grid, shape ``(len(heights), len(bmis))``."""
        v = getattr(self, values) if isinstance(values, str) else np.asarray(values)
        return v.reshape(len(self.heights), len(self.bmis), *v.shape[1:])

    def to_pandas(self) -> Any:
        """The archive as a :class:`pandas.DataFrame`: one row per morphology, one column
        per field and per parameter (physical units)."""
        import pandas as pd

        cols: Dict[str, Any] = {
            "height": self.height,
            "bmi": self.bmi,
            "status": self.status,
            "f_suit": self.f_suit,
            "f_perf": self.f_perf,
            "f_ergo": self.f_ergo,
            "eps_p": self.eps_p,
            "eps_r": self.eps_r,
            "termination": self.termination,
            "found_at": self.found_at,
        }
        for k, name in enumerate(self.parameter_names):
            cols[name] = self.parameters[:, k]
        return pd.DataFrame(cols)

    def __repr__(self) -> str:
        counts = {s: int(np.count_nonzero(self.status == s)) for s in np.unique(self.status)}
        return f"Archive(morphologies={len(self)}, {counts})"


class Campaign:
    """A finished (or partial) campaign: :attr:`archive`, per-batch :attr:`log`,
    progress :attr:`curve`, and the resolved :attr:`scenario` when known.

    Returned by :func:`run_campaign`, :func:`wsm.distributed.run_campaign` and
    :meth:`wsm.optimizers.Optimizer.campaign`; :meth:`save` writes a run directory
    (``archive.json``, ``archive.csv``, ``log.csv``, figures, ``resolved_scenario.toml``)
    and :meth:`load` reads one written by ``save`` or by ``wsm campaign``.
    """

    __slots__ = ("_d", "_archive")

    def __init__(self, data: "_native.CampaignData") -> None:
        if not isinstance(data, _native.CampaignData):
            raise ValueError("use run_campaign(...) or Campaign.load(dir)")
        self._d = data
        self._archive: Optional[Archive] = None

    @classmethod
    def load(cls, path: PathLike) -> "Campaign":
        """Reads a run directory (or its ``archive.json``) written by ``wsm campaign`` or
        :meth:`save`. Raises :class:`FileNotFoundError` without an ``archive.json``."""
        return cls(_native.CampaignData.load(fspath(path)))

    def save(self, directory: PathLike) -> List[Path]:
        """Writes the run directory ``directory`` (created): ``archive.json``,
        ``archive.csv``, ``log.csv``, ``suitability_map.png``/``.svg``,
        ``fail_rate.png``, ``parameter_maps.png`` (the figures of ``wsm campaign``) and
        ``resolved_scenario.toml`` when the scenario is known. No checkpoint and no MCAP
        recordings (record a behaviour with :func:`wsm.evaluate`). Returns the paths."""
        return [Path(p) for p in self._d.save(fspath(directory, "directory"))]

    @property
    def archive(self) -> Archive:
        """The best behaviour of each morphology (see :class:`Archive`)."""
        if self._archive is None:
            self._archive = Archive(
                self._d.archive(),
                self._d.parameter_names,
                self._d.parameter_bounds,
                self._d.heights,
                self._d.bmis,
            )
        return self._archive

    @property
    def log(self) -> Dict[str, npt.NDArray[Any]]:
        """One entry per batch (the columns of ``log.csv``): ``batch``, ``evaluations``
        (so far), ``batch_evaluations``, ``improvements``, ``errors``, ``t_size`` (MTME
        tournament size, NaN otherwise), ``filled``, ``fill_ratio``, ``fail_rate``,
        ``mean_cost``, ``median_cost``, ``p5_cost``, ``p95_cost`` (NaN when empty).
        ``pandas.DataFrame(campaign.log)`` makes a table of it."""
        return self._d.log()

    @property
    def curve(self) -> Dict[str, npt.NDArray[Any]]:
        """Progress curve, one point per batch: ``evaluations``, ``fail_rate``,
        ``mean_f_suit`` (stored in ``archive.json``, so also known for loaded runs)."""
        return self._d.curve()

    def fail_rate(self) -> float:
        """Final fail rate: fraction of morphologies without a suitable behaviour."""
        return self.archive.fail_rate()

    @property
    def scenario_name(self) -> str:
        """Scenario name."""
        return self._d.scenario_name

    @property
    def algorithm(self) -> str:
        """Algorithm name."""
        return self._d.algorithm

    @property
    def heights(self) -> FloatArray:
        """Grid statures [m]."""
        return self._d.heights

    @property
    def bmis(self) -> FloatArray:
        """Grid BMIs [kg/m²]."""
        return self._d.bmis

    @property
    def parameter_names(self) -> List[str]:
        """Names of the optimised parameters."""
        return self._d.parameter_names

    @property
    def parameter_bounds(self) -> FloatArray:
        """Physical search ranges of the parameters, shape ``(10, 2)``."""
        return self._d.parameter_bounds

    @property
    def scenario(self) -> Optional[Scenario]:
        """The resolved scenario (``[campaign]`` set to the run's algorithm, budget and
        seed), or ``None`` for a run directory without ``resolved_scenario.toml``."""
        t = self._d.scenario_toml
        return None if t is None else Scenario.from_toml_str(t, "resolved_scenario.toml")

    @property
    def evaluations(self) -> int:
        """Evaluations done."""
        return self._d.evaluations

    @property
    def budget(self) -> Optional[int]:
        """Evaluation budget (``None`` for a loaded run)."""
        return self._d.budget

    @property
    def finished(self) -> Optional[bool]:
        """Whether the budget was spent (``None`` for a loaded run)."""
        return self._d.finished

    @property
    def wall_time(self) -> Optional[float]:
        """Wall time of the run [s] (``None`` for a loaded run)."""
        return self._d.wall_time

    def __repr__(self) -> str:
        return (
            f"Campaign(scenario={self.scenario_name!r}, algorithm={self.algorithm!r}, "
            f"morphologies={len(self.archive)}, evaluations={self.evaluations}, "
            f"fail_rate={self.fail_rate():.3f})"
        )


def campaign_settings(
    s: Scenario, algorithm: Optional[Algorithm], evaluations: Optional[int], seed: Optional[int]
) -> "tuple[Union[str, Dict[str, Any]], int, int]":
    """Algorithm, budget and seed, defaulting to the scenario's ``[campaign]`` table."""
    defaults = s.campaign_defaults
    a = algorithm_arg(defaults["algorithm"] if algorithm is None else algorithm)
    n = non_negative_int(defaults["evaluations"] if evaluations is None else evaluations,
                         "evaluations")
    if n == 0:
        raise ValueError("evaluations must be at least 1")
    k = non_negative_int(defaults["seed"] if seed is None else seed, "seed")
    return a, n, k


def run_campaign(
    scenario: Union[Scenario, PathLike],
    algorithm: Optional[Algorithm] = None,
    evaluations: Optional[int] = None,
    seed: Optional[int] = None,
    out_dir: Optional[PathLike] = None,
    threads: Optional[int] = None,
    progress: bool = True,
) -> Campaign:
    """Runs a campaign: ``evaluations`` evaluations of ``algorithm`` (``"mtme"``,
    ``"random"``, ``"cma-single"``, ``"cma-all"``, or a dict of settings) over the
    scenario's population grid with RNG ``seed``; ``None`` takes the scenario's
    ``[campaign]`` default. Batches are evaluated in parallel on ``threads`` threads
    (None: all cores) with the GIL released; the result depends on the seed only.

    With ``out_dir``, exactly ``wsm campaign SCENARIO --out out_dir``: the run directory
    with ``resolved_scenario.toml``, ``checkpoint.json`` (resumable with
    ``wsm campaign --resume``), archive, log, figures and the MCAP recordings of
    ``campaign.record`` (an existing campaign there is an error). Without, nothing is
    written, and Ctrl-C stops the campaign after the current batch
    (:class:`KeyboardInterrupt`). ``progress`` shows the progress bar on stderr.
    """
    s = as_scenario(scenario)
    a, n, k = campaign_settings(s, algorithm, evaluations, seed)
    out = None if out_dir is None else fspath(out_dir, "out_dir")
    data = _native.run_campaign(s._s, a, n, k, out, optional_threads(threads), bool(progress))
    return Campaign(data)
