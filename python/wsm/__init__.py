"""wsm — Workstation Suitability Maps, Python interface.

Does a workstation suit the *whole population* of its future workers? For every
morphology (height × BMI) a physics-based virtual human performs the activity under a QP
whole-body controller, Multi-Task MAP-Elites tunes the controller per morphology, and the
result is a suitability map.

* :class:`Scenario` — a scenario file (workstation, activity, population grid, search
  space): :meth:`Scenario.from_toml`, :meth:`Scenario.from_dict`.
* :func:`evaluate` — one behaviour of one worker: costs, termination, time series as numpy
  arrays, optional MCAP recording.
* :func:`evaluate_batch` — genomes × morphologies in parallel (GIL released), what an
  optimiser's ``tell`` takes.
* :func:`run_campaign` — a whole campaign, as ``wsm campaign``; the :class:`Campaign` has
  the :class:`Archive` (best behaviour per morphology), the log, ``save``/``load``.
* :mod:`wsm.optimizers` — ask/tell optimisers (MTME, random, CMA-ES per task, CMA-ES for
  all) that reproduce :func:`run_campaign` exactly; :mod:`wsm.distributed` — the same
  campaign with the evaluations on a Dask cluster; :mod:`wsm.plot` — matplotlib figures.
* :class:`HumanModel` — the scaled digital human model of the Rust crate ``dhm``
  (de Leva 1996 segment parameters, 21 bodies, a free-floating pelvis and 46 revolute
  DoFs) and its rigid-body algorithms, checked against Pinocchio.

Units: SI throughout (m, kg, s, N, N·m, rad), except BMI [kg/m²] and angles reported in
degrees where the name says so (``eps_r``, ``back_flexion``). Genomes are the 10
optimised controller parameters normalised to [0, 1] on the scenario's search ranges.

Conventions of the human model (Pinocchio's free-flyer ones)
------------------------------------------------------------
* World frame: x forward, y left, z up; gravity is -9.81 m/s² along z.
* ``q`` (shape ``(nq,)``, nq = 53): pelvis position [m], pelvis orientation as a unit
  quaternion ``(x, y, z, w)``, then the 46 joint angles [rad] in :attr:`HumanModel.dof_names`
  order.
* ``v`` (shape ``(nv,)``, nv = 52): pelvis linear velocity [m/s] and angular velocity
  [rad/s], both in the pelvis frame, then the 46 joint rates [rad/s]. ``a`` = dv/dt.
* Generalized forces (shape ``(nv,)``): the wrench on the free pelvis (force [N] and
  moment [N·m], pelvis frame) then the 46 joint torques [N·m].
* Frame Jacobians are 6 × nv, LOCAL_WORLD_ALIGNED: rows are the linear velocity of the
  frame origin then the angular velocity, both in world axes.

Every array argument may be any array-like: it is converted with
``np.require(x, np.float64, ["C", "A"])`` (``int64`` for task indices). Every result is a
new array. Invalid arguments raise :class:`ValueError`.
"""

from __future__ import annotations

from typing import Any, List, Tuple

import numpy as np
import numpy.typing as npt

from . import _native
from ._campaign import Archive, Campaign, run_campaign
from ._evaluate import BatchResult, EvaluationResult, evaluate, evaluate_batch, genome_of
from ._scenario import ParameterSpace, Scenario
from ._util import f64 as _f64

__all__ = [
    "ALGORITHMS",
    "Archive",
    "BatchResult",
    "Campaign",
    "EvaluationResult",
    "HumanModel",
    "PARAMETER_NAMES",
    "ParameterSpace",
    "Scenario",
    "__version__",
    "distributed",
    "evaluate",
    "evaluate_batch",
    "genome_of",
    "optimizers",
    "plot",
    "run_campaign",
]

__version__: str = _native.__version__

#: Names of the 10 optimised controller parameters, in genome order.
PARAMETER_NAMES: List[str] = list(_native.PARAMETER_NAMES)
#: Campaign algorithms.
ALGORITHMS: List[str] = list(_native.ALGORITHMS)

_FloatArray = npt.NDArray[np.float64]


class HumanModel:
    """A scaled virtual worker and its rigid-body dynamics.

    Parameters
    ----------
    height:
        Stature [m], within 1.30–2.20.
    bmi:
        Body-mass index [kg/m²], within 14–50. The body mass is ``bmi * height**2`` [kg].
    sex:
        ``"male"`` (default) or ``"female"``: selects de Leva's segment table and the
        strength factors.

    Raises
    ------
    ValueError
        If the morphology is outside the range of the anthropometric tables or ``sex`` is
        unknown.

    Models pickle by morphology (they are rebuilt on unpickling), so they can be sent to
    process pools and Dask workers. Computations release the GIL.
    """

    __slots__ = ("_m",)

    def __init__(self, height: float, bmi: float, sex: str = "male") -> None:
        if not isinstance(sex, str):
            raise ValueError(f"sex must be 'male' or 'female', got {sex!r}")
        try:
            h = float(height)
            b = float(bmi)
        except (TypeError, ValueError) as e:
            raise ValueError(f"height and bmi must be numbers: {e}") from None
        self._m = _native.HumanModel(h, b, sex)

    def __reduce__(self) -> Tuple[Any, Tuple[float, float, str]]:
        return (HumanModel, (self.height, self.bmi, self.sex))

    def __repr__(self) -> str:
        return f"HumanModel(height={self.height!r}, bmi={self.bmi!r}, sex={self.sex!r})"

    # ----------------------------------------------------------------- description

    @property
    def height(self) -> float:
        """Stature [m]."""
        return self._m.height

    @property
    def bmi(self) -> float:
        """Body-mass index [kg/m²]."""
        return self._m.bmi

    @property
    def sex(self) -> str:
        """``"male"`` or ``"female"``."""
        return self._m.sex

    @property
    def nq(self) -> int:
        """Configuration size (7 pelvis coordinates + 46 joint angles = 53)."""
        return self._m.nq

    @property
    def nv(self) -> int:
        """Velocity size (6 pelvis DoFs + 46 joint rates = 52)."""
        return self._m.nv

    @property
    def dof_names(self) -> List[str]:
        """Names of the 46 actuated DoFs, in ν order after the 6 pelvis DoFs
        (``v[6 + k]`` and ``q[7 + k]`` belong to ``dof_names[k]``); also the URDF joint names.
        """
        return self._m.dof_names

    @property
    def frame_names(self) -> List[str]:
        """Names of the frames: one per body (``pelvis``, ``right_hand``, …), plus ``gaze``,
        ``vertex``, ``left_grip``/``right_grip`` and ``left_sole``/``right_sole``."""
        return self._m.frame_names

    @property
    def mass(self) -> float:
        """Total body mass [kg] (= BMI · height²)."""
        return self._m.mass

    @property
    def tau_max(self) -> _FloatArray:
        """Torque capacities of the actuated DoFs [N·m], shape ``(nv - 6,)``."""
        return self._m.tau_max

    @property
    def lower_limits(self) -> _FloatArray:
        """Lower joint limits of the actuated DoFs [rad], shape ``(nv - 6,)``."""
        return self._m.lower_limits

    @property
    def upper_limits(self) -> _FloatArray:
        """Upper joint limits of the actuated DoFs [rad], shape ``(nv - 6,)``."""
        return self._m.upper_limits

    @property
    def velocity_limits(self) -> _FloatArray:
        """Joint velocity bounds of the actuated DoFs [rad/s], shape ``(nv - 6,)``."""
        return self._m.velocity_limits

    def urdf(self) -> str:
        """URDF text of the model. The root link is ``pelvis``; load it with a free-flyer
        root joint, e.g. ``pin.buildModelFromXML(urdf, pin.JointModelFreeFlyer())``.
        Lengths in m, masses in kg, inertias in kg·m², limits in rad, rad/s and N·m."""
        return self._m.urdf()

    def neutral_configuration(self) -> _FloatArray:
        """The standing N-pose q, shape ``(nq,)``: soles flat on the ground z = 0, the feet
        midpoint under the pelvis at the world origin."""
        return self._m.neutral_configuration()

    # ------------------------------------------------------------------ dynamics

    def mass_matrix(self, q: npt.ArrayLike) -> _FloatArray:
        """Joint-space mass matrix M(q), shape ``(nv, nv)``, symmetric positive definite
        [kg, kg·m, kg·m²]."""
        return self._m.mass_matrix(_f64(q))

    def bias(self, q: npt.ArrayLike, v: npt.ArrayLike) -> _FloatArray:
        """Bias forces h(q, ν) = C(q, ν)ν + g(q), shape ``(nv,)`` [N, N·m]
        (Pinocchio's ``nonLinearEffects``)."""
        return self._m.bias(_f64(q), _f64(v))

    def gravity(self, q: npt.ArrayLike) -> _FloatArray:
        """Generalized gravity forces g(q), shape ``(nv,)`` [N, N·m]."""
        return self._m.gravity(_f64(q))

    def rnea(self, q: npt.ArrayLike, v: npt.ArrayLike, a: npt.ArrayLike) -> _FloatArray:
        """Inverse dynamics τ = M(q) a + h(q, ν), shape ``(nv,)`` [N, N·m]; the first 6
        entries are the wrench the free pelvis would need (pelvis frame)."""
        return self._m.rnea(_f64(q), _f64(v), _f64(a))

    # ---------------------------------------------------------------- kinematics

    def frame_jacobian(self, name: str, q: npt.ArrayLike) -> _FloatArray:
        """LOCAL_WORLD_ALIGNED Jacobian of frame ``name``, shape ``(6, nv)``: rows 0–2 map ν
        to the linear velocity of the frame origin [m/s], rows 3–5 to its angular velocity
        [rad/s], world axes. Raises :class:`ValueError` for an unknown frame."""
        if not isinstance(name, str):
            raise ValueError(f"frame name must be a str, got {name!r}")
        return self._m.frame_jacobian(name, _f64(q))

    def frame_placement(self, name: str, q: npt.ArrayLike) -> _FloatArray:
        """World placement of frame ``name`` as a 4 × 4 homogeneous matrix (rotation,
        translation [m])."""
        if not isinstance(name, str):
            raise ValueError(f"frame name must be a str, got {name!r}")
        return self._m.frame_placement(name, _f64(q))

    def com(self, q: npt.ArrayLike) -> _FloatArray:
        """Whole-body centre of mass in the world frame [m], shape ``(3,)``."""
        return self._m.com(_f64(q))

    def com_jacobian(self, q: npt.ArrayLike) -> _FloatArray:
        """Centre-of-mass Jacobian, shape ``(3, nv)``: ċ = J_com(q) ν [m/s]."""
        return self._m.com_jacobian(_f64(q))


from . import distributed, optimizers, plot  # noqa: E402  (they import the names above)
