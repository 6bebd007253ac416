//! The plausible range of every scalar value of a scenario, with the reason for each: the
//! one place that says what a scenario may hold ([`BOUNDS`]). A value outside its range is
//! refused when the file is loaded, before anything is simulated.
//!
//! The ranges are generous on purpose: they reject what cannot be meant (a 10⁶ kg tool, a
//! hold of 10⁶ s that would run for ever, a NaN weight) and leave the modelling choices to
//! the user.

use super::Scenario;

/// The plausible range of one scalar value.
pub struct Bound {
    /// Dotted key in the scenario file.
    pub key: &'static str,
    /// Smallest value allowed.
    pub min: f64,
    /// Whether `min` itself is refused (the value must be above it).
    pub min_open: bool,
    /// Largest value allowed.
    pub max: f64,
    /// Unit, for messages.
    pub unit: &'static str,
    /// Why the range is what it is.
    pub why: &'static str,
    /// The value in a scenario.
    pub get: fn(&Scenario) -> f64,
}

impl Bound {
    /// `Err(message)` when `v` is not finite or outside the range.
    pub fn check(&self, v: f64) -> Result<(), String> {
        let low_ok = if self.min_open {
            v > self.min
        } else {
            v >= self.min
        };
        if v.is_finite() && low_ok && v <= self.max {
            return Ok(());
        }
        let lo = if self.min_open { "(" } else { "[" };
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        Err(format!(
            "{v} is outside {lo}{}, {}]{unit}: {}",
            self.min, self.max, self.why
        ))
    }
}

macro_rules! bound {
    ($key:literal, $min:expr, $open:literal, $max:expr, $unit:literal, $why:literal, |$s:ident| $get:expr) => {
        Bound {
            key: $key,
            min: $min,
            min_open: $open,
            max: $max,
            unit: $unit,
            why: $why,
            get: |$s: &Scenario| $get,
        }
    };
}

/// Every scalar value's range.
pub const BOUNDS: &[Bound] = &[
    // ---- workstation ----
    bound!(
        "conveyor.front_x",
        -5.0,
        false,
        5.0,
        "m",
        "the workstation stands near the world origin",
        |s| s.conveyor.front_x
    ),
    bound!(
        "conveyor.depth",
        0.05,
        false,
        3.0,
        "m",
        "a belt a worker reaches across",
        |s| s.conveyor.depth
    ),
    bound!(
        "conveyor.height",
        0.2,
        false,
        1.6,
        "m",
        "a work surface between knee and shoulder height",
        |s| s.conveyor.height
    ),
    bound!(
        "conveyor.length",
        0.2,
        false,
        20.0,
        "m",
        "a belt section",
        |s| s.conveyor.length
    ),
    bound!(
        "conveyor.center_y",
        -5.0,
        false,
        5.0,
        "m",
        "the workstation stands near the world origin",
        |s| s.conveyor.center_y
    ),
    bound!(
        "panel.thickness",
        0.0,
        true,
        0.3,
        "m",
        "a panel, not a wall",
        |s| s.panel.thickness
    ),
    bound!(
        "panel.width",
        0.02,
        false,
        10.0,
        "m",
        "a panel that holes fit on",
        |s| s.panel.width
    ),
    bound!(
        "panel.top",
        0.2,
        false,
        3.0,
        "m",
        "within a worker's reach above the belt",
        |s| s.panel.top
    ),
    bound!(
        "tool.mass",
        0.0,
        true,
        10.0,
        "kg",
        "a hand-held tool (power screwdrivers weigh 0.5–3 kg)",
        |s| s.tool.mass
    ),
    bound!(
        "tool.radius",
        0.005,
        false,
        0.1,
        "m",
        "a tool held in a power grip",
        |s| s.tool.radius
    ),
    // ---- timeline ----
    bound!(
        "timeline.settle",
        0.0,
        false,
        10.0,
        "s",
        "standing still before moving",
        |s| s.timeline.settle
    ),
    bound!(
        "timeline.reach",
        0.1,
        false,
        10.0,
        "s",
        "a reach of the hand",
        |s| s.timeline.reach
    ),
    bound!(
        "timeline.grasp",
        0.0,
        false,
        10.0,
        "s",
        "a dwell at the handle",
        |s| s.timeline.grasp
    ),
    bound!(
        "timeline.approach",
        0.1,
        false,
        10.0,
        "s",
        "one movement of the tool",
        |s| s.timeline.approach
    ),
    bound!(
        "timeline.approach_distance",
        0.0,
        false,
        0.3,
        "m",
        "the approach point is just in front of the hole",
        |s| s.timeline.approach_distance
    ),
    bound!(
        "timeline.insert",
        0.05,
        false,
        10.0,
        "s",
        "one movement of the tool",
        |s| s.timeline.insert
    ),
    bound!(
        "timeline.hold",
        0.1,
        false,
        30.0,
        "s",
        "holding the tip on a hole (2 s in the paper)",
        |s| s.timeline.hold
    ),
    bound!(
        "timeline.transfer",
        0.1,
        false,
        10.0,
        "s",
        "one movement of the tool",
        |s| s.timeline.transfer
    ),
    bound!(
        "timeline.gaze_shift",
        0.05,
        false,
        5.0,
        "s",
        "a gaze shift of the head",
        |s| s.timeline.gaze_shift
    ),
    // ---- thresholds ----
    bound!(
        "thresholds.eps_p",
        0.0,
        true,
        0.5,
        "m",
        "a tolerance on the tool tip's distance to the hole",
        |s| s.thresholds.eps_p
    ),
    bound!(
        "thresholds.eps_r_deg",
        0.0,
        true,
        90.0,
        "deg",
        "a tolerance on the tool axis' angle",
        |s| s.thresholds.eps_r_deg
    ),
    bound!(
        "thresholds.p1",
        1.0,
        false,
        1e12,
        "",
        "the cost of an early termination",
        |s| s.thresholds.p1
    ),
    bound!(
        "thresholds.p2",
        1.0,
        false,
        1e12,
        "",
        "the penalty of a completed activity that misses C_perf",
        |s| s.thresholds.p2
    ),
    bound!(
        "thresholds.grasp_tolerance",
        0.0,
        true,
        0.3,
        "m",
        "the grip must be at the handle",
        |s| s.thresholds.grasp_tolerance
    ),
    bound!(
        "thresholds.fall_pelvis_drop",
        0.02,
        false,
        1.5,
        "m",
        "a drop of the pelvis that means a fall",
        |s| s.thresholds.fall_pelvis_drop
    ),
    bound!(
        "thresholds.foot_tilt_deg",
        0.1,
        false,
        45.0,
        "deg",
        "a sole that rolls over its edge",
        |s| s.thresholds.foot_tilt_deg
    ),
    bound!(
        "thresholds.foot_lift",
        0.001,
        false,
        0.3,
        "m",
        "a sole that leaves the ground",
        |s| s.thresholds.foot_lift
    ),
    // ---- controller (Table I fixed values and technical settings) ----
    bound!(
        "controller.com_gain",
        0.0,
        true,
        1e5,
        "1/s²",
        "a task gain (Table I: 200)",
        |s| s.controller.com_gain
    ),
    bound!(
        "controller.com_weight",
        0.0,
        false,
        1e9,
        "",
        "a task weight (Table I: 1e5)",
        |s| s.controller.com_weight
    ),
    bound!(
        "controller.neck_posture_weight",
        0.0,
        false,
        1e9,
        "",
        "a task weight (Table I: 0.01)",
        |s| s.controller.neck_posture_weight
    ),
    bound!(
        "controller.left_arm_posture_weight",
        0.0,
        false,
        1e9,
        "",
        "a task weight (Table I: 1)",
        |s| s.controller.left_arm_posture_weight
    ),
    bound!(
        "controller.right_arm_posture_weight",
        0.0,
        false,
        1e9,
        "",
        "a task weight (Table I: 0.001)",
        |s| s.controller.right_arm_posture_weight
    ),
    bound!(
        "controller.hand_weight",
        0.0,
        false,
        1e9,
        "",
        "a task weight (Table I: 100)",
        |s| s.controller.hand_weight
    ),
    bound!(
        "controller.hand_max_linear_feedback",
        0.0,
        true,
        1e3,
        "m/s²",
        "a hand acceleration (humans peak at 10–20 m/s²)",
        |s| s.controller.hand_max_linear_feedback
    ),
    bound!(
        "controller.hand_max_angular_feedback",
        0.0,
        true,
        1e5,
        "rad/s²",
        "a hand angular acceleration",
        |s| s.controller.hand_max_angular_feedback
    ),
    bound!(
        "controller.head_gain",
        0.0,
        true,
        1e5,
        "1/s²",
        "a task gain (Table I: 500)",
        |s| s.controller.head_gain
    ),
    bound!(
        "controller.head_weight",
        0.0,
        false,
        1e9,
        "",
        "a task weight (Table I: 100)",
        |s| s.controller.head_weight
    ),
    bound!(
        "controller.contact.friction",
        0.0,
        true,
        5.0,
        "",
        "a friction coefficient (shoe on floor ≈ 0.4–1)",
        |s| s.controller.contact.friction
    ),
    bound!(
        "controller.contact.min_normal_force",
        0.0,
        false,
        1e3,
        "N",
        "a part of the body weight on each foot",
        |s| s.controller.contact.min_normal_force
    ),
    bound!(
        "controller.contact.cop_margin",
        0.0,
        true,
        1.0,
        "",
        "a fraction of the sole",
        |s| s.controller.contact.cop_margin
    ),
    bound!(
        "controller.contact.kp",
        0.0,
        false,
        1e6,
        "1/s²",
        "a contact stabilisation gain",
        |s| s.controller.contact.kp
    ),
    bound!(
        "controller.contact.kd",
        0.0,
        false,
        1e4,
        "1/s",
        "a contact stabilisation gain",
        |s| s.controller.contact.kd
    ),
    bound!(
        "controller.bounds.dt",
        0.0,
        true,
        1.0,
        "s",
        "the horizon of the joint-limit bounds",
        |s| s.controller.bounds.dt
    ),
    bound!(
        "controller.bounds.acceleration_max",
        0.0,
        true,
        1e6,
        "rad/s²",
        "a joint acceleration cap",
        |s| s.controller.bounds.acceleration_max
    ),
    bound!(
        "controller.bounds.viability_deceleration",
        0.0,
        true,
        1e5,
        "rad/s²",
        "a braking deceleration",
        |s| s.controller.bounds.viability_deceleration
    ),
    bound!(
        "controller.bounds.torque_limit_scale",
        0.0,
        false,
        10.0,
        "",
        "a multiplier of the torque capacities (0: no torque at all)",
        |s| s.controller.bounds.torque_limit_scale
    ),
    bound!(
        "controller.bounds.velocity_limit_scale",
        0.0,
        true,
        10.0,
        "",
        "a multiplier of the joint velocity limits",
        |s| s.controller.bounds.velocity_limit_scale
    ),
    bound!(
        "controller.regularization.acceleration",
        0.0,
        false,
        1.0,
        "",
        "a small regularisation weight",
        |s| s.controller.regularization.acceleration
    ),
    bound!(
        "controller.regularization.force",
        0.0,
        false,
        1.0,
        "",
        "a small regularisation weight",
        |s| s.controller.regularization.force
    ),
    bound!(
        "controller.solver.max_iter",
        1.0,
        false,
        1e5,
        "",
        "an iteration limit",
        |s| s.controller.solver.max_iter as f64
    ),
    bound!(
        "controller.solver.tol_feas",
        0.0,
        true,
        1e-2,
        "",
        "a solver tolerance",
        |s| s.controller.solver.tol_feas
    ),
    bound!(
        "controller.solver.tol_gap",
        0.0,
        true,
        1e-2,
        "",
        "a solver tolerance",
        |s| s.controller.solver.tol_gap
    ),
    // ---- simulation ----
    bound!(
        "simulation.record_every",
        1.0,
        false,
        1e4,
        "steps",
        "a sampling period of the recorded series",
        |s| s.simulation.record_every as f64
    ),
    bound!(
        "simulation.infeasible_margin",
        1.0,
        false,
        100.0,
        "",
        "a factor of the thresholds: 1 stops as soon as C_perf is impossible",
        |s| s.simulation.infeasible_margin
    ),
    bound!(
        "simulation.contact_settle",
        0.0,
        false,
        2.0,
        "s",
        "a short stand on the contacts before the activity",
        |s| s.simulation.contact_settle
    ),
    bound!(
        "simulation.physics.dt",
        0.0,
        true,
        0.02,
        "s",
        "time steps above 20 ms are not accurate for this model (docs/physics.md)",
        |s| s.simulation.physics.dt
    ),
    bound!(
        "simulation.physics.solver_iterations",
        1.0,
        false,
        50.0,
        "",
        "each iteration costs a whole step",
        |s| s.simulation.physics.solver_iterations as f64
    ),
    bound!(
        "simulation.physics.pgs_iterations",
        1.0,
        false,
        50.0,
        "",
        "Rapier's internal iterations",
        |s| s.simulation.physics.pgs_iterations as f64
    ),
    bound!(
        "simulation.physics.stabilization_iterations",
        0.0,
        false,
        50.0,
        "",
        "Rapier's stabilisation iterations",
        |s| s.simulation.physics.stabilization_iterations as f64
    ),
    bound!(
        "simulation.physics.spherical_max_middle_deg",
        0.0,
        false,
        89.0,
        "deg",
        "below the Euler singularity at 90°",
        |s| s.simulation.physics.spherical_max_middle_deg
    ),
    bound!(
        "simulation.physics.friction",
        0.0,
        true,
        10.0,
        "",
        "a friction coefficient",
        |s| s.simulation.physics.friction
    ),
    bound!(
        "simulation.physics.contact_frequency",
        0.0,
        true,
        1e4,
        "Hz",
        "a contact stiffness",
        |s| s.simulation.physics.contact_frequency
    ),
    bound!(
        "simulation.physics.contact_damping_ratio",
        0.0,
        true,
        1e3,
        "",
        "a contact damping",
        |s| s.simulation.physics.contact_damping_ratio
    ),
    bound!(
        "simulation.physics.touch_distance",
        -0.05,
        false,
        0.05,
        "m",
        "a contact distance",
        |s| s.simulation.physics.touch_distance
    ),
    bound!(
        "simulation.physics.prediction_distance",
        0.0,
        true,
        0.1,
        "m",
        "a speculative-contact distance",
        |s| s.simulation.physics.prediction_distance
    ),
    bound!(
        "simulation.physics.max_linear_speed",
        0.0,
        true,
        1e3,
        "m/s",
        "a divergence threshold",
        |s| s.simulation.physics.max_linear_speed
    ),
    bound!(
        "simulation.physics.max_angular_rate",
        0.0,
        true,
        1e4,
        "rad/s",
        "a divergence threshold",
        |s| s.simulation.physics.max_angular_rate
    ),
    // ---- campaign ----
    bound!(
        "campaign.evaluations",
        1.0,
        false,
        1e8,
        "",
        "a campaign needs at least one evaluation",
        |s| s.campaign.evaluations as f64
    ),
    bound!(
        "campaign.checkpoint_every",
        1.0,
        false,
        1e8,
        "evaluations",
        "a checkpoint period",
        |s| s.campaign.checkpoint_every as f64
    ),
];

/// Longest activity accepted, settle included [s]: 60 000 steps at the default 2 ms.
pub const MAX_DURATION: f64 = 120.0;

/// Largest population grid (heights × BMIs).
pub const MAX_MORPHOLOGIES: usize = 10_000;

/// Hard limits of each optimised parameter's search range: what the controller and the
/// activity can use at all (`[low, high]` must lie within them, with low < high).
pub const SEARCH_LIMITS: [(f64, f64, &str); 10] = [
    (0.0, 1e5, "a postural gain [1/s²] must be positive"),
    (0.0, 1e6, "a task weight must be positive"),
    (0.0, 1e6, "a task weight must be positive"),
    (0.0, 1e5, "a task gain [1/s²] must be positive"),
    (
        -1.0,
        1.0,
        "normalised on the support polygon: −1 heel edge, +1 toe edge",
    ),
    (0.0, 1e4, "a task weight must be positive"),
    (-1.0, 1.0, "a stagger of the feet [m]"),
    (
        0.05,
        1.0,
        "a lateral spacing of the feet [m]: below 5 cm the soles overlap",
    ),
    (-2.0, 2.0, "a position in the stance frame [m]"),
    (-2.0, 2.0, "a position in the stance frame [m]"),
];

/// Whether every search limit's lower end is open (a gain or a weight of 0 means no task).
pub const SEARCH_LIMIT_OPEN: [bool; 10] = [
    true, true, true, true, false, true, false, false, false, false,
];
