//! Torque minimisation: w_τ Σ_j (τ_j / τ_max,j)². Diagonal in the QP on the τ variables.

/// The torque-minimisation task.
#[derive(Debug, Clone)]
pub struct TorqueTask {
    /// Weight w_τmin.
    pub weight: f64,
}

impl TorqueTask {
    /// Diagonal coefficient of τ_j in P: the formulation minimises ½ Σ_i w_i‖·‖² (same
    /// minimiser as Σ_i w_i‖·‖²), so the term w (τ_j/τ_max,j)² contributes w/τ_max,j².
    #[inline]
    pub fn diagonal(&self, tau_max: f64) -> f64 {
        self.weight / (tau_max * tau_max)
    }

    /// Cost Σ (τ_j / τ_max,j)² of torques.
    pub fn cost(tau: &[f64], tau_max: &[f64]) -> f64 {
        tau.iter().zip(tau_max).map(|(t, m)| (t / m).powi(2)).sum()
    }
}
