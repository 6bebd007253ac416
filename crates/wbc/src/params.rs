//! [`ControllerParams`]: every entry of Table I ([method §5.4](../../../docs/method.md#54-table-i-controller-parameters)) (the 10 optimised ones and the fixed
//! ones) plus the controller's technical settings, as one serde struct that a scenario file
//! or the optimiser can set. Every field documents its default; `#[serde(default)]` lets a
//! file give only the fields it changes.

use serde::{Deserialize, Serialize};

/// Number of optimised (bracketed) parameters of Table I.
pub const N_OPTIMISED: usize = 10;

/// Names of the optimised parameters, in the order of [`ControllerParams::optimised`].
pub const OPTIMISED_NAMES: [&str; N_OPTIMISED] = [
    "posture_gain",
    "legs_posture_weight",
    "torso_posture_weight",
    "hand_gain",
    "com_x_ref",
    "torque_weight",
    "feet_dx",
    "feet_dy",
    "feet_x_root",
    "feet_y_root",
];

/// Search bounds `[lo, hi]` of the optimised parameters (Table I), same order.
pub const OPTIMISED_BOUNDS: [[f64; 2]; N_OPTIMISED] = [
    [250.0, 2500.0],
    [1.0, 100.0],
    [1.0, 100.0],
    [1e3, 1e4],
    [-0.5, 0.8],
    [0.1, 10.0],
    [-0.4, 0.4],
    [0.1, 0.6],
    [-0.4, 0.4],
    [0.1, 0.6],
];

/// Physical values of a normalised genome on per-parameter ranges `[lo, hi]`:
/// xᵢ = loᵢ + clamp(gᵢ, 0, 1)·(hiᵢ − loᵢ) for the first [`N_OPTIMISED`] genes (the
/// genome must have at least that many).
pub fn genome_to_physical(genome: &[f64], ranges: &[[f64; 2]; N_OPTIMISED]) -> [f64; N_OPTIMISED] {
    std::array::from_fn(|i| {
        let [lo, hi] = ranges[i];
        lo + genome[i].clamp(0.0, 1.0) * (hi - lo)
    })
}

/// All parameters of the whole-body controller ([method §5.4](../../../docs/method.md#54-table-i-controller-parameters)).
///
/// Defaults of the ten optimised parameters are the centre of their search box
/// ([`OPTIMISED_BOUNDS`]), i.e. the normalised genome 0.5 everywhere, except where noted.
/// Derivative gains are always Kd = 2√Kp.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ControllerParams {
    // ---- optimised (Table I, bracketed) ----
    /// Postural gain Kp [1/s²] shared by the five postural groups. Optimised in
    /// [250, 2500]; default 1375.
    pub posture_gain: f64,
    /// Legs postural weight w_p,leg. Optimised in [1, 100]; default 50.5.
    pub legs_posture_weight: f64,
    /// Torso postural weight w_p,torso. Optimised in [1, 100]; default 50.5.
    pub torso_posture_weight: f64,
    /// Hand task gain K_c [1/s²]. Optimised in [1e3, 1e4]; default 5500.
    pub hand_gain: f64,
    /// CoM x reference, normalised on the support polygon's anterior–posterior extent
    /// (−1 heel edge, 0 centre, +1 toe edge). Optimised in [−0.5, 0.8]; default 0.15.
    pub com_x_ref: f64,
    /// Torque-minimisation weight w_τmin on Σ (τ_j/τ_max,j)². Optimised in [0.1, 10];
    /// default 5.05.
    pub torque_weight: f64,
    /// Feet X spacing δx_ft [m] (left foot ahead of the right by δx). Optimised in
    /// [−0.4, 0.4]; default 0. Used by the activity to place the feet, not by the QP.
    pub feet_dx: f64,
    /// Feet Y spacing δy_ft [m]. Optimised in [0.1, 0.6]; default 0.35. Activity only.
    pub feet_dy: f64,
    /// Feet midpoint X x_root [m], in the scenario's stance frame. Optimised in
    /// [−0.4, 0.4]; default 0. Activity only.
    pub feet_x_root: f64,
    /// Feet midpoint Y y_root [m], in the scenario's stance frame. Optimised in
    /// [0.1, 0.6]; default 0.35. Activity only.
    pub feet_y_root: f64,

    // ---- fixed (Table I) ----
    /// CoM task gain [1/s²]. Default 200.
    pub com_gain: f64,
    /// CoM task weight. Default 1e5.
    pub com_weight: f64,
    /// Neck postural weight. Default 0.01.
    pub neck_posture_weight: f64,
    /// Left-arm postural weight. Default 1.
    pub left_arm_posture_weight: f64,
    /// Right-arm postural weight. Default 0.001.
    pub right_arm_posture_weight: f64,
    /// Hand task weight. Default 100.
    pub hand_weight: f64,
    /// Largest linear acceleration [m/s²] the hand task's feedback (Kp·e + Kd·ė) may ask
    /// for; the feedforward of the reference is not limited. Default 20 (a reaching human
    /// hand peaks at about 10–20 m/s²). Without it an unreachable target (a tool holder
    /// 2 m away) asks for Kp · 1.5 m ≈ 10⁴ m/s² and shakes the whole body.
    pub hand_max_linear_feedback: f64,
    /// Largest angular acceleration [rad/s²] of the hand task's feedback. Default 500
    /// (100 was measured to destabilise the re-orientation after the grasp).
    pub hand_max_angular_feedback: f64,
    /// Head (gaze) orientation gain [1/s²]. Default 500.
    pub head_gain: f64,
    /// Head (gaze) orientation weight. Default 100.
    pub head_weight: f64,

    // ---- technical settings ----
    /// Contact model and constraints.
    pub contact: ContactSettings,
    /// Joint and torque bounds.
    pub bounds: BoundSettings,
    /// Regularisation weights.
    pub regularization: RegularizationSettings,
    /// QP solver settings.
    pub solver: SolverSettings,
}

impl Default for ControllerParams {
    fn default() -> Self {
        let mut p = ControllerParams {
            posture_gain: 0.0,
            legs_posture_weight: 0.0,
            torso_posture_weight: 0.0,
            hand_gain: 0.0,
            com_x_ref: 0.0,
            torque_weight: 0.0,
            feet_dx: 0.0,
            feet_dy: 0.0,
            feet_x_root: 0.0,
            feet_y_root: 0.0,
            com_gain: 200.0,
            com_weight: 1e5,
            neck_posture_weight: 0.01,
            left_arm_posture_weight: 1.0,
            right_arm_posture_weight: 0.001,
            hand_weight: 100.0,
            hand_max_linear_feedback: 20.0,
            hand_max_angular_feedback: 500.0,
            head_gain: 500.0,
            head_weight: 100.0,
            contact: ContactSettings::default(),
            bounds: BoundSettings::default(),
            regularization: RegularizationSettings::default(),
            solver: SolverSettings::default(),
        };
        p.set_optimised(&[0.5; N_OPTIMISED]);
        p
    }
}

impl ControllerParams {
    /// The ten optimised parameters in physical units, in [`OPTIMISED_NAMES`] order.
    pub fn optimised(&self) -> [f64; N_OPTIMISED] {
        [
            self.posture_gain,
            self.legs_posture_weight,
            self.torso_posture_weight,
            self.hand_gain,
            self.com_x_ref,
            self.torque_weight,
            self.feet_dx,
            self.feet_dy,
            self.feet_x_root,
            self.feet_y_root,
        ]
    }

    /// Sets the ten optimised parameters from a normalised genome in [0, 1]^10
    /// (values are clipped to [0, 1] and mapped linearly onto [`OPTIMISED_BOUNDS`]).
    pub fn set_optimised(&mut self, genome: &[f64; N_OPTIMISED]) {
        self.set_optimised_physical(&genome_to_physical(genome, &OPTIMISED_BOUNDS));
    }

    /// Sets the ten optimised parameters from physical values, in [`OPTIMISED_NAMES`]
    /// order (no clipping: the caller owns the ranges, e.g. a scenario's search space).
    pub fn set_optimised_physical(&mut self, v: &[f64; N_OPTIMISED]) {
        self.posture_gain = v[0];
        self.legs_posture_weight = v[1];
        self.torso_posture_weight = v[2];
        self.hand_gain = v[3];
        self.com_x_ref = v[4];
        self.torque_weight = v[5];
        self.feet_dx = v[6];
        self.feet_dy = v[7];
        self.feet_x_root = v[8];
        self.feet_y_root = v[9];
    }

    /// Parameters with the optimised ones taken from a normalised genome (see
    /// [`ControllerParams::set_optimised`]) and everything else at its default.
    pub fn from_genome(genome: &[f64; N_OPTIMISED]) -> Self {
        let mut p = ControllerParams::default();
        p.set_optimised(genome);
        p
    }
}

/// Rigid foot contacts: friction pyramid, CoP, unilateral force, contact stabilisation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ContactSettings {
    /// Coulomb friction coefficient μ of the pyramid |f_x|, |f_y| ≤ μ f_z. Default 0.6.
    pub friction: f64,
    /// Minimum normal force per active foot [N] (f_z ≥ f_min). Default 1.
    pub min_normal_force: f64,
    /// Fraction of the sole half-length / half-width allowed for the CoP (1 = the whole
    /// sole rectangle). Default 0.95.
    pub cop_margin: f64,
    /// Proportional gain on the foot placement error in the contact acceleration
    /// constraint J_c ν̇ + J̇_c ν = −Kp e − Kd v [1/s²]. Default 0 (pure rigid contact).
    pub kp: f64,
    /// Derivative gain of the contact constraint [1/s]. Default 0.
    pub kd: f64,
}

impl Default for ContactSettings {
    fn default() -> Self {
        ContactSettings {
            friction: 0.6,
            min_normal_force: 1.0,
            cop_margin: 0.95,
            kp: 0.0,
            kd: 0.0,
        }
    }
}

/// Torque bounds and joint position/velocity limits as acceleration bounds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BoundSettings {
    /// Horizon over which position/velocity limits are turned into acceleration bounds [s]
    /// (TSID uses the control period). Default 0.01: with a one-period horizon (0.002 s)
    /// the bounds are a deadbeat velocity controller (gain 1/dt) that turns any mismatch
    /// between the QP's rigid-contact model and a compliant plant into 100–1000 rad/s²
    /// of chatter at a joint pressed against its limit (measured in Rapier, docs/physics.md);
    /// with five periods a joint approaches its limit exponentially and never crosses it.
    pub dt: f64,
    /// Maximal joint acceleration [rad/s²], the cap of the acceleration bounds. Default 1000.
    pub acceleration_max: f64,
    /// Braking deceleration assumed by the viability bound [rad/s²]: a joint may only move
    /// toward a position limit as fast as it can still stop before it with this
    /// deceleration. Small values keep joints off their limits smoothly (a one-step bound
    /// alone chatters at the limit). Default 50.
    pub viability_deceleration: f64,
    /// Multiplier of every τ_max (1 = the model's capacities). Default 1.
    pub torque_limit_scale: f64,
    /// Multiplier of every joint velocity bound. Default 1.
    pub velocity_limit_scale: f64,
}

impl Default for BoundSettings {
    fn default() -> Self {
        BoundSettings {
            dt: 0.01,
            acceleration_max: 1000.0,
            viability_deceleration: 50.0,
            torque_limit_scale: 1.0,
            velocity_limit_scale: 1.0,
        }
    }
}

/// Small regularisation terms that make the QP strictly convex.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RegularizationSettings {
    /// Weight on ‖ν̇‖² [per (rad/s²)²]. Default 1e-6.
    pub acceleration: f64,
    /// Weight on ‖f‖² of the contact wrenches [per N²]. Default 1e-5.
    pub force: f64,
}

impl Default for RegularizationSettings {
    fn default() -> Self {
        RegularizationSettings {
            acceleration: 1e-6,
            force: 1e-5,
        }
    }
}

/// Which QP solver [`crate::Controller::new`] uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum QpMethod {
    /// Clarabel (interior point, sparse) on the full sparse QP: the reference solver.
    Clarabel,
    /// Dense Goldfarb–Idnani dual active set on the exactly reduced QP
    /// ([`crate::dual_active_set`]), cross-checked against Clarabel in the tests.
    #[default]
    DualActiveSet,
}

/// QP solver settings: the method, and for Clarabel the settings that matter here (the
/// rest keep Clarabel's defaults).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SolverSettings {
    /// The solver. Default [`QpMethod::DualActiveSet`].
    pub method: QpMethod,
    /// Clarabel's iteration limit. Default 50 (a normal step takes 8–14). The dual
    /// active set allows 1000 active-set changes.
    pub max_iter: u32,
    /// Wall-clock limit per solve [s]. Default `None` (no limit): a time limit would make
    /// results depend on machine load; set it for interactive use.
    pub time_limit: Option<f64>,
    /// Feasibility tolerance (primal and dual). Default 1e-7.
    pub tol_feas: f64,
    /// Absolute and relative duality-gap tolerance. Default 1e-7.
    pub tol_gap: f64,
    /// Ruiz equilibration (off gave false infeasibility on TSID-like QPs). Default true.
    pub equilibrate: bool,
    /// Iterative refinement of the KKT solves (−35 to −45 % time when off). Default false.
    pub iterative_refinement: bool,
    /// Dual active set: try the previous step's active inequalities first
    /// ([`crate::DualActiveSetQp::warm_start`]; the same optimum, a shorter path).
    /// Default true.
    pub warm_start: bool,
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings {
            method: QpMethod::default(),
            max_iter: 50,
            time_limit: None,
            tol_feas: 1e-7,
            tol_gap: 1e-7,
            equilibrate: true,
            iterative_refinement: false,
            warm_start: true,
        }
    }
}
