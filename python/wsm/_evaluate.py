"""Evaluations: one behaviour of one worker (:func:`evaluate`) or batches of genomes ×
morphologies in parallel (:func:`evaluate_batch`)."""

from __future__ import annotations

from typing import Mapping, Optional, Union

import numpy.typing as npt

from . import _native
from ._util import FloatArray, PathLike, ScenarioLike, f64, fspath, i64, optional_threads

__all__ = ["evaluate", "evaluate_batch", "genome_of"]

#: What :func:`evaluate` accepts as ``params``.
Params = Union[None, Mapping[str, float], str, npt.ArrayLike]


def genome_of(scenario: ScenarioLike, params: Params = None) -> FloatArray:
    """The genome (10 values in [0, 1]) of ``params`` on ``scenario``'s search ranges:
    ``None`` (every parameter at the centre of its range), a dict of physical values by
    name (unset names at the centre), a ``"name=value,…"`` string (as ``wsm simulate
    --params``) or a genome array (see :meth:`Scenario.genome_of`)."""
    return _native.as_scenario(scenario).genome_of(params)


def evaluate(
    scenario: ScenarioLike,
    height: float,
    bmi: float,
    params: Params = None,
    record: Optional[PathLike] = None,
    series: bool = True,
) -> _native.EvaluationResult:
    """Simulates the scenario's activity once, for a worker of stature ``height`` [m] and
    body-mass index ``bmi`` [kg/m²] (any morphology, not only grid points; the sex of the
    scenario's population), with the controller parameters ``params`` (see
    :func:`genome_of`). About 4 s of wall time for the 10 s activity of scenario B.

    ``record="run.mcap"`` writes an MCAP recording of the behaviour (Foxglove). With
    ``series=False`` no time series are kept (slightly faster). The GIL is released.
    Returns an :class:`~wsm.EvaluationResult`.

    Raises :class:`ValueError` for an invalid morphology or invalid parameters,
    :class:`OSError` when the recording cannot be written.
    """
    s = _native.as_scenario(scenario)
    try:
        h, b = float(height), float(bmi)
    except (TypeError, ValueError):
        raise ValueError(f"height and bmi must be numbers, got {height!r}, {bmi!r}") from None
    path = None if record is None else fspath(record, "record")
    return _native.evaluate(s, h, b, s.genome_of(params), bool(series), path)


def evaluate_batch(
    scenario: ScenarioLike,
    genomes: npt.ArrayLike,
    tasks: npt.ArrayLike,
    threads: Optional[int] = None,
) -> _native.BatchResult:
    """Evaluates ``genomes[i]`` (shape ``(n, 10)``, normalised; values outside [0, 1] are
    clipped, as in a campaign) on morphology ``tasks[i]`` (indices into
    ``scenario.morphologies``) for every ``i``, in parallel on ``threads`` threads (None:
    all cores) with the GIL released — exactly what a campaign does with a batch. Returns
    the :class:`~wsm.BatchResult`.

    A pure function of its inputs: the same candidates give bit-identical results on any
    machine, thread count or process. Raises :class:`ValueError` for a wrong shape, a
    non-finite genome or a task out of range.
    """
    s = _native.as_scenario(scenario)
    g = f64(genomes, "genomes")
    if g.ndim == 1 and g.shape[0] == 10:
        raise ValueError("genomes must have shape (n, 10); for one genome use genomes[None, :]")
    t = i64(tasks, "tasks")
    return _native.evaluate_batch(s, g, t, optional_threads(threads))
