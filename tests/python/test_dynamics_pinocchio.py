"""wsm.HumanModel's rigid-body dynamics against Pinocchio (the reference).

Pinocchio loads the URDF exported by the model with a free-flyer root. Its joints are
ordered by its own tree traversal, so DoFs are matched by joint name (``model.names``,
``joints[i].idx_q / idx_v``) and our arrays are permuted into Pinocchio's order. The
free-flyer conventions are the same on both sides: q = (x y z, qx qy qz qw, …),
ν = (linear, angular velocity in the pelvis frame, …).

Every comparison is relative to the norm of Pinocchio's value (Frobenius for matrices):
``||ours - pin|| / ||pin|| <= 1e-8``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterator, List, Tuple

import numpy as np
import pytest

import wsm

import pinocchio as pin  # noqa: E402  (PyPI `pin`; a missing reference must fail, not skip)

RTOL = 1e-8
N_CONFIGS = 20
MORPHOLOGIES: List[Tuple[float, float, str]] = [
    (1.50, 16.0, "male"),
    (1.75, 24.0, "male"),
    (1.95, 34.0, "male"),
    (1.62, 28.0, "female"),
]
FRAMES = ["left_grip", "right_grip", "left_sole", "right_sole", "gaze", "pelvis"]
REVOLUTE = {
    "JointModelRX",
    "JointModelRY",
    "JointModelRZ",
    "JointModelRevoluteUnaligned",
}


@dataclass
class Pair:
    """Our model, Pinocchio's, and the index maps between them."""

    ours: wsm.HumanModel
    label: str
    model: "pin.Model"
    data: "pin.Data"
    # pin_q = our_q[pq], pin_v = our_v[pv]
    pq: np.ndarray
    pv: np.ndarray
    # names of Pinocchio's ν entries, for messages
    v_names: List[str]

    def to_pin_q(self, q: np.ndarray) -> np.ndarray:
        return np.ascontiguousarray(q[self.pq])

    def to_pin_v(self, v: np.ndarray) -> np.ndarray:
        return np.ascontiguousarray(v[self.pv])


def build_pair(height: float, bmi: float, sex: str) -> Pair:
    ours = wsm.HumanModel(height, bmi, sex)
    model = pin.buildModelFromXML(ours.urdf(), pin.JointModelFreeFlyer())
    assert model.nq == ours.nq and model.nv == ours.nv
    names = ours.dof_names
    pq = np.full(model.nq, -1, dtype=np.intp)
    pv = np.full(model.nv, -1, dtype=np.intp)
    v_names = [""] * model.nv
    root = ["root_vx", "root_vy", "root_vz", "root_wx", "root_wy", "root_wz"]
    for i in range(1, model.njoints):
        j = model.joints[i]
        name = model.names[i]
        if j.shortname() == "JointModelFreeFlyer":
            pq[j.idx_q : j.idx_q + 7] = np.arange(7)
            pv[j.idx_v : j.idx_v + 6] = np.arange(6)
            for k in range(6):
                v_names[j.idx_v + k] = root[k]
            continue
        k = names.index(name)
        pq[j.idx_q] = 7 + k
        pv[j.idx_v] = 6 + k
        v_names[j.idx_v] = name
    assert (pq >= 0).all() and sorted(pq) == list(range(model.nq))
    assert (pv >= 0).all() and sorted(pv) == list(range(model.nv))
    return Pair(ours, f"H={height} BMI={bmi} {sex}", model, model.createData(), pq, pv, v_names)


@pytest.fixture(scope="module", params=MORPHOLOGIES, ids=lambda m: f"{m[0]}m-bmi{m[1]:g}-{m[2]}")
def pair(request) -> Pair:
    return build_pair(*request.param)


def random_states(p: Pair, seed: int) -> Iterator[Tuple[int, np.ndarray, np.ndarray, np.ndarray]]:
    """(index, q, ν, a) in our ordering: joint angles uniform within the limits, a random
    pelvis pose (position in a 2 m cube, uniformly random unit quaternion), ν and a
    standard normal."""
    rng = np.random.default_rng(seed)
    lo, hi = p.ours.lower_limits, p.ours.upper_limits
    for i in range(N_CONFIGS):
        q = np.empty(p.ours.nq)
        q[:3] = rng.uniform(-1.0, 1.0, 3)
        quat = rng.normal(size=4)
        q[3:7] = quat / np.linalg.norm(quat)
        q[7:] = rng.uniform(lo, hi)
        v = rng.normal(size=p.ours.nv)
        a = rng.normal(size=p.ours.nv)
        yield i, q, v, a


def seed_of(p: Pair) -> int:
    return int(round(p.ours.height * 1000 + p.ours.bmi * 10))


def rel_err(ours: np.ndarray, ref: np.ndarray) -> float:
    return float(np.linalg.norm(ours - ref) / max(np.linalg.norm(ref), 1e-300))


def worst(p: Pair, diff: np.ndarray, cols_are_v: bool = True) -> str:
    """Where the largest absolute difference is, with DoF names."""
    idx = np.unravel_index(np.argmax(np.abs(diff)), diff.shape)
    if diff.ndim == 1:
        return f"entry {p.v_names[idx[0]]} diff {diff[idx]:.3e}"
    r, c = idx
    col = p.v_names[c] if cols_are_v else str(c)
    row = p.v_names[r] if diff.shape[0] == len(p.v_names) else str(r)
    return f"entry ({row}, {col}) diff {diff[idx]:.3e}"


def check(p: Pair, errors, quantity: str, i: int, ours: np.ndarray, ref: np.ndarray) -> None:
    assert ours.shape == ref.shape, (quantity, ours.shape, ref.shape)
    assert ours.dtype == np.float64
    e = rel_err(ours, ref)
    errors(quantity, e, f"{p.label}, config {i}")
    assert e <= RTOL, (
        f"{quantity} differs from Pinocchio for {p.label}, config {i}: relative error "
        f"{e:.3e} (norm {np.linalg.norm(ref):.3e}); largest at {worst(p, ours - ref)}"
    )


# ----------------------------------------------------------------------------- model


def test_urdf_parses_with_46_revolute_joints_and_a_free_flyer(pair: Pair) -> None:
    m = pair.model
    kinds = [m.joints[i].shortname() for i in range(1, m.njoints)]
    assert kinds.count("JointModelFreeFlyer") == 1
    assert kinds[0] == "JointModelFreeFlyer"
    revolute = [k for k in kinds if k in REVOLUTE]
    assert len(revolute) == 46, sorted(set(kinds))
    assert len(kinds) == 47
    assert m.names[1] == "root_joint"
    assert sorted(m.names[2:]) == sorted(pair.ours.dof_names)
    for f in FRAMES:
        assert m.existFrame(f), f


def test_total_mass_is_bmi_times_height_squared(pair: Pair) -> None:
    h, bmi = pair.ours.height, pair.ours.bmi
    expected = bmi * h * h
    assert pair.ours.mass == pytest.approx(expected, rel=1e-12)
    assert pin.computeTotalMass(pair.model) == pytest.approx(expected, rel=1e-12)


def test_limits_match_urdf(pair: Pair) -> None:
    pm, o = pair.model, pair.ours
    lo = np.concatenate([np.full(7, np.nan), o.lower_limits])[pair.pq][7:]
    hi = np.concatenate([np.full(7, np.nan), o.upper_limits])[pair.pq][7:]
    np.testing.assert_allclose(pm.lowerPositionLimit[7:], lo, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(pm.upperPositionLimit[7:], hi, rtol=1e-12, atol=1e-12)
    eff = np.concatenate([np.full(6, np.nan), o.tau_max])[pair.pv][6:]
    np.testing.assert_allclose(pm.effortLimit[6:], eff, rtol=1e-12)
    vel = np.concatenate([np.full(6, np.nan), o.velocity_limits])[pair.pv][6:]
    np.testing.assert_allclose(pm.velocityLimit[6:], vel, rtol=1e-12)
    assert (o.lower_limits < o.upper_limits).all()


def test_neutral_configuration_is_valid(pair: Pair) -> None:
    q = pair.ours.neutral_configuration()
    assert q.shape == (pair.ours.nq,)
    assert np.linalg.norm(q[3:7]) == pytest.approx(1.0, abs=1e-12)
    assert (q[7:] >= pair.ours.lower_limits - 1e-12).all()
    assert (q[7:] <= pair.ours.upper_limits + 1e-12).all()


# -------------------------------------------------------------------------- dynamics


def test_mass_matrix(pair: Pair, errors) -> None:
    for i, q, _, _ in random_states(pair, seed_of(pair)):
        ref = pin.crba(pair.model, pair.data, pair.to_pin_q(q)).copy()
        ref = np.triu(ref) + np.triu(ref, 1).T
        ours = pair.ours.mass_matrix(q)
        # dhm fills the 6 x 6 root block entry by entry: symmetric up to rounding.
        assert rel_err(ours, ours.T) <= 1e-14
        check(pair, errors, "mass_matrix", i, ours[np.ix_(pair.pv, pair.pv)], ref)


def test_bias_forces(pair: Pair, errors) -> None:
    for i, q, v, _ in random_states(pair, seed_of(pair)):
        ref = pin.nonLinearEffects(pair.model, pair.data, pair.to_pin_q(q), pair.to_pin_v(v))
        check(pair, errors, "bias (nonLinearEffects)", i, pair.ours.bias(q, v)[pair.pv], ref)


def test_gravity(pair: Pair, errors) -> None:
    for i, q, _, _ in random_states(pair, seed_of(pair)):
        ref = pin.computeGeneralizedGravity(pair.model, pair.data, pair.to_pin_q(q))
        check(pair, errors, "gravity", i, pair.ours.gravity(q)[pair.pv], ref)


def test_rnea(pair: Pair, errors) -> None:
    for i, q, v, a in random_states(pair, seed_of(pair)):
        ref = pin.rnea(
            pair.model, pair.data, pair.to_pin_q(q), pair.to_pin_v(v), pair.to_pin_v(a)
        )
        check(pair, errors, "rnea", i, pair.ours.rnea(q, v, a)[pair.pv], ref)


def test_rnea_is_mass_matrix_times_a_plus_bias(pair: Pair) -> None:
    for _, q, v, a in random_states(pair, seed_of(pair) + 1):
        o = pair.ours
        tau = o.rnea(q, v, a)
        expect = o.mass_matrix(q) @ a + o.bias(q, v)
        assert rel_err(tau, expect) <= RTOL
        assert rel_err(o.bias(q, np.zeros(o.nv)), o.gravity(q)) <= RTOL


# ------------------------------------------------------------------------ kinematics


def test_center_of_mass(pair: Pair, errors) -> None:
    for i, q, _, _ in random_states(pair, seed_of(pair)):
        ref = pin.centerOfMass(pair.model, pair.data, pair.to_pin_q(q)).copy()
        check(pair, errors, "com", i, pair.ours.com(q), ref)


def test_com_jacobian(pair: Pair, errors) -> None:
    for i, q, _, _ in random_states(pair, seed_of(pair)):
        ref = pin.jacobianCenterOfMass(pair.model, pair.data, pair.to_pin_q(q)).copy()
        check(pair, errors, "com_jacobian", i, pair.ours.com_jacobian(q)[:, pair.pv], ref)


@pytest.mark.parametrize("frame", FRAMES)
def test_frame_jacobian(pair: Pair, errors, frame: str) -> None:
    fid = pair.model.getFrameId(frame)
    for i, q, _, _ in random_states(pair, seed_of(pair)):
        pq = pair.to_pin_q(q)
        pin.computeJointJacobians(pair.model, pair.data, pq)
        pin.updateFramePlacements(pair.model, pair.data)
        ref = pin.getFrameJacobian(pair.model, pair.data, fid, pin.LOCAL_WORLD_ALIGNED)
        ours = pair.ours.frame_jacobian(frame, q)[:, pair.pv]
        check(pair, errors, f"frame_jacobian[{frame}]", i, ours, ref)


@pytest.mark.parametrize("frame", FRAMES)
def test_frame_placement(pair: Pair, errors, frame: str) -> None:
    fid = pair.model.getFrameId(frame)
    for i, q, _, _ in random_states(pair, seed_of(pair)):
        pin.framesForwardKinematics(pair.model, pair.data, pair.to_pin_q(q))
        ref = pair.data.oMf[fid].homogeneous
        ours = pair.ours.frame_placement(frame, q)
        check(pair, errors, f"frame_placement[{frame}]", i, ours, ref)
