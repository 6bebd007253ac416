"""Argument conversion shared by the facade: every array goes through ``np.require`` with
the dtype the extension expects (C-contiguous, aligned), so the Rust side can read it
without copying; wrong types become :class:`ValueError`."""

from __future__ import annotations

import os
from typing import Any, Mapping, Optional, Union

import numpy as np
import numpy.typing as npt

from . import _native

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
PathLike = Union[str, "os.PathLike[str]"]
#: What every function taking a scenario accepts: a scenario, a file path or a dict.
ScenarioLike = Union["_native.Scenario", PathLike, Mapping[str, Any]]


def f64(x: Any, what: str = "array") -> FloatArray:
    """``x`` as a C-contiguous, aligned float64 array (a copy only when needed)."""
    try:
        return np.require(x, np.float64, ["C", "A"])
    except (TypeError, ValueError) as e:
        raise ValueError(f"{what} must be an array of numbers: {e}") from None


def i64(x: Any, what: str = "array") -> IntArray:
    """``x`` as a C-contiguous int64 array; floats are accepted only when integral."""
    try:
        a = np.asarray(x)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{what} must be an array of integers: {e}") from None
    if a.dtype == np.bool_:
        raise ValueError(f"{what} must be an array of integers, got booleans")
    if a.dtype.kind == "f":
        if not np.all(np.isfinite(a)) or not np.all(a == np.round(a)):
            raise ValueError(f"{what} must hold integers, got {a!r}")
    elif a.dtype.kind == "u":
        if a.size and a.max() > np.iinfo(np.int64).max:
            raise ValueError(f"{what} holds integers beyond the int64 range")
    elif a.dtype.kind != "i":
        raise ValueError(f"{what} must be an array of integers, got dtype {a.dtype}")
    return np.require(a, np.int64, ["C", "A"])


def optional_threads(threads: Any) -> Optional[int]:
    """``threads`` as None (all cores) or a positive int."""
    if threads is None:
        return None
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or threads < 1:
        raise ValueError(f"threads must be a positive integer or None, got {threads!r}")
    return int(threads)


def fspath(p: Any, what: str = "path") -> str:
    """``p`` (str or path-like) as a str."""
    try:
        s = os.fspath(p)
    except TypeError:
        s = None
    if not isinstance(s, str):
        raise ValueError(f"{what} must be a str or path-like, got {p!r}")
    return s
