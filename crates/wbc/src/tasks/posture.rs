//! Postural tasks toward the N-pose on five groups of DoFs (torso, legs, left arm, right
//! arm, neck), each with its weight and the shared gain: w_g (ν̇_j − a*_j)² with
//! a*_j = Kp (q_N,j − q_j) − Kd v_j. Diagonal in the QP.

use dhm::{Model, Region};
use nalgebra::DVector;

use super::kd_of;

/// Group index of a region: torso 0, legs 1, left arm 2, right arm 3, neck 4.
pub fn group_of(region: Option<Region>) -> Option<usize> {
    match region? {
        Region::Torso => Some(0),
        Region::Legs => Some(1),
        Region::LeftArm => Some(2),
        Region::RightArm => Some(3),
        Region::Neck => Some(4),
    }
}

/// The postural tasks.
#[derive(Debug, Clone)]
pub struct PostureTask {
    /// Proportional gain [1/s²].
    pub gain: f64,
    /// Weights per group (torso, legs, left arm, right arm, neck).
    pub weights: [f64; 5],
    /// Target joint angles (the N-pose by default), one per actuated DoF [rad].
    pub target: DVector<f64>,
    /// Group of each actuated DoF (`None`: no postural term).
    pub group: Vec<Option<usize>>,
}

impl PostureTask {
    /// Postural task toward the model's N-pose.
    pub fn new(model: &Model, gain: f64, weights: [f64; 5]) -> Self {
        PostureTask {
            gain,
            weights,
            target: model.neutral.rows(7, model.n_actuated()).into_owned(),
            group: model.dofs.iter().map(|d| group_of(d.region)).collect(),
        }
    }

    /// Desired acceleration a*_j of every actuated DoF, and the RMS angle error per group.
    pub fn desired(&self, q: &DVector<f64>, v: &DVector<f64>, a_star: &mut [f64]) -> [f64; 5] {
        let kd = kd_of(self.gain);
        let mut sq = [0.0; 5];
        let mut n = [0usize; 5];
        for (j, a) in a_star.iter_mut().enumerate() {
            let e = self.target[j] - q[7 + j];
            *a = self.gain * e - kd * v[6 + j];
            if let Some(g) = self.group[j] {
                sq[g] += e * e;
                n[g] += 1;
            }
        }
        rms_by_group(&sq, &n)
    }

    /// Weight of DoF j.
    #[inline]
    pub fn weight(&self, j: usize) -> f64 {
        self.group[j].map_or(0.0, |g| self.weights[g])
    }
}

/// The root mean square of each of the 5 posture groups from its sum of squares `sq[g]`
/// over `n[g]` joints (0 for an empty group).
pub(crate) fn rms_by_group(sq: &[f64; 5], n: &[usize; 5]) -> [f64; 5] {
    std::array::from_fn(|g| {
        if n[g] > 0 {
            (sq[g] / n[g] as f64).sqrt()
        } else {
            0.0
        }
    })
}
