//! Costs ([method §6](../../../../docs/method.md#6-costs)): ε_p, ε_r, C_perf, f_perf, f_ergo, f_suit.

use serde::{Deserialize, Serialize};

use crate::scenario::Thresholds;

/// Why an activity ended early.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Termination {
    /// The worker fell (pelvis drop, a body other than the feet on the ground, feet lost contact).
    Fall,
    /// The hand was not at the handle when the grasp was due.
    ToolNotReached,
    /// A body segment touched the conveyor belt.
    ConveyorCollision,
    /// The QP controller failed (infeasible, not solved, NaN data).
    ControllerFailure,
    /// The physics diverged or produced non-finite numbers.
    Numerical,
}

impl Termination {
    /// Snake-case name (`conveyor_collision`).
    pub fn as_str(self) -> &'static str {
        match self {
            Termination::Fall => "fall",
            Termination::ToolNotReached => "tool_not_reached",
            Termination::ConveyorCollision => "conveyor_collision",
            Termination::ControllerFailure => "controller_failure",
            Termination::Numerical => "numerical",
        }
    }
}

/// Accumulates the per-step terms of the costs.
#[derive(Debug, Clone, Default)]
pub struct CostAccumulator {
    ergo_sum: f64,
    ergo_steps: usize,
    pos_err_sum: f64,
    rot_err_sum: f64,
    hold_steps: usize,
}

/// The costs of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Costs {
    /// Mean tool-tip-to-hole distance over the hold steps [m] (∞ when never measured).
    pub eps_p: f64,
    /// Mean angle between the tool axis and the hole's inward direction over the hold steps [deg].
    pub eps_r: f64,
    /// ε_p ≤ ε_p* and ε_r ≤ ε_r*.
    pub c_perf: bool,
    /// ½ (max(0, (ε_p − ε_p*)/ε_p*) + max(0, (ε_r − ε_r*)/ε_r*)).
    pub f_perf: f64,
    /// (1/T) Σ_t (1/N) Σ_n max_i |τ_n,i(t)| / τ_max,n,i.
    pub f_ergo: f64,
    /// p1 on early termination, f_perf + p2 when not C_perf, f_ergo otherwise.
    pub f_suit: f64,
}

impl CostAccumulator {
    /// Adds one time step's effort term (1/N) Σ_n max_i |τ_n,i| / τ_max,n,i, given the
    /// per-joint maxima `joint_max_ratio` (one entry per anatomical joint).
    pub fn add_effort(&mut self, joint_max_ratio: &[f64]) {
        let n = joint_max_ratio.len().max(1) as f64;
        self.ergo_sum += joint_max_ratio.iter().sum::<f64>() / n;
        self.ergo_steps += 1;
    }

    /// Adds one hold step's tool-tip distance [m] and axis angle [deg].
    pub fn add_hold(&mut self, distance: f64, angle_deg: f64) {
        self.pos_err_sum += distance;
        self.rot_err_sum += angle_deg;
        self.hold_steps += 1;
    }

    /// Whether C_perf is out of reach by a factor `margin` (≥ 1): even if every one of the
    /// `total` hold steps still to come had no error at all, the mean ε_p or ε_r over all
    /// of them would exceed `margin` × its threshold (the sums so far exceed
    /// `margin` × threshold × `total`). With `margin` = 1: C_perf can no longer be met.
    pub fn out_of_reach(&self, th: &Thresholds, total: usize, margin: f64) -> bool {
        let n = total as f64 * margin;
        self.pos_err_sum > th.eps_p * n || self.rot_err_sum > th.eps_r_deg * n
    }

    /// Final costs; `terminated` gives f_suit = p1.
    pub fn finish(&self, th: &Thresholds, terminated: bool) -> Costs {
        let (eps_p, eps_r) = if self.hold_steps > 0 {
            (
                self.pos_err_sum / self.hold_steps as f64,
                self.rot_err_sum / self.hold_steps as f64,
            )
        } else {
            (f64::INFINITY, f64::INFINITY)
        };
        let f_ergo = if self.ergo_steps > 0 {
            self.ergo_sum / self.ergo_steps as f64
        } else {
            0.0
        };
        let c_perf = eps_p <= th.eps_p && eps_r <= th.eps_r_deg;
        let f_perf = 0.5
            * (((eps_p - th.eps_p) / th.eps_p).max(0.0)
                + ((eps_r - th.eps_r_deg) / th.eps_r_deg).max(0.0));
        let f_suit = if terminated {
            th.p1
        } else if !c_perf {
            f_perf + th.p2
        } else {
            f_ergo
        };
        Costs {
            eps_p,
            eps_r,
            c_perf,
            f_perf,
            f_ergo,
            f_suit,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn th() -> Thresholds {
        Thresholds {
            eps_p: 0.05,
            eps_r_deg: 10.0,
            p1: 2000.0,
            p2: 1000.0,
            grasp_tolerance: 0.05,
            fall_pelvis_drop: 0.25,
            foot_tilt_deg: 5.0,
            foot_lift: 0.02,
        }
    }

    #[test]
    fn f_suit_follows_the_spec_cases() {
        let mut a = CostAccumulator::default();
        a.add_effort(&[0.2, 0.4]);
        a.add_effort(&[0.4, 0.6]);
        a.add_hold(0.01, 2.0);
        a.add_hold(0.03, 4.0);
        let c = a.finish(&th(), false);
        assert!(c.c_perf);
        assert!((c.f_ergo - 0.4).abs() < 1e-15);
        assert_eq!(c.f_suit, c.f_ergo);
        assert_eq!(c.f_perf, 0.0);
        assert_eq!(a.finish(&th(), true).f_suit, 2000.0);
        let mut b = CostAccumulator::default();
        b.add_hold(0.10, 15.0); // ε_p twice the threshold, ε_r 1.5×
        let c = b.finish(&th(), false);
        assert!(!c.c_perf);
        assert!((c.f_perf - 0.5 * (1.0 + 0.5)).abs() < 1e-12);
        assert!((c.f_suit - (1000.0 + c.f_perf)).abs() < 1e-12);
        // Never measured: not C_perf, infinite errors, a finite f_suit is still p2 + ∞ — the
        // activity always reaches the holds unless terminated, so only p1 applies then.
        assert!(!CostAccumulator::default().finish(&th(), false).c_perf);
    }
}
