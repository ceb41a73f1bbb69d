//! The simulation crate's one error type.

/// Why a scenario could not be simulated.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// A scenario key with a wrong type, an unknown name, or a value out of its range.
    #[error("{key}: {message}")]
    Scenario {
        /// The dotted key, e.g. `gait.amplitude_deg` (empty for the document itself).
        key: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// No start pose clear of every post was found.
    #[error(
        "could not place the robot clear of every post in {attempts} attempts (trial.placement_attempts); \
         the lattice may be too dense for a {body_length_m:.2} m body: lower lattice.post_diameter_m, raise \
         lattice.spacing_m or trial.placement_attempts"
    )]
    Placement {
        /// Attempts made.
        attempts: u32,
        /// Body length, m.
        body_length_m: f64,
    },
    /// The sink a trial's ticks went to failed.
    #[error("the trial's tick sink failed: {0}")]
    Sink(String),
    /// The sink ended the trial before it was decided.
    #[error("the trial was stopped by its sink at t = {t_s} s, before it was decided")]
    Stopped {
        /// Time of the first tick that did not run, s.
        t_s: f64,
    },
    /// The perturbed lattice could not keep its minimum gap.
    #[error(
        "could not perturb post {post} by up to lattice.perturbation_m = {perturbation_m} m while keeping \
         lattice.min_gap_m = {min_gap_m} m to its neighbours; lower one of them"
    )]
    Perturbation {
        /// Index of the post that could not be placed.
        post: usize,
        /// Perturbation bound, m.
        perturbation_m: f64,
        /// Minimum gap, m.
        min_gap_m: f64,
    },
}

impl From<aquamilr_keys::KeyError> for SimError {
    fn from(error: aquamilr_keys::KeyError) -> Self {
        SimError::Scenario { key: error.key, message: error.message }
    }
}

impl SimError {
    /// A scenario error for `key`.
    pub fn scenario(key: impl Into<String>, message: impl Into<String>) -> Self {
        SimError::Scenario { key: key.into(), message: message.into() }
    }
}
