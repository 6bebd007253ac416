//! Rigid 6D foot contacts. The contact wrench f = (force, moment about the sole-frame
//! origin), world axes, enters the dynamics through the LOCAL_WORLD_ALIGNED sole Jacobian
//! (J_cᵀ f). Constraints: zero contact acceleration (J_c ν̇ + J̇_c ν = −Kp e − Kd v), and in
//! the sole frame (f_l = Rᵀ F, n_l = Rᵀ N) nine inequalities G f ≤ g:
//! unilateral f_l,z ≥ f_min, friction pyramid |f_l,x|, |f_l,y| ≤ μ f_l,z, CoP inside the
//! (margin-scaled) sole rectangle: |n_l,y| ≤ (L/2) f_l,z, |n_l,x| ≤ (W/2) f_l,z.

use nalgebra::{Isometry3, Matrix3, SMatrix, SVector, Vector3, Vector6};

use crate::params::ContactSettings;

/// Rows of the wrench inequalities per foot.
pub const WRENCH_ROWS: usize = 9;

/// The 9 × 6 wrench constraint G f ≤ g of a foot whose sole has world rotation `rot`,
/// for a sole of half-length `hl` and half-width `hw` (already margin-scaled).
pub fn wrench_constraints(
    rot: &Matrix3<f64>,
    hl: f64,
    hw: f64,
    settings: &ContactSettings,
) -> (SMatrix<f64, WRENCH_ROWS, 6>, SVector<f64, WRENCH_ROWS>) {
    let mu = settings.friction;
    // Coefficients on (f_l, n_l) in the sole frame.
    let local: [([f64; 3], [f64; 3]); WRENCH_ROWS] = [
        ([0.0, 0.0, -1.0], [0.0; 3]),
        ([1.0, 0.0, -mu], [0.0; 3]),
        ([-1.0, 0.0, -mu], [0.0; 3]),
        ([0.0, 1.0, -mu], [0.0; 3]),
        ([0.0, -1.0, -mu], [0.0; 3]),
        ([0.0, 0.0, -hl], [0.0, -1.0, 0.0]),
        ([0.0, 0.0, -hl], [0.0, 1.0, 0.0]),
        ([0.0, 0.0, -hw], [1.0, 0.0, 0.0]),
        ([0.0, 0.0, -hw], [-1.0, 0.0, 0.0]),
    ];
    let mut g = SMatrix::<f64, WRENCH_ROWS, 6>::zeros();
    for (r, (cf, cn)) in local.iter().enumerate() {
        // c · (Rᵀ F) = (R c) · F
        let wf = rot * Vector3::from(*cf);
        let wn = rot * Vector3::from(*cn);
        for k in 0..3 {
            g[(r, k)] = wf[k];
            g[(r, 3 + k)] = wn[k];
        }
    }
    let mut rhs = SVector::<f64, WRENCH_ROWS>::zeros();
    rhs[0] = -settings.min_normal_force;
    (g, rhs)
}

/// 6D placement error (position; world rotation vector) that takes `x` to `anchor`.
pub fn placement_error(anchor: &Isometry3<f64>, x: &Isometry3<f64>) -> Vector6<f64> {
    let ep = anchor.translation.vector - x.translation.vector;
    let er = (anchor.rotation * x.rotation.inverse()).scaled_axis();
    Vector6::new(ep.x, ep.y, ep.z, er.x, er.y, er.z)
}

/// Largest violation max(0, G f − g) of a foot's wrench constraints.
pub fn wrench_violation(
    g: &SMatrix<f64, WRENCH_ROWS, 6>,
    rhs: &SVector<f64, WRENCH_ROWS>,
    f: &Vector6<f64>,
) -> f64 {
    (g * f - rhs).max().max(0.0)
}

/// Centre of pressure of a wrench in the sole frame (x, y) [m]; `None` if f_z ≤ 0.
pub fn center_of_pressure(rot: &Matrix3<f64>, f: &Vector6<f64>) -> Option<(f64, f64)> {
    let fl = rot.transpose() * f.fixed_rows::<3>(0);
    let nl = rot.transpose() * f.fixed_rows::<3>(3);
    (fl.z > 0.0).then(|| (-nl.y / fl.z, nl.x / fl.z))
}
