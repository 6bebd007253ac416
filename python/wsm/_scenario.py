"""Scenarios: the workstation, the activity, the population grid and the search space."""

from __future__ import annotations

from typing import Any, Dict, List, Mapping, NamedTuple, Optional, Tuple, Union

import numpy as np

from . import _native
from ._util import FloatArray, PathLike, f64, fspath

__all__ = ["Scenario", "ParameterSpace", "as_scenario"]


class ParameterSpace(NamedTuple):
    """The 10 optimised controller parameters: ``names`` (genome order) and their physical
    search ranges ``bounds``, shape ``(10, 2)`` (gains in 1/s², weights unitless,
    ``com_x_ref`` normalised on the support polygon, feet spacings and positions in m).
    A genome in [0, 1]^10 maps linearly onto the ranges."""

    names: Tuple[str, ...]
    bounds: FloatArray

    @property
    def lower(self) -> FloatArray:
        """Lower bounds, shape ``(10,)``."""
        return self.bounds[:, 0]

    @property
    def upper(self) -> FloatArray:
        """Upper bounds, shape ``(10,)``."""
        return self.bounds[:, 1]

    @property
    def centre(self) -> FloatArray:
        """Centre of each range (the value of a parameter left unset), shape ``(10,)``."""
        return 0.5 * (self.bounds[:, 0] + self.bounds[:, 1])


def _axis(spec: Any, what: str) -> Any:
    """A population axis: ``(min, max, count)``, ``{"min", "max", "count"}`` or a list."""
    if isinstance(spec, Mapping):
        return dict(spec)
    if isinstance(spec, tuple) and len(spec) == 3:
        lo, hi, n = spec
        return {"min": float(lo), "max": float(hi), "count": int(n)}
    try:
        return [float(v) for v in spec]
    except (TypeError, ValueError):
        raise ValueError(
            f"{what} must be (min, max, count), a dict with min/max/count or a list of values, "
            f"got {spec!r}"
        ) from None


class Scenario:
    """A validated scenario (one TOML file: workstation, activity, population, controller,
    search space, campaign defaults; see ``assets/scenario_a.toml``).

    Build one with :meth:`from_toml` (a file), :meth:`from_toml_str` or :meth:`from_dict`
    (nested dicts with the file's structure, e.g. from :meth:`to_dict`). Invalid scenarios
    raise :class:`ValueError` naming the key (and its line); a missing file raises
    :class:`FileNotFoundError`. Scenarios are immutable and pickle as their TOML text.
    """

    __slots__ = ("_s",)

    def __init__(self, native: "_native.Scenario") -> None:
        if not isinstance(native, _native.Scenario):
            raise ValueError(
                "use Scenario.from_toml(path), Scenario.from_toml_str(text) or "
                "Scenario.from_dict(d) to build a scenario"
            )
        self._s = native

    # ------------------------------------------------------------------ building

    @classmethod
    def from_toml(cls, path: PathLike) -> "Scenario":
        """Reads a scenario file; a bare name such as ``"scenario_b.toml"`` is also looked
        up in the shipped ``assets/`` directory."""
        return cls(_native.Scenario.from_file(fspath(path, "path")))

    @classmethod
    def from_toml_str(cls, text: str, origin: str = "<string>") -> "Scenario":
        """Parses scenario TOML text; ``origin`` names it in error messages."""
        if not isinstance(text, str):
            raise ValueError(f"text must be a str, got {type(text).__name__}")
        return cls(_native.Scenario.from_toml_str(text, str(origin)))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "Scenario":
        """Builds a scenario from nested dicts of the TOML file's structure (str keys;
        values dicts, lists, str, bool, int, float or numpy scalars/arrays). Keys left out
        take their defaults, as in a file."""
        if not isinstance(d, Mapping):
            raise ValueError(f"a scenario dict must be a mapping, got {type(d).__name__}")
        return cls(_native.Scenario.from_dict(_plain(d)))

    def to_toml(self) -> str:
        """The scenario as TOML text (every key, defaults included)."""
        return self._s.to_toml()

    def to_dict(self) -> Dict[str, Any]:
        """The scenario as nested dicts (every key, defaults included); edit and pass to
        :meth:`from_dict`."""
        return self._s.to_dict()

    def with_population(
        self,
        heights: Any = None,
        bmis: Any = None,
        sex: Optional[str] = None,
    ) -> "Scenario":
        """A copy with another population grid. ``heights`` [m] and ``bmis`` [kg/m²] are
        each ``(min, max, count)``, a dict ``{"min", "max", "count"}`` or a list of values;
        ``None`` keeps the current axis."""
        d = self.to_dict()
        pop = d["population"]
        if heights is not None:
            pop["heights"] = _axis(heights, "heights")
        if bmis is not None:
            pop["bmis"] = _axis(bmis, "bmis")
        if sex is not None:
            pop["sex"] = sex
        return Scenario.from_dict(d)

    # ---------------------------------------------------------------- description

    @property
    def name(self) -> str:
        """Scenario name."""
        return self._s.name

    @property
    def description(self) -> str:
        """Scenario description."""
        return self._s.description

    @property
    def origin(self) -> str:
        """Where the scenario was read from (path, ``<string>``, ``<dict>``)."""
        return self._s.origin

    @property
    def morphologies(self) -> FloatArray:
        """The population grid, shape ``(n, 2)``: (height [m], BMI [kg/m²]) of each task,
        heights outer, BMIs inner (task ``i`` is row ``i``)."""
        return self._s.morphologies

    @property
    def heights(self) -> FloatArray:
        """Grid statures [m] (rows of the suitability map)."""
        return self._s.heights

    @property
    def bmis(self) -> FloatArray:
        """Grid BMIs [kg/m²] (columns of the suitability map)."""
        return self._s.bmis

    @property
    def sex(self) -> str:
        """Sex of the population (``"male"`` or ``"female"``)."""
        return self._s.sex

    @property
    def n_tasks(self) -> int:
        """Number of morphologies (``len(heights) * len(bmis)``)."""
        return self._s.n_tasks

    @property
    def parameter_names(self) -> List[str]:
        """Names of the 10 optimised parameters, in genome order."""
        return list(self._s.parameter_names)

    @property
    def parameter_space(self) -> ParameterSpace:
        """Names and physical search ranges of the optimised parameters."""
        return ParameterSpace(tuple(self._s.parameter_names), self._s.parameter_bounds)

    @property
    def task_coords(self) -> FloatArray:
        """Normalised task coordinates (height, BMI scaled to [0, 1] on the grid's
        extent), shape ``(n, 2)``: what MTME measures task distances on."""
        return self._s.task_coords

    @property
    def duration(self) -> float:
        """Duration of the activity [s]."""
        return self._s.duration

    @property
    def campaign_defaults(self) -> Dict[str, Any]:
        """The ``[campaign]`` table: ``algorithm``, ``evaluations``, ``seed``,
        ``checkpoint_every``, ``record``."""
        return self._s.campaign_defaults

    def task_index(self, height: float, bmi: float, tol: float = 1e-9) -> int:
        """Index of the task of morphology (``height`` [m], ``bmi`` [kg/m²]) in the grid;
        :class:`ValueError` if it is not a grid point (within ``tol``)."""
        m = self.morphologies
        hits = np.flatnonzero((np.abs(m[:, 0] - height) <= tol) & (np.abs(m[:, 1] - bmi) <= tol))
        if hits.size == 0:
            raise ValueError(f"({height}, {bmi}) is not a morphology of the grid")
        return int(hits[0])

    # -------------------------------------------------------------- parameters

    def to_physical(self, genome: Any) -> FloatArray:
        """Physical parameter values of a genome (10 values, clipped to [0, 1])."""
        return self._s.to_physical(f64(genome, "genome"))

    def to_genome(self, params: Any) -> FloatArray:
        """The genome (10 values in [0, 1]) of physical parameter values: a dict by name
        (unset names take the centre of their range; values must lie in their range) or
        an array of 10 values in genome order (not clipped)."""
        if isinstance(params, Mapping):
            return self._s.to_genome(self.physical_parameters(params))
        return self._s.to_genome(f64(params, "params"))

    def physical_parameters(self, params: Mapping[str, float]) -> FloatArray:
        """The 10 physical values of a dict by name: unset names take the centre of their
        range; unknown names and values outside the range raise :class:`ValueError`."""
        space = self.parameter_space
        values = space.centre.copy()
        for k, v in params.items():
            if k not in space.names:
                raise ValueError(
                    f"unknown parameter {k!r}; known: {', '.join(space.names)}"
                )
            try:
                x = float(v)
            except (TypeError, ValueError):
                raise ValueError(f"parameter {k!r} must be a number, got {v!r}") from None
            i = space.names.index(k)
            lo, hi = space.bounds[i]
            if not np.isfinite(x) or not lo <= x <= hi:
                raise ValueError(
                    f"parameter {k!r} = {x} is outside its search range [{lo}, {hi}]"
                )
            values[i] = x
        return values

    # ------------------------------------------------------------------ dunders

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scenario) and self._s == other._s

    def __hash__(self) -> int:
        return hash(self._s)

    def __reduce__(self) -> Tuple[Any, Tuple[str, str]]:
        return (Scenario.from_toml_str, (self.to_toml(), self.origin))

    def __repr__(self) -> str:
        return (
            f"Scenario(name={self.name!r}, morphologies={self.n_tasks}, "
            f"origin={self.origin!r})"
        )


def _plain(x: Any) -> Any:
    """Mappings as dicts and tuples as lists, recursively (what the converter takes)."""
    if isinstance(x, Mapping):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    return x


def as_scenario(s: Union["Scenario", PathLike, Mapping[str, Any]]) -> Scenario:
    """``s`` as a :class:`Scenario`: a scenario, a file path or a scenario dict."""
    if isinstance(s, Scenario):
        return s
    if isinstance(s, Mapping):
        return Scenario.from_dict(s)
    try:
        return Scenario.from_toml(s)
    except ValueError as e:
        if "must be a str or path-like" in str(e):
            raise ValueError(
                f"scenario must be a wsm.Scenario, a path or a dict, got {type(s).__name__}"
            ) from None
        raise

