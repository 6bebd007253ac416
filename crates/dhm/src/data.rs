//! [`Data`]: the preallocated workspace of the algorithms (Pinocchio's `Data`).
//!
//! Spatial quantities are expressed in the world frame at the world origin, with the
//! linear part first: a motion (v, ω) and a force (f, n).

use nalgebra::{DMatrix, DVector, Matrix3, Matrix3xX, Matrix6xX, Vector3};

use crate::model::Model;

/// Spatial inertia of a body or subtree about the world origin, world axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorldInertia {
    /// Mass [kg].
    pub mass: f64,
    /// First moment m·c [kg·m].
    pub h: Vector3<f64>,
    /// Rotational inertia about the world origin [kg·m²].
    pub i_o: Matrix3<f64>,
}

impl WorldInertia {
    /// Zero inertia.
    pub fn zero() -> Self {
        WorldInertia {
            mass: 0.0,
            h: Vector3::zeros(),
            i_o: Matrix3::zeros(),
        }
    }

    /// Adds another inertia (same frame).
    #[inline]
    pub fn add(&mut self, o: &WorldInertia) {
        self.mass += o.mass;
        self.h += o.h;
        self.i_o += o.i_o;
    }

    /// Momentum (f, n) of a motion (v, ω): f = m v + ω × h, n = h × v + I_O ω.
    #[inline]
    pub fn apply(&self, v: &Vector3<f64>, w: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        (
            v * self.mass + w.cross(&self.h),
            self.h.cross(v) + self.i_o * w,
        )
    }
}

/// Workspace of every algorithm, sized for one [`Model`]. Results are left in its fields.
#[derive(Debug, Clone)]
pub struct Data {
    /// World rotation of each link frame.
    pub rot: Vec<Matrix3<f64>>,
    /// World position of each link frame origin [m].
    pub pos: Vec<Vector3<f64>>,
    /// Motion subspace (linear part at the world origin) of each revolute link (index 0 unused).
    pub s_lin: Vec<Vector3<f64>>,
    /// Motion subspace, angular part (the world joint axis).
    pub s_ang: Vec<Vector3<f64>>,
    /// Spatial velocity of each link, linear part at the world origin [m/s].
    pub v_lin: Vec<Vector3<f64>>,
    /// Spatial velocity of each link, angular part [rad/s].
    pub v_ang: Vec<Vector3<f64>>,
    /// Spatial acceleration with ν̇ = 0 and no gravity (the drift), linear part.
    pub a_lin: Vec<Vector3<f64>>,
    /// Drift spatial acceleration, angular part.
    pub a_ang: Vec<Vector3<f64>>,
    /// Body inertias about the world origin.
    pub body_inertia: Vec<WorldInertia>,
    /// Subtree (composite) inertias about the world origin.
    pub composite: Vec<WorldInertia>,
    /// Scratch accelerations of the RNEA, linear part.
    pub(crate) ra_lin: Vec<Vector3<f64>>,
    /// Scratch accelerations of the RNEA, angular part.
    pub(crate) ra_ang: Vec<Vector3<f64>>,
    /// Scratch forces of the RNEA, linear part.
    pub(crate) f_lin: Vec<Vector3<f64>>,
    /// Scratch forces of the RNEA, angular part.
    pub(crate) f_ang: Vec<Vector3<f64>>,
    /// Joint-space mass matrix M(q), nv × nv, both triangles filled.
    pub mass_matrix: DMatrix<f64>,
    /// Generalized forces of the last RNEA call (τ, or h, or g), nv.
    pub tau: DVector<f64>,
    /// Bias forces h(q, ν) = C(q, ν)ν + g(q), nv (filled by `compute_all_terms`).
    pub bias: DVector<f64>,
    /// Centre of mass [m].
    pub com: Vector3<f64>,
    /// Centre-of-mass velocity [m/s].
    pub com_velocity: Vector3<f64>,
    /// Centre-of-mass Jacobian, 3 × nv.
    pub com_jacobian: Matrix3xX<f64>,
    /// Centre-of-mass drift J̇_com ν [m/s²].
    pub com_drift: Vector3<f64>,
    /// Scratch 6 × nv Jacobian.
    pub jacobian: Matrix6xX<f64>,
}

impl Data {
    /// Allocates the workspace for a model.
    pub fn new(model: &Model) -> Self {
        let nl = model.links.len();
        let nv = model.nv();
        let z = vec![Vector3::zeros(); nl];
        Data {
            rot: vec![Matrix3::identity(); nl],
            pos: z.clone(),
            s_lin: z.clone(),
            s_ang: z.clone(),
            v_lin: z.clone(),
            v_ang: z.clone(),
            a_lin: z.clone(),
            a_ang: z.clone(),
            body_inertia: vec![WorldInertia::zero(); nl],
            composite: vec![WorldInertia::zero(); nl],
            ra_lin: z.clone(),
            ra_ang: z.clone(),
            f_lin: z.clone(),
            f_ang: z,
            mass_matrix: DMatrix::zeros(nv, nv),
            tau: DVector::zeros(nv),
            bias: DVector::zeros(nv),
            com: Vector3::zeros(),
            com_velocity: Vector3::zeros(),
            com_jacobian: Matrix3xX::zeros(nv),
            com_drift: Vector3::zeros(),
            jacobian: Matrix6xX::zeros(nv),
        }
    }
}
