"""Evaluations: one behaviour of one worker (:func:`evaluate`) or batches of genomes ×
morphologies in parallel (:func:`evaluate_batch`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from . import _native
from ._scenario import Scenario, as_scenario
from ._util import BoolArray, FloatArray, IntArray, PathLike, f64, fspath, i64, optional_threads

__all__ = ["EvaluationResult", "BatchResult", "evaluate", "evaluate_batch", "genome_of"]

ObjectArray = npt.NDArray[np.object_]
StrArray = npt.NDArray[np.str_]

#: What :func:`evaluate` accepts as ``params``.
Params = Union[None, Mapping[str, float], str, npt.ArrayLike]


@dataclass(frozen=True, eq=False)
class EvaluationResult:
    """The outcome of one evaluation of the activity.

    Costs follow SPEC §4: ``eps_p`` [m] and ``eps_r`` [deg] are the mean tool-tip
    position and axis errors over the hold phases (∞ when no hold was reached);
    ``c_perf`` is ``eps_p ≤ ε_p*`` and ``eps_r ≤ ε_r*``; ``f_perf`` the normalised excess
    error; ``f_ergo`` the mean normalised joint effort; ``f_suit`` = p1 on an early
    termination, ``f_perf + p2`` without C_perf, ``f_ergo`` otherwise.

    ``status`` is ``"suitable"`` (completed, C_perf met), ``"inaccurate"`` (completed
    without C_perf) or ``"terminated"`` (ended early: ``termination`` gives the reason,
    ``termination_time`` [s] and ``termination_detail`` the circumstances).
    ``foot_slide`` [m] and ``foot_tilt_deg`` [deg] are the largest horizontal slide and
    tilt from flat of either sole in the physics; ``max_torque_ratio`` the largest
    |τ|/τ_max applied.

    Time series (``None`` when evaluated with ``series=False``), one row per recorded
    sample (every ``simulation.record_every`` control steps): ``t`` [s], ``q`` (n, 53)
    configuration, ``tau`` (n, 46) joint torques [N·m], ``tau_normalised`` (n, 46)
    τ/τ_max, ``joint_effort`` (n, 20) per anatomical joint max |τ|/τ_max, ``lumbar``
    (n, 3) normalised L5/S1 torques (flexion, lateral bending, axial rotation), ``com``
    (n, 3) centre of mass [m], ``back_flexion`` (n,) [deg], ``com_margin`` (n,) CoM
    distance to the support polygon's front edge [m], ``tracking_error`` (n,) hand/tool
    tracking error [m]; ``dof_names``, ``joint_names``, ``body_names`` label the columns.
    """

    status: str
    feasible: bool
    c_perf: bool
    f_suit: float
    f_perf: float
    f_ergo: float
    eps_p: float
    eps_r: float
    termination: Optional[str]
    termination_time: Optional[float]
    termination_detail: Optional[str]
    simulated: float
    steps: int
    foot_slide: float
    foot_tilt_deg: float
    max_torque_ratio: float
    timing: Dict[str, float]
    genome: FloatArray
    parameters: Dict[str, float]
    recording: Optional[str] = None
    t: Optional[FloatArray] = field(default=None, repr=False)
    q: Optional[FloatArray] = field(default=None, repr=False)
    tau: Optional[FloatArray] = field(default=None, repr=False)
    tau_normalised: Optional[FloatArray] = field(default=None, repr=False)
    joint_effort: Optional[FloatArray] = field(default=None, repr=False)
    lumbar: Optional[FloatArray] = field(default=None, repr=False)
    com: Optional[FloatArray] = field(default=None, repr=False)
    back_flexion: Optional[FloatArray] = field(default=None, repr=False)
    com_margin: Optional[FloatArray] = field(default=None, repr=False)
    tracking_error: Optional[FloatArray] = field(default=None, repr=False)
    dof_names: Optional[List[str]] = field(default=None, repr=False)
    joint_names: Optional[List[str]] = field(default=None, repr=False)
    body_names: Optional[List[str]] = field(default=None, repr=False)

    @property
    def completed(self) -> bool:
        """Whether the activity ran to its end (no early termination)."""
        return self.termination is None

    @property
    def wall_time(self) -> float:
        """Wall time of the evaluation [s] (controller + physics + other)."""
        return float(sum(self.timing.values()))


@dataclass(eq=False)
class BatchResult:
    """Results of :func:`evaluate_batch`, one entry per candidate, in order — what
    :meth:`wsm.optimizers.Optimizer.tell` takes back.

    ``f_suit`` is the cost (failed evaluations — a panic, a non-finite cost — get the
    largest float and ``error`` set); ``feasible`` is C_perf met and completed;
    ``status`` as :attr:`EvaluationResult.status`; ``f_perf``, ``eps_p`` [m], ``eps_r``
    [deg] are ∞ when not measured; ``f_ergo`` (mean normalised joint effort);
    ``simulated`` [s] the simulated time; ``termination`` the early-termination reason
    (``None`` if completed); ``error`` the failure message (``None`` normally).
    Picklable (it is what Dask workers send back).
    """

    genomes: FloatArray
    tasks: IntArray
    f_suit: FloatArray
    feasible: BoolArray
    status: StrArray
    f_perf: FloatArray
    f_ergo: FloatArray
    eps_p: FloatArray
    eps_r: FloatArray
    simulated: FloatArray
    termination: ObjectArray
    error: ObjectArray

    _ARRAYS = (
        "genomes", "tasks", "f_suit", "feasible", "status", "f_perf", "f_ergo", "eps_p",
        "eps_r", "simulated", "termination", "error",
    )

    def __len__(self) -> int:
        return int(self.f_suit.shape[0])

    @property
    def costs(self) -> FloatArray:
        """Alias of :attr:`f_suit`."""
        return self.f_suit

    @classmethod
    def _from_native(cls, genomes: FloatArray, tasks: IntArray, d: Dict[str, Any]) -> "BatchResult":
        return cls(
            genomes=genomes,
            tasks=tasks,
            f_suit=d["f_suit"],
            feasible=d["feasible"],
            status=np.array(d["status"], dtype=str).reshape(-1),
            f_perf=d["f_perf"],
            f_ergo=d["f_ergo"],
            eps_p=d["eps_p"],
            eps_r=d["eps_r"],
            simulated=d["simulated"],
            termination=_objects(d["termination"]),
            error=_objects(d["error"]),
        )

    @classmethod
    def concatenate(cls, parts: Sequence["BatchResult"]) -> "BatchResult":
        """The results of consecutive batches as one (in order)."""
        parts = list(parts)
        if not parts:
            raise ValueError("nothing to concatenate")
        kw = {}
        for name in cls._ARRAYS:
            arrays = [getattr(p, name) for p in parts]
            kw[name] = np.concatenate(arrays, axis=0)
        kw["status"] = kw["status"].astype(str)
        return cls(**kw)

    def to_pandas(self) -> Any:
        """The results as a :class:`pandas.DataFrame` (one row per candidate)."""
        import pandas as pd

        cols: Dict[str, Any] = {"task": self.tasks}
        for name in self._ARRAYS[2:]:
            cols[name] = getattr(self, name)
        return pd.DataFrame(cols)


def _objects(values: Sequence[Optional[str]]) -> ObjectArray:
    """A 1-D object array of str/None."""
    a = np.empty(len(values), dtype=object)
    a[:] = list(values)
    return a


def genome_of(scenario: Scenario, params: Params) -> FloatArray:
    """The genome (10 values in [0, 1]) of ``params``: ``None`` (every parameter at the
    centre of its range), a dict of physical values by name (unset names at the centre),
    a ``"name=value,…"`` string (as ``wsm simulate --params``) or a genome array."""
    if params is None:
        params = {}
    if isinstance(params, str):
        items: Dict[str, float] = {}
        for item in (s.strip() for s in params.split(",")):
            if not item:
                continue
            k, sep, v = item.partition("=")
            if not sep:
                raise ValueError(f"{item!r} is not name=value")
            try:
                items[k.strip()] = float(v)
            except ValueError:
                raise ValueError(f"{v.strip()!r} is not a number for {k.strip()!r}") from None
        params = items
    if isinstance(params, Mapping):
        return scenario.to_genome(params)
    g = f64(params, "genome")
    if g.shape != (10,):
        raise ValueError(
            f"a genome must have shape (10,), got {g.shape}; pass physical values as a dict"
        )
    if not np.all(np.isfinite(g)):
        raise ValueError(f"the genome must be finite, got {g}")
    if np.any((g < 0.0) | (g > 1.0)):
        raise ValueError(
            "genome values are normalised to [0, 1]; pass physical values as a dict by name"
        )
    return g


def evaluate(
    scenario: Union[Scenario, PathLike],
    height: float,
    bmi: float,
    params: Params = None,
    record: Optional[PathLike] = None,
    series: bool = True,
) -> EvaluationResult:
    """Simulates the scenario's activity once, for a worker of stature ``height`` [m] and
    body-mass index ``bmi`` [kg/m²] (any morphology, not only grid points; the sex of the
    scenario's population), with the controller parameters ``params`` (see
    :func:`genome_of`). About 4 s of wall time for the 10 s activity of scenario B.

    ``record="run.mcap"`` writes an MCAP recording of the behaviour (Foxglove). With
    ``series=False`` no time series are kept (slightly faster). The GIL is released.

    Raises :class:`ValueError` for an invalid morphology or invalid parameters,
    :class:`OSError` when the recording cannot be written.
    """
    s = as_scenario(scenario)
    try:
        h, b = float(height), float(bmi)
    except (TypeError, ValueError):
        raise ValueError(f"height and bmi must be numbers, got {height!r}, {bmi!r}") from None
    genome = genome_of(s, params)
    path = None if record is None else fspath(record, "record")
    d = _native.evaluate(s._s, h, b, genome, bool(series), path)
    names = s.parameter_names
    ts = d["series"] or {}
    return EvaluationResult(
        status=d["status"],
        feasible=d["feasible"],
        c_perf=d["c_perf"],
        f_suit=d["f_suit"],
        f_perf=d["f_perf"],
        f_ergo=d["f_ergo"],
        eps_p=d["eps_p"],
        eps_r=d["eps_r"],
        termination=d["termination"],
        termination_time=d["termination_time"],
        termination_detail=d["termination_detail"],
        simulated=d["simulated"],
        steps=d["steps"],
        foot_slide=d["foot_slide"],
        foot_tilt_deg=d["foot_tilt_deg"],
        max_torque_ratio=d["max_torque_ratio"],
        timing=d["timing"],
        genome=d["genome"],
        parameters=dict(zip(names, (float(x) for x in d["parameters"]))),
        recording=d["recorded"],
        **{k: ts.get(k) for k in (
            "t", "q", "tau", "tau_normalised", "joint_effort", "lumbar", "com",
            "back_flexion", "com_margin", "tracking_error", "dof_names", "joint_names",
            "body_names",
        )},
    )


def evaluate_batch(
    scenario: Union[Scenario, PathLike],
    genomes: npt.ArrayLike,
    tasks: npt.ArrayLike,
    threads: Optional[int] = None,
) -> BatchResult:
    """Evaluates ``genomes[i]`` (shape ``(n, 10)``, normalised; values outside [0, 1] are
    clipped, as in a campaign) on morphology ``tasks[i]`` (indices into
    ``scenario.morphologies``) for every ``i``, in parallel on ``threads`` threads (None:
    all cores) with the GIL released — exactly what a campaign does with a batch.

    A pure function of its inputs: the same candidates give bit-identical results on any
    machine, thread count or process. Raises :class:`ValueError` for a wrong shape, a
    non-finite genome or a task out of range.
    """
    s = as_scenario(scenario)
    g = f64(genomes, "genomes")
    if g.ndim == 1 and g.shape[0] == 10:
        raise ValueError("genomes must have shape (n, 10); for one genome use genomes[None, :]")
    t = i64(tasks, "tasks")
    d = _native.evaluate_batch(s._s, g, t, optional_threads(threads))
    return BatchResult._from_native(g.copy(), t.copy(), d)
