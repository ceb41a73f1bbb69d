//! How a validation runs: how many trials, from which seed, on how many threads, against which
//! baseline, and how much saturation of G it allows.

use aquamilr_sweep::CountLimit;
use serde::{Deserialize, Serialize};

/// Simulated trials of a validation (`--trials`): each is run twice with a feedback controller
/// (the controller and its baseline), and every trial's figures are held until they are pooled.
pub const TRIALS: CountLimit = CountLimit {
    low: 1,
    high: 1000,
    why: "1000 trials and their baseline are about 2 minutes of a 2-core machine; the paper's checks need 20",
};

/// What the controller's traversal rate is compared with.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Baseline {
    /// The same scenario with feedback off, at the base G, on the same seeds: the open-loop
    /// gait the feedback controller is meant to improve on. No baseline when feedback is off
    /// already (the controller is its own baseline).
    #[default]
    FixedG,
    /// No comparison (`--baseline none`).
    None,
}

/// The options of a validation.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Simulated trials, within [`TRIALS`]. Default 20.
    pub trials: u64,
    /// Seed of the first trial; trial k uses `seed + k`, as `aquamilr run --seed`. Default 1.
    pub seed: u64,
    /// Worker threads, within [`aquamilr_sweep::limits::JOBS`]. The result does not depend on
    /// it. Default: every core.
    pub jobs: usize,
    /// What the traversal rate is compared with. Default: feedback off at the base G.
    pub baseline: Baseline,
    /// The largest share of joint ticks a feedback controller's G may spend at eq. 4's ceiling,
    /// in [0, 1]; above it the saturation check fails: a controller pinned at its maximum is
    /// not a controller. Default 0.5.
    pub saturation_limit: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            trials: 20,
            seed: 1,
            jobs: std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1),
            baseline: Baseline::FixedG,
            saturation_limit: 0.5,
        }
    }
}
