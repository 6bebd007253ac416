//! [`PhysicsError`]: everything the physics layer reports instead of panicking.

/// Errors of the physics layer. After [`PhysicsError::Diverged`] or
/// [`PhysicsError::SolverPanicked`] the world is poisoned: every later step fails too.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PhysicsError {
    /// The model cannot be simulated as is (e.g. the pelvis frame is not at its CoM).
    #[error("invalid model: {0}")]
    InvalidModel(String),
    /// Bad settings.
    #[error("invalid settings: {0}")]
    InvalidSettings(String),
    /// A vector of the wrong size or with non-finite values.
    #[error("invalid input: {0}")]
    InvalidInput(String),
    /// An unknown object, body or tool.
    #[error("unknown {0}")]
    Unknown(String),
    /// Velocities became non-finite or implausible: the simulation blew up.
    #[error("simulation diverged at t = {time:.4} s: {reason}")]
    Diverged {
        /// Simulated time [s].
        time: f64,
        /// What was out of bounds.
        reason: String,
    },
    /// Rapier panicked inside its step.
    #[error("physics solver panicked at t = {time:.4} s: {message}")]
    SolverPanicked {
        /// Simulated time [s].
        time: f64,
        /// The panic message.
        message: String,
    },
    /// A previous step failed; the world can no longer be stepped.
    #[error("the physics world is poisoned by an earlier failure")]
    Poisoned,
}
