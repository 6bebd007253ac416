//! # `wsm._native` — Python bindings of wsm
//!
//! The private extension module behind the `wsm` Python package (`python/wsm/`):
//!
//! * [`HumanModel`]: a scaled [`dhm`] human (height × BMI × sex) and the rigid-body
//!   algorithms on it, every result a new numpy `float64` array;
//! * `Scenario` ([`scenario`]): a validated scenario and its population grid;
//! * `evaluate`, `evaluate_batch` ([`evaluation`]): the activity for one behaviour (costs,
//!   time series, MCAP recording) or for a batch of genomes × morphologies in parallel;
//! * `run_campaign`, `CampaignData` ([`campaign`]): a whole campaign, as `wsm campaign`,
//!   and its archive/log, saved and loaded as a run directory;
//! * `Optimizer` ([`optimizer`]): the campaign's ask/tell state machine, so that a
//!   Python driver (a Dask cluster, say) reproduces `run_campaign` exactly.
//!
//! Contract of every function taking arrays:
//! * arrays must be numpy arrays of the documented dtype (`float64`, `int64`, `bool`),
//!   shape, C-contiguous and aligned, with finite values (unless documented otherwise,
//!   as the optional costs of `Optimizer.tell`); anything else raises
//!   `ValueError` (rust-numpy's `as_slice()` would silently read a Fortran-ordered array,
//!   so contiguity is checked explicitly). The Python facade passes every input through
//!   `np.require(x, dtype, ["C", "A"])` first, so users can hand it any array-like;
//! * the pelvis quaternion q[3..7] (x, y, z, w) must be of unit norm within 1e-6: the
//!   algorithms (like Pinocchio's) assume a normalised quaternion;
//! * the computation itself runs with the GIL released (`py.detach`), so threads of a
//!   Dask or `concurrent.futures` pool evaluate models in parallel;
//! * nothing panics on user input; a panic inside the model (a bug) surfaces as
//!   `pyo3_runtime.PanicException`, never as an interpreter crash (a panic inside an
//!   evaluation of a batch is a failed evaluation, as in a campaign).
//!
//! Conventions (Pinocchio's free flyer): q ∈ ℝ⁵³ = (pelvis position [m], pelvis
//! quaternion (x, y, z, w), 46 joint angles [rad]); ν ∈ ℝ⁵² = (pelvis linear [m/s] and
//! angular [rad/s] velocity in the pelvis frame, 46 joint rates [rad/s]); world z up,
//! gravity −9.81 m/s² along z.

mod args;
mod campaign;
mod convert;
mod evaluation;
mod optimizer;
mod scenario;

use std::sync::{Mutex, MutexGuard};

use dhm::{Data, Model, Morphology, Sex};
use nalgebra::{DMatrix, DVector, Matrix3xX, Matrix6xX};
use numpy::ndarray::{Array1, Array2};
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArrayDyn, PyArrayMethods, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use args::value_error;

/// Tolerance on the norm of the pelvis quaternion: |‖quat‖ − 1| must not exceed it.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-6;

/// Copies a 1-D `float64` numpy array of length `len` into a [`DVector`], checking type,
/// dimension, length, C-contiguity, alignment and finiteness. `what` names the argument
/// in error messages.
fn vector_arg(obj: &Bound<'_, PyAny>, len: usize, what: &str) -> PyResult<DVector<f64>> {
    let arr = obj.cast::<PyArrayDyn<f64>>().map_err(|_| {
        let got = match obj.cast::<PyUntypedArray>() {
            Ok(a) => format!("an array of dtype {}", a.dtype()),
            Err(_) => obj
                .get_type()
                .name()
                .map_or_else(|_| "an object".to_string(), |n| format!("a {n}")),
        };
        value_error(format!(
            "{what} must be a numpy float64 array (native byte order) of shape ({len},), got {got}"
        ))
    })?;
    if arr.ndim() != 1 || arr.len() != len {
        return Err(value_error(format!(
            "{what} must have shape ({len},), got shape {:?}",
            arr.shape()
        )));
    }
    if !arr.is_c_contiguous() {
        return Err(value_error(format!(
            "{what} must be a C-contiguous array (pass it through np.ascontiguousarray)"
        )));
    }
    let ro = arr
        .try_readonly()
        .map_err(|e| value_error(format!("{what} cannot be borrowed: {e}")))?;
    let s = ro
        .as_slice()
        .map_err(|e| value_error(format!("{what} is not contiguous and aligned: {e}")))?;
    if let Some(k) = s.iter().position(|x| !x.is_finite()) {
        return Err(value_error(format!("{what}[{k}] = {} is not finite", s[k])));
    }
    Ok(DVector::from_column_slice(s))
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

/// A new row-major 2-D numpy array from a column-major nalgebra matrix view.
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

/// A scaled human model and its preallocated algorithm workspace.
///
/// Python: `wsm._native.HumanModel(height, bmi, sex="male")`. See the module docs for the
/// argument contract; the typed, documented facade is `wsm.HumanModel`.
#[pyclass(name = "HumanModel", module = "wsm._native", frozen)]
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
    fn frame(&self, name: &str) -> PyResult<dhm::FrameId> {
        self.model.frame_id(name).ok_or_else(|| {
            let known: Vec<&str> = self.model.frames.iter().map(|f| f.name.as_str()).collect();
            value_error(format!(
                "unknown frame {name:?}; known frames: {}",
                known.join(", ")
            ))
        })
    }

    /// Runs `f` on the model and workspace with the GIL released.
    fn compute<T: Send>(&self, py: Python<'_>, f: impl FnOnce(&Model, &mut Data) -> T + Send) -> T {
        py.detach(|| {
            let mut data = self.data();
            f(&self.model, &mut data)
        })
    }
}

#[pymethods]
impl HumanModel {
    /// Builds the model of a worker of stature `height` [m] and body-mass index `bmi`
    /// [kg/m²]; `sex` is `"male"` or `"female"` (case-insensitive).
    #[new]
    #[pyo3(signature = (height, bmi, sex = "male"))]
    fn new(py: Python<'_>, height: f64, bmi: f64, sex: &str) -> PyResult<Self> {
        let sex: Sex = sex
            .parse()
            .map_err(|e: dhm::MorphologyError| value_error(e.to_string()))?;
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

    /// Configuration size nq = 7 + 46.
    #[getter]
    fn nq(&self) -> usize {
        self.model.nq()
    }

    /// Velocity size nv = 6 + 46.
    #[getter]
    fn nv(&self) -> usize {
        self.model.nv()
    }

    /// Names of the actuated DoFs, in ν order after the 6 root DoFs (q order after the 7
    /// root coordinates).
    #[getter]
    fn dof_names(&self) -> Vec<String> {
        self.model.dofs.iter().map(|d| d.name.clone()).collect()
    }

    /// Names of the frames accepted by `frame_jacobian` / `frame_placement`.
    #[getter]
    fn frame_names(&self) -> Vec<String> {
        self.model.frames.iter().map(|f| f.name.clone()).collect()
    }

    /// Total mass [kg] (= BMI · height²).
    #[getter]
    fn mass(&self) -> f64 {
        self.model.total_mass()
    }

    /// Torque capacities τ_max of the actuated DoFs [N·m], shape (nv − 6,).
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

    /// URDF text of the model (root link `pelvis`; load with a free-flyer root joint).
    fn urdf(&self, py: Python<'_>) -> String {
        py.detach(|| self.model.to_urdf())
    }

    /// The standing N-pose, shape (nq,): soles flat on z = 0, feet midpoint under the
    /// pelvis at the world origin.
    fn neutral_configuration<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_out(py, self.model.neutral.as_slice())
    }

    /// Joint-space mass matrix M(q), shape (nv, nv) [kg, kg·m, kg·m²].
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = configuration_arg(q, self.model.nq())?;
        let m: DMatrix<f64> = self.compute(py, |model, data| dhm::crba(model, data, &q).clone());
        Ok(matrix_out(py, &m))
    }

    /// Bias forces h(q, ν) = C(q, ν)ν + g(q), shape (nv,) [N, N·m].
    fn bias<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = configuration_arg(q, self.model.nq())?;
        let v = vector_arg(v, self.model.nv(), "v")?;
        let h = self.compute(py, |model, data| {
            dhm::nonlinear_effects(model, data, &q, &v).clone()
        });
        Ok(vector_out(py, h.as_slice()))
    }

    /// Generalized gravity g(q), shape (nv,) [N, N·m].
    fn gravity<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = configuration_arg(q, self.model.nq())?;
        let g = self.compute(py, |model, data| dhm::gravity(model, data, &q).clone());
        Ok(vector_out(py, g.as_slice()))
    }

    /// Inverse dynamics τ = M(q)a + h(q, ν), shape (nv,) [N, N·m].
    fn rnea<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = configuration_arg(q, self.model.nq())?;
        let v = vector_arg(v, self.model.nv(), "v")?;
        let a = vector_arg(a, self.model.nv(), "a")?;
        let tau = self.compute(py, |model, data| dhm::rnea(model, data, &q, &v, &a).clone());
        Ok(vector_out(py, tau.as_slice()))
    }

    /// 6 × nv LOCAL_WORLD_ALIGNED Jacobian of frame `name`: rows = linear velocity of the
    /// frame origin [m/s], angular velocity [rad/s], world axes.
    fn frame_jacobian<'py>(
        &self,
        py: Python<'py>,
        name: &str,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let f = self.frame(name)?;
        let q = configuration_arg(q, self.model.nq())?;
        let nv = self.model.nv();
        let j: Matrix6xX<f64> = self.compute(py, |model, data| {
            dhm::forward_kinematics(model, data, &q);
            let mut j = Matrix6xX::zeros(nv);
            dhm::frame_jacobian(model, data, f, &mut j);
            j
        });
        Ok(matrix_out(py, &j))
    }

    /// World placement of frame `name` as a 4 × 4 homogeneous matrix (rotation, position
    /// [m]).
    fn frame_placement<'py>(
        &self,
        py: Python<'py>,
        name: &str,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let f = self.frame(name)?;
        let q = configuration_arg(q, self.model.nq())?;
        let m = self.compute(py, |model, data| {
            dhm::forward_kinematics(model, data, &q);
            dhm::frame_placement(model, data, f).to_homogeneous()
        });
        Ok(matrix_out(py, &m))
    }

    /// Centre of mass in the world [m], shape (3,).
    fn com<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = configuration_arg(q, self.model.nq())?;
        let c = self.compute(py, |model, data| dhm::center_of_mass(model, data, &q));
        Ok(vector_out(py, c.as_slice()))
    }

    /// Centre-of-mass Jacobian, shape (3, nv) [m/s per unit of ν].
    fn com_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = configuration_arg(q, self.model.nq())?;
        let j: Matrix3xX<f64> =
            self.compute(py, |model, data| dhm::com_jacobian(model, data, &q).clone());
        Ok(matrix_out(py, &j))
    }

    /// Pickle support: a model is rebuilt from its morphology.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.get();
        let args = (this.height(), this.bmi(), this.sex());
        (slf.get_type(), args).into_pyobject(py)
    }

    fn __repr__(&self) -> String {
        format!(
            "HumanModel(height={}, bmi={}, sex={:?})",
            self.morphology.height_m,
            self.morphology.bmi,
            self.sex()
        )
    }
}

/// The `wsm._native` extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<HumanModel>()?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<optimizer::PyOptimizer>()?;
    m.add_class::<campaign::CampaignData>()?;
    m.add_function(wrap_pyfunction!(evaluation::evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(evaluation::evaluate_batch, m)?)?;
    m.add_function(wrap_pyfunction!(campaign::run_campaign, m)?)?;
    m.add("PARAMETER_NAMES", wsm_core::wbc::OPTIMISED_NAMES.to_vec())?;
    m.add("ALGORITHMS", campaign::ALGORITHMS.to_vec())?;
    m.add("QUATERNION_NORM_TOLERANCE", QUATERNION_NORM_TOLERANCE)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
