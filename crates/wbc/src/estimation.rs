//! State estimation for a rigid-contact controller running on a compliant simulator.
//!
//! The QP ([method §5.3](../../../docs/method.md#53-constraints)) models the feet as rigid 6D contacts: J_c ν̇ + J̇_c ν = 0. A physics
//! engine with soft contacts (Rapier's contacts are spring–damper-like constraints solved
//! by a few Gauss–Seidel sweeps) lets a loaded foot rock by fractions of a millimetre; the
//! light foot then shows angular rates of ~0.5 rad/s that the rigid model cannot explain.
//! Fed back raw, these rates make the QP keep the foot rotating (zero contact
//! *acceleration*), the next physics step stops it, and the loop diverges within a few
//! steps (measured on the 1.75 m / BMI 24 human: torques saturate at step 2, the QP is
//! infeasible at step 3–10).
//!
//! The fix is the one a rigid-contact model implies: the measured velocity is replaced by
//! its image after a perfectly plastic impact on the active contacts, the dynamically
//! consistent projection
//!
//! ```text
//! ν⁺ = ν − M⁻¹ J_cᵀ (J_c M⁻¹ J_cᵀ)⁻¹ J_c ν       (so that J_c ν⁺ = 0)
//! ```
//!
//! which removes exactly the contact-point velocity, with the least kinetic-energy change,
//! and leaves the rest of the motion alone. With it the same controller holds the N-pose
//! in Rapier indefinitely (`tests/physics_control.rs`). Real sliding or lifting of a foot
//! is still seen by the physics-side checks (foot slide, fall), never by this estimate.

use dhm::{Data, FrameId, Model, frame_jacobian};
use nalgebra::{Cholesky, DMatrix, DVector, Dyn, Matrix6xX};

use crate::WbcError;

/// Projects `v` (nv) onto the velocities that keep every frame in `contacts` still
/// (6D) and every actuated DoF in `locked` (indices into `model.dofs`) at rest,
/// dynamically consistently. `data` must hold the mass matrix and the kinematics of the
/// current q (`dhm::compute_all_terms`). Returns `v` unchanged when both are empty.
///
/// Locked DoFs are held kinematically by the plant (the toes in the activity): treating
/// them as free here would let the impact push velocity into them, which the controller
/// then brakes at −ν/dt while the plant never moved them (measured: 150–600 rad/s² of
/// phantom toe acceleration in the first steps, feeding an ankle divergence).
///
/// Errors: the mass matrix or the constraint-space inertia J M⁻¹ Jᵀ (12 + locked rows
/// for two feet) is not positive definite (a singular contact configuration or a
/// corrupted state).
pub fn contact_consistent_velocity(
    model: &Model,
    data: &Data,
    contacts: &[FrameId],
    locked: &[usize],
    v: &DVector<f64>,
) -> Result<DVector<f64>, WbcError> {
    let m = data
        .mass_matrix
        .clone()
        .cholesky()
        .ok_or_else(|| WbcError::Model("mass matrix not positive definite".into()))?;
    let mut work = ProjectionWorkspace::default();
    contact_consistent_velocity_in(model, data, &m, contacts, locked, v, &mut work)
}

/// The matrices of the projection, kept between calls so that a control loop does not
/// allocate them at every step.
#[derive(Debug, Clone)]
pub struct ProjectionWorkspace {
    jc: DMatrix<f64>,
    j6: Matrix6xX<f64>,
    minv_jt: DMatrix<f64>,
    lambda: DMatrix<f64>,
    impulse: DVector<f64>,
    change: DVector<f64>,
}

impl Default for ProjectionWorkspace {
    fn default() -> Self {
        ProjectionWorkspace {
            jc: DMatrix::zeros(0, 0),
            j6: Matrix6xX::zeros(0),
            minv_jt: DMatrix::zeros(0, 0),
            lambda: DMatrix::zeros(0, 0),
            impulse: DVector::zeros(0),
            change: DVector::zeros(0),
        }
    }
}

/// [`contact_consistent_velocity`] with the Cholesky factor of `data.mass_matrix` already
/// computed (`mass`), in the matrices of `work` (resized when the number of contacts or
/// locked DoFs changes): only the returned vector is allocated.
pub fn contact_consistent_velocity_in(
    model: &Model,
    data: &Data,
    mass: &Cholesky<f64, Dyn>,
    contacts: &[FrameId],
    locked: &[usize],
    v: &DVector<f64>,
    work: &mut ProjectionWorkspace,
) -> Result<DVector<f64>, WbcError> {
    if contacts.is_empty() && locked.is_empty() {
        return Ok(v.clone());
    }
    let nv = model.nv();
    let rows = 6 * contacts.len() + locked.len();
    if work.jc.shape() != (rows, nv) || work.lambda.shape() != (rows, rows) {
        *work = ProjectionWorkspace {
            jc: DMatrix::zeros(rows, nv),
            j6: Matrix6xX::zeros(nv),
            minv_jt: DMatrix::zeros(nv, rows),
            lambda: DMatrix::zeros(rows, rows),
            impulse: DVector::zeros(rows),
            change: DVector::zeros(nv),
        };
    }
    let ProjectionWorkspace {
        jc,
        j6,
        minv_jt,
        lambda,
        impulse,
        change,
    } = work;
    jc.fill(0.0);
    for (k, &f) in contacts.iter().enumerate() {
        frame_jacobian(model, data, f, j6);
        jc.rows_mut(6 * k, 6).copy_from(j6);
    }
    for (k, &j) in locked.iter().enumerate() {
        if j >= model.n_actuated() {
            return Err(WbcError::Model(format!(
                "locked DoF {j} out of range ({} actuated)",
                model.n_actuated()
            )));
        }
        jc[(6 * contacts.len() + k, 6 + j)] = 1.0;
    }
    // M⁻¹ J_cᵀ, Λ = J_c M⁻¹ J_cᵀ, the impulse Λ⁻¹ J_c ν and ν − M⁻¹ J_cᵀ · impulse.
    minv_jt.tr_copy_from(jc);
    mass.solve_mut(minv_jt);
    // Λ entry by entry: nalgebra's gemm hands matrices this size to matrixmultiply, which
    // allocates its packing buffers at every call.
    for i in 0..rows {
        for j in 0..rows {
            lambda[(i, j)] = jc.row(i).tr_dot(&minv_jt.column(j));
        }
    }
    let factor = std::mem::replace(lambda, DMatrix::zeros(0, 0))
        .cholesky()
        .ok_or_else(|| {
            WbcError::Model(
                "contact-space inertia not positive definite (singular contacts)".into(),
            )
        })?;
    impulse.gemv(1.0, jc, v, 0.0);
    factor.solve_mut(impulse);
    *lambda = factor.unpack_dirty();
    change.gemv(1.0, minv_jt, impulse, 0.0);
    Ok(v - &*change)
}

#[cfg(test)]
mod tests {
    use super::*;
    use dhm::{Morphology, Sex, build_human, compute_all_terms};

    /// The 1.75 m / BMI 24 human in its N-pose with a velocity that moves every DoF (the
    /// feet included), its terms computed, and its two sole frames.
    fn standing_with_velocity() -> (Model, Data, DVector<f64>, [FrameId; 2]) {
        let model = build_human(&Morphology::new(1.75, 24.0, Sex::Male).unwrap()).unwrap();
        let mut data = Data::new(&model);
        let q = model.neutral.clone();
        let v = DVector::from_fn(model.nv(), |i, _| ((i * 7919 % 13) as f64 - 6.0) * 0.05);
        compute_all_terms(&model, &mut data, &q, &v);
        let feet = [
            model.frame_id("left_sole").unwrap(),
            model.frame_id("right_sole").unwrap(),
        ];
        (model, data, v, feet)
    }

    #[test]
    fn projection_zeroes_contact_velocity_and_is_idempotent() {
        let (model, data, v, feet) = standing_with_velocity();
        let p = contact_consistent_velocity(&model, &data, &feet, &[], &v).unwrap();
        let mut j6 = Matrix6xX::zeros(model.nv());
        for &f in &feet {
            frame_jacobian(&model, &data, f, &mut j6);
            assert!((&j6 * &v).norm() > 1e-2, "the test velocity moves the feet");
            assert!((&j6 * &p).norm() < 1e-10, "{}", (&j6 * &p).norm());
        }
        let pp = contact_consistent_velocity(&model, &data, &feet, &[], &p).unwrap();
        assert!((&pp - &p).amax() < 1e-10);
        // A plastic impact never adds kinetic energy.
        let e = |x: &DVector<f64>| (x.transpose() * &data.mass_matrix * x)[(0, 0)];
        assert!(e(&p) <= e(&v));
        // The velocity change is M-orthogonal to every contact-consistent motion:
        // (v − p)ᵀ M p = 0 (the projection is the M-orthogonal one).
        let cross = ((&v - &p).transpose() * &data.mass_matrix * &p)[(0, 0)];
        assert!(cross.abs() < 1e-9 * e(&v), "{cross}");
    }

    #[test]
    fn locked_dofs_end_at_rest_and_the_feet_stay_still() {
        let (model, data, v, feet) = standing_with_velocity();
        let toes: Vec<usize> = ["left_toe_extension", "right_toe_extension"]
            .iter()
            .map(|n| model.dofs.iter().position(|d| d.name == *n).unwrap())
            .collect();
        let free = contact_consistent_velocity(&model, &data, &feet, &[], &v).unwrap();
        assert!(
            toes.iter().any(|&j| free[6 + j].abs() > 1e-3),
            "without locking, the impact moves the toes"
        );
        let p = contact_consistent_velocity(&model, &data, &feet, &toes, &v).unwrap();
        for &j in &toes {
            assert!(p[6 + j].abs() < 1e-12, "{}", p[6 + j]);
        }
        let mut j6 = Matrix6xX::zeros(model.nv());
        for &f in &feet {
            frame_jacobian(&model, &data, f, &mut j6);
            assert!((&j6 * &p).norm() < 1e-10);
        }
        // Locking more cannot add kinetic energy: the locked impact dissipates at least as
        // much as the free one.
        let e = |x: &DVector<f64>| (x.transpose() * &data.mass_matrix * x)[(0, 0)];
        assert!(e(&p) <= e(&free) + 1e-12);
        assert!(contact_consistent_velocity(&model, &data, &feet, &[999], &v).is_err());
    }
}
