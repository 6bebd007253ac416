"""The Python API of wsm.HumanModel: shapes, dtypes, argument checking, pickling, threads."""

from __future__ import annotations

import pickle
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import wsm
from wsm import _native


@pytest.fixture(scope="module")
def model() -> wsm.HumanModel:
    return wsm.HumanModel(1.75, 24.0)


@pytest.fixture(scope="module")
def state(model):
    rng = np.random.default_rng(7)
    q = model.neutral_configuration()
    q[7:] = rng.uniform(model.lower_limits, model.upper_limits)
    quat = rng.normal(size=4)
    q[3:7] = quat / np.linalg.norm(quat)
    v = rng.normal(size=model.nv)
    a = rng.normal(size=model.nv)
    return q, v, a


# ------------------------------------------------------------------------- the API


def test_sizes_and_names(model) -> None:
    assert model.nq == 53 and model.nv == 52
    names = model.dof_names
    assert isinstance(names, list) and len(names) == 46
    assert all(isinstance(n, str) for n in names)
    assert len(set(names)) == 46
    assert "right_shoulder_flexion" in names and "left_knee_flexion" in names
    frames = model.frame_names
    for f in ["pelvis", "left_grip", "right_grip", "left_sole", "right_sole", "gaze"]:
        assert f in frames
    assert model.height == 1.75 and model.bmi == 24.0 and model.sex == "male"
    assert model.mass == pytest.approx(24.0 * 1.75**2, rel=1e-12)


def test_result_shapes_and_dtypes(model, state) -> None:
    q, v, a = state
    nv = model.nv
    expected = {
        "neutral_configuration": (model.neutral_configuration(), (53,)),
        "mass_matrix": (model.mass_matrix(q), (nv, nv)),
        "bias": (model.bias(q, v), (nv,)),
        "gravity": (model.gravity(q), (nv,)),
        "rnea": (model.rnea(q, v, a), (nv,)),
        "frame_jacobian": (model.frame_jacobian("right_grip", q), (6, nv)),
        "frame_placement": (model.frame_placement("right_grip", q), (4, 4)),
        "com": (model.com(q), (3,)),
        "com_jacobian": (model.com_jacobian(q), (3, nv)),
        "tau_max": (model.tau_max, (46,)),
        "lower_limits": (model.lower_limits, (46,)),
        "upper_limits": (model.upper_limits, (46,)),
        "velocity_limits": (model.velocity_limits, (46,)),
    }
    for name, (arr, shape) in expected.items():
        assert isinstance(arr, np.ndarray), name
        assert arr.dtype == np.float64, name
        assert arr.shape == shape, name
        assert arr.flags.c_contiguous and arr.flags.writeable, name
        assert np.isfinite(arr).all(), name
    assert (model.tau_max > 0).all()


def test_placement_is_rigid_transform(model, state) -> None:
    q, _, _ = state
    t = model.frame_placement("left_sole", q)
    r = t[:3, :3]
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(r) == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_array_equal(t[3], [0.0, 0.0, 0.0, 1.0])


def test_neutral_pose_stands_on_the_ground(model) -> None:
    q = model.neutral_configuration()
    for side in ("left", "right"):
        t = model.frame_placement(f"{side}_sole", q)
        assert abs(t[2, 3]) < 1e-9
        np.testing.assert_allclose(t[:3, :3], np.eye(3), atol=1e-12)
    c = model.com(q)
    assert 0.4 * 1.75 < c[2] < 0.65 * 1.75


def test_urdf_is_text(model) -> None:
    u = model.urdf()
    assert isinstance(u, str) and u.lstrip().startswith("<")
    assert "<robot" in u and 'name="pelvis"' in u


def test_results_are_fresh_arrays(model, state) -> None:
    q, _, _ = state
    m1 = model.mass_matrix(q)
    m1[:] = 0.0
    assert np.abs(model.mass_matrix(q)).max() > 0.0


def test_facade_accepts_array_likes(model, state) -> None:
    q, v, _ = state
    ref = model.bias(q, v)
    np.testing.assert_array_equal(model.bias(list(q), tuple(v)), ref)
    # Strided (non-contiguous) views and misaligned buffers are copied by np.require.
    qs = np.zeros(2 * q.size)
    qs[::2] = q
    np.testing.assert_array_equal(model.bias(qs[::2], v), ref)
    np.testing.assert_array_equal(model.bias(misaligned(q), misaligned(v)), ref)
    # A row of a Fortran-ordered matrix (strided) and float32 input.
    q_row = np.asfortranarray(np.stack([q, q]))[0]
    assert not q_row.flags.c_contiguous
    np.testing.assert_array_equal(model.gravity(q_row), model.gravity(q))
    np.testing.assert_array_equal(model.gravity(q.astype(">f8")), model.gravity(q))
    q32 = q.astype(np.float32)
    np.testing.assert_array_equal(model.gravity(q32), model._m.gravity(q32.astype(np.float64)))


def test_pickle_round_trip(model, state) -> None:
    q, _, _ = state
    m2 = pickle.loads(pickle.dumps(model))
    assert isinstance(m2, wsm.HumanModel)
    assert (m2.height, m2.bmi, m2.sex) == (model.height, model.bmi, model.sex)
    np.testing.assert_array_equal(m2.mass_matrix(q), model.mass_matrix(q))
    n2 = pickle.loads(pickle.dumps(model._m))
    np.testing.assert_array_equal(n2.mass_matrix(q), model.mass_matrix(q))


def test_threads_give_the_same_results(model, state) -> None:
    q, v, a = state
    ref = model.rnea(q, v, a)
    with ThreadPoolExecutor(4) as ex:
        out = list(ex.map(lambda _: model.rnea(q, v, a), range(64)))
    for o in out:
        np.testing.assert_array_equal(o, ref)


def test_female_model_differs(state) -> None:
    q, _, _ = state
    f = wsm.HumanModel(1.75, 24.0, sex="female")
    m = wsm.HumanModel(1.75, 24.0, sex="Male")
    assert f.sex == "female" and m.sex == "male"
    assert not np.allclose(f.mass_matrix(q), m.mass_matrix(q))


# ------------------------------------------------------------------- bad arguments


def misaligned(x: np.ndarray) -> np.ndarray:
    """A copy of x in a float64 array whose data pointer is not 8-byte aligned."""
    buf = np.zeros(x.size * 8 + 1, dtype=np.uint8)
    out = np.frombuffer(buf.data, dtype=np.float64, count=x.size, offset=1)
    assert not out.flags.aligned
    out[...] = x
    return out


@pytest.mark.parametrize(
    "height,bmi,sex,match",
    [
        (-1.0, 24.0, "male", "height"),
        (0.0, 24.0, "male", "height"),
        (0.3, 24.0, "male", "height"),
        (3.0, 24.0, "male", "height"),
        (float("nan"), 24.0, "male", "height"),
        (1.75, 80.0, "male", "BMI"),
        (1.75, 0.0, "male", "BMI"),
        (1.75, float("inf"), "male", "BMI"),
        (1.75, 24.0, "robot", "sex"),
        (1.75, 24.0, "", "sex"),
        ("tall", 24.0, "male", "number"),
    ],
)
def test_bad_morphology_raises_value_error(height, bmi, sex, match) -> None:
    with pytest.raises(ValueError, match=match):
        wsm.HumanModel(height, bmi, sex)


def test_bad_morphology_native_raises_value_error() -> None:
    with pytest.raises(ValueError, match="height"):
        _native.HumanModel(0.3, 24.0)
    with pytest.raises(ValueError, match="BMI"):
        _native.HumanModel(1.75, 80.0)
    with pytest.raises(ValueError, match="sex"):
        _native.HumanModel(1.75, 24.0, "other")
    with pytest.raises(ValueError):
        wsm.HumanModel(1.75, 24.0, sex=None)  # type: ignore[arg-type]


def test_error_message_names_the_value() -> None:
    with pytest.raises(ValueError) as e:
        wsm.HumanModel(0.3, 24.0)
    assert "0.3" in str(e.value)
    with pytest.raises(ValueError) as e:
        wsm.HumanModel(1.75, 80.0)
    assert "80" in str(e.value)


def calls(model, q, v, a):
    """Every array-taking method, as (name, thunk(q, v, a))."""
    return [
        ("mass_matrix", lambda q, v, a: model.mass_matrix(q)),
        ("bias", lambda q, v, a: model.bias(q, v)),
        ("gravity", lambda q, v, a: model.gravity(q)),
        ("rnea", lambda q, v, a: model.rnea(q, v, a)),
        ("frame_jacobian", lambda q, v, a: model.frame_jacobian("gaze", q)),
        ("frame_placement", lambda q, v, a: model.frame_placement("gaze", q)),
        ("com", lambda q, v, a: model.com(q)),
        ("com_jacobian", lambda q, v, a: model.com_jacobian(q)),
    ]


@pytest.mark.parametrize("facade", [True, False], ids=["facade", "native"])
def test_wrong_lengths_raise_value_error(model, state, facade) -> None:
    q, v, a = state
    m = model if facade else model._m
    for _name, f in calls(m, q, v, a):
        with pytest.raises(ValueError, match="shape"):
            f(q[:-1], v, a)
        with pytest.raises(ValueError, match="shape"):
            f(np.append(q, 0.0), v, a)
        with pytest.raises(ValueError, match="shape"):
            f(q.reshape(1, -1), v, a)
        with pytest.raises(ValueError, match="shape"):
            f(np.float64(1.0), v, a)
    with pytest.raises(ValueError, match="v"):
        m.bias(q, v[:10])
    with pytest.raises(ValueError, match="a"):
        m.rnea(q, v, np.zeros(53))


@pytest.mark.parametrize("facade", [True, False], ids=["facade", "native"])
def test_non_finite_values_raise_value_error(model, state, facade) -> None:
    q, v, a = state
    m = model if facade else model._m
    for bad in (np.nan, np.inf, -np.inf):
        for _name, f in calls(m, q, v, a):
            qb = q.copy()
            qb[20] = bad
            with pytest.raises(ValueError, match="finite"):
                f(qb, v, a)
        vb = v.copy()
        vb[3] = bad
        with pytest.raises(ValueError, match="finite"):
            m.bias(q, vb)
        ab = a.copy()
        ab[40] = bad
        with pytest.raises(ValueError, match="finite"):
            m.rnea(q, v, ab)


@pytest.mark.parametrize("facade", [True, False], ids=["facade", "native"])
def test_non_unit_quaternion_raises_value_error(model, state, facade) -> None:
    q, v, a = state
    m = model if facade else model._m
    for scale in (0.0, 0.5, 1.0 + 1e-3):
        qb = q.copy()
        qb[3:7] *= scale
        for _name, f in calls(m, q, v, a):
            with pytest.raises(ValueError, match="quaternion"):
                f(qb, v, a)


def test_unknown_frame_raises_value_error(model, state) -> None:
    q, _, _ = state
    for m in (model, model._m):
        with pytest.raises(ValueError, match="unknown frame"):
            m.frame_jacobian("third_hand", q)
        with pytest.raises(ValueError, match="unknown frame"):
            m.frame_placement("", q)
    with pytest.raises(ValueError):
        model.frame_jacobian(3, q)  # type: ignore[arg-type]


def test_native_rejects_non_contiguous_misaligned_and_wrong_dtype(model, state) -> None:
    """The extension itself never reads a strided, misaligned or non-float64 buffer as if it
    were a plain C array (the facade converts these; see test_facade_accepts_array_likes)."""
    q, v, _ = state
    n = model._m
    qs = np.zeros(2 * q.size)
    qs[::2] = q
    with pytest.raises(ValueError, match="C-contiguous"):
        n.gravity(qs[::2])
    # A row of a Fortran-ordered matrix: 1-D, strided.
    v_row = np.asfortranarray(np.stack([v, v]))[0]
    assert not v_row.flags.c_contiguous
    with pytest.raises(ValueError, match="C-contiguous"):
        n.bias(q, v_row)
    with pytest.raises(ValueError, match="aligned"):
        n.gravity(misaligned(q))
    with pytest.raises(ValueError, match="float64"):
        n.gravity(q.astype(np.float32))
    with pytest.raises(ValueError, match="float64"):
        n.gravity(q.astype(">f8"))  # non-native byte order
    with pytest.raises(ValueError, match="float64"):
        n.gravity(list(q))
    with pytest.raises(ValueError, match="float64"):
        n.gravity(None)


def test_facade_rejects_garbage(model) -> None:
    with pytest.raises(ValueError):
        model.gravity("not an array")
    with pytest.raises(ValueError):
        model.gravity({"q": 1})
    with pytest.raises(ValueError):
        model.gravity(None)


def test_fuzzed_arguments_raise_exceptions_not_crashes(model, state) -> None:
    """Garbage of every kind into every native method: only ValueError / TypeError."""
    q, v, a = state
    n = model._m
    ro = q.copy()
    ro.flags.writeable = False
    garbage = [
        None, 0, 1.5, "q", b"q", [], {}, object(), np.float64(0.0),
        np.zeros(0), np.zeros(10**6), np.zeros((53, 1)), np.zeros((1, 53)), np.zeros((0, 53)),
        np.zeros(53, dtype=np.int64), np.zeros(53, dtype=np.complex128),
        np.zeros(53, dtype=object), np.zeros(53, dtype=bool), q[::-1], q.astype(np.float32),
        np.full(53, 1e308), np.full(53, -1e308),
    ]
    good_q_like = [ro, np.full(53, 1e300) / 1e300]
    for g in garbage + good_q_like:
        for f in (n.mass_matrix, n.gravity, n.com, n.com_jacobian):
            try:
                f(g)
            except (ValueError, TypeError):
                pass
        for f in (n.bias,):
            for args in ((g, v), (q, g)):
                try:
                    f(*args)
                except (ValueError, TypeError):
                    pass
        for args in ((g, v, a), (q, g, a), (q, v, g)):
            try:
                n.rnea(*args)
            except (ValueError, TypeError):
                pass
        for name in ("gaze", g):
            for f in (n.frame_jacobian, n.frame_placement):
                try:
                    f(name, g)
                except (ValueError, TypeError):
                    pass
    # Huge but finite values: finite or inf/nan results, never a crash.
    qh = q.copy()
    qh[:3] = 1e300
    qh[7:] = 1e12
    n.rnea(qh, np.full(52, 1e200), np.full(52, 1e200))
    # A read-only input is fine.
    np.testing.assert_array_equal(n.gravity(ro), n.gravity(q))
