//! How a validation runs: how many trials, from which seed, on how many threads.

/// The options of a validation.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Simulated trials (>= 1). Default 20.
    pub trials: u64,
    /// Seed of the first trial; trial k uses `seed + k`, as `aquamilr run --seed`. Default 1.
    pub seed: u64,
    /// Worker threads (>= 1; 0 is taken as 1). The result does not depend on it. Default: every
    /// core.
    pub jobs: usize,
}

impl Default for Options {
    fn default() -> Self {
        Self { trials: 20, seed: 1, jobs: std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1) }
    }
}
