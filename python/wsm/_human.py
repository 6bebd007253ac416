"""``wsm.HumanModel``: the extension's model, taking any array-like.

The class, its properties and its documentation are the extension's
(``wsm._native.HumanModel``); this subclass only converts the array arguments with
``np.require`` before calling in (the bare extension class takes C-contiguous float64
arrays only).
"""

from __future__ import annotations

from typing import Any, Callable, TypeVar

import numpy.typing as npt

from . import _native
from ._util import FloatArray, f64

__all__ = ["HumanModel"]

_F = TypeVar("_F", bound=Callable[..., Any])


def _documented(method: _F) -> _F:
    """``method`` with the docstring of the extension's method of the same name."""
    method.__doc__ = getattr(_native.HumanModel, method.__name__).__doc__
    return method


class HumanModel(_native.HumanModel):
    __doc__ = _native.HumanModel.__doc__
    __slots__ = ()

    @property
    def _m(self) -> _native.HumanModel:
        """The same model as the bare extension class (strict arguments, no conversion)."""
        return _native.HumanModel(self.height, self.bmi, self.sex)

    @_documented
    def mass_matrix(self, q: npt.ArrayLike) -> FloatArray:
        return super().mass_matrix(f64(q, "q"))

    @_documented
    def bias(self, q: npt.ArrayLike, v: npt.ArrayLike) -> FloatArray:
        return super().bias(f64(q, "q"), f64(v, "v"))

    @_documented
    def gravity(self, q: npt.ArrayLike) -> FloatArray:
        return super().gravity(f64(q, "q"))

    @_documented
    def rnea(self, q: npt.ArrayLike, v: npt.ArrayLike, a: npt.ArrayLike) -> FloatArray:
        return super().rnea(f64(q, "q"), f64(v, "v"), f64(a, "a"))

    @_documented
    def frame_jacobian(self, name: str, q: npt.ArrayLike) -> FloatArray:
        return super().frame_jacobian(name, f64(q, "q"))

    @_documented
    def frame_placement(self, name: str, q: npt.ArrayLike) -> FloatArray:
        return super().frame_placement(name, f64(q, "q"))

    @_documented
    def com(self, q: npt.ArrayLike) -> FloatArray:
        return super().com(f64(q, "q"))

    @_documented
    def com_jacobian(self, q: npt.ArrayLike) -> FloatArray:
        return super().com_jacobian(f64(q, "q"))
