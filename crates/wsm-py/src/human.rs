//! `wsm._native.HumanModel`: a scaled [`dhm`] human and its rigid-body algorithms. The
//! Python class `wsm.HumanModel` subclasses it only to convert array-likes
//! (`np.require`) before calling in; every docstring of both is written here.

use std::sync::{Mutex, MutexGuard};

use dhm::{Data, Model, Morphology, Sex};
use nalgebra::{DMatrix, DVector, Matrix3xX, Matrix6xX};
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::args::{f64_vector, value_error};

/// Tolerance on the norm of the pelvis quaternion: |‖quat‖ − 1| must not exceed it.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-6;

/// A 1-D `float64` array of length `len` (see [`f64_vector`]) as a [`DVector`].
fn vector_arg(obj: &Bound<'_, PyAny>, len: usize, what: &str) -> PyResult<DVector<f64>> {
    Ok(DVector::from_vec(f64_vector(obj, Some(len), what, false)?))
}

/// Like [`vector_arg`] for a configuration q, plus the unit-quaternion check.
fn configuration_arg(obj: &Bound<'_, PyAny>, nq: usize) -> PyResult<DVector<f64>> {
    let q = vector_arg(obj, nq, "q")?;
    let n = q.fixed_rows::<4>(3).norm();
    if (n - 1.0).abs() > QUATERNION_NORM_TOLERANCE {
        return Err(value_error(format!(
            "the pelvis quaternion q[3:7] has norm {n}, expected 1 (normalise it)"
        )));
    }
    Ok(q)
}

/// A new 1-D numpy array from a slice.
fn vector_out<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// A new row-major 2-D numpy array from a column-major nalgebra matrix.
fn matrix_out<'py, R, C, S>(
    py: Python<'py>,
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> Bound<'py, PyArray2<f64>>
where
    R: nalgebra::Dim,
    C: nalgebra::Dim,
    S: nalgebra::RawStorage<f64, R, C>,
{
    let (r, c) = m.shape();
    Array2::from_shape_fn((r, c), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// The `sex` argument: `"male"` or `"female"` (case-insensitive); anything else is a
/// `ValueError`.
struct SexArg(Sex);

impl<'a, 'py> FromPyObject<'a, 'py> for SexArg {
    type Error = PyErr;

    fn extract(obj: pyo3::Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        let name: String = obj.extract().map_err(|_| {
            value_error(format!(
                "sex must be 'male' or 'female', got {}",
                obj.as_any()
            ))
        })?;
        name.parse()
            .map(SexArg)
            .map_err(|e: dhm::MorphologyError| value_error(e.to_string()))
    }
}

/// A scaled virtual worker and its rigid-body dynamics: `HumanModel(height, bmi,
/// sex="male")`.
///
/// `height` is the stature [m] (1.30–2.20), `bmi` the body-mass index [kg/m²] (14–50; the
/// body mass is `bmi * height**2` [kg]), `sex` `"male"` or `"female"` (case-insensitive:
/// de Leva's segment table and the strength factors). A morphology outside the range of
/// the anthropometric tables, or an unknown sex, raises `ValueError`.
///
/// Conventions (Pinocchio's free flyer; world x forward, y left, z up, gravity −9.81 m/s²
/// along z): `q` (nq = 53) is the pelvis position [m], the pelvis quaternion (x, y, z, w)
/// and the 46 joint angles [rad] in `dof_names` order; `v` (nv = 52) the pelvis linear
/// [m/s] and angular [rad/s] velocity in the pelvis frame, then the 46 joint rates; `a` =
/// dv/dt. Generalized forces (nv,) are the wrench on the free pelvis (pelvis frame) then
/// the joint torques [N·m]. The pelvis quaternion must have unit norm (within
/// `QUATERNION_NORM_TOLERANCE`).
///
/// Array arguments: `wsm.HumanModel` takes any array-like (converted with `np.require(x,
/// np.float64, ["C", "A"])`); the bare `wsm._native.HumanModel` takes only C-contiguous,
/// aligned, native-order float64 arrays. Values must be finite; anything else raises
/// `ValueError`. Every result is a new float64 array. Computations release the GIL, so
/// threads evaluate models in parallel. Models pickle by morphology (rebuilt on
/// unpickling), for process pools and Dask workers.
#[pyclass(name = "HumanModel", module = "wsm._native", frozen, subclass)]
pub struct HumanModel {
    /// The immutable model.
    model: Model,
    /// Its validated morphology.
    morphology: Morphology,
    /// Workspace reused by every call (locked for the duration of one computation).
    data: Mutex<Data>,
}

impl HumanModel {
    /// The workspace; a poisoned lock (a panic in an earlier call) is recovered, since
    /// every algorithm overwrites the fields it reads.
    fn data(&self) -> MutexGuard<'_, Data> {
        self.data.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Frame index by name, or a `ValueError` listing the known frames.
    fn frame(&self, name: &Bound<'_, PyAny>) -> PyResult<dhm::FrameId> {
        let name: String = name
            .extract()
            .map_err(|_| value_error(format!("frame name must be a str, got {name}")))?;
        self.model.frame_id(&name).ok_or_else(|| {
            let known: Vec<&str> = self.model.frames.iter().map(|f| f.name.as_str()).collect();
            value_error(format!(
                "unknown frame {name:?}; known frames: {}",
                known.join(", ")
            ))
        })
    }

    /// Runs `f` on the model, the workspace and the checked configuration `q` with the
    /// GIL released.
    fn at<T: Send>(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        f: impl FnOnce(&Model, &mut Data, &DVector<f64>) -> T + Send,
    ) -> PyResult<T> {
        let q = configuration_arg(q, self.model.nq())?;
        Ok(py.detach(|| {
            let mut data = self.data();
            f(&self.model, &mut data, &q)
        }))
    }

    /// A velocity-sized argument.
    fn velocity(&self, v: &Bound<'_, PyAny>, what: &str) -> PyResult<DVector<f64>> {
        vector_arg(v, self.model.nv(), what)
    }
}

#[pymethods]
impl HumanModel {
    #[new]
    #[pyo3(signature = (height, bmi, sex = SexArg(Sex::Male)))]
    fn new(
        py: Python<'_>,
        height: &Bound<'_, PyAny>,
        bmi: &Bound<'_, PyAny>,
        sex: SexArg,
    ) -> PyResult<Self> {
        let number = |x: &Bound<'_, PyAny>| {
            x.extract::<f64>()
                .map_err(|e| value_error(format!("height and bmi must be numbers: {e}")))
        };
        let (height, bmi, sex) = (number(height)?, number(bmi)?, sex.0);
        let morphology =
            Morphology::new(height, bmi, sex).map_err(|e| value_error(e.to_string()))?;
        let model = py
            .detach(|| dhm::build_human(&morphology))
            .map_err(|e| value_error(e.to_string()))?;
        let data = Mutex::new(Data::new(&model));
        Ok(HumanModel {
            model,
            morphology,
            data,
        })
    }

    /// Stature [m].
    #[getter]
    fn height(&self) -> f64 {
        self.morphology.height_m
    }

    /// Body-mass index [kg/m²].
    #[getter]
    fn bmi(&self) -> f64 {
        self.morphology.bmi
    }

    /// `"male"` or `"female"`.
    #[getter]
    fn sex(&self) -> &'static str {
        match self.morphology.sex {
            Sex::Male => "male",
            Sex::Female => "female",
        }
    }

    /// Configuration size (7 pelvis coordinates + 46 joint angles = 53).
    #[getter]
    fn nq(&self) -> usize {
        self.model.nq()
    }

    /// Velocity size (6 pelvis DoFs + 46 joint rates = 52).
    #[getter]
    fn nv(&self) -> usize {
        self.model.nv()
    }

    /// Names of the 46 actuated DoFs, in ν order after the 6 pelvis DoFs (`v[6 + k]` and
    /// `q[7 + k]` belong to `dof_names[k]`); also the URDF joint names.
    #[getter]
    fn dof_names(&self) -> Vec<String> {
        self.model.dofs.iter().map(|d| d.name.clone()).collect()
    }

    /// Names of the frames: one per body (`pelvis`, `right_hand`, …), plus `gaze`,
    /// `vertex`, `left_grip`/`right_grip` and `left_sole`/`right_sole`.
    #[getter]
    fn frame_names(&self) -> Vec<String> {
        self.model.frames.iter().map(|f| f.name.clone()).collect()
    }

    /// Total body mass [kg] (= BMI · height²).
    #[getter]
    fn mass(&self) -> f64 {
        self.model.total_mass()
    }

    /// Torque capacities of the actuated DoFs [N·m], shape (nv − 6,).
    #[getter]
    fn tau_max<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, self.model.tau_max().as_slice())
    }

    /// Lower joint limits of the actuated DoFs [rad], shape (nv − 6,).
    #[getter]
    fn lower_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v: Array1<f64> = self.model.dofs.iter().map(|d| d.lower).collect();
        v.into_pyarray(py)
    }

    /// Upper joint limits of the actuated DoFs [rad], shape (nv − 6,).
    #[getter]
    fn upper_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v: Array1<f64> = self.model.dofs.iter().map(|d| d.upper).collect();
        v.into_pyarray(py)
    }

    /// Joint velocity bounds of the actuated DoFs [rad/s], shape (nv − 6,).
    #[getter]
    fn velocity_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v: Array1<f64> = self.model.dofs.iter().map(|d| d.velocity_max).collect();
        v.into_pyarray(py)
    }

    /// URDF text of the model. The root link is `pelvis`; load it with a free-flyer root
    /// joint, e.g. `pin.buildModelFromXML(urdf, pin.JointModelFreeFlyer())`. Lengths in m,
    /// masses in kg, inertias in kg·m², limits in rad, rad/s and N·m.
    fn urdf(&self, py: Python<'_>) -> String {
        py.detach(|| self.model.to_urdf())
    }

    /// The standing N-pose q, shape (nq,): soles flat on the ground z = 0, the feet
    /// midpoint under the pelvis at the world origin.
    fn neutral_configuration<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, self.model.neutral.as_slice())
    }

    /// Joint-space mass matrix M(q), shape (nv, nv), symmetric positive definite [kg,
    /// kg·m, kg·m²].
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let m: DMatrix<f64> = self.at(py, q, |model, data, q| dhm::crba(model, data, q).clone())?;
        Ok(matrix_out(py, &m))
    }

    /// Bias forces h(q, ν) = C(q, ν)ν + g(q), shape (nv,) [N, N·m] (Pinocchio's
    /// `nonLinearEffects`).
    fn bias<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let v = self.velocity(v, "v")?;
        let h = self.at(py, q, |model, data, q| {
            dhm::nonlinear_effects(model, data, q, &v).clone()
        })?;
        Ok(vector_out(py, h.as_slice()))
    }

    /// Generalized gravity forces g(q), shape (nv,) [N, N·m].
    fn gravity<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let g = self.at(py, q, |model, data, q| dhm::gravity(model, data, q).clone())?;
        Ok(vector_out(py, g.as_slice()))
    }

    /// Inverse dynamics τ = M(q) a + h(q, ν), shape (nv,) [N, N·m]; the first 6 entries
    /// are the wrench the free pelvis would need (pelvis frame).
    fn rnea<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let v = self.velocity(v, "v")?;
        let a = self.velocity(a, "a")?;
        let tau = self.at(py, q, |model, data, q| {
            dhm::rnea(model, data, q, &v, &a).clone()
        })?;
        Ok(vector_out(py, tau.as_slice()))
    }

    /// LOCAL_WORLD_ALIGNED Jacobian of frame `name`, shape (6, nv): rows 0–2 map ν to the
    /// linear velocity of the frame origin [m/s], rows 3–5 to its angular velocity
    /// [rad/s], world axes. An unknown frame raises `ValueError`.
    fn frame_jacobian<'py>(
        &self,
        py: Python<'py>,
        name: &Bound<'py, PyAny>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let f = self.frame(name)?;
        let nv = self.model.nv();
        let j: Matrix6xX<f64> = self.at(py, q, |model, data, q| {
            dhm::forward_kinematics(model, data, q);
            let mut j = Matrix6xX::zeros(nv);
            dhm::frame_jacobian(model, data, f, &mut j);
            j
        })?;
        Ok(matrix_out(py, &j))
    }

    /// World placement of frame `name` as a 4 × 4 homogeneous matrix (rotation,
    /// translation [m]).
    fn frame_placement<'py>(
        &self,
        py: Python<'py>,
        name: &Bound<'py, PyAny>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let f = self.frame(name)?;
        let m = self.at(py, q, |model, data, q| {
            dhm::forward_kinematics(model, data, q);
            dhm::frame_placement(model, data, f).to_homogeneous()
        })?;
        Ok(matrix_out(py, &m))
    }

    /// Whole-body centre of mass in the world frame [m], shape (3,).
    fn com<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let c = self.at(py, q, dhm::center_of_mass)?;
        Ok(vector_out(py, c.as_slice()))
    }

    /// Centre-of-mass Jacobian, shape (3, nv): ċ = J_com(q) ν [m/s].
    fn com_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let j: Matrix3xX<f64> = self.at(py, q, |model, data, q| {
            dhm::com_jacobian(model, data, q).clone()
        })?;
        Ok(matrix_out(py, &j))
    }

    /// Pickle support: a model is rebuilt from its morphology (as its own class).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.get();
        let args = (this.height(), this.bmi(), this.sex());
        (slf.get_type(), args).into_pyobject(py)
    }

    fn __repr__(slf: &Bound<'_, Self>) -> PyResult<String> {
        let this = slf.get();
        Ok(format!(
            "{}(height={}, bmi={}, sex={:?})",
            slf.get_type().name()?,
            this.morphology.height_m,
            this.morphology.bmi,
            this.sex()
        ))
    }
}
