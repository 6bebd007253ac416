"""Type stubs of the private extension module ``wsm._native`` (Rust, pyo3).

Array arguments must be numpy arrays of the documented dtype (float64, int64, bool), shape,
C-contiguous, aligned and (unless stated) finite (``ValueError`` otherwise); the public
facade (:mod:`wsm`) converts any array-like first. Units: see :mod:`wsm`.
"""

from typing import Any, Dict, List, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "ALGORITHMS",
    "CampaignData",
    "HumanModel",
    "Optimizer",
    "PARAMETER_NAMES",
    "QUATERNION_NORM_TOLERANCE",
    "Scenario",
    "__version__",
    "evaluate",
    "evaluate_batch",
    "run_campaign",
]

__version__: str
QUATERNION_NORM_TOLERANCE: float
PARAMETER_NAMES: List[str]
ALGORITHMS: List[str]

_FloatArray = npt.NDArray[np.float64]
_IntArray = npt.NDArray[np.int64]
_BoolArray = npt.NDArray[np.bool_]
_Algorithm = Union[str, Dict[str, Any]]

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

@final
class Scenario:
    """A validated scenario and its population grid (tasks: heights outer, BMIs inner)."""

    @staticmethod
    def from_file(path: str) -> "Scenario": ...
    @staticmethod
    def from_toml_str(text: str, origin: str = "<string>") -> "Scenario": ...
    @staticmethod
    def from_dict(d: Dict[str, Any]) -> "Scenario": ...
    def to_toml(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def origin(self) -> str: ...
    @property
    def morphologies(self) -> _FloatArray:
        """(height [m], BMI [kg/m²]) per task, shape (n, 2)."""
    @property
    def heights(self) -> _FloatArray:
        """Grid statures [m]."""
    @property
    def bmis(self) -> _FloatArray:
        """Grid BMIs [kg/m²]."""
    @property
    def sex(self) -> str: ...
    @property
    def n_tasks(self) -> int: ...
    @property
    def parameter_names(self) -> List[str]: ...
    @property
    def parameter_bounds(self) -> _FloatArray:
        """Physical search ranges, shape (10, 2)."""
    @property
    def task_coords(self) -> _FloatArray:
        """Normalised (height, BMI) per task, shape (n, 2)."""
    @property
    def duration(self) -> float:
        """Activity duration [s]."""
    @property
    def campaign_defaults(self) -> Dict[str, Any]: ...
    def to_physical(self, genome: _FloatArray) -> _FloatArray: ...
    def to_genome(self, physical: _FloatArray) -> _FloatArray: ...
    def __reduce__(self) -> Tuple[Any, Tuple[str, str]]: ...

def evaluate(
    scenario: Scenario,
    height: float,
    bmi: float,
    genome: _FloatArray,
    series: bool = True,
    record: Optional[str] = None,
) -> Dict[str, Any]:
    """One evaluation: costs, termination, diagnostics, ``series`` (dict of arrays or None)."""

def evaluate_batch(
    scenario: Scenario,
    genomes: _FloatArray,
    tasks: _IntArray,
    threads: Optional[int] = None,
) -> Dict[str, Any]:
    """Batch evaluation: f_suit, feasible, status, f_perf, f_ergo, eps_p [m], eps_r [deg],
    simulated [s] arrays; termination, error lists."""

def run_campaign(
    scenario: Scenario,
    algorithm: _Algorithm,
    evaluations: int,
    seed: int,
    out_dir: Optional[str] = None,
    threads: Optional[int] = None,
    progress: bool = True,
) -> "CampaignData": ...

@final
class CampaignData:
    """A campaign's archive, log, curve and resolved scenario."""

    @staticmethod
    def load(path: str) -> "CampaignData": ...
    def save(self, dir: str) -> List[str]: ...
    def archive(self) -> Dict[str, Any]: ...
    def log(self) -> Dict[str, Any]: ...
    def curve(self) -> Dict[str, Any]: ...
    @property
    def scenario_name(self) -> str: ...
    @property
    def algorithm(self) -> str: ...
    @property
    def heights(self) -> _FloatArray: ...
    @property
    def bmis(self) -> _FloatArray: ...
    @property
    def parameter_names(self) -> List[str]: ...
    @property
    def parameter_bounds(self) -> _FloatArray: ...
    @property
    def scenario_toml(self) -> Optional[str]: ...
    @property
    def wall_time(self) -> Optional[float]: ...
    @property
    def evaluations(self) -> int: ...
    @property
    def budget(self) -> Optional[int]: ...
    @property
    def finished(self) -> Optional[bool]: ...

@final
class Optimizer:
    """The ask/tell state machine of a campaign."""

    def __new__(cls, scenario: Scenario, algorithm: _Algorithm, seed: int, budget: int) -> "Optimizer": ...
    def ask(self) -> Tuple[_FloatArray, _IntArray]: ...
    def tell(
        self,
        f_suit: _FloatArray,
        feasible: _BoolArray,
        f_perf: _FloatArray,
        f_ergo: _FloatArray,
        eps_p: _FloatArray,
        eps_r: _FloatArray,
        simulated: _FloatArray,
        termination: Sequence[Optional[str]],
        error: Sequence[Optional[str]],
    ) -> Dict[str, Any]: ...
    @property
    def name(self) -> str: ...
    @property
    def evaluations(self) -> int: ...
    @property
    def budget(self) -> int: ...
    @property
    def finished(self) -> bool: ...
    @property
    def pending(self) -> int: ...
    @property
    def n_tasks(self) -> int: ...
    @property
    def scenario_toml(self) -> str: ...
    def archive(self) -> Dict[str, Any]: ...
    def log(self) -> Dict[str, Any]: ...
    def campaign(self) -> CampaignData: ...
    def checkpoint(self) -> str: ...
    @staticmethod
    def from_checkpoint(scenario: Scenario, checkpoint: str) -> "Optimizer": ...
    def __reduce__(self) -> Tuple[Any, Tuple[Any, ...]]: ...
