"""Type stubs of the private extension module ``wsm._native`` (Rust, pyo3).

Array arguments must be 1-D, float64, C-contiguous, aligned and finite numpy arrays of the
right length (``ValueError`` otherwise); the public facade :class:`wsm.HumanModel` converts
any array-like first. Units: see :mod:`wsm`.
"""

from typing import List, Tuple, final

import numpy as np
import numpy.typing as npt

__all__ = ["HumanModel", "QUATERNION_NORM_TOLERANCE", "__version__"]

__version__: str
QUATERNION_NORM_TOLERANCE: float

_FloatArray = npt.NDArray[np.float64]

@final
class HumanModel:
    """A scaled human model (height [m], BMI [kg/m²], sex) and its algorithm workspace."""

    def __new__(cls, height: float, bmi: float, sex: str = "male") -> "HumanModel": ...
    @property
    def height(self) -> float:
        """Stature [m]."""
    @property
    def bmi(self) -> float:
        """Body-mass index [kg/m²]."""
    @property
    def sex(self) -> str:
        """``"male"`` or ``"female"``."""
    @property
    def nq(self) -> int:
        """Configuration size (53)."""
    @property
    def nv(self) -> int:
        """Velocity size (52)."""
    @property
    def dof_names(self) -> List[str]:
        """Actuated DoF names, ν order after the 6 root DoFs."""
    @property
    def frame_names(self) -> List[str]:
        """Frame names."""
    @property
    def mass(self) -> float:
        """Total mass [kg]."""
    @property
    def tau_max(self) -> _FloatArray:
        """Torque capacities [N·m], shape (nv - 6,)."""
    @property
    def lower_limits(self) -> _FloatArray:
        """Lower joint limits [rad], shape (nv - 6,)."""
    @property
    def upper_limits(self) -> _FloatArray:
        """Upper joint limits [rad], shape (nv - 6,)."""
    @property
    def velocity_limits(self) -> _FloatArray:
        """Joint velocity bounds [rad/s], shape (nv - 6,)."""
    def urdf(self) -> str:
        """URDF text (root link ``pelvis``, to be loaded with a free-flyer root)."""
    def neutral_configuration(self) -> _FloatArray:
        """N-pose q, shape (nq,)."""
    def mass_matrix(self, q: _FloatArray) -> _FloatArray:
        """M(q), shape (nv, nv)."""
    def bias(self, q: _FloatArray, v: _FloatArray) -> _FloatArray:
        """h(q, v) = C(q, v) v + g(q), shape (nv,) [N, N·m]."""
    def gravity(self, q: _FloatArray) -> _FloatArray:
        """g(q), shape (nv,) [N, N·m]."""
    def rnea(self, q: _FloatArray, v: _FloatArray, a: _FloatArray) -> _FloatArray:
        """τ = M(q) a + h(q, v), shape (nv,) [N, N·m]."""
    def frame_jacobian(self, name: str, q: _FloatArray) -> _FloatArray:
        """LOCAL_WORLD_ALIGNED frame Jacobian, shape (6, nv)."""
    def frame_placement(self, name: str, q: _FloatArray) -> _FloatArray:
        """World placement of a frame, 4 × 4 homogeneous matrix [m]."""
    def com(self, q: _FloatArray) -> _FloatArray:
        """Centre of mass [m], shape (3,)."""
    def com_jacobian(self, q: _FloatArray) -> _FloatArray:
        """CoM Jacobian, shape (3, nv)."""
    def __reduce__(self) -> Tuple[type, Tuple[float, float, str]]: ...
