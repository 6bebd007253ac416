//! A small rigid-contact plant for tests and reference rollouts: dhm's dynamics with the
//! feet held by holonomic 6D contacts, solving
//!
//! ```text
//! [ M  −J_cᵀ ] [ν̇]   [ S τ − h                         ]
//! [ J_c  0   ] [f ] = [ −J̇_c ν − Kp e − Kd J_c ν (Baumgarte) ]
//! ```
//!
//! by the Schur complement (dense Cholesky of M, then of J_c M⁻¹ J_cᵀ), and stepping
//! semi-implicit Euler (ν ← ν + dt ν̇, q ← q ⊕ ν dt).

use dhm::{Data, FrameId, Model, frame_drift, frame_jacobian, frame_placement, frame_velocity};
use nalgebra::{DMatrix, DVector, Isometry3, Matrix6xX, Vector6};

use crate::constraints::contact::placement_error;
use crate::error::WbcError;
use crate::reference::Foot;

/// Contact-dynamics plant with fixed (bilateral) foot contacts.
#[derive(Debug, Clone)]
pub struct ContactPlant {
    /// Time step [s].
    pub dt: f64,
    /// Baumgarte position gain [1/s²]. Default 400.
    pub kp: f64,
    /// Baumgarte velocity gain [1/s]. Default 40.
    pub kd: f64,
    frames: [FrameId; 2],
    anchors: [Option<Isometry3<f64>>; 2],
    jac: Matrix6xX<f64>,
}

/// Accelerations and contact wrenches of one plant evaluation.
#[derive(Debug, Clone)]
pub struct PlantState {
    /// ν̇ (nv).
    pub dv: DVector<f64>,
    /// Contact wrench per foot ((force, moment about the sole origin), world axes).
    pub wrenches: [Option<Vector6<f64>>; 2],
}

impl ContactPlant {
    /// A plant with time step `dt` and no contact; see [`ContactPlant::fix_foot`].
    pub fn new(model: &Model, dt: f64) -> Result<Self, WbcError> {
        let f = |foot: Foot| {
            model
                .frame_id(foot.sole_frame())
                .ok_or_else(|| WbcError::UnknownFrame(foot.sole_frame().into()))
        };
        Ok(ContactPlant {
            dt,
            kp: 400.0,
            kd: 40.0,
            frames: [f(Foot::Left)?, f(Foot::Right)?],
            anchors: [None, None],
            jac: Matrix6xX::zeros(model.nv()),
        })
    }

    /// Holds a foot at a world placement (`None` releases it).
    pub fn fix_foot(&mut self, foot: Foot, anchor: Option<Isometry3<f64>>) {
        self.anchors[foot.index()] = anchor;
    }

    /// Holds both feet where they are in `data` (after forward kinematics).
    pub fn fix_feet_here(&mut self, model: &Model, data: &Data) {
        for foot in Foot::BOTH {
            let x = frame_placement(model, data, self.frames[foot.index()]);
            self.anchors[foot.index()] = Some(x);
        }
    }

    /// ν̇ and contact wrenches for joint torques τ (na) at the state of `data`
    /// (`dhm::compute_all_terms` at (q, ν)).
    pub fn accelerations(
        &mut self,
        model: &Model,
        data: &Data,
        v: &DVector<f64>,
        tau: &DVector<f64>,
    ) -> Result<PlantState, WbcError> {
        let nv = model.nv();
        let active: Vec<usize> = (0..2).filter(|&k| self.anchors[k].is_some()).collect();
        let nc = 6 * active.len();
        let mut jc = DMatrix::zeros(nc, nv);
        let mut rhs_c = DVector::zeros(nc);
        for (slot, &k) in active.iter().enumerate() {
            let fr = self.frames[k];
            frame_jacobian(model, data, fr, &mut self.jac);
            jc.view_mut((6 * slot, 0), (6, nv)).copy_from(&self.jac);
            let anchor = self.anchors[k].unwrap_or_else(Isometry3::identity);
            let e = placement_error(&anchor, &frame_placement(model, data, fr));
            let a = e * self.kp
                - frame_velocity(model, data, fr) * self.kd
                - frame_drift(model, data, fr);
            rhs_c.rows_mut(6 * slot, 6).copy_from(&a);
        }
        let _ = v;
        let mut gforce = -&data.bias;
        for k in 0..model.n_actuated() {
            gforce[6 + k] += tau[k];
        }
        let chol = data
            .mass_matrix
            .clone()
            .cholesky()
            .ok_or(WbcError::Model("mass matrix not positive definite".into()))?;
        let dv0 = chol.solve(&gforce);
        let mut wrenches = [None; 2];
        let dv = if nc == 0 {
            dv0
        } else {
            let minv_jt = chol.solve(&jc.transpose());
            let schur = &jc * &minv_jt;
            let f = schur
                .cholesky()
                .ok_or(WbcError::Model("contact Jacobian rank deficient".into()))?
                .solve(&(rhs_c - &jc * &dv0));
            for (slot, &k) in active.iter().enumerate() {
                wrenches[k] = Some(Vector6::from_iterator(f.rows(6 * slot, 6).iter().copied()));
            }
            dv0 + minv_jt * f
        };
        if dv.iter().any(|x| !x.is_finite()) {
            return Err(WbcError::NonFinite("plant accelerations"));
        }
        Ok(PlantState { dv, wrenches })
    }

    /// Advances (q, ν) by one step under τ; `data` must hold `compute_all_terms` at (q, ν).
    pub fn step(
        &mut self,
        model: &Model,
        data: &Data,
        q: &mut DVector<f64>,
        v: &mut DVector<f64>,
        tau: &DVector<f64>,
    ) -> Result<PlantState, WbcError> {
        let s = self.accelerations(model, data, v, tau)?;
        *v += &s.dv * self.dt;
        *q = dhm::integrate(model, q, v, self.dt);
        dhm::normalize(q);
        Ok(s)
    }
}
